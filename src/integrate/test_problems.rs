//! Test problems with known solutions, shared by the unit tests of the integrators.

pub(super) type R = Result<(), ()>;

/// y0' = y1, y1' = −y0 (y'' = −y): y = (cos t, −sin t) from (1, 0).
pub(super) fn osc(_t: f64, y: &[f64], d: &mut [f64]) -> R {
    d[0] = y[1];
    d[1] = -y[0];
    Ok(())
}

/// y' = −y: y = e^{−t} from 1.
pub(super) fn osc1(_t: f64, y: &[f64], d: &mut [f64]) -> R {
    d[0] = -y[0];
    Ok(())
}

/// y' = −2 t y², y(0) = 1: y = 1/(1+t²) (nonlinear, non-autonomous).
pub(super) fn rat(t: f64, y: &[f64], d: &mut [f64]) -> R {
    d[0] = -2.0 * t * y[0] * y[0];
    Ok(())
}

/// Observed order from errors at h and h/2.
pub(super) fn order(e_h: f64, e_h2: f64) -> f64 {
    (e_h / e_h2).log2()
}

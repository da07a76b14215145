//! The embedded Runge-Kutta pair 3(2) of Bogacki & Shampine with cubic Hermite dense output
//! (docs/model.md §11).
//!
//! Source: P. Bogacki, L. F. Shampine, "A 3(2) pair of Runge-Kutta formulas", Appl. Math.
//! Lett. 2 (1989) 321-325 (the pair of MATLAB's `ode23`); dense output by cubic Hermite
//! interpolation (E. Hairer, S. P. Nørsett, G. Wanner, *Solving Ordinary Differential
//! Equations I*, 2nd ed., Springer 1993, §II.6), which is of order 3 here, the order of the
//! method.
//!
//! ```text
//!  0    |
//!  1/2  | 1/2
//!  3/4  | 0     3/4
//!  1    | 2/9   1/3   4/9
//! ------+-----------------------
//!  b    | 2/9   1/3   4/9   0
//!  b̂    | 7/24  1/4   1/3   1/8
//! ```
//!
//! The third-order solution is propagated (local extrapolation); the 4th stage is
//! `f(t+h, y_new)` (FSAL), so an accepted step costs 3 new evaluations. Local error estimate
//! `e = h Σ (b_j − b̂_j) k_j`, `b − b̂ = (−5/72, 1/12, 1/9, −1/8)`, `O(h³)`: the controller's
//! exponent is 1/(q+1) = 1/3 with q = 2 the order of the estimate. Dense output on `[t₀, t₀+h]`,
//! `θ ∈ [0, 1]`: the cubic Hermite interpolant of `(y₀, k₁)` and `(y₁, k₄)`.

use super::embedded::Tableau;

const C2: f64 = 1.0 / 2.0;
const C3: f64 = 3.0 / 4.0;
const A21: f64 = 1.0 / 2.0;
const A32: f64 = 3.0 / 4.0;
const A41: f64 = 2.0 / 9.0;
const A42: f64 = 1.0 / 3.0;
const A43: f64 = 4.0 / 9.0;
/// `b − b̂` (3rd-order weights minus the embedded 2nd-order ones).
const E1: f64 = 2.0 / 9.0 - 7.0 / 24.0;
const E2: f64 = 1.0 / 3.0 - 1.0 / 4.0;
const E3: f64 = 4.0 / 9.0 - 1.0 / 3.0;
const E4: f64 = -1.0 / 8.0;

/// The Bogacki-Shampine 3(2) pair (docs/model.md §11): 4 stages (3 evaluations per step),
/// 3rd-order solution, 2nd-order error estimate, cubic Hermite dense output.
#[derive(Debug, Clone, Copy)]
pub struct BogackiShampine;

impl Tableau for BogackiShampine {
    fn stages(&self) -> usize {
        4
    }

    fn control_exponent(&self) -> f64 {
        1.0 / 3.0
    }

    /// 1/(p + 1) = 1/4 with p = 3 the order of the method.
    fn initial_step_exponent(&self) -> f64 {
        1.0 / 4.0
    }

    fn node(&self, i: usize) -> f64 {
        [0.0, C2, C3][i]
    }

    fn stage_point(&self, i: usize, h: f64, y: &[f64], k: &[Vec<f64>], out: &mut [f64]) {
        let n = y.len();
        match i {
            1 => {
                let k1 = &k[0];
                for j in 0..n {
                    out[j] = y[j] + h * A21 * k1[j];
                }
            }
            2 => {
                let k2 = &k[1];
                for j in 0..n {
                    out[j] = y[j] + h * A32 * k2[j];
                }
            }
            3 => {
                let [k1, k2, k3] = k else { unreachable!() };
                for j in 0..n {
                    out[j] = y[j] + h * (A41 * k1[j] + A42 * k2[j] + A43 * k3[j]);
                }
            }
            _ => unreachable!("Bogacki-Shampine has stages 0 to 3"),
        }
    }

    fn error_estimate(&self, h: f64, k: &[Vec<f64>], e: &mut [f64]) {
        let [k1, k2, k3, k4] = k else { unreachable!() };
        for j in 0..e.len() {
            e[j] = h * (E1 * k1[j] + E2 * k2[j] + E3 * k3[j] + E4 * k4[j]);
        }
    }

    fn dense_vectors(&self) -> usize {
        4
    }

    /// `y₀`, `y₁`, `h k₁`, `h k₄`.
    fn prepare_dense(&self, h: f64, y0: &[f64], y1: &[f64], k: &[Vec<f64>], r: &mut [Vec<f64>]) {
        let [k1, _, _, k4] = k else { unreachable!() };
        let [d_y0, d_y1, d_f0, d_f1] = r else { unreachable!() };
        for j in 0..y0.len() {
            d_y0[j] = y0[j];
            d_y1[j] = y1[j];
            d_f0[j] = h * k1[j];
            d_f1[j] = h * k4[j];
        }
    }

    /// The cubic Hermite interpolant, exact at both ends.
    fn dense(&self, theta: f64, r: &[Vec<f64>], out: &mut [f64]) {
        let [d_y0, d_y1, d_f0, d_f1] = r else { unreachable!() };
        let t2 = theta * theta;
        let t3 = t2 * theta;
        let h00 = 2.0 * t3 - 3.0 * t2 + 1.0;
        let h10 = t3 - 2.0 * t2 + theta;
        let h01 = -2.0 * t3 + 3.0 * t2;
        let h11 = t3 - t2;
        for j in 0..out.len() {
            out[j] = h00 * d_y0[j] + h10 * d_f0[j] + h01 * d_y1[j] + h11 * d_f1[j];
        }
    }
}

#[cfg(test)]
mod tests {
    use super::super::test_problems::{order, osc, rat, R};
    use super::super::{EmbeddedRk, RkStats, StepError};
    use super::*;

    fn pair(n: usize, rtol: f64, atol: f64) -> EmbeddedRk {
        EmbeddedRk::new(&BogackiShampine, n, rtol, atol)
    }

    fn fixed_run<F: FnMut(f64, &[f64], &mut [f64]) -> R>(
        f: &mut F,
        y0: &[f64],
        t_end: f64,
        steps: usize,
    ) -> (Vec<f64>, RkStats) {
        let mut bs = pair(y0.len(), 1e-6, 1e-6);
        let mut y = y0.to_vec();
        let mut t = 0.0;
        let h = t_end / steps as f64;
        for _ in 0..steps {
            bs.fixed_step(f, &mut t, &mut y, h).unwrap();
        }
        (y, bs.stats())
    }

    #[test]
    fn global_order_three_and_three_evaluations_per_step() {
        // the oscillator (cos t, −sin t) over [0, 5] and y' = −2ty², y = 1/(1+t²), over [0, 2]
        let e = |steps| {
            let (y, _) = fixed_run(&mut osc, &[1.0, 0.0], 5.0, steps);
            ((y[0] - 5f64.cos()).powi(2) + (y[1] + 5f64.sin()).powi(2)).sqrt()
        };
        let (e1, e2, e3) = (e(50), e(100), e(200));
        let (p1, p2) = (order(e1, e2), order(e2, e3));
        eprintln!("BS3 osc global errors {e1:e} {e2:e} {e3:e}, orders {p1:.3} {p2:.3}");
        assert!((2.8..=3.2).contains(&p2), "order {p2}");
        let er = |steps| (fixed_run(&mut rat, &[1.0], 2.0, steps).0[0] - 0.2).abs();
        let (e1, e2, e3) = (er(100), er(200), er(400));
        let (q1, q2) = (order(e1, e2), order(e2, e3));
        eprintln!("BS3 rat global errors {e1:e} {e2:e} {e3:e}, orders {q1:.3} {q2:.3}");
        assert!((2.8..=3.2).contains(&q2), "order {q2}");
        // FSAL: the first step evaluates k1 and three stages, every later step three stages
        let (_, s) = fixed_run(&mut osc, &[1.0, 0.0], 5.0, 50);
        assert_eq!(s.evaluations, 1 + 3 * 50);
    }

    #[test]
    fn error_estimate_and_dense_output_orders() {
        // one step from the exact solution of y' = −2ty²: the local error of the propagated
        // solution is O(h⁴), the embedded estimate O(h³) (the 2nd-order solution's local
        // error), the Hermite dense output O(h⁴) inside the step
        let exact = |t: f64| 1.0 / (1.0 + t * t);
        let t0 = 0.3;
        let one = |h: f64, theta: f64| {
            let mut bs = pair(1, 1.0, 0.0);
            let (mut t, mut y) = (t0, [exact(t0)]);
            // rtol 1, atol 0: the error norm is |e| / max(|y0|, |y1|)
            let err = bs.fixed_step(&mut rat, &mut t, &mut y, h).unwrap() * exact(t0).max(y[0]);
            let mut out = [0.0];
            bs.dense(theta, &mut out);
            ((y[0] - exact(t0 + h)).abs(), err, (out[0] - exact(t0 + theta * h)).abs())
        };
        let (a, b) = (one(0.04, 0.5), one(0.02, 0.5));
        let (pl, pe) = (order(a.0, b.0) - 1.0, order(a.1, b.1) - 1.0);
        eprintln!("BS3 local error orders: solution {pl:.3} (3), estimate {pe:.3} (2)");
        assert!((2.7..=3.3).contains(&pl) && (1.7..=2.3).contains(&pe), "{pl} {pe}");
        for theta in [0.25, 0.5, 0.8] {
            let (a, b) = (one(0.04, theta).2, one(0.02, theta).2);
            let p = order(a, b) - 1.0;
            eprintln!("BS3 dense θ = {theta}: local errors {a:e} {b:e}, order {p:.3}");
            assert!(p >= 2.7, "dense order {p}");
        }
        // the ends of the dense output are the step's ends, exactly
        let mut bs = pair(2, 1e-6, 1e-6);
        let (mut t, mut y) = (0.0, [1.0, 0.0]);
        let y0 = y;
        bs.fixed_step(&mut osc, &mut t, &mut y, 0.3).unwrap();
        let mut out = [0.0; 2];
        bs.dense(0.0, &mut out);
        assert_eq!(out, y0);
        bs.dense(1.0, &mut out);
        assert_eq!(out, y);
    }

    #[test]
    fn adaptive_tolerance_proportionality_and_landing() {
        // y0' = λ(y0 − cos t) − sin t, y1' = λ(y1 − sin t) + cos t: y = (cos t, sin t) + e^{λt}
        // over [0, 10], and the oscillator over 4 periods: the global error follows the
        // tolerance (3rd-order solution, step size from the O(h³) estimate: error ∝ tol).
        // (A scalar problem is not used: there the estimate's leading term, ∝ y''', vanishes at
        // isolated points, the step grows through them and the error exceeds the tolerance by
        // a factor growing as the tolerance shrinks, a known trait of low-order pairs with
        // local extrapolation; with several components the norm does not vanish.)
        let lambda = -5.0f64;
        let mut f = move |t: f64, y: &[f64], d: &mut [f64]| -> R {
            d[0] = lambda * (y[0] - t.cos()) - t.sin();
            d[1] = lambda * (y[1] - t.sin()) + t.cos();
            Ok(())
        };
        let t_end = 10.0f64;
        let decay = (lambda * t_end).exp();
        let mut prev = (f64::INFINITY, 0, f64::INFINITY);
        for k in 3..=9 {
            let tol = 10f64.powi(-k);
            let mut bs = pair(2, tol, tol);
            let (mut t, mut y) = (0.0, [2.0, 1.0]);
            bs.integrate(&mut f, &mut t, &mut y, t_end).unwrap();
            assert_eq!(t, t_end);
            let err = (y[0] - t_end.cos() - decay).abs().max((y[1] - t_end.sin() - decay).abs());
            let s = bs.stats();
            let mut b2 = pair(2, tol, tol);
            let te = 8.0 * std::f64::consts::PI;
            let (mut t2, mut y2) = (0.0, [1.0, 0.0]);
            b2.integrate(&mut osc, &mut t2, &mut y2, te).unwrap();
            let eo = ((y2[0] - te.cos()).powi(2) + (y2[1] + te.sin()).powi(2)).sqrt();
            eprintln!(
                "BS3 tol {tol:e}: err {err:e} ({:.2} tol), {s:?}; oscillator err {eo:e} ({:.2} tol)",
                err / tol,
                eo / tol
            );
            assert!(err < prev.0 && err <= 100.0 * tol, "tol {tol:e}: err {err:e}");
            assert!(eo < prev.2 && eo <= 100.0 * tol, "tol {tol:e}: oscillator err {eo:e}");
            assert!(s.accepted as usize > prev.1);
            prev = (err, s.accepted as usize, eo);
        }
        // communication points every 0.01: exact landing, the proposal kept across them, and
        // a handed-over first stage saves the evaluation
        let mut bs = pair(2, 1e-8, 1e-8);
        let (mut t, mut y) = (0.0, [1.0, 0.0]);
        for k in 1..=100 {
            let t_end = k as f64 * 0.01;
            bs.integrate(&mut osc, &mut t, &mut y, t_end).unwrap();
            assert_eq!(t, t_end);
        }
        assert!(((y[0] - 1f64.cos()).powi(2) + (y[1] + 1f64.sin()).powi(2)).sqrt() < 1e-6);
        let s0 = bs.stats();
        bs.invalidate();
        let mut k1 = [0.0; 2];
        osc(t, &y, &mut k1).unwrap();
        bs.set_first_stage(t, &y, &k1);
        bs.integrate(&mut osc, &mut t, &mut y, 1.01).unwrap();
        let s1 = bs.stats();
        assert_eq!(s1.evaluations - s0.evaluations, 3 * (s1.accepted + s1.rejected - s0.accepted - s0.rejected));
        // an error aborts at the last accepted point
        let (mut t2, mut y2) = (t, y);
        let mut failing = |tt: f64, _y: &[f64], _d: &mut [f64]| -> R {
            if tt > 1.015 {
                Err(())
            } else {
                Ok(())
            }
        };
        assert!(matches!(bs.integrate(&mut failing, &mut t2, &mut y2, 1.1), Err(StepError::Model(()))));
        assert!(t2 <= 1.015 && t2 >= t);
    }
}

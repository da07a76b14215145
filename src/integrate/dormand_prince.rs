//! The embedded Runge-Kutta pair 5(4) of Dormand & Prince with its 4th-order continuous
//! extension (docs/model.md §11).
//!
//! Source: J. R. Dormand, P. J. Prince, "A family of embedded Runge-Kutta formulae",
//! J. Comput. Appl. Math. 6 (1980) 19-26; coefficients and dense output as in
//! E. Hairer, S. P. Nørsett, G. Wanner, *Solving Ordinary Differential Equations I*,
//! 2nd ed., Springer 1993, §II.4 Table 4.6 and §II.6 (code `DOPRI5`).
//!
//! Butcher tableau (`c | A`, then the 5th-order weights `b` used to propagate, and the
//! 4th-order weights `b̂` of the embedded error estimator):
//!
//! ```text
//!  0    |
//!  1/5  | 1/5
//!  3/10 | 3/40        9/40
//!  4/5  | 44/45      -56/15       32/9
//!  8/9  | 19372/6561 -25360/2187  64448/6561  -212/729
//!  1    | 9017/3168  -355/33      46732/5247   49/176   -5103/18656
//!  1    | 35/384      0           500/1113     125/192  -2187/6784    11/84
//! ------+-------------------------------------------------------------------------------
//!  b    | 35/384      0           500/1113     125/192  -2187/6784    11/84     0
//!  b̂    | 5179/57600  0           7571/16695   393/640  -92097/339200 187/2100  1/40
//! ```
//!
//! The 7th stage is evaluated at the new point (FSAL), so an accepted step costs 6 evaluations.
//! The local error estimate is `e = h Σ (b_j − b̂_j) k_j` with
//! `b − b̂ = (71/57600, 0, −71/16695, 71/1920, −17253/339200, 22/525, −1/40)`, of order 4: the
//! controller's exponent is 1/5.
//!
//! Dense output (Hairer-Nørsett-Wanner §II.6, Shampine's 4th-order extension) on the accepted
//! step `[t₀, t₀+h]`, `θ ∈ [0, 1]`, `θ' = 1 − θ`:
//!
//! ```text
//! r1 = y₀,  r2 = y₁ − y₀,  r3 = h k₁ − r2,  r4 = r2 − h k₇ − r3,
//! r5 = h (d1 k₁ + d3 k₃ + d4 k₄ + d5 k₅ + d6 k₆ + d7 k₇)
//! y(t₀ + θh) ≈ r1 + θ (r2 + θ' (r3 + θ (r4 + θ' r5)))
//! d1 = −12715105075/11282082432,  d3 = 87487479700/32700410799,
//! d4 = −10690763975/1880347072,   d5 = 701980252875/199316789632,
//! d6 = −1453857185/822651844,     d7 = 69997945/29380423
//! ```

use super::embedded::Tableau;

const C2: f64 = 1.0 / 5.0;
const C3: f64 = 3.0 / 10.0;
const C4: f64 = 4.0 / 5.0;
const C5: f64 = 8.0 / 9.0;

const A21: f64 = 1.0 / 5.0;
const A31: f64 = 3.0 / 40.0;
const A32: f64 = 9.0 / 40.0;
const A41: f64 = 44.0 / 45.0;
const A42: f64 = -56.0 / 15.0;
const A43: f64 = 32.0 / 9.0;
const A51: f64 = 19372.0 / 6561.0;
const A52: f64 = -25360.0 / 2187.0;
const A53: f64 = 64448.0 / 6561.0;
const A54: f64 = -212.0 / 729.0;
const A61: f64 = 9017.0 / 3168.0;
const A62: f64 = -355.0 / 33.0;
const A63: f64 = 46732.0 / 5247.0;
const A64: f64 = 49.0 / 176.0;
const A65: f64 = -5103.0 / 18656.0;
const A71: f64 = 35.0 / 384.0;
const A73: f64 = 500.0 / 1113.0;
const A74: f64 = 125.0 / 192.0;
const A75: f64 = -2187.0 / 6784.0;
const A76: f64 = 11.0 / 84.0;

const E1: f64 = 71.0 / 57600.0;
const E3: f64 = -71.0 / 16695.0;
const E4: f64 = 71.0 / 1920.0;
const E5: f64 = -17253.0 / 339200.0;
const E6: f64 = 22.0 / 525.0;
const E7: f64 = -1.0 / 40.0;

const D1: f64 = -12715105075.0 / 11282082432.0;
const D3: f64 = 87487479700.0 / 32700410799.0;
const D4: f64 = -10690763975.0 / 1880347072.0;
const D5: f64 = 701980252875.0 / 199316789632.0;
const D6: f64 = -1453857185.0 / 822651844.0;
const D7: f64 = 69997945.0 / 29380423.0;

/// The Dormand-Prince 5(4) pair (docs/model.md §11): 7 stages (6 evaluations per step),
/// 5th-order solution, 4th-order error estimate and dense output.
#[derive(Debug, Clone, Copy)]
pub struct DormandPrince;

impl Tableau for DormandPrince {
    fn stages(&self) -> usize {
        7
    }

    fn control_exponent(&self) -> f64 {
        0.2
    }

    /// 1/5, as `DOPRI5`'s starting-step routine `HINIT` (with `IORD = 5`).
    fn initial_step_exponent(&self) -> f64 {
        0.2
    }

    fn node(&self, i: usize) -> f64 {
        [0.0, C2, C3, C4, C5, 1.0][i]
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
                let [k1, k2] = k else { unreachable!() };
                for j in 0..n {
                    out[j] = y[j] + h * (A31 * k1[j] + A32 * k2[j]);
                }
            }
            3 => {
                let [k1, k2, k3] = k else { unreachable!() };
                for j in 0..n {
                    out[j] = y[j] + h * (A41 * k1[j] + A42 * k2[j] + A43 * k3[j]);
                }
            }
            4 => {
                let [k1, k2, k3, k4] = k else { unreachable!() };
                for j in 0..n {
                    out[j] = y[j] + h * (A51 * k1[j] + A52 * k2[j] + A53 * k3[j] + A54 * k4[j]);
                }
            }
            5 => {
                let [k1, k2, k3, k4, k5] = k else { unreachable!() };
                for j in 0..n {
                    out[j] = y[j] + h * (A61 * k1[j] + A62 * k2[j] + A63 * k3[j] + A64 * k4[j] + A65 * k5[j]);
                }
            }
            6 => {
                let [k1, _, k3, k4, k5, k6] = k else { unreachable!() };
                for j in 0..n {
                    out[j] = y[j] + h * (A71 * k1[j] + A73 * k3[j] + A74 * k4[j] + A75 * k5[j] + A76 * k6[j]);
                }
            }
            _ => unreachable!("Dormand-Prince has stages 0 to 6"),
        }
    }

    fn error_estimate(&self, h: f64, k: &[Vec<f64>], e: &mut [f64]) {
        let [k1, _, k3, k4, k5, k6, k7] = k else { unreachable!() };
        for j in 0..e.len() {
            e[j] = h * (E1 * k1[j] + E3 * k3[j] + E4 * k4[j] + E5 * k5[j] + E6 * k6[j] + E7 * k7[j]);
        }
    }

    fn dense_vectors(&self) -> usize {
        5
    }

    fn prepare_dense(&self, h: f64, y0: &[f64], y1: &[f64], k: &[Vec<f64>], r: &mut [Vec<f64>]) {
        let [k1, _, k3, k4, k5, k6, k7] = k else { unreachable!() };
        let [r1, r2, r3, r4, r5] = r else { unreachable!() };
        for j in 0..y0.len() {
            let ydiff = y1[j] - y0[j];
            let bspl = h * k1[j] - ydiff;
            r1[j] = y0[j];
            r2[j] = ydiff;
            r3[j] = bspl;
            r4[j] = ydiff - h * k7[j] - bspl;
            r5[j] = h * (D1 * k1[j] + D3 * k3[j] + D4 * k4[j] + D5 * k5[j] + D6 * k6[j] + D7 * k7[j]);
        }
    }

    fn dense(&self, theta: f64, r: &[Vec<f64>], out: &mut [f64]) {
        let [r1, r2, r3, r4, r5] = r else { unreachable!() };
        let th1 = 1.0 - theta;
        for j in 0..out.len() {
            out[j] = r1[j] + theta * (r2[j] + th1 * (r3[j] + theta * (r4[j] + th1 * r5[j])));
        }
    }
}

#[cfg(test)]
mod tests {
    use super::super::test_problems::{order, osc, rat, R};
    use super::super::EmbeddedRk;
    use super::*;

    fn dopri(n: usize, tol: f64) -> EmbeddedRk {
        EmbeddedRk::new(&DormandPrince, n, tol, tol)
    }

    fn fixed_run<F: FnMut(f64, &[f64], &mut [f64]) -> R>(f: &mut F, y0: &[f64], t_end: f64, steps: usize) -> Vec<f64> {
        let mut dp = dopri(y0.len(), 1e-6);
        let mut y = y0.to_vec();
        let mut t = 0.0;
        let h = t_end / steps as f64;
        for _ in 0..steps {
            dp.fixed_step(f, &mut t, &mut y, h).unwrap();
        }
        y
    }

    #[test]
    fn global_order_five() {
        // Linear oscillator over [0, 5], and nonlinear y' = -2ty² over [0, 2].
        let e = |steps| {
            let y = fixed_run(&mut osc, &[1.0, 0.0], 5.0, steps);
            ((y[0] - 5f64.cos()).powi(2) + (y[1] + 5f64.sin()).powi(2)).sqrt()
        };
        let (e1, e2, e3) = (e(20), e(40), e(80));
        let (p1, p2) = (order(e1, e2), order(e2, e3));
        eprintln!("DOPRI osc global errors {e1:e} {e2:e} {e3:e}, orders {p1:.3} {p2:.3}");
        assert!((4.5..=5.5).contains(&p2), "order {p2}");
        let er = |steps| (fixed_run(&mut rat, &[1.0], 2.0, steps)[0] - 0.2).abs();
        let (e1, e2, e3) = (er(40), er(80), er(160));
        let (q1, q2) = (order(e1, e2), order(e2, e3));
        eprintln!("DOPRI rat global errors {e1:e} {e2:e} {e3:e}, orders {q1:.3} {q2:.3}");
        assert!((4.5..=5.5).contains(&q2), "order {q2}");
    }

    #[test]
    fn dense_output_order_four() {
        // Local error of the continuous extension after one step from the exact solution:
        // O(h^(p*+1)) with p* = 4, measured at several θ.
        let exact = |t: f64| 1.0 / (1.0 + t * t);
        let t0 = 0.3;
        for &theta in &[0.25, 0.5, 0.8] {
            let local = |h: f64| {
                let mut dp = dopri(1, 1e-6);
                let mut t = t0;
                let mut y = [exact(t0)];
                dp.fixed_step(&mut rat, &mut t, &mut y, h).unwrap();
                let mut out = [0.0];
                dp.dense(theta, &mut out);
                (out[0] - exact(t0 + theta * h)).abs()
            };
            let (e1, e2, e3) = (local(0.1), local(0.05), local(0.025));
            let p = order(e2, e3) - 1.0;
            eprintln!(
                "dense θ={theta}: local errors {e1:e} {e2:e} {e3:e}, order p* = {:.3} {p:.3}",
                order(e1, e2) - 1.0
            );
            assert!(p >= 3.5, "dense order {p}");
        }
        // Global: max dense error over a fixed-step run on the oscillator (θ = 0.5 points).
        let g = |steps: usize| {
            let mut dp = dopri(2, 1e-6);
            let (mut t, mut y) = (0.0, [1.0, 0.0]);
            let h = 5.0 / steps as f64;
            let mut emax = 0.0f64;
            let mut out = [0.0; 2];
            for _ in 0..steps {
                let t_start = t;
                dp.fixed_step(&mut osc, &mut t, &mut y, h).unwrap();
                dp.dense(0.5, &mut out);
                let tm = t_start + 0.5 * h;
                emax = emax.max((out[0] - tm.cos()).abs()).max((out[1] + tm.sin()).abs());
            }
            emax
        };
        let (e1, e2) = (g(20), g(40));
        eprintln!("dense global max errors {e1:e} {e2:e}, order {:.3}", order(e1, e2));
        assert!(order(e1, e2) >= 3.5);
        // Endpoints reproduce the step exactly.
        let mut dp = dopri(2, 1e-6);
        let (mut t, mut y) = (0.0, [1.0, 0.0]);
        let y0 = y;
        dp.fixed_step(&mut osc, &mut t, &mut y, 0.3).unwrap();
        let mut out = [0.0; 2];
        dp.dense(0.0, &mut out);
        assert_eq!(out, y0);
        dp.dense(1.0, &mut out);
        for i in 0..2 {
            assert!((out[i] - y[i]).abs() <= 1e-15);
        }
    }

    /// y' = λ(y − cos t) − sin t, y(0) = 2: y = cos t + e^{λt}.
    fn prothero(lambda: f64) -> impl FnMut(f64, &[f64], &mut [f64]) -> R {
        move |t, y, d| {
            d[0] = lambda * (y[0] - t.cos()) - t.sin();
            Ok(())
        }
    }

    #[test]
    fn adaptive_tolerance_proportionality() {
        let lambda = -5.0f64;
        let t_end = 10.0f64;
        let exact = t_end.cos() + (lambda * t_end).exp();
        let mut prev_err = f64::INFINITY;
        let mut prev_steps = 0;
        for k in 3..=9 {
            let tol = 10f64.powi(-k);
            let mut dp = dopri(1, tol);
            let (mut t, mut y) = (0.0, [2.0]);
            dp.integrate(&mut prothero(lambda), &mut t, &mut y, t_end).unwrap();
            assert_eq!(t, t_end);
            let err = (y[0] - exact).abs();
            let s = dp.stats();
            eprintln!("tol {tol:e}: err {err:e} ({:.2} tol), {s:?}", err / tol);
            assert!(err < prev_err, "error not decreasing at tol {tol:e}");
            assert!(err <= 100.0 * tol, "err {err:e} > 100 tol");
            assert!(s.accepted as usize > prev_steps);
            prev_err = err;
            prev_steps = s.accepted as usize;
        }
        // Oscillator (2 states) over 4 periods.
        let mut prev_err = f64::INFINITY;
        for k in 3..=9 {
            let tol = 10f64.powi(-k);
            let mut dp = dopri(2, tol);
            let (mut t, mut y) = (0.0, [1.0, 0.0]);
            let te = 8.0 * std::f64::consts::PI;
            dp.integrate(&mut osc, &mut t, &mut y, te).unwrap();
            let err = ((y[0] - te.cos()).powi(2) + (y[1] + te.sin()).powi(2)).sqrt();
            eprintln!("osc tol {tol:e}: err {err:e} ({:.2} tol)", err / tol);
            assert!(err < prev_err);
            assert!(err <= 100.0 * tol);
            prev_err = err;
        }
    }
}

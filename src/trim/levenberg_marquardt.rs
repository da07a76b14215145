//! The default trim: Levenberg-Marquardt on the 16 scaled residuals (six body accelerations,
//! ten periodic rates) with a forward-difference Jacobian (docs/model.md §10).

use super::{converged, failure, fd_columns, residuals, Clock, TrimCondition, TrimFailure};
use crate::physics::helicopter::Helicopter;
use nalgebra::{DMatrix, DVector};

/// Solve in place from `unknowns`; returns the iterations taken.
pub(super) fn solve(
    h: &Helicopter,
    c: &TrimCondition,
    unknowns: &mut [f64; 16],
    max_iter: usize,
    evals: &mut usize,
    clock: &mut Clock,
) -> Result<usize, TrimFailure> {
    let n = 16;
    let mut r = [0.0; 16];
    let f = |u: &[f64; 16], out: &mut [f64; 16], evals: &mut usize| {
        *evals += 1;
        residuals(h, c, &u[0..6], &u[6..16], out);
    };
    f(unknowns, &mut r, evals);
    let mut mu_lm = 1e-6;
    let mut jac = DMatrix::<f64>::zeros(n, n);
    for it in 0..max_iter {
        if converged(&r) {
            return Ok(it);
        }
        if r.iter().any(|v| !v.is_finite()) {
            return Err(failure(it, &r, "non-finite residual"));
        }
        clock.tick(it, &r).map_err(|reason| failure(it, &r, reason))?;
        fd_columns(
            unknowns,
            &r,
            |u| {
                let mut o = [0.0; 16];
                f(u, &mut o, evals);
                o
            },
            |j, d| {
                for i in 0..n {
                    jac[(i, j)] = d[i];
                }
            },
        );
        let rv = DVector::from_column_slice(&r);
        let jt = jac.transpose();
        let jtj = &jt * &jac;
        let g = &jt * &rv;
        let cost = rv.norm_squared();
        let mut accepted = false;
        for _ in 0..12 {
            let mut a = jtj.clone();
            for i in 0..n {
                a[(i, i)] += mu_lm * (1.0 + jtj[(i, i)]);
            }
            let Some(delta) = a.lu().solve(&(-&g)) else {
                mu_lm *= 10.0;
                continue;
            };
            let mut trial = *unknowns;
            for i in 0..n {
                trial[i] += delta[i];
            }
            let mut rt = [0.0; 16];
            f(&trial, &mut rt, evals);
            let ct: f64 = rt.iter().map(|v| v * v).sum();
            if ct.is_finite() && ct < cost {
                *unknowns = trial;
                r = rt;
                mu_lm = (mu_lm * 0.1).max(1e-12);
                accepted = true;
                break;
            }
            mu_lm *= 10.0;
        }
        if !accepted {
            if converged(&r) {
                return Ok(it);
            }
            return Err(failure(it, &r, "no descent step found"));
        }
    }
    if converged(&r) {
        return Ok(max_iter);
    }
    Err(failure(max_iter, &r, "iteration limit"))
}

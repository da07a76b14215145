//! The paper's trim: gradient descent on `J(v) = ½ Σ (wᵢ fᵢ(v))²` over the six trim variables
//! `v` (sticks, pitch, roll), `f` the six body accelerations, with the ten periodic states `z`
//! (flap of both rotors, inflow) solved inside each iteration (docs/model.md §10).
//!
//! - Equations: the paper does not say in which units its six equations enter J; J's minimum,
//!   `F = 0`, does not depend on them, the descent's speed does. The weights `w` equilibrate
//!   the reduced Jacobian (Ruiz 2001), renewed every 20 iterations: every weighted equation is
//!   equally sensitive to the trim variables. (With g and rad/s² as units and no weights the
//!   same descent needs 1 800-9 100 iterations on the elastic aircraft, 150-2 900 on the rigid
//!   one; with the weights 34-142 and 52-364.)
//! - Inner loop: for a given `v`, Newton's method on the periodic rates `g(v, z) = 0` with the
//!   Jacobian `∂g/∂z` of the current iterate, to a scaled residual of 1e-13, far below both the
//!   trim's tolerance on them (1e-9) and the relative step of the finite differences (1e-7):
//!   `F(v) = f(v, z*(v))` is then a smooth function to the precision the descent needs.
//! - Gradient: `∇J = Gᵀ F` with the reduced Jacobian `G = ∂f/∂v − ∂f/∂z (∂g/∂z)⁻¹ ∂g/∂v`
//!   (the implicit-function theorem) from one forward-difference Jacobian of all 16 residuals at
//!   `(v, z*)`. Differencing `F` through the inner solve instead would differentiate its
//!   convergence error: a gradient that does not match the function, and a line search that
//!   finds no decrease.
//! - Descent: steepest descent in variables scaled by `G`'s column norms (a diagonal
//!   preconditioner, the direction stays the negative gradient in the scaled variables) with
//!   Barzilai-Borwein step lengths (Barzilai & Borwein 1988) and the non-monotone line search
//!   of Grippo, Lampariello & Lucidi (1986) over the last 10 costs, as Raydan (1997) globalises
//!   the method: a monotone Armijo search cuts the Barzilai-Borwein steps and falls back to
//!   classical steepest descent's zig-zag.

use super::{converged, failure, fd_columns, residuals, Clock, TrimCondition, TrimFailure};
use crate::physics::helicopter::Helicopter;
use nalgebra::{DMatrix, DVector, SMatrix, SVector};

/// The inner loop's tolerance on the scaled periodic rates.
const INNER_TOL: f64 = 1e-13;
/// Costs kept for the non-monotone line search.
const MEMORY: usize = 10;
/// Iterations between two equilibrations of the equations' weights.
const REWEIGHT: usize = 20;

/// Row weights `w` that equilibrate `G` (Ruiz 2001: alternate row and column scalings by the
/// square roots of their largest entries, 20 sweeps): each weighted equation `w_i f_i` then has
/// the same largest sensitivity to the (scaled) trim variables.
fn equilibrated_rows(g: &SMatrix<f64, 6, 6>) -> [f64; 6] {
    let mut a = *g;
    let mut w = [1.0f64; 6];
    for _ in 0..20 {
        for (i, wi) in w.iter_mut().enumerate() {
            let m = a.row(i).amax().sqrt().max(1e-300);
            *wi /= m;
            a.row_mut(i).scale_mut(1.0 / m);
        }
        for k in 0..6 {
            let m = a.column(k).amax().sqrt().max(1e-300);
            a.column_mut(k).scale_mut(1.0 / m);
        }
    }
    w
}

type Lu = nalgebra::LU<f64, nalgebra::Dyn, nalgebra::Dyn>;

/// The 16 residuals at (v, z), counted.
fn eval(h: &Helicopter, c: &TrimCondition, v: &[f64; 6], z: &[f64; 10], evals: &mut usize) -> [f64; 16] {
    let mut r = [0.0; 16];
    residuals(h, c, v, z, &mut r);
    *evals += 1;
    r
}

fn periodic_norm(r: &[f64; 16]) -> f64 {
    r[6..].iter().fold(0.0f64, |m, x| m.max(x.abs()))
}

/// `∂g/∂z` (10×10) at (v, z) by forward differences.
fn periodic_jacobian(
    h: &Helicopter,
    c: &TrimCondition,
    v: &[f64; 6],
    z: &[f64; 10],
    r: &[f64; 16],
    evals: &mut usize,
) -> DMatrix<f64> {
    let mut j = DMatrix::<f64>::zeros(10, 10);
    fd_columns(z, r, |zp| eval(h, c, v, zp, evals), |k, d| j.set_column(k, &DVector::from_column_slice(&d[6..])));
    j
}

/// Newton on the periodic states for fixed `v`, from `z`, with the LU of `∂g/∂z` kept from the
/// last iterate (refreshed once if it stops converging). Returns the residuals at the solution,
/// or `None` if the rates cannot be brought below [`INNER_TOL`].
fn solve_periodic(
    h: &Helicopter,
    c: &TrimCondition,
    v: &[f64; 6],
    z: &mut [f64; 10],
    lu: &mut Lu,
    evals: &mut usize,
) -> Option<[f64; 16]> {
    let mut r = eval(h, c, v, z, evals);
    let mut fresh = false;
    for _ in 0..50 {
        let norm = periodic_norm(&r);
        if !norm.is_finite() {
            return None;
        }
        if norm < INNER_TOL {
            return Some(r);
        }
        let d = lu.solve(&DVector::from_column_slice(&r[6..]))?;
        let mut zt = *z;
        for i in 0..10 {
            zt[i] -= d[i];
        }
        let rt = eval(h, c, v, &zt, evals);
        if periodic_norm(&rt) < 0.5 * norm {
            *z = zt;
            r = rt;
            fresh = false;
        } else if !fresh {
            // the Jacobian of an earlier point no longer serves: refresh it here
            *lu = periodic_jacobian(h, c, v, z, &r, evals).lu();
            fresh = true;
        } else if periodic_norm(&rt) < norm {
            *z = zt;
            r = rt;
        } else {
            return None;
        }
    }
    None
}

/// The gradient descent from `unknowns` (trim variables, then periodic states); returns the
/// outer iterations taken.
pub(super) fn solve(
    h: &Helicopter,
    c: &TrimCondition,
    unknowns: &mut [f64; 16],
    max_iter: usize,
    evals: &mut usize,
    clock: &mut Clock,
) -> Result<usize, TrimFailure> {
    let mut v: [f64; 6] = unknowns[0..6].try_into().unwrap();
    let mut z: [f64; 10] = unknowns[6..16].try_into().unwrap();
    // the equations' weights, renewed every REWEIGHT iterations (J changes then: the line
    // search's memory restarts with it)
    let mut weights = [1.0f64; 6];
    // the periodic states of the initial guess
    let r0 = eval(h, c, &v, &z, evals);
    let mut lu = periodic_jacobian(h, c, &v, &z, &r0, evals).lu();
    let mut r = solve_periodic(h, c, &v, &mut z, &mut lu, evals)
        .ok_or_else(|| failure(0, &r0, "the periodic states have no solution at the initial guess"))?;
    let mut history = [f64::NEG_INFINITY; MEMORY];
    let mut prev: Option<(SVector<f64, 6>, SVector<f64, 6>)> = None;
    let cost_w = |r: &[f64; 16], w: &[f64; 6]| 0.5 * r[0..6].iter().zip(w).map(|(x, w)| (w * x) * (w * x)).sum::<f64>();
    for it in 0..max_iter {
        if converged(&r) {
            unknowns[0..6].copy_from_slice(&v);
            unknowns[6..16].copy_from_slice(&z);
            return Ok(it);
        }
        clock.tick(it, &r).map_err(|reason| failure(it, &r, reason))?;
        if it % REWEIGHT != 0 {
            history[it % MEMORY] = cost_w(&r, &weights);
        }
        // the full Jacobian at (v, z*): its periodic block serves the inner loop, and the
        // reduced Jacobian G = J_vv − J_vz J_zz⁻¹ J_zv the gradient
        let mut x = [0.0; 16];
        x[..6].copy_from_slice(&v);
        x[6..].copy_from_slice(&z);
        let mut jac = SMatrix::<f64, 16, 16>::zeros();
        fd_columns(
            &x,
            &r,
            |xp| eval(h, c, xp[..6].try_into().unwrap(), xp[6..].try_into().unwrap(), evals),
            |k, d| jac.set_column(k, &SVector::<f64, 16>::from_column_slice(d)),
        );
        let jzz = DMatrix::from_fn(10, 10, |i, k| jac[(6 + i, 6 + k)]);
        lu = jzz.lu();
        let jzv = DMatrix::from_fn(10, 6, |i, k| jac[(6 + i, k)]);
        let Some(dz) = lu.solve(&jzv) else {
            return Err(failure(it, &r, "the periodic states' Jacobian is singular"));
        };
        let g = SMatrix::<f64, 6, 6>::from_fn(|i, k| {
            jac[(i, k)] - (0..10).map(|l| jac[(i, 6 + l)] * dz[(l, k)]).sum::<f64>()
        });
        if it % REWEIGHT == 0 {
            weights = equilibrated_rows(&g);
            history = [f64::NEG_INFINITY; MEMORY];
            history[it % MEMORY] = cost_w(&r, &weights);
            prev = None;
        }
        let wv = SVector::<f64, 6>::from_column_slice(&weights);
        let g = SMatrix::<f64, 6, 6>::from_fn(|i, k| g[(i, k)] * weights[i]);
        let f = SVector::<f64, 6>::from_column_slice(&r[..6]).component_mul(&wv);
        let grad = g.transpose() * f;
        // scaled variables s_k = d_k v_k with d_k the k-th column norm of G: the gradient in s
        // is grad_k / d_k, a step Δs = −α grad_s is Δv_k = −α grad_k / d_k²
        let d2 = SVector::<f64, 6>::from_fn(|k, _| g.column(k).norm_squared().max(1e-300));
        let grad_s = grad.component_div(&d2.map(f64::sqrt));
        let dir = -grad.component_div(&d2);
        let slope = grad.dot(&dir);
        if !(slope < 0.0) {
            return Err(failure(it, &r, "the gradient vanishes away from the trim"));
        }
        let vs = SVector::<f64, 6>::from_fn(|k, _| v[k]).component_mul(&d2.map(f64::sqrt));
        // Barzilai-Borwein: α = sᵀs / sᵀy in the scaled variables (1 on the first iteration:
        // a diagonal Gauss-Newton step)
        let mut alpha = match prev {
            Some((vs_prev, gs_prev)) => {
                let (s, y) = (vs - vs_prev, grad_s - gs_prev);
                let sy = s.dot(&y);
                if sy > 0.0 {
                    (s.norm_squared() / sy).clamp(1e-10, 1e10)
                } else {
                    1.0
                }
            }
            None => 1.0,
        };
        prev = Some((vs, grad_s));
        let reference = history.iter().fold(f64::NEG_INFINITY, |m, &x| m.max(x));
        let mut accepted = false;
        for _ in 0..60 {
            let mut vt = v;
            for k in 0..6 {
                vt[k] += alpha * dir[k];
            }
            let mut zt = z;
            if let Some(rt) = solve_periodic(h, c, &vt, &mut zt, &mut lu, evals) {
                if cost_w(&rt, &weights) <= reference + 1e-4 * alpha * slope {
                    v = vt;
                    z = zt;
                    r = rt;
                    accepted = true;
                    break;
                }
            }
            alpha *= 0.5;
        }
        if !accepted {
            unknowns[0..6].copy_from_slice(&v);
            unknowns[6..16].copy_from_slice(&z);
            return Err(failure(it, &r, "the line search found no decrease"));
        }
    }
    if converged(&r) {
        unknowns[0..6].copy_from_slice(&v);
        unknowns[6..16].copy_from_slice(&z);
        return Ok(max_iter);
    }
    Err(failure(max_iter, &r, "gradient descent hit its iteration limit"))
}

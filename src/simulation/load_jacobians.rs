//! The generalized blade loads linearised about the start state (docs/model.md §11): their
//! Jacobians by finite differences, and the linearised loads of the staggered predictors.

use crate::physics::controls::Sticks;
use crate::physics::helicopter::{Helicopter, StateVec, N_BLADE_MAX, N_SLOW};
use nalgebra::Vector3;

/// `∂Q/∂z`, `∂Q/∂ż` (nb × nb) and `∂Q/∂y` (nb × N_SLOW, y the slow states) of the generalized
/// blade loads Q, row-major, `nb` the blade degrees of freedom (docs/model.md §11).
#[derive(Debug, Clone)]
pub(super) struct LoadJacobians {
    pub(super) nb: usize,
    pub(super) kx: [f64; N_BLADE_MAX * N_BLADE_MAX],
    pub(super) cx: [f64; N_BLADE_MAX * N_BLADE_MAX],
    pub(super) fy: [f64; N_BLADE_MAX * N_SLOW],
}

impl LoadJacobians {
    /// All zero, for `nb` blade degrees of freedom.
    pub(super) fn zero(nb: usize) -> Self {
        LoadJacobians {
            nb,
            kx: [0.0; N_BLADE_MAX * N_BLADE_MAX],
            cx: [0.0; N_BLADE_MAX * N_BLADE_MAX],
            fy: [0.0; N_BLADE_MAX * N_SLOW],
        }
    }

    /// The Jacobians at the state `x` by forward differences (docs/model.md §11), the step
    /// `1e-6 (1 + |x_j|)`, ten times that for the flap rates.
    pub(super) fn at(heli: &Helicopter, x: &StateVec, sticks: &Sticks, wind: &Vector3<f64>, shear: bool) -> Self {
        let lay = heli.layout;
        let nb = lay.n_blade();
        let base = heli.blade_loads_at(x, sticks, wind, shear);
        let column = |slot: usize, out: &mut [f64], stride: usize, col: usize, scale: f64| {
            let mut xp = *x;
            let d = 1e-6 * (1.0 + xp[slot].abs()) * scale;
            xp[slot] += d;
            let q = heli.blade_loads_at(&xp, sticks, wind, shear);
            for i in 0..nb {
                out[i * stride + col] = (q[i] - base[i]) / d;
            }
        };
        let mut jac = LoadJacobians::zero(nb);
        for j in 0..nb {
            column(lay.blade_q(j), &mut jac.kx, nb, j, 1.0);
            column(lay.blade_qd(j), &mut jac.cx, nb, j, 10.0);
        }
        for j in 0..N_SLOW {
            column(j, &mut jac.fy, N_SLOW, j, 1.0);
        }
        jac
    }
}

/// The generalized blade loads linearised about a point (t0; z0, y0) where they are `q0`:
/// `Q(z, ż, y) = q0 + ∂Q/∂z (z − z0) + ∂Q/∂ż (ż − ż0) + ∂Q/∂y (y − y0)` (docs/model.md §11).
/// Plus, if known, a defect `d (τ/h)²` (τ = t − t0), the curvature the last step of length h
/// showed.
pub(super) struct LinearLoads<'a> {
    pub(super) q0: [f64; N_BLADE_MAX],
    pub(super) z0: [f64; 2 * N_BLADE_MAX],
    pub(super) y0: [f64; N_SLOW],
    pub(super) t0: f64,
    /// The defect `d` and `1/h²`.
    pub(super) defect: Option<([f64; N_BLADE_MAX], f64)>,
    pub(super) jac: &'a LoadJacobians,
}

impl LinearLoads<'_> {
    /// The linearised loads at (z, ż, y), without the defect term.
    pub(super) fn linear(&self, zq: &[f64], zv: &[f64], y: &[f64; N_SLOW], f: &mut [f64]) {
        let j = self.jac;
        let nb = j.nb;
        for i in 0..nb {
            let mut v = self.q0[i];
            for k in 0..nb {
                v += j.kx[i * nb + k] * (zq[k] - self.z0[k]) + j.cx[i * nb + k] * (zv[k] - self.z0[nb + k]);
            }
            for k in 0..N_SLOW {
                v += j.fy[i * N_SLOW + k] * (y[k] - self.y0[k]);
            }
            f[i] = v;
        }
    }

    /// The linearised loads at (t; z, ż, y), with the defect term.
    pub(super) fn eval(&self, t: f64, zq: &[f64], zv: &[f64], y: &[f64; N_SLOW], f: &mut [f64]) {
        self.linear(zq, zv, y, f);
        if let Some((d, inv_h2)) = self.defect {
            let tau = t - self.t0;
            for i in 0..self.jac.nb {
                f[i] += d[i] * tau * tau * inv_h2;
            }
        }
    }
}

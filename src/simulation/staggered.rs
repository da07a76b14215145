//! The staggered schemes (docs/model.md §11): Newmark-β on the blade modal system, an adaptive
//! embedded Runge-Kutta pair on the slow states, and what passes between them.

use super::blade_newmark::BladeNewmark;
use super::evaluation::{blade_acceleration, finite, step_error, CachedEval};
use super::load_jacobians::{LinearLoads, LoadJacobians};
use crate::integrate::EmbeddedRk;
use crate::physics::controls::Sticks;
use crate::physics::helicopter::{Eval, Helicopter, Layout, StateVec, N_BLADE_MAX, N_SLOW, N_STATES};
use crate::vocabulary::{Inputs, ModelError};
use nalgebra::Vector3;

/// Largest number of Newmark sub-steps per Runge-Kutta step (the nodes are preallocated).
pub(super) const MAX_SUBSTEPS: usize = 256;

/// What the staggered schemes' predictors carry from one step to the next; dropped at every
/// input change, at the shear onset and on reset (docs/model.md §11).
#[derive(Debug, Clone, Copy, Default)]
pub(super) struct StepHistory {
    /// The slow-state derivative at the start of the last step and its time.
    pub(super) k1: Option<(f64, [f64; N_SLOW])>,
    /// Integrator 2's linearised-load defect at the end of the last step (true minus linearised
    /// generalized loads) and that step's length.
    pub(super) defect: Option<(f64, [f64; N_BLADE_MAX])>,
}

/// The parts of a [`Simulation`](super::Simulation) the staggered schemes work on
/// (docs/model.md §11).
pub(super) struct Staggered<'a> {
    pub(super) heli: &'a Helicopter,
    pub(super) newmark: &'a mut BladeNewmark,
    pub(super) nodes: &'a mut Vec<BladeNode>,
    pub(super) t: &'a mut f64,
    pub(super) x: &'a mut StateVec,
    pub(super) blade_acc: &'a mut [f64; N_BLADE_MAX],
    pub(super) last_eval: &'a mut Option<CachedEval>,
    pub(super) jac: &'a LoadJacobians,
    pub(super) history: &'a mut StepHistory,
    pub(super) inputs: Inputs,
    pub(super) sticks: Sticks,
    pub(super) wind: Vector3<f64>,
    pub(super) shear: bool,
    pub(super) max_sub: f64,
}

impl Staggered<'_> {
    /// The model at the start of a step: the evaluation that ended the last step (or set the
    /// inputs), else a new one. Its slow-state derivative becomes the pair's first stage.
    fn model_at_start(&self, rk: &mut EmbeddedRk) -> Result<(Eval, [f64; N_SLOW]), ModelError> {
        let t0 = *self.t;
        let e0 = match self.last_eval.as_ref() {
            Some(c) if c.matches(t0, self.x, &self.inputs, self.shear) => c.e,
            _ => self.heli.eval_shear(t0, self.x, &self.sticks, &self.wind, self.shear),
        };
        finite(&e0.dx, t0)?;
        let k1: [f64; N_SLOW] = e0.dx[..N_SLOW].try_into().unwrap();
        rk.set_first_stage(t0, &self.x[..N_SLOW], &k1);
        Ok((e0, k1))
    }

    /// The model at the new point: the next step's first stage (dropped if not finite) and
    /// the outputs.
    fn model_at_end(&self, rk: &mut EmbeddedRk) -> Eval {
        let e = self.heli.eval_shear(*self.t, self.x, &self.sticks, &self.wind, self.shear);
        if finite(&e.dx, *self.t).is_ok() {
            rk.set_first_stage(*self.t, &self.x[..N_SLOW], &e.dx[..N_SLOW]);
        } else {
            rk.invalidate();
        }
        e
    }

    /// Integrator 0, the iterated staggered scheme (docs/model.md §11; its steps (1)-(5) are
    /// marked below), from the current time to `t_end`; `dp` is Dormand-Prince 5(4).
    pub(super) fn run_iterated(&mut self, dp: &mut EmbeddedRk, t_end: f64) -> Result<(), ModelError> {
        let eps = 1e-12 * t_end.abs().max(1.0);
        let max_sub = self.max_sub;
        let (heli, sticks, wind, shear, inputs) = (self.heli, self.sticks, self.wind, self.shear, self.inputs);
        let loads = NewmarkLoads::Model { heli, sticks: &sticks, wind: &wind, shear };
        while t_end - *self.t > eps {
            let mut h = dp.proposed_step();
            if !(h > 0.0) {
                h = (max_sub * 4.0).min(dp.h_max);
            }
            h = h.min(dp.h_max);
            // the same landing rule as the Dormand-Prince step (no sliver below 1 % of a step)
            if *self.t + h * 1.01 >= t_end {
                h = t_end - *self.t;
            }
            let t0 = *self.t;
            let y0: [f64; N_SLOW] = self.x[..N_SLOW].try_into().unwrap();
            let (z0, a0) = (blade_part(heli.layout, self.x), *self.blade_acc);
            let (e0, k1) = self.model_at_start(dp)?;
            // (1) predictor: Newmark with the loads linearised about the start and the slow
            // states extrapolated along their first stage (no model evaluation; the corrector
            // below uses the model's loads)
            let extrapolated = |tt: f64, ys: &mut [f64; N_SLOW]| {
                let d = tt - t0;
                for i in 0..N_SLOW {
                    ys[i] = y0[i] + d * k1[i];
                }
            };
            let predictor = LinearLoads { q0: heli.blade_loads(&e0), z0, y0, t0, defect: None, jac: self.jac };
            let predictor = NewmarkLoads::Linear(&predictor);
            run_newmark(heli.layout, self.newmark, self.nodes, t0, h, max_sub, &extrapolated, z0, a0, &predictor)?;
            // (2) Dormand-Prince, adaptive, on the slow states (its first stage k1 is kept for
            // the repetition (4))
            let mut y = y0;
            let mut t = t0;
            let taken = {
                let mut f = slow_rhs(heli, self.nodes, t0, t0 + h, &sticks, &wind, shear, None);
                dp.step(&mut f, &mut t, &mut y, t_end).map_err(step_error)?
            };
            let mut z1 = z0;
            let mut a1 = a0;
            // the blade states the Dormand-Prince step was computed with, at its end
            let mut z_used = [0.0; N_STATES];
            interpolate_nodes(heli.layout, self.nodes, t0, t0 + h, t0 + taken, &mut z_used);
            let z_used = blade_part(heli.layout, &z_used);
            let nb = heli.layout.n_blade();
            for pass in 0..2 {
                // (3)/(5) corrector over the step taken
                {
                    let dense = |tt: f64, ys: &mut [f64; N_SLOW]| {
                        let theta = if taken > 0.0 { ((tt - t0) / taken).clamp(0.0, 1.0) } else { 1.0 };
                        dp.dense(theta, ys);
                    };
                    (z1, a1) =
                        run_newmark(heli.layout, self.newmark, self.nodes, t0, taken, max_sub, &dense, z0, a0, &loads)?;
                }
                if pass == 1 {
                    break;
                }
                // converged when the corrected blade states agree with the ones the step used
                let (rt, at) = (dp.rtol, dp.atol);
                let err = (0..2 * nb).map(|i| (z1[i] - z_used[i]).abs() / (at + rt * z1[i].abs())).fold(0.0, f64::max);
                if err <= 1.0 {
                    break;
                }
                // (4) the same step again with the corrected blade states
                y = y0;
                let mut tt = t0;
                let mut f = slow_rhs(heli, self.nodes, t0, t0 + taken, &sticks, &wind, shear, None);
                dp.set_first_stage(t0, &y0, &k1);
                dp.fixed_step(&mut f, &mut tt, &mut y, taken).map_err(step_error)?;
            }
            *self.t = if (t0 + taken - t_end).abs() <= eps { t_end } else { t0 + taken };
            self.x[..N_SLOW].copy_from_slice(&y);
            set_blade_part(heli.layout, self.x, &z1);
            *self.blade_acc = a1;
            // the derivative at the new point: the next step's first stage (its blade states at
            // the start are exactly z1) and, at t_end, the outputs
            let e = self.model_at_end(dp);
            *self.last_eval = Some(CachedEval { t: *self.t, x: *self.x, inputs, shear, e });
        }
        *self.t = t_end;
        Ok(())
    }

    /// Integrator 2, Newmark with the loads linearised within the step (docs/model.md §11; its
    /// steps (1)-(2) are marked below), from the current time to `t_end`; `rk` is
    /// Bogacki-Shampine 3(2).
    pub(super) fn run_linearised(&mut self, rk: &mut EmbeddedRk, t_end: f64) -> Result<(), ModelError> {
        let eps = 1e-12 * t_end.abs().max(1.0);
        let max_sub = self.max_sub;
        let (heli, sticks, wind, shear, inputs) = (self.heli, self.sticks, self.wind, self.shear, self.inputs);
        while t_end - *self.t > eps {
            let mut h = rk.proposed_step();
            if !(h > 0.0) {
                h = max_sub * 4.0;
            }
            h = h.min(rk.h_max);
            // the step the Runge-Kutta step will try (its proposal and landing rule: no sliver
            // below 1 % of a step)
            rk.set_proposed_step(h);
            let t0 = *self.t;
            let t1 = if 1.01 * h >= t_end - t0 { t_end } else { t0 + h };
            let y0: [f64; N_SLOW] = self.x[..N_SLOW].try_into().unwrap();
            let (z0, a0) = (blade_part(heli.layout, self.x), *self.blade_acc);
            let (e0, k1) = self.model_at_start(rk)?;
            // the loads' curvature along the trajectory, which the linearisation misses: the last
            // step's end defect, growing as τ² (none after a restart)
            let defect = match self.history.defect.as_ref() {
                Some((hp, d)) if *hp > 0.0 => Some((*d, 1.0 / (hp * hp))),
                _ => None,
            };
            let lin = LinearLoads { q0: heli.blade_loads(&e0), z0, y0, t0, defect, jac: self.jac };
            let loads = NewmarkLoads::Linear(&lin);
            // (1) Newmark over [t0, t1] with the slow states extrapolated along the Taylor
            // polynomial y0 + τ k1 + τ²/2 ÿ, the curvature ÿ from the first stages of this step
            // and the last (none after a restart)
            let mut curv = [0.0; N_SLOW];
            if let Some((tp, kp)) = self.history.k1.as_ref() {
                if *tp < t0 {
                    for i in 0..N_SLOW {
                        curv[i] = (k1[i] - kp[i]) / (t0 - tp);
                    }
                }
            }
            self.history.k1 = Some((t0, k1));
            let extrapolated = |tt: f64, ys: &mut [f64; N_SLOW]| {
                let d = tt - t0;
                for i in 0..N_SLOW {
                    ys[i] = y0[i] + d * (k1[i] + 0.5 * d * curv[i]);
                }
            };
            let (mut z1, mut a1) = run_newmark(
                heli.layout,
                self.newmark,
                self.nodes,
                t0,
                t1 - t0,
                max_sub,
                &extrapolated,
                z0,
                a0,
                &loads,
            )?;
            // (2) the adaptive step on the slow states
            let mut y = y0;
            let mut t = t0;
            let mut last: Option<(f64, StateVec, Eval)> = None;
            let taken = {
                let mut f = slow_rhs(heli, self.nodes, t0, t1, &sticks, &wind, shear, Some(&mut last));
                rk.step(&mut f, &mut t, &mut y, t_end).map_err(step_error)?
            };
            *self.t = t;
            self.x[..N_SLOW].copy_from_slice(&y);
            let end = if t.to_bits() == t1.to_bits() {
                // the last stage is f(t1, y1, z1)
                set_blade_part(heli.layout, self.x, &z1);
                let (te, xe, e) = last.expect("a step evaluates the model");
                debug_assert!(te == t && xe == *self.x);
                e
            } else {
                // shortened by the error control: Newmark again over the step taken, with the
                // slow states of the dense output
                let dense = |tt: f64, ys: &mut [f64; N_SLOW]| {
                    let theta = if taken > 0.0 { ((tt - t0) / taken).clamp(0.0, 1.0) } else { 1.0 };
                    rk.dense(theta, ys);
                };
                (z1, a1) =
                    run_newmark(heli.layout, self.newmark, self.nodes, t0, taken, max_sub, &dense, z0, a0, &loads)?;
                set_blade_part(heli.layout, self.x, &z1);
                self.model_at_end(rk)
            };
            // the linearisation's error at the new point, for the next step
            {
                let nb = heli.layout.n_blade();
                let mut ql = [0.0; N_BLADE_MAX];
                let ys: [f64; N_SLOW] = self.x[..N_SLOW].try_into().unwrap();
                let z = blade_part(heli.layout, self.x);
                lin.linear(&z[..nb], &z[nb..2 * nb], &ys, &mut ql);
                let qt = heli.blade_loads(&end);
                let mut d = [0.0; N_BLADE_MAX];
                for i in 0..nb {
                    d[i] = qt[i] - ql[i];
                }
                self.history.defect = if d.iter().all(|v| v.is_finite()) { Some((*self.t - t0, d)) } else { None };
            }
            // Newmark continues from the true blade accelerations at the new point
            *self.blade_acc = if end.dx.iter().all(|v| v.is_finite()) { blade_acceleration(heli, &end) } else { a1 };
            *self.last_eval = Some(CachedEval { t: *self.t, x: *self.x, inputs, shear, e: end });
        }
        *self.t = t_end;
        Ok(())
    }
}

/// Where Newmark's generalized loads come from: the model (each load evaluation computes both
/// rotors at the slow states given), or its linearisation about the step's start.
enum NewmarkLoads<'a> {
    Model { heli: &'a Helicopter, sticks: &'a Sticks, wind: &'a Vector3<f64>, shear: bool },
    Linear(&'a LinearLoads<'a>),
}

/// The blade states (z, ż) in Newmark's order: `n_blade` coordinates, then their rates.
pub(super) type BladeNode = [f64; 2 * N_BLADE_MAX];

/// The blade states of `x` in Newmark's order ([`Layout::blade_q`], [`Layout::blade_qd`]).
pub(super) fn blade_part(lay: Layout, x: &StateVec) -> BladeNode {
    let nb = lay.n_blade();
    let mut z = [0.0; 2 * N_BLADE_MAX];
    for k in 0..nb {
        z[k] = x[lay.blade_q(k)];
        z[nb + k] = x[lay.blade_qd(k)];
    }
    z
}
/// The inverse of [`blade_part`].
pub(super) fn set_blade_part(lay: Layout, x: &mut StateVec, z: &BladeNode) {
    let nb = lay.n_blade();
    set_blade_states(lay, x, &z[..nb], &z[nb..2 * nb]);
}
/// Blade coordinates `q` and rates `qd` (Newmark's order) into the state.
fn set_blade_states(lay: Layout, x: &mut StateVec, q: &[f64], qd: &[f64]) {
    for k in 0..lay.n_blade() {
        x[lay.blade_q(k)] = q[k];
        x[lay.blade_qd(k)] = qd[k];
    }
}

/// Hermite-cubic interpolation of the blade states (z, ż) recorded at `nodes` (uniform sub-steps
/// over [t0, t1]) at time t, written into the blade part of x; exactly the last node for t ≥ t1.
fn interpolate_nodes(lay: Layout, nodes: &[BladeNode], t0: f64, t1: f64, t: f64, x: &mut StateVec) {
    let n = nodes.len() - 1;
    let h = t1 - t0;
    if n == 0 || h <= 0.0 {
        set_blade_part(lay, x, &nodes[0]);
        return;
    }
    if t >= t1 {
        set_blade_part(lay, x, &nodes[n]);
        return;
    }
    let nb = lay.n_blade();
    let hs = h / n as f64;
    let s = ((t - t0) / hs).clamp(0.0, n as f64);
    let k = (s as usize).min(n - 1);
    let th = s - k as f64;
    let (a, b) = (&nodes[k], &nodes[k + 1]);
    let h00 = 2.0 * th.powi(3) - 3.0 * th * th + 1.0;
    let h10 = th.powi(3) - 2.0 * th * th + th;
    let h01 = -2.0 * th.powi(3) + 3.0 * th * th;
    let h11 = th.powi(3) - th * th;
    let d00 = (6.0 * th * th - 6.0 * th) / hs;
    let d10 = 3.0 * th * th - 4.0 * th + 1.0;
    let d01 = (-6.0 * th * th + 6.0 * th) / hs;
    let d11 = 3.0 * th * th - 2.0 * th;
    for i in 0..nb {
        // velocities' own derivative (acceleration) is not stored: interpolate ż linearly in
        // between through the Hermite derivative of z, consistent to second order
        let z = h00 * a[i] + h10 * hs * a[nb + i] + h01 * b[i] + h11 * hs * b[nb + i];
        let zd = d00 * a[i] + d10 * a[nb + i] + d01 * b[i] + d11 * b[nb + i];
        x[lay.blade_q(i)] = z;
        x[lay.blade_qd(i)] = zd;
    }
}

/// The right-hand side of the slow states with the blade states interpolated from `nodes`
/// (recorded over [t0, t1]); the last evaluation (time, full state, evaluation) is kept in `last`
/// if given.
#[allow(clippy::too_many_arguments, clippy::type_complexity)]
fn slow_rhs<'a>(
    heli: &'a Helicopter,
    nodes: &'a [BladeNode],
    t0: f64,
    t1: f64,
    sticks: &'a Sticks,
    wind: &'a Vector3<f64>,
    shear: bool,
    mut last: Option<&'a mut Option<(f64, StateVec, Eval)>>,
) -> impl FnMut(f64, &[f64], &mut [f64]) -> Result<(), ModelError> + 'a {
    move |tt: f64, ys: &[f64], dy: &mut [f64]| {
        let mut x = [0.0; N_STATES];
        x[..N_SLOW].copy_from_slice(ys);
        interpolate_nodes(heli.layout, nodes, t0, t1, tt, &mut x);
        let e = heli.eval_shear(tt, &x, sticks, wind, shear);
        dy.copy_from_slice(&e.dx[..N_SLOW]);
        if let Some(l) = last.as_deref_mut() {
            *l = Some((tt, x, e));
        }
        finite(&e.dx, tt)
    }
}

#[allow(clippy::too_many_arguments)]
/// Newmark over [t0, t0 + h] in equal sub-steps of at most `max_sub`, recording the nodes.
fn run_newmark(
    lay: Layout,
    nm: &mut BladeNewmark,
    nodes: &mut Vec<BladeNode>,
    t0: f64,
    h: f64,
    max_sub: f64,
    slow: &dyn Fn(f64, &mut [f64; N_SLOW]),
    z0: BladeNode,
    a0: [f64; N_BLADE_MAX],
    loads: &NewmarkLoads,
) -> Result<(BladeNode, [f64; N_BLADE_MAX]), ModelError> {
    nodes.clear();
    nodes.push(z0);
    let nb = lay.n_blade();
    let (mut q, mut qd) = ([0.0; N_BLADE_MAX], [0.0; N_BLADE_MAX]);
    q[..nb].copy_from_slice(&z0[..nb]);
    qd[..nb].copy_from_slice(&z0[nb..2 * nb]);
    let mut a = a0;
    // sub-steps of at most max_sub (1 + 1e-6): the factor keeps the 2⁻³⁰ s time grid (1e-7 of
    // a 0.01 s step) and ulp-level changes of h from changing their number
    let n_sub = ((h / max_sub * (1.0 - 1e-6)).ceil() as usize).clamp(1, MAX_SUBSTEPS);
    let hs = h / n_sub as f64;
    let mut load = |t: f64, zq: &[f64], zv: &[f64], f: &mut [f64]| -> Result<(), ModelError> {
        let mut ys = [0.0; N_SLOW];
        slow(t, &mut ys);
        match loads {
            NewmarkLoads::Linear(l) => l.eval(t, zq, zv, &ys, f),
            NewmarkLoads::Model { heli, sticks, wind, shear } => {
                let mut x = [0.0; N_STATES];
                x[..N_SLOW].copy_from_slice(&ys);
                set_blade_states(lay, &mut x, zq, zv);
                f.copy_from_slice(&heli.blade_loads_at(&x, sticks, wind, *shear)[..nb]);
            }
        }
        if f.iter().all(|v| v.is_finite()) {
            Ok(())
        } else {
            Err(ModelError::Integration(format!("non-finite blade load at t = {t}")))
        }
    };
    for k in 0..n_sub {
        let t = t0 + k as f64 * hs;
        nm.step(&mut load, t, hs, &mut q[..nb], &mut qd[..nb], &mut a[..nb])?;
        if nm.last_singular() || !q.iter().chain(&qd).all(|v| v.is_finite()) {
            return Err(ModelError::Integration(format!("Newmark step failed at t = {t}")));
        }
        let mut node = [0.0; 2 * N_BLADE_MAX];
        node[..nb].copy_from_slice(&q[..nb]);
        node[nb..2 * nb].copy_from_slice(&qd[..nb]);
        nodes.push(node);
    }
    let mut z = [0.0; 2 * N_BLADE_MAX];
    z[..nb].copy_from_slice(&q[..nb]);
    z[nb..2 * nb].copy_from_slice(&qd[..nb]);
    Ok((z, a))
}

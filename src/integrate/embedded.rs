//! The driver of an explicit embedded Runge-Kutta pair with FSAL (docs/model.md §11): step-size
//! control, the initial step, landing on an end time, the first stage carried from step to step,
//! the statistics. A pair plugs in through [`Tableau`]: its stage points, its error estimate and
//! its dense output.
//!
//! Error norm: `err = sqrt( (1/n) Σ (e_i / sc_i)² )`, `sc_i = atol + rtol·max(|y_i|, |y_new_i|)`,
//! `e` the pair's local error estimate. A step is accepted if `err ≤ 1`. New step
//! `h_new = h·clamp(0.9·err^(−1/(q+1)), 0.2, 5)`, q the order of the estimate; after a rejection
//! in the same step the step may not grow. Initial step: the heuristic of Hairer-Nørsett-Wanner
//! (*Solving Ordinary Differential Equations I*, 2nd ed., Springer 1993, §II.4, "Starting step
//! size").

use core::fmt;

/// Error of an [`EmbeddedRk`] (docs/model.md §11).
#[derive(Debug, Clone, PartialEq)]
pub enum StepError<E> {
    /// The right-hand side returned an error; the state is left at the last accepted point.
    Model(E),
    /// Step-size control (or non-finite trial values) drove the step below its smallest size
    /// (`max(1e-12 s, 16 ε |t|)`) at `t`.
    StepTooSmall { t: f64 },
    /// The state or its derivative at the (accepted) point `t` is not finite; no step size
    /// can cure this.
    NonFinite { t: f64 },
    /// The right-hand-side evaluations reached [`EmbeddedRk::evaluation_limit`] at `t` (the
    /// bounded work of one call, set by the caller).
    Budget { t: f64, limit: u64 },
}

impl<E: fmt::Display> fmt::Display for StepError<E> {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            StepError::Model(e) => write!(f, "model error: {e}"),
            StepError::StepTooSmall { t } => write!(f, "step size below h_min at t = {t}"),
            StepError::NonFinite { t } => write!(f, "non-finite state or derivative at t = {t}"),
            StepError::Budget { t, limit } => {
                write!(f, "the work budget of {limit} right-hand-side evaluations was used up at t = {t}")
            }
        }
    }
}

impl<E: fmt::Debug + fmt::Display> std::error::Error for StepError<E> {}

/// Safety factor of the step-size controller.
const SAFETY: f64 = 0.9;
/// Smallest step-change factor.
const FAC_MIN: f64 = 0.2;
/// Largest step-change factor.
const FAC_MAX: f64 = 5.0;
/// Smallest step reachable by rejections before [`StepError::StepTooSmall`] (the final step,
/// shortened to land on `t_end`, may be shorter).
const H_MIN: f64 = 1e-12;

/// The coefficients of an explicit embedded Runge-Kutta pair whose last stage is the derivative
/// at the new point (FSAL: "first same as last"), and its dense output (docs/model.md §11).
///
/// Stages are numbered from 0: stage 0 is `k₀ = f(t, y)` (the last step's final stage), stages
/// `1 ..= s − 2` are evaluated at `(t + c_i h, y + h Σ_{j<i} a_ij k_j)`, and the point of stage
/// `s − 1` is the new solution `y_new`, where the final stage `f(t + h, y_new)` is evaluated.
pub trait Tableau: fmt::Debug + Sync {
    /// Number of stages s, the first and the final (FSAL) one included.
    fn stages(&self) -> usize;
    /// Exponent `1/(q + 1)` of the step-size controller, q the order of the error estimate.
    fn control_exponent(&self) -> f64;
    /// Exponent of the initial-step estimate `h₁ = (0.01 / max(d₁, d₂))^exponent`
    /// (Hairer-Nørsett-Wanner §II.4).
    fn initial_step_exponent(&self) -> f64;
    /// The node `c_i` of an intermediate stage `i` (`1 ≤ i ≤ s − 2`).
    fn node(&self, i: usize) -> f64;
    /// The point of stage `i` (`1 ≤ i ≤ s − 1`) into `out`: `y + h Σ_{j<i} a_ij k_j`; `k` holds
    /// the stages `0 .. i`. Stage `s − 1`'s point is the propagated solution `y_new`.
    fn stage_point(&self, i: usize, h: f64, y: &[f64], k: &[Vec<f64>], out: &mut [f64]);
    /// The local error estimate `e = h Σ (b_j − b̂_j) k_j` over all s stages.
    fn error_estimate(&self, h: f64, k: &[Vec<f64>], e: &mut [f64]);
    /// Number of vectors the dense output keeps.
    fn dense_vectors(&self) -> usize;
    /// Store the dense output of the accepted step `y0 → y1` of size `h` (stages `k`) in `r`.
    fn prepare_dense(&self, h: f64, y0: &[f64], y1: &[f64], k: &[Vec<f64>], r: &mut [Vec<f64>]);
    /// `out = y(t₀ + θ h)` from the vectors `r` of [`prepare_dense`](Self::prepare_dense),
    /// `θ ∈ [0, 1]`.
    fn dense(&self, theta: f64, r: &[Vec<f64>], out: &mut [f64]);
}

/// Counters of an [`EmbeddedRk`] (docs/model.md §11).
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct RkStats {
    /// Accepted steps.
    pub accepted: u64,
    /// Rejected trial steps (error too large or non-finite stage values).
    pub rejected: u64,
    /// Right-hand-side evaluations (including the initial-step heuristic).
    pub evaluations: u64,
}

/// Where the first stage `k₀ = f(t, y)` was evaluated, if it is valid.
#[derive(Debug, Clone)]
struct FsalPoint {
    valid: bool,
    t: f64,
    y: Vec<f64>,
}

impl FsalPoint {
    fn new(n: usize) -> Self {
        FsalPoint { valid: false, t: f64::NAN, y: vec![0.0; n] }
    }

    /// `k₀` now holds f(t, y).
    fn at(&mut self, t: f64, y: &[f64]) {
        self.y.copy_from_slice(y);
        self.t = t;
        self.valid = true;
    }

    /// Whether `k₀` holds f(t, y) (same `t`, bitwise same `y`).
    fn is_at(&self, t: f64, y: &[f64]) -> bool {
        self.valid && self.t == t && self.y[..] == y[..]
    }
}

/// Outcome of one trial step.
enum Trial {
    /// Finite stages; the error norm.
    Done(f64),
    /// Some stage derivative, the new state or the error estimate was not finite.
    NonFinite,
}

/// An adaptive explicit embedded Runge-Kutta integrator with FSAL and dense output
/// (docs/model.md §11), the pair given by its [`Tableau`].
///
/// It keeps its step-size proposal across calls and lands exactly on the end time it is given.
/// Only forward integration is supported. All work buffers are allocated in
/// [`new`](Self::new); the stepping functions never allocate.
#[derive(Debug, Clone)]
pub struct EmbeddedRk {
    /// Relative tolerance.
    pub rtol: f64,
    /// Absolute tolerance.
    pub atol: f64,
    /// Largest step (default `+∞`).
    pub h_max: f64,
    /// The value of [`RkStats::evaluations`] at which a step stops with [`StepError::Budget`]
    /// before its next trial (default `u64::MAX`: no limit). Results are unchanged while the
    /// limit is not reached.
    pub evaluation_limit: u64,

    tableau: &'static dyn Tableau,
    n: usize,
    /// Step proposal for the next step; 0 means "none, use the initial-step heuristic".
    h_prop: f64,
    fsal: FsalPoint,
    /// The stages; `k[0]` is the first stage, valid where `fsal` says.
    k: Vec<Vec<f64>>,
    y_stage: Vec<f64>,
    y_new: Vec<f64>,
    /// The local error estimate of the last trial.
    err: Vec<f64>,
    /// The dense output of the last accepted step.
    dense: Vec<Vec<f64>>,
    stats: RkStats,
}

impl EmbeddedRk {
    /// An integrator of the pair `tableau` for `n` states (docs/model.md §11).
    pub fn new(tableau: &'static dyn Tableau, n: usize, rtol: f64, atol: f64) -> Self {
        let z = || vec![0.0; n];
        EmbeddedRk {
            rtol,
            atol,
            h_max: f64::INFINITY,
            evaluation_limit: u64::MAX,
            tableau,
            n,
            h_prop: 0.0,
            fsal: FsalPoint::new(n),
            k: (0..tableau.stages()).map(|_| z()).collect(),
            y_stage: z(),
            y_new: z(),
            err: z(),
            dense: (0..tableau.dense_vectors()).map(|_| z()).collect(),
            stats: RkStats::default(),
        }
    }

    /// Integrate `y` from `*t` to `t_end`, landing exactly on `t_end` (docs/model.md §11).
    ///
    /// The final step is shortened to land on `t_end` (or stretched by at most 1 % to avoid a
    /// sliver); a shortened landing step does not overwrite the step proposal kept for the next
    /// call. If `|t_end − t| ≤ 1e-12·max(1, |t|)` nothing is integrated and `*t = t_end`. If
    /// `t_end` lies further behind `t`, nothing happens. On `Err`, `y` and `t` are left at the
    /// last accepted point.
    pub fn integrate<E, F>(&mut self, f: &mut F, t: &mut f64, y: &mut [f64], t_end: f64) -> Result<(), StepError<E>>
    where
        F: FnMut(f64, &[f64], &mut [f64]) -> Result<(), E>,
    {
        loop {
            let tiny = 1e-12 * t.abs().max(1.0);
            let rem = t_end - *t;
            if rem.abs() <= tiny {
                *t = t_end;
                return Ok(());
            }
            if rem < 0.0 {
                return Ok(());
            }
            self.step(f, t, y, t_end)?;
        }
    }

    /// Take one adaptive (accepted) step from `(*t, y)` not beyond `t_end` and return the step
    /// size taken (docs/model.md §11). Rejected trials are retried internally. The landing rule
    /// of [`integrate`](Self::integrate). Keeps the final stage as the next first stage;
    /// afterwards [`dense`](Self::dense) interpolates on that step. Returns `Ok(0.0)` without
    /// doing anything if `t_end ≤ *t`.
    pub fn step<E, F>(&mut self, f: &mut F, t: &mut f64, y: &mut [f64], t_end: f64) -> Result<f64, StepError<E>>
    where
        F: FnMut(f64, &[f64], &mut [f64]) -> Result<(), E>,
    {
        assert_eq!(y.len(), self.n, "state length");
        let t0 = *t;
        let rem = t_end - t0;
        if !(rem > 0.0) {
            return Ok(0.0);
        }
        self.ensure_first_stage(f, t0, y)?;
        if !(self.h_prop > 0.0 && self.h_prop.is_finite()) {
            self.h_prop = self.initial_step(f, t0, y)?;
        }
        let h_min = H_MIN.max(16.0 * f64::EPSILON * t0.abs());
        let alpha = self.tableau.control_exponent();
        let mut rejected_before = false;
        loop {
            let p = self.h_prop.min(self.h_max);
            let (h, landing) = if 1.01 * p >= rem { (rem, true) } else { (p, false) };
            let shortened = landing && rem < p;
            let t_new = if landing { t_end } else { t0 + h };
            match self.trial(f, t0, y, h, t_new)? {
                Trial::Done(err) if err <= 1.0 => {
                    self.stats.accepted += 1;
                    if !shortened {
                        let mut fac = if err == 0.0 { FAC_MAX } else { SAFETY * err.powf(-alpha) };
                        fac = fac.clamp(FAC_MIN, FAC_MAX);
                        if rejected_before {
                            fac = fac.min(1.0);
                        }
                        self.h_prop = (h * fac).min(self.h_max);
                    } else {
                        self.h_prop = p;
                    }
                    self.accept(y, h, t_new);
                    *t = t_new;
                    return Ok(h);
                }
                outcome => {
                    self.stats.rejected += 1;
                    rejected_before = true;
                    let fac = match outcome {
                        Trial::Done(err) => (SAFETY * err.powf(-alpha)).clamp(FAC_MIN, 1.0),
                        Trial::NonFinite => FAC_MIN,
                    };
                    let h_new = h * fac;
                    if !(h_new >= h_min) {
                        return Err(StepError::StepTooSmall { t: t0 });
                    }
                    self.h_prop = h_new;
                }
            }
        }
    }

    /// Take one step of exactly `h` without error control (docs/model.md §11); returns the error
    /// norm of the embedded estimate (not acted upon). Updates the first stage and the dense
    /// output, not the proposal.
    pub fn fixed_step<E, F>(&mut self, f: &mut F, t: &mut f64, y: &mut [f64], h: f64) -> Result<f64, StepError<E>>
    where
        F: FnMut(f64, &[f64], &mut [f64]) -> Result<(), E>,
    {
        assert_eq!(y.len(), self.n, "state length");
        let t0 = *t;
        self.ensure_first_stage(f, t0, y)?;
        let t_new = t0 + h;
        match self.trial(f, t0, y, h, t_new)? {
            Trial::Done(err) => {
                self.stats.accepted += 1;
                self.accept(y, h, t_new);
                *t = t_new;
                Ok(err)
            }
            Trial::NonFinite => Err(StepError::NonFinite { t: t0 }),
        }
    }

    /// Dense output on the last accepted step `[t₀, t₀ + h]` (docs/model.md §11):
    /// `out = y(t₀ + θ h)`, `θ ∈ [0, 1]`, by the pair's continuous extension. Zeros before any
    /// step.
    pub fn dense(&self, theta: f64, out: &mut [f64]) {
        assert_eq!(out.len(), self.n, "output length");
        self.tableau.dense(theta, &self.dense, out);
    }

    /// Forget the first stage and the step proposal (docs/model.md §11). Statistics are kept.
    pub fn reset(&mut self) {
        self.fsal.valid = false;
        self.h_prop = 0.0;
    }

    /// Mark the first stage invalid (docs/model.md §11): call after `y` was changed from outside
    /// *or after inputs of the right-hand side changed* (e.g. new controls at a communication
    /// point). A changed `t`/`y` is also detected automatically (bitwise comparison), a changed
    /// input is not. The step proposal is kept.
    pub fn invalidate(&mut self) {
        self.fsal.valid = false;
    }

    /// Hand over the first stage `k₀ = f(t, y)` computed by the caller (for example together
    /// with outputs at the same point), so the next step starting at `(t, y)` does not evaluate
    /// it again (docs/model.md §11). Ignored (the first stage is invalidated) if anything is not
    /// finite; the caller is responsible for `k₀` being exactly `f(t, y)`.
    pub fn set_first_stage(&mut self, t: f64, y: &[f64], k0: &[f64]) {
        assert!(y.len() == self.n && k0.len() == self.n, "state length");
        if t.is_finite() && y.iter().chain(k0).all(|v| v.is_finite()) {
            self.k[0].copy_from_slice(k0);
            self.fsal.at(t, y);
        } else {
            self.fsal.valid = false;
        }
    }

    /// Step proposal for the next step, 0 if none (docs/model.md §11; for state save/restore).
    pub fn proposed_step(&self) -> f64 {
        self.h_prop
    }

    /// Restore a step proposal (docs/model.md §11); `h ≤ 0` or non-finite means "none".
    pub fn set_proposed_step(&mut self, h: f64) {
        self.h_prop = if h > 0.0 && h.is_finite() { h } else { 0.0 };
    }

    /// Counters (docs/model.md §11).
    pub fn stats(&self) -> RkStats {
        self.stats
    }

    // ----- internals ------------------------------------------------------------------------

    /// Make `k₀ = f(t, y)` valid, evaluating `f` (and counting it) unless it is already there.
    fn ensure_first_stage<E, F>(&mut self, f: &mut F, t: f64, y: &[f64]) -> Result<(), StepError<E>>
    where
        F: FnMut(f64, &[f64], &mut [f64]) -> Result<(), E>,
    {
        if self.fsal.is_at(t, y) {
            return Ok(());
        }
        self.fsal.valid = false;
        if !y.iter().all(|v| v.is_finite()) {
            return Err(StepError::NonFinite { t });
        }
        self.stats.evaluations += 1;
        f(t, y, &mut self.k[0]).map_err(StepError::Model)?;
        if !self.k[0].iter().all(|v| v.is_finite()) {
            return Err(StepError::NonFinite { t });
        }
        self.fsal.at(t, y);
        Ok(())
    }

    /// `sqrt((1/n) Σ (v_i / sc_i)²)` with the scale `sc_i = atol + rtol·|y_i|`.
    fn norm_initial(&self, y: &[f64], v: impl Fn(usize) -> f64) -> f64 {
        let mut s = 0.0;
        for i in 0..self.n {
            let sc = self.atol + self.rtol * y[i].abs();
            let q = v(i) / sc;
            s += q * q;
        }
        if self.n == 0 {
            0.0
        } else {
            (s / self.n as f64).sqrt()
        }
    }

    /// Initial step heuristic (Hairer-Nørsett-Wanner §II.4); requires a valid first stage.
    fn initial_step<E, F>(&mut self, f: &mut F, t: f64, y: &[f64]) -> Result<f64, StepError<E>>
    where
        F: FnMut(f64, &[f64], &mut [f64]) -> Result<(), E>,
    {
        let d0 = self.norm_initial(y, |i| y[i]);
        let d1 = self.norm_initial(y, |i| self.k[0][i]);
        let mut h0 = if d0 < 1e-10 || d1 < 1e-10 { 1e-6 } else { 0.01 * d0 / d1 };
        h0 = h0.min(self.h_max);
        for i in 0..self.n {
            self.y_stage[i] = y[i] + h0 * self.k[0][i];
        }
        self.stats.evaluations += 1;
        // the explicit Euler step's derivative, in the buffer of stage 1
        f(t + h0, &self.y_stage, &mut self.k[1]).map_err(StepError::Model)?;
        let d2 = self.norm_initial(y, |i| self.k[1][i] - self.k[0][i]) / h0;
        let dm = d1.max(d2);
        let h1 = if !dm.is_finite() {
            h0
        } else if dm <= 1e-15 {
            (h0 * 1e-3).max(1e-6)
        } else {
            (0.01 / dm).powf(self.tableau.initial_step_exponent())
        };
        Ok((100.0 * h0).min(h1).min(self.h_max).max(H_MIN))
    }

    /// The stages after the first, `y_new` and the error norm for the step `h` from `(t, y)`
    /// ending at `t_new`; the first stage is valid.
    fn trial<E, F>(&mut self, f: &mut F, t: f64, y: &[f64], h: f64, t_new: f64) -> Result<Trial, StepError<E>>
    where
        F: FnMut(f64, &[f64], &mut [f64]) -> Result<(), E>,
    {
        if self.stats.evaluations >= self.evaluation_limit {
            return Err(StepError::Budget { t, limit: self.evaluation_limit });
        }
        let tab = self.tableau;
        let last = self.k.len() - 1;
        for i in 1..=last {
            let (done, rest) = self.k.split_at_mut(i);
            let ki = &mut rest[0];
            if i < last {
                tab.stage_point(i, h, y, done, &mut self.y_stage);
                self.stats.evaluations += 1;
                f(t + tab.node(i) * h, &self.y_stage, ki).map_err(StepError::Model)?;
            } else {
                tab.stage_point(i, h, y, done, &mut self.y_new);
                if !self.y_new.iter().all(|v| v.is_finite()) {
                    return Ok(Trial::NonFinite);
                }
                self.stats.evaluations += 1;
                f(t_new, &self.y_new, ki).map_err(StepError::Model)?;
            }
            if !ki.iter().all(|v| v.is_finite()) {
                return Ok(Trial::NonFinite);
            }
        }
        tab.error_estimate(h, &self.k, &mut self.err);
        let mut s = 0.0;
        for i in 0..self.n {
            let sc = self.atol + self.rtol * y[i].abs().max(self.y_new[i].abs());
            let q = self.err[i] / sc;
            s += q * q;
        }
        let err = if self.n == 0 { 0.0 } else { (s / self.n as f64).sqrt() };
        if !err.is_finite() {
            return Ok(Trial::NonFinite);
        }
        Ok(Trial::Done(err))
    }

    /// Accept the trial: dense output, the new state, the final stage as the next first stage.
    fn accept(&mut self, y: &mut [f64], h: f64, t_new: f64) {
        self.tableau.prepare_dense(h, y, &self.y_new, &self.k, &mut self.dense);
        y.copy_from_slice(&self.y_new);
        let last = self.k.len() - 1;
        self.k.swap(0, last);
        self.fsal.at(t_new, &self.y_new);
    }
}

#[cfg(test)]
mod tests {
    //! The driver's own behaviour (landing, the proposal across calls, first-stage accounting,
    //! errors), shown with Dormand-Prince 5(4).
    use super::super::test_problems::{osc, osc1, R};
    use super::super::DormandPrince;
    use super::*;

    fn dopri(n: usize, tol: f64) -> EmbeddedRk {
        EmbeddedRk::new(&DormandPrince, n, tol, tol)
    }

    fn run_comm(h_comm: f64, accumulate: bool) -> (f64, [f64; 2], RkStats) {
        let mut dp = dopri(2, 1e-8);
        let (mut t, mut y) = (0.0, [1.0, 0.0]);
        let mut f = |t: f64, y: &[f64], d: &mut [f64]| -> R {
            // Forced, lightly damped oscillator with a moderately fast natural step.
            d[0] = y[1];
            d[1] = -25.0 * y[0] - 0.3 * y[1] + (3.0 * t).sin();
            Ok(())
        };
        for k in 1..=100 {
            let t_end = if accumulate { t + h_comm } else { k as f64 * 0.01 };
            dp.integrate(&mut f, &mut t, &mut y, t_end).unwrap();
            assert_eq!(t, t_end);
        }
        (t, y, dp.stats())
    }

    #[test]
    fn landing_on_communication_points() {
        let hs = [0.009999999999999953, 0.010000000000000009, 0.01];
        let runs: Vec<_> = hs.iter().map(|&h| run_comm(h, true)).collect();
        let grid = run_comm(0.01, false);
        for (h, (t, y, s)) in hs.iter().zip(&runs) {
            eprintln!("h = {h:e}: t = {t:.17}, y = {y:?}, {s:?}");
        }
        eprintln!("grid: {grid:?}");
        let (_, y_ref, s_ref) = &runs[2];
        for (_, y, s) in runs.iter().chain(std::iter::once(&grid)) {
            for i in 0..2 {
                let rel = (y[i] - y_ref[i]).abs() / y_ref[i].abs().max(1e-300);
                assert!(rel <= 1e-12, "relative difference {rel:e}");
            }
            assert_eq!(s.accepted, s_ref.accepted);
            assert_eq!(s.rejected, s_ref.rejected);
        }
        // Micro remainders are absorbed without a step.
        let mut dp = dopri(2, 1e-8);
        let (mut t, mut y) = (0.009999999999999953, [1.0, 0.0]);
        dp.integrate(&mut osc, &mut t, &mut y, 0.01).unwrap();
        assert_eq!(t, 0.01);
        assert_eq!(y, [1.0, 0.0]);
        assert_eq!(dp.stats(), RkStats::default());
    }

    #[test]
    fn step_size_kept_across_calls() {
        let tol = 1e-7;
        let f = |_t: f64, y: &[f64], d: &mut [f64]| -> R {
            d[0] = y[1];
            d[1] = -4.0 * y[0];
            Ok(())
        };
        // One call over [0, 1].
        let mut dp1 = dopri(2, tol);
        let (mut t1, mut y1) = (0.0, [1.0, 0.0]);
        dp1.integrate(&mut f.clone(), &mut t1, &mut y1, 1.0).unwrap();
        // 100 calls of 0.01.
        let mut dp2 = dopri(2, tol);
        let (mut t2, mut y2) = (0.0, [1.0, 0.0]);
        let mut props = Vec::new();
        let mut ff = f;
        for k in 1..=100 {
            let before = dp2.stats();
            dp2.integrate(&mut ff, &mut t2, &mut y2, k as f64 * 0.01).unwrap();
            let after = dp2.stats();
            if k > 1 {
                // No initial-step heuristic and FSAL reuse: 6 evaluations per trial step.
                let trials = (after.accepted + after.rejected) - (before.accepted + before.rejected);
                assert_eq!(after.evaluations - before.evaluations, 6 * trials);
            }
            props.push(dp2.proposed_step());
        }
        eprintln!("proposals after calls 1,2,50,100: {} {} {} {}", props[0], props[1], props[49], props[99]);
        assert!(props[0] > 0.0);
        // The natural step here is larger than 0.01: every call is a shortened landing step and
        // the proposal must not collapse to 0.01.
        assert!(props.iter().all(|&p| p > 0.01));
        assert!(props.iter().all(|&p| p == props[0]));
        let exact = [2f64.cos(), -2.0 * 2f64.sin()];
        for i in 0..2 {
            assert!((y1[i] - exact[i]).abs() < 10.0 * tol);
            assert!((y2[i] - exact[i]).abs() < 10.0 * tol);
            assert!((y1[i] - y2[i]).abs() < 10.0 * tol);
        }
        eprintln!("one call {:?}, 100 calls {:?}", dp1.stats(), dp2.stats());
        // Save/restore reproduces the continuation bitwise.
        let saved = (t2, y2, dp2.proposed_step());
        let mut a = y2;
        let mut ta = t2;
        dp2.integrate(&mut ff, &mut ta, &mut a, 1.5).unwrap();
        let mut dp3 = dopri(2, tol);
        dp3.set_proposed_step(saved.2);
        let (mut tb, mut b) = (saved.0, saved.1);
        dp3.integrate(&mut ff, &mut tb, &mut b, 1.5).unwrap();
        assert_eq!(a, b);
        // reset() forgets the proposal.
        dp3.reset();
        assert_eq!(dp3.proposed_step(), 0.0);
    }

    #[test]
    fn model_error_aborts_at_last_accepted_point() {
        let mut calls = 0;
        let mut f = |t: f64, y: &[f64], d: &mut [f64]| -> Result<(), &'static str> {
            calls += 1;
            if t > 0.5 {
                return Err("boom");
            }
            d[0] = -y[0];
            Ok(())
        };
        let mut dp = dopri(1, 1e-6);
        dp.h_max = 0.1;
        let (mut t, mut y) = (0.0, [1.0]);
        let r = dp.integrate(&mut f, &mut t, &mut y, 1.0);
        assert!(matches!(r, Err(StepError::Model("boom"))));
        assert!(t <= 0.5 && t > 0.3, "t = {t}");
        assert!((y[0] - (-t).exp()).abs() < 1e-6);
        let mut out = [0.0];
        dp.dense(1.0, &mut out);
        assert!((out[0] - y[0]).abs() < 1e-15);
    }

    #[test]
    fn non_finite_rejects_and_recovers() {
        // Derivative is NaN outside |y| < 3: a huge proposed step produces NaN stages, which
        // must be rejected and the step reduced until it succeeds.
        let mut f = |_t: f64, y: &[f64], d: &mut [f64]| -> R {
            d[0] = if y[0].abs() < 3.0 { 1.0 - y[0] } else { f64::NAN };
            Ok(())
        };
        let mut dp = dopri(1, 1e-8);
        dp.set_proposed_step(100.0);
        let (mut t, mut y) = (0.0, [0.0]);
        dp.integrate(&mut f, &mut t, &mut y, 5.0).unwrap();
        assert!(dp.stats().rejected > 0);
        assert!((y[0] - (1.0 - (-5f64).exp())).abs() < 1e-6);
        // A hard NaN wall ahead: step size collapses -> StepTooSmall.
        let mut g = |t: f64, y: &[f64], d: &mut [f64]| -> R {
            d[0] = if t < 1.0 { -y[0] } else { f64::NAN };
            Ok(())
        };
        let mut dp = dopri(1, 1e-8);
        let (mut t, mut y) = (0.0, [1.0]);
        match dp.integrate(&mut g, &mut t, &mut y, 2.0) {
            Err(StepError::StepTooSmall { t: ts }) => {
                assert!(ts < 1.0 && ts > 1.0 - 1e-6, "t = {ts}");
                assert_eq!(t, ts);
            }
            other => panic!("expected StepTooSmall, got {other:?}"),
        }
        // Non-finite initial state.
        let mut dp = dopri(1, 1e-8);
        let (mut t, mut y) = (0.0, [f64::NAN]);
        assert!(matches!(dp.integrate(&mut osc1, &mut t, &mut y, 1.0), Err(StepError::NonFinite { .. })));
    }

    #[test]
    fn the_evaluation_limit_stops_a_call_and_changes_nothing_before() {
        let mut f = |_t: f64, y: &[f64], d: &mut [f64]| -> R {
            d[0] = -y[0];
            Ok(())
        };
        // unlimited: the reference
        let mut free = dopri(1, 1e-10);
        let (mut t0, mut y0) = (0.0, [1.0]);
        free.integrate(&mut f, &mut t0, &mut y0, 10.0).unwrap();
        let needed = free.stats().evaluations;
        // a limit above what the call needs: bitwise the same result
        let mut dp = dopri(1, 1e-10);
        dp.evaluation_limit = needed;
        let (mut t, mut y) = (0.0, [1.0]);
        dp.integrate(&mut f, &mut t, &mut y, 10.0).unwrap();
        assert_eq!((t, y[0].to_bits()), (t0, y0[0].to_bits()));
        // a limit below: the call stops at an accepted point before the end, naming the limit
        let mut dp = dopri(1, 1e-10);
        dp.evaluation_limit = needed / 2;
        let (mut t, mut y) = (0.0, [1.0]);
        match dp.integrate(&mut f, &mut t, &mut y, 10.0) {
            Err(StepError::Budget { limit, t: at }) => {
                assert_eq!(limit, needed / 2);
                assert_eq!(at, t, "stopped at the last accepted point");
                let e: StepError<String> = StepError::Budget { limit, t: at };
                assert!(e.to_string().contains(&format!("budget of {limit}")));
                assert!(t > 0.0 && t < 10.0 && dp.stats().evaluations <= needed / 2 + 6);
                assert!((y[0] - (-t).exp()).abs() < 1e-8);
            }
            other => panic!("expected the budget error, got {other:?}"),
        }
    }

    #[test]
    fn first_stage_accounting_and_step() {
        // a fast forced component beside a slow decay
        let mut f = |t: f64, y: &[f64], d: &mut [f64]| -> R {
            d[0] = -y[0];
            d[1] = 100.0 * (50.0 * t).cos();
            Ok(())
        };
        let mut dp = dopri(2, 1e-8);
        let (mut t, mut y) = (0.0, [1.0, 0.0]);
        dp.integrate(&mut f, &mut t, &mut y, 2.0).unwrap();
        let s = dp.stats();
        eprintln!("{s:?}");
        assert!((y[0] - (-2f64).exp()).abs() < 1e-7);
        assert!((y[1] - 2.0 * (100.0f64).sin()).abs() < 1e-6);
        // FSAL accounting: 1 initial + 1 heuristic + 6 per trial.
        assert_eq!(s.evaluations, 2 + 6 * (s.accepted + s.rejected));
        // invalidate() forces one re-evaluation.
        let mut dp = dopri(1, 1e-6);
        let (mut t, mut y) = (0.0, [1.0]);
        dp.integrate(&mut osc1, &mut t, &mut y, 0.5).unwrap();
        let s0 = dp.stats();
        dp.invalidate();
        dp.integrate(&mut osc1, &mut t, &mut y, 1.0).unwrap();
        let s1 = dp.stats();
        assert_eq!(s1.evaluations - s0.evaluations, 1 + 6 * (s1.accepted + s1.rejected - s0.accepted - s0.rejected));
        // a first stage handed over saves the evaluation
        dp.invalidate();
        let mut k0 = [0.0];
        osc1(t, &y, &mut k0).unwrap();
        dp.set_first_stage(t, &y, &k0);
        dp.integrate(&mut osc1, &mut t, &mut y, 1.5).unwrap();
        let s2 = dp.stats();
        assert_eq!(s2.evaluations - s1.evaluations, 6 * (s2.accepted + s2.rejected - s1.accepted - s1.rejected));
        // step() never goes beyond t_end and lands on it.
        let mut dp = dopri(1, 1e-6);
        let (mut t, mut y) = (0.0, [1.0]);
        let mut n = 0;
        while t < 0.7 {
            let h = dp.step(&mut osc1, &mut t, &mut y, 0.7).unwrap();
            assert!(h > 0.0);
            n += 1;
        }
        assert_eq!(t, 0.7);
        assert!(n >= 2);
        assert_eq!(dp.step(&mut osc1, &mut t, &mut y, 0.7).unwrap(), 0.0);
    }
}

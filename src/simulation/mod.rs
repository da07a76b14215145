//! The simulation: parameters, inputs, outputs and the time stepping of one helicopter.
//!
//! This is the entry point that the FMI layer, the CLI and the tests share. It owns one
//! [`crate::physics::helicopter::Helicopter`] (the physics, docs/model.md §2-9), its state vector, the trim
//! (docs/model.md §10) and the integrators (docs/model.md §11). It knows nothing of FMI.

mod blade_newmark;
mod evaluation;
mod load_jacobians;
mod snapshot;
mod staggered;

pub use blade_newmark::BladeNewmark;
pub use snapshot::Snapshot;

use crate::integrate::{BogackiShampine, DormandPrince, EmbeddedRk, RkStats, Tableau};
use crate::physics::controls::Sticks;
use crate::physics::helicopter::{ix, Helicopter, StateVec, N_BLADE_MAX, N_SLOW, N_STATES};
use crate::trim::{self, TrimCondition, TrimMethod};
use crate::vocabulary::{Inputs, IntegratorKind, ModelError, Outputs, Parameters};
use evaluation::{blade_acceleration, finite, step_error, CachedEval};
use load_jacobians::LoadJacobians;
use nalgebra::Vector3;
use staggered::{BladeNode, Staggered, StepHistory, MAX_SUBSTEPS};

/// A point of a run to come back to ([`Simulation::save_point`], [`Simulation::rewind`]).
#[derive(Debug, Clone, Copy)]
pub struct SavePoint {
    t: f64,
    t_requested: f64,
    x: StateVec,
    blade_acc: [f64; N_BLADE_MAX],
    proposed_step: f64,
    history: StepHistory,
    inputs: Inputs,
}

/// A helicopter in flight: model, state, inputs and integrators.
#[derive(Debug, Clone)]
pub struct Simulation {
    params: Parameters,
    heli: Helicopter,
    /// Internal time, on the 2⁻³⁰ s grid of [`quantize_time`].
    t: f64,
    /// The time last asked for by [`Simulation::advance`] (reported by [`Simulation::time`]).
    t_requested: f64,
    x: StateVec,
    /// The blade accelerations in Newmark's order (the first `layout.n_blade()` used).
    blade_acc: [f64; N_BLADE_MAX],
    inputs: Inputs,
    trim_sticks: Sticks,
    /// The adaptive Runge-Kutta pair: over all states (integrator 1) or the slow states.
    rk: EmbeddedRk,
    newmark: BladeNewmark,
    start_time: f64,
    x0: StateVec,
    outputs: Outputs,
    /// Predictor trajectory of the blade states: (z, ż) at the sub-step nodes.
    nodes: Vec<BladeNode>,
    trim_info: Option<trim::Trim>,
    /// The last evaluation at the end of an integration step (see [`CachedEval`]).
    last_eval: Option<CachedEval>,
    /// The blade loads' Jacobians at the start state (the staggered schemes' linearised loads).
    load_jac: LoadJacobians,
    /// What the staggered predictors carry from the last step.
    history: StepHistory,
}

impl Simulation {
    /// Build the model, trim it if asked (docs/model.md §10) and start at `start_time`.
    pub fn new(
        params: Parameters,
        aircraft: &crate::physics::aircraft::Aircraft,
        start_time: f64,
    ) -> Result<Simulation, ModelError> {
        // the parameters are checked once, by Helicopter::new
        if !start_time.is_finite() {
            return Err(ModelError::NonFinite { name: "startTime", value: start_time });
        }
        let heli = Helicopter::new(&params, aircraft)?;
        let cond = TrimCondition {
            airspeed: params.initial_airspeed,
            altitude: params.initial_altitude,
            gamma: 0.0,
            sideslip: 0.0,
            heading: params.initial_heading,
        };
        let (x0, trim_sticks, trim_info) = if params.trim_on_init {
            let t = trim::trim(&heli, &cond, TrimMethod::LevenbergMarquardt)
                .map_err(|e| ModelError::Trim(e.to_string()))?;
            (t.state, t.sticks, Some(t))
        } else {
            (trim::untrimmed_state(&heli, &cond), Sticks::centred(), None)
        };
        let n = if params.integrator.staggered() { N_SLOW } else { heli.layout.n_states() };
        let h_max = (params.newmark_max_step * MAX_SUBSTEPS as f64).min(0.1);
        let pair: &'static dyn Tableau = match params.integrator {
            IntegratorKind::DormandPrince | IntegratorKind::NewmarkDormandPrince => &DormandPrince,
            IntegratorKind::NewmarkBogackiShampine => &BogackiShampine,
        };
        let mut rk = EmbeddedRk::new(pair, n, params.rel_tol, params.abs_tol);
        rk.h_max = h_max;
        let mut newmark = BladeNewmark::new(heli.layout.modes);
        // the loads are linearised within the step (LinearLoads): the implicit matrix holds
        // their stiffness and damping, and one solve per sub-step is exact for them
        newmark.set_max_iter(1);
        let nb = heli.layout.n_blade();
        let (m, c, k) = heli.blade_matrices();
        newmark.set_matrices(&m, &c, &k);
        let mut sim = Simulation {
            params,
            heli,
            t: quantize_time(start_time),
            t_requested: start_time,
            x: x0,
            blade_acc: [0.0; N_BLADE_MAX],
            inputs: Inputs::default(),
            trim_sticks,
            rk,
            newmark,
            start_time,
            x0,
            outputs: Outputs::default(),
            nodes: Vec::with_capacity(MAX_SUBSTEPS + 1),
            trim_info,
            last_eval: None,
            load_jac: LoadJacobians::zero(nb),
            history: StepHistory::default(),
        };
        if sim.params.integrator.staggered() {
            sim.set_load_jacobians();
        }
        sim.init_blade_acceleration();
        sim.refresh();
        Ok(sim)
    }

    /// The blade loads' Jacobians at the current state (docs/model.md §11): into Newmark's
    /// implicit matrix and the staggered predictors' linearised loads.
    fn set_load_jacobians(&mut self) {
        let shear = self.heli.shear_on(self.t);
        let jac = LoadJacobians::at(&self.heli, &self.x, &self.sticks(), &self.wind_ext(), shear);
        let nb = jac.nb;
        self.newmark.set_load_jacobians(&jac.kx[..nb * nb], &jac.cx[..nb * nb]);
        self.load_jac = jac;
    }

    /// The blade accelerations consistent with the current state (Newmark's starting value).
    fn init_blade_acceleration(&mut self) {
        let on = self.heli.shear_on(self.t);
        self.init_blade_acceleration_shear(on);
    }

    fn init_blade_acceleration_shear(&mut self, shear: bool) {
        let e = self.heli.eval_shear(self.t, &self.x, &self.sticks(), &self.wind_ext(), shear);
        self.blade_acc = blade_acceleration(&self.heli, &e);
        // the same evaluation serves the outputs and the next step's first stage
        self.last_eval = Some(CachedEval { t: self.t, x: self.x, inputs: self.inputs, shear, e });
    }

    pub fn parameters(&self) -> &Parameters {
        &self.params
    }
    /// Counters of the adaptive Runge-Kutta integrator since the start (accepted and rejected
    /// steps, its own right-hand-side evaluations; Newmark's load evaluations not included).
    pub fn integrator_stats(&self) -> RkStats {
        self.rk.stats()
    }
    pub fn helicopter(&self) -> &Helicopter {
        &self.heli
    }
    /// The Newmark integrator of the blade modes, with its matrices and (for the staggered
    /// schemes) the load Jacobians of the start state in its implicit matrix (for benchmarks).
    pub fn blade_integrator(&self) -> &BladeNewmark {
        &self.newmark
    }
    /// The current time: exactly the last `t_end` given to [`Simulation::advance`] (the
    /// integration itself runs on a grid of 2⁻³⁰ s, see `advance`).
    pub fn time(&self) -> f64 {
        self.t_requested
    }
    /// The state, its first `helicopter().layout.n_states()` values (the rest zero).
    pub fn state(&self) -> &StateVec {
        &self.x
    }
    pub fn inputs(&self) -> Inputs {
        self.inputs
    }
    pub fn outputs(&self) -> Outputs {
        self.outputs
    }
    /// The trim found at initialisation, if `trim_on_init`.
    pub fn trim_result(&self) -> Option<&trim::Trim> {
        self.trim_info.as_ref()
    }
    /// Stick positions of the trim (or the centred sticks), percent.
    pub fn trim_sticks(&self) -> Sticks {
        self.trim_sticks
    }

    /// Set the inputs; a NaN or infinite input is refused, naming it.
    pub fn set_inputs(&mut self, inputs: Inputs) -> Result<(), ModelError> {
        inputs.check()?;
        if inputs != self.inputs {
            self.inputs = inputs;
            self.rk.invalidate();
            self.history = StepHistory::default();
            // the flap accelerations jump with the blade pitch: Newmark restarts from them
            self.init_blade_acceleration();
            self.refresh();
        }
        Ok(())
    }

    /// The stick positions: the trimmed positions plus the inputs' deltas, saturated at the
    /// stops 0 % and 100 % of full travel (a delta beyond a stop moves the stick no further).
    fn sticks(&self) -> Sticks {
        let d = self.stick_demand();
        let stop = |x: f64| x.clamp(0.0, 100.0);
        Sticks {
            collective: stop(d.collective),
            lateral: stop(d.lateral),
            longitudinal: stop(d.longitudinal),
            pedal: stop(d.pedal),
        }
    }

    /// The stick positions asked for, trim plus the inputs' deltas, before the saturation at
    /// the stops (outside [0, 100] % when an input pushes a stick beyond a stop).
    pub fn stick_demand(&self) -> Sticks {
        let s = self.trim_sticks;
        let i = &self.inputs;
        Sticks {
            collective: s.collective + i.collective_delta,
            lateral: s.lateral + i.lateral_delta,
            longitudinal: s.longitudinal + i.longitudinal_delta,
            pedal: s.pedal + i.pedal_delta,
        }
    }
    fn wind_ext(&self) -> Vector3<f64> {
        Vector3::new(self.inputs.wind_north, self.inputs.wind_east, self.inputs.wind_down)
    }

    /// Integrate from the current time to exactly `t_end` (docs/model.md §11). On error the state is
    /// left as it was before the call.
    ///
    /// `t_end` is rounded to a grid of 2⁻³⁰ s (0.93 ns): masters that accumulate their
    /// communication points with roundoff (0.009999999999999953 or 0.010000000000000009 for
    /// 0.01) then give bit-identical internal stepping, and the landing stays exact to < 1 ns.
    pub fn advance(&mut self, t_end: f64) -> Result<(), ModelError> {
        if !t_end.is_finite() {
            return Err(ModelError::NonFinite { name: "t_end", value: t_end });
        }
        let t_requested = t_end;
        let t_end = quantize_time(t_end);
        if t_end < self.t - 1e-12 * self.t.abs().max(1.0) {
            return Err(ModelError::Integration(format!("cannot integrate backwards from t = {} to {t_end}", self.t)));
        }
        let saved = (self.t, self.x, self.blade_acc, self.rk.proposed_step(), self.history);
        let result = self.advance_segments(t_end);
        match result {
            Ok(()) => {
                self.t_requested = t_requested;
                self.refresh();
                Ok(())
            }
            Err(e) => {
                self.t = saved.0;
                self.x = saved.1;
                self.blade_acc = saved.2;
                self.history = saved.4;
                self.rk.set_proposed_step(saved.3);
                self.rk.invalidate();
                self.last_eval = None;
                Err(e)
            }
        }
    }

    /// [`Simulation::advance`] with at most `max_evaluations` right-hand-side evaluations of the
    /// adaptive Runge-Kutta pair (the bounded work of one call; each of its steps carries a
    /// bounded number of Newmark sub-steps, `MAX_SUBSTEPS`). When the budget is used up the
    /// call fails with [`ModelError::Integration`] and the state is as before it; the result is
    /// bitwise that of `advance` otherwise.
    pub fn advance_within(&mut self, t_end: f64, max_evaluations: u64) -> Result<(), ModelError> {
        self.rk.evaluation_limit = self.rk.stats().evaluations.saturating_add(max_evaluations);
        let r = self.advance(t_end);
        self.rk.evaluation_limit = u64::MAX;
        r
    }

    /// The largest step of the adaptive Runge-Kutta pair, s: a step of `h` takes at least
    /// `h / max_step` of its steps.
    pub fn max_step(&self) -> f64 {
        self.rk.h_max
    }

    /// Split the interval at the onset of the built-in shear, a discontinuity of the
    /// right-hand side: each segment is integrated with the shear either off or on.
    fn advance_segments(&mut self, t_end: f64) -> Result<(), ModelError> {
        let onset = self.heli.shear.start_time;
        let has_shear = self.heli.shear.w20 != 0.0;
        if has_shear && self.t < onset && t_end > onset {
            self.advance_segment(onset, false)?;
            self.rk.invalidate();
            self.history = StepHistory::default();
            self.init_blade_acceleration_shear(true);
            self.advance_segment(t_end, true)
        } else {
            let on = self.heli.shear_on(self.t);
            self.advance_segment(t_end, on)
        }
    }

    /// One segment (shear off or on) by the scheme of the parameters (docs/model.md §11).
    fn advance_segment(&mut self, t_end: f64, shear: bool) -> Result<(), ModelError> {
        let scheme = match self.params.integrator {
            IntegratorKind::DormandPrince => return self.advance_dp(t_end, shear),
            IntegratorKind::NewmarkDormandPrince => Staggered::run_iterated,
            IntegratorKind::NewmarkBogackiShampine => Staggered::run_linearised,
        };
        let (sticks, wind) = (self.sticks(), self.wind_ext());
        let mut st = Staggered {
            heli: &self.heli,
            newmark: &mut self.newmark,
            nodes: &mut self.nodes,
            t: &mut self.t,
            x: &mut self.x,
            blade_acc: &mut self.blade_acc,
            last_eval: &mut self.last_eval,
            jac: &self.load_jac,
            history: &mut self.history,
            inputs: self.inputs,
            sticks,
            wind,
            shear,
            max_sub: self.params.newmark_max_step,
        };
        scheme(&mut st, &mut self.rk, t_end)
    }

    /// Integrator 1: one Dormand-Prince 5(4) over all states (docs/model.md §11).
    fn advance_dp(&mut self, t_end: f64, shear: bool) -> Result<(), ModelError> {
        let heli = &self.heli;
        let sticks = self.sticks();
        let wind = self.wind_ext();
        let inputs = self.inputs;
        // the last evaluation (Dormand-Prince's FSAL stage at the end of the last step) serves
        // the outputs in refresh
        let mut last: Option<CachedEval> = None;
        let n = heli.layout.n_states();
        let mut f = |t: f64, y: &[f64], dy: &mut [f64]| -> Result<(), ModelError> {
            let mut x = [0.0; N_STATES];
            x[..n].copy_from_slice(y);
            let e = heli.eval_shear(t, &x, &sticks, &wind, shear);
            dy.copy_from_slice(&e.dx[..n]);
            last = Some(CachedEval { t, x, inputs, shear, e });
            finite(&e.dx, t)
        };
        let r = self.rk.integrate(&mut f, &mut self.t, &mut self.x[..n], t_end).map_err(step_error);
        self.last_eval = last;
        r
    }

    /// Recompute the outputs at the current time and state.
    fn refresh(&mut self) {
        let sticks = self.sticks();
        let shear = self.heli.shear_on(self.t);
        let e = match self.last_eval.as_ref() {
            Some(c) if c.matches(self.t, &self.x, &self.inputs, shear) => c.e,
            _ => self.heli.eval_shear(self.t, &self.x, &sticks, &self.wind_ext(), shear),
        };
        let x = &self.x;
        let [beta0, beta1c, beta1s] = self.heli.tip_path(x);
        let om = self.heli.main.omega;
        self.outputs = Outputs {
            u: x[0],
            v: x[1],
            w: x[2],
            p: x[3],
            q: x[4],
            r: x[5],
            phi: x[6],
            theta: x[7],
            psi: x[8],
            north: x[9],
            east: x[10],
            altitude: -x[11],
            vertical_speed: -e.dx[11],
            airspeed: e.airspeed,
            beta0,
            beta1c,
            beta1s,
            lambda0: x[ix::LAM],
            lambda1c: x[ix::LAM + 2],
            lambda1s: x[ix::LAM + 1],
            thrust: e.main.thrust,
            main_rotor_power: e.main.torque * om,
            rotor_x: e.main_force_body.x,
            rotor_y: e.main_force_body.y,
            rotor_z: e.main_force_body.z,
            rotor_l: e.main_hub_moment_body.x,
            rotor_m: e.main_hub_moment_body.y,
            rotor_n: e.main_hub_moment_body.z,
            theta0_main: e.angles.theta0,
            a1c: e.angles.a1c,
            b1c: e.angles.b1c,
            theta0_tail: e.angles.theta0_tail,
            collective_pct: sticks.collective,
            lateral_pct: sticks.lateral,
            longitudinal_pct: sticks.longitudinal,
            pedal_pct: sticks.pedal,
        };
    }

    pub fn snapshot(&self) -> Snapshot {
        Snapshot {
            time: self.t,
            requested_time: self.t_requested,
            state: self.x[..self.heli.layout.n_states()].to_vec(),
            blade_acceleration: self.blade_acc[..self.heli.layout.n_blade()].to_vec(),
            inputs: self.inputs,
            trim_sticks: self.trim_sticks,
            proposed_step: self.rk.proposed_step(),
            start_time: self.start_time,
            initial_state: self.x0[..self.heli.layout.n_states()].to_vec(),
            parameters: self.params.clone(),
            previous_first_stage: self.history.k1.map(|(t, k)| (t, k.to_vec())),
            previous_defect: self.history.defect.map(|(h, d)| (h, d[..self.heli.layout.n_blade()].to_vec())),
        }
    }

    /// What changes in [`Simulation::advance`], to come back to this point with
    /// [`Simulation::rewind`] (plain data: no allocation; the FMU keeps the state before each
    /// step this way).
    pub fn save_point(&self) -> SavePoint {
        SavePoint {
            t: self.t,
            t_requested: self.t_requested,
            x: self.x,
            blade_acc: self.blade_acc,
            proposed_step: self.rk.proposed_step(),
            history: self.history,
            inputs: self.inputs,
        }
    }

    /// Back to a [`SavePoint`] of this simulation (taken with the current parameters and trim);
    /// continuing from it is bitwise the same as continuing when it was taken.
    pub fn rewind(&mut self, p: &SavePoint) {
        self.t = p.t;
        self.t_requested = p.t_requested;
        self.x = p.x;
        self.blade_acc = p.blade_acc;
        self.history = p.history;
        self.inputs = p.inputs;
        self.rk.set_proposed_step(p.proposed_step);
        self.rk.invalidate();
        self.last_eval = None;
        self.refresh();
    }

    /// Continue from a snapshot taken from an instance with the same parameters.
    pub fn restore(&mut self, s: &Snapshot) -> Result<(), ModelError> {
        if s.parameters != self.params {
            return Err(ModelError::State("the state was saved with other parameters".into()));
        }
        let lay = self.heli.layout;
        let x: StateVec = padded(&s.state, lay.n_states(), "state vector")?;
        let a: [f64; N_BLADE_MAX] = padded(&s.blade_acceleration, lay.n_blade(), "blade acceleration")?;
        let x0: StateVec = padded(&s.initial_state, lay.n_states(), "initial state")?;
        if !x.iter().chain(&a).all(|v| v.is_finite()) {
            return Err(ModelError::State("state holds non-finite values".into()));
        }
        s.inputs.check()?;
        fn history<const N: usize>(
            v: &Option<(f64, Vec<f64>)>,
            len: usize,
            what: &str,
        ) -> Result<Option<(f64, [f64; N])>, ModelError> {
            match v {
                None => Ok(None),
                Some((t, k)) => {
                    let k: [f64; N] = padded(k, len, what)?;
                    if !t.is_finite() || !k.iter().all(|v| v.is_finite()) {
                        return Err(ModelError::State("state holds non-finite values".into()));
                    }
                    Ok(Some((*t, k)))
                }
            }
        }
        let history = StepHistory {
            k1: history::<N_SLOW>(&s.previous_first_stage, N_SLOW, "previous first stage")?,
            defect: history::<N_BLADE_MAX>(&s.previous_defect, lay.n_blade(), "previous defect")?,
        };
        self.t = s.time;
        self.t_requested = s.requested_time;
        self.x = x;
        self.blade_acc = a;
        self.inputs = s.inputs;
        self.trim_sticks = s.trim_sticks;
        self.history = history;
        self.start_time = s.start_time;
        self.x0 = x0;
        self.last_eval = None;
        self.rk.set_proposed_step(s.proposed_step);
        self.rk.invalidate();
        self.refresh();
        Ok(())
    }

    /// A simulation continuing from a snapshot (for example one deserialized in a new process),
    /// without trimming again: the snapshot carries the trimmed initial state.
    pub fn from_snapshot(
        s: &Snapshot,
        aircraft: &crate::physics::aircraft::Aircraft,
    ) -> Result<Simulation, ModelError> {
        let mut p = s.parameters.clone();
        p.trim_on_init = false;
        let mut sim = Simulation::new(p, aircraft, s.start_time)?;
        sim.params = s.parameters.clone();
        if sim.params.integrator.staggered() {
            // the aerodynamic Jacobians of Newmark's implicit matrix at the trimmed start
            let x0: StateVec = padded(&s.initial_state, sim.heli.layout.n_states(), "initial state")?;
            sim.x = x0;
            sim.trim_sticks = s.trim_sticks;
            sim.set_load_jacobians();
        }
        sim.restore(s)?;
        Ok(sim)
    }

    /// Back to the initial (trimmed) state at the start time, inputs zero.
    pub fn reset(&mut self) {
        self.t = quantize_time(self.start_time);
        self.t_requested = self.start_time;
        self.x = self.x0;
        self.inputs = Inputs::default();
        self.last_eval = None;
        self.history = StepHistory::default();
        self.rk.reset();
        self.init_blade_acceleration();
        self.refresh();
    }
}

/// `v`, which must hold exactly `len` values (the model's: its layout's), in an array of `N`
/// padded with zeros; else a [`ModelError::State`] naming `what`.
fn padded<const N: usize>(v: &[f64], len: usize, what: &str) -> Result<[f64; N], ModelError> {
    if v.len() != len || len > N {
        return Err(ModelError::State(format!("{what} length {} (this model has {len})", v.len())));
    }
    let mut out = [0.0; N];
    out[..len].copy_from_slice(v);
    Ok(out)
}

/// Round a time to the grid of 2⁻³⁰ s (exact in f64 up to 8·10⁶ s).
pub(crate) fn quantize_time(t: f64) -> f64 {
    const Q: f64 = (1u64 << 30) as f64;
    (t * Q).round() / Q
}

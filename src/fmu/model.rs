//! [`HeliElastic`]: the kit's [`Model`] for the library's [`Simulation`].

use super::values::Values;
use crate::fmi::codec::{Reader, Writer};
use crate::fmi::machine::MachineState;
use crate::fmi::{Context, Experiment, Failure, Model};
use crate::physics::aircraft::Aircraft;
use crate::simulation::{Simulation, Snapshot};
use crate::vocabulary::variables::{parameter_row, Id, Output, Param, Value, Var, VARIABLES};
use crate::vocabulary::{ModelError, Outputs, Parameters};
use std::path::{Path, PathBuf};

/// The GUID of HeliElastic's modelDescription.xml: the 128-bit FNV-1a hash of the XML written
/// without its GUID, formatted like a UUID (computed by build.rs).
pub const GUID: &str = env!("HELIELASTIC_GUID");

/// The work budget of one fmi2DoStep, in model evaluations of the adaptive Runge-Kutta pair at
/// the default rotor resolution (Nr·Nw = 200 blade elements): about 1 s on one core (one
/// evaluation ≈ 10 µs, docs/performance.md). Above 200 elements it shrinks as 200 / (Nr·Nw),
/// the cost of an evaluation growing with the elements, so that a step costs at most about as
/// much at any resolution. Calm flight takes ≈ 600 evaluations per simulated second: a
/// communication step of up to ≈ 150 s fits. A step that needs more returns fmi2Discard.
pub const EVALUATION_BUDGET: u64 = 100_000;

/// The blade elements of the rotor resolution the budget is stated for.
const BUDGET_ELEMENTS: u64 = 200;

/// The budget of one step for the rotor resolution of `p` (at least 1).
pub fn evaluation_budget(p: &Parameters) -> u64 {
    let elements = (p.nr.max(1) as u64) * (p.nw.max(1) as u64);
    (EVALUATION_BUDGET * BUDGET_ELEMENTS / elements.max(BUDGET_ELEMENTS)).max(1)
}

/// A ground contact is located to this height, m (the secant iterations of `do_step`).
const CONTACT_TOLERANCE: f64 = 1e-3;
/// The most restarts spent locating a ground contact inside a step.
const CONTACT_ITERATIONS: usize = 12;

/// `x` wrapped to (−π, π]; exact (unchanged) for `x` inside.
fn wrap_pi(x: f64) -> f64 {
    use std::f64::consts::{PI, TAU};
    if x > -PI && x <= PI {
        return x;
    }
    let y = x - TAU * ((x - PI) / TAU).ceil();
    if y <= -PI {
        y + TAU
    } else {
        y
    }
}

/// The Euler angles of the outputs in their principal ranges: φ and ψ in (−π, π], θ in
/// [−π/2, π/2] (the attitude (φ + π, π − θ, ψ + π) is the same as (φ, θ, ψ), which is how a θ
/// beyond ±π/2 comes back). The state keeps its own angles (the physics is periodic in them);
/// only what the FMU reports is wrapped, and unchanged bitwise when already inside.
fn principal_euler(o: &mut Outputs) {
    use std::f64::consts::{FRAC_PI_2, PI};
    let (mut phi, mut theta, mut psi) = (o.phi, wrap_pi(o.theta), o.psi);
    if !(-FRAC_PI_2..=FRAC_PI_2).contains(&theta) {
        theta = if theta > 0.0 { PI - theta } else { -PI - theta };
        phi += PI;
        psi += PI;
    }
    phi = wrap_pi(phi);
    psi = wrap_pi(psi);
    (o.phi, o.theta, o.psi) = (phi, theta, psi);
}

/// The outputs of `sim` as the FMU reports them.
fn reported_outputs(sim: &Simulation) -> Outputs {
    let mut o = sim.outputs();
    principal_euler(&mut o);
    o
}

/// What a simulation was built from; a restore needs one built from the same.
#[derive(Debug, Clone, PartialEq)]
struct SimKey {
    params: Parameters,
    aircraft_file: String,
    start_time: f64,
}

/// The model of one HeliElastic instance.
pub struct HeliElastic {
    /// The resources directory, or why fmuResourceLocation could not be used.
    resources: Result<PathBuf, String>,
    values: Values,
    sim: Option<Simulation>,
    sim_key: Option<SimKey>,
    /// Outputs of the current simulation state and inputs (cleared by anything changing them).
    outputs: Option<Outputs>,
    /// A stick saturation was reported (once per instance, until fmi2Reset).
    saturation_warned: bool,
}

/// The library parameters of `values` with fmi2SetupExperiment's tolerance.
fn effective_parameters(values: &Values, experiment: &Experiment) -> Parameters {
    let mut p = values.params.clone();
    if let Some(tol) = experiment.tolerance {
        p.rel_tol = tol;
    }
    p
}

fn err<T>(message: impl Into<String>) -> Result<T, Failure> {
    Err(Failure::Error(message.into()))
}

/// The parameters away from their start values, `name = value` (what sets a flight condition).
fn changed_parameters(params: &Parameters) -> String {
    let start = Parameters::default();
    let changed: Vec<String> = VARIABLES
        .iter()
        .filter_map(|v| match v.id {
            Id::Parameter(p) if params.get(p) != start.get(p) => {
                params.get(p).map(|x| format!("`{}` = {}", v.name, text(&x)))
            }
            _ => None,
        })
        .collect();
    if changed.is_empty() {
        "at their start values".to_string()
    } else {
        changed.join(", ")
    }
}

/// A value as a message shows it.
fn text(v: &Value) -> String {
    match v {
        Value::Real(x) => x.to_string(),
        Value::Integer(i) => i.to_string(),
        Value::Boolean(b) => b.to_string(),
        Value::String(s) => format!("{s:?}"),
    }
}

/// `ground_altitude` inside its range and below `initial_altitude` (the run starts in the air).
fn check_ground(values: &Values, params: &Parameters) -> Result<(), ModelError> {
    let g = values.ground_altitude;
    ModelError::check(parameter_row(Param::GroundAltitude), g)?;
    if g >= params.initial_altitude {
        return Err(ModelError::Combination(format!(
            "parameters `ground_altitude` = {g} m and `initial_altitude` = {} m: the ground must be below the \
             initial altitude (ground_altitude < initial_altitude)",
            params.initial_altitude
        )));
    }
    Ok(())
}

impl HeliElastic {
    fn load_aircraft(&self, file: &str) -> Result<Aircraft, Failure> {
        let path = Path::new(file);
        let full = if path.is_absolute() {
            path.to_path_buf()
        } else {
            match &self.resources {
                Ok(dir) => dir.join(path),
                Err(why) => {
                    return err(format!(
                        "aircraft_file `{file}` is a relative path but the resources directory is unknown: {why}"
                    ))
                }
            }
        };
        Aircraft::from_file(&full).map_err(|e| Failure::Error(format!("aircraft_file `{file}`: {e}")))
    }

    /// A simulation from the values: `Simulation::new` checks the parameters (the one check)
    /// and trims when `trim_on_init`; `set_inputs` checks the inputs.
    fn ensure_simulation(&mut self, cx: &Context) -> Result<(), Failure> {
        if self.sim.is_some() {
            return Ok(());
        }
        let params = effective_parameters(&self.values, cx.experiment);
        check_ground(&self.values, &params)?;
        let aircraft = self.load_aircraft(&self.values.aircraft_file)?;
        let start_time = cx.experiment.start_time;
        let mut sim = Simulation::new(params.clone(), &aircraft, start_time).map_err(|e| match e {
            // each parameter is inside its range, their combination does not trim: name them
            ModelError::Trim(m) => ModelError::Combination(format!(
                "trim of the flight condition set by the parameters {}: {m}",
                changed_parameters(&params)
            )),
            other => other,
        })?;
        sim.set_inputs(self.values.inputs)?;
        cx.event(&format!("simulation built at t = {}", sim.time()));
        cx.event(&sim.helicopter().blade_summary());
        self.sim = Some(sim);
        self.sim_key = Some(SimKey { params, aircraft_file: self.values.aircraft_file.clone(), start_time });
        self.outputs = None;
        self.report_saturation(cx);
        Ok(())
    }

    /// The first time a stick is pushed beyond a stop (trim + delta outside [0, 100] %), a
    /// warning names it (the call returns fmi2Warning); the position is held at the stop.
    fn report_saturation(&mut self, cx: &Context) {
        let Some(sim) = &self.sim else { return };
        if self.saturation_warned {
            return;
        }
        let demand = sim.stick_demand();
        let trim = sim.trim_sticks();
        let sticks = [
            ("collective", demand.collective, trim.collective, "collective_delta"),
            ("lateral", demand.lateral, trim.lateral, "lateral_delta"),
            ("longitudinal", demand.longitudinal, trim.longitudinal, "longitudinal_delta"),
            ("pedal", demand.pedal, trim.pedal, "pedal_delta"),
        ];
        for (stick, asked, trimmed, input) in sticks {
            if !(0.0..=100.0).contains(&asked) {
                let stop = asked.clamp(0.0, 100.0);
                cx.warning(&format!(
                    "{stick} stick saturated: trim {trimmed:.3} % + {input} {:.3} % = {asked:.3} % is beyond the stop; \
                     the position is held at {stop} % (further saturations are not reported until fmi2Reset)",
                    asked - trimmed
                ));
                self.saturation_warned = true;
                return;
            }
        }
    }

    /// The output `o` now. In initialization mode the simulation is built on the first request
    /// (a provisional model from the values set so far; it is dropped when a parameter changes
    /// and reused by fmi2ExitInitializationMode otherwise).
    fn output(&mut self, o: Output, cx: &Context) -> Result<f64, Failure> {
        if self.outputs.is_none() {
            if self.sim.is_none() && cx.state == MachineState::InitializationMode {
                self.ensure_simulation(cx)?;
            }
            match &self.sim {
                Some(sim) => self.outputs = Some(reported_outputs(sim)),
                None => return err("the outputs are not available: there is no simulation in this state"),
            }
        }
        let x = self.outputs.as_ref().map_or(f64::NAN, |outputs| outputs.get(o));
        if !x.is_finite() {
            return err(format!("the output `{}` = {x} is not finite", o.variable().name));
        }
        Ok(x)
    }
}

impl Model for HeliElastic {
    type Id = Id;
    type Snapshot = Option<Snapshot>;

    const NAME: &'static str = "HeliElastic";
    const MODELS: &'static [(&'static str, &'static str)] = &[("HeliElastic", GUID)];
    const TAG: u64 = 0x4845_4c49_454c_4153; // "HELIELAS"
    const MAGIC: &'static [u8; 16] = b"HELIELASTIC-FMU2";
    const TEST_PANIC_ENV: &'static str = "HELIELASTIC_TEST_PANIC";

    fn instantiate(_index: usize, resources: Result<PathBuf, String>) -> Self {
        HeliElastic {
            resources,
            values: Values::start(),
            sim: None,
            sim_key: None,
            outputs: None,
            saturation_warned: false,
        }
    }

    fn variables(&self) -> &'static [Var] {
        VARIABLES
    }

    fn get(&mut self, id: Id, cx: &Context) -> Result<Value, Failure> {
        match id {
            Id::Output(o) => Ok(Value::Real(self.output(o, cx)?)),
            _ => self.values.get(id).ok_or_else(|| Failure::Error(format!("{id:?} has no value"))),
        }
    }

    fn set(&mut self, items: Vec<(Id, Value)>, cx: &Context) -> Result<(), Failure> {
        let before = self.values.clone();
        let (mut params_changed, mut inputs_changed) = (false, false);
        for (id, value) in items {
            match (id, &value) {
                (Id::Input(i), Value::Real(x)) => {
                    // an input is checked when set (finite, inside its declared range)
                    if let Err(e) = ModelError::check(i.variable(), *x) {
                        self.values = before;
                        return Err(e.into());
                    }
                    inputs_changed = true
                }
                _ => params_changed |= self.values.get(id).as_ref() != Some(&value),
            }
            if let Err(e) = self.values.set(id, value) {
                self.values = before;
                return Err(e.into());
            }
        }
        if params_changed {
            // only possible before fmi2ExitInitializationMode: drop a provisional simulation
            self.sim = None;
            self.sim_key = None;
            self.outputs = None;
        }
        if inputs_changed {
            self.outputs = None;
            if let Some(sim) = self.sim.as_mut() {
                if let Err(e) = sim.set_inputs(self.values.inputs) {
                    self.values = before;
                    return Err(e.into());
                }
            }
            self.report_saturation(cx);
        }
        Ok(())
    }

    fn initialize(&mut self, cx: &Context) -> Result<(), Failure> {
        self.ensure_simulation(cx)
    }

    /// The step with bounded work ([`evaluation_budget`]) that ends the run at a ground contact:
    /// when the altitude reaches `ground_altitude` inside the step, the step is redone from its
    /// start to the contact time (secant iterations on the time, to 1 mm of height) and returns
    /// [`Failure::DiscardAt`] there.
    fn do_step(&mut self, t: f64, h: f64, _cx: &Context) -> Result<(), Failure> {
        let ground = self.values.ground_altitude;
        let sim = self.sim.as_mut().ok_or_else(|| Failure::Error("there is no simulation".into()))?;
        self.outputs = None;
        let t_end = t + h;
        let budget = evaluation_budget(sim.parameters());
        let fewest = (h / sim.max_step()).ceil();
        if fewest > budget as f64 {
            return Err(Failure::Discard(format!(
                "the step from t = {t} to {t_end} needs at least {fewest:.0} internal steps (h = {h} s, the largest \
                 internal step {} s); one fmi2DoStep may take at most {budget} model evaluations: use a shorter \
                 communication step",
                sim.max_step()
            )));
        }
        let start_altitude = sim.outputs().altitude;
        if start_altitude <= ground {
            return Err(Failure::Discard(format!(
                "the helicopter is on the ground (altitude {start_altitude} m <= ground_altitude {ground} m): the run has ended"
            )));
        }
        let before = sim.save_point();
        let discard =
            |e: ModelError| Failure::Discard(format!("step from t = {t} to {t_end} failed and was not done: {e}"));
        sim.advance_within(t_end, budget).map_err(discard)?;
        let end_altitude = sim.outputs().altitude;
        if end_altitude <= ground {
            // regula falsi on h(τ) = altitude(τ) − ground over (t, t_end], each trial redone from
            // the state at t (bitwise the same trajectory up to the trial time)
            let (mut ta, mut fa) = (t, start_altitude - ground);
            let (mut tb, mut fb) = (t_end, end_altitude - ground);
            let mut tc = tb;
            for _ in 0..CONTACT_ITERATIONS {
                if fb.abs() <= CONTACT_TOLERANCE || tb - ta <= 1e-9 * tb.abs().max(1.0) {
                    break;
                }
                tc = (tb - fb * (tb - ta) / (fb - fa)).clamp(ta + 0.01 * (tb - ta), tb - 0.01 * (tb - ta));
                sim.rewind(&before);
                sim.advance_within(tc, budget).map_err(discard)?;
                let fc = sim.outputs().altitude - ground;
                if fc > 0.0 {
                    (ta, fa) = (tc, fc);
                } else {
                    (tb, fb) = (tc, fc);
                }
                if fc.abs() <= CONTACT_TOLERANCE {
                    break;
                }
            }
            if sim.time() != tc || sim.outputs().altitude > ground + CONTACT_TOLERANCE {
                // end where the contact is bracketed from below (at or under the ground)
                sim.rewind(&before);
                sim.advance_within(tb, budget).map_err(discard)?;
                tc = tb;
            }
            let o = reported_outputs(sim);
            self.outputs = Some(o);
            return Err(Failure::DiscardAt(
                tc,
                format!(
                    "ground contact at t = {tc} s, vertical speed {:.3} m/s ({:.0} ft/min), altitude {:.4} m \
                     (ground_altitude {ground} m): the run ends here (fmi2LastSuccessfulTime = {tc}; \
                     fmi2Terminate, fmi2Reset or fmi2SetFMUstate to an earlier state)",
                    o.vertical_speed,
                    o.vertical_speed * 60.0 / 0.3048,
                    o.altitude
                ),
            ));
        }
        let o = reported_outputs(sim);
        if let Some((out, x)) = o.first_non_finite() {
            let name = out.variable().name;
            sim.rewind(&before);
            return Err(Failure::Discard(format!("step to t = {t_end}: the output `{name}` = {x} is not finite")));
        }
        self.outputs = Some(o);
        Ok(())
    }

    fn reset(&mut self, _cx: &Context) {
        self.values = Values::start();
        self.sim = None;
        self.sim_key = None;
        self.outputs = None;
        self.saturation_warned = false;
    }

    fn after_panic(&mut self) {
        self.outputs = None;
    }

    fn snapshot(&self) -> Result<Option<Snapshot>, Failure> {
        let Some(sim) = &self.sim else { return Ok(None) };
        let snap = sim.snapshot();
        snap.validate().map_err(|e| Failure::Error(format!("the state cannot be saved: {e}")))?;
        Ok(Some(snap))
    }

    /// A state is self-consistent: its inputs inside their rules; with a simulation, its
    /// parameters inside theirs, its snapshot valid (`Snapshot::validate`) and taken with the
    /// same parameters (with the header's tolerance), inputs, start time and communication point
    /// as the header says; a state after initialization has a simulation, one in the
    /// instantiated state none.
    fn check_state(values: &[(Id, Value)], snapshot: &Option<Snapshot>, cx: &Context) -> Result<(), Failure> {
        let refuse = |m: String| Failure::Error(format!("the FMU state is inconsistent: {m}"));
        let mut v = Values::start();
        for (id, value) in values {
            v.set(*id, value.clone())?;
        }
        // the inputs are checked when set; the parameters when a simulation is built from them
        // (before, in the instantiated state and in initialization mode, they may be anything)
        v.inputs.check()?;
        match snapshot {
            None => {
                if matches!(cx.state, MachineState::StepComplete | MachineState::StepFailed | MachineState::Terminated)
                {
                    return Err(refuse(format!("the state `{}` has no simulation", cx.state.name())));
                }
            }
            Some(_) if cx.state == MachineState::Instantiated => {
                return Err(refuse("the state `instantiated` has a simulation".into()));
            }
            Some(snap) => {
                v.params.validate()?;
                snap.validate().map_err(|e| refuse(e.to_string()))?;
                let params = effective_parameters(&v, cx.experiment);
                check_ground(&v, &params)?;
                if snap.parameters != params {
                    return Err(refuse(format!(
                        "its parameters ({}) differ from those of its simulation",
                        differing_parameters(&params, &snap.parameters).join(", ")
                    )));
                }
                if snap.inputs != v.inputs {
                    return Err(refuse("its inputs differ from those of its simulation".into()));
                }
                if snap.start_time != cx.experiment.start_time {
                    return Err(refuse(format!(
                        "start time {} differs from its simulation's {}",
                        cx.experiment.start_time, snap.start_time
                    )));
                }
                if snap.requested_time != cx.time {
                    return Err(refuse(format!(
                        "communication point {} differs from its simulation's time {}",
                        cx.time, snap.requested_time
                    )));
                }
            }
        }
        Ok(())
    }

    /// The simulation is rebuilt first when the state comes from other parameters (for example
    /// a deserialized state in a fresh instance), straight from the snapshot (no second trim).
    fn restore(&mut self, items: Vec<(Id, Value)>, snapshot: &Option<Snapshot>, cx: &Context) -> Result<(), Failure> {
        Self::check_state(&items, snapshot, cx)?;
        let mut values = Values::start();
        for (id, value) in items {
            values.set(id, value)?;
        }
        match snapshot {
            None => {
                self.sim = None;
                self.sim_key = None;
            }
            Some(snap) => {
                let key = SimKey {
                    params: effective_parameters(&values, cx.experiment),
                    aircraft_file: values.aircraft_file.clone(),
                    start_time: cx.experiment.start_time,
                };
                // the snapshot's trim (sticks and initial state) must be the trim of its
                // parameters: the simulation built from them (trimmed again in a fresh instance)
                // says what it is
                let fresh = match &self.sim {
                    Some(_) if self.sim_key.as_ref() == Some(&key) => None,
                    _ => {
                        let aircraft = self.load_aircraft(&values.aircraft_file)?;
                        Some(Simulation::new(key.params.clone(), &aircraft, key.start_time)?)
                    }
                };
                let built =
                    fresh.as_ref().or(self.sim.as_ref()).ok_or_else(|| Failure::Error("no simulation".into()))?;
                let trim = built.snapshot();
                if trim.trim_sticks != snap.trim_sticks || trim.initial_state != snap.initial_state {
                    return Err(Failure::Error(
                        "the FMU state is inconsistent: its trim (sticks, initial state) is not the trim of its parameters"
                            .into(),
                    ));
                }
                match fresh {
                    None => {
                        if let Some(sim) = self.sim.as_mut() {
                            sim.restore(snap)?;
                        }
                    }
                    Some(mut sim) => {
                        sim.restore(snap)?;
                        self.sim = Some(sim);
                        self.sim_key = Some(key);
                    }
                }
                if let Some(sim) = self.sim.as_mut() {
                    if sim.inputs() != values.inputs {
                        sim.set_inputs(values.inputs)?;
                    }
                }
            }
        }
        self.values = values;
        self.outputs = None;
        self.saturation_warned = false;
        Ok(())
    }

    fn write_snapshot(snapshot: &Option<Snapshot>, w: &mut Writer) {
        match snapshot {
            Some(s) => {
                w.u8(1);
                w.bytes(&s.to_bytes());
            }
            None => w.u8(0),
        }
    }

    fn read_snapshot(r: &mut Reader) -> Result<Option<Snapshot>, String> {
        match r.u8("the simulation flag")? {
            0 => Ok(None),
            1 => Ok(Some(Snapshot::from_bytes(r.bytes("the simulation")?).map_err(|e| e.to_string())?)),
            f => Err(format!("serialized FMU state: bad simulation flag {f}")),
        }
    }
}

/// The names of the parameters in which `a` and `b` differ (the library's tolerances by their
/// own names).
fn differing_parameters(a: &Parameters, b: &Parameters) -> Vec<&'static str> {
    let mut names: Vec<&'static str> = VARIABLES
        .iter()
        .filter_map(|v| match v.id {
            Id::Parameter(p) if a.get(p) != b.get(p) => Some(v.name),
            _ => None,
        })
        .collect();
    if a.rel_tol != b.rel_tol {
        names.push("rel_tol (fmi2SetupExperiment's tolerance)");
    }
    if a.abs_tol != b.abs_tol {
        names.push("abs_tol");
    }
    names
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::f64::consts::{FRAC_PI_2, PI};

    #[test]
    fn euler_angles_are_reported_in_their_principal_ranges() {
        let angles = |phi: f64, theta: f64, psi: f64| {
            let mut o = Outputs { phi, theta, psi, ..Outputs::default() };
            principal_euler(&mut o);
            (o.phi, o.theta, o.psi)
        };
        // inside: bitwise unchanged
        assert_eq!(angles(0.3, -0.2, PI), (0.3, -0.2, PI));
        assert_eq!(angles(-PI, 0.0, 0.0).0, PI, "-pi is reported as pi: the range is (-pi, pi]");
        // 1004 rad of roll (the soak of issue 14) is 1004 - 160 * 2 pi
        let (phi, _, _) = angles(1004.0, 0.0, 0.0);
        assert!((phi - (1004.0 - 160.0 * 2.0 * PI)).abs() < 1e-9 && phi > -PI && phi <= PI, "{phi}");
        // theta beyond pi/2: the same attitude with phi and psi turned by pi
        let (phi, theta, psi) = angles(0.1, FRAC_PI_2 + 0.3, 0.2);
        assert!((theta - (FRAC_PI_2 - 0.3)).abs() < 1e-12);
        assert!((phi - (0.1 - PI)).abs() < 1e-12 && (psi - (0.2 - PI)).abs() < 1e-12);
        // the same attitude: the direction-cosine matrix (3-2-1 Euler) is the same
        let dcm = |phi: f64, theta: f64, psi: f64| {
            let (sf, cf, st, ct, sp, cp) = (phi.sin(), phi.cos(), theta.sin(), theta.cos(), psi.sin(), psi.cos());
            [
                [ct * cp, ct * sp, -st],
                [sf * st * cp - cf * sp, sf * st * sp + cf * cp, sf * ct],
                [cf * st * cp + sf * sp, cf * st * sp - sf * cp, cf * ct],
            ]
        };
        let (a, b) = (dcm(0.1, FRAC_PI_2 + 0.3, 0.2), dcm(phi, theta, psi));
        for i in 0..3 {
            for j in 0..3 {
                assert!((a[i][j] - b[i][j]).abs() < 1e-12, "{i}{j}");
            }
        }
        for k in -50..50 {
            let x = k as f64 * 0.37;
            let (phi, theta, psi) = angles(x, x, x);
            assert!(phi > -PI && phi <= PI && psi > -PI && psi <= PI && theta.abs() <= FRAC_PI_2, "{x}");
        }
    }

    #[test]
    fn the_budget_shrinks_with_the_blade_elements() {
        let p = |nr, nw| Parameters { nr, nw, ..Parameters::default() };
        assert_eq!(evaluation_budget(&p(10, 20)), EVALUATION_BUDGET);
        assert_eq!(evaluation_budget(&p(5, 12)), EVALUATION_BUDGET, "never more than at 200 elements");
        assert_eq!(evaluation_budget(&p(200, 720)), EVALUATION_BUDGET * 200 / 144_000);
    }
}

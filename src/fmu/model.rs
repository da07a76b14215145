//! [`HeliElastic`]: the kit's [`Model`] for the library's [`Simulation`].

use super::values::Values;
use crate::fmi::codec::{Reader, Writer};
use crate::fmi::machine::MachineState;
use crate::fmi::{Context, Experiment, Failure, Model};
use crate::physics::aircraft::Aircraft;
use crate::simulation::{Simulation, Snapshot};
use crate::vocabulary::variables::{Id, Output, Value, Var, VARIABLES};
use crate::vocabulary::{Outputs, Parameters};
use std::path::{Path, PathBuf};

/// The GUID of HeliElastic's modelDescription.xml: the 128-bit FNV-1a hash of the XML written
/// without its GUID, formatted like a UUID (computed by build.rs).
pub const GUID: &str = env!("HELIELASTIC_GUID");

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
        let aircraft = self.load_aircraft(&self.values.aircraft_file)?;
        let start_time = cx.experiment.start_time;
        let mut sim = Simulation::new(params.clone(), &aircraft, start_time)?;
        sim.set_inputs(self.values.inputs)?;
        cx.event(&format!("simulation built at t = {}", sim.time()));
        cx.event(&sim.helicopter().blade_summary());
        self.sim = Some(sim);
        self.sim_key = Some(SimKey { params, aircraft_file: self.values.aircraft_file.clone(), start_time });
        self.outputs = None;
        Ok(())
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
                Some(sim) => self.outputs = Some(sim.outputs()),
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
        HeliElastic { resources, values: Values::start(), sim: None, sim_key: None, outputs: None }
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

    fn set(&mut self, items: Vec<(Id, Value)>, _cx: &Context) -> Result<(), Failure> {
        let before = self.values.clone();
        let (mut params_changed, mut inputs_changed) = (false, false);
        for (id, value) in items {
            match id {
                Id::Input(_) => inputs_changed = true,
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
        }
        Ok(())
    }

    fn initialize(&mut self, cx: &Context) -> Result<(), Failure> {
        self.ensure_simulation(cx)
    }

    fn do_step(&mut self, t: f64, h: f64, _cx: &Context) -> Result<(), Failure> {
        let sim = self.sim.as_mut().ok_or_else(|| Failure::Error("there is no simulation".into()))?;
        self.outputs = None;
        let t_end = t + h;
        if let Err(e) = sim.advance(t_end) {
            return Err(Failure::Discard(format!("step from t = {t} to {t_end} failed and was not done: {e}")));
        }
        let o = sim.outputs();
        if let Some((out, x)) = o.first_non_finite() {
            let name = out.variable().name;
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
    }

    fn after_panic(&mut self) {
        self.outputs = None;
    }

    fn snapshot(&self) -> Option<Snapshot> {
        self.sim.as_ref().map(|s| s.snapshot())
    }

    /// The simulation is rebuilt first when the state comes from other parameters (for example
    /// a deserialized state in a fresh instance), straight from the snapshot (no second trim).
    fn restore(&mut self, items: Vec<(Id, Value)>, snapshot: &Option<Snapshot>, cx: &Context) -> Result<(), Failure> {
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
                match self.sim.as_mut() {
                    Some(sim) if self.sim_key.as_ref() == Some(&key) => sim.restore(snap)?,
                    _ => {
                        let aircraft = self.load_aircraft(&values.aircraft_file)?;
                        self.sim = Some(Simulation::from_snapshot(snap, &aircraft)?);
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

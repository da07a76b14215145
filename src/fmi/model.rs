//! What a model implements to be served by the kit as an FMI 2.0 Co-Simulation FMU: the
//! [`Model`] trait, and what the kit hands it ([`Context`], [`Experiment`]).

use super::categories::Category;
use super::codec::{Reader, Writer};
use super::failure::Failure;
use super::logging::Logger;
use super::machine::MachineState;
use super::types::{fmi2OK, fmi2Warning};
use super::values::{Value, Variable};
use std::cell::Cell;
use std::fmt::Debug;
use std::path::PathBuf;

/// What fmi2SetupExperiment set (§2.1.6).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Experiment {
    pub start_time: f64,
    pub tolerance: Option<f64>,
    pub stop_time: Option<f64>,
}

impl Default for Experiment {
    fn default() -> Self {
        Experiment { start_time: 0.0, tolerance: None, stop_time: None }
    }
}

/// Where the instance is when the kit calls the model.
pub struct Context<'a> {
    /// The state of the FMI state machine.
    pub state: MachineState,
    /// The communication point: the start time until the first step, then `t + h` of the last
    /// successful fmi2DoStep (FMI 2.0 §4.2.2).
    pub time: f64,
    pub experiment: &'a Experiment,
    pub(super) log: &'a Logger,
    /// A warning was logged during the call: it returns fmi2Warning (when it succeeds).
    pub(super) warned: Cell<bool>,
}

impl Context<'_> {
    /// Logs an event of the model (category `logEvents`, when enabled).
    pub fn event(&self, message: &str) {
        self.log.log(fmi2OK, Category::Events, message);
    }

    /// Logs a warning (category `logStatusWarning`, always passed on); the call then returns
    /// fmi2Warning instead of fmi2OK.
    pub fn warning(&self, message: &str) {
        self.warned.set(true);
        self.log.log(fmi2Warning, Category::Warning, message);
    }
}

/// A model served by the kit (`fmi2_exports!` emits the 34 C functions for a type that
/// implements it). The kit does everything FMI 2.0 defines: the C boundary (pointer checks,
/// panics caught), the state machine and the allowed calls, the variable lookup by value
/// reference with its type and causality/variability checks, the experiment and the
/// communication point, logging, FMU states and their serialization. The model does what is its
/// own: the values of its variables, what they must obey (the kit refuses no value), its
/// initialization and its step.
///
/// Every method that can fail returns a [`Failure`] whose message names the variable or thing
/// and the rule; a refused call must leave the model unchanged.
pub trait Model: Sized {
    /// Identifies a variable of the model's table (the `id` of its rows).
    type Id: Copy + PartialEq + Debug + 'static;
    /// What an FMU state holds of the model besides the values of its parameters and inputs
    /// (which the kit takes through [`Model::get`]).
    type Snapshot: Clone;

    /// The binary's name, in the lines written to stderr when there is no logger to call.
    const NAME: &'static str;
    /// `(modelIdentifier, GUID)` of each model this binary serves; fmi2Instantiate picks the one
    /// whose GUID it is given.
    const MODELS: &'static [(&'static str, &'static str)];
    /// Tag of this binary's `fmi2Component` objects (a best-effort check of the pointers it is
    /// given); its complement tags its `fmi2FMUstate` objects.
    const TAG: u64;
    /// The first bytes of its serialized FMU states.
    const MAGIC: &'static [u8; 16];
    /// The environment variable which, set to `1` at fmi2Instantiate, enables the panic hook
    /// of that instance (see the kit's documentation, `super`).
    const TEST_PANIC_ENV: &'static str;

    /// A new instance of model `index` of [`Model::MODELS`], with the start values;
    /// `resources` is the directory named by fmuResourceLocation, or why there is none.
    fn instantiate(index: usize, resources: Result<PathBuf, String>) -> Self;

    /// The variable table of the instance's model.
    fn variables(&self) -> &'static [Variable<Self::Id>];

    /// The value of a variable (its type is the row's). Called in initialization mode and
    /// after (outputs) or in any state (parameters and inputs, for FMU states).
    fn get(&mut self, id: Self::Id, cx: &Context) -> Result<Value, Failure>;

    /// Sets values (each of its row's type, settable now), all or none.
    fn set(&mut self, values: Vec<(Self::Id, Value)>, cx: &Context) -> Result<(), Failure>;

    /// fmi2ExitInitializationMode: the model must be ready to step from `cx.experiment`'s
    /// start time. On failure the instance stays in initialization mode.
    fn initialize(&mut self, cx: &Context) -> Result<(), Failure>;

    /// fmi2DoStep from `t` (the communication point) to `t + h` (the kit has checked that
    /// `t + h > t` in floating point). [`Failure::Discard`]: the step was not done and the model
    /// is as before it; [`Failure::DiscardAt`]: the step ended early, the model is at the time
    /// given (the instance goes to `step failed` in both cases, fmi2LastSuccessfulTime telling
    /// where it is).
    fn do_step(&mut self, t: f64, h: f64, cx: &Context) -> Result<(), Failure>;

    /// fmi2Reset: back to the start values, as after instantiation.
    fn reset(&mut self, cx: &Context);

    /// After a panic caught at the C boundary (the instance goes to the error state): forget
    /// what may be half-updated (caches). Nothing by default.
    fn after_panic(&mut self) {}

    /// The model's part of an FMU state, refused when it could not be restored (for example a
    /// non-finite value): fmi2GetFMUstate never hands out a state that fmi2SetFMUstate refuses.
    fn snapshot(&self) -> Result<Self::Snapshot, Failure>;

    /// Puts the model where an FMU state was taken: `values` are the parameters and inputs it
    /// held (start values for those missing), `cx` has the state's machine state, time and
    /// experiment. The model checks that they obey their rules and agree with `snapshot` (a
    /// deserialized state may have been forged); on failure nothing changes.
    fn restore(
        &mut self,
        values: Vec<(Self::Id, Value)>,
        snapshot: &Self::Snapshot,
        cx: &Context,
    ) -> Result<(), Failure>;

    /// Whether the parameters and inputs `values` of an FMU state (with its machine state,
    /// time and experiment in `cx`) obey their rules and agree with the model's part
    /// `snapshot`: run on every deserialized state, so that a corrupted or forged one is refused
    /// by fmi2DeSerializeFMUstate. Nothing is checked by default.
    fn check_state(_values: &[(Self::Id, Value)], _snapshot: &Self::Snapshot, _cx: &Context) -> Result<(), Failure> {
        Ok(())
    }

    /// Writes the model's part of a serialized FMU state (after the kit's part).
    fn write_snapshot(snapshot: &Self::Snapshot, w: &mut Writer);

    /// Reads what [`Model::write_snapshot`] wrote (the kit refuses trailing bytes).
    fn read_snapshot(r: &mut Reader) -> Result<Self::Snapshot, String>;
}

//! One FMU instance (`fmi2Component`) of a model `M`: the state machine of FMI 2.0
//! Co-Simulation (§4.2.4), the variable access (§2.1.7) with its checks, the experiment and
//! the communication point (§2.1.6, §4.2.2), the FMU states (§2.1.8), the panic hook, and the
//! model. Everything an instance needs is inside this heap object; there is no global mutable
//! state, so any number of instances can live in one process and be stepped from different
//! threads (each instance by one thread at a time, as FMI 2.0 requires).
//!
//! The methods take Rust slices and values (`boundary.rs` turns the C arguments into them) and
//! return the refusal of a call as a [`Failure`] without the function name (the boundary logs it
//! once, `fmi2SetReal: unknown value reference 9999`). A refused call changes nothing; only a
//! panic moves the instance to the error state.

use super::categories::Category;
use super::failure::Failure;
use super::logging::Logger;
use super::machine::{self, MachineState as S};
use super::model::{Context, Experiment, Model};
use super::state::FmuState;
use super::types::*;
use super::values::{self, Causality, Type, Value, Variable};
use std::cell::Cell;
use std::collections::HashSet;
use std::ffi::CString;
use std::path::PathBuf;

type Outcome = Result<fmi2Status, Failure>;

/// The hidden Integer variable of the panic hook (see the kit's documentation, `super`).
pub const TEST_PANIC_VR: u32 = 0x7FFF_FF00;

fn refuse<T>(message: String) -> Result<T, Failure> {
    Err(Failure::Error(message))
}

/// The context of the model where the FMU state `st` was taken (its machine state, time and
/// experiment).
fn state_context<'a, M: Model>(st: &'a FmuState<M>, log: &'a Logger) -> Context<'a> {
    Context { state: st.machine, time: st.time, experiment: &st.experiment, log, warned: Cell::new(false) }
}

/// The status of a model call that succeeded: fmi2Warning when it logged a warning.
fn status_of(cx: &Context) -> fmi2Status {
    if cx.warned.get() {
        fmi2Warning
    } else {
        fmi2OK
    }
}

/// One FMU instance.
pub struct Instance<M: Model> {
    /// `M::TAG` while the instance is alive.
    pub tag: u64,
    /// The index of the model in `M::MODELS`.
    index: usize,
    pub log: Logger,
    /// The panic hook is enabled (`M::TEST_PANIC_ENV` was `1` at instantiation): the hidden
    /// Integer variable [`TEST_PANIC_VR`] is accepted.
    test_hooks: bool,
    /// The next fmi2DoStep panics (test hook).
    panic_armed: bool,
    pub state: S,
    experiment: Experiment,
    /// The communication point (see [`Context::time`]).
    time: f64,
    /// The strings handed out by the last fmi2GetString (valid until the next one).
    strings: Vec<CString>,
    /// The addresses of the FMU states this instance handed out and the importer has not freed
    /// (fmi2GetFMUstate, fmi2DeSerializeFMUstate): `boundary.rs` frees them with the instance.
    pub states: HashSet<usize>,
    model: M,
}

impl<M: Model> Instance<M> {
    /// fmi2Instantiate after its argument checks (boundary.rs): model `index` of `M::MODELS`,
    /// logging through `callbacks` as `name` (all categories when `logging_on`).
    pub fn new(
        index: usize,
        callbacks: fmi2CallbackFunctions,
        name: CString,
        logging_on: bool,
        resources: Result<PathBuf, String>,
        test_hooks: bool,
    ) -> Instance<M> {
        Instance {
            tag: M::TAG,
            index,
            log: Logger::new(callbacks, name, logging_on),
            test_hooks,
            panic_armed: false,
            state: S::Instantiated,
            experiment: Experiment::default(),
            time: 0.0,
            strings: Vec::new(),
            states: HashSet::new(),
            model: M::instantiate(index, resources),
        }
    }

    /// The model's name and GUID.
    pub fn model_id(&self) -> (&'static str, &'static str) {
        M::MODELS[self.index]
    }

    fn table(&self) -> &'static [Variable<M::Id>] {
        self.model.variables()
    }

    /// The model and the context of a call to it (split borrows of the instance).
    fn model(&mut self) -> (&mut M, Context<'_>) {
        let cx = Context {
            state: self.state,
            time: self.time,
            experiment: &self.experiment,
            log: &self.log,
            warned: Cell::new(false),
        };
        (&mut self.model, cx)
    }

    fn event(&self, message: &str) {
        self.log.log(fmi2OK, Category::Events, message);
    }

    /// After a panic caught at the C boundary: the error state (§2.1.3 fmi2Error), from which
    /// fmi2Reset, fmi2SetFMUstate or fmi2FreeInstance recover.
    pub fn enter_error_state(&mut self, function: &str, panic_message: &str) {
        self.state = S::Error;
        self.panic_armed = false;
        self.model.after_panic();
        self.log.log(
            fmi2Error,
            Category::Error,
            &format!(
                "{function}: internal error (panic: {panic_message}); the instance is now in the error state: \
                 call fmi2Reset, fmi2SetFMUstate or fmi2FreeInstance"
            ),
        );
    }

    // ------------------------------------------------------------------ logging (§2.1.5)

    pub fn set_debug_logging(&mut self, on: bool, categories: &[String]) -> Outcome {
        self.log.set_debug_logging(on, categories)?;
        Ok(fmi2OK)
    }

    // ------------------------------------------------------------------ state machine (§4.2.4)

    /// fmi2SetupExperiment (§2.1.6).
    pub fn setup_experiment(&mut self, tolerance: Option<f64>, start_time: f64, stop_time: Option<f64>) -> Outcome {
        self.state.require(&[S::Instantiated])?;
        if !start_time.is_finite() {
            return refuse(format!("startTime = {start_time} is not a finite number"));
        }
        if let Some(tol) = tolerance {
            if !(tol.is_finite() && tol > 0.0) {
                return refuse(format!("tolerance = {tol} must be a positive finite number"));
            }
        }
        if let Some(stop) = stop_time {
            if !(stop.is_finite() && stop >= start_time) {
                return refuse(format!("stopTime = {stop} must be finite and not before startTime = {start_time}"));
            }
        }
        self.experiment = Experiment { start_time, tolerance, stop_time };
        self.time = start_time;
        Ok(fmi2OK)
    }

    /// fmi2EnterInitializationMode.
    pub fn enter_initialization_mode(&mut self) -> Outcome {
        self.state.require(&[S::Instantiated])?;
        self.state = S::InitializationMode;
        self.time = self.experiment.start_time;
        self.event("entered initialization mode");
        Ok(fmi2OK)
    }

    /// fmi2ExitInitializationMode: the model initializes; on failure the instance stays in
    /// initialization mode.
    pub fn exit_initialization_mode(&mut self) -> Outcome {
        self.state.require(&[S::InitializationMode])?;
        let (model, cx) = self.model();
        model.initialize(&cx)?;
        let status = status_of(&cx);
        self.state = S::StepComplete;
        self.event(&format!("initialization done, t = {}", self.time));
        Ok(status)
    }

    /// fmi2Terminate.
    pub fn terminate(&mut self) -> Outcome {
        self.state.require(&[S::StepComplete, S::StepFailed])?;
        self.state = S::Terminated;
        self.event("terminated");
        Ok(fmi2OK)
    }

    /// fmi2Reset: back to the instantiated state with the start values and the default
    /// experiment; the logging settings are kept.
    pub fn reset(&mut self) -> Outcome {
        self.state.require(machine::ANY)?;
        self.state = S::Instantiated;
        self.experiment = Experiment::default();
        self.time = 0.0;
        self.panic_armed = false;
        self.strings.clear();
        let (model, cx) = self.model();
        model.reset(&cx);
        self.event("reset to the instantiated state");
        Ok(fmi2OK)
    }

    /// fmi2DoStep (§4.2.2): from `t`, which must be the communication point within
    /// 1e-9·max(1, |t|), to `t + h`, not beyond the stop time. A step the model could not do
    /// returns fmi2Discard and leaves the instance in `step failed` with the state before the
    /// step; fmi2SetFMUstate, fmi2Reset or fmi2Terminate continue from there.
    pub fn do_step(&mut self, t: f64, h: f64) -> Outcome {
        self.state.require(&[S::StepComplete])?;
        if self.log.logs(Category::All) {
            self.log.log(
                fmi2OK,
                Category::All,
                &format!("fmi2DoStep(currentCommunicationPoint = {t}, communicationStepSize = {h})"),
            );
        }
        if !t.is_finite() || !h.is_finite() || h <= 0.0 {
            return refuse(format!(
                "currentCommunicationPoint = {t} must be finite and communicationStepSize = {h} finite and positive"
            ));
        }
        let now = self.time;
        if (t - now).abs() > 1e-9 * t.abs().max(1.0) {
            return refuse(format!("currentCommunicationPoint = {t} is not the time of the FMU, {now}"));
        }
        let t_end = t + h;
        if !(t_end > t) {
            return refuse(format!(
                "communicationStepSize = {h} does not advance currentCommunicationPoint = {t}: t + h = t in \
                 floating point (the time cannot move at this magnitude)"
            ));
        }
        if let Some(stop) = self.experiment.stop_time {
            if t_end > stop + 1e-9 * stop.abs().max(1.0) {
                return refuse(format!(
                    "the step to {t_end} goes beyond the stopTime {stop} set by fmi2SetupExperiment"
                ));
            }
        }
        if self.panic_armed {
            self.panic_armed = false;
            panic!("test panic injected through value reference {TEST_PANIC_VR:#x} ({}=1)", M::TEST_PANIC_ENV);
        }
        let (model, cx) = self.model();
        let result = model.do_step(t, h, &cx);
        let status = status_of(&cx);
        match result {
            Ok(()) => {
                self.time = t_end;
                Ok(status)
            }
            Err(f @ Failure::Discard(_)) => {
                self.state = S::StepFailed;
                Err(f)
            }
            Err(Failure::DiscardAt(at, message)) => {
                // the model stopped inside the step: it is at `at` (t < at <= t + h)
                self.time = at.clamp(t, t_end);
                self.state = S::StepFailed;
                Err(Failure::DiscardAt(at, message))
            }
            Err(f) => Err(f),
        }
    }

    /// fmi2GetRealStatus(fmi2LastSuccessfulTime) (§4.2.3): the last communication point reached.
    pub fn last_successful_time(&self) -> Result<f64, Failure> {
        self.state.require(machine::AFTER_STEP)?;
        Ok(self.time)
    }

    /// The fmi2GetXXXStatus functions are allowed now.
    pub fn require_status_state(&self) -> Result<(), Failure> {
        self.state.require(machine::AFTER_STEP)
    }

    // ------------------------------------------------------------------ variables (§2.1.7)

    fn get(&mut self, vr: u32, ty: Type) -> Result<Value, Failure> {
        let v = values::lookup(self.table(), vr, ty)?;
        let (model, cx) = self.model();
        let value = model.get(v.id, &cx)?;
        debug_assert_eq!(value.ty(), ty, "{}: the model returned a value of another type", v.name);
        Ok(value)
    }

    pub fn get_real(&mut self, vrs: &[u32], out: &mut [f64]) -> Outcome {
        self.state.require(machine::GET)?;
        for (vr, o) in vrs.iter().zip(out.iter_mut()) {
            if let Value::Real(x) = self.get(*vr, Type::Real)? {
                *o = x;
            }
        }
        Ok(fmi2OK)
    }

    pub fn get_integer(&mut self, vrs: &[u32], out: &mut [i32]) -> Outcome {
        self.state.require(machine::GET)?;
        for (vr, o) in vrs.iter().zip(out.iter_mut()) {
            if *vr == TEST_PANIC_VR && self.test_hooks {
                *o = self.panic_armed as i32;
            } else if let Value::Integer(i) = self.get(*vr, Type::Integer)? {
                *o = i;
            }
        }
        Ok(fmi2OK)
    }

    pub fn get_boolean(&mut self, vrs: &[u32], out: &mut [fmi2Boolean]) -> Outcome {
        self.state.require(machine::GET)?;
        for (vr, o) in vrs.iter().zip(out.iter_mut()) {
            if let Value::Boolean(b) = self.get(*vr, Type::Boolean)? {
                *o = if b { fmi2True } else { fmi2False };
            }
        }
        Ok(fmi2OK)
    }

    /// fmi2GetString: the returned pointers stay valid until the next fmi2GetString call (or
    /// fmi2Reset / fmi2FreeInstance); they point into strings stored in the instance.
    pub fn get_string(&mut self, vrs: &[u32], out: &mut [fmi2String]) -> Outcome {
        self.state.require(machine::GET)?;
        let mut strings = Vec::with_capacity(vrs.len());
        for vr in vrs {
            if let Value::String(s) = self.get(*vr, Type::String)? {
                strings.push(CString::new(s.replace('\0', " ")).unwrap_or_default());
            }
        }
        self.strings = strings;
        for (o, s) in out.iter_mut().zip(self.strings.iter()) {
            *o = s.as_ptr();
        }
        Ok(fmi2OK)
    }

    /// Sets values: each is checked (value reference, type, settable now) before the model
    /// gets them all, so that a refused call changes nothing.
    fn set(&mut self, items: impl Iterator<Item = (u32, Value)>) -> Outcome {
        self.state.require(machine::SET)?;
        let table = self.table();
        let mut checked = Vec::with_capacity(items.size_hint().0);
        let mut hook = None;
        for (vr, value) in items {
            if vr == TEST_PANIC_VR && self.test_hooks && value.ty() == Type::Integer {
                hook = Some(value);
                continue;
            }
            let v = values::lookup(table, vr, value.ty())?;
            values::check_settable(v, self.state)?;
            checked.push((v.id, value));
        }
        let mut status = fmi2OK;
        if !checked.is_empty() {
            let (model, cx) = self.model();
            model.set(checked, &cx)?;
            status = status_of(&cx);
        }
        match hook {
            Some(Value::Integer(0)) => self.panic_armed = false,
            Some(Value::Integer(1)) => self.panic_armed = true,
            Some(Value::Integer(2)) => panic!("test panic injected through value reference {TEST_PANIC_VR:#x}"),
            Some(other) => return refuse(format!("test hook value {other:?} is not 0, 1 or 2")),
            None => {}
        }
        Ok(status)
    }

    pub fn set_real(&mut self, vrs: &[u32], vals: &[f64]) -> Outcome {
        self.set(vrs.iter().zip(vals).map(|(vr, x)| (*vr, Value::Real(*x))))
    }

    pub fn set_integer(&mut self, vrs: &[u32], vals: &[i32]) -> Outcome {
        self.set(vrs.iter().zip(vals).map(|(vr, x)| (*vr, Value::Integer(*x))))
    }

    pub fn set_boolean(&mut self, vrs: &[u32], vals: &[fmi2Boolean]) -> Outcome {
        self.set(vrs.iter().zip(vals).map(|(vr, x)| (*vr, Value::Boolean(*x != fmi2False))))
    }

    pub fn set_string(&mut self, vrs: &[u32], vals: Vec<String>) -> Outcome {
        self.set(vrs.iter().zip(vals).map(|(vr, s)| (*vr, Value::String(s))))
    }

    // ------------------------------------------------------------------ FMU states (§2.1.8)

    /// The FMU-state functions are allowed now (in every state).
    pub fn require_state_functions(&self) -> Result<(), Failure> {
        self.state.require(machine::ANY)
    }

    /// fmi2GetFMUstate: a copy of everything (state machine, experiment, time, the parameters
    /// and inputs, the model's snapshot).
    pub fn get_state(&mut self) -> Result<FmuState<M>, Failure> {
        self.require_state_functions()?;
        let mut values = Vec::new();
        for v in self.table().iter().filter(|v| v.causality != Causality::Output) {
            let (model, cx) = self.model();
            values.push((v.id, model.get(v.id, &cx)?));
        }
        Ok(FmuState {
            tag: !M::TAG,
            model: self.index,
            machine: self.state,
            experiment: self.experiment,
            time: self.time,
            values,
            snapshot: self.model.snapshot()?,
        })
    }

    /// fmi2SetFMUstate: puts the instance where `st` was taken (also from `step failed` or
    /// `error`); on failure nothing changes.
    pub fn set_state(&mut self, st: &FmuState<M>) -> Outcome {
        self.require_state_functions()?;
        if st.model != self.index {
            return refuse(format!(
                "the FMU state is one of {}, not of {}",
                M::MODELS.get(st.model).map_or("another model", |m| m.0),
                self.model_id().0
            ));
        }
        let cx = state_context(st, &self.log);
        self.model.restore(st.values.clone(), &st.snapshot, &cx)?;
        self.state = st.machine;
        self.experiment = st.experiment;
        self.time = st.time;
        self.panic_armed = false;
        Ok(fmi2OK)
    }

    /// fmi2SerializeFMUstate's bytes of `st`.
    pub fn serialize(&self, st: &FmuState<M>) -> Result<Vec<u8>, Failure> {
        self.require_state_functions()?;
        Ok(st.to_bytes(self.model_id().1, self.table()))
    }

    /// fmi2DeSerializeFMUstate: a state of this instance's model from `bytes`.
    pub fn deserialize(&self, bytes: &[u8]) -> Result<FmuState<M>, Failure> {
        self.require_state_functions()?;
        let st: FmuState<M> =
            FmuState::from_bytes(bytes, self.index, self.model_id().1, self.table()).map_err(Failure::Error)?;
        let cx = state_context(&st, &self.log);
        M::check_state(&st.values, &st.snapshot, &cx)?;
        Ok(st)
    }
}

//! The C boundary, with `ffi.rs` (C arrays, strings, the logger call) the only place of the kit
//! (and of the crate) with `unsafe` code: the checks of the pointers an importer passes (a NULL
//! or foreign `fmi2Component`, value-reference array, value array, string or FMU-state pointer
//! is refused with a message) and the panic boundary: every function runs its body inside
//! `std::panic::catch_unwind`, so that no panic crosses into C; a caught panic is logged, puts
//! the instance in the error state and returns fmi2Error.
//!
//! One generic function here per FMI 2.0 function (common §2.1 and Co-Simulation §4.2), with
//! the standard's name and C signature; `fmi2_exports!` (`export.rs`) emits the `extern "C"`
//! symbols that call them for a model type. A NULL or foreign `fmi2Component` cannot be logged
//! through a logger (there is none to call): the call returns fmi2Error and writes one line to
//! stderr.

#![allow(unsafe_code, non_snake_case, clippy::missing_safety_doc)]

use super::categories::Category;
use super::failure::Failure;
use super::ffi::{c_str, call_logger, null_arg, out, slice_in, slice_out, strings_in};
use super::instance::Instance;
use super::model::Model;
use super::state::FmuState;
use super::types::*;
use super::uri::resource_dir_from_uri;
use std::ffi::{CStr, CString};
use std::os::raw::c_char;
use std::panic::{catch_unwind, AssertUnwindSafe};

type Outcome = Result<fmi2Status, Failure>;

fn panic_message(payload: &(dyn std::any::Any + Send)) -> String {
    if let Some(s) = payload.downcast_ref::<&str>() {
        s.to_string()
    } else if let Some(s) = payload.downcast_ref::<String>() {
        s.clone()
    } else {
        "unknown panic payload".to_string()
    }
}

/// The instance behind `c`, if `c` looks like one of this binary's.
///
/// # Safety
/// `c` must be NULL or a pointer returned by fmi2Instantiate and not yet freed.
unsafe fn instance<'a, M: Model>(c: fmi2Component, function: &str) -> Option<&'a mut Instance<M>> {
    if c.is_null() {
        eprintln!("{}: {function} called with a NULL fmi2Component", M::NAME);
        return None;
    }
    // SAFETY: a pointer of ours (the caller's contract) points to a live Instance<M>; the tag
    // catches some foreign pointers before any other field is used.
    let inst = unsafe { &mut *(c as *mut Instance<M>) };
    if inst.tag != M::TAG {
        eprintln!("{}: {function} called with a pointer that is not one of its fmi2Component", M::NAME);
        return None;
    }
    Some(inst)
}

/// Runs `body` on the instance `c`: logs the call (category `logAll`), logs a refusal with the
/// function name in front, catches panics.
///
/// # Safety
/// As [`instance`]; `body` may dereference the raw arguments it captured only as documented by
/// the FMI 2.0 signature of `function`.
unsafe fn with_instance<M: Model>(
    c: fmi2Component,
    function: &'static str,
    body: impl FnOnce(&mut Instance<M>) -> Outcome,
) -> fmi2Status {
    // SAFETY: the caller's contract.
    let Some(inst) = (unsafe { instance::<M>(c, function) }) else { return fmi2Error };
    if inst.log.logs(Category::All) {
        inst.log.log(fmi2OK, Category::All, function);
    }
    match catch_unwind(AssertUnwindSafe(|| body(&mut *inst))) {
        Ok(Ok(status)) => status,
        Ok(Err(failure)) => {
            inst.log.failure(function, &failure);
            failure.status()
        }
        Err(payload) => {
            let msg = panic_message(&*payload);
            // The instance may be half-updated: it goes to the error state. Logging itself is
            // guarded too, so that nothing unwinds into C.
            let _ = catch_unwind(AssertUnwindSafe(|| inst.enter_error_state(function, &msg)));
            fmi2Error
        }
    }
}

/// The FMU state behind `p`.
///
/// # Safety
/// `p` NULL or a pointer produced by fmi2GetFMUstate / fmi2DeSerializeFMUstate, not freed.
unsafe fn fmu_state<'a, M: Model>(p: fmi2FMUstate, name: &str) -> Result<&'a mut FmuState<M>, Failure> {
    if p.is_null() {
        return Err(null_arg(name));
    }
    // SAFETY: the caller's contract; the tag catches some foreign pointers.
    let st = unsafe { &mut *(p as *mut FmuState<M>) };
    if st.tag != !M::TAG {
        return Err(Failure::Error(format!("`{name}` is not an FMU state of {}", M::NAME)));
    }
    Ok(st)
}

/// Stores `st` in `*slot`: reuses the state `*slot` points to when not NULL (§2.1.8).
///
/// # Safety
/// `slot` NULL or writable; `*slot` NULL or one of our states.
unsafe fn store_state<M: Model>(
    inst: &mut Instance<M>,
    slot: *mut fmi2FMUstate,
    name: &str,
    st: FmuState<M>,
) -> Result<(), Failure> {
    // SAFETY: the caller's contract.
    let slot = unsafe { out(slot, name)? };
    if slot.is_null() {
        let p = Box::into_raw(Box::new(st));
        // the instance frees it at fmi2FreeInstance if the importer does not
        inst.states.insert(p as usize);
        *slot = p as fmi2FMUstate;
    } else {
        // SAFETY: the caller's contract.
        *unsafe { fmu_state::<M>(*slot, &format!("*{name}"))? } = st;
    }
    Ok(())
}

fn unsupported(what: &str) -> Outcome {
    Err(Failure::Error(format!("not supported ({what})")))
}

// ================================================================ §2.1.4 inquire version

/// `fmi2GetTypesPlatform` (§2.1.4): "default".
pub fn fmi2GetTypesPlatform() -> *const c_char {
    c"default".as_ptr()
}

/// `fmi2GetVersion` (§2.1.4): "2.0".
pub fn fmi2GetVersion() -> *const c_char {
    c"2.0".as_ptr()
}

// ================================================================ §2.1.5 creation, logging

/// `fmi2SetDebugLogging` (§2.1.5): no categories means all of them.
pub unsafe fn fmi2SetDebugLogging<M: Model>(
    c: fmi2Component,
    loggingOn: fmi2Boolean,
    nCategories: usize,
    categories: *const fmi2String,
) -> fmi2Status {
    unsafe {
        with_instance::<M>(c, "fmi2SetDebugLogging", |inst| {
            let names = strings_in(categories, nCategories, "categories", false)?;
            inst.set_debug_logging(loggingOn != fmi2False, &names)
        })
    }
}

/// `fmi2Instantiate` (§2.1.5; `visible` is not passed: there is no user interface). Returns NULL (after logging why, when a logger exists) for a
/// NULL `functions` or logger, a NULL or blank instance name, `fmuType` other than
/// fmi2CoSimulation, or a GUID that is none of `M::MODELS`. The panic hook is enabled when the
/// environment variable `M::TEST_PANIC_ENV` is `1` at this call.
pub unsafe fn fmi2Instantiate<M: Model>(
    instanceName: fmi2String,
    fmuType: fmi2Type,
    fmuGUID: fmi2String,
    fmuResourceLocation: fmi2String,
    functions: *const fmi2CallbackFunctions,
    loggingOn: fmi2Boolean,
) -> fmi2Component {
    let result = catch_unwind(AssertUnwindSafe(|| -> fmi2Component {
        if functions.is_null() {
            eprintln!("{}: fmi2Instantiate called with NULL callback functions", M::NAME);
            return std::ptr::null_mut();
        }
        // SAFETY: not NULL, and the importer's callback structure (FMI calling convention).
        let callbacks = unsafe { *functions };
        if callbacks.logger.is_none() {
            eprintln!("{}: fmi2Instantiate called without a logger callback", M::NAME);
            return std::ptr::null_mut();
        }
        // SAFETY: strings NULL or NUL-terminated (FMI calling convention), here and below.
        let raw_name = unsafe { c_str(instanceName) };
        let name_for_log = raw_name.map(CStr::to_owned).unwrap_or_else(|| CString::new(M::NAME).unwrap_or_default());
        let fail = |msg: &str| -> fmi2Component {
            call_logger(&callbacks, &name_for_log, fmi2Error, Category::Error, &format!("fmi2Instantiate: {msg}"));
            std::ptr::null_mut()
        };
        let name = match raw_name {
            None => return fail("instanceName is NULL"),
            Some(s) if s.to_string_lossy().trim().is_empty() => return fail("instanceName is blank"),
            Some(s) => s.to_owned(),
        };
        if fmuType != fmi2CoSimulation {
            return fail(&format!(
                "fmuType = {fmuType} is not supported: {} is a Co-Simulation FMU only (fmi2CoSimulation = 1)",
                M::NAME
            ));
        }
        let Some(guid) = (unsafe { c_str(fmuGUID) }) else { return fail("fmuGUID is NULL") };
        let Some(index) = M::MODELS.iter().position(|(_, g)| guid.to_bytes() == g.as_bytes()) else {
            let ours: Vec<String> = M::MODELS.iter().map(|(m, g)| format!("{m}, `{g}`")).collect();
            return fail(&format!(
                "fmuGUID `{}` is not the GUID of {} (modelDescription.xml and binary differ)",
                guid.to_string_lossy(),
                ours.join(", or of ")
            ));
        };
        let resources = match unsafe { c_str(fmuResourceLocation) }.map(|s| s.to_string_lossy()) {
            None => Err("no fmuResourceLocation was given".to_string()),
            Some(s) if s.trim().is_empty() => Err("fmuResourceLocation is empty".to_string()),
            Some(s) => resource_dir_from_uri(&s),
        };
        let test_hooks = std::env::var(M::TEST_PANIC_ENV).is_ok_and(|v| v == "1");
        let inst = Instance::<M>::new(index, callbacks, name, loggingOn != fmi2False, resources, test_hooks);
        if test_hooks {
            let msg = format!("{}=1: the panic-injection test hook is enabled", M::TEST_PANIC_ENV);
            inst.log.log(fmi2Warning, Category::Warning, &msg);
        }
        let (model, guid) = M::MODELS[index];
        inst.log.log(fmi2OK, Category::Events, &format!("instantiated {model} (GUID {guid})"));
        Box::into_raw(Box::new(inst)) as fmi2Component
    }));
    match result {
        Ok(c) => c,
        Err(payload) => {
            eprintln!("{}: fmi2Instantiate: internal error (panic: {})", M::NAME, panic_message(&*payload));
            std::ptr::null_mut()
        }
    }
}

/// `fmi2FreeInstance` (§2.1.5). NULL is ignored.
pub unsafe fn fmi2FreeInstance<M: Model>(c: fmi2Component) {
    if c.is_null() {
        return;
    }
    // SAFETY: the caller's contract (NULL or ours, not yet freed; not used afterwards).
    let Some(inst) = (unsafe { instance::<M>(c, "fmi2FreeInstance") }) else { return };
    // SAFETY: a live instance; the tag is cleared so that a second free is refused.
    unsafe { std::ptr::write_volatile(&mut inst.tag, 0) };
    // the FMU states the importer did not free (FMI 2.0 §2.1.8: they belong to the instance)
    for p in std::mem::take(&mut inst.states) {
        let st = p as *mut FmuState<M>;
        // SAFETY: a Box of store_state not freed by fmi2FreeFMUstate (which removes it from the
        // set); its tag is cleared so that a later use of the dangling pointer is refused when
        // the memory still holds it.
        unsafe { std::ptr::write_volatile(&mut (*st).tag, 0) };
        let b = unsafe { Box::from_raw(st) };
        let _ = catch_unwind(AssertUnwindSafe(move || drop(b)));
    }
    // SAFETY: the Box made by fmi2Instantiate.
    let b = unsafe { Box::from_raw(c as *mut Instance<M>) };
    let _ = catch_unwind(AssertUnwindSafe(move || drop(b)));
}

// ================================================================ §2.1.6 initialization

/// `fmi2SetupExperiment` (§2.1.6).
pub unsafe fn fmi2SetupExperiment<M: Model>(
    c: fmi2Component,
    toleranceDefined: fmi2Boolean,
    tolerance: fmi2Real,
    startTime: fmi2Real,
    stopTimeDefined: fmi2Boolean,
    stopTime: fmi2Real,
) -> fmi2Status {
    unsafe {
        with_instance::<M>(c, "fmi2SetupExperiment", |inst| {
            let tol = (toleranceDefined != fmi2False).then_some(tolerance);
            let stop = (stopTimeDefined != fmi2False).then_some(stopTime);
            inst.setup_experiment(tol, startTime, stop)
        })
    }
}

/// `fmi2EnterInitializationMode` (§2.1.6).
pub unsafe fn fmi2EnterInitializationMode<M: Model>(c: fmi2Component) -> fmi2Status {
    unsafe { with_instance::<M>(c, "fmi2EnterInitializationMode", |inst| inst.enter_initialization_mode()) }
}

/// `fmi2ExitInitializationMode` (§2.1.6).
pub unsafe fn fmi2ExitInitializationMode<M: Model>(c: fmi2Component) -> fmi2Status {
    unsafe { with_instance::<M>(c, "fmi2ExitInitializationMode", |inst| inst.exit_initialization_mode()) }
}

/// `fmi2Terminate` (§2.1.6).
pub unsafe fn fmi2Terminate<M: Model>(c: fmi2Component) -> fmi2Status {
    unsafe { with_instance::<M>(c, "fmi2Terminate", |inst| inst.terminate()) }
}

/// `fmi2Reset` (§2.1.6).
pub unsafe fn fmi2Reset<M: Model>(c: fmi2Component) -> fmi2Status {
    unsafe { with_instance::<M>(c, "fmi2Reset", |inst| inst.reset()) }
}

// ================================================================ §2.1.7 get and set values

/// `fmi2GetReal` (§2.1.7).
pub unsafe fn fmi2GetReal<M: Model>(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *mut fmi2Real,
) -> fmi2Status {
    unsafe {
        with_instance::<M>(c, "fmi2GetReal", |inst| {
            inst.get_real(slice_in(vr, nvr, "vr")?, slice_out(value, nvr, "value")?)
        })
    }
}

/// `fmi2GetInteger` (§2.1.7).
pub unsafe fn fmi2GetInteger<M: Model>(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *mut fmi2Integer,
) -> fmi2Status {
    unsafe {
        with_instance::<M>(c, "fmi2GetInteger", |inst| {
            inst.get_integer(slice_in(vr, nvr, "vr")?, slice_out(value, nvr, "value")?)
        })
    }
}

/// `fmi2GetBoolean` (§2.1.7).
pub unsafe fn fmi2GetBoolean<M: Model>(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *mut fmi2Boolean,
) -> fmi2Status {
    unsafe {
        with_instance::<M>(c, "fmi2GetBoolean", |inst| {
            inst.get_boolean(slice_in(vr, nvr, "vr")?, slice_out(value, nvr, "value")?)
        })
    }
}

/// `fmi2GetString` (§2.1.7): the strings stay valid until the next fmi2GetString call on this
/// instance (or its fmi2Reset / fmi2FreeInstance).
pub unsafe fn fmi2GetString<M: Model>(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *mut fmi2String,
) -> fmi2Status {
    unsafe {
        with_instance::<M>(c, "fmi2GetString", |inst| {
            inst.get_string(slice_in(vr, nvr, "vr")?, slice_out(value, nvr, "value")?)
        })
    }
}

/// `fmi2SetReal` (§2.1.7).
pub unsafe fn fmi2SetReal<M: Model>(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *const fmi2Real,
) -> fmi2Status {
    unsafe {
        with_instance::<M>(c, "fmi2SetReal", |inst| {
            inst.set_real(slice_in(vr, nvr, "vr")?, slice_in(value, nvr, "value")?)
        })
    }
}

/// `fmi2SetInteger` (§2.1.7).
pub unsafe fn fmi2SetInteger<M: Model>(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *const fmi2Integer,
) -> fmi2Status {
    unsafe {
        with_instance::<M>(c, "fmi2SetInteger", |inst| {
            inst.set_integer(slice_in(vr, nvr, "vr")?, slice_in(value, nvr, "value")?)
        })
    }
}

/// `fmi2SetBoolean` (§2.1.7).
pub unsafe fn fmi2SetBoolean<M: Model>(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *const fmi2Boolean,
) -> fmi2Status {
    unsafe {
        with_instance::<M>(c, "fmi2SetBoolean", |inst| {
            inst.set_boolean(slice_in(vr, nvr, "vr")?, slice_in(value, nvr, "value")?)
        })
    }
}

/// `fmi2SetString` (§2.1.7): the strings are copied; each must be UTF-8.
pub unsafe fn fmi2SetString<M: Model>(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *const fmi2String,
) -> fmi2Status {
    unsafe {
        with_instance::<M>(c, "fmi2SetString", |inst| {
            inst.set_string(slice_in(vr, nvr, "vr")?, strings_in(value, nvr, "value", true)?)
        })
    }
}

// ================================================================ §2.1.8 FMU state

/// `fmi2GetFMUstate` (§2.1.8): a copy of the instance's state; when `*FMUstate` is not NULL
/// the state it points to is overwritten.
pub unsafe fn fmi2GetFMUstate<M: Model>(c: fmi2Component, FMUstate: *mut fmi2FMUstate) -> fmi2Status {
    unsafe {
        with_instance::<M>(c, "fmi2GetFMUstate", |inst| {
            out(FMUstate, "FMUstate")?;
            let st = inst.get_state()?;
            store_state(inst, FMUstate, "FMUstate", st)?;
            Ok(fmi2OK)
        })
    }
}

/// `fmi2SetFMUstate` (§2.1.8).
pub unsafe fn fmi2SetFMUstate<M: Model>(c: fmi2Component, FMUstate: fmi2FMUstate) -> fmi2Status {
    unsafe { with_instance::<M>(c, "fmi2SetFMUstate", |inst| inst.set_state(fmu_state(FMUstate, "FMUstate")?)) }
}

/// `fmi2FreeFMUstate` (§2.1.8): frees `*FMUstate` and sets it to NULL (NULL is ignored).
pub unsafe fn fmi2FreeFMUstate<M: Model>(c: fmi2Component, FMUstate: *mut fmi2FMUstate) -> fmi2Status {
    unsafe {
        with_instance::<M>(c, "fmi2FreeFMUstate", |inst| {
            inst.require_state_functions()?;
            let slot = out(FMUstate, "FMUstate")?;
            if slot.is_null() {
                return Ok(fmi2OK);
            }
            let st = fmu_state::<M>(*slot, "*FMUstate")?;
            let p = st as *mut FmuState<M>;
            if !inst.states.remove(&(p as usize)) {
                return Err(Failure::Error(
                    "*FMUstate was made by another instance: free it with that instance (which frees it at \
                     fmi2FreeInstance otherwise)"
                        .into(),
                ));
            }
            st.tag = 0;
            drop(Box::from_raw(p));
            *slot = std::ptr::null_mut();
            Ok(fmi2OK)
        })
    }
}

/// `fmi2SerializedFMUstateSize` (§2.1.8).
pub unsafe fn fmi2SerializedFMUstateSize<M: Model>(
    c: fmi2Component,
    FMUstate: fmi2FMUstate,
    size: *mut usize,
) -> fmi2Status {
    unsafe {
        with_instance::<M>(c, "fmi2SerializedFMUstateSize", |inst| {
            let bytes = inst.serialize(fmu_state(FMUstate, "FMUstate")?)?;
            *out(size, "size")? = bytes.len();
            Ok(fmi2OK)
        })
    }
}

/// `fmi2SerializeFMUstate` (§2.1.8): the format is described in `state.rs`; `size` must be the
/// value of fmi2SerializedFMUstateSize.
pub unsafe fn fmi2SerializeFMUstate<M: Model>(
    c: fmi2Component,
    FMUstate: fmi2FMUstate,
    serializedState: *mut fmi2Byte,
    size: usize,
) -> fmi2Status {
    unsafe {
        with_instance::<M>(c, "fmi2SerializeFMUstate", |inst| {
            let bytes = inst.serialize(fmu_state(FMUstate, "FMUstate")?)?;
            if size != bytes.len() {
                return Err(Failure::Error(format!(
                    "size = {size} is not the serialized size {} (from fmi2SerializedFMUstateSize)",
                    bytes.len()
                )));
            }
            slice_out(serializedState as *mut u8, size, "serializedState")?.copy_from_slice(&bytes);
            Ok(fmi2OK)
        })
    }
}

/// `fmi2DeSerializeFMUstate` (§2.1.8): checks the format, version and GUID.
pub unsafe fn fmi2DeSerializeFMUstate<M: Model>(
    c: fmi2Component,
    serializedState: *const fmi2Byte,
    size: usize,
    FMUstate: *mut fmi2FMUstate,
) -> fmi2Status {
    unsafe {
        with_instance::<M>(c, "fmi2DeSerializeFMUstate", |inst| {
            out(FMUstate, "FMUstate")?;
            let st = inst.deserialize(slice_in(serializedState as *const u8, size, "serializedState")?)?;
            store_state(inst, FMUstate, "FMUstate", st)?;
            Ok(fmi2OK)
        })
    }
}

/// `fmi2GetDirectionalDerivative` (§2.1.9): not supported (`providesDirectionalDerivative="false"`).
pub unsafe fn fmi2GetDirectionalDerivative<M: Model>(c: fmi2Component) -> fmi2Status {
    unsafe {
        with_instance::<M>(c, "fmi2GetDirectionalDerivative", |_| {
            unsupported("providesDirectionalDerivative=\"false\"")
        })
    }
}

// ================================================================ §4.2 Co-Simulation

/// `fmi2SetRealInputDerivatives` (§4.2.1): not supported (`canInterpolateInputs="false"`).
pub unsafe fn fmi2SetRealInputDerivatives<M: Model>(c: fmi2Component) -> fmi2Status {
    unsafe { with_instance::<M>(c, "fmi2SetRealInputDerivatives", |_| unsupported("canInterpolateInputs=\"false\"")) }
}

/// `fmi2GetRealOutputDerivatives` (§4.2.1): not supported (`maxOutputDerivativeOrder="0"`).
pub unsafe fn fmi2GetRealOutputDerivatives<M: Model>(c: fmi2Component) -> fmi2Status {
    unsafe { with_instance::<M>(c, "fmi2GetRealOutputDerivatives", |_| unsupported("maxOutputDerivativeOrder=\"0\"")) }
}

/// `fmi2DoStep` (§4.2.2): `noSetFMUStatePriorToCurrentPoint` is ignored.
pub unsafe fn fmi2DoStep<M: Model>(
    c: fmi2Component,
    currentCommunicationPoint: fmi2Real,
    communicationStepSize: fmi2Real,
) -> fmi2Status {
    unsafe {
        with_instance::<M>(c, "fmi2DoStep", |inst| inst.do_step(currentCommunicationPoint, communicationStepSize))
    }
}

/// `fmi2CancelStep` (§4.2.2): not supported, fmi2DoStep never returns fmi2Pending.
pub unsafe fn fmi2CancelStep<M: Model>(c: fmi2Component) -> fmi2Status {
    unsafe {
        with_instance::<M>(c, "fmi2CancelStep", |_| {
            unsupported("canRunAsynchronuously=\"false\": there is no step in progress to cancel")
        })
    }
}

/// `fmi2GetStatus` (§4.2.3): not supported (fmi2DoStep never returns fmi2Pending).
pub unsafe fn fmi2GetStatus<M: Model>(c: fmi2Component, s: fmi2StatusKind) -> fmi2Status {
    unsafe {
        with_instance::<M>(c, "fmi2GetStatus", |inst| {
            inst.require_status_state()?;
            unsupported(&format!("fmi2GetStatus(kind {s}): fmi2DoStep is synchronous and never returns fmi2Pending"))
        })
    }
}

/// `fmi2GetRealStatus` (§4.2.3): `fmi2LastSuccessfulTime` is the communication point.
pub unsafe fn fmi2GetRealStatus<M: Model>(c: fmi2Component, s: fmi2StatusKind, value: *mut fmi2Real) -> fmi2Status {
    unsafe {
        with_instance::<M>(c, "fmi2GetRealStatus", |inst| {
            if s != fmi2LastSuccessfulTime {
                inst.require_status_state()?;
                return unsupported(&format!("fmi2GetRealStatus(kind {s}): only fmi2LastSuccessfulTime"));
            }
            let value = out(value, "value")?;
            *value = inst.last_successful_time()?;
            Ok(fmi2OK)
        })
    }
}

/// `fmi2GetIntegerStatus` (§4.2.3): no integer status exists.
pub unsafe fn fmi2GetIntegerStatus<M: Model>(c: fmi2Component, s: fmi2StatusKind) -> fmi2Status {
    unsafe {
        with_instance::<M>(c, "fmi2GetIntegerStatus", |inst| {
            inst.require_status_state()?;
            unsupported(&format!("fmi2GetIntegerStatus(kind {s}): FMI 2.0 defines no integer status"))
        })
    }
}

/// `fmi2GetBooleanStatus` (§4.2.3): `fmi2Terminated` is always fmi2False (the FMU never asks
/// to end the simulation).
pub unsafe fn fmi2GetBooleanStatus<M: Model>(
    c: fmi2Component,
    s: fmi2StatusKind,
    value: *mut fmi2Boolean,
) -> fmi2Status {
    unsafe {
        with_instance::<M>(c, "fmi2GetBooleanStatus", |inst| {
            inst.require_status_state()?;
            if s != fmi2Terminated {
                return unsupported(&format!("fmi2GetBooleanStatus(kind {s}): only fmi2Terminated"));
            }
            *out(value, "value")? = fmi2False;
            Ok(fmi2OK)
        })
    }
}

/// `fmi2GetStringStatus` (§4.2.3): not supported (no pending step has a status text).
pub unsafe fn fmi2GetStringStatus<M: Model>(c: fmi2Component, s: fmi2StatusKind) -> fmi2Status {
    unsafe {
        with_instance::<M>(c, "fmi2GetStringStatus", |inst| {
            inst.require_status_state()?;
            unsupported(&format!("fmi2GetStringStatus(kind {s}): fmi2DoStep never returns fmi2Pending"))
        })
    }
}

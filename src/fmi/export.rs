//! [`fmi2_exports!`](crate::fmi2_exports): the 34 `extern "C"` functions of FMI 2.0
//! Co-Simulation for a model type, each calling its generic implementation in `boundary.rs`.
//!
//! The signatures are those of the standard's `fmi2FunctionTypes.h`: tests/c/signatures.rs
//! generates their C header with cbindgen from the text between the `BEGIN` and `END` lines
//! below and compiles it with the standard headers (`cc -Werror`), then links and calls both
//! binaries that expand the macro (HeliElastic, tests/c_signatures.rs, and the companions,
//! companions/tests/c_signatures.rs).

/// Emits, in the module where it is invoked, the `#[no_mangle] extern "C"` functions of every
/// FMI 2.0 common function (§2.1) and Co-Simulation function (§4.2), serving the model type
/// `$M` (which implements [`fmi::Model`](crate::fmi::Model)). A binary invokes it once (two
/// invocations in one binary would define each symbol twice).
///
/// # Safety (of the functions it emits)
/// The FMI 2.0 calling conventions: every pointer NULL or valid for what the standard says it
/// holds, `fmi2Component` and `fmi2FMUstate` pointers NULL or made by this binary and not freed,
/// one thread at a time per instance.
#[macro_export]
macro_rules! fmi2_exports {
    ($M:ty) => {
        /// The model type the exported functions serve.
        pub type Fmi2Model = $M;

        pub use fmi2_functions::*;

        /// The exported functions (with the standard's parameter names). Safety: the FMI 2.0
        /// calling conventions (see `fmi2_exports!`).
        #[allow(non_snake_case, clippy::missing_safety_doc)]
        pub mod fmi2_functions {
            // BEGIN the exported functions (read by tests/c/signatures.rs: `$crate` is the only
            // macro token)
            use super::Fmi2Model as M;
            use ::std::os::raw::c_char;
            use $crate::fmi::types::*;

            #[no_mangle]
            pub extern "C" fn fmi2GetTypesPlatform() -> *const c_char {
                $crate::fmi::boundary::fmi2GetTypesPlatform()
            }

            #[no_mangle]
            pub extern "C" fn fmi2GetVersion() -> *const c_char {
                $crate::fmi::boundary::fmi2GetVersion()
            }

            #[no_mangle]
            pub unsafe extern "C" fn fmi2SetDebugLogging(
                c: fmi2Component,
                loggingOn: fmi2Boolean,
                nCategories: usize,
                categories: *const fmi2String,
            ) -> fmi2Status {
                unsafe { $crate::fmi::boundary::fmi2SetDebugLogging::<M>(c, loggingOn, nCategories, categories) }
            }

            #[no_mangle]
            pub unsafe extern "C" fn fmi2Instantiate(
                instanceName: fmi2String,
                fmuType: fmi2Type,
                fmuGUID: fmi2String,
                fmuResourceLocation: fmi2String,
                functions: *const fmi2CallbackFunctions,
                visible: fmi2Boolean,
                loggingOn: fmi2Boolean,
            ) -> fmi2Component {
                let _ = visible; // no user interface
                unsafe {
                    $crate::fmi::boundary::fmi2Instantiate::<M>(
                        instanceName,
                        fmuType,
                        fmuGUID,
                        fmuResourceLocation,
                        functions,
                        loggingOn,
                    )
                }
            }

            #[no_mangle]
            pub unsafe extern "C" fn fmi2FreeInstance(c: fmi2Component) {
                unsafe { $crate::fmi::boundary::fmi2FreeInstance::<M>(c) }
            }

            #[no_mangle]
            pub unsafe extern "C" fn fmi2SetupExperiment(
                c: fmi2Component,
                toleranceDefined: fmi2Boolean,
                tolerance: fmi2Real,
                startTime: fmi2Real,
                stopTimeDefined: fmi2Boolean,
                stopTime: fmi2Real,
            ) -> fmi2Status {
                unsafe {
                    $crate::fmi::boundary::fmi2SetupExperiment::<M>(
                        c,
                        toleranceDefined,
                        tolerance,
                        startTime,
                        stopTimeDefined,
                        stopTime,
                    )
                }
            }

            #[no_mangle]
            pub unsafe extern "C" fn fmi2EnterInitializationMode(c: fmi2Component) -> fmi2Status {
                unsafe { $crate::fmi::boundary::fmi2EnterInitializationMode::<M>(c) }
            }

            #[no_mangle]
            pub unsafe extern "C" fn fmi2ExitInitializationMode(c: fmi2Component) -> fmi2Status {
                unsafe { $crate::fmi::boundary::fmi2ExitInitializationMode::<M>(c) }
            }

            #[no_mangle]
            pub unsafe extern "C" fn fmi2Terminate(c: fmi2Component) -> fmi2Status {
                unsafe { $crate::fmi::boundary::fmi2Terminate::<M>(c) }
            }

            #[no_mangle]
            pub unsafe extern "C" fn fmi2Reset(c: fmi2Component) -> fmi2Status {
                unsafe { $crate::fmi::boundary::fmi2Reset::<M>(c) }
            }

            #[no_mangle]
            pub unsafe extern "C" fn fmi2GetReal(
                c: fmi2Component,
                vr: *const fmi2ValueReference,
                nvr: usize,
                value: *mut fmi2Real,
            ) -> fmi2Status {
                unsafe { $crate::fmi::boundary::fmi2GetReal::<M>(c, vr, nvr, value) }
            }

            #[no_mangle]
            pub unsafe extern "C" fn fmi2GetInteger(
                c: fmi2Component,
                vr: *const fmi2ValueReference,
                nvr: usize,
                value: *mut fmi2Integer,
            ) -> fmi2Status {
                unsafe { $crate::fmi::boundary::fmi2GetInteger::<M>(c, vr, nvr, value) }
            }

            #[no_mangle]
            pub unsafe extern "C" fn fmi2GetBoolean(
                c: fmi2Component,
                vr: *const fmi2ValueReference,
                nvr: usize,
                value: *mut fmi2Boolean,
            ) -> fmi2Status {
                unsafe { $crate::fmi::boundary::fmi2GetBoolean::<M>(c, vr, nvr, value) }
            }

            #[no_mangle]
            pub unsafe extern "C" fn fmi2GetString(
                c: fmi2Component,
                vr: *const fmi2ValueReference,
                nvr: usize,
                value: *mut fmi2String,
            ) -> fmi2Status {
                unsafe { $crate::fmi::boundary::fmi2GetString::<M>(c, vr, nvr, value) }
            }

            #[no_mangle]
            pub unsafe extern "C" fn fmi2SetReal(
                c: fmi2Component,
                vr: *const fmi2ValueReference,
                nvr: usize,
                value: *const fmi2Real,
            ) -> fmi2Status {
                unsafe { $crate::fmi::boundary::fmi2SetReal::<M>(c, vr, nvr, value) }
            }

            #[no_mangle]
            pub unsafe extern "C" fn fmi2SetInteger(
                c: fmi2Component,
                vr: *const fmi2ValueReference,
                nvr: usize,
                value: *const fmi2Integer,
            ) -> fmi2Status {
                unsafe { $crate::fmi::boundary::fmi2SetInteger::<M>(c, vr, nvr, value) }
            }

            #[no_mangle]
            pub unsafe extern "C" fn fmi2SetBoolean(
                c: fmi2Component,
                vr: *const fmi2ValueReference,
                nvr: usize,
                value: *const fmi2Boolean,
            ) -> fmi2Status {
                unsafe { $crate::fmi::boundary::fmi2SetBoolean::<M>(c, vr, nvr, value) }
            }

            #[no_mangle]
            pub unsafe extern "C" fn fmi2SetString(
                c: fmi2Component,
                vr: *const fmi2ValueReference,
                nvr: usize,
                value: *const fmi2String,
            ) -> fmi2Status {
                unsafe { $crate::fmi::boundary::fmi2SetString::<M>(c, vr, nvr, value) }
            }

            #[no_mangle]
            pub unsafe extern "C" fn fmi2GetFMUstate(c: fmi2Component, FMUstate: *mut fmi2FMUstate) -> fmi2Status {
                unsafe { $crate::fmi::boundary::fmi2GetFMUstate::<M>(c, FMUstate) }
            }

            #[no_mangle]
            pub unsafe extern "C" fn fmi2SetFMUstate(c: fmi2Component, FMUstate: fmi2FMUstate) -> fmi2Status {
                unsafe { $crate::fmi::boundary::fmi2SetFMUstate::<M>(c, FMUstate) }
            }

            #[no_mangle]
            pub unsafe extern "C" fn fmi2FreeFMUstate(c: fmi2Component, FMUstate: *mut fmi2FMUstate) -> fmi2Status {
                unsafe { $crate::fmi::boundary::fmi2FreeFMUstate::<M>(c, FMUstate) }
            }

            #[no_mangle]
            pub unsafe extern "C" fn fmi2SerializedFMUstateSize(
                c: fmi2Component,
                FMUstate: fmi2FMUstate,
                size: *mut usize,
            ) -> fmi2Status {
                unsafe { $crate::fmi::boundary::fmi2SerializedFMUstateSize::<M>(c, FMUstate, size) }
            }

            #[no_mangle]
            pub unsafe extern "C" fn fmi2SerializeFMUstate(
                c: fmi2Component,
                FMUstate: fmi2FMUstate,
                serializedState: *mut fmi2Byte,
                size: usize,
            ) -> fmi2Status {
                unsafe { $crate::fmi::boundary::fmi2SerializeFMUstate::<M>(c, FMUstate, serializedState, size) }
            }

            #[no_mangle]
            pub unsafe extern "C" fn fmi2DeSerializeFMUstate(
                c: fmi2Component,
                serializedState: *const fmi2Byte,
                size: usize,
                FMUstate: *mut fmi2FMUstate,
            ) -> fmi2Status {
                unsafe { $crate::fmi::boundary::fmi2DeSerializeFMUstate::<M>(c, serializedState, size, FMUstate) }
            }

            #[no_mangle]
            pub unsafe extern "C" fn fmi2GetDirectionalDerivative(
                c: fmi2Component,
                vUnknown_ref: *const fmi2ValueReference,
                nUnknown: usize,
                vKnown_ref: *const fmi2ValueReference,
                nKnown: usize,
                dvKnown: *const fmi2Real,
                dvUnknown: *mut fmi2Real,
            ) -> fmi2Status {
                let _ = (vUnknown_ref, nUnknown, vKnown_ref, nKnown, dvKnown, dvUnknown);
                unsafe { $crate::fmi::boundary::fmi2GetDirectionalDerivative::<M>(c) }
            }

            #[no_mangle]
            pub unsafe extern "C" fn fmi2SetRealInputDerivatives(
                c: fmi2Component,
                vr: *const fmi2ValueReference,
                nvr: usize,
                order: *const fmi2Integer,
                value: *const fmi2Real,
            ) -> fmi2Status {
                let _ = (vr, nvr, order, value);
                unsafe { $crate::fmi::boundary::fmi2SetRealInputDerivatives::<M>(c) }
            }

            #[no_mangle]
            pub unsafe extern "C" fn fmi2GetRealOutputDerivatives(
                c: fmi2Component,
                vr: *const fmi2ValueReference,
                nvr: usize,
                order: *const fmi2Integer,
                value: *mut fmi2Real,
            ) -> fmi2Status {
                let _ = (vr, nvr, order, value);
                unsafe { $crate::fmi::boundary::fmi2GetRealOutputDerivatives::<M>(c) }
            }

            #[no_mangle]
            pub unsafe extern "C" fn fmi2DoStep(
                c: fmi2Component,
                currentCommunicationPoint: fmi2Real,
                communicationStepSize: fmi2Real,
                noSetFMUStatePriorToCurrentPoint: fmi2Boolean,
            ) -> fmi2Status {
                let _ = noSetFMUStatePriorToCurrentPoint;
                unsafe { $crate::fmi::boundary::fmi2DoStep::<M>(c, currentCommunicationPoint, communicationStepSize) }
            }

            #[no_mangle]
            pub unsafe extern "C" fn fmi2CancelStep(c: fmi2Component) -> fmi2Status {
                unsafe { $crate::fmi::boundary::fmi2CancelStep::<M>(c) }
            }

            #[no_mangle]
            pub unsafe extern "C" fn fmi2GetStatus(
                c: fmi2Component,
                s: fmi2StatusKind,
                value: *mut fmi2Status,
            ) -> fmi2Status {
                let _ = value;
                unsafe { $crate::fmi::boundary::fmi2GetStatus::<M>(c, s) }
            }

            #[no_mangle]
            pub unsafe extern "C" fn fmi2GetRealStatus(
                c: fmi2Component,
                s: fmi2StatusKind,
                value: *mut fmi2Real,
            ) -> fmi2Status {
                unsafe { $crate::fmi::boundary::fmi2GetRealStatus::<M>(c, s, value) }
            }

            #[no_mangle]
            pub unsafe extern "C" fn fmi2GetIntegerStatus(
                c: fmi2Component,
                s: fmi2StatusKind,
                value: *mut fmi2Integer,
            ) -> fmi2Status {
                let _ = value;
                unsafe { $crate::fmi::boundary::fmi2GetIntegerStatus::<M>(c, s) }
            }

            #[no_mangle]
            pub unsafe extern "C" fn fmi2GetBooleanStatus(
                c: fmi2Component,
                s: fmi2StatusKind,
                value: *mut fmi2Boolean,
            ) -> fmi2Status {
                unsafe { $crate::fmi::boundary::fmi2GetBooleanStatus::<M>(c, s, value) }
            }

            #[no_mangle]
            pub unsafe extern "C" fn fmi2GetStringStatus(
                c: fmi2Component,
                s: fmi2StatusKind,
                value: *mut fmi2String,
            ) -> fmi2Status {
                let _ = value;
                unsafe { $crate::fmi::boundary::fmi2GetStringStatus::<M>(c, s) }
            }
            // END the exported functions
        }
    };
}

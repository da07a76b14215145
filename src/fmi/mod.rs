//! The FMI 2.0 Co-Simulation kit: everything the standard defines, written once for every FMU
//! of the project (HeliElastic, `src/fmu/`; WindShear and RateDamper, `companions/`). A model
//! implements [`Model`] (its variable table, its values, its initialization and step, its part
//! of an FMU state) and [`fmi2_exports!`](crate::fmi2_exports) emits the 34 C functions for it.
//!
//! From the bottom up (no module imports from one above it):
//! * [`types`]: the C types of `fmi2TypesPlatform.h` / `fmi2FunctionTypes.h`; [`categories`]:
//!   the log categories (§2.2.4); [`failure`]: why a call failed; [`uri`]: the resource
//!   location (§2.1.5); [`codec`]: the fields of a serialized FMU state.
//! * [`ffi`]: the C data of the boundary (arrays, strings, the logger call), `unsafe`;
//!   [`logging`] (§2.1.5); [`machine`]: the state machine of §4.2.4; [`values`]: the variable
//!   checks (§2.1.7, §2.2.7).
//! * [`model`]: the trait; [`state`]: FMU states and their serialization (§2.1.8).
//! * [`instance`]: one `fmi2Component`, driving the state machine and the model.
//! * [`boundary`]: the C boundary, `unsafe`: pointer checks, the panic boundary, and one generic
//!   function per FMI function; [`export`]: the macro that emits the symbols calling them.
//!
//! `ffi` and `boundary` are the only modules of the crate with `unsafe` code.
//!
//! ## Decisions
//! * No global mutable state: any number of instances, from any threads (one thread at a time
//!   per instance).
//! * The kit checks what FMI 2.0 defines: the state in which a function may be called, the value
//!   reference and its type, whether the variable may be set now (causality, variability), the
//!   experiment and the communication point. It refuses no value: what a value must obey (a
//!   finite number inside the range of its row) is the model's, checked once where the model
//!   uses it.
//! * A refused call (wrong state, bad argument, a value its model refuses) returns fmi2Error,
//!   logs why, `function: reason`, and leaves the instance unchanged. A caught panic returns
//!   fmi2Error and puts the instance in the error state.
//! * A step the model could not do returns fmi2Discard and puts the instance in `step failed`,
//!   with the state before the step; fmi2SetFMUstate or fmi2Reset continue from there.
//! * Log categories ([`categories::LOG_CATEGORIES`]): error, fatal and discard messages are
//!   always passed to the logger, the others only when enabled (fmi2SetDebugLogging or
//!   loggingOn).
//!
//! ## Test hook: panic injection
//! When the environment variable [`Model::TEST_PANIC_ENV`] (HeliElastic:
//! `HELIELASTIC_TEST_PANIC`) is `1` *at fmi2Instantiate*, that instance (only) accepts the hidden
//! Integer variable with value reference [`TEST_PANIC_VR`] (it is in no modelDescription.xml):
//! fmi2SetInteger with value 1 makes the next fmi2DoStep panic, 2 panics inside that
//! fmi2SetInteger call, 0 disarms. Without the variable, the value reference is unknown like any
//! other. The panic is caught at the C boundary (fmi2Error, the panic message logged under
//! `logStatusError`, instance in the error state).

pub mod boundary;
pub mod categories;
pub mod codec;
pub mod export;
pub mod failure;
pub mod ffi;
pub mod instance;
pub mod logging;
pub mod machine;
pub mod model;
pub mod state;
pub mod types;
pub mod uri;
pub mod values;

pub use failure::Failure;
pub use instance::TEST_PANIC_VR;
pub use model::{Context, Experiment, Model};

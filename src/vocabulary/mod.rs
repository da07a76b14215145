//! The shared vocabulary at the bottom of the crate: the errors, the parameters, the inputs and
//! outputs, and the FMU's variable table they are declared in (with the row type it shares with
//! the companion FMUs). Every other layer (physics, trim, simulation, the FMI layer, the CLI)
//! speaks these types; this module imports none of them.

pub mod error;
pub mod parameters;
pub mod scalar_variable;
pub mod signals;
pub mod units;
pub mod variables;

pub use error::ModelError;
pub use parameters::{IntegratorKind, Parameters, Tolerance, ABS_TOL, REL_TOL};
pub use signals::{Inputs, Outputs};

//! Why a call of the FMI interface did not succeed, and the status it returns.

use super::types::{fmi2Discard, fmi2Error, fmi2Status};
use crate::vocabulary::ModelError;

/// Why a call did not succeed (the message names the thing and the rule; the boundary prefixes
/// the name of the FMI function once).
#[derive(Debug, Clone, PartialEq)]
pub enum Failure {
    /// fmi2Discard (§2.1.3): the step was not done, the instance is usable.
    Discard(String),
    /// fmi2Discard of a step that ended early, at the time given (§4.2.3
    /// fmi2LastSuccessfulTime): the model is at that time (for example at a ground contact).
    DiscardAt(f64, String),
    /// fmi2Error (§2.1.3): the call was refused and changed nothing.
    Error(String),
}

impl Failure {
    pub fn message(&self) -> &str {
        match self {
            Failure::Discard(m) | Failure::DiscardAt(_, m) | Failure::Error(m) => m,
        }
    }

    /// The status the call returns.
    pub fn status(&self) -> fmi2Status {
        match self {
            Failure::Discard(_) | Failure::DiscardAt(..) => fmi2Discard,
            Failure::Error(_) => fmi2Error,
        }
    }
}

impl From<ModelError> for Failure {
    fn from(e: ModelError) -> Failure {
        Failure::Error(e.to_string())
    }
}

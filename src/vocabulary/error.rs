//! The library's errors: each names what it is about and the rule broken.

use super::scalar_variable::{Causality, Variable};
use std::fmt;

/// Everything that can go wrong in the library, each naming what it is about.
#[derive(Debug, Clone, PartialEq)]
pub enum ModelError {
    /// A parameter outside its allowed range: name, value and the range.
    ParameterOutOfRange { name: &'static str, value: f64, min: f64, max: f64 },
    /// An input outside its declared range: name, value and the range.
    InputOutOfRange { name: &'static str, value: f64, min: f64, max: f64 },
    /// A combination of parameters that breaks a rule joining them (each is inside its own
    /// range): the message names them and the rule.
    Combination(String),
    /// A NaN or infinite value in a parameter or input.
    NonFinite { name: &'static str, value: f64 },
    /// A value of another type than its variable's (`ty`, with its article; `given` was given).
    WrongType { name: &'static str, ty: &'static str, given: &'static str },
    /// The aircraft data file could not be read or is inconsistent.
    Aircraft(String),
    /// The blade model could not be built (for example a frequency below the floor).
    Blade(String),
    /// The trim did not converge; the message says how far it got.
    Trim(String),
    /// The time integration failed (step too small, non-finite state).
    Integration(String),
    /// A serialized state that cannot be read into this instance.
    State(String),
}

impl fmt::Display for ModelError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            ModelError::ParameterOutOfRange { name, value, min, max } => {
                write!(f, "parameter `{name}` = {value} is out of range: allowed [{min}, {max}]")
            }
            ModelError::InputOutOfRange { name, value, min, max } => {
                write!(f, "input `{name}` = {value} is out of range: allowed [{min}, {max}]")
            }
            ModelError::Combination(m) => write!(f, "{m}"),
            ModelError::NonFinite { name, value } => {
                write!(f, "variable `{name}` = {value} is not a finite number")
            }
            ModelError::WrongType { name, ty, given } => write!(f, "variable `{name}` is {ty} variable, not {given}"),
            ModelError::Aircraft(m) => write!(f, "aircraft data: {m}"),
            ModelError::Blade(m) => write!(f, "blade model: {m}"),
            ModelError::Trim(m) => write!(f, "trim: {m}"),
            ModelError::Integration(m) => write!(f, "integration: {m}"),
            ModelError::State(m) => write!(f, "state: {m}"),
        }
    }
}
impl std::error::Error for ModelError {}

impl ModelError {
    /// The rule of a number: finite, and inside `[min, max]` (a bound left out is infinite);
    /// the error names the variable `name`, the value and the rule.
    pub fn check_number(name: &'static str, x: f64, min: Option<f64>, max: Option<f64>) -> Result<(), ModelError> {
        if !x.is_finite() {
            return Err(ModelError::NonFinite { name, value: x });
        }
        let (lo, hi) = (min.unwrap_or(f64::NEG_INFINITY), max.unwrap_or(f64::INFINITY));
        if x < lo || x > hi {
            return Err(ModelError::ParameterOutOfRange { name, value: x, min: lo, max: hi });
        }
        Ok(())
    }

    /// [`ModelError::check_number`] with the range of the variable `v` (its row of a table).
    pub fn check<I>(v: &Variable<I>, x: f64) -> Result<(), ModelError> {
        match Self::check_number(v.name, x, v.min, v.max) {
            Err(ModelError::ParameterOutOfRange { name, value, min, max }) if v.causality == Causality::Input => {
                Err(ModelError::InputOutOfRange { name, value, min, max })
            }
            other => other,
        }
    }

    /// `x` is outside the range of `v`.
    pub fn out_of_range<I>(v: &Variable<I>, x: f64) -> ModelError {
        ModelError::ParameterOutOfRange {
            name: v.name,
            value: x,
            min: v.min.unwrap_or(f64::NEG_INFINITY),
            max: v.max.unwrap_or(f64::INFINITY),
        }
    }
}

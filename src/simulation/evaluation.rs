//! What the stepping keeps of, and checks in, the model's evaluations (docs/model.md §11).

use crate::integrate::StepError;
use crate::physics::helicopter::{Eval, Helicopter, StateVec, N_BLADE_MAX};
use crate::vocabulary::{Inputs, ModelError};

/// An evaluation of the model kept for reuse (the outputs, the next step's first stage): valid
/// only for exactly this time, state (bitwise), inputs and shear switch.
#[derive(Debug, Clone, Copy)]
pub(super) struct CachedEval {
    pub(super) t: f64,
    pub(super) x: StateVec,
    pub(super) inputs: Inputs,
    pub(super) shear: bool,
    pub(super) e: Eval,
}

impl CachedEval {
    pub(super) fn matches(&self, t: f64, x: &StateVec, inputs: &Inputs, shear: bool) -> bool {
        self.t.to_bits() == t.to_bits()
            && self.shear == shear
            && self.inputs == *inputs
            && self.x.iter().zip(x).all(|(a, b)| a.to_bits() == b.to_bits())
    }
}

/// The flap accelerations of an evaluation in Newmark's order (main mode 1, tail, main modes 2..).
pub(super) fn blade_acceleration(heli: &Helicopter, e: &Eval) -> [f64; N_BLADE_MAX] {
    heli.blade_accelerations(e)
}

/// `Ok` if the derivative `dx` at `t` is finite.
pub(super) fn finite(dx: &[f64], t: f64) -> Result<(), ModelError> {
    if dx.iter().all(|v| v.is_finite()) {
        Ok(())
    } else {
        Err(ModelError::Integration(format!("non-finite state derivative at t = {t}")))
    }
}

/// The model's error as it was, the integrator's own as [`ModelError::Integration`].
pub(super) fn step_error(e: StepError<ModelError>) -> ModelError {
    match e {
        StepError::Model(m) => m,
        other => ModelError::Integration(other.to_string()),
    }
}

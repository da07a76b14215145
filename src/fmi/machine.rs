//! The FMI 2.0 Co-Simulation state machine (§4.2.4, Fig. 10 and the table of the functions
//! allowed in each state).

use super::failure::Failure;

/// The states of the Co-Simulation state machine. `stepInProgress` and `stepCanceled` never
/// occur: fmi2DoStep is synchronous (`canRunAsynchronuously="false"`). `fatal` is never
/// entered: no failure of one instance can corrupt another.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum MachineState {
    Instantiated,
    InitializationMode,
    StepComplete,
    StepFailed,
    Terminated,
    Error,
}

use MachineState as S;

/// The states in which fmi2GetXXX is allowed.
pub const GET: &[MachineState] = &[S::InitializationMode, S::StepComplete, S::StepFailed, S::Terminated, S::Error];
/// The states in which fmi2SetXXX is allowed (for which variables: `values::check_settable`).
pub const SET: &[MachineState] = &[S::Instantiated, S::InitializationMode, S::StepComplete];
/// The states after a step, in which the fmi2GetXXXStatus functions and fmi2Terminate (not
/// `terminated`) are allowed.
pub const AFTER_STEP: &[MachineState] = &[S::StepComplete, S::StepFailed, S::Terminated];
/// Every state: fmi2Reset, fmi2GetFMUstate and the other FMU-state functions, fmi2SetDebugLogging.
pub const ANY: &[MachineState] =
    &[S::Instantiated, S::InitializationMode, S::StepComplete, S::StepFailed, S::Terminated, S::Error];

impl MachineState {
    /// The code of the state in a serialized FMU state.
    pub fn code(self) -> u8 {
        match self {
            S::Instantiated => 1,
            S::InitializationMode => 2,
            S::StepComplete => 3,
            S::StepFailed => 4,
            S::Terminated => 5,
            S::Error => 6,
        }
    }

    pub fn from_code(c: u8) -> Option<MachineState> {
        Some(match c {
            1 => S::Instantiated,
            2 => S::InitializationMode,
            3 => S::StepComplete,
            4 => S::StepFailed,
            5 => S::Terminated,
            6 => S::Error,
            _ => return None,
        })
    }

    /// The name of the state in messages.
    pub fn name(self) -> &'static str {
        match self {
            S::Instantiated => "instantiated",
            S::InitializationMode => "initialization mode",
            S::StepComplete => "step complete",
            S::StepFailed => "step failed",
            S::Terminated => "terminated",
            S::Error => "error",
        }
    }

    /// Ok when the state is one of `allowed`; else the refusal, naming the state and the
    /// allowed ones (the function name is added by the boundary).
    pub fn require(self, allowed: &[MachineState]) -> Result<(), Failure> {
        if allowed.contains(&self) {
            return Ok(());
        }
        let names: Vec<&str> = allowed.iter().map(|s| s.name()).collect();
        Err(Failure::Error(format!(
            "not allowed in the state `{}` (allowed in: {}; FMI 2.0 section 4.2.4)",
            self.name(),
            names.join(", ")
        )))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn codes_round_trip_and_refusals_name_the_states() {
        for s in ANY {
            assert_eq!(MachineState::from_code(s.code()), Some(*s));
        }
        assert_eq!(MachineState::from_code(0), None);
        assert_eq!(MachineState::from_code(7), None);
        assert!(S::StepFailed.require(GET).is_ok());
        let e = S::Instantiated.require(AFTER_STEP).unwrap_err();
        assert_eq!(
            e.message(),
            "not allowed in the state `instantiated` (allowed in: step complete, step failed, terminated; \
             FMI 2.0 section 4.2.4)"
        );
    }
}

//! The variables of an instance as FMI 2.0 sees them (§2.1.7, §2.2.7): the lookup of a value
//! reference in the model's table with the check of its type, and whether a variable may be
//! set in the current state (causality and variability). The values themselves are the
//! model's.

use super::failure::Failure;
use super::machine::MachineState;
pub use crate::vocabulary::scalar_variable::{Causality, Type, Value, Variability, Variable};

/// The row of `vr` in `table`, which must be of type `ty`.
pub fn lookup<I>(table: &'static [Variable<I>], vr: u32, ty: Type) -> Result<&'static Variable<I>, Failure> {
    let v = table.iter().find(|v| v.vr == vr).ok_or_else(|| Failure::Error(format!("unknown value reference {vr}")))?;
    if v.ty != ty {
        return Err(Failure::Error(format!(
            "value reference {vr} is `{}`, {} variable, not {}",
            v.name,
            v.ty.with_article(),
            ty.name()
        )));
    }
    Ok(v)
}

/// May `v` be set in `state` (FMI 2.0 §2.2.7 causality and variability, §4.2.4 table)?
pub fn check_settable<I>(v: &Variable<I>, state: MachineState) -> Result<(), Failure> {
    use MachineState as S;
    match (v.causality, state) {
        (Causality::Output, _) => Err(Failure::Error(format!("`{}` is an output and cannot be set", v.name))),
        (Causality::Parameter, S::Instantiated | S::InitializationMode) => Ok(()),
        (Causality::Parameter, _) if v.variability == Variability::Tunable => Ok(()),
        (Causality::Parameter, _) => Err(Failure::Error(format!(
            "`{}` is a fixed parameter; it can only be set before fmi2ExitInitializationMode (FMI 2.0 section 2.2.7)",
            v.name
        ))),
        (Causality::Input, _) => Ok(()),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::vocabulary::scalar_variable::{parameter, signal, Start};

    static TABLE: [Variable<u8>; 2] = [
        parameter(0, 7, "k", Type::Real, "1", Start::Real(1.0), None, None, "a gain"),
        signal(Causality::Output, 1, 9, "y", "1", "the output"),
    ];

    #[test]
    fn lookup_names_the_value_reference_and_the_types() {
        assert_eq!(lookup(&TABLE, 7, Type::Real).unwrap().name, "k");
        assert_eq!(lookup(&TABLE, 8, Type::Real).unwrap_err().message(), "unknown value reference 8");
        assert_eq!(
            lookup(&TABLE, 9, Type::Integer).unwrap_err().message(),
            "value reference 9 is `y`, a Real variable, not Integer"
        );
    }

    #[test]
    fn fixed_parameters_only_before_initialization_outputs_never() {
        assert!(check_settable(&TABLE[0], MachineState::InitializationMode).is_ok());
        assert_eq!(
            check_settable(&TABLE[0], MachineState::StepComplete).unwrap_err().message(),
            "`k` is a fixed parameter; it can only be set before fmi2ExitInitializationMode (FMI 2.0 section 2.2.7)"
        );
        assert!(check_settable(&TABLE[1], MachineState::Instantiated).is_err());
    }
}

//! The values of HeliElastic's parameters and inputs held by the FMU (as last set): the
//! library's [`Parameters`] and [`Inputs`], and `aircraft_file`, which only the FMU reads.

use crate::vocabulary::variables::{parameter_row, Id, Param, Value};
use crate::vocabulary::{Inputs, ModelError, Parameters};

/// Parameters and inputs as set through fmi2SetXXX (the parameters not checked yet: see the
/// module `fmu`).
#[derive(Debug, Clone, PartialEq)]
pub struct Values {
    pub params: Parameters,
    pub aircraft_file: String,
    /// `ground_altitude`, m: where the run ends (the FMU's, not the library's).
    pub ground_altitude: f64,
    pub inputs: Inputs,
}

impl Values {
    /// The start values of the variable table.
    pub fn start() -> Values {
        let file = match parameter_row(Param::AircraftFile).start.value() {
            Some(Value::String(s)) => s,
            _ => String::new(),
        };
        Values {
            params: Parameters::default(),
            aircraft_file: file,
            ground_altitude: parameter_row(Param::GroundAltitude).start.real(),
            inputs: Inputs::default(),
        }
    }

    /// The value of a parameter or input (None for outputs).
    pub fn get(&self, id: Id) -> Option<Value> {
        match id {
            Id::Parameter(Param::AircraftFile) => Some(Value::String(self.aircraft_file.clone())),
            Id::Parameter(Param::GroundAltitude) => Some(Value::Real(self.ground_altitude)),
            Id::Parameter(p) => self.params.get(p),
            Id::Input(i) => Some(Value::Real(self.inputs.get(i))),
            Id::Output(_) => None,
        }
    }

    /// Stores a parameter or input of the variable's type.
    pub fn set(&mut self, id: Id, value: Value) -> Result<(), ModelError> {
        let v = crate::vocabulary::variables::by_id(id);
        match (id, value) {
            (Id::Parameter(Param::AircraftFile), Value::String(s)) => self.aircraft_file = s,
            (Id::Parameter(Param::GroundAltitude), Value::Real(x)) => self.ground_altitude = x,
            (Id::Parameter(p), value) if !matches!(p, Param::AircraftFile | Param::GroundAltitude) => {
                self.params.set(p, value)?
            }
            (Id::Input(i), Value::Real(x)) => self.inputs.set(i, x),
            (_, value) => {
                return Err(ModelError::WrongType { name: v.name, ty: v.ty.with_article(), given: value.ty().name() });
            }
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::vocabulary::variables::{Causality, VARIABLES};

    #[test]
    fn every_parameter_and_input_has_its_value_of_its_type_starting_at_its_start_value() {
        let mut v = Values::start();
        for var in VARIABLES {
            match var.causality {
                Causality::Output => assert_eq!(v.get(var.id), None, "{}", var.name),
                _ => {
                    let got = v.get(var.id).unwrap_or_else(|| panic!("{}", var.name));
                    assert_eq!(Some(&got), var.start.value().as_ref(), "{}", var.name);
                    // set and get address the same value
                    v.set(var.id, got.clone()).unwrap();
                    assert_eq!(v.get(var.id), Some(got));
                }
            }
        }
        let e = v.set(Id::Parameter(Param::AircraftFile), Value::Real(1.0)).unwrap_err();
        assert_eq!(e.to_string(), "variable `aircraft_file` is a String variable, not Real");
    }
}

//! The inputs and outputs of a simulation: one `f64` field per variable of the lists
//! `with_inputs!` and `with_outputs!` of the variable table (`variables.rs`), so that a field, its
//! FMU variable and its row are declared once. A field is read by its name (`o.thrust`) or by
//! the enum of its list (`o.get(Output::Thrust)`, a `match`: no table lookup, no allocation).

use super::error::ModelError;
use super::variables::{with_inputs, with_outputs, Input, Output};
use serde::{Deserialize, Serialize};

/// Declares the struct `$Struct` of the list of `$Enum`, its access by `$Enum`, its `Default`
/// (the table's start values) and the check of its values (each must be finite).
macro_rules! signal_struct {
    ($(#[$attr:meta])* $Struct:ident $Enum:ident ;
     $(($field:ident, $V:ident, $vr:literal, $name:literal, $unit:literal, $desc:expr $(; $($extra:tt)+)?)),* $(,)?) => {
        $(#[$attr])*
        #[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
        pub struct $Struct {
            $(
                #[doc = concat!("`", $name, "`, ", $unit, " (value reference ", $vr, ")")]
                pub $field: f64,
            )*
        }

        impl $Struct {
            /// The value of `s`.
            #[inline]
            pub fn get(&self, s: $Enum) -> f64 {
                match s {
                    $($Enum::$V => self.$field,)*
                }
            }
            /// Sets the value of `s`.
            #[inline]
            pub fn set(&mut self, s: $Enum, x: f64) {
                match s {
                    $($Enum::$V => self.$field = x,)*
                }
            }
            /// Every value, in the order of the table.
            pub fn values(&self) -> [f64; $Enum::ALL.len()] {
                [$(self.$field),*]
            }
            /// The first value that is not a finite number, with its variable.
            pub fn first_non_finite(&self) -> Option<($Enum, f64)> {
                $Enum::ALL.into_iter().map(|s| (s, self.get(s))).find(|(_, x)| !x.is_finite())
            }
            /// Every value must be a finite number inside the range of its row (the inputs
            /// have ranges, the outputs none); the error names the first that is not.
            pub fn check(&self) -> Result<(), ModelError> {
                for s in $Enum::ALL {
                    ModelError::check(s.variable(), self.get(s))?;
                }
                Ok(())
            }
        }

        impl Default for $Struct {
            /// The start values of the variable table (0 for the outputs, which have none).
            fn default() -> Self {
                $Struct { $($field: $Enum::$V.variable().start.real(),)* }
            }
        }
    };
}

with_inputs!(signal_struct
    /// The inputs: deltas added to the trimmed (or initial) stick positions, percent of full
    /// travel, and a wind (NED, m/s) added to the built-in shear.
    Inputs Input);

with_outputs!(signal_struct
    /// The outputs, SI units (angles rad, rates rad/s), names as the FMU's variables.
    Outputs Output);

#[cfg(test)]
mod tests {
    use super::*;
    use crate::vocabulary::variables::{Causality, Id, VARIABLES};

    #[test]
    fn every_field_has_its_row_in_the_order_of_the_table() {
        let rows = |c: Causality| VARIABLES.iter().filter(move |v| v.causality == c);
        assert!(rows(Causality::Input).map(|v| v.id).eq(Input::ALL.map(Id::Input)));
        assert!(rows(Causality::Output).map(|v| v.id).eq(Output::ALL.map(Id::Output)));
        // get and set address the same field, and each output its own one
        let mut o = Outputs::default();
        for (k, s) in Output::ALL.into_iter().enumerate() {
            o.set(s, k as f64 + 1.0);
        }
        assert_eq!(o.values().to_vec(), (1..=Output::ALL.len()).map(|k| k as f64).collect::<Vec<_>>());
        assert_eq!(o.thrust, o.get(Output::Thrust));
        assert_eq!(serde_json::to_value(o).unwrap()["rotor_x"], o.get(Output::RotorX));
    }

    #[test]
    fn checks_name_the_first_non_finite_value() {
        let mut i = Inputs::default();
        assert_eq!(i.values(), [0.0; 7], "the table's start values of the inputs");
        assert!(i.check().is_ok());
        i.wind_east = f64::NAN;
        i.pedal_delta = f64::INFINITY;
        let e = i.check().unwrap_err().to_string();
        assert_eq!(e, "variable `pedal_delta` = inf is not a finite number");
        let o = Outputs { a1c: f64::NEG_INFINITY, ..Outputs::default() };
        assert_eq!(o.first_non_finite(), Some((Output::A1c, f64::NEG_INFINITY)));
        assert_eq!(Output::A1c.variable().name, "A1c");
    }
}

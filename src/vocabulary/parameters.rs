//! The model's parameters (SI units, names as the FMU's variables) and the integration schemes.
//! Their start values and ranges are those of the variable table (`variables.rs`), the only
//! place they are written; the two integrator tolerances, which are not FMU variables, have
//! theirs in [`REL_TOL`] and [`ABS_TOL`].

use super::error::ModelError;
use super::variables::{parameter_row, Id, Param, Value, VARIABLES};
use serde::{Deserialize, Serialize};

/// Which time integration scheme `Simulation::advance` uses (docs/model.md §11).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub enum IntegratorKind {
    /// Newmark-β on the blade modal coordinates, staggered with the adaptive Dormand-Prince
    /// 5(4) Runge-Kutta pair on the rest (FMU `integrator = 0`, the default).
    NewmarkDormandPrince,
    /// One adaptive Dormand-Prince 5(4) over all states (FMU `integrator = 1`), the reference.
    DormandPrince,
    /// The staggered scheme of `NewmarkDormandPrince` with the cheaper Bogacki-Shampine 3(2)
    /// pair on the slow states (FMU `integrator = 2`): three model evaluations per step instead
    /// of six, for hardware-in-the-loop rates.
    NewmarkBogackiShampine,
}

impl IntegratorKind {
    /// Whether the blade modes are integrated by Newmark (the staggered schemes).
    pub fn staggered(self) -> bool {
        self != IntegratorKind::DormandPrince
    }
    /// The scheme of the FMU's `integrator` parameter (0, 1, 2), `None` for other values.
    pub fn from_index(i: i32) -> Option<IntegratorKind> {
        match i {
            0 => Some(IntegratorKind::NewmarkDormandPrince),
            1 => Some(IntegratorKind::DormandPrince),
            2 => Some(IntegratorKind::NewmarkBogackiShampine),
            _ => None,
        }
    }
    /// The value of the FMU's `integrator` parameter for this scheme.
    pub fn index(self) -> i32 {
        match self {
            IntegratorKind::NewmarkDormandPrince => 0,
            IntegratorKind::DormandPrince => 1,
            IntegratorKind::NewmarkBogackiShampine => 2,
        }
    }
}

/// The model's parameters, SI units. Names follow the FMU's variables.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Parameters {
    /// First flap modal frequency of the elastic blade, rad/s (rotating).
    pub blade_frequency: f64,
    /// true: elastic blade (clamped FE beam); false: articulated rigid blade.
    pub elastic_blade: bool,
    /// Number of span segments of the main rotor.
    pub nr: i32,
    /// Number of azimuth stations of the main rotor.
    pub nw: i32,
    /// Gross mass, kg.
    pub mass: f64,
    /// Main-rotor speed, rad/s (held constant).
    pub rotor_speed: f64,
    /// Initial (trim) true airspeed, m/s.
    pub initial_airspeed: f64,
    /// Initial altitude, m (also the height above ground for the wind shear).
    pub initial_altitude: f64,
    /// Initial heading, rad.
    pub initial_heading: f64,
    /// Start from the trim at the initial airspeed and altitude.
    pub trim_on_init: bool,
    /// MIL-F-8785C wind speed 20 ft above ground, m/s (0 = no shear).
    pub wind_shear_w20: f64,
    /// MIL-F-8785C roughness length z0, m.
    pub wind_shear_z0: f64,
    /// Time at which the shear starts, s.
    pub wind_shear_start_time: f64,
    /// Time integration scheme.
    pub integrator: IntegratorKind,
    /// Relative tolerance of the adaptive integrator.
    pub rel_tol: f64,
    /// Absolute tolerance of the adaptive integrator.
    pub abs_tol: f64,
    /// Largest Newmark step, s (the blade modal system; docs/model.md §11).
    pub newmark_max_step: f64,
    /// Root of the elastic blade: 0 clamped (the paper's), 1 hinged (docs/model.md §3).
    pub blade_root: i32,
    /// Flap modes of the elastic main-rotor blade, 1-4 (docs/model.md §3).
    pub blade_modes: i32,
}

/// A parameter of the library that is not an FMU variable: its default and range.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Tolerance {
    pub name: &'static str,
    pub default: f64,
    pub min: f64,
    pub max: f64,
}

/// `Parameters::rel_tol` (the FMU sets it from fmi2SetupExperiment's `tolerance`).
pub const REL_TOL: Tolerance = Tolerance { name: "rel_tol", default: 1e-6, min: 1e-12, max: 1e-2 };
/// `Parameters::abs_tol`.
pub const ABS_TOL: Tolerance = Tolerance { name: "abs_tol", default: 1e-8, min: 1e-14, max: 1.0 };

impl Default for Parameters {
    /// The start values of the variable table, and [`REL_TOL`] and [`ABS_TOL`].
    fn default() -> Self {
        use Param::*;
        let start = |p| parameter_row(p).start;
        Parameters {
            blade_frequency: start(BladeFrequency).real(),
            elastic_blade: start(ElasticBlade).boolean(),
            nr: start(Nr).integer(),
            nw: start(Nw).integer(),
            mass: start(Mass).real(),
            rotor_speed: start(RotorSpeed).real(),
            initial_airspeed: start(InitialAirspeed).real(),
            initial_altitude: start(InitialAltitude).real(),
            initial_heading: start(InitialHeading).real(),
            trim_on_init: start(TrimOnInit).boolean(),
            wind_shear_w20: start(WindShearW20).real(),
            wind_shear_z0: start(WindShearZ0).real(),
            wind_shear_start_time: start(WindShearStartTime).real(),
            integrator: IntegratorKind::from_index(start(Integrator).integer())
                .expect("the start value of `integrator` names a scheme"),
            rel_tol: REL_TOL.default,
            abs_tol: ABS_TOL.default,
            newmark_max_step: start(NewmarkMaxStep).real(),
            blade_root: start(BladeRoot).integer(),
            blade_modes: start(BladeModes).integer(),
        }
    }
}

impl Parameters {
    /// The value of the FMU parameter `p` (`None` for `aircraft_file` and `ground_altitude`,
    /// which the FMU holds).
    pub fn get(&self, p: Param) -> Option<Value> {
        use Param::*;
        use Value::{Boolean, Integer, Real};
        Some(match p {
            BladeFrequency => Real(self.blade_frequency),
            ElasticBlade => Boolean(self.elastic_blade),
            Nr => Integer(self.nr),
            Nw => Integer(self.nw),
            Mass => Real(self.mass),
            RotorSpeed => Real(self.rotor_speed),
            InitialAirspeed => Real(self.initial_airspeed),
            InitialAltitude => Real(self.initial_altitude),
            InitialHeading => Real(self.initial_heading),
            TrimOnInit => Boolean(self.trim_on_init),
            WindShearW20 => Real(self.wind_shear_w20),
            WindShearZ0 => Real(self.wind_shear_z0),
            WindShearStartTime => Real(self.wind_shear_start_time),
            Integrator => Integer(self.integrator.index()),
            AircraftFile | GroundAltitude => return None,
            NewmarkMaxStep => Real(self.newmark_max_step),
            BladeRoot => Integer(self.blade_root),
            BladeModes => Integer(self.blade_modes),
        })
    }

    /// Sets the FMU parameter `p`. Only the type is checked here, and `integrator`, whose
    /// value must name a scheme; the ranges are checked by [`Parameters::validate`].
    pub fn set(&mut self, p: Param, value: Value) -> Result<(), ModelError> {
        use Param::*;
        use Value::{Boolean, Integer, Real};
        match (p, value) {
            (BladeFrequency, Real(x)) => self.blade_frequency = x,
            (ElasticBlade, Boolean(b)) => self.elastic_blade = b,
            (Nr, Integer(n)) => self.nr = n,
            (Nw, Integer(n)) => self.nw = n,
            (Mass, Real(x)) => self.mass = x,
            (RotorSpeed, Real(x)) => self.rotor_speed = x,
            (InitialAirspeed, Real(x)) => self.initial_airspeed = x,
            (InitialAltitude, Real(x)) => self.initial_altitude = x,
            (InitialHeading, Real(x)) => self.initial_heading = x,
            (TrimOnInit, Boolean(b)) => self.trim_on_init = b,
            (WindShearW20, Real(x)) => self.wind_shear_w20 = x,
            (WindShearZ0, Real(x)) => self.wind_shear_z0 = x,
            (WindShearStartTime, Real(x)) => self.wind_shear_start_time = x,
            (Integrator, Integer(i)) => {
                let row = parameter_row(Integrator);
                self.integrator =
                    IntegratorKind::from_index(i).ok_or_else(|| ModelError::out_of_range(row, i as f64))?
            }
            (NewmarkMaxStep, Real(x)) => self.newmark_max_step = x,
            (BladeRoot, Integer(i)) => self.blade_root = i,
            (BladeModes, Integer(i)) => self.blade_modes = i,
            (p, value) => {
                let row = parameter_row(p);
                return Err(ModelError::WrongType {
                    name: row.name,
                    ty: row.ty.with_article(),
                    given: value.ty().name(),
                });
            }
        }
        Ok(())
    }

    /// Checks every parameter against its rule (finite, inside the range of its row of the
    /// variable table, or of [`REL_TOL`] / [`ABS_TOL`]); the error names the parameter and the
    /// range. This is the one check of the parameters on their way to the physics
    /// (`Helicopter::new` calls it). The blade frequency's true floor depends on the blade data
    /// and is found when the blade is built (`blade::elastic_mode`).
    pub fn validate(&self) -> Result<(), ModelError> {
        for v in VARIABLES {
            let Id::Parameter(p) = v.id else { continue };
            if let Some(x) = self.get(p).as_ref().and_then(Value::number) {
                ModelError::check(v, x)?;
            }
        }
        for (t, x) in [(REL_TOL, self.rel_tol), (ABS_TOL, self.abs_tol)] {
            ModelError::check_number(t.name, x, Some(t.min), Some(t.max))?;
        }
        if !self.elastic_blade && self.blade_modes != 1 {
            return Err(ModelError::Blade(format!(
                "parameter `blade_modes` = {} needs `elastic_blade` = true: the articulated rigid blade has one flap mode",
                self.blade_modes
            )));
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn defaults_are_the_table_start_values_and_valid() {
        let p = Parameters::default();
        for v in VARIABLES {
            let Id::Parameter(q) = v.id else { continue };
            let fmu_only = matches!(q, Param::AircraftFile | Param::GroundAltitude);
            assert_eq!(p.get(q), v.start.value().filter(|_| !fmu_only), "{}", v.name);
        }
        assert_eq!((p.rel_tol, p.abs_tol), (REL_TOL.default, ABS_TOL.default));
        p.validate().unwrap();
    }

    #[test]
    fn the_range_of_integrator_is_the_set_of_schemes() {
        let row = parameter_row(Param::Integrator);
        for i in -2..=5 {
            let mut p = Parameters::default();
            let set = p.set(Param::Integrator, Value::Integer(i));
            assert_eq!(set.is_ok(), ModelError::check(row, i as f64).is_ok(), "integrator = {i}");
            assert_eq!(set.is_ok(), IntegratorKind::from_index(i).is_some());
            match set {
                Ok(()) => assert_eq!(p.integrator.index(), i),
                Err(e) => {
                    assert_eq!(e.to_string(), format!("parameter `integrator` = {i} is out of range: allowed [0, 2]"))
                }
            }
        }
    }

    #[test]
    fn validate_names_the_parameter_and_its_rule() {
        let check = |p: Parameters| p.validate().unwrap_err().to_string();
        let d = Parameters::default;
        assert_eq!(
            check(Parameters { blade_frequency: -1.0, ..d() }),
            "parameter `blade_frequency` = -1 is out of range: allowed [0, 1000]"
        );
        assert_eq!(check(Parameters { nr: 0, ..d() }), "parameter `Nr` = 0 is out of range: allowed [2, 200]");
        assert_eq!(check(Parameters { mass: f64::NAN, ..d() }), "variable `mass` = NaN is not a finite number");
        assert_eq!(
            check(Parameters { wind_shear_start_time: -1.0, ..d() }),
            "parameter `wind_shear_start_time` = -1 is out of range: allowed [0, inf]"
        );
        assert_eq!(
            check(Parameters { rel_tol: 1.0, ..d() }),
            "parameter `rel_tol` = 1 is out of range: allowed [0.000000000001, 0.01]"
        );
        // the bounds themselves are allowed
        Parameters { blade_frequency: 28.1, nw: 720, abs_tol: 1.0, ..d() }.validate().unwrap();
    }

    #[test]
    fn set_refuses_the_wrong_type() {
        let mut p = Parameters::default();
        let e = p.set(Param::Mass, Value::Integer(3)).unwrap_err();
        assert_eq!(e.to_string(), "variable `mass` is a Real variable, not Integer");
        assert_eq!(p, Parameters::default());
    }
}

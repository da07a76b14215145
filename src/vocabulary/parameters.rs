//! The model's parameters (SI units, names as the FMU's variables) and the integration schemes.

use super::error::ModelError;
use serde::{Deserialize, Serialize};

/// Which time integration scheme [`Simulation::advance`] uses (docs/model.md §11).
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
}

impl Default for Parameters {
    fn default() -> Self {
        Parameters {
            blade_frequency: 46.39,
            elastic_blade: true,
            nr: 10,
            nw: 20,
            mass: 7257.9,
            // GenHel and TM-85890 (258 rpm); the paper prints 26.83 rad/s, the rotor radius in feet
            rotor_speed: 27.0,
            initial_airspeed: 51.44,
            initial_altitude: 1600.2,
            initial_heading: 0.0,
            trim_on_init: true,
            wind_shear_w20: 0.0,
            wind_shear_z0: 0.61,
            wind_shear_start_time: 0.5,
            integrator: IntegratorKind::NewmarkDormandPrince,
            rel_tol: 1e-6,
            abs_tol: 1e-8,
            newmark_max_step: 0.005,
        }
    }
}

/// One parameter's allowed range, as the FMU's modelDescription declares it.
pub struct Range {
    pub name: &'static str,
    pub min: f64,
    pub max: f64,
}

impl Parameters {
    /// The allowed range of each real or integer parameter (the modelDescription's min/max).
    pub const RANGES: &'static [Range] = &[
        Range { name: "blade_frequency", min: 28.0, max: 1000.0 },
        Range { name: "Nr", min: 1.0, max: 200.0 },
        Range { name: "Nw", min: 4.0, max: 720.0 },
        Range { name: "mass", min: 1000.0, max: 20000.0 },
        Range { name: "rotor_speed", min: 10.0, max: 60.0 },
        Range { name: "initial_airspeed", min: 0.0, max: 90.0 },
        Range { name: "initial_altitude", min: 10.0, max: 6000.0 },
        Range { name: "initial_heading", min: -2.0 * std::f64::consts::PI, max: 2.0 * std::f64::consts::PI },
        Range { name: "wind_shear_W20", min: -30.0, max: 30.0 },
        Range { name: "wind_shear_z0", min: 0.001, max: 5.0 },
        Range { name: "wind_shear_start_time", min: 0.0, max: f64::INFINITY },
        Range { name: "newmark_max_step", min: 1e-4, max: 0.05 },
        Range { name: "rel_tol", min: 1e-12, max: 1e-2 },
        Range { name: "abs_tol", min: 1e-14, max: 1.0 },
    ];

    fn values(&self) -> [f64; 14] {
        [
            self.blade_frequency,
            self.nr as f64,
            self.nw as f64,
            self.mass,
            self.rotor_speed,
            self.initial_airspeed,
            self.initial_altitude,
            self.initial_heading,
            self.wind_shear_w20,
            self.wind_shear_z0,
            self.wind_shear_start_time,
            self.newmark_max_step,
            self.rel_tol,
            self.abs_tol,
        ]
    }

    /// Check every parameter against its range; the error names the parameter and the range.
    /// (The blade frequency's true floor depends on the blade data and is checked when the
    /// blade is built.)
    pub fn validate(&self) -> Result<(), ModelError> {
        for (r, v) in Self::RANGES.iter().zip(self.values()) {
            if !v.is_finite() {
                return Err(ModelError::NonFinite { name: r.name, value: v });
            }
            if v < r.min || v > r.max {
                return Err(ModelError::ParameterOutOfRange { name: r.name, value: v, min: r.min, max: r.max });
            }
        }
        Ok(())
    }
}

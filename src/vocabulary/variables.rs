//! THE table of HeliElastic's FMU variables: the single source of truth for the value
//! references, names, causalities, variabilities, types, units, start values, ranges and
//! descriptions, from which come
//! * `modelDescription.xml` (FMI 2.0 §2.2), written by `build.rs` (which compiles this file
//!   through `#[path]` and refuses a table that breaks the rules of
//!   `modelDescription/common.rs`: unique value references and names, a declared unit and a
//!   description for every variable, the causality/variability/initial combinations of FMI 2.0
//!   §2.2.7, start values of the right type inside their range);
//! * `Parameters::default()` (the start values) and `Parameters::validate` (the ranges), in
//!   `parameters.rs`;
//! * the `Inputs` and `Outputs` structs of `signals.rs`, declared from the lists
//!   `with_inputs!` and `with_outputs!` below, with the enums [`Input`] and [`Output`];
//! * the variables the FMI kit (`src/fmi/`) serves for the HeliElastic FMU (`src/fmu/`).
//!
//! No dependencies besides `scalar_variable.rs` (the row type), so that `build.rs` can compile
//! it. FMI 2.0 `Integer`, `Boolean` and `String` variables have no `unit` attribute (§2.2.7):
//! for them the unit recorded here is documentation only (always `"1"`).

#![allow(dead_code)]

use super::scalar_variable::{parameter, signal};
pub use super::scalar_variable::{
    Causality, DisplayUnitDef, Initial, Start, Type, UnitDef, Value, Variability, Variable, DISPLAY_UNITS, UNITS,
};
use super::units::KNOT;

/// A row of HeliElastic's table.
pub type Var = Variable<Id>;

/// Identifies a variable independently of its value reference.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Id {
    Parameter(Param),
    Input(Input),
    Output(Output),
}

/// The parameters (their rows are written out below; the library's `Parameters` holds all but
/// `aircraft_file`, which only the FMU reads).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Param {
    BladeFrequency,
    ElasticBlade,
    Nr,
    Nw,
    Mass,
    RotorSpeed,
    InitialAirspeed,
    InitialAltitude,
    InitialHeading,
    TrimOnInit,
    WindShearW20,
    WindShearZ0,
    WindShearStartTime,
    Integrator,
    AircraftFile,
    NewmarkMaxStep,
    BladeRoot,
    BladeModes,
    GroundAltitude,
}

/// The stops of a stick input: a delta of ±100 % moves a stick from any trimmed position to
/// either stop; the resulting position saturates at 0 % and 100 % (a warning the first time).
const STICK_MIN: f64 = -100.0;
const STICK_MAX: f64 = 100.0;
/// The bound of a wind input, m/s (97 kt): beyond the strongest winds a helicopter flies in
/// (MIL-F-8785C's severe turbulence and microbursts stay below 30 m/s) and beyond the
/// airspeed range of the model's aerodynamic data; a value outside is refused.
const WIND_MAX: f64 = 50.0;

/// THE inputs, one entry each: `(field of Inputs, variant of Input, value reference, name,
/// unit, description; builder calls of the row)`, all Real, start value 0. `with_inputs!(m
/// args...)` expands to `m! { args... ; entries }`: below into the enum [`Input`] and the rows of
/// the table, in `signals.rs` into the struct `Inputs`.
macro_rules! with_inputs {
    ($then:ident $($args:tt)*) => {
        $then! { $($args)* ;
            (collective_delta, CollectiveDelta, 100, "collective_delta", "%",
                "added to the trimmed collective stick, percent of full travel; positive up (more pitch on every main-rotor blade); the position saturates at 0 % = full down and 100 % = full up";
                .range(STICK_MIN, STICK_MAX)),
            (lateral_delta, LateralDelta, 101, "lateral_delta", "%",
                "added to the trimmed lateral stick, percent of full travel; positive right (rolls right); the position saturates at 0 % = full left and 100 % = full right";
                .range(STICK_MIN, STICK_MAX)),
            (longitudinal_delta, LongitudinalDelta, 102, "longitudinal_delta", "%",
                "added to the trimmed longitudinal stick, percent of full travel; positive forward (pitches nose down); the position saturates at 0 % = full aft and 100 % = full forward";
                .range(STICK_MIN, STICK_MAX)),
            (pedal_delta, PedalDelta, 103, "pedal_delta", "%",
                "added to the trimmed pedal position, percent of full travel; positive right pedal (yaws nose right); the position saturates at 0 % = full left pedal and 100 % = full right pedal";
                .range(STICK_MIN, STICK_MAX)),
            (wind_north, WindNorth, 104, "wind_north", "m/s",
                "wind velocity, north component (NED: positive = air moving towards north), added to the built-in shear; |value| <= 50 m/s";
                .range(-WIND_MAX, WIND_MAX).display("kn")),
            (wind_east, WindEast, 105, "wind_east", "m/s",
                "wind velocity, east component (NED: positive = air moving towards east), added to the built-in shear; |value| <= 50 m/s";
                .range(-WIND_MAX, WIND_MAX).display("kn")),
            (wind_down, WindDown, 106, "wind_down", "m/s",
                "wind velocity, down component (NED: positive = air moving downwards, a downdraft), added to the built-in shear; |value| <= 50 m/s";
                .range(-WIND_MAX, WIND_MAX).display("kn")),
        }
    };
}
pub(crate) use with_inputs;

/// Every input, by name (the direct dependencies of the rotor loads). The blade pitch angles
/// depend on the sticks of the rigging's mixing (docs/model.md §9: collective into all four,
/// pedal into the longitudinal cyclic).
const ALL_INPUTS: &[&str] =
    &["collective_delta", "lateral_delta", "longitudinal_delta", "pedal_delta", "wind_north", "wind_east", "wind_down"];

/// THE outputs, one entry each: `(field of Outputs, variant of Output, value reference, name,
/// unit, description; builder calls of the row)`, all Real, SI units (angles rad, rates rad/s),
/// with their display unit and the inputs each depends on directly (`.depends(..)`, checked by
/// measurement in tests/fmi_abi.rs: the states of the model have none). Expanded like
/// `with_inputs!`: below into the enum [`Output`] and the rows, in `signals.rs` into the
/// struct `Outputs`.
macro_rules! with_outputs {
    ($then:ident $($args:tt)*) => {
        $then! { $($args)* ;
        (u, U, 200, "u", "m/s", "body-axis velocity, forward"; .display("kn").depends(&[])),
        (v, V, 201, "v", "m/s", "body-axis velocity, right"; .display("kn").depends(&[])),
        (w, W, 202, "w", "m/s", "body-axis velocity, down"; .display("kn").depends(&[])),
        (p, P, 203, "p", "rad/s", "roll rate, body axes"; .display("deg/s").depends(&[])),
        (q, Q, 204, "q", "rad/s", "pitch rate, body axes"; .display("deg/s").depends(&[])),
        (r, R, 205, "r", "rad/s", "yaw rate, body axes"; .display("deg/s").depends(&[])),
        (phi, Phi, 206, "phi", "rad", "roll angle (Euler, right wing down positive), wrapped to (-pi, pi]"; .display("deg").depends(&[])),
        (theta, Theta, 207, "theta", "rad", "pitch angle (Euler, nose up positive), in [-pi/2, pi/2]"; .display("deg").depends(&[])),
        (psi, Psi, 208, "psi", "rad", "heading (Euler yaw angle, from north towards east), wrapped to (-pi, pi]"; .display("deg").depends(&[])),
        (north, North, 209, "north", "m", "position north of the start point"; .depends(&[])),
        (east, East, 210, "east", "m", "position east of the start point"; .depends(&[])),
        (altitude, Altitude, 211, "altitude", "m", "altitude (the reference of initial_altitude and ground_altitude); reaching ground_altitude ends the run"; .display("ft").depends(&[])),
        (vertical_speed, VerticalSpeed, 212, "vertical_speed", "m/s", "vertical speed, up positive"; .display("ft/min").depends(&[])),
        (airspeed, Airspeed, 213, "airspeed", "m/s", "true airspeed"; .display("kn").depends(&["wind_north", "wind_east", "wind_down"])),
        (beta0, Beta0, 214, "beta0", "rad", "main-rotor coning (flap multiblade coordinate)"; .display("deg").depends(&[])),
        (beta1c, Beta1c, 215, "beta1c", "rad", "main-rotor longitudinal flap (cosine multiblade coordinate)"; .display("deg").depends(&[])),
        (beta1s, Beta1s, 216, "beta1s", "rad", "main-rotor lateral flap (sine multiblade coordinate)"; .display("deg").depends(&[])),
        (lambda0, Lambda0, 217, "lambda0", "1", "uniform inflow ratio of the main rotor"; .depends(&[])),
        (lambda1c, Lambda1c, 218, "lambda1c", "1", "cosine inflow ratio of the main rotor"; .depends(&[])),
        (lambda1s, Lambda1s, 219, "lambda1s", "1", "sine inflow ratio of the main rotor"; .depends(&[])),
        (thrust, Thrust, 220, "thrust", "N", "main-rotor thrust"; .depends(ALL_INPUTS)),
        (main_rotor_power, MainRotorPower, 221, "main_rotor_power", "W", "main-rotor shaft power"; .depends(ALL_INPUTS)),
        (rotor_x, RotorX, 222, "rotor_X", "N", "main-rotor hub force on the airframe (aerodynamic, and the blades' inertia and weight), body x axis"; .depends(ALL_INPUTS)),
        (rotor_y, RotorY, 223, "rotor_Y", "N", "main-rotor hub force on the airframe (aerodynamic, and the blades' inertia and weight), body y axis"; .depends(ALL_INPUTS)),
        (rotor_z, RotorZ, 224, "rotor_Z", "N", "main-rotor hub force on the airframe (aerodynamic, and the blades' inertia and weight), body z axis"; .depends(ALL_INPUTS)),
        (rotor_l, RotorL, 225, "rotor_L", "N.m", "main-rotor hub moment on the airframe about the hub, body x axis (roll)"; .depends(ALL_INPUTS)),
        (rotor_m, RotorM, 226, "rotor_M", "N.m", "main-rotor hub moment on the airframe about the hub, body y axis (pitch)"; .depends(ALL_INPUTS)),
        (rotor_n, RotorN, 227, "rotor_N", "N.m", "main-rotor hub moment on the airframe about the hub, body z axis (yaw)"; .depends(ALL_INPUTS)),
        (theta0_main, Theta0Main, 228, "theta0_main", "rad", "main-rotor collective pitch (at the root of the twist table)"; .display("deg").depends(&["collective_delta"])),
        (a1c, A1c, 229, "A1c", "rad", "main-rotor lateral cyclic pitch, the cos(psi + phase) coefficient (positive tilts the disc left)"; .display("deg").depends(&["collective_delta", "lateral_delta"])),
        (b1c, B1c, 230, "B1c", "rad", "main-rotor longitudinal cyclic pitch, the sin(psi + phase) coefficient (negative tilts the disc forward)"; .display("deg").depends(&["collective_delta", "longitudinal_delta", "pedal_delta"])),
        (theta0_tail, Theta0Tail, 231, "theta0_tail", "rad", "tail-rotor blade pitch at the root of its linear twist (GenHel's collective plus its 5 deg bias)"; .display("deg").depends(&["collective_delta", "pedal_delta"])),
        (collective_pct, CollectivePct, 232, "collective_pct", "%", "collective stick position, percent of full travel (0 % = full down)"; .depends(&["collective_delta"])),
        (lateral_pct, LateralPct, 233, "lateral_pct", "%", "lateral stick position, percent of full travel (100 % = full right)"; .depends(&["lateral_delta"])),
        (longitudinal_pct, LongitudinalPct, 234, "longitudinal_pct", "%", "longitudinal stick position, percent of full travel (100 % = full forward)"; .depends(&["longitudinal_delta"])),
        (pedal_pct, PedalPct, 235, "pedal_pct", "%", "pedal position, percent of full travel (100 % = full right pedal)"; .depends(&["pedal_delta"])),
        }
    };
}
pub(crate) use with_outputs;

/// Declares the enum `$Enum` of a list and the rows `$rows` of its variables (causality
/// `Causality::$Enum`).
macro_rules! signal_rows {
    ($Enum:ident $rows:ident ;
     $(($field:ident, $V:ident, $vr:literal, $name:literal, $unit:literal, $desc:expr $(; $($extra:tt)+)?)),* $(,)?) => {
        #[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
        pub enum $Enum {
            $($V),*
        }
        impl $Enum {
            /// Every one, in the order of the table.
            pub const ALL: [$Enum; [$($vr),*].len()] = [$($Enum::$V),*];
            /// Its row of the table.
            pub fn variable(self) -> &'static Var {
                by_id(Id::$Enum(self))
            }
        }
        const $rows: [Var; $Enum::ALL.len()] =
            [$(signal(Causality::$Enum, Id::$Enum($Enum::$V), $vr, $name, $unit, $desc) $($($extra)+)?),*];
    };
}

with_inputs!(signal_rows Input INPUT_ROWS);
with_outputs!(signal_rows Output OUTPUT_ROWS);

const TWO_PI: f64 = core::f64::consts::TAU;

use Id::Parameter as P;
use Param::*;
use Type::{Boolean, Integer, Real, String as Str};

/// The parameters, value references 1.. (the inputs are 100.., the outputs 200..).
#[rustfmt::skip]
const PARAMETER_ROWS: [Var; 19] = [
    parameter(P(BladeFrequency), 1, "blade_frequency", Real, "rad/s", Start::Real(46.39), Some(0.0), Some(1000.0),
        "rotating frequency of the tuned flap mode of the elastic blade: the first mode of the clamped blade, the first elastic mode (mode 2) of the hinged one; 0 = the blade's own stiffness; a value the blade cannot reach at rotor_speed (for the clamped UH-60A blade below about 1.04 rotor_speed, 28.05 rad/s at 27 rad/s) is refused at initialization naming both and the attainable range"),
    parameter(P(ElasticBlade), 2, "elastic_blade", Boolean, "1", Start::Boolean(true), None, None,
        "true: elastic blade (finite-element beam, root by blade_root); false: articulated rigid blade"),
    parameter(P(Nr), 3, "Nr", Integer, "1", Start::Integer(10), Some(2.0), Some(200.0),
        "number of span segments of the main rotor (one segment cannot trim)"),
    parameter(P(Nw), 4, "Nw", Integer, "1", Start::Integer(20), Some(4.0), Some(720.0),
        "number of azimuth stations of the main rotor"),
    parameter(P(Mass), 5, "mass", Real, "kg", Start::Real(7257.9), Some(4000.0), Some(10000.0),
        "gross mass (from below the UH-60A's empty mass, about 5200 kg, to its maximum gross mass, 9979 kg = 22000 lb)"),
    parameter(P(RotorSpeed), 6, "rotor_speed", Real, "rad/s", Start::Real(27.0), Some(24.0), Some(32.0),
        "main-rotor speed, held constant (GenHel and TM-85890: 27.0 rad/s, 258 rpm; the paper prints 26.83, which is the UH-60A's rotor radius in feet); the elastic blade also needs blade_frequency above its floor, about 1.04 rotor_speed").display("rpm"),
    parameter(P(InitialAirspeed), 7, "initial_airspeed", Real, "m/s", Start::Real(100.0 * KNOT), Some(0.0), Some(85.0),
        "initial (trim) true airspeed (the trim converges up to 85 m/s = 165 kt at the start values)").display("kn"),
    parameter(P(InitialAltitude), 8, "initial_altitude", Real, "m", Start::Real(1600.2), Some(10.0), Some(5000.0),
        "initial altitude, also the height above ground for the wind shear; must be above ground_altitude").display("ft"),
    parameter(P(InitialHeading), 9, "initial_heading", Real, "rad", Start::Real(0.0), Some(-TWO_PI), Some(TWO_PI),
        "initial heading").display("deg"),
    parameter(P(TrimOnInit), 10, "trim_on_init", Boolean, "1", Start::Boolean(true), None, None,
        "start from the trim at the initial airspeed and altitude"),
    parameter(P(WindShearW20), 11, "wind_shear_W20", Real, "m/s", Start::Real(0.0), Some(-30.0), Some(30.0),
        "MIL-F-8785C wind speed 20 ft above ground (0: no shear)").display("kn"),
    parameter(P(WindShearZ0), 12, "wind_shear_z0", Real, "m", Start::Real(0.61), Some(0.001), Some(5.0),
        "MIL-F-8785C roughness length z0"),
    parameter(P(WindShearStartTime), 13, "wind_shear_start_time", Real, "s", Start::Real(0.5), Some(0.0), None,
        "time at which the wind shear starts"),
    parameter(P(Integrator), 14, "integrator", Integer, "1", Start::Integer(0), Some(0.0), Some(2.0),
        "time integration: 0 Newmark on the blade modes staggered with adaptive Dormand-Prince 5(4) on the rest, 1 single adaptive Dormand-Prince over all states, 2 as 0 with the cheaper Bogacki-Shampine 3(2) pair"),
    parameter(P(AircraftFile), 15, "aircraft_file", Str, "1", Start::String("uh60a.json"), None, None,
        "aircraft data file (JSON); a relative path is resolved against the FMU's resources directory, an absolute path is used as is"),
    parameter(P(NewmarkMaxStep), 16, "newmark_max_step", Real, "s", Start::Real(0.005), Some(1e-4), Some(0.05),
        "largest Newmark step of the blade modal system"),
    parameter(P(BladeRoot), 17, "blade_root", Integer, "1", Start::Integer(0), Some(0.0), Some(1.0),
        "root of the elastic blade: 0 clamped (the paper's cantilever), 1 hinged at the aircraft file's flap hinge offset with its hinge spring (the UH-60A's articulated blade; set blade_frequency = 0 for its own stiffness, blade_frequency then tunes mode 2, the first elastic mode)"),
    parameter(P(BladeModes), 18, "blade_modes", Integer, "1", Start::Integer(1), Some(1.0), Some(4.0),
        "number of flap modes of the elastic main-rotor blade (finite-element rotating modes), each in multi-blade coordinates; 1 with the articulated rigid blade"),
    parameter(P(GroundAltitude), 19, "ground_altitude", Real, "m", Start::Real(0.0), Some(-500.0), Some(5000.0),
        "altitude of the ground: when the altitude reaches it, fmi2DoStep ends the run at the contact time with fmi2Discard (ground contact at t, vertical speed); must be below initial_altitude").display("ft"),
];

/// The variables, in the order of `<ModelVariables>` (the 1-based index in this slice is the
/// `index` used by `<ModelStructure>`, FMI 2.0 §2.2.8): the parameters, the inputs, the outputs.
pub const VARIABLES: &[Var] = &concat::<{ PARAMETER_ROWS.len() + INPUT_ROWS.len() + OUTPUT_ROWS.len() }>([
    &PARAMETER_ROWS,
    &INPUT_ROWS,
    &OUTPUT_ROWS,
]);

/// The rows of `parts` one after the other (`N` is their total number).
const fn concat<const N: usize>(parts: [&[Var]; 3]) -> [Var; N] {
    let mut out = [parts[0][0]; N];
    let (mut k, mut p) = (0, 0);
    while p < parts.len() {
        let mut i = 0;
        while i < parts[p].len() {
            out[k] = parts[p][i];
            k += 1;
            i += 1;
        }
        p += 1;
    }
    assert!(k == N, "N is not the number of rows");
    out
}

/// The row with value reference `vr`, if any.
pub fn by_vr(vr: u32) -> Option<&'static Var> {
    VARIABLES.iter().find(|v| v.vr == vr)
}

/// The row named `name`, if any.
pub fn by_name(name: &str) -> Option<&'static Var> {
    VARIABLES.iter().find(|v| v.name == name)
}

/// The row of `id` (every [`Id`] has exactly one row; checked by the tests).
pub fn by_id(id: Id) -> &'static Var {
    match VARIABLES.iter().find(|v| v.id == id) {
        Some(v) => v,
        None => panic!("variable id without a row in VARIABLES"),
    }
}

/// The row of the parameter `p`.
pub fn parameter_row(p: Param) -> &'static Var {
    by_id(Id::Parameter(p))
}

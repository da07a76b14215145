//! THE table of the FMU's variables: the single source of truth for the value references,
//! names, causalities, variabilities, types, units, start values, ranges and descriptions.
//!
//! This file is pure data with no dependencies (only `core`/`std` constants), so that it can be
//! compiled twice: once inside the crate (`crate::variables`, used by the FMI layer in
//! `src/fmi/`), and once inside `build.rs` through `#[path = "src/variables.rs"] mod variables;`,
//! where it is turned into `modelDescription.xml` (FMI 2.0 §2.2).
//!
//! Rules checked by `build.rs` (it refuses to build otherwise):
//! * value references are unique (one namespace for all types, which FMI 2.0 §2.2.7 allows);
//! * names are unique;
//! * every variable has a unit (from [`UNITS`]) and a description;
//! * the causality / variability / initial combinations are those allowed by the table of
//!   FMI 2.0 §2.2.7 (parameter: fixed|tunable + exact; input: continuous, no `initial`,
//!   with a start value; output: continuous + calculated, no start value).
//!
//! The real and integer parameter ranges here are the ones enforced by
//! `Parameters::validate` in `src/simulation.rs`; keep both in step.
//!
//! FMI 2.0 `Integer`, `Boolean` and `String` variables have no `unit` attribute in the XML
//! schema (§2.2.7); for them the unit recorded here is documentation only (always `"1"`).

#![allow(dead_code)]

/// FMI 2.0 §2.2.7 `causality`.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Causality {
    Parameter,
    Input,
    Output,
}

/// FMI 2.0 §2.2.7 `variability`.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Variability {
    Fixed,
    Tunable,
    Continuous,
}

/// FMI 2.0 §2.2.7 `initial`.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Initial {
    Exact,
    Calculated,
}

/// The FMI 2.0 base type of a variable (the child element of `<ScalarVariable>`).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Type {
    Real,
    Integer,
    Boolean,
    String,
}

/// A start value.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Start {
    /// No start value (outputs with `initial="calculated"`).
    None,
    Real(f64),
    Integer(i32),
    Boolean(bool),
    String(&'static str),
}

/// Identifies a variable independently of its value reference; the FMI layer matches on it.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Id {
    // parameters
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
    // inputs
    CollectiveDelta,
    LateralDelta,
    LongitudinalDelta,
    PedalDelta,
    WindNorth,
    WindEast,
    WindDown,
    // outputs
    U,
    V,
    W,
    P,
    Q,
    R,
    Phi,
    Theta,
    Psi,
    North,
    East,
    Altitude,
    VerticalSpeed,
    Airspeed,
    Beta0,
    Beta1c,
    Beta1s,
    Lambda0,
    Lambda1c,
    Lambda1s,
    Thrust,
    MainRotorPower,
    RotorX,
    RotorY,
    RotorZ,
    RotorL,
    RotorM,
    RotorN,
    Theta0Main,
    A1c,
    B1c,
    Theta0Tail,
    CollectivePct,
    LateralPct,
    LongitudinalPct,
    PedalPct,
}

/// One row of the table (one FMI 2.0 `<ScalarVariable>`).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Variable {
    pub id: Id,
    pub vr: u32,
    pub name: &'static str,
    pub causality: Causality,
    pub variability: Variability,
    /// `None`: the attribute is not written (inputs).
    pub initial: Option<Initial>,
    pub ty: Type,
    /// A name from [`UNITS`].
    pub unit: &'static str,
    pub start: Start,
    /// Range, for Real and Integer (integers are stored exactly in an f64).
    pub min: Option<f64>,
    pub max: Option<f64>,
    pub description: &'static str,
}

/// A unit and its SI base-unit exponents and factor (FMI 2.0 §2.2.2 `<BaseUnit>`).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct UnitDef {
    pub name: &'static str,
    pub kg: i32,
    pub m: i32,
    pub s: i32,
    pub rad: i32,
    pub factor: f64,
}

const fn unit(name: &'static str, kg: i32, m: i32, s: i32, rad: i32, factor: f64) -> UnitDef {
    UnitDef { name, kg, m, s, rad, factor }
}

/// Every unit used by [`VARIABLES`].
pub const UNITS: &[UnitDef] = &[
    unit("m", 0, 1, 0, 0, 1.0),
    unit("m/s", 0, 1, -1, 0, 1.0),
    unit("rad", 0, 0, 0, 1, 1.0),
    unit("rad/s", 0, 0, -1, 1, 1.0),
    unit("N", 1, 1, -2, 0, 1.0),
    unit("N.m", 1, 2, -2, 0, 1.0),
    unit("W", 1, 2, -3, 0, 1.0),
    unit("kg", 1, 0, 0, 0, 1.0),
    unit("s", 0, 0, 1, 0, 1.0),
    unit("%", 0, 0, 0, 0, 0.01),
    unit("1", 0, 0, 0, 0, 1.0),
];

const TWO_PI: f64 = core::f64::consts::TAU;

#[allow(clippy::too_many_arguments)]
const fn param(
    id: Id,
    vr: u32,
    name: &'static str,
    ty: Type,
    unit: &'static str,
    start: Start,
    min: Option<f64>,
    max: Option<f64>,
    description: &'static str,
) -> Variable {
    Variable {
        id,
        vr,
        name,
        causality: Causality::Parameter,
        variability: Variability::Fixed,
        initial: Some(Initial::Exact),
        ty,
        unit,
        start,
        min,
        max,
        description,
    }
}

const fn input(id: Id, vr: u32, name: &'static str, unit: &'static str, description: &'static str) -> Variable {
    Variable {
        id,
        vr,
        name,
        causality: Causality::Input,
        variability: Variability::Continuous,
        initial: None,
        ty: Type::Real,
        unit,
        start: Start::Real(0.0),
        min: None,
        max: None,
        description,
    }
}

const fn output(id: Id, vr: u32, name: &'static str, unit: &'static str, description: &'static str) -> Variable {
    Variable {
        id,
        vr,
        name,
        causality: Causality::Output,
        variability: Variability::Continuous,
        initial: Some(Initial::Calculated),
        ty: Type::Real,
        unit,
        start: Start::None,
        min: None,
        max: None,
        description,
    }
}

use Id::*;
use Type::{Boolean, Integer, Real, String as Str};

/// The variables, in the order of `<ModelVariables>` (the 1-based index in this slice is the
/// `index` used by `<ModelStructure>`, FMI 2.0 §2.2.8).
pub const VARIABLES: &[Variable] = &[
    // ---------------- parameters (value references 1..) ----------------
    param(BladeFrequency, 1, "blade_frequency", Real, "rad/s", Start::Real(46.39), Some(28.0), Some(1000.0),
        "first flap modal frequency of the elastic blade (rotating); the exact floor depends on the blade data and is checked at initialization"),
    param(ElasticBlade, 2, "elastic_blade", Boolean, "1", Start::Boolean(true), None, None,
        "true: elastic blade (clamped finite-element beam); false: articulated rigid blade"),
    param(Nr, 3, "Nr", Integer, "1", Start::Integer(10), Some(1.0), Some(200.0),
        "number of span segments of the main rotor"),
    param(Nw, 4, "Nw", Integer, "1", Start::Integer(20), Some(4.0), Some(720.0),
        "number of azimuth stations of the main rotor"),
    param(Mass, 5, "mass", Real, "kg", Start::Real(7257.9), Some(1000.0), Some(20000.0),
        "gross mass"),
    param(RotorSpeed, 6, "rotor_speed", Real, "rad/s", Start::Real(27.0), Some(10.0), Some(60.0),
        "main-rotor speed, held constant (GenHel and TM-85890: 27.0 rad/s, 258 rpm; the paper prints 26.83, which is the UH-60A's rotor radius in feet)"),
    param(InitialAirspeed, 7, "initial_airspeed", Real, "m/s", Start::Real(51.44), Some(0.0), Some(90.0),
        "initial (trim) true airspeed"),
    param(InitialAltitude, 8, "initial_altitude", Real, "m", Start::Real(1600.2), Some(10.0), Some(6000.0),
        "initial altitude, also the height above ground for the wind shear"),
    param(InitialHeading, 9, "initial_heading", Real, "rad", Start::Real(0.0), Some(-TWO_PI), Some(TWO_PI),
        "initial heading"),
    param(TrimOnInit, 10, "trim_on_init", Boolean, "1", Start::Boolean(true), None, None,
        "start from the trim at the initial airspeed and altitude"),
    param(WindShearW20, 11, "wind_shear_W20", Real, "m/s", Start::Real(0.0), Some(-30.0), Some(30.0),
        "MIL-F-8785C wind speed 20 ft above ground (0: no shear)"),
    param(WindShearZ0, 12, "wind_shear_z0", Real, "m", Start::Real(0.61), Some(0.001), Some(5.0),
        "MIL-F-8785C roughness length z0"),
    param(WindShearStartTime, 13, "wind_shear_start_time", Real, "s", Start::Real(0.5), Some(0.0), None,
        "time at which the wind shear starts"),
    param(Integrator, 14, "integrator", Integer, "1", Start::Integer(0), Some(0.0), Some(2.0),
        "time integration: 0 Newmark on the blade modes staggered with adaptive Dormand-Prince 5(4) on the rest, 1 single adaptive Dormand-Prince over all states, 2 as 0 with the cheaper Bogacki-Shampine 3(2) pair"),
    param(AircraftFile, 15, "aircraft_file", Str, "1", Start::String("uh60a.json"), None, None,
        "aircraft data file (JSON); a relative path is resolved against the FMU's resources directory, an absolute path is used as is"),
    param(NewmarkMaxStep, 16, "newmark_max_step", Real, "s", Start::Real(0.005), Some(1e-4), Some(0.05),
        "largest Newmark step of the blade modal system"),
    // ---------------- inputs (value references 100..) ----------------
    input(CollectiveDelta, 100, "collective_delta", "%", "added to the trimmed collective stick, percent of full travel (0 % = full down, 100 % = full up)"),
    input(LateralDelta, 101, "lateral_delta", "%", "added to the trimmed lateral stick, percent of full travel (0 % = full left, 100 % = full right)"),
    input(LongitudinalDelta, 102, "longitudinal_delta", "%", "added to the trimmed longitudinal stick, percent of full travel (0 % = full aft, 100 % = full forward)"),
    input(PedalDelta, 103, "pedal_delta", "%", "added to the trimmed pedal position, percent of full travel (0 % = full left pedal, 100 % = full right pedal)"),
    input(WindNorth, 104, "wind_north", "m/s", "wind towards north (NED), added to the built-in shear"),
    input(WindEast, 105, "wind_east", "m/s", "wind towards east (NED), added to the built-in shear"),
    input(WindDown, 106, "wind_down", "m/s", "wind downwards (NED), added to the built-in shear"),
    // ---------------- outputs (value references 200..) ----------------
    output(U, 200, "u", "m/s", "body-axis velocity, forward"),
    output(V, 201, "v", "m/s", "body-axis velocity, right"),
    output(W, 202, "w", "m/s", "body-axis velocity, down"),
    output(P, 203, "p", "rad/s", "roll rate, body axes"),
    output(Q, 204, "q", "rad/s", "pitch rate, body axes"),
    output(R, 205, "r", "rad/s", "yaw rate, body axes"),
    output(Phi, 206, "phi", "rad", "roll angle (Euler)"),
    output(Theta, 207, "theta", "rad", "pitch angle (Euler)"),
    output(Psi, 208, "psi", "rad", "heading (Euler yaw angle)"),
    output(North, 209, "north", "m", "position north of the start point"),
    output(East, 210, "east", "m", "position east of the start point"),
    output(Altitude, 211, "altitude", "m", "altitude"),
    output(VerticalSpeed, 212, "vertical_speed", "m/s", "vertical speed, up positive"),
    output(Airspeed, 213, "airspeed", "m/s", "true airspeed"),
    output(Beta0, 214, "beta0", "rad", "main-rotor coning (flap multiblade coordinate)"),
    output(Beta1c, 215, "beta1c", "rad", "main-rotor longitudinal flap (cosine multiblade coordinate)"),
    output(Beta1s, 216, "beta1s", "rad", "main-rotor lateral flap (sine multiblade coordinate)"),
    output(Lambda0, 217, "lambda0", "1", "uniform inflow ratio of the main rotor"),
    output(Lambda1c, 218, "lambda1c", "1", "cosine inflow ratio of the main rotor"),
    output(Lambda1s, 219, "lambda1s", "1", "sine inflow ratio of the main rotor"),
    output(Thrust, 220, "thrust", "N", "main-rotor thrust"),
    output(MainRotorPower, 221, "main_rotor_power", "W", "main-rotor shaft power"),
    output(RotorX, 222, "rotor_X", "N", "main-rotor hub force on the airframe (aerodynamic, and the blades' inertia and weight), body x axis"),
    output(RotorY, 223, "rotor_Y", "N", "main-rotor hub force on the airframe (aerodynamic, and the blades' inertia and weight), body y axis"),
    output(RotorZ, 224, "rotor_Z", "N", "main-rotor hub force on the airframe (aerodynamic, and the blades' inertia and weight), body z axis"),
    output(RotorL, 225, "rotor_L", "N.m", "main-rotor hub moment on the airframe about the hub, body x axis (roll)"),
    output(RotorM, 226, "rotor_M", "N.m", "main-rotor hub moment on the airframe about the hub, body y axis (pitch)"),
    output(RotorN, 227, "rotor_N", "N.m", "main-rotor hub moment on the airframe about the hub, body z axis (yaw)"),
    output(Theta0Main, 228, "theta0_main", "rad", "main-rotor collective pitch (at the root of the twist table)"),
    output(A1c, 229, "A1c", "rad", "main-rotor lateral cyclic pitch, the cos(psi + phase) coefficient (positive tilts the disc left)"),
    output(B1c, 230, "B1c", "rad", "main-rotor longitudinal cyclic pitch, the sin(psi + phase) coefficient (negative tilts the disc forward)"),
    output(Theta0Tail, 231, "theta0_tail", "rad", "tail-rotor blade pitch at the root of its linear twist (GenHel's collective plus its 5 deg bias)"),
    output(CollectivePct, 232, "collective_pct", "%", "collective stick position, percent of full travel (0 % = full down)"),
    output(LateralPct, 233, "lateral_pct", "%", "lateral stick position, percent of full travel (100 % = full right)"),
    output(LongitudinalPct, 234, "longitudinal_pct", "%", "longitudinal stick position, percent of full travel (100 % = full forward)"),
    output(PedalPct, 235, "pedal_pct", "%", "pedal position, percent of full travel (100 % = full right pedal)"),
];

/// The row with value reference `vr`, if any.
pub fn by_vr(vr: u32) -> Option<&'static Variable> {
    VARIABLES.iter().find(|v| v.vr == vr)
}

/// The row named `name`, if any.
pub fn by_name(name: &str) -> Option<&'static Variable> {
    VARIABLES.iter().find(|v| v.name == name)
}

/// The row of `id` (every [`Id`] has exactly one row; checked by build.rs and the tests).
pub fn by_id(id: Id) -> &'static Variable {
    match VARIABLES.iter().find(|v| v.id == id) {
        Some(v) => v,
        None => panic!("variable id without a row in VARIABLES"),
    }
}

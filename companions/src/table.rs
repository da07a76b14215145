//! THE variable tables of the two companion models (pure data, no dependencies besides the row
//! type `src/vocabulary/scalar_variable.rs`): compiled into the library (`crate::table`) and
//! into `build.rs` (`#[path = "src/table.rs"]`), which writes each model's
//! `modelDescription.xml` from it with the project's writer (`modelDescription/common.rs`).
//!
//! Every variable is a Real. The value reference of a variable is its index in the model's
//! table, and also its id (`Variable<u32>`). Parameters are `fixed` with `initial="exact"`,
//! inputs `continuous` with start value 0, outputs `continuous` and `calculated` (they depend on
//! the inputs directly).

#![allow(dead_code)]

use super::scalar_variable::{parameter, signal, Causality, Start, Type, Variable};

/// One companion FMU: its modelIdentifier (also the model name), description and variables.
#[derive(Debug, Clone, Copy)]
pub struct Companion {
    pub id: &'static str,
    pub description: &'static str,
    pub variables: &'static [Variable<u32>],
}

/// A Real parameter with value reference (and id) `vr`.
const fn par(
    vr: u32,
    name: &'static str,
    unit: &'static str,
    start: f64,
    range: (Option<f64>, Option<f64>),
    description: &'static str,
) -> Variable<u32> {
    parameter(vr, vr, name, Type::Real, unit, Start::Real(start), range.0, range.1, description)
}

const fn inp(vr: u32, name: &'static str, unit: &'static str, description: &'static str) -> Variable<u32> {
    signal(Causality::Input, vr, vr, name, unit, description)
}

const fn out(vr: u32, name: &'static str, unit: &'static str, description: &'static str) -> Variable<u32> {
    signal(Causality::Output, vr, vr, name, unit, description)
}

const ANY: (Option<f64>, Option<f64>) = (None, None);

/// MIL-F-8785C wind shear at the altitude input, blowing from `heading` once t ≥ `start_time`:
/// exactly HeliElastic's built-in shear (`helielastic::physics::atmosphere::WindShear::wind_ned`).
pub const WIND_SHEAR: Companion = Companion {
    id: "WindShear",
    description:
        "MIL-F-8785C wind shear (NED wind at a given altitude), the built-in shear of HeliElastic as a separate FMU",
    variables: &[
        par(0, "W20", "m/s", 1.0, (Some(-30.0), Some(30.0)), "wind speed 20 ft (6.096 m) above ground (0: no wind)"),
        par(
            1,
            "z0",
            "m",
            0.61,
            (Some(0.001), Some(5.0)),
            "surface roughness length (MIL-F-8785C: 0.61 m other flight phases, 0.046 m approach)",
        ),
        par(2, "start_time", "s", 0.5, (Some(0.0), None), "time from which the wind blows (before: zero wind)"),
        par(3, "heading", "rad", 0.0, ANY, "direction the wind blows from (HeliElastic: initial_heading)"),
        inp(4, "altitude", "m", "height above ground (HeliElastic: altitude)"),
        out(5, "wind_north", "m/s", "wind towards north (NED)"),
        out(6, "wind_east", "m/s", "wind towards east (NED)"),
        out(7, "wind_down", "m/s", "wind downwards (NED), always 0"),
    ],
};

/// Rate damping: stick and pedal opposing the body rates (HeliElastic's conventions: lateral
/// 100 % = full right, longitudinal 100 % = full forward, pedal 100 % = full right).
pub const RATE_DAMPER: Companion = Companion {
    id: "RateDamper",
    description: "Rate-damping controller: lateral_delta = -k_p p, longitudinal_delta = +k_q q, pedal_delta = -k_r r",
    variables: &[
        par(
            0,
            "k_p",
            "%/(rad/s)",
            15.0,
            (Some(0.0), Some(1000.0)),
            "roll-rate gain: right roll rate -> left stick (with elastic blades k_p >= 30 destabilizes a roll mode)",
        ),
        par(1, "k_q", "%/(rad/s)", 100.0, (Some(0.0), Some(1000.0)), "pitch-rate gain: nose-up rate -> forward stick"),
        par(2, "k_r", "%/(rad/s)", 100.0, (Some(0.0), Some(1000.0)), "yaw-rate gain: nose-right rate -> left pedal"),
        inp(3, "p", "rad/s", "roll rate, body axes (HeliElastic: p)"),
        inp(4, "q", "rad/s", "pitch rate, body axes (HeliElastic: q)"),
        inp(5, "r", "rad/s", "yaw rate, body axes (HeliElastic: r)"),
        out(6, "lateral_delta", "%", "lateral stick, percent of travel, right positive (HeliElastic: lateral_delta)"),
        out(
            7,
            "longitudinal_delta",
            "%",
            "longitudinal stick, percent of travel, forward positive (HeliElastic: longitudinal_delta)",
        ),
        out(8, "pedal_delta", "%", "pedal, percent of travel, right positive (HeliElastic: pedal_delta)"),
    ],
};

/// The companions of the binary, in the order of their GUIDs (`crate::GUIDS`).
pub const COMPANIONS: [&Companion; 2] = [&WIND_SHEAR, &RATE_DAMPER];

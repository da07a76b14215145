//! # HeliElastic
//!
//! A real-time flight-dynamics model of a single-main-rotor helicopter whose main-rotor blades
//! flap in their elastic modes (Liu, Dai, Hong, Wang, Chinese Journal of Aeronautics 2017),
//! with the UH-60A as the bundled aircraft. The equations, frames and signs are in
//! `docs/model.md`; every physics function cites its section there.
//!
//! ## Layers, from the bottom up
//! No module imports from a layer above its own.
//! * [`vocabulary`]: errors, parameters, inputs, outputs, the FMU's variable table, and the
//!   units of the edges (knots; SI everywhere else).
//! * [`integrate`]: the numerics (embedded Runge-Kutta pairs, Newmark-β), knowing nothing of
//!   helicopters.
//! * [`physics`]: the aircraft data and the helicopter `Ẋ = f(X, U, t)`.
//! * [`trim`]: the trim of the physics.
//! * [`linearize`]: the state-space model, the modes and the derivatives about a trim.
//! * [`simulation`]: the time stepping of one helicopter (the entry point of the CLI and of the
//!   FMU).
//! * [`fmi`]: the FMI 2.0 Co-Simulation kit, generic over the model (this crate's FMU and the
//!   companion FMUs of `companions/`); its C boundary (`fmi::boundary`, `fmi::ffi`) is the only
//!   place of the crate with `unsafe` code.
//! * [`fmu`]: the HeliElastic FMU, the kit's model for the simulation.

// `unsafe` code only in the FMI kit's C boundary (`fmi::boundary`, `fmi::ffi`, and the symbols
// its macro emits in `fmu::exports`), which allow it explicitly
#![deny(unsafe_code)]

pub mod integrate;
pub mod linearize;
pub mod physics;
pub mod simulation;
pub mod trim;

pub mod vocabulary;

pub mod fmi;
pub mod fmu;

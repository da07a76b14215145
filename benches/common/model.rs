//! Library-level fixtures of the benchmarks: a trimmed UH-60A at 100 kt and the main rotor's
//! inputs at that state (`Helicopter::rotor_inputs`, what `Helicopter::eval` calls
//! `Rotor::loads` with), so that the rotor summation can be timed alone.

#![allow(dead_code)]

use helielastic::integrate::Newmark;
use helielastic::physics::aircraft::Aircraft;
use helielastic::physics::controls::Sticks;
use helielastic::physics::helicopter::{ix, Helicopter, StateVec, N_BLADE};
use helielastic::physics::rotor::{PitchInput, RotorKinematics, RotorLoads};
use helielastic::simulation::Simulation;
use helielastic::vocabulary::{IntegratorKind, Parameters};
use nalgebra::Vector3;

/// The default parameters (100 kt, 1600 m, elastic, Nr = 10, Nw = 20) with Nr, Nw, integrator.
pub fn params(nr: i32, nw: i32, integrator: IntegratorKind) -> Parameters {
    Parameters { nr, nw, integrator, elastic_blade: true, ..Parameters::default() }
}

/// A trimmed simulation (trim_on_init) at t = 0.
pub fn trimmed(nr: i32, nw: i32, integrator: IntegratorKind) -> Simulation {
    Simulation::new(params(nr, nw, integrator), &Aircraft::uh60a(), 0.0).expect("trimmed simulation")
}

/// Everything `Rotor::loads` of the main rotor takes at the simulation's current state.
pub struct MainRotorCall {
    pub kin: RotorKinematics,
    pub pitch: PitchInput,
    pub q: [f64; 3],
    pub qd: [f64; 3],
    pub lam: [f64; 3],
}

impl MainRotorCall {
    pub fn at(heli: &Helicopter, x: &StateVec, sticks: &Sticks) -> MainRotorCall {
        let r = heli.rotor_inputs(x, sticks, &Vector3::zeros(), heli.shear_on(0.0));
        let s3 = |i: usize| [x[i], x[i + 1], x[i + 2]];
        MainRotorCall { kin: r.main, pitch: r.main_pitch, q: s3(ix::FLAP), qd: s3(ix::FLAP_D), lam: s3(ix::LAM) }
    }

    #[inline]
    pub fn call(&self, heli: &Helicopter) -> RotorLoads {
        heli.main.loads(&self.kin, &self.pitch, &self.q, &self.qd, &self.lam)
    }
}

/// The trimmed state, sticks and the main-rotor call of a simulation.
pub fn trimmed_call(sim: &Simulation) -> (StateVec, Sticks, MainRotorCall) {
    let x = *sim.state();
    let s = sim.trim_sticks();
    let c = MainRotorCall::at(sim.helicopter(), &x, &s);
    (x, s, c)
}

/// The blade modes' Newmark integrator of a staggered simulation (the blade matrices and the
/// trimmed state's load Jacobians in its implicit matrix).
pub fn newmark_fixture(sim: &Simulation) -> Newmark<N_BLADE> {
    sim.blade_integrator().one_mode().expect("the benchmarks run the one-mode model").clone()
}

/// `n` Newmark steps of the fixture at one step size (the effective matrix factored once, then
/// one solve per step) or, with `refactor`, alternating between two (a factorisation and a
/// solve per step). The load and the state are zero and stay zero (the work per step does not
/// depend on the values; a non-zero constant load without the aerodynamic loads its Jacobians
/// stand for would diverge).
pub fn newmark_steps(nm: &mut Newmark<N_BLADE>, n: usize, refactor: bool) -> [f64; N_BLADE] {
    let mut load = |_t: f64, _q: &[f64], _qd: &[f64], f: &mut [f64]| -> Result<(), ()> {
        f.fill(0.0);
        Ok(())
    };
    let (mut q, mut qd, mut a) = ([0.0; N_BLADE], [0.0; N_BLADE], [0.0; N_BLADE]);
    for k in 0..n {
        let h = if refactor && k % 2 == 1 { 0.004 } else { 0.005 };
        nm.step(&mut load, 0.0, h, &mut q, &mut qd, &mut a).expect("Newmark step");
    }
    assert!(q.iter().chain(&qd).all(|v| v.is_finite()), "Newmark fixture diverged");
    q
}

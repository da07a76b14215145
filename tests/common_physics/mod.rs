//! Helpers of tests/physics.rs and tests/dynamics.rs: building the UH-60A model, trimming it,
//! re-solving the rotor's periodic states quasi-steadily at a fixed body state, finite
//! differences, and running a simulation with a schedule of inputs.

#![allow(dead_code)]

use helielastic::physics::aircraft::Aircraft;
use helielastic::physics::controls::Sticks;
use helielastic::physics::helicopter::{ix, Eval, Helicopter, StateVec};
use helielastic::simulation::Simulation;
use helielastic::trim::{self, Trim, TrimCondition, TrimMethod};
use helielastic::vocabulary::{Inputs, Outputs, Parameters};
use nalgebra::{DMatrix, DVector, Vector3};

/// The paper's UH-60A case altitude, m (docs/model.md §9).
pub const ALT: f64 = 1600.2;
/// Standard gravity, m/s² (independent of the crate's constant on purpose).
pub const G: f64 = 9.80665;

pub fn aircraft() -> Aircraft {
    Aircraft::uh60a()
}

/// Default parameters with the blade model chosen: `Some(ω)` elastic at ω rad/s, `None` rigid.
pub fn params(blade: Option<f64>) -> Parameters {
    match blade {
        Some(w) => Parameters { elastic_blade: true, blade_frequency: w, ..Parameters::default() },
        None => Parameters { elastic_blade: false, ..Parameters::default() },
    }
}

pub fn heli(p: &Parameters) -> Helicopter {
    Helicopter::new(p, &aircraft()).expect("model builds")
}

pub fn no_wind() -> Vector3<f64> {
    Vector3::zeros()
}

pub fn eval(h: &Helicopter, x: &StateVec, s: &Sticks) -> Eval {
    h.eval(0.0, x, s, &no_wind())
}

/// Level trim with the default (Newton) method; panics with the failure's message.
pub fn trim_level(h: &Helicopter, v: f64) -> Trim {
    trim::trim(h, &TrimCondition::level(v, ALT), TrimMethod::LevenbergMarquardt)
        .unwrap_or_else(|e| panic!("trim at {v} m/s: {e}"))
}

/// Indices of the "periodic" rotor states (main flap, tail flap, main inflow, tail inflow) and
/// the derivative that must vanish for each, with its scale (flap accelerations / Ω², inflow
/// rates / Ω), as the trim defines its periodic residuals (docs/model.md §10).
const PERIODIC: [usize; 10] = [
    ix::FLAP,
    ix::FLAP + 1,
    ix::FLAP + 2,
    ix::FLAP_T,
    ix::FLAP_T + 1,
    ix::FLAP_T + 2,
    ix::LAM,
    ix::LAM + 1,
    ix::LAM + 2,
    ix::LAM_T,
];
const PERIODIC_RATE: [usize; 10] = [
    ix::FLAP_D,
    ix::FLAP_D + 1,
    ix::FLAP_D + 2,
    ix::FLAP_TD,
    ix::FLAP_TD + 1,
    ix::FLAP_TD + 2,
    ix::LAM,
    ix::LAM + 1,
    ix::LAM + 2,
    ix::LAM_T,
];

fn periodic_residual(h: &Helicopter, x: &StateVec, s: &Sticks) -> [f64; 10] {
    let e = eval(h, x, s);
    let (om, omt) = (h.main.omega, h.tail.omega);
    let scale = [om * om, om * om, om * om, omt * omt, omt * omt, omt * omt, om, om, om, omt];
    let mut r = [0.0; 10];
    for k in 0..10 {
        r[k] = e.dx[PERIODIC_RATE[k]] / scale[k];
    }
    r
}

/// Quasi-steady rotor: with the body state (velocities, rates, attitude) and the sticks held,
/// set the flap rates to zero and solve the 10 periodic states (flap coordinates of both rotors,
/// the main rotor's three inflow states and the tail's one) so that their derivatives vanish,
/// by Newton's method with a forward-difference Jacobian. Returns the largest scaled residual.
/// This is the "flap transients died out, inflow settled" state that TM-85890's 6-DOF
/// (quasi-static) derivatives and the steady control responses refer to.
pub fn solve_periodic(h: &Helicopter, x: &mut StateVec, s: &Sticks) -> f64 {
    for k in 0..3 {
        x[ix::FLAP_D + k] = 0.0;
        x[ix::FLAP_TD + k] = 0.0;
    }
    let mut r = periodic_residual(h, x, s);
    for _ in 0..30 {
        let norm = r.iter().fold(0.0f64, |m, v| m.max(v.abs()));
        if norm < 1e-13 {
            break;
        }
        let mut jac = DMatrix::<f64>::zeros(10, 10);
        for j in 0..10 {
            let mut xp = *x;
            let d = 1e-7 * (1.0 + x[PERIODIC[j]].abs());
            xp[PERIODIC[j]] += d;
            let rp = periodic_residual(h, &xp, s);
            for i in 0..10 {
                jac[(i, j)] = (rp[i] - r[i]) / d;
            }
        }
        let Some(dz) = jac.lu().solve(&(-DVector::from_column_slice(&r))) else { break };
        // damped step: never let a Newton step change the inflow by more than it is
        let mut xn = *x;
        for j in 0..10 {
            xn[PERIODIC[j]] += dz[j];
        }
        let rn = periodic_residual(h, &xn, s);
        let nn = rn.iter().fold(0.0f64, |m, v| m.max(v.abs()));
        if !(nn.is_finite()) || nn > norm {
            for j in 0..10 {
                xn[PERIODIC[j]] = x[PERIODIC[j]] + 0.5 * dz[j];
            }
            *x = xn;
            r = periodic_residual(h, x, s);
        } else {
            *x = xn;
            r = rn;
        }
    }
    r.iter().fold(0.0f64, |m, v| m.max(v.abs()))
}

/// Evaluate after a quasi-steady re-solve (see [`solve_periodic`]); asserts the solve converged.
pub fn eval_steady(h: &Helicopter, x: &mut StateVec, s: &Sticks) -> Eval {
    let res = solve_periodic(h, x, s);
    assert!(res < 1e-10, "periodic states did not converge: {res:e}");
    eval(h, x, s)
}

pub fn rel(a: f64, b: f64) -> f64 {
    (a - b).abs() / b.abs()
}

/// A signal of the outputs by name (for comparisons of runs).
pub fn signal(o: &Outputs, name: &str) -> f64 {
    match name {
        "u" => o.u,
        "v" => o.v,
        "w" => o.w,
        "p" => o.p,
        "q" => o.q,
        "r" => o.r,
        "phi" => o.phi,
        "theta" => o.theta,
        "psi" => o.psi,
        "altitude" => o.altitude,
        "vertical_speed" => o.vertical_speed,
        "airspeed" => o.airspeed,
        "thrust" => o.thrust,
        "beta0" => o.beta0,
        "beta1c" => o.beta1c,
        "beta1s" => o.beta1s,
        "lambda0" => o.lambda0,
        "main_rotor_power" => o.main_rotor_power,
        "north" => o.north,
        "east" => o.east,
        _ => panic!("unknown signal {name}"),
    }
}

/// Run a simulation from its trim at t = 0 with communication step `h` to `t_end`, applying
/// `inputs` from time `t_step` on (a step input), and record the outputs at every
/// communication point (t, outputs), including t = 0. The communication points are
/// `k·h` (computed by multiplication, no accumulated roundoff).
pub fn run(p: Parameters, h: f64, t_end: f64, t_step: f64, inputs: Inputs) -> Vec<(f64, Outputs)> {
    let mut sim = Simulation::new(p, &aircraft(), 0.0).expect("simulation builds");
    let n = (t_end / h).round() as usize;
    let mut out = vec![(0.0, sim.outputs())];
    let mut applied = false;
    for k in 1..=n {
        let t0 = (k - 1) as f64 * h;
        if !applied && t0 >= t_step - 1e-12 {
            sim.set_inputs(inputs).unwrap();
            applied = true;
        }
        let t = k as f64 * h;
        sim.advance(t).unwrap_or_else(|e| panic!("advance to {t}: {e}"));
        out.push((t, sim.outputs()));
    }
    out
}

/// Range (max − min) of a signal over a run.
pub fn range(run: &[(f64, Outputs)], name: &str) -> f64 {
    let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
    for (_, o) in run {
        let v = signal(o, name);
        lo = lo.min(v);
        hi = hi.max(v);
    }
    hi - lo
}

/// Largest difference of a signal between two runs with the same communication points, over
/// times ≤ t_max.
pub fn max_diff(a: &[(f64, Outputs)], b: &[(f64, Outputs)], name: &str, t_max: f64) -> f64 {
    assert_eq!(a.len(), b.len());
    a.iter()
        .zip(b)
        .filter(|(x, _)| x.0 <= t_max + 1e-9)
        .map(|(x, y)| {
            assert!((x.0 - y.0).abs() < 1e-12);
            (signal(&x.1, name) - signal(&y.1, name)).abs()
        })
        .fold(0.0, f64::max)
}

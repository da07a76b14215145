//! Criterion benchmarks of HeliElastic's hot paths (docs/performance.md), all at the default
//! flight condition (100 kt = 51.444 m/s, 1600 m, UH-60A, elastic blade, Nr = 10, Nw = 20):
//!
//! * `rotor_loads`: `Rotor::loads` of the main rotor at the trimmed state (the Nr × Nw
//!   blade-element summation, the multi-blade flap equations, Pitt-Peters rates);
//! * `helicopter_eval`: one right-hand side `Helicopter::eval` (both rotors, airframe, 6-DOF);
//! * `fmi2DoStep_0.01s/integrator_0|1|2`: one communication step of 0.01 s through the C ABI
//!   (fmi2Instantiate → fmi2SetupExperiment → fmi2EnterInitializationMode →
//!   fmi2ExitInitializationMode, then fmi2DoStep timed, a fresh instance every 10 s of flight);
//! * `trim_newton_100kt`: `trim::trim` with the default method (Newton / Levenberg-Marquardt);
//! * `newmark_6dof/solve|factor_and_solve`: one Newmark step of the blade modes (6 DOF, the
//!   trimmed state's load Jacobians in the effective matrix), the matrix factored once, or
//!   factored again at every step (a new step size), as after every change of the Runge-Kutta
//!   step.
//!
//! `scripts/bench` runs them with short warm-up and measurement times.

#[path = "common/fmu.rs"]
mod fmu;
#[path = "common/model.rs"]
mod model;

use criterion::{criterion_group, criterion_main, Criterion};
use helielastic::trim::{self, TrimCondition, TrimMethod};
use helielastic::vocabulary::units::KNOT;
use helielastic::vocabulary::IntegratorKind;
use std::hint::black_box;

fn rotor_and_eval(c: &mut Criterion) {
    let sim = model::trimmed(10, 20, IntegratorKind::NewmarkDormandPrince);
    let (x, sticks, call) = model::trimmed_call(&sim);
    let heli = sim.helicopter();
    c.bench_function("rotor_loads", |b| b.iter(|| black_box(black_box(&call).call(heli))));
    let wind = nalgebra::Vector3::zeros();
    c.bench_function("helicopter_eval", |b| b.iter(|| black_box(heli.eval(0.0, black_box(&x), &sticks, &wind))));
}

fn do_step(c: &mut Criterion) {
    let mut g = c.benchmark_group("fmi2DoStep_0.01s");
    // The trimmed flight is open-loop unstable and departs after about 60 s (docs/performance.md):
    // a fresh instance every 1000 steps (10 s) keeps every timed step in steady flight. Only
    // the fmi2DoStep calls are timed.
    const STEPS_PER_INSTANCE: u64 = 1000;
    for integrator in [0, 1, 2] {
        g.bench_function(format!("integrator_{integrator}"), |b| {
            b.iter_custom(|iters| {
                let mut total = std::time::Duration::ZERO;
                let mut left = iters;
                while left > 0 {
                    let n = left.min(STEPS_PER_INSTANCE);
                    let mut f = fmu::Fmu::standard(10, 20, integrator);
                    let t0 = std::time::Instant::now();
                    for _ in 0..n {
                        f.step(0.01);
                    }
                    total += t0.elapsed();
                    left -= n;
                }
                total
            })
        });
    }
    g.finish();
}

fn trim_newton(c: &mut Criterion) {
    let sim = model::trimmed(10, 20, IntegratorKind::NewmarkDormandPrince);
    let cond = TrimCondition::level(100.0 * KNOT, 1600.2);
    c.bench_function("trim_newton_100kt", |b| {
        b.iter(|| {
            black_box(trim::trim(sim.helicopter(), black_box(&cond), TrimMethod::LevenbergMarquardt).expect("trim"))
        })
    });
}

fn newmark(c: &mut Criterion) {
    let sim = model::trimmed(10, 20, IntegratorKind::NewmarkDormandPrince);
    let mut g = c.benchmark_group("newmark_6dof");
    for (name, refactor) in [("solve", false), ("factor_and_solve", true)] {
        let mut nm = model::newmark_fixture(&sim);
        // two steps per iteration: with `refactor`, each at a step size other than the last
        g.bench_function(name, |b| b.iter(|| black_box(model::newmark_steps(&mut nm, 2, refactor))));
    }
    g.finish();
}

criterion_group!(benches, rotor_and_eval, do_step, trim_newton, newmark);
criterion_main!(benches);

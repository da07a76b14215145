//! Time response checks (docs/model.md §11-12): the two integration schemes agree and converge, the
//! communication step does not change the trajectory, roundoff in the communication points is
//! harmless, the trim holds, and snapshots restore exactly. Run with
//! `cargo test --release --test dynamics -- --nocapture` to see the measured numbers.

mod common_physics;

use common_physics::*;
use helielastic::simulation::{Simulation, Snapshot};
use helielastic::vocabulary::units::KNOT;
use helielastic::vocabulary::{Inputs, IntegratorKind, Parameters};

const SIGNALS: [&str; 7] = ["vertical_speed", "p", "q", "r", "phi", "theta", "psi"];

fn base(integrator: IntegratorKind) -> Parameters {
    // trim at 100 kt (51.444 m/s, the paper's collective-step case), elastic 46.39 rad/s
    Parameters { integrator, initial_airspeed: 100.0 * KNOT, ..Parameters::default() }
}

fn fine(p: Parameters) -> Parameters {
    Parameters { rel_tol: 1e-8, abs_tol: 1e-10, newmark_max_step: 0.00125, ..p }
}

/// Largest difference over the signals, each relative to its range in run `a`.
fn worst(
    a: &[(f64, helielastic::vocabulary::Outputs)],
    b: &[(f64, helielastic::vocabulary::Outputs)],
    t_max: f64,
) -> (f64, &'static str) {
    SIGNALS.iter().map(|&s| (max_diff(a, b, s, t_max) / range(a, s).max(1e-12), s)).fold((0.0, ""), |m, x| {
        if x.0 > m.0 {
            x
        } else {
            m
        }
    })
}

// ------------------------------------------------------------------ 11. schemes agree

#[test]
fn staggered_newmark_and_dormand_prince_agree_and_converge() {
    staggered_agrees_with_dormand_prince_and_converges(IntegratorKind::NewmarkDormandPrince);
}

#[test]
fn staggered_newmark_bogacki_shampine_agrees_with_dormand_prince_and_converges() {
    staggered_agrees_with_dormand_prince_and_converges(IntegratorKind::NewmarkBogackiShampine);
}

fn staggered_agrees_with_dormand_prince_and_converges(staggered: IntegratorKind) {
    // the paper's case: collective +0.5 in ≈ +5 % of travel at 1 s; 10 s
    let step = Inputs { collective_delta: 5.0, ..Inputs::default() };
    let (t_end, h) = (10.0, 0.01);
    let nm = run(base(staggered), h, t_end, 1.0, step);
    let dp = run(base(IntegratorKind::DormandPrince), h, t_end, 1.0, step);
    let nm_f = run(fine(base(staggered)), h, t_end, 1.0, step);
    let dp_f = run(fine(base(IntegratorKind::DormandPrince)), h, t_end, 1.0, step);
    eprintln!("{staggered:?} against one Dormand-Prince:");
    for s in SIGNALS {
        eprintln!(
            "{s}: range {:.4e}; |NM−DP| {:.3e}, fine {:.3e}; |NM−NMfine| {:.3e}; |DP−DPfine| {:.3e}",
            range(&dp_f, s),
            max_diff(&nm, &dp, s, t_end),
            max_diff(&nm_f, &dp_f, s, t_end),
            max_diff(&nm, &nm_f, s, t_end),
            max_diff(&dp, &dp_f, s, t_end)
        );
    }
    let last = &dp_f.last().unwrap().1;
    eprintln!(
        "at 10 s: vertical speed {:.3} m/s, θ {:.3}°, φ {:.3}°, ψ {:.3}°",
        last.vertical_speed,
        last.theta.to_degrees(),
        last.phi.to_degrees(),
        last.psi.to_degrees()
    );
    for t_max in [5.0, 10.0] {
        let (coarse, sc) = worst(&nm, &dp, t_max);
        let (finer, sf) = worst(&nm_f, &dp_f, t_max);
        let (nm_conv, sn) = worst(&nm_f, &nm, t_max);
        let (dp_conv, sd) = worst(&dp_f, &dp, t_max);
        eprintln!("to {t_max} s, worst |Δ|/range: NM vs DP {coarse:.3e} ({sc}), fine {finer:.3e} ({sf}); NM vs NM fine {nm_conv:.3e} ({sn}); DP vs DP fine {dp_conv:.3e} ({sd})");
        // 2 % of each signal's range: the schemes differ by the Newmark truncation error
        // (average acceleration, phase error (ωh)²/12 per flap cycle, ≈ 1 % at h = 5 ms, on the
        // fast flap transient only; the Newmark step is the Runge-Kutta step there, 1-5 ms) and
        // by error control at rel_tol 1e-6; the body response is the integral of many such
        // cycles, which an unstable (diverging) response amplifies
        assert!(coarse < 0.02, "schemes differ by {coarse} of {sc}'s range to {t_max} s");
        // shrinking tolerances (100×) and the Newmark step (4×) brings them together
        assert!(finer < coarse, "no convergence between schemes to {t_max} s: {coarse} → {finer}");
        // and each scheme is close to its own refined solution (docs/model.md §12: 0.1 % for halved
        // steps; here the steps shrink 4× and tolerances 100×, so the coarse error is all there is)
        assert!(nm_conv < 0.02 && dp_conv < 0.02);
    }
}

// ------------------------------------------------------------------ 12. communication step

/// The scale a signal's difference is measured against: its range in `run`, or the largest
/// range of the signals of its kind (the body velocities u, v, w; the body rates p, q, r; the
/// attitudes φ, θ, ψ) if that is larger. The schemes' errors follow the dynamics of the whole coupled system, not how far one
/// state happens to move: with GenHel's collective → pedal crossfeed the yaw rate barely moves
/// in the collective step (range 0.011 rad/s over 3 s, against 0.074 with the crossfeed
/// reversed) while its communication-step difference is the same 1.2-1.5e-6 rad/s; the side
/// velocity v likewise.
fn scale(run: &[(f64, helielastic::vocabulary::Outputs)], s: &str) -> f64 {
    let group: &[&str] = match s {
        "u" | "v" | "w" => &["u", "v", "w"],
        "p" | "q" | "r" => &["p", "q", "r"],
        "phi" | "theta" | "psi" => &["phi", "theta", "psi"],
        _ => &[],
    };
    group.iter().map(|g| range(run, g)).fold(range(run, s), f64::max)
}

#[test]
fn communication_step_does_not_change_the_trajectory() {
    let step = Inputs { collective_delta: 5.0, ..Inputs::default() };
    // The staggered scheme carries a coupling (splitting) error that scales with its
    // Runge-Kutta step and that the error control does not see (the Newmark step is not
    // error-controlled). With the earlier scheme (frozen-state predictor, Dormand-Prince) it
    // changed with the communication step by ≈ 2e-3 of the range at the default rel_tol 1e-6;
    // with the second-order coupling and the Bogacki-Shampine steps it is < 1e-4 (7e-5 at the
    // default Newmark step 5 ms, 4e-5 at 0.9 ms; 1.3e-4 at 10 ms, which is why 5 ms stays the
    // default) and 2e-7 at rel_tol 1e-9. With the rotors' inertial coupling to the body
    // (docs/model.md §7) the body-flap modes are faster and at rel_tol 1e-9 Dormand-Prince takes
    // longer steps (4 ms, against 1.8 ms before): the Newmark step follows it and its truncation
    // error dominates: 5.3e-5 at the default tolerances and Newmark step, 2.7e-6 at 0.9 ms,
    // 4.6e-5 at rel_tol 1e-9 (each signal against the largest range of its kind, see `scale`). Asserted: DP, the staggered scheme at rel_tol 1e-9 and, in the
    // next test, at the default tolerances.
    let cases = [
        ("Dormand-Prince", base(IntegratorKind::DormandPrince), true),
        (
            "staggered, default Newmark 5 ms, rel_tol 1e-9",
            Parameters { rel_tol: 1e-9, abs_tol: 1e-11, ..base(IntegratorKind::NewmarkDormandPrince) },
            true,
        ),
        (
            "staggered, Newmark 0.9 ms",
            Parameters { newmark_max_step: 0.0009, ..base(IntegratorKind::NewmarkDormandPrince) },
            false,
        ),
        ("staggered, default Newmark 5 ms", base(IntegratorKind::NewmarkDormandPrince), false),
    ];
    let mut failures = Vec::new();
    for (integ, p, check) in cases {
        let runs: Vec<_> = [0.001, 0.01, 0.05].iter().map(|&h| run(p.clone(), h, 3.0, 0.0, step)).collect();
        let reference = &runs[1];
        let mut worst_rel = 0.0f64;
        for (k, hcomm) in [(0usize, 0.001), (2, 0.05)] {
            for t in [1.0, 2.0, 3.0] {
                let at = |r: &[(f64, helielastic::vocabulary::Outputs)]| {
                    r.iter().find(|x| (x.0 - t).abs() < 1e-9).unwrap().1
                };
                let (a, b) = (at(&runs[k]), at(reference));
                for s in ["u", "v", "w", "p", "q", "r", "phi", "theta", "psi", "altitude", "vertical_speed"] {
                    let d = (signal(&a, s) - signal(&b, s)).abs() / scale(reference, s).max(1e-12);
                    worst_rel = worst_rel.max(d);
                    if d > 1e-4 && check {
                        eprintln!("{integ} comm {hcomm} at {t} s: {s} differs by {d:.3e} of its range");
                    }
                }
            }
        }
        eprintln!("{integ}: worst difference vs comm step 0.01 at t = 1, 2, 3 s: {worst_rel:.3e} of the signal ranges");
        if !check {
            continue;
        }
        // 1e-4 of the range: the integrators land exactly on each communication point and (the
        // staggered scheme) keep their step proposal across them, so only the error control's
        // different step sequences remain, of the order of rel_tol 1e-6 times the growth
        if !(worst_rel < 1e-4) {
            failures.push(format!("{integ}: {worst_rel:e}"));
        }
    }
    assert!(failures.is_empty(), "{failures:?}");
}

#[test]
fn communication_step_does_not_change_the_staggered_trajectory_at_default_tolerances() {
    // integrator 0: 1e-4 of the range (the iterated scheme converges its blade states within
    // each step to the tolerances, so only the error control's step sequences differ)
    comm_step_invariance(IntegratorKind::NewmarkDormandPrince, 1e-4);
    // integrator 2 linearises the blade loads about each step's start, and its steps follow the
    // communication steps: the trajectory moves, but less than both staggered schemes' own
    // error against the fine reference on this case (p: 3.9e-3 of the range for either, φ:
    // 5.5e-3 for integrator 2; `heli-bench accuracy --integrator 0|2 --collective-delta 5
    // --seconds 3`): bound 5e-3
    comm_step_invariance(IntegratorKind::NewmarkBogackiShampine, 5e-3);
}

fn comm_step_invariance(staggered: IntegratorKind, bound: f64) {
    let step = Inputs { collective_delta: 5.0, ..Inputs::default() };
    let runs: Vec<_> = [0.001, 0.01, 0.05].iter().map(|&h| run(base(staggered), h, 3.0, 0.0, step)).collect();
    for k in [0usize, 2] {
        for t in [1.0, 2.0, 3.0] {
            let at =
                |r: &[(f64, helielastic::vocabulary::Outputs)]| r.iter().find(|x| (x.0 - t).abs() < 1e-9).unwrap().1;
            for s in SIGNALS {
                let d = (signal(&at(&runs[k]), s) - signal(&at(&runs[1]), s)).abs() / scale(&runs[1], s).max(1e-12);
                assert!(d < bound, "{staggered:?}: comm step run {k} at {t} s: {s} differs by {d:e} of its range");
            }
        }
    }
}

// ------------------------------------------------------------------ 13. roundoff in the step

/// 100 communication steps `t_end = t + h` from the trim with collective +5 %; the end outputs.
fn hundred_steps(p: Parameters, h: f64) -> (f64, helielastic::vocabulary::Outputs) {
    let mut sim = Simulation::new(p, &aircraft(), 0.0).unwrap();
    sim.set_inputs(Inputs { collective_delta: 5.0, ..Inputs::default() }).unwrap();
    let mut t = 0.0;
    for _ in 0..100 {
        let t_end = t + h; // as FMI masters do: accumulated roundoff
        sim.advance(t_end).unwrap();
        t = t_end;
    }
    (t, sim.outputs())
}

fn roundoff_cases(cases: Vec<(&str, Parameters)>) {
    let names = ["u", "w", "q", "theta", "vertical_speed", "altitude", "beta1c", "thrust"];
    let mut failures = Vec::new();
    for (label, p) in cases {
        let reference = hundred_steps(p.clone(), 0.01);
        for h in [0.009999999999999953, 0.010000000000000009] {
            let (t, o) = hundred_steps(p.clone(), h);
            let worst_rel = names
                .iter()
                .map(|&s| (signal(&o, s) - signal(&reference.1, s)).abs() / signal(&reference.1, s).abs().max(1e-3))
                .fold(0.0, f64::max);
            eprintln!(
                "{label}: h = {h:e}: end time {t:.17} (vs {:.17}), worst relative output difference {worst_rel:.3e}",
                reference.0
            );
            // the end times differ by < 1e-14 s: with exact landing and no sliver steps the
            // outputs differ by (derivative × 1e-14 s) / value, far below 1e-9 relative
            if !(worst_rel < 1e-9) {
                failures.push(format!("{label}, h = {h:e}: {worst_rel:e}"));
            }
        }
    }
    assert!(failures.is_empty(), "{failures:?}");
}

#[test]
fn roundoff_in_the_communication_step_is_harmless() {
    // the single Dormand-Prince scheme over all states (integrator 1)
    roundoff_cases(vec![("Dormand-Prince", base(IntegratorKind::DormandPrince))]);
}

#[test]
fn roundoff_in_the_communication_step_is_harmless_for_the_staggered_scheme() {
    roundoff_cases(vec![
        ("staggered, default Newmark step 0.005", base(IntegratorKind::NewmarkDormandPrince)),
        (
            "staggered, Newmark step 0.01 (one Newmark step per 0.01 s)",
            Parameters { newmark_max_step: 0.01, ..base(IntegratorKind::NewmarkDormandPrince) },
        ),
        (
            "staggered, Newmark step 0.003 (no sub-step flip)",
            Parameters { newmark_max_step: 0.003, ..base(IntegratorKind::NewmarkDormandPrince) },
        ),
        (
            "staggered, rel_tol 1e-9",
            Parameters { rel_tol: 1e-9, abs_tol: 1e-11, ..base(IntegratorKind::NewmarkDormandPrince) },
        ),
        ("staggered Bogacki-Shampine, default Newmark step 0.005", base(IntegratorKind::NewmarkBogackiShampine)),
        (
            "staggered Bogacki-Shampine, Newmark step 0.01",
            Parameters { newmark_max_step: 0.01, ..base(IntegratorKind::NewmarkBogackiShampine) },
        ),
    ]);
}

// ------------------------------------------------------------------ 14. trim holds

#[test]
fn trim_holds_with_zero_inputs() {
    for integ in
        [IntegratorKind::NewmarkDormandPrince, IntegratorKind::DormandPrince, IntegratorKind::NewmarkBogackiShampine]
    {
        let mut sim = Simulation::new(base(integ), &aircraft(), 0.0).unwrap();
        let tr = sim.trim_result().unwrap().clone();
        let o0 = sim.outputs();
        for k in 1..=200 {
            sim.advance(k as f64 * 0.01).unwrap();
        }
        let o = sim.outputs();
        let t = 2.0;
        eprintln!("{integ:?}: trim residuals {:.2e} m/s², {:.2e} rad/s²; after 2 s: Δu {:.2e}, Δw {:.2e}, vertical speed {:.2e} m/s, Δaltitude {:.2e} m, p {:.2e} q {:.2e} r {:.2e} rad/s, Δφ {:.2e} Δθ {:.2e} Δψ {:.2e} rad, Δβ1c {:.2e}, Δthrust {:.2e} N",
            tr.residual_linear, tr.residual_angular, o.u - o0.u, o.w - o0.w, o.vertical_speed, o.altitude - o0.altitude, o.p, o.q, o.r, o.phi - o0.phi, o.theta - o0.theta, o.psi - o0.psi, o.beta1c - o0.beta1c, o.thrust - o0.thrust);
        // Bounds for a residual acceleration a = 1e-5 g (ten times the trim's 1e-6 g tolerance)
        // and α = 1e-5 rad/s², with a factor 10 for the growth of the unstable modes over 2 s
        // (real parts ≲ 1 /s) and the integration error (rel_tol 1e-6):
        let (a, al, grow) = (1e-5 * G, 1e-5, 10.0);
        assert!(
            (o.u - o0.u).abs() < grow * a * t && (o.w - o0.w).abs() < grow * a * t && (o.v - o0.v).abs() < grow * a * t
        );
        // the trim is level: vertical speed starts at 0 (NED ḣ = −sθ u + … = 0 by construction)
        assert!(o.vertical_speed.abs() < grow * a * t, "vertical speed {}", o.vertical_speed);
        assert!((o.altitude - o0.altitude).abs() < grow * 0.5 * a * t * t);
        for rate in [o.p, o.q, o.r] {
            assert!(rate.abs() < grow * al * t);
        }
        for d in [o.phi - o0.phi, o.theta - o0.theta, o.psi - o0.psi] {
            assert!(d.abs() < grow * 0.5 * al * t * t);
        }
    }
}

// ------------------------------------------------------------------ 15. snapshots

/// A run from the trim with collective +5 %, advanced to 1 s in 0.01 s steps.
fn run_to_one_second(integ: IntegratorKind) -> Simulation {
    let mut sim = Simulation::new(base(integ), &aircraft(), 0.0).unwrap();
    sim.set_inputs(Inputs { collective_delta: 5.0, ..Inputs::default() }).unwrap();
    for k in 1..=100 {
        sim.advance(k as f64 * 0.01).unwrap();
    }
    sim
}

/// Continue from 1 s to 2 s; the outputs and the state at the end.
fn continue_to_two_seconds(
    sim: &mut Simulation,
) -> (helielastic::vocabulary::Outputs, [f64; helielastic::physics::helicopter::N_STATES]) {
    for k in 101..=200 {
        sim.advance(k as f64 * 0.01).unwrap();
    }
    (sim.outputs(), *sim.state())
}

fn same_bits(a: &[f64], b: &[f64]) -> bool {
    a.iter().zip(b).all(|(x, y)| x.to_bits() == y.to_bits())
}

#[test]
fn snapshot_restores_bit_identically() {
    for integ in
        [IntegratorKind::NewmarkDormandPrince, IntegratorKind::DormandPrince, IntegratorKind::NewmarkBogackiShampine]
    {
        let mut sim = run_to_one_second(integ);
        let snap = sim.snapshot();
        let first = continue_to_two_seconds(&mut sim);
        sim.restore(&snap).unwrap();
        assert_eq!(sim.time(), 1.0);
        let second = continue_to_two_seconds(&mut sim);
        let same = same_bits(&first.1, &second.1);
        eprintln!("{integ:?}: state after restore bit-identical: {same}");
        assert!(same, "state differs after restore");
        assert_eq!(first.0, second.0);
    }
}

#[test]
fn snapshot_bytes_round_trip_exactly() {
    for integ in
        [IntegratorKind::NewmarkDormandPrince, IntegratorKind::DormandPrince, IntegratorKind::NewmarkBogackiShampine]
    {
        let mut sim = run_to_one_second(integ);
        let snap = sim.snapshot();
        let first = continue_to_two_seconds(&mut sim);
        let bytes = snap.to_bytes();
        let back = Snapshot::from_bytes(&bytes).unwrap();
        assert_eq!(back, snap);
        assert!(same_bits(&back.state, &snap.state) && same_bits(&back.blade_acceleration, &snap.blade_acceleration));
        assert_eq!(back.to_bytes(), bytes);
        // a fresh simulation built from the bytes (no second trim) continues identically
        let mut other = Simulation::from_snapshot(&back, &aircraft()).unwrap();
        let again = continue_to_two_seconds(&mut other);
        assert!(same_bits(&again.1, &first.1), "fresh simulation from the snapshot differs");
        assert_eq!(again.0, first.0);
    }
}

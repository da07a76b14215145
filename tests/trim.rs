//! The paper's trim (gradient descent, docs/model.md §10) against Levenberg-Marquardt: from the
//! cold start at every speed of the paper's sweep, 0-70 m/s in 5 m/s steps, elastic (46.39 rad/s)
//! and articulated, both converge to the same tolerance (body accelerations below 1e-6 g and
//! 1e-6 rad/s², periodic rates below 1e-9) and to the same trim. Run with `--nocapture` for the
//! iterations, evaluations and times.

use helielastic::physics::aircraft::Aircraft;
use helielastic::physics::helicopter::Helicopter;
use helielastic::trim::{trim, trim_with, TrimCondition, TrimMethod, TrimOptions};
use helielastic::vocabulary::Parameters;

const ALT: f64 = 1600.2;

fn sweep(elastic: bool) {
    let p = Parameters { elastic_blade: elastic, ..Parameters::default() };
    let h = Helicopter::new(&p, &Aircraft::uh60a()).unwrap();
    let label = if elastic { "elastic 46.39 rad/s" } else { "articulated" };
    for k in 0..=14 {
        let v = 5.0 * k as f64;
        let c = TrimCondition::level(v, ALT);
        let lm = trim(&h, &c, TrimMethod::LevenbergMarquardt).unwrap_or_else(|e| panic!("{label} LM at {v}: {e}"));
        let gd = trim(&h, &c, TrimMethod::GradientDescent).unwrap_or_else(|e| panic!("{label} gradient at {v}: {e}"));
        let (a, b) = (lm.sticks.as_array(), gd.sticks.as_array());
        let worst = a.iter().zip(&b).map(|(x, y)| (x - y).abs()).fold(0.0f64, f64::max);
        eprintln!(
            "{label} {v:4.0} m/s: LM {} iterations, {} evaluations; gradient {} iterations, {} evaluations, {:.3} s; \
             largest stick difference {worst:.2e} %, collective {:.4} / {:.4} %",
            lm.iterations, lm.evaluations, gd.iterations, gd.evaluations, gd.seconds, a[0], b[0]
        );
        // both returned Ok: both met the same tolerance (the trim module's one test of it)
        for t in [&lm, &gd] {
            assert!(t.residual_linear < 1e-6 * 9.80665 && t.residual_angular < 1e-6);
        }
        // the same trim: issue 11 asks the collective within 0.05 % of travel; the residual
        // tolerance allows stick differences of order 1e-4 % (the sticks' sensitivity is of order
        // 0.1 g per % of travel), so all four sticks are held to it, and the attitudes to 1e-4 rad
        assert!(worst < 0.05, "{label} at {v} m/s: sticks {a:?} against {b:?}");
        assert!((lm.state[6] - gd.state[6]).abs() < 1e-4 && (lm.state[7] - gd.state[7]).abs() < 1e-4);
    }
}

#[test]
fn gradient_descent_trims_from_the_cold_start_at_every_speed_like_levenberg_marquardt_elastic() {
    sweep(true);
}

#[test]
fn gradient_descent_trims_from_the_cold_start_at_every_speed_like_levenberg_marquardt_articulated() {
    sweep(false);
}

#[test]
fn a_time_limit_stops_the_trim_and_says_so() {
    let h = Helicopter::new(&Parameters::default(), &Aircraft::uh60a()).unwrap();
    let opts = TrimOptions { max_seconds: Some(1e-9), progress: false };
    let e = trim_with(&h, &TrimCondition::level(30.0, ALT), TrimMethod::GradientDescent, &opts).unwrap_err();
    assert!(e.reason.contains("time limit of 0.000000001 s"), "{}", e.reason);
    assert!(e.to_string().contains("time limit"));
}

/// A steep glide is no trim: at 50 m/s on a -30° path the aircraft sinks at 25 m/s, twice the
/// UH-60A's autorotative rate of descent (about 10-13 m/s near 50 m/s, ~2,000-2,500 ft/min), so
/// holding that path needs the rotor to extract more power than windmilling at full-down
/// collective gives: the equations' solution puts the collective below full down. Both methods
/// refuse it (not "converged"), naming the control and the position it would need; the same
/// speed in level flight trims.
#[test]
fn an_equilibrium_outside_the_controls_travel_is_refused_naming_the_control() {
    let h = Helicopter::new(&Parameters::default(), &Aircraft::uh60a()).unwrap();
    let glide = TrimCondition { gamma: (-30.0f64).to_radians(), ..TrimCondition::level(50.0, ALT) };
    for method in [TrimMethod::LevenbergMarquardt, TrimMethod::GradientDescent] {
        let e = trim(&h, &glide, method).unwrap_err();
        eprintln!("{method:?}: {e}");
        assert_eq!(e.outside_travel.len(), 1, "{e}");
        let (control, pct) = e.outside_travel[0];
        assert_eq!(control, "collective");
        assert!(pct < 0.0, "{e}");
        assert!(e.to_string().contains("the collective at -"), "{e}");
        let level = trim(&h, &TrimCondition::level(50.0, ALT), method).unwrap();
        assert!(level.sticks.as_array().iter().all(|x| (0.0..=100.0).contains(x)));
    }
}

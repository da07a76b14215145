//! The control rigging against its sources (docs/model.md §9): GenHel's mixing as the samples of
//! `data/reference/uh60_genhel_control_mixing_samples.csv` give it (J-GenHel control_mixing.jl),
//! the crossfeeds' directions and sizes against Hilbert's NASA TM-85890 Table 2, and the FMU's
//! stick convention (collective 0 % = full down, lateral 100 % = full right, longitudinal 100 % =
//! full forward, pedal 100 % = full right).

use helielastic::physics::aircraft::Aircraft;
use helielastic::physics::controls::{blade_angles, BladeAngles, Sticks};
use helielastic::physics::helicopter::Helicopter;
use helielastic::vocabulary::Parameters;

fn angles(collective: f64, lateral: f64, longitudinal: f64, pedal: f64) -> BladeAngles {
    blade_angles(&Aircraft::uh60a().rigging, &Sticks { collective, lateral, longitudinal, pedal })
}

/// Degrees of a blade angle.
fn deg(x: f64) -> f64 {
    x.to_degrees()
}

#[test]
fn sticks_map_to_the_genhel_samples_in_the_fmu_convention() {
    // the samples (deg): out2 = B1c is -16.935 at their longitudinal 0 % (full forward) and
    // +12.6739 at 100 % (full aft); ours runs the other way (100 % = full forward)
    let fwd = angles(50.0, 50.0, 100.0, 50.0);
    let aft = angles(50.0, 50.0, 0.0, 50.0);
    let mid = angles(50.0, 50.0, 50.0, 50.0);
    // linear fits through the samples: they reproduce them to their printed 4 decimals
    let tol = 1e-3;
    assert!((deg(fwd.b1c) - -16.935).abs() < tol, "full forward B1c {}", deg(fwd.b1c));
    assert!((deg(aft.b1c) - 12.6739).abs() < tol, "full aft B1c {}", deg(aft.b1c));
    // GenHel's bias at centre stick: -2.1306 deg (forward), not its mirror image
    assert!((deg(mid.b1c) - -2.1306).abs() < tol);
    // lateral: out1 = A1c, 9.2253 at 0 % (full left), -6.677 at 100 % (full right): our convention
    assert!((deg(angles(50.0, 0.0, 50.0, 50.0).a1c) - 9.2253).abs() < tol);
    assert!((deg(angles(50.0, 100.0, 50.0, 50.0).a1c) - -6.677).abs() < tol);
    // collective 0 % = full down: 10.1111 deg, 100 %: 25.7471 deg
    assert!((deg(angles(0.0, 50.0, 50.0, 50.0).theta0) - 10.1111).abs() < tol);
    assert!((deg(angles(100.0, 50.0, 50.0, 50.0).theta0) - 25.7471).abs() < tol);
    // pedal 100 % = full right: the least tail-rotor pitch (0.0714 deg), 0 %: 29.8978 deg
    assert!((deg(angles(50.0, 50.0, 50.0, 100.0).theta0_tail) - 0.0714).abs() < tol);
    assert!((deg(angles(50.0, 50.0, 50.0, 0.0).theta0_tail) - 29.8978).abs() < tol);
}

/// A crossfeed in TM-85890's form: the change of the driven control, in inches of its own stick
/// with TM's positive directions (longitudinal aft, lateral right, pedal right), per inch of
/// the driving stick (collective up, pedal right).
fn crossfeed_in_per_in(driven: fn(&BladeAngles) -> f64, driver: usize, driven_stick: usize, sign: f64) -> f64 {
    // stick travels (in): collective, lateral, longitudinal 10, pedal 5.38 (GenHel perc2in)
    let travel = [10.0, 10.0, 10.0, 5.38];
    let at = |stick: usize, pct: f64| {
        let mut s = [50.0; 4];
        s[stick] = pct;
        driven(&angles(s[0], s[1], s[2], s[3]))
    };
    let per_in = |stick: usize| (at(stick, 60.0) - at(stick, 40.0)) / (20.0 * travel[stick] / 100.0);
    // `sign` turns our stick direction into TM's (our longitudinal runs forward, TM's aft)
    per_in(driver) / (sign * per_in(driven_stick))
}

#[test]
fn crossfeeds_act_in_the_directions_of_genhel_and_tm85890() {
    // Hilbert, NASA TM-85890 Table 2 (data/reference/uh60a_model_parameters.csv): SK4 = -0.164
    // (collective -> longitudinal), SKM2 = -0.5746 (pedal -> longitudinal), SK8 = -0.16
    // (collective -> lateral), SK11 = -0.2889 (collective -> pedal), in/in, TM's sticks positive
    // aft, right, right. GenHel's MIXGAIN (the samples) is the same mixing of a later model
    // version: the two agree within 8 % (the figures below), so 10 % is asserted on the size.
    let b1c = |a: &BladeAngles| a.b1c;
    let a1c = |a: &BladeAngles| a.a1c;
    let tr = |a: &BladeAngles| a.theta0_tail;
    let sk4 = crossfeed_in_per_in(b1c, 0, 2, -1.0);
    let skm2 = crossfeed_in_per_in(b1c, 3, 2, -1.0);
    let sk8 = crossfeed_in_per_in(a1c, 0, 1, 1.0);
    let sk11 = crossfeed_in_per_in(tr, 0, 3, 1.0);
    eprintln!("crossfeeds (in/in): SK4 {sk4:.4} (TM -0.1640), SKM2 {skm2:.4} (TM -0.5746), SK8 {sk8:.4} (TM -0.16), SK11 {sk11:.4} (TM -0.2889)");
    for (name, ours, tm) in
        [("SK4", sk4, -0.164), ("SKM2", skm2, -0.5746), ("SK8", sk8, -0.16), ("SK11", sk11, -0.2889)]
    {
        assert!(ours * tm > 0.0, "{name}: {ours} has the opposite direction to TM-85890's {tm}");
        assert!((ours / tm - 1.0).abs() < 0.10, "{name}: {ours} against TM-85890's {tm}");
    }
    // the same directions in words, in our convention:
    let d = |f: fn(&BladeAngles) -> f64, s0: [f64; 4], s1: [f64; 4]| {
        f(&angles(s1[0], s1[1], s1[2], s1[3])) - f(&angles(s0[0], s0[1], s0[2], s0[3]))
    };
    // collective up adds forward cyclic (B1c down: less pitch on the advancing side, the disc tilts forward)
    assert!(d(b1c, [40.0, 50.0, 50.0, 50.0], [60.0, 50.0, 50.0, 50.0]) < 0.0);
    // and as much as forward longitudinal stick would: the same sign as moving the stick forward
    assert!(d(b1c, [50.0, 50.0, 40.0, 50.0], [50.0, 50.0, 60.0, 50.0]) < 0.0);
    // right pedal adds forward cyclic (less canted tail-rotor lift, GenHel's compensation)
    assert!(d(b1c, [50.0, 50.0, 50.0, 40.0], [50.0, 50.0, 50.0, 60.0]) < 0.0);
    // collective up adds left cyclic (A1c up, as left stick) against the larger tail-rotor side force
    assert!(d(a1c, [40.0, 50.0, 50.0, 50.0], [60.0, 50.0, 50.0, 50.0]) > 0.0);
    assert!(d(a1c, [50.0, 40.0, 50.0, 50.0], [50.0, 60.0, 50.0, 50.0]) < 0.0);
    // collective up adds tail-rotor pitch (as left pedal) against the larger main-rotor torque
    assert!(d(tr, [40.0, 50.0, 50.0, 50.0], [60.0, 50.0, 50.0, 50.0]) > 0.0);
    assert!(d(tr, [50.0, 50.0, 50.0, 40.0], [50.0, 50.0, 50.0, 60.0]) < 0.0);
}

#[test]
fn tail_rotor_pitch_is_referenced_at_the_root_with_genhels_bias() {
    // J-GenHel GenHel.jl: THETTR = THETTRC + BIASTR (5 deg, H60_constants.jl), the collective of
    // Bailey's tail rotor at the root of its linear twist (-17.2 deg over the radius)
    let a = Aircraft::uh60a();
    let h = Helicopter::new(&Parameters::default(), &a).unwrap();
    let sticks = Sticks { collective: 45.0, lateral: 50.0, longitudinal: 50.0, pedal: 30.0 };
    let x = helielastic::trim::untrimmed_state(&h, &helielastic::trim::TrimCondition::level(0.0, 1000.0));
    let r = h.rotor_inputs(&x, &sticks, &nalgebra::Vector3::zeros(), false);
    let rigging = blade_angles(&a.rigging, &sticks).theta0_tail;
    assert!((deg(r.tail_pitch.theta0 - rigging) - 5.0).abs() < 1e-12);
    assert_eq!(a.tail_rotor.pitch_bias_deg, 5.0);
}

#[test]
fn fin_blockage_follows_genhels_schedule() {
    // J-GenHel GenHel.jl: BLKTR = (1 - BVTTR) (V/VBVTTR)^2 + BVTTR below VBVTTR = 30 kt, else
    // BVTTR1 = 1; BVTTR = 0.9; V from the body u and w
    let h = Helicopter::new(&Parameters::default(), &Aircraft::uh60a()).unwrap();
    let kt = helielastic::vocabulary::units::KNOT;
    let f = |u: f64, v: f64, w: f64| h.fin_blockage.factor(&nalgebra::Vector3::new(u, v, w));
    assert!((f(0.0, 0.0, 0.0) - 0.9).abs() < 1e-12);
    assert!((f(15.0 * kt, 0.0, 0.0) - 0.925).abs() < 1e-12);
    assert!((f(0.0, 0.0, 15.0 * kt) - 0.925).abs() < 1e-12, "w counts as u does");
    assert!((f(0.0, 20.0, 0.0) - 0.9).abs() < 1e-12, "sideways flight does not unblock the fin");
    assert!((f(30.0 * kt, 0.0, 0.0) - 1.0).abs() < 1e-12);
    assert!((f(100.0 * kt, 0.0, 0.0) - 1.0).abs() < 1e-12);
}

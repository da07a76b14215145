//! The elastic blade's roots and flap modes in the flight model (issue 12, docs/model.md §3):
//! the state layout and its serialization over every mode count and root, the hinged blade's
//! first mode against the articulated rigid blade, and the trim's convergence in the number of
//! modes.

use helielastic::physics::aircraft::Aircraft;
use helielastic::physics::helicopter::Helicopter;
use helielastic::simulation::{Simulation, Snapshot};
use helielastic::trim::{trim, TrimCondition, TrimMethod};
use helielastic::vocabulary::{Inputs, IntegratorKind, ModelError, Parameters};

/// The elastic blade with `root` (0 clamped at the paper's 46.39 rad/s, 1 hinged with its own
/// stiffness) and `modes` flap modes.
fn blade(root: i32, modes: i32) -> Parameters {
    let p = Parameters { blade_root: root, blade_modes: modes, nr: 6, nw: 12, ..Parameters::default() };
    if root == 1 {
        Parameters { blade_frequency: 0.0, ..p }
    } else {
        p
    }
}

#[test]
fn the_state_has_three_coordinates_and_three_rates_per_mode_and_serializes_exactly() {
    let a = Aircraft::uh60a();
    for integrator in
        [IntegratorKind::NewmarkDormandPrince, IntegratorKind::DormandPrince, IntegratorKind::NewmarkBogackiShampine]
    {
        for root in [0, 1] {
            for modes in 1..=4 {
                let p = Parameters { integrator, ..blade(root, modes) };
                let mut sim = Simulation::new(p.clone(), &a, 0.0).unwrap();
                let lay = sim.helicopter().layout;
                assert_eq!(lay.modes, modes as usize);
                assert_eq!(lay.n_states(), 28 + 6 * (modes as usize - 1));
                sim.set_inputs(Inputs { collective_delta: 1.0, ..Inputs::default() }).unwrap();
                sim.advance(0.1).unwrap();
                let snap = sim.snapshot();
                assert_eq!(snap.state.len(), lay.n_states());
                assert_eq!(snap.blade_acceleration.len(), lay.n_blade());
                let bytes = snap.to_bytes();
                let mut other = Simulation::from_snapshot(&Snapshot::from_bytes(&bytes).unwrap(), &a).unwrap();
                sim.advance(0.2).unwrap();
                other.advance(0.2).unwrap();
                // the continued runs are the same run, bit for bit
                assert_eq!(sim.state(), other.state(), "{integrator:?}, root {root}, {modes} modes");
                assert_eq!(format!("{:?}", sim.outputs()), format!("{:?}", other.outputs()));
                // the further modes move: they are in the dynamics
                if modes > 1 {
                    let x = sim.state();
                    assert!(x[lay.extra()..lay.extra_rates()].iter().any(|v| *v != 0.0));
                }
            }
        }
    }
}

#[test]
fn a_state_of_another_mode_count_is_refused_naming_its_length() {
    let a = Aircraft::uh60a();
    let two = Simulation::new(blade(1, 2), &a, 0.0).unwrap().snapshot();
    let mut three = Simulation::new(blade(1, 3), &a, 0.0).unwrap();
    // other parameters: refused as such
    assert!(matches!(three.restore(&two), Err(ModelError::State(_))));
    // the same parameters with a state of the wrong length (a corrupted state)
    let mut s = three.snapshot();
    s.state.truncate(s.state.len() - 6);
    let e = three.restore(&s).unwrap_err().to_string();
    assert!(e.contains("state vector length 34 (this model has 40)"), "{e}");
}

#[test]
fn blade_modes_and_blade_root_out_of_range_are_refused_naming_them() {
    let a = Aircraft::uh60a();
    let err = |p: Parameters| Helicopter::new(&p, &a).unwrap_err().to_string();
    let d = Parameters::default;
    assert_eq!(
        err(Parameters { blade_modes: 5, ..d() }),
        "parameter `blade_modes` = 5 is out of range: allowed [1, 4]"
    );
    assert_eq!(
        err(Parameters { blade_modes: 0, ..d() }),
        "parameter `blade_modes` = 0 is out of range: allowed [1, 4]"
    );
    assert_eq!(err(Parameters { blade_root: 2, ..d() }), "parameter `blade_root` = 2 is out of range: allowed [0, 1]");
    let e = err(Parameters { elastic_blade: false, blade_modes: 2, ..d() });
    assert!(e.contains("`blade_modes` = 2 needs `elastic_blade` = true"), "{e}");
    // the paper's 46.39 rad/s is below what the hinged blade's first elastic mode can reach
    let e = err(Parameters { blade_root: 1, ..d() });
    assert!(
        e.starts_with(
            "parameters `blade_frequency` = 46.39 rad/s and `rotor_speed` = 27 rad/s: flap mode 2 of the hinged \
             blade (`blade_root` = 1), the mode blade_frequency sets, reaches by scaling EI only at least 7"
        ),
        "{e}"
    );
}

/// The hinged blade's first mode is the rigid flap of the distribution: its `∫mφ²` and `∫mφ`
/// are within 0.9 % and 0.5 % of GenHel's Iβ and Sβ (docs/model.md §3), and its frequency
/// within 0.1 % of the rigid blade's. Hover and 60 m/s trims with one hinged mode and with the
/// articulated rigid blade agree to those differences: the sticks within 0.05 % of travel and
/// the power within 0.5 % (the blade inertia's share of the flap response, times a margin of
/// two for the elastic shape's curvature).
#[test]
fn one_hinged_mode_flies_as_the_articulated_rigid_blade() {
    let a = Aircraft::uh60a();
    for v in [0.0, 60.0] {
        let c = TrimCondition::level(v, 1600.2);
        let run = |p: Parameters| {
            let h = Helicopter::new(&Parameters { nr: 10, nw: 20, ..p }, &a).unwrap();
            let t = trim(&h, &c, TrimMethod::LevenbergMarquardt).unwrap();
            let e = h.eval(0.0, &t.state, &t.sticks, &nalgebra::Vector3::zeros());
            (t.sticks.as_array(), e.main.torque * h.main.omega)
        };
        let (s_h, p_h) = run(blade(1, 1));
        let (s_r, p_r) = run(Parameters { elastic_blade: false, ..Parameters::default() });
        for k in 0..4 {
            assert!((s_h[k] - s_r[k]).abs() < 0.5, "{v} m/s, stick {k}: hinged {} rigid {}", s_h[k], s_r[k]);
        }
        assert!((p_h / p_r - 1.0).abs() < 5e-3, "{v} m/s: power hinged {p_h} rigid {p_r}");
    }
}

/// Modal convergence: at 60 m/s the trimmed sticks of the hinged blade change less from 2 to 3
/// modes than from 1 to 2, and less again from 3 to 4 (the higher modes are stiffer, 5.3 and
/// 8.6/rev, and less excited by the 1/rev and 2/rev airloads).
#[test]
fn the_trim_converges_in_the_number_of_hinged_modes() {
    let a = Aircraft::uh60a();
    let c = TrimCondition::level(60.0, 1600.2);
    let sticks: Vec<[f64; 4]> = (1..=4)
        .map(|n| {
            let h = Helicopter::new(&Parameters { nr: 10, nw: 20, ..blade(1, n) }, &a).unwrap();
            trim(&h, &c, TrimMethod::LevenbergMarquardt).unwrap().sticks.as_array()
        })
        .collect();
    let change = |i: usize| (0..4).map(|k| (sticks[i + 1][k] - sticks[i][k]).abs()).fold(0.0, f64::max);
    let (d12, d23, d34) = (change(0), change(1), change(2));
    eprintln!("largest stick change, %: 1->2 modes {d12:.4}, 2->3 {d23:.4}, 3->4 {d34:.4}");
    assert!(d23 < d12 && d34 < d23, "{d12} {d23} {d34}");
}

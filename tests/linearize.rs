//! The linear model about a trim (docs/model.md §10, `helielastic::linearize`) and
//! `heli linearize`'s files: central differences converge with the step, the quasi-static heave
//! damping is momentum theory's, a conventional helicopter's Dutch roll appears in forward
//! flight, and the command writes the files and columns it promises.

use helielastic::linearize::{
    derivative_names, linearize, modes, quasi_static_derivatives, step_study, STATE_NAMES, STEP_FACTOR,
};
use helielastic::physics::aircraft::Aircraft;
use helielastic::physics::atmosphere::{isa, G0};
use helielastic::physics::helicopter::Helicopter;
use helielastic::trim::{trim, Trim, TrimCondition, TrimMethod};
use helielastic::vocabulary::units::KNOT;
use helielastic::vocabulary::Parameters;
use std::f64::consts::PI;

const ALT: f64 = 1600.2;
/// 100 kt, the paper's collective-step speed.
const KT100: f64 = 100.0 * KNOT;

fn trimmed(elastic: bool, v: f64) -> (Helicopter, Trim) {
    let h =
        Helicopter::new(&Parameters { elastic_blade: elastic, ..Parameters::default() }, &Aircraft::uh60a()).unwrap();
    let t = trim(&h, &TrimCondition::level(v, ALT), TrimMethod::LevenbergMarquardt).unwrap();
    (h, t)
}

fn derivative(h: &Helicopter, lin: &helielastic::linearize::Linearization, t: &Trim, name: &str) -> f64 {
    let d = quasi_static_derivatives(h, lin, t).unwrap();
    d.values[derivative_names().iter().position(|n| n == name).unwrap()]
}

#[test]
fn central_differences_converge_with_the_step() {
    for (elastic, v) in [(true, 0.0), (true, KT100), (false, KT100)] {
        let (h, t) = trimmed(elastic, v);
        let rows = step_study(&h, &t);
        for r in &rows {
            eprintln!(
                "elastic {elastic}, {v} m/s: step {} against {}: A columns {:.2e}, derivatives {:.2e}, eigenvalues {:.2e} 1/s",
                r.factor, r.against, r.a_column_change, r.derivative_change, r.eigenvalue_change
            );
        }
        // central differences are second order: from 0.1 to 0.01 of a unit the change would shrink
        // 100× on a smooth model; the blade-element loads are piecewise smooth (bilinear airfoil
        // tables, 2° nodes), so it only shrinks, and below 1 % at the step used (0.01)
        let (coarse, fine) = (&rows[0], &rows[1]);
        assert_eq!(fine.factor, STEP_FACTOR);
        assert!(fine.a_column_change < coarse.a_column_change, "{v} m/s: A does not converge");
        assert!(fine.derivative_change < 0.01, "{v} m/s: derivatives move {} with the step", fine.derivative_change);
        assert!(fine.a_column_change < 0.01);
    }
}

#[test]
fn hover_heave_damping_is_momentum_theorys() {
    // Padfield, Helicopter Flight Dynamics (2nd ed.) §4.3: the quasi-steady hover heave damping
    // of a rotor with uniform inflow, Z_w = −(2 a σ A ρ ΩR λ0)/(16 λ0 + a σ)/m, λ0 = √(CT/2):
    // the thrust change with w and the inflow's reaction to it. Our rotor has tables instead of
    // one lift slope (a at the 0.75 R Mach number, the SC1095 table's slope over ±4° there),
    // tip loss (B = 0.97: the thrust's B⁴ is 12 % less lift area than the formula's 1), twist,
    // the wake on the airframe: within 25 % is what the formula can promise.
    let (h, t) = trimmed(true, 0.0);
    let lin = linearize(&h, &t, STEP_FACTOR);
    let zw = derivative(&h, &lin, &t, "Zw");
    let rho = isa(ALT).density;
    let (r, omr) = (h.main.radius, h.main.tip_speed());
    let area = PI * r * r;
    let sigma = h.main.blades as f64 * h.main.chord / (PI * r);
    let mach = 0.75 * omr / isa(ALT).speed_of_sound;
    let a = (h.main.airfoil.coefficients(4f64.to_radians(), mach).0
        - h.main.airfoil.coefficients(-4f64.to_radians(), mach).0)
        / 8f64.to_radians();
    let ct = h.mass * G0 / (rho * area * omr * omr);
    let lam = (ct / 2.0).sqrt();
    let zw_mt = -(2.0 * a * sigma * area * rho * omr * lam) / (16.0 * lam + a * sigma) / h.mass;
    eprintln!("hover Zw: {zw:.4} /s; momentum theory {zw_mt:.4} /s (a = {a:.3}/rad at M = {mach:.3}, σ = {sigma:.4}, λ0 = {lam:.4}); TM-85890 -0.2748 /s");
    assert!(zw < 0.0);
    assert!((zw / zw_mt - 1.0).abs() < 0.25, "Zw {zw} against {zw_mt}");
}

#[test]
fn forward_flight_has_a_dutch_roll() {
    // The lateral-directional oscillation of a conventional helicopter in cruise: sideslip and yaw
    // (and roll) oscillating at 1-3 rad/s (Padfield, Helicopter Flight Dynamics §4.4: about
    // 1.5-2.5 rad/s for the Lynx, Puma and Bo105 at 100 kt); a band of 0.5-3 rad/s separates it
    // from the spiral and heave roots (real) and the body-flap modes (above 6 rad/s here)
    for elastic in [true, false] {
        let (h, t) = trimmed(elastic, KT100);
        let m = modes(&linearize(&h, &t, STEP_FACTOR).a);
        let dutch: Vec<_> = m
            .iter()
            .filter(|x| x.eigenvalue.im > 0.5 && x.eigenvalue.im < 3.0)
            .filter(|x| x.name.split('+').any(|s| s == "v" || s == "r"))
            .collect();
        for x in &m {
            if x.frequency() < 3.0 {
                eprintln!("elastic {elastic}, 100 kt: {:>20} {:+.4} {:+.4}i", x.name, x.eigenvalue.re, x.eigenvalue.im);
            }
        }
        assert_eq!(dutch.len(), 1, "one lateral-directional oscillation, found {}", dutch.len());
        // participation factors of a mode sum to one
        let total: f64 = dutch[0].participation.iter().sum();
        assert!((total - 1.0).abs() < 1e-12);
    }
}

#[test]
fn heli_linearize_writes_the_promised_files() {
    let dir = std::env::temp_dir().join(format!("heli-linearize-{}", std::process::id()));
    let out = std::process::Command::new(env!("CARGO_BIN_EXE_heli"))
        .args(["linearize", "--speed", "0:20:20", "--knots", "--rigid", "--no-plots", "--out"])
        .arg(&dir)
        .output()
        .unwrap();
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let read = |f: &str| std::fs::read_to_string(dir.join(f)).unwrap_or_else(|e| panic!("{f}: {e}"));
    for speed in ["0", "20"] {
        let a = read(&format!("A_{speed}.csv"));
        let header: Vec<&str> = a.lines().next().unwrap().split(',').collect();
        assert_eq!(header[0], "state");
        assert_eq!(&header[1..], &STATE_NAMES[..]);
        assert_eq!(a.lines().count(), 1 + STATE_NAMES.len());
        let b = read(&format!("B_{speed}.csv"));
        assert_eq!(b.lines().next().unwrap(), "state,collective,lateral,longitudinal,pedal");
        assert!(b.lines().nth(1).unwrap().starts_with("u,"));
    }
    let m = read("modes.csv");
    assert_eq!(m.lines().next().unwrap(), "speed_m_s,mode,real,imag,frequency,damping_ratio,time_to_double_or_half");
    let d = read("derivatives.csv");
    let dh: Vec<&str> = d.lines().next().unwrap().split(',').collect();
    assert_eq!(dh[0], "speed_m_s");
    for name in ["Xu", "Xw", "Xq", "Zw", "Lp", "Mq", "Nr", "Mu", "Nv", "Xcol", "Mlon", "Llat", "Nped"] {
        assert!(dh.contains(&name), "derivatives.csv has no {name}");
    }
    assert_eq!(d.lines().count(), 3);
    assert!(read("step_study.csv").starts_with("speed_m_s,step_factor,against,"));
    std::fs::remove_dir_all(&dir).ok();
}

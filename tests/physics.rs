//! Checks that prove the physics (docs/model.md §12): each test states a physical or mathematical
//! fact and a tolerance justified in its comment. Measured numbers are printed with eprintln
//! (`cargo test --release --test physics -- --nocapture`).

mod common_physics;

use common_physics::*;
use helielastic::physics::controls::Sticks;
use helielastic::physics::helicopter::Helicopter;
use helielastic::physics::helicopter::{ix, StateVec};
use helielastic::physics::rotor::{PitchInput, Rotor, RotorKinematics};
use helielastic::trim::{trim_from, TrimCondition, TrimMethod};
use helielastic::vocabulary::Parameters;
use nalgebra::{DMatrix, DVector, Vector3};
use std::f64::consts::PI;

const OMEGA: f64 = 27.0; // the default rotor speed (GenHel, TM-85890)

// ------------------------------------------------------------------ 1. rigid flap frequency

#[test]
fn rigid_blade_flap_frequency_is_1_035_per_rev() {
    let h = heli(&params(None));
    let nu = h.main.modes[0].omega / OMEGA;
    // the articulated blade with offset hinge: ν² = 1 + e·Sβ/Iβ (Kβ = 0), from the data file
    let a = aircraft();
    let rb = &a.main_rotor.rigid_blade;
    let nu_formula = (1.0
        + a.main_rotor.hinge_offset_m * rb.s_beta_kg_m / rb.i_beta_kg_m2
        + rb.spring_n_m_per_rad / (rb.i_beta_kg_m2 * OMEGA * OMEGA))
        .sqrt();
    eprintln!("rigid flap frequency: {nu:.6}/rev (formula from data {nu_formula:.6}/rev)");
    // 1.035/rev is the literature value (GenHel, TM-85890) quoted to 3 decimals: ±0.0005 + 0.0005 for
    // the rotor speed (the paper's 26.83 vs GenHel's 27.0 rad/s changes ν by < 1e-4).
    assert!((nu - 1.035).abs() < 1e-3, "ν = {nu}");
    // the model builds exactly the formula (float roundoff only)
    assert!((nu - nu_formula).abs() < 1e-12);
    // and the elastic blade is scaled to the requested frequency (root search, converged to ~1e-9)
    for w in [46.39, 61.78, 137.57] {
        let he = heli(&params(Some(w)));
        assert!(rel(he.main.modes[0].omega, w) < 1e-6, "elastic mode {} for requested {w}", he.main.modes[0].omega);
    }
}

// ------------------------------------------------------------------ 2. vacuum: undamped mode

/// The multi-blade flap system of `rotor` in vacuum (density 0), no gravity, no body motion:
/// the state y = (q0, q1c, q1s, q̇0, q̇1c, q̇1s) and its derivative from `Rotor::loads`' q_acc.
fn vacuum_rate(rotor: &Rotor, y: &[f64; 6]) -> [f64; 6] {
    let kin = RotorKinematics {
        v_hub: Vector3::zeros(),
        omega_body: Vector3::zeros(),
        acc_hub: Vector3::zeros(),
        density: 0.0,
        speed_of_sound: 340.0,
    };
    let l = rotor.loads(&kin, &PitchInput::default(), &y[0..3], &y[3..6], &[0.0; 3]);
    [y[3], y[4], y[5], l.q_acc[0], l.q_acc[1], l.q_acc[2]]
}

/// Blade k's rotating-frame displacement and rate from the multi-blade state at time t.
fn blade(y: &[f64; 6], om: f64, t: f64, k: usize, nb: usize) -> (f64, f64) {
    let psi = om * t + 2.0 * PI * k as f64 / nb as f64;
    let (s, c) = psi.sin_cos();
    let q = y[0] + y[1] * c + y[2] * s;
    let qd = y[3] + (y[4] + om * y[2]) * c + (y[5] - om * y[1]) * s;
    (q, qd)
}

/// Least-squares fit of a signal to cos/sin at the given frequencies; returns the rms residual.
fn fit_residual(t: &[f64], x: &[f64], freqs: &[f64]) -> f64 {
    let n = t.len();
    let m = 2 * freqs.len();
    let a = DMatrix::from_fn(n, m, |i, j| {
        let w = freqs[j / 2] * t[i];
        if j % 2 == 0 {
            w.cos()
        } else {
            w.sin()
        }
    });
    let b = DVector::from_column_slice(x);
    let coef = (a.transpose() * &a).lu().solve(&(a.transpose() * &b)).unwrap();
    ((a * coef - b).norm_squared() / n as f64).sqrt()
}

fn vacuum_case(rotor: &Rotor, label: &str) {
    let om = rotor.omega;
    let w = rotor.modes[0].omega;
    let ms = rotor.modes[0].m_star;
    let nb = rotor.blades;
    assert_eq!(rotor.damping_ratio, 0.0, "UH-60A data: no structural damping");
    let period = 2.0 * PI / om;
    let steps_per_rev = 1000;
    let dt = period / steps_per_rev as f64;
    let n = 10 * steps_per_rev;
    // initial coning and both tilts, some rates
    let mut y = [0.03, 0.01, -0.006, 0.0, 0.05, 0.02];
    let y0 = y;
    let energy = |y: &[f64; 6], t: f64, k: usize| {
        let (q, qd) = blade(y, om, t, k, nb);
        0.5 * ms * (qd * qd + w * w * q * q)
    };
    let e0: Vec<f64> = (0..nb).map(|k| energy(&y, 0.0, k)).collect();
    let (mut ts, mut q1c, mut q1s, mut q0) = (vec![0.0], vec![y[1]], vec![y[2]], vec![y[0]]);
    let mut max_de = 0.0f64;
    let mut max_dq = 0.0f64;
    let mut amp = 0.0f64;
    for i in 0..n {
        // classical RK4: its energy error per step is O((ω_max dt)^6) with ω_max dt = (ω+Ω)dt < 0.02,
        // far below 1e-9 over 10^4 steps, so the 1e-6 bound tests the model, not the integrator
        let k1 = vacuum_rate(rotor, &y);
        let ya: [f64; 6] = std::array::from_fn(|j| y[j] + 0.5 * dt * k1[j]);
        let k2 = vacuum_rate(rotor, &ya);
        let yb: [f64; 6] = std::array::from_fn(|j| y[j] + 0.5 * dt * k2[j]);
        let k3 = vacuum_rate(rotor, &yb);
        let yc: [f64; 6] = std::array::from_fn(|j| y[j] + dt * k3[j]);
        let k4 = vacuum_rate(rotor, &yc);
        for j in 0..6 {
            y[j] += dt / 6.0 * (k1[j] + 2.0 * k2[j] + 2.0 * k3[j] + k4[j]);
        }
        let t = (i + 1) as f64 * dt;
        for k in 0..nb {
            max_de = max_de.max((energy(&y, t, k) / e0[k] - 1.0).abs());
            // rotating frame: each blade is a free oscillator at ω, q(t) = q(0) cos ωt + q̇(0)/ω sin ωt
            let (qk0, qdk0) = blade(&y0, om, 0.0, k, nb);
            let exact = qk0 * (w * t).cos() + qdk0 / w * (w * t).sin();
            let (qk, _) = blade(&y, om, t, k, nb);
            amp = amp.max(qk0.hypot(qdk0 / w));
            max_dq = max_dq.max((qk - exact).abs());
        }
        ts.push(t);
        q0.push(y[0]);
        q1c.push(y[1]);
        q1s.push(y[2]);
    }
    // non-rotating frame: coning at ω, the tilts at ω − Ω and ω + Ω only
    let amp_c = q1c.iter().chain(&q1s).fold(0.0f64, |m, v| m.max(v.abs()));
    let res_c = fit_residual(&ts, &q1c, &[w - om, w + om]) / amp_c;
    let res_s = fit_residual(&ts, &q1s, &[w - om, w + om]) / amp_c;
    let res_0 = fit_residual(&ts, &q0, &[w]) / y0[0].abs();
    // a wrong frequency (ω itself) must not fit the tilts: the fit has discriminating power
    let res_wrong = fit_residual(&ts, &q1c, &[w]) / amp_c;
    eprintln!("vacuum {label}: ω = {w:.4} rad/s ({:.4}/rev), max |ΔE/E| = {max_de:.3e}, max rotating-frame deviation from q0 cos ωt + q̇0/ω sin ωt = {:.3e} (rel. to amplitude), fit residuals q0@ω {res_0:.2e}, q1c@ω±Ω {res_c:.2e}, q1s@ω±Ω {res_s:.2e}, q1c@ω only {res_wrong:.2e}", w / om, max_dq / amp);
    assert!(max_de < 1e-6, "energy not conserved: {max_de:e}");
    assert!(max_dq / amp < 1e-6, "rotating-frame oscillation is not at ω: {max_dq:e}");
    assert!(res_0 < 1e-6 && res_c < 1e-6 && res_s < 1e-6, "non-rotating frequencies are not ω, ω ± Ω");
    assert!(res_wrong > 1e-2);
}

#[test]
fn vacuum_flap_mode_keeps_its_energy_at_omega_and_omega_pm_rotor_speed() {
    vacuum_case(&heli(&params(Some(46.39))).main, "elastic 46.39");
    vacuum_case(&heli(&params(None)).main, "rigid");
}

// ------------------------------------------------------------------ 3. hover: momentum theory

#[test]
fn hover_inflow_is_momentum_theory_and_thrust_balances_weight() {
    let a = aircraft();
    let p = params(Some(46.39));
    let h = heli(&p);
    let t = trim_level(&h, 0.0);
    let e = eval(&h, &t.state, &t.sticks);
    let r = a.main_rotor.radius_m;
    let ct = e.main.thrust / (e.density * PI * r * r * (OMEGA * r).powi(2));
    let lam0 = t.state[ix::LAM];
    let momentum = (ct / 2.0).sqrt();
    let w = p.mass * G;
    // vertical (body z) shares: main rotor, tail rotor (cant), airframe (download), body axes
    // (the tail rotor's hub force has the fin blockage in it)
    let (ft, _) = h.tail.body_loads(&e.tail);
    eprintln!("hover: CT = {ct:.6}, λ0 = {lam0:.6}, √(CT/2) = {momentum:.6}, rel. diff {:.2e}; T/W = {:.4}; body-z force shares of W: main {:.4}, tail {:.4}, airframe {:.4}; θ = {:.3}°, φ = {:.3}°; β0 = {:.3}°, β1c = {:.3}°, β1s = {:.3}°; sticks {:?}",
        rel(lam0, momentum), e.main.thrust / w, -e.main_force_body.z / w, -ft.z / w, -e.airframe.force.z / w,
        t.state[7].to_degrees(), t.state[6].to_degrees(),
        (h.main.dphi_tip * t.state[ix::FLAP]).to_degrees(), (h.main.dphi_tip * t.state[ix::FLAP + 1]).to_degrees(), (h.main.dphi_tip * t.state[ix::FLAP + 2]).to_degrees(), t.sticks);
    // in hover μ = μz = 0 and Pitt-Peters' steady λ0 equation is CT = 2 λ0 V_T = 2 λ0²: the trim
    // leaves |λ̇0|/Ω < 1e-9, i.e. |CT − 2λ0²| < 1e-9·8/(3π), a relative error ~1e-7 in λ0
    assert!(rel(lam0, momentum) < 1e-6);
    // thrust vs weight: the 3° shaft tilt costs 0.14 %, the canted (20°) tail rotor lifts ~2-3 % of W
    // (its thrust ≈ main torque / 9.9 m arm), and the rotor wash on fuselage and stabilator pushes
    // down by a few percent; the net is within ±3 %, a standard figure for single-rotor hover
    assert!((e.main.thrust / w - 1.0).abs() < 0.03, "T/W = {}", e.main.thrust / w);
    // coning positive (lift up, centrifugal stiffening), disc nearly level (< 2°: the stiff
    // elastic hub carries the CG-offset moments with little tilt)
    assert!(t.state[ix::FLAP] > 0.0);
    let tilt = (h.main.dphi_tip * t.state[ix::FLAP + 1]).hypot(h.main.dphi_tip * t.state[ix::FLAP + 2]);
    assert!(tilt < 2f64.to_radians(), "disc tilt {}°", tilt.to_degrees());
}

// ------------------------------------------------------------------ 4. thrust vs collective

#[test]
fn hover_thrust_grows_with_collective_as_blade_element_momentum_theory() {
    let a = aircraft();
    let h = heli(&params(Some(46.39)));
    let t = trim_level(&h, 0.0);
    let r = a.main_rotor.radius_m;
    let rho_a = |d: f64| d * PI * r * r * (OMEGA * r).powi(2);
    // monotone thrust over the collective range (body held at the hover trim state)
    let mut prev = f64::NEG_INFINITY;
    let mut line = String::new();
    for c in [20.0, 30.0, 40.0, 50.0, 60.0, 70.0, 80.0] {
        let mut x = t.state;
        let s = Sticks { collective: c, ..t.sticks };
        let e = eval_steady(&h, &mut x, &s);
        line += &format!(" {c}%: {:.0} N;", e.main.thrust);
        assert!(e.main.thrust > prev, "thrust not monotone at collective {c}%");
        prev = e.main.thrust;
    }
    eprintln!("hover thrust vs collective stick:{line}");
    // local slope at the trim, central difference ±1 % stick
    let f = |dc: f64| {
        let mut x = t.state;
        let s = Sticks { collective: t.sticks.collective + dc, ..t.sticks };
        let e = eval_steady(&h, &mut x, &s);
        (e.main.thrust / rho_a(e.density), e.angles.theta0, x[ix::LAM])
    };
    let (cp, thp, _) = f(1.0);
    let (cm, thm, _) = f(-1.0);
    let (_, _, lam) = f(0.0);
    let slope = (cp - cm) / (thp - thm);
    // BEMT, uniform inflow, linear twist, ideal rotor: CT = (σa/2)(θ.75/3 − λ/2) with λ = √(CT/2):
    // dCT/dθ0 = (σa/6) / (1 + σa/(16λ)). σ = Nb c/(πR); a = 5.73 /rad (SC1095 low-speed slope).
    let mr = &a.main_rotor;
    let sigma = mr.blades as f64 * mr.chord_m / (PI * r);
    let sa = sigma * 5.73;
    let bemt = (sa / 6.0) / (1.0 + sa / (16.0 * lam));
    eprintln!(
        "hover dCT/dθ0: model {slope:.5} /rad, BEMT {bemt:.5} /rad, ratio {:.3} (σ = {sigma:.4}, λ0 = {lam:.5})",
        slope / bemt
    );
    // tolerance 25 %: the root cut-out (0.13R) and tip loss (B = 0.97) cut the thrust integral
    // ∫r² by ~9 %, compressibility raises the lift slope near the tip (M_tip ≈ 0.66 here,
    // Prandtl-Glauert up to 1.3×), the twist and the non-uniform elastic flap do the rest
    assert!((slope / bemt - 1.0).abs() < 0.25, "ratio {}", slope / bemt);
}

// ------------------------------------------------------------------ 5. cyclic tilts the disc

#[test]
fn cyclic_stick_tilts_the_disc_the_right_way() {
    for (label, blade) in [("elastic 46.39", Some(46.39)), ("rigid articulated", None)] {
        let h = heli(&params(blade));
        for v in [20.0, 40.0] {
            let t = trim_level(&h, v);
            let mut x0 = t.state;
            let base = eval_steady(&h, &mut x0, &t.sticks);
            // quasi-steady: body state held, flap and inflow settled (the flap transients decay
            // within about a revolution, Lock number ≈ 7, long before the body responds)
            let mut xl = t.state;
            let lon = eval_steady(&h, &mut xl, &Sticks { longitudinal: t.sticks.longitudinal + 10.0, ..t.sticks });
            let mut xr = t.state;
            let lat = eval_steady(&h, &mut xr, &Sticks { lateral: t.sticks.lateral + 10.0, ..t.sticks });
            let tip = h.main.dphi_tip;
            let deg = |q: f64| (tip * q).to_degrees();
            let d = |x: &StateVec, k: usize| x[ix::FLAP + k] - x0[ix::FLAP + k];
            let dir = |x: &StateVec| d(x, 2).atan2(d(x, 1)).to_degrees();
            // the rotor's pull: its aerodynamic force in body axes (the hub force also carries
            // the blades' d'Alembert load of the body accelerations the stick step starts)
            let pull = |e: &helielastic::physics::helicopter::Eval| h.main.frame.transpose() * e.main.aero_force;
            eprintln!("{label}, {v} m/s: +10% long. stick: Δβ1c {:+.3}°, Δβ1s {:+.3}° (max flap at ψ = {:.0}°), rotor X {:.0} → {:.0} N; +10% lat. stick: Δβ1s {:+.3}°, Δβ1c {:+.3}° (max flap at ψ = {:.0}°), rotor Y {:.0} → {:.0} N",
                deg(d(&xl, 1)), deg(d(&xl, 2)), dir(&xl), pull(&base).x, pull(&lon).x,
                deg(d(&xr, 2)), deg(d(&xr, 1)), dir(&xr), pull(&base).y, pull(&lat).y);
            // forward stick: the disc tilts forward (q1c > 0: blade up over the tail) and the rotor pulls forward
            assert!(d(&xl, 1) > 0.0);
            assert!(pull(&lon).x > pull(&base).x);
            // right stick: the disc tilts right (q1s > 0 is up on the right, ψ = 90°: it decreases) and pulls right
            assert!(d(&xr, 2) < 0.0);
            assert!(pull(&lat).y > pull(&base).y);
            // The flap response lags the pitch input by atan((γ/8)/(ν² − 1)): ≈ 85° for the
            // articulated blade (ν = 1.035, γ ≈ 7), so the commanded axis dominates; the 46.39 rad/s
            // blade (ν = 1.73) lags only ≈ 25-35° and tilts mostly cross-axis (physics, not a sign
            // error): the dominance is asserted for the articulated blade only.
            if blade.is_none() {
                assert!(d(&xl, 1).abs() > d(&xl, 2).abs());
                assert!(d(&xr, 2).abs() > d(&xr, 1).abs());
            }
        }
    }
}

// ------------------------------------------------------------------ 6. hover derivatives

/// Quasi-static central difference: the evaluations at state x with state `inp` moved by ±d
/// (rotor states re-solved at each side).
fn qs_pair(
    h: &Helicopter,
    x: &StateVec,
    s: &Sticks,
    inp: usize,
    d: f64,
) -> (helielastic::physics::helicopter::Eval, helielastic::physics::helicopter::Eval) {
    let mut xp = *x;
    xp[inp] += d;
    let mut xm = *x;
    xm[inp] -= d;
    (eval_steady(h, &mut xp, s), eval_steady(h, &mut xm, s))
}

/// Quasi-static derivative of body acceleration `out` with respect to state `inp` at state x.
fn qs_derivative(h: &Helicopter, x: &StateVec, s: &Sticks, inp: usize, out: usize, d: f64) -> f64 {
    let (ep, em) = qs_pair(h, x, s, inp, d);
    (ep.dx[out] - em.dx[out]) / (2.0 * d)
}

/// Blade-element momentum theory in hover, uniform inflow λ through the disc (λ = λ0 + μz,
/// momentum CT = 2 λ0 λ), sections x = r/R in [x0, B] with lift slope a(x), pitch θ(x), velocity
/// U² = x² + λ², inflow angle φ = atan(λ/x), α = θ − φ; thrust per span ∝ a U² α cos φ, so
/// ∂/∂θ0 ∝ a U² cos φ and ∂/∂λ ∝ −a (x cos φ + x α sin φ − 2 λ α cos φ). Eliminating the inflow
/// (and any coning feedback, which acts through CT alike) from a collective and an axial-velocity
/// perturbation gives (∂CT/∂μz) / (∂CT/∂θ0) = −∫∂_λ / (2 ∫∂_θ), independent of σ, the lift
/// slope's level and the inflow dynamics (−3/4 for small angles, a = const, x0 = 0, B = 1). Here
/// a(x) ∝ 1/√(1 − (M_tip U)²) (Prandtl-Glauert).
fn bemt_axial_over_collective(x0: f64, b: f64, m_tip: f64, lam: f64, theta: &dyn Fn(f64) -> f64) -> f64 {
    let n = 4000;
    let (mut d_lam, mut d_theta) = (0.0, 0.0);
    for k in 0..n {
        let x = x0 + (b - x0) * (k as f64 + 0.5) / n as f64;
        let u2 = x * x + lam * lam;
        let a = 1.0 / (1.0 - m_tip * m_tip * u2).sqrt();
        let phi = lam.atan2(x);
        let alpha = theta(x) - phi;
        d_theta += a * u2 * phi.cos();
        d_lam += a * (x * phi.cos() + x * alpha * phi.sin() - 2.0 * lam * alpha * phi.cos());
    }
    -d_lam / (2.0 * d_theta)
}

#[test]
fn hover_derivatives_are_damping_and_the_rotor_heave_damping_is_momentum_theory() {
    // Facts of physics at hover, for both blade models (6-DOF quasi-static derivatives: flap
    // and inflow re-solved for each perturbation; dx is force/mass and I⁻¹·moment):
    // * Zw, Mq, Lp, Nr are damping (negative);
    // * the main rotor's heave damping follows from its own collective derivative by blade-element
    //   momentum theory (`bemt_axial_over_collective`);
    // * a stiffer hub damps pitch and roll more (the disc's lag behind the shaft carries the
    //   moment (Nb/2)(ω² − Ω²)·S1 per unit tilt to the fuselage, test 9).
    // TM-85890 (data/reference/uh60a_tm85890_hover_trim_derivatives.csv) gives GenHel's values
    // (Zw −0.2748, Lp −3.3484, Nr −0.2879 /s; Mq's hover column degenerate, −1.03 at 20 kt):
    // those are another model's numbers, not measurements, and are compared in docs/results.md,
    // not here; they are printed for the record.
    let a = aircraft();
    let mr = &a.main_rotor;
    let r = mr.radius_m;
    let mut damping = Vec::new();
    for (label, blade) in [("rigid articulated", None), ("elastic 46.39", Some(46.39))] {
        let h = heli(&params(blade));
        let t = trim_level(&h, 0.0);
        let zw = qs_derivative(&h, &t.state, &t.sticks, 2, 2, 0.05);
        let mq = qs_derivative(&h, &t.state, &t.sticks, 4, 4, 0.005);
        let lp = qs_derivative(&h, &t.state, &t.sticks, 3, 3, 0.005);
        let nr = qs_derivative(&h, &t.state, &t.sticks, 5, 5, 0.005);
        eprintln!("hover derivatives, {label}: Zw = {zw:.4} /s (TM-85890 −0.2748), Mq = {mq:.4} /s (TM 20 kt −1.03), Lp = {lp:.4} /s (TM −3.3484), Nr = {nr:.4} /s (TM −0.2879)");
        assert!(zw < 0.0 && mq < 0.0 && lp < 0.0 && nr < 0.0, "{label}: not all damping");
        damping.push((mq, lp));

        // the main rotor's share of Zw: its aerodynamic body-z force per unit w over the gross
        // mass (Zw = ΣΔF_external / m). Not the hub force `main_force_body`: that also carries the
        // blades' d'Alembert force −m_b·Δa (docs/model.md §3, §7), an internal force of the
        // aircraft that moves with the body's acceleration, not with w (it would make the share
        // the aerodynamic share less (m_b/m)·Zw with m_b/m = 6.4 %: −0.2567 instead of −0.2753 /s,
        // rigid blade)
        let (ep, em) = qs_pair(&h, &t.state, &t.sticks, 2, 0.05);
        let aero_z = |e: &helielastic::physics::helicopter::Eval| (h.main.frame.transpose() * e.main.aero_force).z;
        let zw_rotor = (aero_z(&ep) - aero_z(&em)) / (0.1 * h.mass);
        // its collective derivative, body held (±1 % stick; θ0 from the rigging)
        let ct_of = |dc: f64| {
            let mut x = t.state;
            let e = eval_steady(&h, &mut x, &Sticks { collective: t.sticks.collective + dc, ..t.sticks });
            (e.main.thrust / (e.density * PI * r * r * (OMEGA * r).powi(2)), e.angles.theta0, e.density)
        };
        let ((cp, thp, rho), (cm, thm, _)) = (ct_of(1.0), ct_of(-1.0));
        let dct_dtheta = (cp - cm) / (thp - thm);
        let m_tip = OMEGA * r / helielastic::physics::atmosphere::isa(ALT).speed_of_sound;
        // the trim's pitch along the span (collective + the data file's twist) and inflow
        let (tx, ty) = (&mr.twist_r_over_r, &mr.twist_deg);
        let theta0 = eval(&h, &t.state, &t.sticks).angles.theta0;
        let theta = |x: f64| {
            let i = tx.partition_point(|&v| v <= x).clamp(1, tx.len() - 1) - 1;
            theta0 + (ty[i] + (x - tx[i]) / (tx[i + 1] - tx[i]) * (ty[i + 1] - ty[i])).to_radians()
        };
        let ratio = bemt_axial_over_collective(mr.root_cutout_m / r, mr.tip_loss_b, m_tip, t.state[ix::LAM], &theta);
        // body w (down) is −μz ΩR / cos(tilt) along the shaft; the thrust's body-z share is cos(tilt)
        let c2 = mr.shaft_forward_tilt_rad.cos().powi(2);
        let zw_bemt = ratio * dct_dtheta * rho * PI * r * r * OMEGA * r * c2 / h.mass;
        eprintln!("  main rotor: Zw share {zw_rotor:.4} /s; from dCT/dθ0 = {dct_dtheta:.5} /rad by BEMT (ratio {ratio:.4}): {zw_bemt:.4} /s; model/BEMT {:.4}", zw_rotor / zw_bemt);
        // 2 %: what the ratio leaves out: the profile drag's share of the thrust (−D sin φ, with
        // c_d/c_l ≈ 0.02 and φ ≲ 0.1 over the outer span: ≲ 0.3 %), the SC1095 table's lift slope
        // varying with α along the span (the Mach part is in `ratio`), the blade's coning tilt of
        // the section normal (cos β − 1 < 0.2 %), and the Nr = 10 summation (thrust changes 0.2 %
        // to Nr = 20, test 7)
        assert!((zw_rotor / zw_bemt - 1.0).abs() < 0.02, "{label}: rotor Zw {zw_rotor} against BEMT {zw_bemt}");
    }
    // the 46.39 rad/s blade (ν = 1.73/rev) against the articulated one (ν = 1.035/rev)
    let ((mq_r, lp_r), (mq_e, lp_e)) = (damping[0], damping[1]);
    assert!(lp_e < lp_r && mq_e < mq_r, "stiffer hub, less damping: Lp {lp_r} → {lp_e}, Mq {mq_r} → {mq_e}");
}

// ------------------------------------------------------------------ 7. Nr, Nw convergence

#[test]
fn loads_converge_as_segments_and_stations_double() {
    let base = params(Some(46.39));
    let h10 = heli(&base);
    let t = trim_level(&h10, 50.0);
    let mut loads = Vec::new();
    for (nr, nw) in [(10, 20), (20, 40), (40, 80)] {
        let h = heli(&helielastic::vocabulary::Parameters { nr, nw, ..base.clone() });
        let e = eval(&h, &t.state, &t.sticks);
        loads.push([e.main.thrust, e.main.torque * OMEGA, e.main.moment.x, e.main.moment.y]);
    }
    let names = ["thrust", "power", "hub roll moment", "hub pitch moment"];
    for k in 0..4 {
        let (a, b, c) = (loads[0][k], loads[1][k], loads[2][k]);
        // moments are normalised by a load scale, thrust × (hinge offset 0.381 m), since the
        // trimmed hub moments may be near zero
        let scale = if k < 2 { a.abs() } else { loads[0][0] * 0.381 };
        let (d1, d2) = ((b - a).abs() / scale, (c - b).abs() / scale);
        eprintln!("{}: (10,20) {a:.1}, (20,40) {b:.1}, (40,80) {c:.1}; changes {d1:.3e}, {d2:.3e}", names[k]);
        if k < 2 {
            // docs/model.md §12: < 0.5 % from (10, 20) to twice those
            assert!(d1 < 5e-3, "{} changes by {d1}", names[k]);
        }
        // midpoint rule in span, periodic trapezoid in azimuth: every load converges (the change
        // shrinks); the hub moments, near zero at the trim, have no relative requirement
        assert!(d2 < d1, "{} not converging: {d1} then {d2}", names[k]);
    }
}

/// The piecewise summation itself converges: the same rotor with a smooth (linear, −18°) twist
/// and with the table twist averaged over each segment (what `Helicopter::new` gives the rotor).
#[test]
fn loads_converge_with_a_smooth_twist() {
    use helielastic::physics::rotor::RotorSpec;
    let a = aircraft();
    let h = heli(&params(Some(46.39)));
    let t = trim_level(&h, 0.0);
    let e = eval(&h, &t.state, &t.sticks);
    let mr = &a.main_rotor;
    let (tx, ty) = (mr.twist_r_over_r.clone(), mr.twist_deg.clone());
    let table = move |x: f64| {
        let i = tx.partition_point(|&v| v <= x).clamp(1, tx.len() - 1) - 1;
        (ty[i] + (x - tx[i]) / (tx[i + 1] - tx[i]) * (ty[i + 1] - ty[i])).to_radians()
    };
    let kin = RotorKinematics {
        v_hub: Vector3::zeros(),
        omega_body: Vector3::zeros(),
        // the hub at rest: its acceleration minus gravity is +g along the (vertical) shaft
        acc_hub: Vector3::new(0.0, 0.0, G),
        density: e.density,
        speed_of_sound: 334.0,
    };
    let pitch = PitchInput { theta0: e.angles.theta0, a1c: e.angles.a1c, b1c: e.angles.b1c };
    for case in ["linear twist", "segment-averaged table twist"] {
        let mut th = Vec::new();
        for nr in [10usize, 20, 40] {
            let dx = (mr.tip_loss_b * mr.radius_m - mr.root_cutout_m) / nr as f64 / mr.radius_m;
            let avg = |x: f64| (0..200).map(|k| table(x + dx * ((k as f64 + 0.5) / 200.0 - 0.5))).sum::<f64>() / 200.0;
            let lin = |x: f64| (-18.0 * (x - 0.75) - 9.65f64).to_radians();
            let tw: &dyn Fn(f64) -> f64 = if case == "linear twist" { &lin } else { &avg };
            let r = Rotor::new(RotorSpec {
                blades: mr.blades,
                radius: mr.radius_m,
                chord: mr.chord_m,
                omega: OMEGA,
                hub: h.main.hub,
                x_axis: Vector3::new(-1.0, 0.0, 0.0),
                z_axis: Vector3::new(0.0, 0.0, -1.0),
                det: 1.0,
                root_cutout: mr.root_cutout_m,
                tip_loss: mr.tip_loss_b,
                twist: &|a: f64, b: f64| tw(0.5 * (a + b)),
                delta3: 0.0,
                swash_phase: h.main.swash_phase,
                uniform_inflow: false,
                modes: h.main.modes.clone(),
                damping_ratio: 0.0,
                i_rr: h.main.i_rr,
                blade_mass: h.main.blade_mass,
                mass_in_airframe: false,
                airfoil: h.main.airfoil.clone(),
                nr,
                nw: 20,
            });
            th.push(
                r.loads(&kin, &pitch, &t.state[ix::FLAP..ix::FLAP + 3], &[0.0; 3], &t.state[ix::LAM..ix::LAM + 3])
                    .thrust,
            );
        }
        let (d1, d2) = (rel(th[1], th[0]), rel(th[2], th[1]));
        eprintln!(
            "hover thrust, {case}: Nr 10/20/40 = {:.1} / {:.1} / {:.1} N, changes {d1:.3e}, {d2:.3e}",
            th[0], th[1], th[2]
        );
        // < 0.5 % (the requirement of test 7) and shrinking: the midpoint rule is O(Δr²) on a smooth
        // integrand, but the airfoil table (bilinear in α and Mach) puts kinks in it, so no clean
        // order is claimed (the changes halve about, order ≈ 1-1.3 here)
        assert!(d1 < 5e-3 && d2 < d1, "{case}: {d1} {d2}");
    }
}

// ------------------------------------------------------------------ 8. trim sweep

#[test]
fn trim_sweep_has_the_collective_bucket_and_power_rise() {
    let h = heli(&params(Some(46.39)));
    let speeds = [0.0, 10.0, 20.0, 25.0, 30.0, 35.0, 40.0, 45.0, 50.0, 55.0, 60.0, 65.0, 70.0];
    let mut prev = None;
    let mut rows = Vec::new();
    for &v in &speeds {
        let t = trim_from(&h, &TrimCondition::level(v, ALT), TrimMethod::LevenbergMarquardt, prev.as_ref())
            .unwrap_or_else(|e| panic!("trim {v}: {e}"));
        let e = eval(&h, &t.state, &t.sticks);
        rows.push((v, e.angles.theta0.to_degrees(), e.main.torque * OMEGA / 1e3, t.state[7].to_degrees(), t.sticks));
        prev = Some(t);
    }
    for (v, th0, p, theta, s) in &rows {
        eprintln!("trim {v:5.1} m/s: θ0 {th0:.3}°, power {p:.0} kW, pitch {theta:.3}°, sticks coll {:.2} lat {:.2} lon {:.2} ped {:.2} %", s.collective, s.lateral, s.longitudinal, s.pedal);
    }
    // collective minimum: the smallest sample refined by a parabola through it and its neighbours
    let k = (0..rows.len()).min_by(|&i, &j| rows[i].1.partial_cmp(&rows[j].1).unwrap()).unwrap();
    assert!(k > 0 && k + 1 < rows.len(), "collective minimum at the end of the sweep");
    let (x0, x1, x2) = (rows[k - 1].0, rows[k].0, rows[k + 1].0);
    let (y0, y1, y2) = (rows[k - 1].1, rows[k].1, rows[k + 1].1);
    let vmin = x1
        - 0.5 * ((x1 - x0).powi(2) * (y1 - y2) - (x1 - x2).powi(2) * (y1 - y0))
            / ((x1 - x0) * (y1 - y2) - (x1 - x2) * (y1 - y0));
    eprintln!("collective bucket minimum at {vmin:.1} m/s ({:.0} kt)", vmin / helielastic::vocabulary::units::KNOT);
    // docs/model.md §12, UH-60A: minimum near 70-80 kt; accept 30-45 m/s (58-87 kt)
    assert!((30.0..=45.0).contains(&vmin), "minimum at {vmin}");
    // power rises at high speed (parasite power ∝ V³)
    let pw = |v: f64| rows.iter().find(|r| r.0 == v).unwrap().2;
    assert!(pw(70.0) > pw(40.0));
    // nose down with speed above 20 m/s: the rotor tilts forward to balance the growing drag
    for w in rows.windows(2).filter(|w| w[0].0 >= 20.0) {
        assert!(w[1].3 < w[0].3, "pitch attitude rises from {} to {} m/s", w[0].0, w[1].0);
    }
}

// ------------------------------------------------------------------ 9. rigid limit

#[test]
fn hub_moment_stiffness_grows_as_omega_squared_minus_rotor_speed_squared() {
    let mut cases = Vec::new();
    for w in [61.78, 137.57, 205.71] {
        let h = heli(&params(Some(w)));
        let t = trim_level(&h, 0.0);
        let d = 1e-4;
        let mut xp = t.state;
        xp[ix::FLAP + 1] += d;
        let mut xm = t.state;
        xm[ix::FLAP + 1] -= d;
        let kp = (eval(&h, &xp, &t.sticks).main_hub_moment_body.y - eval(&h, &xm, &t.sticks).main_hub_moment_body.y)
            / (2.0 * d);
        // the structural part of the hub moment: root moment of the blade's d'Alembert and
        // elastic loads = −(Nb/2) S1 (ω² − Ω²) per unit q1c (S1 = ∫mφr, the mode's first moment)
        let m = &h.main.modes[0];
        let pred = -(h.main.blades as f64 / 2.0) * m.s1 * (w * w - OMEGA * OMEGA);
        let pred_mstar = -(h.main.blades as f64 / 2.0) * m.m_star * (w * w - OMEGA * OMEGA);
        eprintln!("ω = {w}: ∂M_pitch/∂q1c = {kp:.4e} N m/rad; −(Nb/2)S1(ω²−Ω²) = {pred:.4e} (ratio {:.3}); −(Nb/2)M*(ω²−Ω²) = {pred_mstar:.4e}; S1 = {:.1}, M* = {:.1}", kp / pred, m.s1, m.m_star);
        // a forward-tilted disc (q1c > 0) pitches the hub nose down
        assert!(kp < 0.0);
        cases.push((w, kp, pred, pred_mstar));
    }
    for c in &cases[1..] {
        let measured = c.1 / cases[0].1;
        let (r_s1, r_ms) = (c.2 / cases[0].2, c.3 / cases[0].3);
        eprintln!(
            "stiffness ratio ω {} / {}: measured {measured:.3}, S1(ω²−Ω²) {r_s1:.3}, M*(ω²−Ω²) {r_ms:.3}",
            c.0, cases[0].0
        );
        // within 20 %: the aerodynamic part of ∂M/∂q1c (the tilt changes the local angle of
        // attack by φ'q) is of order (γ/8)·Ω²·M* ~ Ω²M*, not negligible at 61.78 rad/s where
        // ω² − Ω² ≈ 4.3 Ω²; the mode shape (S1/M*) shifts as EI grows
        assert!((measured / r_s1 - 1.0).abs() < 0.2, "ratio {measured} vs S1(ω²−Ω²) scaling {r_s1}");
    }
}

// ------------------------------------------------------------------ 10. elastic vs rigid trim

/// Trims along a continuation sweep 0, 10, …, 70 m/s (each from the previous one).
fn sweep(h: &helielastic::physics::helicopter::Helicopter) -> Vec<(f64, helielastic::trim::Trim)> {
    let mut out: Vec<(f64, helielastic::trim::Trim)> = Vec::new();
    for k in 0..=7 {
        let v = 10.0 * k as f64;
        let t = trim_from(h, &TrimCondition::level(v, ALT), TrimMethod::LevenbergMarquardt, out.last().map(|x| &x.1))
            .unwrap_or_else(|e| panic!("trim {v}: {e}"));
        out.push((v, t));
    }
    out
}

#[test]
fn elastic_versus_rigid_trim_difference_grows_with_speed() {
    let se = sweep(&heli(&params(Some(46.39))));
    let sr = sweep(&heli(&params(None)));
    let mut d = Vec::new();
    for ((v, te), (_, tr)) in se.iter().zip(&sr) {
        let dc = te.sticks.collective - tr.sticks.collective;
        let dl = te.sticks.longitudinal - tr.sticks.longitudinal;
        eprintln!("{v} m/s: elastic coll {:.3} lon {:.3} lat {:.3} θ {:.3}°; rigid coll {:.3} lon {:.3} lat {:.3} θ {:.3}°; Δcoll {dc:+.3} Δlon {dl:+.3} %",
            te.sticks.collective, te.sticks.longitudinal, te.sticks.lateral, te.state[7].to_degrees(),
            tr.sticks.collective, tr.sticks.longitudinal, tr.sticks.lateral, tr.state[7].to_degrees());
        d.push((*v, dc, dl));
    }
    let at = |v: f64| *d.iter().find(|x| x.0 == v).unwrap();
    eprintln!(
        "|Δcoll| 10 m/s {:.3} %, 70 m/s {:.3} %; |Δlon| 10 m/s {:.3} %, 70 m/s {:.3} %",
        at(10.0).1.abs(),
        at(70.0).1.abs(),
        at(10.0).2.abs(),
        at(70.0).2.abs()
    );
    // The paper: the blade model matters more at high speed. It holds here for the longitudinal
    // stick (which carries the hub-stiffness difference, growing with the 1/rev airloads), not
    // for the collective (|Δ| ≈ 0.2 % at 10 m/s vs 0.05 % at 70 m/s; both tiny): only the
    // longitudinal ordering is asserted. (Δlon is not monotone in speed: reported above.)
    assert!(at(70.0).2.abs() > at(10.0).2.abs());
}

/// The default (Newton/LM) trim from its own cold initial guess across the speed range.
#[test]
fn trim_converges_from_the_cold_guess_up_to_70_mps() {
    for blade in [Some(46.39), None] {
        let h = heli(&params(blade));
        for k in 0..=14 {
            let v = 5.0 * k as f64;
            if let Err(e) = helielastic::trim::trim(&h, &TrimCondition::level(v, ALT), TrimMethod::LevenbergMarquardt) {
                panic!("{blade:?} at {v} m/s: {e}");
            }
        }
    }
}

// ------------------------------------------------------------------ blade frequency floor

#[test]
fn blade_frequency_below_the_floor_is_refused_naming_it() {
    // At Ω = 30 rad/s the clamped blade's frequency cannot go below ≈ 1.038/rev (the EI → 0
    // limit, blade.rs): 29 rad/s passes the parameter range (≥ 28.1) but not the floor.
    let p = Parameters { rotor_speed: 30.0, blade_frequency: 29.0, ..Parameters::default() };
    match Helicopter::new(&p, &aircraft()) {
        Err(e @ helielastic::vocabulary::ModelError::Combination(_)) => {
            // the refusal names both parameters and the combined rule (the floor at this speed);
            // the whole message, with the floor, the run-dependent number in it, bounded
            let msg = e.to_string();
            let min: f64 = msg.split("at least ").nth(1).and_then(|r| r.split(' ').next()).unwrap().parse().unwrap();
            assert!(min > 30.0 && min < 33.0, "floor {min}");
            assert_eq!(
                msg,
                format!(
                    "parameters `blade_frequency` = 29 rad/s and `rotor_speed` = 30 rad/s: flap mode 1 of the clamped \
                     blade (`blade_root` = 0), the mode blade_frequency sets, reaches by scaling EI only at least \
                     {min:.4} rad/s (the floor, EI -> 0) at this rotor speed; raise blade_frequency, lower \
                     rotor_speed, or set blade_frequency = 0 for the blade's own stiffness"
                )
            );
        }
        other => panic!("expected the floor error, got {other:?}"),
    }
    // just above the floor it builds, and the mode has the requested frequency
    let ok = Parameters { rotor_speed: 30.0, blade_frequency: 32.5, ..Parameters::default() };
    let h = Helicopter::new(&ok, &aircraft()).unwrap();
    assert!((h.main.modes[0].omega - 32.5).abs() < 1e-6);
}

// ------------------------------------------------------------------ the paper's trim method

#[test]
fn gradient_descent_trim_agrees_with_newton_at_hover() {
    // Both methods converge to |accelerations| < 1e-6 g and 1e-6 rad/s²; the same equilibrium
    // then agrees to what those residuals allow (the Jacobian is O(1-10) per unit of stick
    // fraction and per radian: 1e-6-level residuals mean ~1e-5 in stick fraction, 1e-3 %).
    let h = heli(&params(Some(46.39)));
    let c = TrimCondition::level(0.0, 1600.2);
    let n = helielastic::trim::trim(&h, &c, TrimMethod::LevenbergMarquardt).unwrap();
    let g = helielastic::trim::trim(&h, &c, TrimMethod::GradientDescent).unwrap();
    // (How many iterations and seconds each method takes is a speed figure: docs/results.md,
    // `heli trim --method levenberg-marquardt|gradient`, not a test.)
    eprintln!("hover trim: Levenberg-Marquardt {} iterations, gradient {} iterations", n.iterations, g.iterations);
    for (a, b) in n.sticks.as_array().iter().zip(g.sticks.as_array()) {
        assert!((a - b).abs() < 1e-2, "sticks {:?} vs {:?}", n.sticks, g.sticks);
    }
    assert!((n.state[7] - g.state[7]).abs() < 1e-4 && (n.state[6] - g.state[6]).abs() < 1e-4);
}

// ------------------------------------------------------------------ the aircraft data file's checks

/// A user's aircraft file with a typo is refused, naming what is inconsistent (the bundled
/// file, changed in one field at a time; each case at the boundary of its rule).
#[test]
fn inconsistent_aircraft_files_are_refused_naming_the_rule() {
    use helielastic::physics::aircraft::{Aircraft, UH60A_JSON};
    use serde_json::{json, Value};
    let edited = |edit: &dyn Fn(&mut Value)| {
        let mut v: Value = serde_json::from_str(UH60A_JSON).unwrap();
        edit(&mut v);
        Aircraft::from_json(&v.to_string())
    };
    let blade = "blade_structure: r_m must have one more entry than the property lists";
    let rotor = "main_rotor: radius, root cut-out, tip loss or blade count inconsistent";
    let pop = |list: &'static str| {
        move |v: &mut Value| {
            v["blade_structure"][list].as_array_mut().unwrap().pop();
        }
    };
    assert_eq!(edited(&pop("mass_per_length_kg_per_m")).unwrap_err(), blade);
    assert_eq!(edited(&pop("ei_flap_n_m2")).unwrap_err(), blade);
    assert_eq!(edited(&|v| v["main_rotor"]["radius_m"] = json!(-1.0)).unwrap_err(), rotor);
    // the root cut-out must lie inside the tip-loss radius B·R: at B·R exactly it does not
    let r = |v: &Value| v["main_rotor"]["radius_m"].as_f64().unwrap() * v["main_rotor"]["tip_loss_b"].as_f64().unwrap();
    assert_eq!(edited(&|v| v["main_rotor"]["root_cutout_m"] = json!(r(v))).unwrap_err(), rotor);
    assert!(edited(&|v| v["main_rotor"]["root_cutout_m"] = json!(0.99 * r(v))).is_ok());
    // at least two blades
    assert_eq!(edited(&|v| v["main_rotor"]["blades"] = json!(1)).unwrap_err(), rotor);
    assert!(edited(&|v| v["main_rotor"]["blades"] = json!(2)).is_ok());
    assert_eq!(edited(&|v| v["mass"]["mass_kg"] = json!(0.0)).unwrap_err(), "mass.mass_kg must be positive");
    assert!(edited(&|_| ()).is_ok());
}

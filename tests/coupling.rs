//! The inertial coupling of rotors and airframe (docs/model.md §3, §7): a free rotor-airframe
//! system with its aerodynamics switched off conserves what mechanics says it must.
//!
//! With no aerodynamic load, the only external force is uniform gravity, so (i) the total
//! angular momentum about the system's centre of mass is constant (uniform gravity exerts no
//! moment about it), and (ii) the total linear momentum grows by M g t. The drive torque that
//! holds the rotor speed is internal (between rotor and airframe), and so are the hub loads.
//! (iii) The rotor speed is held constant, so energy is not conserved, but the model's
//! Lagrangian in multi-blade coordinates does not depend on time (the station sums are
//! independent of the azimuth's phase): its Jacobi integral `T2 − T0 + V` is (no structural
//! damping in the UH-60A data). (i) and (ii) hold whatever the flap equations are if the hub
//! loads are the blades' d'Alembert loads; (iii) holds only if the flap equations, the hub loads
//! and the body equations are the Lagrange equations of the same kinetic energy: the S0 and S1
//! coupling to the hub's linear and angular acceleration, the gyroscopic terms.
//!
//! The momenta and the energy are computed here station by station from their definitions
//! (the blades' radial integrals m_b, ∫mr, I_rr, M*, S0, S1 and the rotating-frame kinematics
//! of docs/model.md §3), independently of the model's closed-form sums.

use helielastic::integrate::{DormandPrince, EmbeddedRk};
use helielastic::physics::aircraft::Aircraft;
use helielastic::physics::atmosphere::G0;
use helielastic::physics::controls::Sticks;
use helielastic::physics::helicopter::{ix, Helicopter, StateVec, N_STATES};
use helielastic::physics::rotor::Rotor;
use helielastic::vocabulary::Parameters;
use nalgebra::{Matrix3, Vector3};
use std::f64::consts::PI;

/// The UH-60A with every aerodynamic surface removed: zero chord on both rotors (no blade
/// element carries a load) and zero airframe tables and areas. Masses, inertias, geometry and
/// the blade structure are the real ones.
fn vacuum_aircraft() -> Aircraft {
    let mut a = Aircraft::uh60a();
    a.main_rotor.chord_m = 0.0;
    a.tail_rotor.chord_m = 0.0;
    let zero = |v: &mut Vec<f64>| v.iter_mut().for_each(|x| *x = 0.0);
    let f = &mut a.fuselage;
    for t in [
        &mut f.drag_over_q_m2,
        &mut f.lift_over_q_m2,
        &mut f.pitch_over_q_m3,
        &mut f.side_over_q_m2,
        &mut f.roll_over_q_m3,
        &mut f.yaw_over_q_m3,
        &mut f.lift_increment_over_q_m2,
        &mut f.drag_increment_over_q_m2,
        &mut f.pitch_increment_over_q_m3,
    ] {
        zero(t);
    }
    a.stabilator.area_m2 = 0.0;
    a.fin.area_m2 = 0.0;
    a
}

/// ∫ m r dr of the elastic blade about the rotor centre, from the distribution.
fn distributed_first_moment(a: &Aircraft) -> f64 {
    let b = &a.blade_structure;
    b.r_m.windows(2).zip(&b.mass_per_length_kg_per_m).map(|(w, m)| m * (w[1] * w[1] - w[0] * w[0]) / 2.0).sum()
}

/// ∫ m r dr of a rigid blade about the rotor centre: e m_b + Sβ.
fn rigid_first_moment(e: f64, b: &helielastic::physics::aircraft::RigidBladeData) -> f64 {
    e * b.mass_kg + b.s_beta_kg_m
}

/// Linear momentum, angular momentum about the body origin (both body axes), first moment of
/// mass about the body origin (body axes), and the kinetic energies T2, T0 of one rotor, summed
/// station by station; `potential` adds the structural and gravitational energy of the blades.
struct RotorSums {
    p: Vector3<f64>,
    h: Vector3<f64>,
    first: Vector3<f64>,
    t2: f64,
    t0: f64,
    potential: f64,
}

/// `q`, `qd`: the rotor's multi-blade flap coordinates and rates, mode major (three per mode);
/// the modes are orthogonal in the blade's mass (`∫mφ_iφ_j = M*_i δ_ij`, tests/blade_modes.rs).
fn rotor_sums(rotor: &Rotor, s_r: f64, x: &StateVec, q: &[f64], qd: &[f64], c_bn: &Matrix3<f64>) -> RotorSums {
    let a = rotor.frame; // body -> rotor
    assert_eq!(rotor.det, 1.0, "the UH-60A rotors are right-handed in their frames");
    let om = rotor.omega;
    let (mb, irr) = (rotor.blade_mass, rotor.i_rr);
    let n = rotor.n_modes();
    let vb = Vector3::new(x[0], x[1], x[2]);
    let w_b = Vector3::new(x[3], x[4], x[5]);
    let w = a * w_b;
    let rh = a * rotor.hub;
    let vh = a * (vb + w_b.cross(&rotor.hub));
    let k = Vector3::z();
    let nw = rotor.nw();
    let wgt = rotor.blades as f64 / nw as f64;
    let point = if rotor.mass_in_airframe { 0.0 } else { 1.0 };
    let g_r = a * (c_bn.transpose() * Vector3::new(0.0, 0.0, G0));
    let mut out = RotorSums {
        p: Vector3::zeros(),
        h: Vector3::zeros(),
        first: Vector3::zeros(),
        t2: 0.0,
        t0: 0.0,
        potential: 0.0,
    };
    for j in 0..nw {
        let psi = 2.0 * PI * j as f64 / nw as f64;
        let (s, c) = psi.sin_cos();
        let (er, et) = (Vector3::new(c, s, 0.0), Vector3::new(-s, c, 0.0));
        // the modal sums of one blade at this station: Σ S0 q, Σ S0 q̇, Σ S1 q, Σ S1 q̇, Σ M* q²,
        // and of the time-derivative parts Σ S0 ∂q/∂t, Σ S1 ∂q/∂t, Σ M* (∂q/∂t)², Σ M* (∂q/∂ψ)², Σ M* ω² q²
        let mut sums = [0.0; 10];
        for i in 0..n {
            let md = &rotor.modes[i];
            let (q, qd) = (&q[3 * i..3 * i + 3], &qd[3 * i..3 * i + 3]);
            let qj = q[0] + q[1] * c + q[2] * s;
            let dq_dpsi = -q[1] * s + q[2] * c;
            let dq_dt = qd[0] + qd[1] * c + qd[2] * s;
            let qdj = dq_dt + om * dq_dpsi; // the material (rotating-frame) rate
            for (acc, v) in sums.iter_mut().zip([
                md.s0 * qj,
                md.s0 * qdj,
                md.s1 * qj,
                md.s1 * qdj,
                md.m_star * qj * qj,
                md.s0 * dq_dt,
                md.s1 * dq_dt,
                md.m_star * dq_dt * dq_dt,
                md.m_star * dq_dpsi * dq_dpsi,
                md.m_star * md.omega * md.omega * qj * qj,
            ]) {
                *acc += v;
            }
        }
        let [s0q, s0qd, s1q, s1qd, msq2, s0_dt, s1_dt, ms_dt2, ms_dpsi2, kq2] = sums;
        // radial integrals of one blade at this station
        let m_rho = er * s_r + k * s0q; // ∫ m ρ
        let m_rhod = et * (s_r * om) + k * s0qd; // ∫ m ρ'
        let jj = Matrix3::identity() * (irr + msq2)
            - er * er.transpose() * irr
            - (er * k.transpose() + k * er.transpose()) * s1q
            - k * k.transpose() * msq2;
        let m_rho_x_rhod = k * (irr * om) - et * s1qd - er * (om * s1q); // ∫ m ρ × ρ'
                                                                         // ∫ m v with v = V_h + ω × ρ + ρ'; the point mass at the hub excluded when the airframe has it
        let mv = vh * (mb * point) + w.cross(&m_rho) + m_rhod;
        let m_rho_x_v = m_rho.cross(&vh) + jj * w + m_rho_x_rhod;
        out.p += a.transpose() * mv * wgt;
        out.h += a.transpose() * (rh.cross(&mv) + m_rho_x_v) * wgt;
        out.first += a.transpose() * (rh * (mb * point) + m_rho) * wgt;
        // v = v_g + v_Ω: v_Ω = Ω (r e_t + φ ∂q/∂ψ k), v_g = V_h + ω × ρ + φ ∂q/∂t k
        let t0 = 0.5 * om * om * (irr + ms_dpsi2);
        let t2 = 0.5
            * (mb * point * vh.norm_squared()
                + 2.0 * vh.dot(&w.cross(&m_rho))
                + 2.0 * s0_dt * vh.dot(&k)
                + w.dot(&(jj * w))
                + 2.0 * s1_dt * w.cross(&er).dot(&k)
                + ms_dt2);
        out.t0 += t0 * wgt;
        out.t2 += t2 * wgt;
        // structural energy ½ M* ω² q² and gravity (−g·∫m X, the hub point's own with the airframe when it has it)
        out.potential += (0.5 * kq2 - g_r.dot(&(rh * (mb * point) + m_rho))) * wgt;
    }
    out
}

/// Total linear momentum (NED), angular momentum about the centre of mass (NED), the Jacobi
/// integral, and the total mass.
fn invariants(h: &Helicopter, a: &Aircraft, elastic: bool, x: &StateVec) -> (Vector3<f64>, Vector3<f64>, f64, f64) {
    let c = Helicopter::body_to_ned(x[6], x[7], x[8]);
    let vb = Vector3::new(x[0], x[1], x[2]);
    let w = Vector3::new(x[3], x[4], x[5]);
    let pos = Vector3::new(x[9], x[10], x[11]);
    let s_main = if elastic {
        distributed_first_moment(a)
    } else {
        rigid_first_moment(a.main_rotor.hinge_offset_m, &a.main_rotor.rigid_blade)
    };
    let s_tail = rigid_first_moment(a.tail_rotor.hinge_offset_m, &a.tail_rotor.rigid_blade);
    let (qm, qdm) = h.layout.main_flap(x);
    let nm = 3 * h.layout.modes;
    let main = rotor_sums(&h.main, s_main, x, &qm[..nm], &qdm[..nm], &c);
    let tail = rotor_sums(&h.tail, s_tail, x, &x[ix::FLAP_T..ix::FLAP_T + 3], &x[ix::FLAP_TD..ix::FLAP_TD + 3], &c);
    let mut m_total = h.airframe_mass;
    for r in [&h.main, &h.tail] {
        if !r.mass_in_airframe {
            m_total += r.blades as f64 * r.blade_mass;
        }
    }
    let p_body = vb * h.airframe_mass + main.p + tail.p;
    let h_o = h.inertia * w + main.h + tail.h;
    let p_n = c * p_body;
    // about the inertial origin, then about the centre of mass
    let h_0 = pos.cross(&p_n) + c * h_o;
    let x_cm = pos + c * (main.first + tail.first) / m_total;
    let h_cm = h_0 - x_cm.cross(&p_n);
    let t2 = 0.5 * (h.airframe_mass * vb.norm_squared() + w.dot(&(h.inertia * w))) + main.t2 + tail.t2;
    let t0 = main.t0 + tail.t0;
    // gravity: −g·Σ m X (NED, z down) with X = pos + C r; the rotors add their parts in r
    let potential = -G0 * m_total * pos.z + main.potential + tail.potential;
    (p_n, h_cm, t2 - t0 + potential, m_total)
}

/// `p` sets the blade (elastic or not, root, modes, frequency); the rest is the vacuum aircraft.
fn free_flight(label: &str, p: Parameters) {
    let elastic = p.elastic_blade;
    let a = vacuum_aircraft();
    // with no aerodynamics the span segments and azimuth stations only cost time: the fewest
    // the model allows (Nr ≥ 2, the variable table's range; the inertial station sums are exact
    // for Nw ≥ 3)
    let p = Parameters { nr: 2, nw: 4, ..p };
    let h = Helicopter::new(&p, &a).unwrap();
    assert_eq!(h.main.damping_ratio, 0.0);
    assert_eq!(h.tail.damping_ratio, 0.0);
    // a tumbling, translating airframe with coning, both disc tilts and flap rates on both rotors
    let mut x: StateVec = [0.0; N_STATES];
    x[..12].copy_from_slice(&[4.0, -1.0, 2.0, 0.3, -0.25, 0.15, 0.1, 0.2, 0.3, 0.0, 0.0, 0.0]);
    x[ix::FLAP..ix::FLAP + 3].copy_from_slice(&[0.05, 0.02, -0.03]);
    x[ix::FLAP_D..ix::FLAP_D + 3].copy_from_slice(&[0.2, -0.3, 0.25]);
    x[ix::FLAP_T..ix::FLAP_T + 3].copy_from_slice(&[0.03, -0.02, 0.01]);
    x[ix::FLAP_TD..ix::FLAP_TD + 3].copy_from_slice(&[0.5, 0.4, -0.6]);
    // the further modes: smaller deflections and rates of both signs
    let lay = h.layout;
    for k in 0..3 * (lay.modes - 1) {
        let sign = if k % 2 == 0 { 1.0 } else { -1.0 };
        x[lay.extra() + k] = sign * 0.004 / (1 + k / 3) as f64;
        x[lay.extra_rates() + k] = -sign * 0.1 / (1 + k / 3) as f64;
    }
    let n_states = lay.n_states();
    let sticks = Sticks::centred();
    let (p0, h0, e0, m_total) = invariants(&h, &a, elastic, &x);
    let revolutions = 10.0;
    let t_end = revolutions * 2.0 * PI / h.main.omega;
    // Dormand-Prince 5(4) at rtol 1e-12: its local errors sum to far below the 1e-8 bound
    let mut dp = EmbeddedRk::new(&DormandPrince, n_states, 1e-12, 1e-12);
    let mut f = |_t: f64, y: &[f64], dy: &mut [f64]| -> Result<(), ()> {
        let mut xs: StateVec = [0.0; N_STATES];
        xs[..n_states].copy_from_slice(y);
        dy.copy_from_slice(&h.eval(0.0, &xs, &sticks, &Vector3::zeros()).dx[..n_states]);
        Ok(())
    };
    let (mut t, mut worst_h, mut worst_p, mut worst_e) = (0.0, 0.0f64, 0.0f64, 0.0f64);
    let mut y = x;
    let n_check = 100;
    for i in 1..=n_check {
        dp.integrate(&mut f, &mut t, &mut y[..n_states], t_end * i as f64 / n_check as f64).unwrap();
        let (p1, h1, e1, _) = invariants(&h, &a, elastic, &y);
        worst_h = worst_h.max((h1 - h0).norm() / h0.norm());
        let expected_p = p0 + Vector3::new(0.0, 0.0, m_total * G0 * t);
        worst_p = worst_p.max((p1 - expected_p).norm() / p0.norm());
        worst_e = worst_e.max((e1 - e0).abs());
    }
    let energy_scale = 0.5 * m_total * Vector3::new(x[0], x[1], x[2]).norm_squared()
        + 0.5 * h.main.blades as f64 * h.main.i_rr * (x[3] * x[3] + x[4] * x[4]);
    eprintln!(
        "free flight in vacuum, {label}: {} revolutions ({t:.3} s, {} steps): max |ΔH_cm|/|H_cm| = {worst_h:.2e} (|H_cm| = {:.1} kg m²/s), \
         max |ΔP − M g t|/|P| = {worst_p:.2e}, max |Δ(T2 − T0 + V)| = {worst_e:.2e} J (kinetic energy scale {energy_scale:.0} J)",
        revolutions,
        dp.stats().accepted,
        h0.norm()
    );
    // the integrator's error is ~1e-10 here (rtol 1e-12 over some 10⁴ steps); a missing
    // coupling term (e.g. the rotor's J ω̇ or the blades' m_b V̇) changes H by its impulse,
    // orders of magnitude above 1e-8
    assert!(worst_h < 1e-8, "angular momentum about the CM not conserved: {worst_h:e}");
    assert!(worst_p < 1e-8, "linear momentum does not follow M g t: {worst_p:e}");
    assert!(worst_e < 1e-8 * energy_scale, "Jacobi integral not conserved: {worst_e:e} J");
}

#[test]
fn free_rotor_airframe_system_in_vacuum_conserves_momentum_and_the_jacobi_integral_elastic() {
    free_flight("elastic 46.39 rad/s", Parameters::default());
}

#[test]
fn free_rotor_airframe_system_in_vacuum_conserves_momentum_and_the_jacobi_integral_articulated() {
    free_flight("articulated", Parameters { elastic_blade: false, ..Parameters::default() });
}

/// Several flap modes (issue 12): the modes' own S0, S1, M* couple to the hub and the airframe;
/// a term left out for modes beyond the first (or a cross-coupling of modes the orthogonal modes
/// do not have) breaks the invariants as for one mode.
#[test]
fn free_rotor_airframe_system_in_vacuum_conserves_momentum_and_the_jacobi_integral_several_modes() {
    let d = Parameters::default;
    // the hinged blade with its own stiffness, 2 and 4 modes (4: up to 8.6/rev)
    for modes in [2, 4] {
        let p = Parameters { blade_root: 1, blade_frequency: 0.0, blade_modes: modes, ..d() };
        free_flight(&format!("hinged, own EI, {modes} modes"), p);
    }
    // the paper's clamped 46.39 rad/s blade with 2 modes (mode 2 at 8.9/rev)
    free_flight("clamped 46.39 rad/s, 2 modes", Parameters { blade_modes: 2, ..d() });
}

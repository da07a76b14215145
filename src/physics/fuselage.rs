//! Fuselage, stabilator and fin aerodynamics with the main rotor's wash (docs/model.md §7).
//!
//! GenHel tables (force/q in m², moment/q in m³) about the fuselage reference point; angles of
//! attack `α = atan2(w, |u|)` (GenHel's: rearward flight reads the tables as forward flight,
//! and α is continuous where u changes sign) and sideslip `β = atan2(v, √(u² + w²))` of the local air velocity in
//! body axes. The main rotor's wash adds a downward velocity `K(χ, a1f)·v_i0` along the shaft at
//! the fuselage and at the stabilator (GenHel's FKZWFT, FKZH1T), the empennage sees the
//! fuselage's dynamic-pressure loss, downwash and sidewash tables. The stabilator incidence
//! follows GenHel's schedule in equivalent airspeed (kt), collective stick and pitch rate.

use crate::physics::aircraft::{Aircraft, StabSchedule, WashTable};
use crate::physics::tables::Table1;
use nalgebra::Vector3;

/// A 2-D table in (a1f, χ) degrees, bilinear, clamped.
#[derive(Debug, Clone)]
pub struct WashFactor {
    a1f: Vec<f64>,
    rows: Vec<Table1>,
}
impl WashFactor {
    fn new(t: &WashTable) -> WashFactor {
        WashFactor { a1f: t.a1f_deg.clone(), rows: t.value.iter().map(|r| Table1::new(&t.chi_deg, r)).collect() }
    }
    pub fn eval(&self, a1f_deg: f64, chi_deg: f64) -> f64 {
        let a = a1f_deg.clamp(self.a1f[0], self.a1f[self.a1f.len() - 1]);
        let mut i = 0;
        while i + 2 < self.a1f.len() && a > self.a1f[i + 1] {
            i += 1;
        }
        let t = (a - self.a1f[i]) / (self.a1f[i + 1] - self.a1f[i]);
        self.rows[i].eval(chi_deg) * (1.0 - t) + self.rows[i + 1].eval(chi_deg) * t
    }
}

/// Airframe aerodynamics, built once from the aircraft data.
#[derive(Debug, Clone)]
pub struct Airframe {
    ref_point: Vector3<f64>,
    drag: Table1,
    lift: Table1,
    pitch: Table1,
    side: Table1,
    roll: Table1,
    yaw: Table1,
    dlift: Table1,
    ddrag: Table1,
    dpitch: Table1,
    stab_pos: Vector3<f64>,
    stab_area: f64,
    stab_cl: Table1,
    stab_cd: Table1,
    sched: StabSchedule,
    fin_pos: Vector3<f64>,
    fin_area: f64,
    fin_cl: Table1,
    fin_cd: Table1,
    q_stab: Table1,
    q_fin: Table1,
    downwash: Table1,
    sidewash: Table1,
    wash_fus: WashFactor,
    wash_stab: WashFactor,
}

/// The main rotor's wake as the airframe sees it.
#[derive(Debug, Clone, Copy)]
pub struct RotorWash {
    /// Uniform induced velocity λ0·ΩR, m/s.
    pub v_induced: f64,
    /// Wake skew angle, deg.
    pub skew_deg: f64,
    /// Longitudinal disc tilt (aft positive), deg.
    pub a1f_deg: f64,
    /// Shaft axis (up), body axes.
    pub shaft_up: Vector3<f64>,
}

/// Airframe loads about the CG in body axes, and the stabilator incidence used.
#[derive(Debug, Clone, Copy, Default)]
pub struct AirframeLoads {
    pub force: Vector3<f64>,
    pub moment: Vector3<f64>,
    pub stab_incidence: f64,
}

impl Airframe {
    pub fn new(a: &Aircraft) -> Airframe {
        let f = &a.fuselage;
        let v3 = |p: [f64; 3]| Vector3::new(p[0], p[1], p[2]);
        let i = &a.interference;
        Airframe {
            ref_point: v3(f.reference_point_m),
            drag: Table1::new(&f.alpha_deg, &f.drag_over_q_m2),
            lift: Table1::new(&f.alpha_deg, &f.lift_over_q_m2),
            pitch: Table1::new(&f.alpha_deg, &f.pitch_over_q_m3),
            side: Table1::new(&f.beta_deg, &f.side_over_q_m2),
            roll: Table1::new(&f.beta_deg, &f.roll_over_q_m3),
            yaw: Table1::new(&f.beta_deg, &f.yaw_over_q_m3),
            dlift: Table1::new(&f.beta_deg, &f.lift_increment_over_q_m2),
            ddrag: Table1::new(&f.abs_beta_deg, &f.drag_increment_over_q_m2),
            dpitch: Table1::new(&f.abs_beta_deg, &f.pitch_increment_over_q_m3),
            stab_pos: v3(a.stabilator.position_m),
            stab_area: a.stabilator.area_m2,
            stab_cl: Table1::new(&a.stabilator.angle_deg, &a.stabilator.cl),
            stab_cd: Table1::new(&a.stabilator.angle_deg, &a.stabilator.cd),
            sched: a.stabilator.schedule.clone(),
            fin_pos: v3(a.fin.position_m),
            fin_area: a.fin.area_m2,
            fin_cl: Table1::new(&a.fin.angle_deg, &a.fin.cl),
            fin_cd: Table1::new(&a.fin.angle_deg, &a.fin.cd),
            q_stab: Table1::new(&i.qratio_stab_vs_alpha.x_deg, &i.qratio_stab_vs_alpha.value),
            q_fin: Table1::new(&i.qratio_fin_vs_beta.x_deg, &i.qratio_fin_vs_beta.value),
            downwash: Table1::new(&i.downwash_stab_deg_vs_alpha.x_deg, &i.downwash_stab_deg_vs_alpha.value),
            sidewash: Table1::new(&i.sidewash_fin_deg_vs_beta.x_deg, &i.sidewash_fin_deg_vs_beta.value),
            wash_fus: WashFactor::new(&i.fuselage_normal_wash),
            wash_stab: WashFactor::new(&i.stab_normal_wash),
        }
    }

    /// Stabilator incidence, rad, trailing edge down positive (GenHel schedule, docs/model.md §7):
    /// `i = clamp(42 + C(V, coll) + V_s(V) + 0.16 q − 0.0433 min(V − 30, 30) clamp(a_y/g, ±0.13), −8, 39)` deg.
    pub fn stabilator_incidence(&self, veq_kt: f64, collective_pct: f64, q_deg_s: f64, ay_g: f64) -> f64 {
        let s = &self.sched;
        let coll_sched = -(veq_kt - s.coll_v_start_kt).clamp(0.0, s.coll_v_span_kt)
            * (s.coll_gain * ((70.0 - collective_pct).clamp(0.0, 20.0) + (50.0 - collective_pct).clamp(0.0, 50.0))
                + s.coll_offset);
        let v_sched = s.v_gain_deg_per_kt * (veq_kt - s.v_break_kt).clamp(0.0, s.v_span_kt);
        let lat = s.ay_gain * (veq_kt - 30.0).min(30.0) * ay_g.clamp(-0.13, 0.13);
        (s.base_deg + coll_sched + v_sched + s.q_gain_deg_per_deg_s * q_deg_s + lat)
            .clamp(s.min_deg, s.max_deg)
            .to_radians()
    }

    /// Loads of fuselage, stabilator and fin (docs/model.md §7). `v_air`: CG velocity relative to the
    /// air, body axes; `rates`: p, q, r; `veq_kt`: equivalent airspeed for the schedule.
    pub fn loads(
        &self,
        v_air: &Vector3<f64>,
        rates: &Vector3<f64>,
        density: f64,
        wash: &RotorWash,
        collective_pct: f64,
        veq_kt: f64,
    ) -> AirframeLoads {
        let mut force = Vector3::zeros();
        let mut moment = Vector3::zeros();
        let deg = 180.0 / std::f64::consts::PI;
        // --- fuselage, at its reference point, in the rotor wash
        let k_f = self.wash_fus.eval(wash.a1f_deg, wash.skew_deg);
        let vf = v_air + rates.cross(&self.ref_point) + wash.shaft_up * (k_f * wash.v_induced);
        let q_f = 0.5 * density * vf.norm_squared();
        if q_f > 1e-9 {
            let alpha = vf.z.atan2(vf.x.abs()) * deg;
            let beta = vf.y.atan2((vf.x * vf.x + vf.z * vf.z).sqrt()) * deg;
            let drag = q_f * (self.drag.eval(alpha) + self.ddrag.eval(beta.abs()));
            let lift = q_f * (self.lift.eval(alpha) + self.dlift.eval(beta));
            let side = q_f * self.side.eval(beta);
            let vhat = vf / vf.norm();
            let lxz = (vf.x * vf.x + vf.z * vf.z).sqrt().max(1e-9);
            let lift_dir = Vector3::new(vf.z / lxz, 0.0, -vf.x / lxz);
            let f = -vhat * drag + lift_dir * lift + Vector3::new(0.0, side, 0.0);
            force += f;
            moment += self.ref_point.cross(&f)
                + Vector3::new(
                    q_f * self.roll.eval(beta),
                    q_f * (self.pitch.eval(alpha) + self.dpitch.eval(beta.abs())),
                    q_f * self.yaw.eval(beta),
                );
        }
        // --- stabilator, in the fuselage's and the rotor's downwash
        // GenHel's α of the interference tables, atan2(w, |u|): atan2(w, u) jumps by 180° where u
        // changes sign at w = 0, the hover itself (the stabilator's dynamic-pressure ratio jumped
        // from 0.76 to 1.0 between u = ±0.01 m/s)
        let alpha_fus = v_air.z.atan2(v_air.x.abs()) * deg;
        let k_s = self.wash_stab.eval(wash.a1f_deg, wash.skew_deg);
        let vs = v_air + rates.cross(&self.stab_pos) + wash.shaft_up * (k_s * wash.v_induced);
        let q_s = 0.5 * density * vs.norm_squared() * self.q_stab.eval(alpha_fus);
        let incidence = self.stabilator_incidence(veq_kt, collective_pct, rates.y * deg, 0.0);
        if q_s > 1e-9 {
            let alpha = vs.z.atan2(vs.x) * deg - self.downwash.eval(alpha_fus) + incidence * deg;
            let lxz = (vs.x * vs.x + vs.z * vs.z).sqrt().max(1e-9);
            let along = Vector3::new(-vs.x / lxz, 0.0, -vs.z / lxz);
            let up = Vector3::new(vs.z / lxz, 0.0, -vs.x / lxz);
            let f = (up * self.stab_cl.eval(alpha) + along * self.stab_cd.eval(alpha)) * (q_s * self.stab_area);
            force += f;
            moment += self.stab_pos.cross(&f);
        }
        // --- fin: side force −q S C_L(β_fin) (C_L > 0 pushes the tail to the left)
        let vfin = v_air + rates.cross(&self.fin_pos);
        let beta_body = v_air.y.atan2((v_air.x * v_air.x + v_air.z * v_air.z).sqrt()) * deg;
        let q_v = 0.5 * density * vfin.norm_squared() * self.q_fin.eval(beta_body);
        if q_v > 1e-9 {
            let lxy = (vfin.x * vfin.x + vfin.y * vfin.y).sqrt().max(1e-9);
            let beta = vfin.y.atan2(vfin.x.abs().max(1e-9)) * deg + self.sidewash.eval(beta_body);
            let along = Vector3::new(-vfin.x / lxy, -vfin.y / lxy, 0.0);
            let f = (Vector3::new(0.0, -self.fin_cl.eval(beta), 0.0) + along * self.fin_cd.eval(beta))
                * (q_v * self.fin_area);
            force += f;
            moment += self.fin_pos.cross(&f);
        }
        AirframeLoads { force, moment, stab_incidence: incidence }
    }
}

//! The helicopter: rigid 6-DOF fuselage, main rotor with the blade's first flap mode, dynamic
//! inflow, tail rotor, airframe aerodynamics, ISA and wind (docs/model.md §1-9). `Ẋ = f(X, U, t)`.
//!
//! ## State vector (SI)
//! | index | states |
//! |---|---|
//! | 0-2 | body velocity u, v, w relative to the earth, m/s |
//! | 3-5 | body rates p, q, r, rad/s |
//! | 6-8 | Euler angles φ, θ, ψ (ZYX), rad |
//! | 9-11 | NED position north, east, down, m |
//! | 12-14 | main-rotor Pitt-Peters inflow λ0, λ1s, λ1c |
//! | 15 | tail-rotor uniform inflow λ0T |
//! | 16-18 | main-rotor multi-blade flap coordinates q0, q1c, q1s (equivalent angles, rad) |
//! | 19-21 | tail-rotor multi-blade flap coordinates |
//! | 22-27 | their rates, same order |
//!
//! The first 16 are the "slow" states that the adaptive Runge-Kutta pair of a staggered scheme
//! integrates (Dormand-Prince for `integrator = 0`, Bogacki-Shampine for `integrator = 2`);
//! 16-27 are the blade modal system that Newmark integrates (docs/model.md §11).

use crate::physics::aircraft::Aircraft;
use crate::physics::airfoil::Airfoil;
use crate::physics::atmosphere::{isa, Air, WindShear, G0};
use crate::physics::blade::{self, BladeStructure, FlapMode};
use crate::physics::controls::{blade_angles, BladeAngles, Sticks};
use crate::physics::fuselage::{Airframe, AirframeLoads, RotorWash};
use crate::physics::rotor::{PitchInput, Rotor, RotorKinematics, RotorLoads, RotorSpec};
use crate::physics::tables::Table1;
use crate::vocabulary::{ModelError, Parameters};
use nalgebra::{Matrix3, Vector3};

pub const N_STATES: usize = 28;
pub const N_SLOW: usize = 16;
pub const N_BLADE: usize = 6;
pub type StateVec = [f64; N_STATES];

/// Indices into the state vector.
pub mod ix {
    pub const U: usize = 0;
    pub const P: usize = 3;
    pub const PHI: usize = 6;
    pub const POS: usize = 9;
    pub const LAM: usize = 12;
    pub const LAM_T: usize = 15;
    pub const FLAP: usize = 16;
    pub const FLAP_T: usize = 19;
    pub const FLAP_D: usize = 22;
    pub const FLAP_TD: usize = 25;
}

/// Span segments and azimuth stations of the tail rotor (fixed; its loads matter less).
pub const TAIL_NR: usize = 6;
pub const TAIL_NW: usize = 8;

/// All the fixed parts of the model, built once from the aircraft data and the parameters.
#[derive(Debug, Clone)]
pub struct Helicopter {
    pub main: Rotor,
    pub tail: Rotor,
    pub airframe: Airframe,
    pub mass: f64,
    pub inertia: Matrix3<f64>,
    pub inertia_inv: Matrix3<f64>,
    pub rigging: crate::physics::aircraft::RiggingData,
    pub fin_blockage: f64,
    pub shear: WindShear,
}

/// What the two rotors are called with at a state (see [`Helicopter::rotor_inputs`]).
#[derive(Debug, Clone, Copy)]
pub struct RotorInputs {
    pub main: RotorKinematics,
    pub main_pitch: PitchInput,
    pub tail: RotorKinematics,
    pub tail_pitch: PitchInput,
    pub angles: BladeAngles,
    pub air: Air,
    /// Body-axes velocity relative to the air, m/s.
    pub v_air: Vector3<f64>,
    /// Gravity in body axes, m/s².
    pub g_b: Vector3<f64>,
    /// Body-to-NED rotation.
    pub c_bn: Matrix3<f64>,
}

/// The rotors' part of one evaluation (see [`Helicopter::rotor_part`]).
struct RotorPart {
    main: RotorLoads,
    tail: RotorLoads,
    angles: BladeAngles,
    air: Air,
    v_air: Vector3<f64>,
    g_b: Vector3<f64>,
    c_bn: Matrix3<f64>,
}

/// Everything one evaluation of the model gives: the derivative and the loads behind it.
#[derive(Debug, Clone, Copy)]
pub struct Eval {
    pub dx: StateVec,
    pub main: RotorLoads,
    pub tail: RotorLoads,
    pub airframe: AirframeLoads,
    pub angles: BladeAngles,
    /// Main-rotor hub force and moment about the CG, body axes.
    pub main_force_body: Vector3<f64>,
    pub main_moment_body: Vector3<f64>,
    /// The main-rotor hub moment about the hub (body axes).
    pub main_hub_moment_body: Vector3<f64>,
    pub airspeed: f64,
    pub density: f64,
}

/// Blade structure of the aircraft file in the blade module's form.
pub fn blade_structure(a: &Aircraft) -> BladeStructure {
    BladeStructure {
        r_m: a.blade_structure.r_m.clone(),
        mass_per_length: a.blade_structure.mass_per_length_kg_per_m.clone(),
        ei_flap: a.blade_structure.ei_flap_n_m2.clone(),
    }
}

impl Helicopter {
    /// Build the model (docs/model.md §3-9): blade mode (elastic FE beam scaled to `blade_frequency`,
    /// or the articulated rigid blade), rotors, airframe.
    pub fn new(p: &Parameters, a: &Aircraft) -> Result<Helicopter, ModelError> {
        p.validate()?;
        let mr = &a.main_rotor;
        let omega = p.rotor_speed;
        let bs = blade_structure(a);
        let mode: FlapMode = if p.elastic_blade {
            blade::elastic_mode(&bs, omega, p.blade_frequency, blade::DEFAULT_ELEMENTS).map_err(|e| match e {
                blade::BladeError::BelowFloor { requested, floor } => ModelError::Combination(format!(
                    "parameters `blade_frequency` = {requested} rad/s and `rotor_speed` = {omega} rad/s: the \
                     elastic blade's first flap frequency must be at least {min} rad/s at this rotor speed \
                     (the floor of the clamped blade, EI -> 0, {floor:.4} rad/s = {ratio:.4} rotor_speed, plus \
                     0.1 %); raise blade_frequency, lower rotor_speed or set elastic_blade = false",
                    min = floor * (1.0 + 1e-3),
                    ratio = floor / omega,
                )),
                other => ModelError::Blade(other.to_string()),
            })?
        } else {
            blade::rigid_mode(
                mr.hinge_offset_m,
                mr.radius_m,
                omega,
                mr.rigid_blade.s_beta_kg_m,
                mr.rigid_blade.i_beta_kg_m2,
                mr.rigid_blade.spring_n_m_per_rad,
            )
        };
        let i_rr: f64 =
            bs.r_m.windows(2).zip(&bs.mass_per_length).map(|(w, m)| m * (w[1].powi(3) - w[0].powi(3)) / 3.0).sum();
        let tilt = mr.shaft_forward_tilt_rad;
        let twist = Table1::new(&mr.twist_r_over_r, &mr.twist_deg);
        let twist_fn = move |a: f64, b: f64| twist.average(a, b).to_radians();
        let v3 = |q: [f64; 3]| Vector3::new(q[0], q[1], q[2]);
        let main = Rotor::new(RotorSpec {
            blades: mr.blades,
            radius: mr.radius_m,
            chord: mr.chord_m,
            omega,
            hub: v3(mr.position_m),
            x_axis: Vector3::new(-tilt.cos(), 0.0, -tilt.sin()),
            z_axis: Vector3::new(tilt.sin(), 0.0, -tilt.cos()),
            det: if mr.rotation == "cw_from_above" { -1.0 } else { 1.0 },
            root_cutout: mr.root_cutout_m,
            tip_loss: mr.tip_loss_b,
            twist: &twist_fn,
            delta3: mr.delta3_deg.to_radians(),
            swash_phase: mr.swashplate_phase_deg.to_radians(),
            uniform_inflow: false,
            mode,
            damping_ratio: mr.structural_damping_ratio,
            i_rr,
            airfoil: Airfoil::from_tables(&a.airfoil).map_err(ModelError::Aircraft)?,
            nr: p.nr as usize,
            nw: p.nw as usize,
        });
        let tr = &a.tail_rotor;
        let cant = tr.cant_deg.to_radians();
        let tw = tr.twist_deg_per_span.to_radians();
        let tail_twist = move |a: f64, b: f64| tw * (0.5 * (a + b) - 0.75);
        let tail_mode = blade::rigid_mode(
            tr.hinge_offset_m,
            tr.radius_m,
            tr.rotor_speed_rad_s,
            tr.rigid_blade.s_beta_kg_m,
            tr.rigid_blade.i_beta_kg_m2,
            tr.rigid_blade.spring_n_m_per_rad,
        );
        let tail = Rotor::new(RotorSpec {
            blades: tr.blades,
            radius: tr.radius_m,
            chord: tr.chord_m,
            omega: tr.rotor_speed_rad_s,
            hub: v3(tr.position_m),
            x_axis: Vector3::new(-1.0, 0.0, 0.0),
            z_axis: Vector3::new(0.0, cant.cos(), -cant.sin()),
            det: 1.0,
            root_cutout: tr.root_cutout_m,
            tip_loss: tr.tip_loss_b,
            twist: &tail_twist,
            delta3: tr.delta3_deg.to_radians(),
            swash_phase: 0.0,
            uniform_inflow: true,
            mode: tail_mode,
            damping_ratio: 0.0,
            i_rr: tr.rigid_blade.i_beta_kg_m2,
            airfoil: Airfoil::tail_linear(a),
            nr: TAIL_NR,
            nw: TAIL_NW,
        });
        let i = &a.mass.inertia_kg_m2;
        let inertia = Matrix3::new(i.ixx, 0.0, -i.ixz, 0.0, i.iyy, 0.0, -i.ixz, 0.0, i.izz);
        Ok(Helicopter {
            main,
            tail,
            airframe: Airframe::new(a),
            mass: p.mass,
            inertia,
            inertia_inv: inertia.try_inverse().ok_or(ModelError::Aircraft("inertia tensor is singular".into()))?,
            rigging: a.rigging.clone(),
            fin_blockage: tr.fin_blockage,
            shear: WindShear {
                w20: p.wind_shear_w20,
                z0: p.wind_shear_z0,
                start_time: p.wind_shear_start_time,
                from_heading: p.initial_heading,
            },
        })
    }

    /// Body-to-NED rotation matrix from the Euler angles (ZYX).
    pub fn body_to_ned(phi: f64, theta: f64, psi: f64) -> Matrix3<f64> {
        let (sf, cf) = phi.sin_cos();
        let (st, ct) = theta.sin_cos();
        let (sp, cp) = psi.sin_cos();
        Matrix3::new(
            ct * cp,
            sf * st * cp - cf * sp,
            cf * st * cp + sf * sp,
            ct * sp,
            sf * st * sp + cf * cp,
            cf * st * sp - sf * cp,
            -st,
            sf * ct,
            cf * ct,
        )
    }

    /// The total wind (NED, m/s) at time t and altitude h: built-in shear plus the external wind.
    pub fn wind(&self, t: f64, altitude: f64, external: &Vector3<f64>) -> Vector3<f64> {
        self.shear.wind_ned(self.shear_on(t), altitude) + external
    }

    /// Whether the built-in shear blows at time t (it starts at `wind_shear_start_time`).
    pub fn shear_on(&self, t: f64) -> bool {
        t >= self.shear.start_time
    }

    /// `Ẋ = f(X, U, t)` with the loads behind it (docs/model.md §2-9). `sticks` in percent,
    /// `wind_ext` NED m/s added to the built-in shear.
    pub fn eval(&self, t: f64, x: &StateVec, sticks: &Sticks, wind_ext: &Vector3<f64>) -> Eval {
        self.eval_shear(t, x, sticks, wind_ext, self.shear_on(t))
    }

    /// [`Helicopter::eval`] with the built-in shear switched explicitly (the integrators
    /// stop at its onset and treat it as a discontinuity).
    pub fn eval_shear(&self, t: f64, x: &StateVec, sticks: &Sticks, wind_ext: &Vector3<f64>, shear: bool) -> Eval {
        let _ = t; // the time enters through the shear switch (and the inputs, held per step)
        let RotorPart { main, tail, angles, air, v_air, g_b, c_bn } = self.rotor_part(x, sticks, wind_ext, shear);
        let vb = Vector3::new(x[0], x[1], x[2]);
        let rates = Vector3::new(x[3], x[4], x[5]);
        let (phi, theta) = (x[6], x[7]);
        let (fm, mm) = self.main.body_loads(&main);
        let (ft, mt) = self.tail.body_loads(&tail);
        let (ft, mt) = (ft * self.fin_blockage, mt * self.fin_blockage);

        let wash = RotorWash {
            v_induced: x[ix::LAM] * self.main.tip_speed(),
            skew_deg: main.skew.to_degrees(),
            a1f_deg: -(self.main.dphi_tip * x[ix::FLAP + 1]).to_degrees(),
            shaft_up: self.main.frame.row(2).transpose(),
        };
        let airspeed = v_air.norm();
        let veq_kt = airspeed * (air.density / 1.225).sqrt() / 0.514444;
        let af = self.airframe.loads(&v_air, &rates, air.density, &wash, sticks.collective, veq_kt);

        let force = fm + ft + af.force;
        let moment = mm + mt + af.moment;
        let mut dx = [0.0; N_STATES];
        let acc = force / self.mass + g_b - rates.cross(&vb);
        let wdot = self.inertia_inv * (moment - rates.cross(&(self.inertia * rates)));
        dx[0] = acc.x;
        dx[1] = acc.y;
        dx[2] = acc.z;
        dx[3] = wdot.x;
        dx[4] = wdot.y;
        dx[5] = wdot.z;
        let (sf, cf) = phi.sin_cos();
        let (tt, ct) = (theta.tan(), theta.cos());
        dx[6] = rates.x + (rates.y * sf + rates.z * cf) * tt;
        dx[7] = rates.y * cf - rates.z * sf;
        dx[8] = (rates.y * sf + rates.z * cf) / ct;
        let vn = c_bn * vb;
        dx[9] = vn.x;
        dx[10] = vn.y;
        dx[11] = vn.z;
        dx[ix::LAM..ix::LAM + 3].copy_from_slice(&main.lambda_rate);
        dx[ix::LAM_T] = tail.lambda_rate[0];
        dx[ix::FLAP..ix::FLAP + 3].copy_from_slice(&x[ix::FLAP_D..ix::FLAP_D + 3]);
        dx[ix::FLAP_T..ix::FLAP_T + 3].copy_from_slice(&x[ix::FLAP_TD..ix::FLAP_TD + 3]);
        dx[ix::FLAP_D..ix::FLAP_D + 3].copy_from_slice(&main.q_acc);
        dx[ix::FLAP_TD..ix::FLAP_TD + 3].copy_from_slice(&tail.q_acc);
        Eval {
            dx,
            main,
            tail,
            airframe: af,
            angles,
            main_force_body: fm,
            main_moment_body: mm,
            main_hub_moment_body: self.main.frame.transpose() * main.moment * self.main.det,
            airspeed,
            density: air.density,
        }
    }

    /// What both rotors are called with at a state: the air data (ISA and wind, docs/model.md §8),
    /// the kinematics of each hub in its rotor frame (§2, §4), the blade angles from the sticks (§9).
    pub fn rotor_inputs(&self, x: &StateVec, sticks: &Sticks, wind_ext: &Vector3<f64>, shear: bool) -> RotorInputs {
        let vb = Vector3::new(x[0], x[1], x[2]);
        let rates = Vector3::new(x[3], x[4], x[5]);
        let (phi, theta, psi) = (x[6], x[7], x[8]);
        let altitude = -x[11];
        let c_bn = Self::body_to_ned(phi, theta, psi);
        let air = isa(altitude);
        let wind_b = c_bn.transpose() * (self.shear.wind_ned(shear, altitude) + wind_ext);
        let v_air = vb - wind_b;
        let g_b = Vector3::new(-theta.sin(), phi.sin() * theta.cos(), phi.cos() * theta.cos()) * G0;
        let angles = blade_angles(&self.rigging, sticks);
        let kin = |rotor: &Rotor| RotorKinematics {
            v_hub: rotor.to_rotor(&(v_air + rates.cross(&rotor.hub))),
            omega_body: rotor.to_rotor_pseudo(&rates),
            gravity: rotor.to_rotor(&g_b),
            density: air.density,
            speed_of_sound: air.speed_of_sound,
        };
        RotorInputs {
            main: kin(&self.main),
            main_pitch: PitchInput { theta0: angles.theta0, a1c: angles.a1c, b1c: angles.b1c },
            tail: kin(&self.tail),
            tail_pitch: PitchInput { theta0: angles.theta0_tail, a1c: 0.0, b1c: 0.0 },
            angles,
            air,
            v_air,
            g_b,
            c_bn,
        }
    }

    /// Both rotors' loads at a state: everything of [`Helicopter::eval_shear`] that the blade
    /// modes' loads depend on.
    fn rotor_part(&self, x: &StateVec, sticks: &Sticks, wind_ext: &Vector3<f64>, shear: bool) -> RotorPart {
        let r = self.rotor_inputs(x, sticks, wind_ext, shear);
        let main = self.main.loads(
            &r.main,
            &r.main_pitch,
            &x[ix::FLAP..ix::FLAP + 3],
            &x[ix::FLAP_D..ix::FLAP_D + 3],
            &x[ix::LAM..ix::LAM + 3],
        );
        let lam_t = [x[ix::LAM_T], 0.0, 0.0];
        let tail = self.tail.loads(
            &r.tail,
            &r.tail_pitch,
            &x[ix::FLAP_T..ix::FLAP_T + 3],
            &x[ix::FLAP_TD..ix::FLAP_TD + 3],
            &lam_t,
        );
        RotorPart { main, tail, angles: r.angles, air: r.air, v_air: r.v_air, g_b: r.g_b, c_bn: r.c_bn }
    }

    /// The generalized flap forces of both rotors at a state, as [`Helicopter::blade_loads`] of
    /// [`Helicopter::eval_shear`] gives them, without the airframe and the rigid-body equations
    /// (the Newmark system's load evaluations, docs/model.md §11).
    pub fn blade_loads_at(
        &self,
        x: &StateVec,
        sticks: &Sticks,
        wind_ext: &Vector3<f64>,
        shear: bool,
    ) -> [f64; N_BLADE] {
        let r = self.rotor_part(x, sticks, wind_ext, shear);
        let mut q = [0.0; N_BLADE];
        q[..3].copy_from_slice(&r.main.q_modal);
        q[3..].copy_from_slice(&r.tail.q_modal);
        q
    }

    /// Generalized flap forces of both rotors (Q of main then tail), the load of the Newmark
    /// system `M z̈ + C ż + K z = Q(z, ż)` (docs/model.md §3, §11).
    pub fn blade_loads(e: &Eval) -> [f64; N_BLADE] {
        let mut q = [0.0; N_BLADE];
        q[..3].copy_from_slice(&e.main.q_modal);
        q[3..].copy_from_slice(&e.tail.q_modal);
        q
    }

    /// Block-diagonal `M, C, K` (row-major 6×6) of the two rotors' multi-blade flap equations.
    pub fn blade_matrices(&self) -> ([f64; 36], [f64; 36], [f64; 36]) {
        let mut out = ([0.0; 36], [0.0; 36], [0.0; 36]);
        for (b, rotor) in [(0usize, &self.main), (3, &self.tail)] {
            let (m, c, k) = rotor.mbc_matrices();
            for i in 0..3 {
                for j in 0..3 {
                    out.0[(b + i) * 6 + b + j] = m[i * 3 + j];
                    out.1[(b + i) * 6 + b + j] = c[i * 3 + j];
                    out.2[(b + i) * 6 + b + j] = k[i * 3 + j];
                }
            }
        }
        out
    }
}

//! The helicopter: rigid 6-DOF fuselage, main rotor with the blade's first flap mode, dynamic
//! inflow, tail rotor, airframe aerodynamics, ISA and wind (docs/model.md §1-9). `Ẋ = f(X, U, t)`.
//!
//! The body accelerations and the flap accelerations of both rotors are solved together as one
//! linear system `M(q) ẍ = g(x)` at every evaluation (12 unknowns: u̇, v̇, ẇ, ṗ, q̇, ṙ and the six
//! q̈; docs/model.md §7): the airframe's mass and inertia plus each rotor's generalized mass
//! ([`Rotor::mass_matrix`]) mapped to the body's accelerations through its hub, so that the
//! hub's linear and angular acceleration act on the flap modes (S0, S1 terms) and the blades'
//! d'Alembert loads act on the airframe. The body origin is the CG of the airframe without the
//! main-rotor blades (GenHel's rigid body); the blades' mass and inertia are counted in the
//! rotors only.
//!
//! ## State vector (SI)
//! | index | states |
//! |---|---|
//! | 0-2 | body velocity u, v, w of the body origin (the rigid airframe's CG) relative to the earth, m/s |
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
use crate::vocabulary::units::KNOT;
use crate::vocabulary::{ModelError, Parameters};
use nalgebra::{Matrix3, SMatrix, SVector, Vector3};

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

/// Unknowns of the coupled acceleration system: body (6), main-rotor flap (3), tail-rotor flap (3).
const N_COUPLED: usize = 12;

/// GenHel's fin blockage of the tail-rotor thrust: `hover` below `blend_speed`,
/// `hover + (forward − hover)(V/V_blend)²` up to it, `forward` beyond, V from the body's
/// air-relative u and w (docs/model.md §4).
#[derive(Debug, Clone, Copy)]
pub struct FinBlockage {
    pub hover: f64,
    pub forward: f64,
    /// m/s.
    pub blend_speed: f64,
}

impl FinBlockage {
    /// The factor on the tail rotor's aerodynamic force at the body air velocity `v_air`.
    pub fn factor(&self, v_air: &Vector3<f64>) -> f64 {
        let v = v_air.x.hypot(v_air.z);
        if v >= self.blend_speed {
            self.forward
        } else {
            self.hover + (self.forward - self.hover) * (v / self.blend_speed).powi(2)
        }
    }
}

/// All the fixed parts of the model, built once from the aircraft data and the parameters.
#[derive(Debug, Clone)]
pub struct Helicopter {
    pub main: Rotor,
    pub tail: Rotor,
    pub airframe: Airframe,
    /// Gross mass, blades included, kg.
    pub mass: f64,
    /// The rigid airframe's mass: the gross mass less the blades whose mass the rotors carry
    /// (the main rotor's for the UH-60A), kg.
    pub airframe_mass: f64,
    /// The rigid airframe's inertia tensor about the body origin (its CG), body axes, kg m².
    pub inertia: Matrix3<f64>,
    pub rigging: crate::physics::aircraft::RiggingData,
    /// Added to the rigging's tail-rotor collective (GenHel's BIASTR), rad.
    pub tail_pitch_bias: f64,
    pub fin_blockage: FinBlockage,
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
    /// Main-rotor hub force on the airframe (aerodynamic, and the blades' inertia and weight)
    /// and its moment about the body origin, body axes.
    pub main_force_body: Vector3<f64>,
    pub main_moment_body: Vector3<f64>,
    /// The main-rotor hub moment about the hub (body axes).
    pub main_hub_moment_body: Vector3<f64>,
    pub airspeed: f64,
    pub density: f64,
}

/// A rigid blade's mass and inertia about the rotor centre from its data (mass, Sβ and Iβ
/// about the hinge at `e`): `(m_b, Iβ + 2e Sβ + e² m_b)`.
fn rigid_blade_mass(b: &crate::physics::aircraft::RigidBladeData, e: f64) -> (f64, f64) {
    (b.mass_kg, b.i_beta_kg_m2 + 2.0 * e * b.s_beta_kg_m + e * e * b.mass_kg)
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
        // the blade's mass and inertia about the rotor centre: from the distribution for the
        // elastic blade (consistent with its modal integrals), from the rigid blade's data
        // (m_b, Sβ, Iβ about the hinge) for the articulated one
        let (blade_mass, i_rr) = if p.elastic_blade {
            let integral = |k: i32| -> f64 {
                bs.r_m
                    .windows(2)
                    .zip(&bs.mass_per_length)
                    .map(|(w, m)| m * (w[1].powi(k + 1) - w[0].powi(k + 1)) / (k + 1) as f64)
                    .sum()
            };
            (integral(0), integral(2))
        } else {
            rigid_blade_mass(&mr.rigid_blade, mr.hinge_offset_m)
        };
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
            blade_mass,
            mass_in_airframe: mr.blade_mass_in_airframe,
            airfoil: Airfoil::from_tables(&a.airfoil).map_err(ModelError::Aircraft)?,
            nr: p.nr as usize,
            nw: p.nw as usize,
        });
        let tr = &a.tail_rotor;
        let cant = tr.cant_deg.to_radians();
        let tw = tr.twist_deg_per_span.to_radians();
        // GenHel's (Bailey) tail rotor: linear twist from the root, the collective at the root
        let tail_twist = move |a: f64, b: f64| tw * 0.5 * (a + b);
        let tail_mode = blade::rigid_mode(
            tr.hinge_offset_m,
            tr.radius_m,
            tr.rotor_speed_rad_s,
            tr.rigid_blade.s_beta_kg_m,
            tr.rigid_blade.i_beta_kg_m2,
            tr.rigid_blade.spring_n_m_per_rad,
        );
        let tail_mass = rigid_blade_mass(&tr.rigid_blade, tr.hinge_offset_m);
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
            i_rr: tail_mass.1,
            blade_mass: tail_mass.0,
            mass_in_airframe: tr.blade_mass_in_airframe,
            airfoil: Airfoil::tail_linear(a),
            nr: TAIL_NR,
            nw: TAIL_NW,
        });
        let i = &a.mass.inertia_kg_m2;
        let inertia = Matrix3::new(i.ixx, 0.0, -i.ixz, 0.0, i.iyy, 0.0, -i.ixz, 0.0, i.izz);
        if inertia.cholesky().is_none() {
            return Err(ModelError::Aircraft("mass.inertia_kg_m2: the inertia tensor is not positive definite".into()));
        }
        let carried = |r: &Rotor| if r.mass_in_airframe { 0.0 } else { r.blades as f64 * r.blade_mass };
        let airframe_mass = p.mass - carried(&main) - carried(&tail);
        if !(airframe_mass > 0.0) {
            return Err(ModelError::Aircraft(format!(
                "mass {} kg does not exceed the rotor blades' {} kg",
                p.mass,
                p.mass - airframe_mass
            )));
        }
        let fb = &tr.fin_blockage;
        Ok(Helicopter {
            main,
            tail,
            airframe: Airframe::new(a),
            mass: p.mass,
            airframe_mass,
            inertia,
            rigging: a.rigging.clone(),
            tail_pitch_bias: tr.pitch_bias_deg.to_radians(),
            fin_blockage: FinBlockage {
                hover: fb.hover,
                forward: fb.forward_flight,
                blend_speed: fb.blend_speed_kt * KNOT,
            },
            shear: WindShear {
                w20: p.wind_shear_w20,
                z0: p.wind_shear_z0,
                start_time: p.wind_shear_start_time,
                from_heading: p.initial_heading,
            },
        })
    }

    /// The aircraft's centre of mass relative to the body origin (the rigid airframe's CG),
    /// body axes, m: the rotors' blades that the airframe does not carry at their hubs
    /// (undeflected), docs/model.md §7.
    pub fn centre_of_mass(&self) -> Vector3<f64> {
        let mut first = Vector3::zeros();
        for r in [&self.main, &self.tail] {
            if !r.mass_in_airframe {
                first += r.hub * (r.blades as f64 * r.blade_mass);
            }
        }
        first / self.mass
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
        let RotorPart { mut main, mut tail, angles, air, v_air, g_b, c_bn } =
            self.rotor_part(x, sticks, wind_ext, shear);
        let vb = Vector3::new(x[0], x[1], x[2]);
        let rates = Vector3::new(x[3], x[4], x[5]);
        let (phi, theta) = (x[6], x[7]);
        // the fin blocks part of the tail rotor's thrust (its aerodynamic force)
        tail.aero_force *= self.fin_blockage.factor(&v_air);

        let wash = RotorWash {
            v_induced: x[ix::LAM] * self.main.tip_speed(),
            skew_deg: main.skew.to_degrees(),
            a1f_deg: -(self.main.dphi_tip * x[ix::FLAP + 1]).to_degrees(),
            shaft_up: self.main.frame.row(2).transpose(),
        };
        let airspeed = v_air.norm();
        let veq_kt = airspeed * (air.density / 1.225).sqrt() / KNOT;
        let af = self.airframe.loads(&v_air, &rates, air.density, &wash, sticks.collective, veq_kt);

        // the coupled accelerations (docs/model.md §7): airframe rows, then each rotor's
        // generalized mass and known loads mapped through its hub
        let mut m = SMatrix::<f64, N_COUPLED, N_COUPLED>::zeros();
        let mut g = SVector::<f64, N_COUPLED>::zeros();
        m.fixed_view_mut::<3, 3>(0, 0).copy_from(&(Matrix3::identity() * self.airframe_mass));
        m.fixed_view_mut::<3, 3>(3, 3).copy_from(&self.inertia);
        g.fixed_rows_mut::<3>(0).copy_from(&(af.force + (g_b - rates.cross(&vb)) * self.airframe_mass));
        g.fixed_rows_mut::<3>(3).copy_from(&(af.moment - rates.cross(&(self.inertia * rates))));
        let flap = |i: usize| &x[i..i + 3];
        for (rotor, loads, off, q) in [(&self.main, &main, 6, ix::FLAP), (&self.tail, &tail, 9, ix::FLAP_T)] {
            let mr = rotor.mass_matrix(flap(q));
            let known = rotor.known_loads(loads);
            let tm = &rotor.hub_map;
            let m_yy = mr.fixed_view::<6, 6>(0, 0);
            let m_yq = mr.fixed_view::<6, 3>(0, 6);
            let tt_myq = tm.transpose() * m_yq;
            let mut body = m.fixed_view_mut::<6, 6>(0, 0);
            body += tm.transpose() * m_yy * tm;
            m.fixed_view_mut::<6, 3>(0, off).copy_from(&tt_myq);
            m.fixed_view_mut::<3, 6>(off, 0).copy_from(&tt_myq.transpose());
            m.fixed_view_mut::<3, 3>(off, off).copy_from(&mr.fixed_view::<3, 3>(6, 6));
            let mut gb = g.fixed_rows_mut::<6>(0);
            gb += tm.transpose() * known.fixed_rows::<6>(0);
            g.fixed_rows_mut::<3>(off).copy_from(&known.fixed_rows::<3>(6));
        }
        // the generalized mass is symmetric positive definite for any physical data; a
        // non-finite state makes every derivative NaN (the integrators refuse it)
        let acc = match m.cholesky() {
            Some(c) => c.solve(&g),
            None => SVector::<f64, N_COUPLED>::repeat(f64::NAN),
        };
        let body_acc = acc.fixed_rows::<6>(0).into_owned();
        for (rotor, loads, off, q) in [(&self.main, &mut main, 6, ix::FLAP), (&self.tail, &mut tail, 9, ix::FLAP_T)] {
            let y = rotor.hub_map * body_acc;
            let qdd = [acc[off], acc[off + 1], acc[off + 2]];
            let hub_acc = Vector3::new(y[0], y[1], y[2]);
            let wdot = Vector3::new(y[3], y[4], y[5]);
            rotor.complete(loads, flap(q), flap(q + N_BLADE), &hub_acc, &wdot, &qdd);
        }
        let (fm, mm) = self.main.body_loads(&main);

        let mut dx = [0.0; N_STATES];
        dx[..6].copy_from_slice(body_acc.as_slice());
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
        let mut angles = blade_angles(&self.rigging, sticks);
        angles.theta0_tail += self.tail_pitch_bias;
        let kin = |rotor: &Rotor| RotorKinematics {
            v_hub: rotor.to_rotor(&(v_air + rates.cross(&rotor.hub))),
            omega_body: rotor.to_rotor_pseudo(&rates),
            acc_hub: rotor.to_rotor(&(rates.cross(&(vb + rates.cross(&rotor.hub))) - g_b)),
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

    /// The generalized flap loads of both rotors at a state, as [`Helicopter::blade_loads`] of
    /// [`Helicopter::eval_shear`] gives them (the Newmark system's load evaluations,
    /// docs/model.md §11). The flap accelerations are coupled to the body's, so this is one full
    /// evaluation of the model.
    pub fn blade_loads_at(
        &self,
        x: &StateVec,
        sticks: &Sticks,
        wind_ext: &Vector3<f64>,
        shear: bool,
    ) -> [f64; N_BLADE] {
        Self::blade_loads(&self.eval_shear(0.0, x, sticks, wind_ext, shear))
    }

    /// Generalized flap loads of both rotors (Q of main then tail), the load of the Newmark
    /// system `M z̈ + C ż + K z = Q(z, ż, y)` (docs/model.md §3, §11): `Q = M q̈ + C q̇ + K q` with
    /// the coupled flap accelerations q̈, so that Newmark follows the coupled system.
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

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
//! | 28.. | with N > 1 main-rotor flap modes: modes 2..N's coordinates (q0, q1c, q1s each, 3(N − 1)), then their rates |
//!
//! The first 16 are the "slow" states that the adaptive Runge-Kutta pair of a staggered scheme
//! integrates (Dormand-Prince for `integrator = 0`, Bogacki-Shampine for `integrator = 2`);
//! the rest are the blade modal system that Newmark integrates (docs/model.md §11), whose
//! degrees of freedom are ordered main mode 1, tail, main modes 2..N ([`Layout`]). The model
//! has [`Layout::n_states`] states (28 with one mode, 46 with four); [`StateVec`] holds the
//! most, the unused tail zero.

use crate::physics::aircraft::Aircraft;
use crate::physics::airfoil::Airfoil;
use crate::physics::atmosphere::{isa, Air, WindShear, G0};
use crate::physics::blade::{self, BladeRoot, BladeStructure, FlapMode, MAX_MODES};
use crate::physics::controls::{blade_angles, BladeAngles, Sticks};
use crate::physics::fuselage::{Airframe, AirframeLoads, RotorWash};
use crate::physics::rotor::{PitchInput, Rotor, RotorKinematics, RotorLoads, RotorSpec};
use crate::physics::tables::Table1;
use crate::vocabulary::units::KNOT;
use crate::vocabulary::{ModelError, Parameters};
use nalgebra::{Matrix3, SMatrix, SVector, Vector3};

/// States of the model with one main-rotor flap mode (the layout of [`ix`]).
pub const N_STATES_ONE_MODE: usize = 28;
/// The most states a model has ([`MAX_MODES`] main-rotor modes): the length of [`StateVec`].
pub const N_STATES: usize = N_STATES_ONE_MODE + 6 * (MAX_MODES - 1);
pub const N_SLOW: usize = 16;
/// Blade degrees of freedom with one main-rotor mode (three multi-blade coordinates per rotor).
pub const N_BLADE: usize = 6;
/// The most blade degrees of freedom ([`MAX_MODES`] main-rotor modes and the tail's one).
pub const N_BLADE_MAX: usize = N_BLADE + 3 * (MAX_MODES - 1);
pub type StateVec = [f64; N_STATES];

/// The names of the states of the one-mode model, in the order of the module doc's table.
#[rustfmt::skip]
pub const STATE_NAMES_ONE_MODE: [&str; N_STATES_ONE_MODE] = [
    "u", "v", "w", "p", "q", "r", "phi", "theta", "psi", "north", "east", "down", "lambda0", "lambda1s",
    "lambda1c", "lambda0_tail", "q0", "q1c", "q1s", "q0_tail", "q1c_tail", "q1s_tail", "q0_dot", "q1c_dot",
    "q1s_dot", "q0_tail_dot", "q1c_tail_dot", "q1s_tail_dot",
];

/// Where the states of a model with `modes` main-rotor flap modes are (module doc): the
/// one-mode layout of [`ix`], then modes 2..N's coordinates and their rates.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Layout {
    pub modes: usize,
}

impl Layout {
    /// Number of states.
    pub fn n_states(&self) -> usize {
        N_STATES_ONE_MODE + 6 * (self.modes - 1)
    }
    /// Number of blade degrees of freedom (Newmark's).
    pub fn n_blade(&self) -> usize {
        N_BLADE + 3 * (self.modes - 1)
    }
    /// First state of the main rotor's modes 2..N coordinates.
    pub fn extra(&self) -> usize {
        N_STATES_ONE_MODE
    }
    /// First state of their rates.
    pub fn extra_rates(&self) -> usize {
        N_STATES_ONE_MODE + 3 * (self.modes - 1)
    }
    /// The state of blade degree of freedom `k` (main mode 1, tail, main modes 2..N).
    pub fn blade_q(&self, k: usize) -> usize {
        if k < N_BLADE {
            ix::FLAP + k
        } else {
            self.extra() + k - N_BLADE
        }
    }
    /// The state of blade degree of freedom `k`'s rate.
    pub fn blade_qd(&self, k: usize) -> usize {
        if k < N_BLADE {
            ix::FLAP_D + k
        } else {
            self.extra_rates() + k - N_BLADE
        }
    }
    /// The main rotor's flap coordinates and rates, mode major (q0, q1c, q1s of mode 1, ...).
    pub fn main_flap(&self, x: &[f64]) -> ([f64; 3 * MAX_MODES], [f64; 3 * MAX_MODES]) {
        let (mut q, mut qd) = ([0.0; 3 * MAX_MODES], [0.0; 3 * MAX_MODES]);
        let n = 3 * (self.modes - 1);
        q[..3].copy_from_slice(&x[ix::FLAP..ix::FLAP + 3]);
        q[3..3 + n].copy_from_slice(&x[self.extra()..self.extra() + n]);
        qd[..3].copy_from_slice(&x[ix::FLAP_D..ix::FLAP_D + 3]);
        qd[3..3 + n].copy_from_slice(&x[self.extra_rates()..self.extra_rates() + n]);
        (q, qd)
    }
    /// The name of state `j` (as in the module doc's table; the further modes' `q0_mode2`, ...).
    pub fn state_name(&self, j: usize) -> String {
        const MBC: [&str; 3] = ["q0", "q1c", "q1s"];
        if j < N_STATES_ONE_MODE {
            return STATE_NAMES_ONE_MODE[j].to_string();
        }
        let (k, dot) = if j < self.extra_rates() { (j - self.extra(), "") } else { (j - self.extra_rates(), "_dot") };
        format!("{}_mode{}{dot}", MBC[k % 3], k / 3 + 2)
    }
}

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

/// Unknowns of the coupled acceleration system with one main-rotor mode: body (6), main-rotor
/// flap (3), tail-rotor flap (3); each further main-rotor mode adds three.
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
    /// Where the states are (the number of main-rotor flap modes).
    pub layout: Layout,
    /// The elastic blade's root (docs/model.md §3; unused by the articulated rigid blade).
    pub blade_root: BladeRoot,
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

/// The root of the elastic blade that `blade_root` (0 clamped, 1 hinged) names, for the aircraft
/// file's main rotor: hinged at its flap hinge offset with its hinge spring (docs/model.md §3).
pub fn blade_root(p: &Parameters, a: &Aircraft) -> BladeRoot {
    match p.blade_root {
        0 => BladeRoot::Clamped,
        _ => BladeRoot::Hinged {
            offset: a.main_rotor.hinge_offset_m,
            spring: a.main_rotor.rigid_blade.spring_n_m_per_rad,
        },
    }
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
        // the elastic blade's modes (docs/model.md §3): `blade_modes` rotating FE modes with the
        // root of `blade_root`, the tuned mode at `blade_frequency` (0: the blade's own EI)
        let modes: Vec<FlapMode> = if p.elastic_blade {
            let root = blade_root(p, a);
            blade::flap_modes(&bs, root, omega, p.blade_frequency, p.blade_modes as usize, blade::DEFAULT_ELEMENTS)
                .map_err(|e| match e {
                    blade::BladeError::Unattainable { mode, requested, min, max } => {
                        // a combined rule of blade_frequency, rotor_speed and blade_root: name them all
                        let range = match max {
                            Some(max) => format!("from {min:.4} to {max:.4} rad/s"),
                            None => format!("at least {min:.4} rad/s (the floor, EI -> 0)"),
                        };
                        let blade = if p.blade_root == 0 { "clamped" } else { "hinged" };
                        ModelError::Combination(format!(
                            "parameters `blade_frequency` = {requested} rad/s and `rotor_speed` = {omega} rad/s: flap \
                             mode {mode} of the {blade} blade (`blade_root` = {root}), the mode blade_frequency sets, \
                             reaches by scaling EI only {range} at this rotor speed; raise blade_frequency, lower \
                             rotor_speed, or set blade_frequency = 0 for the blade's own stiffness",
                            root = p.blade_root,
                        ))
                    }
                    other => ModelError::Blade(other.to_string()),
                })?
                .modes
        } else {
            vec![blade::rigid_mode(
                mr.hinge_offset_m,
                mr.radius_m,
                omega,
                mr.rigid_blade.s_beta_kg_m,
                mr.rigid_blade.i_beta_kg_m2,
                mr.rigid_blade.spring_n_m_per_rad,
            )]
        };
        let layout = Layout { modes: modes.len() };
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
            modes,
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
            modes: vec![tail_mode],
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
            layout,
            blade_root: blade_root(p, a),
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

    /// What the main rotor's blade is, for the logs (docs/model.md §3): its root, its modes'
    /// rotating frequencies per rev and the EI scale `blade_frequency` implies (1: the blade's
    /// own stiffness).
    pub fn blade_summary(&self) -> String {
        let m = &self.main.modes;
        let per_rev: Vec<String> = m.iter().map(|x| format!("{:.3}", x.omega / self.main.omega)).collect();
        let kind = if m[0].is_rigid() {
            "articulated rigid blade".to_string()
        } else {
            format!("elastic blade {}, EI scale {:.4}", self.blade_root, m[0].ei_scale)
        };
        format!("main-rotor {kind}: {} flap mode(s) at {}/rev", m.len(), per_rev.join(", "))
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
        let lay = self.layout;
        let (qm, qdm) = lay.main_flap(x);

        let wash = RotorWash {
            v_induced: x[ix::LAM] * self.main.tip_speed(),
            skew_deg: main.skew.to_degrees(),
            a1f_deg: -self.main.tip_flap(&qm)[1].to_degrees(),
            shaft_up: self.main.frame.row(2).transpose(),
        };
        let airspeed = v_air.norm();
        let veq_kt = airspeed * (air.density / 1.225).sqrt() / KNOT;
        let af = self.airframe.loads(&v_air, &rates, air.density, &wash, sticks.collective, veq_kt);

        // the coupled accelerations (docs/model.md §7, §9), one monomorphic solve per size
        let known_body = [
            af.force + (g_b - rates.cross(&vb)) * self.airframe_mass,
            af.moment - rates.cross(&(self.inertia * rates)),
        ];
        let q_t = &x[ix::FLAP_T..ix::FLAP_T + 3];
        let acc = match lay.modes {
            1 => self.coupled::<N_COUPLED>(&known_body, &main, &tail, &qm, q_t),
            2 => self.coupled::<{ N_COUPLED + 3 }>(&known_body, &main, &tail, &qm, q_t),
            3 => self.coupled::<{ N_COUPLED + 6 }>(&known_body, &main, &tail, &qm, q_t),
            _ => self.coupled::<{ N_COUPLED + 9 }>(&known_body, &main, &tail, &qm, q_t),
        };
        let body_acc = SVector::<f64, 6>::from_column_slice(&acc[..6]);
        let n = 3 * lay.modes;
        let mut qdd_main = [0.0; 3 * MAX_MODES];
        qdd_main[..3].copy_from_slice(&acc[6..9]);
        qdd_main[3..n].copy_from_slice(&acc[12..9 + n]);
        let qdd_tail = [acc[9], acc[10], acc[11]];
        let qd_t = &x[ix::FLAP_TD..ix::FLAP_TD + 3];
        for (rotor, loads, q, qd, qdd) in [
            (&self.main, &mut main, &qm[..n], &qdm[..n], &qdd_main[..n]),
            (&self.tail, &mut tail, q_t, qd_t, &qdd_tail[..]),
        ] {
            let y = rotor.hub_map * body_acc;
            let hub_acc = Vector3::new(y[0], y[1], y[2]);
            let wdot = Vector3::new(y[3], y[4], y[5]);
            rotor.complete(loads, q, qd, &hub_acc, &wdot, qdd);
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
        dx[ix::FLAP_D..ix::FLAP_D + 3].copy_from_slice(&main.q_acc[..3]);
        dx[ix::FLAP_TD..ix::FLAP_TD + 3].copy_from_slice(&tail.q_acc[..3]);
        let (e, ed) = (lay.extra(), lay.extra_rates());
        dx[e..ed].copy_from_slice(&x[ed..ed + n - 3]);
        dx[ed..ed + n - 3].copy_from_slice(&main.q_acc[3..n]);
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

    /// The body's and the flap modes' accelerations from the coupled system `M(q) ẍ = g(x)` of
    /// `NC` unknowns (docs/model.md §7, §9): the airframe's rows (its mass and inertia, the known
    /// loads `known_body`), then each rotor's generalized mass and known loads mapped through its
    /// hub. Unknowns: the body's (6), main mode 1 (3), the tail's (3), main modes 2.. (3 each).
    fn coupled<const NC: usize>(
        &self,
        known_body: &[Vector3<f64>; 2],
        main: &RotorLoads,
        tail: &RotorLoads,
        q_main: &[f64],
        q_tail: &[f64],
    ) -> [f64; N_COUPLED + 3 * (MAX_MODES - 1)] {
        let mut m = SMatrix::<f64, NC, NC>::zeros();
        let mut g = SVector::<f64, NC>::zeros();
        m.fixed_view_mut::<3, 3>(0, 0).copy_from(&(Matrix3::identity() * self.airframe_mass));
        m.fixed_view_mut::<3, 3>(3, 3).copy_from(&self.inertia);
        g.fixed_rows_mut::<3>(0).copy_from(&known_body[0]);
        g.fixed_rows_mut::<3>(3).copy_from(&known_body[1]);
        let main_offset = |i: usize| if i == 0 { 6 } else { N_COUPLED + 3 * (i - 1) };
        let tail_offset = |_: usize| 9;
        for (rotor, loads, q, offset) in [
            (&self.main, main, q_main, &main_offset as &dyn Fn(usize) -> usize),
            (&self.tail, tail, q_tail, &tail_offset),
        ] {
            let m_yy = rotor.hub_mass(q);
            let (known, rows) = rotor.known_loads(loads);
            let tm = &rotor.hub_map;
            let mut body = m.fixed_view_mut::<6, 6>(0, 0);
            body += tm.transpose() * m_yy * tm;
            for i in 0..rotor.n_modes() {
                let off = offset(i);
                let tt_myq = tm.transpose() * rotor.flap_coupling(i);
                m.fixed_view_mut::<6, 3>(0, off).copy_from(&tt_myq);
                m.fixed_view_mut::<3, 6>(off, 0).copy_from(&tt_myq.transpose());
                let w = rotor.flap_mass(i);
                for j in 0..3 {
                    m[(off + j, off + j)] = w[j];
                    g[off + j] = rows[3 * i + j];
                }
            }
            let mut gb = g.fixed_rows_mut::<6>(0);
            gb += tm.transpose() * known;
        }
        // the generalized mass is symmetric positive definite for any physical data; a
        // non-finite state makes every derivative NaN (the integrators refuse it)
        let mut out = [f64::NAN; N_COUPLED + 3 * (MAX_MODES - 1)];
        if let Some(c) = m.cholesky() {
            out[..NC].copy_from_slice(c.solve(&g).as_slice());
        }
        out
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
        let (q, qd) = self.layout.main_flap(x);
        let n = 3 * self.layout.modes;
        let main = self.main.loads(&r.main, &r.main_pitch, &q[..n], &qd[..n], &x[ix::LAM..ix::LAM + 3]);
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

    /// The main rotor's tip-path-plane angles (β0, β1c, β1s) = `Σ_i φ_i'(R) (q0, q1c, q1s)_i` at a
    /// state, rad (the outputs `beta0, beta1c, beta1s`; docs/model.md §3).
    pub fn tip_path(&self, x: &[f64]) -> [f64; 3] {
        self.main.tip_flap(&self.layout.main_flap(x).0)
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
    ) -> [f64; N_BLADE_MAX] {
        self.blade_loads(&self.eval_shear(0.0, x, sticks, wind_ext, shear))
    }

    /// Generalized flap loads of both rotors in Newmark's order (main mode 1, tail, main modes
    /// 2..N; the first [`Layout::n_blade`] used), the load of the Newmark system
    /// `M z̈ + C ż + K z = Q(z, ż, y)` (docs/model.md §3, §11): `Q = M q̈ + C q̇ + K q` with the
    /// coupled flap accelerations q̈, so that Newmark follows the coupled system.
    pub fn blade_loads(&self, e: &Eval) -> [f64; N_BLADE_MAX] {
        let mut q = [0.0; N_BLADE_MAX];
        let n = 3 * self.layout.modes;
        q[..3].copy_from_slice(&e.main.q_modal[..3]);
        q[3..6].copy_from_slice(&e.tail.q_modal[..3]);
        q[6..3 + n].copy_from_slice(&e.main.q_modal[3..n]);
        q
    }

    /// The flap accelerations of an evaluation in Newmark's order (see [`Helicopter::blade_loads`]).
    pub fn blade_accelerations(&self, e: &Eval) -> [f64; N_BLADE_MAX] {
        let mut a = [0.0; N_BLADE_MAX];
        let n = 3 * self.layout.modes;
        a[..3].copy_from_slice(&e.main.q_acc[..3]);
        a[3..6].copy_from_slice(&e.tail.q_acc[..3]);
        a[6..3 + n].copy_from_slice(&e.main.q_acc[3..n]);
        a
    }

    /// Block-diagonal `M, C, K` (row-major, [`Layout::n_blade`]² each) of the two rotors'
    /// multi-blade flap equations, one 3×3 block per mode in Newmark's order.
    pub fn blade_matrices(&self) -> (Vec<f64>, Vec<f64>, Vec<f64>) {
        let nb = self.layout.n_blade();
        let mut out = (vec![0.0; nb * nb], vec![0.0; nb * nb], vec![0.0; nb * nb]);
        let mut blocks = vec![(0usize, &self.main, 0usize), (3, &self.tail, 0)];
        for i in 1..self.layout.modes {
            blocks.push((N_BLADE + 3 * (i - 1), &self.main, i));
        }
        for (b, rotor, mode) in blocks {
            let (m, c, k) = rotor.mbc_matrices(mode);
            for i in 0..3 {
                for j in 0..3 {
                    out.0[(b + i) * nb + b + j] = m[i * 3 + j];
                    out.1[(b + i) * nb + b + j] = c[i * 3 + j];
                    out.2[(b + i) * nb + b + j] = k[i * 3 + j];
                }
            }
        }
        out
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::f64::consts::FRAC_PI_2;

    fn uh60a() -> Helicopter {
        Helicopter::new(&Parameters { nr: 4, nw: 8, ..Parameters::default() }, &Aircraft::uh60a()).unwrap()
    }

    /// A state away from trim: every velocity, rate and angle non-zero.
    fn state() -> StateVec {
        let mut x = [0.0; N_STATES];
        x[..12].copy_from_slice(&[40.0, -3.0, 2.5, 0.21, -0.13, 0.17, 0.3, -0.2, 1.1, 10.0, -5.0, -1600.0]);
        x[ix::LAM] = 0.05;
        x[ix::LAM_T] = 0.05;
        x
    }

    fn rx(a: f64) -> Matrix3<f64> {
        let (s, c) = a.sin_cos();
        Matrix3::new(1.0, 0.0, 0.0, 0.0, c, -s, 0.0, s, c)
    }
    fn ry(a: f64) -> Matrix3<f64> {
        let (s, c) = a.sin_cos();
        Matrix3::new(c, 0.0, s, 0.0, 1.0, 0.0, -s, 0.0, c)
    }
    fn rz(a: f64) -> Matrix3<f64> {
        let (s, c) = a.sin_cos();
        Matrix3::new(c, -s, 0.0, s, c, 0.0, 0.0, 0.0, 1.0)
    }
    fn skew(w: &Vector3<f64>) -> Matrix3<f64> {
        Matrix3::new(0.0, -w.z, w.y, w.z, 0.0, -w.x, -w.y, w.x, 0.0)
    }

    #[test]
    fn body_to_ned_is_the_zyx_euler_rotation() {
        // docs/model.md §2: ZYX Euler angles, C_bn = Rz(ψ) Ry(θ) Rx(φ), built here from the
        // elementary rotations; float roundoff only
        for (phi, theta, psi) in [(0.3, -0.2, 1.1), (-1.0, 0.7, -2.5), (0.0, 0.0, 0.0)] {
            let c = Helicopter::body_to_ned(phi, theta, psi);
            assert!((c - rz(psi) * ry(theta) * rx(phi)).norm() < 1e-15);
            assert!((c.transpose() * c - Matrix3::identity()).norm() < 1e-14 && (c.determinant() - 1.0).abs() < 1e-14);
        }
        // the signs of the angles: heading 90° points the nose east, θ > 0 the nose up (above the
        // horizon: negative down component), φ > 0 the right wing down
        let x = Vector3::x();
        assert!((Helicopter::body_to_ned(0.0, 0.0, FRAC_PI_2) * x - Vector3::y()).norm() < 1e-15);
        assert!((Helicopter::body_to_ned(0.0, 0.1, 0.0) * x).z < 0.0);
        assert!((Helicopter::body_to_ned(0.1, 0.0, 0.0) * Vector3::y()).z > 0.0);
    }

    #[test]
    fn euler_angle_and_position_rates_are_the_kinematics_of_the_body_motion() {
        let h = uh60a();
        let x = state();
        let e = h.eval(0.0, &x, &Sticks::centred(), &Vector3::zeros());
        let w = Vector3::new(x[3], x[4], x[5]);
        let c = |a: &[f64]| Helicopter::body_to_ned(a[0], a[1], a[2]);
        // Ċ_bn = C_bn [ω×] (the body rotates at ω in its own axes): the derivative of C along the
        // Euler rates, by a central difference (error O(d²) ~ 1e-11, roundoff ~ 1e-16/d), is C [ω×]
        let d = 1e-5;
        let (ap, am): (Vec<f64>, Vec<f64>) =
            (0..3).map(|k| (x[ix::PHI + k] + d * e.dx[ix::PHI + k], x[ix::PHI + k] - d * e.dx[ix::PHI + k])).unzip();
        let cdot = (c(&ap) - c(&am)) / (2.0 * d);
        let want = c(&x[ix::PHI..ix::PHI + 3]) * skew(&w);
        assert!((cdot - want).norm() < 1e-9, "Ċ {cdot} against C[ω×] {want}");
        // the NED position moves with the body velocity rotated to NED
        let v = Vector3::new(x[0], x[1], x[2]);
        let pos_rate = Vector3::new(e.dx[ix::POS], e.dx[ix::POS + 1], e.dx[ix::POS + 2]);
        assert!((pos_rate - c(&x[ix::PHI..ix::PHI + 3]) * v).norm() < 1e-12);
    }

    #[test]
    fn the_loads_see_the_air_and_the_body_frame_adds_minus_omega_cross_v() {
        let h = uh60a();
        let x = state();
        let s = Sticks::centred();
        let cbn = Helicopter::body_to_ned(x[6], x[7], x[8]);
        // gravity in body axes is the NED (0, 0, g) rotated into the body
        let r = h.rotor_inputs(&x, &s, &Vector3::zeros(), false);
        assert!((r.g_b - cbn.transpose() * Vector3::new(0.0, 0.0, G0)).norm() < 1e-12);
        // a wind equal to the aircraft's own NED velocity leaves it at rest in the air
        let v = Vector3::new(x[0], x[1], x[2]);
        let r = h.rotor_inputs(&x, &s, &(cbn * v), false);
        assert!(r.v_air.norm() < 1e-12, "v_air {}", r.v_air);
        // Moving the aircraft by Δv over the ground with the wind moved alike (the air velocity, so
        // every load, unchanged) changes the body-axes acceleration by −ω × Δv only
        let dv = Vector3::new(3.0, -2.0, 1.5);
        let wind = Vector3::new(1.0, 2.0, -0.5);
        let mut x2 = x;
        for k in 0..3 {
            x2[k] += dv[k];
        }
        let e1 = h.eval(0.0, &x, &s, &wind);
        let e2 = h.eval(0.0, &x2, &s, &(wind + cbn * dv));
        let w = Vector3::new(x[3], x[4], x[5]);
        let dacc = Vector3::new(e2.dx[0] - e1.dx[0], e2.dx[1] - e1.dx[1], e2.dx[2] - e1.dx[2]);
        assert!((dacc + w.cross(&dv)).norm() < 1e-9, "Δ acceleration {dacc} against −ω×Δv {}", -w.cross(&dv));
        // and the angular accelerations do not change at all (same air, same rates)
        for k in 3..6 {
            assert!((e2.dx[k] - e1.dx[k]).abs() < 1e-9);
        }
    }

    #[test]
    fn the_newmark_system_is_the_flap_rows_of_eval() {
        // `blade_matrices` (block-diagonal: main rotor, tail rotor) and `blade_loads[_at]` are the
        // Newmark system M z̈ + C ż + K z = Q whose solution must be `eval`'s flap accelerations
        let h = uh60a();
        let mut x = state();
        x[ix::FLAP..ix::FLAP + 6].copy_from_slice(&[0.05, 0.01, -0.02, 0.01, 0.003, -0.002]);
        x[ix::FLAP_D..ix::FLAP_D + 6].copy_from_slice(&[0.3, -0.2, 0.1, 0.5, 0.2, -0.1]);
        let (s, wind) = (Sticks::centred(), Vector3::new(1.0, -2.0, 0.5));
        let e = h.eval(0.0, &x, &s, &wind);
        let q = h.blade_loads(&e);
        assert_eq!(q, h.blade_loads_at(&x, &s, &wind, false));
        let (m, c, k) = h.blade_matrices();
        for i in 0..N_BLADE {
            let mut lhs = 0.0;
            let mut scale = q[i].abs();
            for j in 0..N_BLADE {
                if (i < 3) != (j < 3) {
                    // the rotors are not coupled structurally
                    assert_eq!((m[i * 6 + j], c[i * 6 + j], k[i * 6 + j]), (0.0, 0.0, 0.0));
                }
                let t = [
                    m[i * 6 + j] * e.dx[ix::FLAP_D + j],
                    c[i * 6 + j] * x[ix::FLAP_D + j],
                    k[i * 6 + j] * x[ix::FLAP + j],
                ];
                lhs += t.iter().sum::<f64>();
                scale = t.iter().fold(scale, |a, v| a.max(v.abs()));
            }
            assert!((lhs - q[i]).abs() <= 1e-12 * scale, "row {i}: {lhs} against Q {}", q[i]);
        }
        // and the flap coordinates' rates are the flap rates
        assert_eq!(e.dx[ix::FLAP..ix::FLAP + 6], x[ix::FLAP_D..ix::FLAP_D + 6]);
    }

    #[test]
    fn the_built_in_shear_blows_from_its_start_time_on() {
        let p = Parameters {
            nr: 4,
            nw: 8,
            wind_shear_w20: 3.0,
            wind_shear_start_time: 0.5,
            initial_heading: 0.4,
            ..Parameters::default()
        };
        let h = Helicopter::new(&p, &Aircraft::uh60a()).unwrap();
        assert!(!h.shear_on(0.5 - 1e-12) && h.shear_on(0.5) && h.shear_on(7.0));
        let ext = Vector3::new(1.0, -2.0, 0.5);
        let shear =
            WindShear { w20: 3.0, z0: p.wind_shear_z0, start_time: 0.5, from_heading: 0.4 }.wind_ned(true, 100.0);
        assert!(shear.norm() > 1.0);
        assert_eq!(h.wind(0.4, 100.0, &ext), ext);
        assert_eq!(h.wind(0.6, 100.0, &ext), shear + ext);
        // eval switches it by the time, as eval_shear does explicitly
        let x = state();
        let s = Sticks::centred();
        assert_eq!(h.eval(0.4, &x, &s, &ext).dx, h.eval_shear(0.4, &x, &s, &ext, false).dx);
        assert_eq!(h.eval(0.6, &x, &s, &ext).dx, h.eval_shear(0.6, &x, &s, &ext, true).dx);
        assert_ne!(h.eval(0.4, &x, &s, &ext).dx, h.eval(0.6, &x, &s, &ext).dx);
    }
}

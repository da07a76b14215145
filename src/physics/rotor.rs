//! Rotor loads by piecewise summation over `Nr` span segments × `Nw` azimuth stations, and the
//! multi-blade flap equations of the blade's first flap mode with the inertial coupling to the
//! hub's motion (docs/model.md §3, §4). The same code serves the main rotor (elastic or rigid
//! mode, SC1095 tables) and the tail rotor (rigid, δ3, linear airfoil).
//!
//! ## Rotor frame
//! Every rotor works in its own right-handed frame R: `z_R` along the thrust axis (up the shaft),
//! `x_R` the ψ = 0 direction (downstream, over the tail for the main rotor), and the blades turn
//! positively about `z_R`. A rotor that turns the other way about its thrust axis uses the mirror
//! image (`det = −1`): vectors map with `A`, pseudo-vectors (rates, moments) with `det·A`.
//! Blade k at azimuth ψ has unit vectors `e_r = (cos ψ, sin ψ, 0)`, `e_t = (−sin ψ, cos ψ, 0)`.
//!
//! ## Blade element (docs/model.md §4)
//! Flap `w = φ(r) q`, slope `β = φ'(r) q`, rate `ẇ = φ(r) q̇`. The element's velocity relative to
//! the air is `V_el = V_hub + (ω + Ω k) × (r e_r + w k) + ẇ k + v_i k`; with the section normal
//! `n = cos β k − sin β e_r`: `U_T = V_el·e_t`, `U_P = V_el·n`, inflow angle `atan2(U_P, U_T)`,
//! `α = θ − atan2(U_P, U_T)` (any sign of U_T: reverse flow uses the full-circle table), Mach
//! `|U|/a`. Lift ⟂ and drag ∥ to the relative wind: `F_t = −(D U_T + L U_P)/U`, `F_n = (L U_T − D U_P)/U`.
//! `Nr` lifting segments span the root cut-out to `B·R`; one more segment from `B·R` to the tip
//! carries the profile drag only (tip loss removes lift, not drag).
//!
//! ## Blade kinematics and inertia (docs/model.md §3)
//! A blade point at `ρ = r e_r + w k` (hub frame, no foreshortening) moves with
//! `ρ' = rΩ e_t + ẇ k`, `ρ'' = −rΩ² e_r + ẅ k` relative to the body, so its acceleration is
//! `a = A_h + ω̇ × ρ + ω × (ω × ρ) + 2ω × ρ' + ρ''` with `A_h` the hub's. With `Ã = A_h − g`
//! (gravity folded in) and the blade integrals `m_b = ∫m`, `I_rr = ∫m r²`, `M* = ∫mφ²`,
//! `S0 = ∫mφ`, `S1 = ∫mφr`, the flap equation of the blade at azimuth ψ is the virtual work of
//! `f − m(a − g)` along `φ k`:
//! `M*(q̈ + 2ζω q̇ + ω² q) = Σ φ f_z Δr − S0 k·Ã − S1 k·(ω̇ × e_r) − 2ΩS1 ω_r − S1 ω_z ω_r + M*(ω_x² + ω_y²) q`
//! (`ω_r = ω·e_r`), and the blade passes to the hub `∫(f − m(a − g))` and `∫ρ × (f − m(a − g))`.
//! Summed over the `Nw` stations in closed form (exact for Nw ≥ 3: every inertial term is a
//! trigonometric polynomial of degree ≤ 2 in ψ), the rotor's inertial loads are, with
//! `P = Nb S0 q0 k` (first moment of the flap), `P' = Nb S0 q̇0 k` and the rotor's inertia
//! tensor about the hub `J = Nb[(I_rr + M*⟨q²⟩)𝟙 − I_rr⟨e_r e_rᵀ⟩ − S1⟨q e_r⟩kᵀ − S1 k⟨q e_r⟩ᵀ − M*⟨q²⟩kkᵀ]`:
//! `F_in = −Nb m_b Ã − ω̇ × P − ω × (ω × P) − 2ω × P' − Nb S0 q̈0 k`,
//! `M_in = −P × Ã − J ω̇ − ω × (J ω) − 2Nb⟨∫m ρ × (ω × ρ')⟩ + Nb S1 ⟨e_t (q̈ + Ω² q)⟩`.
//! The terms in the unknown accelerations (`Ã`'s `V̇ + ω̇ × r_h`, `ω̇`, `q̈`) form the rotor's
//! symmetric 9×9 generalized mass ([`Rotor::mass_matrix`]); [`crate::physics::helicopter`]
//! solves them with the airframe's as one system. When the blades' mass is part of the
//! airframe's data (point masses at the hub, `mass_in_airframe`), `−Nb m_b Ã` is the airframe's.
//!
//! ## Multi-blade coordinates (docs/model.md §3)
//! With `q(ψ) = q0 + q1c cos ψ + q1s sin ψ` and `Q0 = ⟨Q⟩, Q1c = 2⟨Q cos ψ⟩, Q1s = 2⟨Q sin ψ⟩`:
//! `q̈0 = Q0/M* − 2ζω q̇0 − ω² q0`,
//! `q̈1c = Q1c/M* − 2Ω q̇1s − (ω² − Ω²) q1c − 2ζω (q̇1c + Ω q1s)`,
//! `q̈1s = Q1s/M* + 2Ω q̇1c − (ω² − Ω²) q1s − 2ζω (q̇1s − Ω q1c)`,
//! where Q holds the aerodynamic and the known inertial forcing; the unknown accelerations add
//! `−S0 â_z/M*` to q̈0, `+S1 ω̇_y/M*` to q̈1c and `−S1 ω̇_x/M*` to q̈1s.

use crate::physics::airfoil::Airfoil;
use crate::physics::blade::FlapMode;
use crate::physics::inflow::{pitt_peters_rates, InflowForcing};
use nalgebra::{Matrix3, SMatrix, SVector, Vector3};
use std::f64::consts::PI;

/// Everything fixed about one rotor once the parameters are known.
#[derive(Debug, Clone)]
pub struct Rotor {
    pub blades: usize,
    pub radius: f64,
    pub chord: f64,
    pub omega: f64,
    /// Hub position relative to the CG, body axes, m.
    pub hub: Vector3<f64>,
    /// Rows: x_R, y_R, z_R in body axes (maps body vectors into the rotor frame).
    pub frame: Matrix3<f64>,
    /// +1 right-handed, −1 mirror image.
    pub det: f64,
    pub tan_delta3: f64,
    pub swash_phase: f64,
    pub uniform_inflow: bool,
    pub mode: FlapMode,
    pub damping_ratio: f64,
    /// ∫ m r² dr over the blade, kg m² (the rotor's rigid inertia per blade).
    pub i_rr: f64,
    /// ∫ m dr over the blade, kg.
    pub blade_mass: f64,
    /// The blades' mass is part of the airframe's (point masses at the hub): the rotor then
    /// passes no `−Nb m_b Ã` to the hub (docs/model.md §7).
    pub mass_in_airframe: bool,
    /// `(V̇, ω̇)` of the body (body axes, about its origin) to the hub's `(â, ω̇)` in the rotor
    /// frame: `â = A(V̇ + ω̇ × r_h)`, `ω̇_R = det·A ω̇` (rows 0-2, 3-5).
    pub hub_map: SMatrix<f64, 6, 6>,
    pub airfoil: Airfoil,
    nr: usize,
    /// Span elements per station: the `nr` lifting segments and the drag-only tip segment.
    span: usize,
    nw: usize,
    /// The Nr × Nw blade elements, station by station, in chunks of [`LANES`] (the last one
    /// padded with weightless copies).
    chunks: Vec<ElementChunk>,
    pub dr: f64,
    /// Slope φ' at the tip (tip-path-plane angle = φ'(R) q) and at the root (δ3 coupling).
    pub dphi_tip: f64,
    pub dphi_root: f64,
}

/// How many blade elements the summation processes together. The loop is written lane by lane
/// over fixed-size arrays without branches, so the compiler maps a chunk onto SIMD registers.
pub const LANES: usize = 4;
/// [`LANES`] values in one SIMD vector.
type V = wide::f64x4;

/// [`LANES`] blade elements (span segment × azimuth station): midpoint radius, mode shape and
/// slope there, the twist averaged over the segment (a kinked twist table sampled at midpoints
/// would alias its kinks: loads would not converge as Nr grows), the station's azimuth
/// (cos ψ, sin ψ) and swashplate phase (cos, sin of ψ + phase), a weight (the segment's width
/// over `dr`; 0 for the padding of the last chunk) and a lift factor (1, or 0 on the drag-only
/// tip segment beyond `B·R`).
#[derive(Debug, Clone, Copy, Default)]
struct ElementChunk {
    r: V,
    r_over_r: V,
    phi: V,
    dphi: V,
    twist: V,
    c: V,
    s: V,
    cp: V,
    sp: V,
    weight: V,
    lift: V,
}

/// One element's fixed data while the chunks are built.
#[derive(Debug, Clone, Copy, Default)]
struct ElementData {
    r: f64,
    r_over_r: f64,
    phi: f64,
    dphi: f64,
    twist: f64,
    c: f64,
    s: f64,
    cp: f64,
    sp: f64,
    weight: f64,
    lift: f64,
}

/// The sums of the blade-element loop (aerodynamic parts only): force and moment about the
/// hub in the rotor frame, modal forces Σφ f_z (·1, ·cos ψ, ·sin ψ), lift moments Σ r f_z
/// (·sin ψ, ·cos ψ).
#[derive(Debug, Clone, Copy)]
struct BladeSums {
    f_tot: Vector3<f64>,
    m_tot: Vector3<f64>,
    qm: [f64; 3],
    cs: f64,
    cc: f64,
}

/// What the rotor needs to know about the aircraft's motion, in the rotor frame.
#[derive(Debug, Clone, Copy)]
pub struct RotorKinematics {
    /// Hub velocity relative to the air, rotor frame, m/s.
    pub v_hub: Vector3<f64>,
    /// Body angular velocity, rotor frame (pseudo-vector mapped with det·A), rad/s.
    pub omega_body: Vector3<f64>,
    /// The hub's acceleration as far as the state gives it, minus gravity, rotor frame, m/s²:
    /// `Ã_known = A(ω × (V + ω × r_h) − g)` (V the body's inertial velocity; at rest, −g). The
    /// part in the body's accelerations, `A(V̇ + ω̇ × r_h)`, is an unknown of the coupled system.
    pub acc_hub: Vector3<f64>,
    pub density: f64,
    pub speed_of_sound: f64,
}

/// Blade pitch inputs, rad.
#[derive(Debug, Clone, Copy, Default)]
pub struct PitchInput {
    pub theta0: f64,
    pub a1c: f64,
    pub b1c: f64,
}

/// Results of one rotor evaluation. Forces and moments in the rotor frame about the hub.
///
/// [`Rotor::loads`] gives them with no hub acceleration beyond what the state gives
/// (`kin.acc_hub`), the flap accelerations then following from the blade equations alone;
/// [`crate::physics::helicopter::Helicopter::eval`] completes them with the coupled solution
/// ([`Rotor::complete`]).
#[derive(Debug, Clone, Copy, Default)]
pub struct RotorLoads {
    /// Total hub force and moment the blades pass to the hub: aerodynamic and inertial.
    pub force: Vector3<f64>,
    pub moment: Vector3<f64>,
    /// Their aerodynamic parts.
    pub aero_force: Vector3<f64>,
    pub aero_moment: Vector3<f64>,
    /// The inertial parts that do not depend on the unknown accelerations.
    pub inertial_force: Vector3<f64>,
    pub inertial_moment: Vector3<f64>,
    /// Aerodynamic thrust along z_R, N.
    pub thrust: f64,
    /// Drive torque (positive in the direction of rotation), N m.
    pub torque: f64,
    /// The generalized load of the multi-blade system `M q̈ + C q̇ + K q = Q`
    /// ([`Rotor::mbc_matrices`]) that gives the flap accelerations `q_acc`, N m.
    pub q_modal: [f64; 3],
    /// Flap accelerations (q̈0, q̈1c, q̈1s), 1/s².
    pub q_acc: [f64; 3],
    /// The flap accelerations with the unknown accelerations zero (the right-hand side of the
    /// coupled flap rows), 1/s².
    pub q_acc_known: [f64; 3],
    /// Inflow rates (λ̇0, λ̇1s, λ̇1c), 1/s.
    pub lambda_rate: [f64; 3],
    pub forcing: InflowForcing,
    /// Wake skew angle, rad.
    pub skew: f64,
}

/// Build a rotor. `frame` rows are x_R, y_R, z_R in body axes for a right-handed rotor
/// (`det = +1`); for `det = −1` y_R is reversed so the blades turn the other way.
pub struct RotorSpec<'a> {
    pub blades: usize,
    pub radius: f64,
    pub chord: f64,
    pub omega: f64,
    pub hub: Vector3<f64>,
    pub x_axis: Vector3<f64>,
    pub z_axis: Vector3<f64>,
    pub det: f64,
    pub root_cutout: f64,
    pub tip_loss: f64,
    /// Mean built-in twist (rad) over a span interval given in r/R: `twist(a, b)`.
    pub twist: &'a dyn Fn(f64, f64) -> f64,
    pub delta3: f64,
    pub swash_phase: f64,
    pub uniform_inflow: bool,
    pub mode: FlapMode,
    pub damping_ratio: f64,
    /// ∫ m r² dr of one blade, kg m².
    pub i_rr: f64,
    /// ∫ m dr of one blade, kg.
    pub blade_mass: f64,
    /// The blades' mass is in the airframe's data (see [`Rotor::mass_in_airframe`]).
    pub mass_in_airframe: bool,
    pub airfoil: Airfoil,
    pub nr: usize,
    pub nw: usize,
}

impl Rotor {
    /// Lay out the span segments (midpoints of `nr` equal segments between the root cut-out and
    /// `B·R`, and one drag-only segment from `B·R` to the tip when `B < 1`) and the `nw`
    /// azimuth stations (docs/model.md §4).
    pub fn new(s: RotorSpec) -> Rotor {
        let z = s.z_axis.normalize();
        let x = (s.x_axis - z * z.dot(&s.x_axis)).normalize();
        let y = z.cross(&x) * s.det;
        let frame = Matrix3::from_rows(&[x.transpose(), y.transpose(), z.transpose()]);
        let r0 = s.root_cutout;
        let r1 = s.tip_loss * s.radius;
        let dr = (r1 - r0) / s.nr as f64;
        // (midpoint, width / dr, lift factor) of each span segment
        let mut segments: Vec<(f64, f64, f64)> = (0..s.nr).map(|n| (r0 + (n as f64 + 0.5) * dr, 1.0, 1.0)).collect();
        if r1 < s.radius {
            segments.push((0.5 * (r1 + s.radius), (s.radius - r1) / dr, 0.0));
        }
        let span: Vec<(f64, f64, f64, f64, f64, f64)> = segments
            .iter()
            .map(|&(r, width, lift)| {
                let h = 0.5 * width * dr;
                (r, s.mode.phi(r), s.mode.dphi(r), (s.twist)((r - h) / s.radius, (r + h) / s.radius), width, lift)
            })
            .collect();
        let mut elements = Vec::with_capacity(span.len() * s.nw);
        for j in 0..s.nw {
            let psi = 2.0 * PI * j as f64 / s.nw as f64;
            for &(r, phi, dphi, twist, width, lift) in &span {
                let (sn, cs) = psi.sin_cos();
                let (sp, cp) = (psi + s.swash_phase).sin_cos();
                elements.push(ElementData {
                    r,
                    r_over_r: r / s.radius,
                    phi,
                    dphi,
                    twist,
                    c: cs,
                    s: sn,
                    cp,
                    sp,
                    weight: width,
                    lift,
                });
            }
        }
        // pad the last chunk with weightless copies of the first element (finite values)
        let pad = ElementData { weight: 0.0, ..elements[0] };
        while elements.len() % LANES != 0 {
            elements.push(pad);
        }
        let chunks = elements
            .chunks_exact(LANES)
            .map(|e| {
                let lane = |f: fn(&ElementData) -> f64| V::from_array([f(&e[0]), f(&e[1]), f(&e[2]), f(&e[3])]);
                ElementChunk {
                    r: lane(|d| d.r),
                    r_over_r: lane(|d| d.r_over_r),
                    phi: lane(|d| d.phi),
                    dphi: lane(|d| d.dphi),
                    twist: lane(|d| d.twist),
                    c: lane(|d| d.c),
                    s: lane(|d| d.s),
                    cp: lane(|d| d.cp),
                    sp: lane(|d| d.sp),
                    weight: lane(|d| d.weight),
                    lift: lane(|d| d.lift),
                }
            })
            .collect();
        let dphi_tip = s.mode.dphi(s.radius);
        let dphi_root = if s.mode.is_rigid() { 1.0 } else { s.mode.dphi(s.mode.root + 1e-6) };
        let skew = |r: &Vector3<f64>| Matrix3::new(0.0, -r.z, r.y, r.z, 0.0, -r.x, -r.y, r.x, 0.0);
        let mut hub_map = SMatrix::<f64, 6, 6>::zeros();
        hub_map.fixed_view_mut::<3, 3>(0, 0).copy_from(&frame);
        hub_map.fixed_view_mut::<3, 3>(0, 3).copy_from(&(-frame * skew(&s.hub)));
        hub_map.fixed_view_mut::<3, 3>(3, 3).copy_from(&(frame * s.det));
        Rotor {
            blades: s.blades,
            radius: s.radius,
            chord: s.chord,
            omega: s.omega,
            hub: s.hub,
            frame,
            det: s.det,
            tan_delta3: s.delta3.tan(),
            swash_phase: s.swash_phase,
            uniform_inflow: s.uniform_inflow,
            damping_ratio: s.damping_ratio,
            i_rr: s.i_rr,
            blade_mass: s.blade_mass,
            mass_in_airframe: s.mass_in_airframe,
            hub_map,
            airfoil: s.airfoil,
            nr: s.nr,
            span: span.len(),
            nw: s.nw,
            chunks,
            dr,
            dphi_tip,
            dphi_root,
            mode: s.mode,
        }
    }

    pub fn nr(&self) -> usize {
        self.nr
    }
    pub fn nw(&self) -> usize {
        self.nw
    }
    /// Span elements per azimuth station: the `nr` lifting segments and, if `B < 1`, the
    /// drag-only tip segment.
    pub fn span_elements(&self) -> usize {
        self.span
    }
    /// Disc area, m².
    pub fn area(&self) -> f64 {
        PI * self.radius * self.radius
    }
    /// Tip speed ΩR, m/s.
    pub fn tip_speed(&self) -> f64 {
        self.omega * self.radius
    }

    /// The constant multi-blade structural matrices `M, C, K` (row-major 3×3, see the module
    /// doc), so that `M q̈ + C q̇ + K q = Q` (docs/model.md §3).
    pub fn mbc_matrices(&self) -> ([f64; 9], [f64; 9], [f64; 9]) {
        let ms = self.mode.m_star;
        let (w, o, z) = (self.mode.omega, self.omega, self.damping_ratio);
        let c2 = 2.0 * z * w;
        let m = [ms, 0.0, 0.0, 0.0, ms, 0.0, 0.0, 0.0, ms];
        let c = [ms * c2, 0.0, 0.0, 0.0, ms * c2, ms * 2.0 * o, 0.0, -ms * 2.0 * o, ms * c2];
        let k = [ms * w * w, 0.0, 0.0, 0.0, ms * (w * w - o * o), ms * c2 * o, 0.0, -ms * c2 * o, ms * (w * w - o * o)];
        (m, c, k)
    }

    /// Loads of the rotor at one instant: blade-element summation, modal forces, flap
    /// accelerations, hub loads and inflow rates (docs/model.md §3-5), for the hub's known
    /// motion (see [`RotorLoads`]).
    /// `q`, `qd`: multi-blade flap coordinates and rates (q0, q1c, q1s); `lam`: (λ0, λ1s, λ1c).
    pub fn loads(&self, kin: &RotorKinematics, pitch: &PitchInput, q: &[f64], qd: &[f64], lam: &[f64]) -> RotorLoads {
        // the airfoil's `match` hoisted out of the element loop: one monomorphic loop per model
        let sums = match &self.airfoil {
            Airfoil::Tables { grid, cd_increment } => {
                let inc = *cd_increment;
                self.blade_sums(kin, pitch, q, qd, lam, |alpha, mach| Airfoil::tables_lanes(grid, inc, alpha, mach))
            }
            Airfoil::Linear { a, cl_max, d0, d1, d2 } => {
                let (a, cl_max, d0, d1, d2) = (*a, *cl_max, *d0, *d1, *d2);
                self.blade_sums(kin, pitch, q, qd, lam, |alpha, _| Airfoil::linear_lanes(a, cl_max, d0, d1, d2, alpha))
            }
        };
        self.finish_loads(kin, q, qd, lam, sums)
    }

    /// The blade-element summation over all Nr × Nw elements with the section coefficients
    /// `coeff(α, M)` of [`LANES`] elements at a time (docs/model.md §4; the equations in the module
    /// doc). Per element: flap `w = φ q_j`, slope `β = φ' q_j`, rate `ẇ = φ q̇_j` with the
    /// rotating-frame `q_j = q0 + q1c cos ψ + q1s sin ψ`; velocity `V_el`; `U_T`, `U_P`; α, M;
    /// lift and drag; the element force `f = F_t e_t + F_n n` and its moment `ρ × f`. The
    /// inertial modal forces of each station are added in closed form by the caller
    /// ([`Rotor::finish_loads`]). Written without branches in the element loop, except the
    /// rare exact fallbacks (|β| ≥ 0.3 rad: libm sin/cos; the linear airfoil beyond stall),
    /// decided per chunk.
    #[inline]
    fn blade_sums<C: Fn(V, V) -> (V, V)>(
        &self,
        kin: &RotorKinematics,
        pitch: &PitchInput,
        q: &[f64],
        qd: &[f64],
        lam: &[f64],
        coeff: C,
    ) -> BladeSums {
        let om = self.omega;
        let omr = om * self.radius;
        let v = kin.v_hub;
        let w = kin.omega_body;
        let wz = w.z + om;
        let half_rho_c_dr = 0.5 * kin.density * self.chord * self.dr;
        let inv_a = 1.0 / kin.speed_of_sound;
        let k = V::splat;
        let (q0, q1, q2) = (k(q[0]), k(q[1]), k(q[2]));
        let (qd0, qd1, qd2) = (k(qd[0]), k(qd[1] + om * q[2]), k(qd[2] - om * q[1]));
        let theta_root = self.tan_delta3 * self.dphi_root;
        let zero = V::splat(0.0);
        // lane-wise accumulators: force, moment, Σφf_z·(1, c, s), Σ r f_z·(s, c)
        let mut acc = [zero; 11];
        for ch in &self.chunks {
            let (c, s, r) = (ch.c, ch.s, ch.r);
            let qj = q0 + q1 * c + q2 * s;
            let qdj = qd0 + qd1 * c + qd2 * s;
            let theta = pitch.theta0 + pitch.a1c * ch.cp + pitch.b1c * ch.sp - theta_root * qj + ch.twist;
            let lam_j = lam[1] * s + lam[2] * c;
            let pz = ch.phi * qj;
            let beta = ch.dphi * qj;
            let wdot = ch.phi * qdj;
            let vi = omr * (lam[0] + ch.r_over_r * lam_j);
            // position ρ = (r c, r s, w); (ω + Ωk) × ρ
            let (px, py) = (r * c, r * s);
            let vx = v.x + (w.y * pz - wz * py);
            let vy = v.y + (wz * px - w.x * pz);
            let vz = v.z + (w.x * py - w.y * px) + wdot + vi;
            let ut = vy * c - vx * s;
            let (sb, cb) = if beta.abs().simd_ge(SMALL_SLOPE).any() {
                // a large flap slope: exact sine and cosine lane by lane
                let (mut sb, mut cb) = ([0.0; LANES], [0.0; LANES]);
                for (l, b) in beta.to_array().iter().enumerate() {
                    (sb[l], cb[l]) = b.sin_cos();
                }
                (V::from_array(sb), V::from_array(cb))
            } else {
                small_sin_cos_poly(beta)
            };
            let up = cb * vz - sb * (c * vx + s * vy);
            let u2 = ut * ut + up * up;
            // an element at rest in the air carries no load (weight 0 instead of a branch)
            let still = u2.simd_lt(1e-12);
            let weight = still.select(zero, ch.weight);
            let u = still.select(V::splat(1e-12), u2).sqrt();
            let inv_u = 1.0 / u;
            let qdyn = half_rho_c_dr * u2 * weight;
            let alpha = theta - fast_atan2(up, ut);
            let (cl, cd) = coeff(alpha, u * inv_a);
            let (l, d) = (qdyn * cl * ch.lift, qdyn * cd);
            let ft = -(d * ut + l * up) * inv_u;
            let fn_ = (l * ut - d * up) * inv_u;
            // f = F_t e_t + F_n n,  n = cb k − sb e_r
            let fnsb = fn_ * sb;
            let ex = -(ft * s) - fnsb * c;
            let ey = ft * c - fnsb * s;
            let ez = fn_ * cb;
            let qa = ch.phi * ez;
            let rez = r * ez;
            for (a, x) in acc.iter_mut().zip([
                ex,
                ey,
                ez,
                py * ez - pz * ey,
                pz * ex - px * ez,
                px * ey - py * ex,
                qa,
                qa * c,
                qa * s,
                rez * s,
                rez * c,
            ]) {
                *a += x;
            }
        }
        let sum = |i: usize| acc[i].reduce_add();
        BladeSums {
            f_tot: Vector3::new(sum(0), sum(1), sum(2)),
            m_tot: Vector3::new(sum(3), sum(4), sum(5)),
            qm: [sum(6), sum(7), sum(8)],
            cs: sum(9),
            cc: sum(10),
        }
    }

    /// The inertial loads and the flap accelerations for the hub's known motion, the inflow
    /// rates (docs/model.md §3-5; the equations in the module doc, station sums in closed form).
    fn finish_loads(&self, kin: &RotorKinematics, q: &[f64], qd: &[f64], lam: &[f64], sums: BladeSums) -> RotorLoads {
        let BladeSums { f_tot, m_tot, qm: [qm0, qm1c, qm1s], cs, cc } = sums;
        let om = self.omega;
        let omr = om * self.radius;
        let v = kin.v_hub;
        let w = kin.omega_body;
        let at = kin.acc_hub;
        let nw = self.nw as f64;
        let nb = self.blades as f64;
        let scale = nb / nw;
        let (ms, s0, s1, irr) = (self.mode.m_star, self.mode.s0, self.mode.s1, self.i_rr);
        // station harmonics of the rotating-frame rate q̇_j = q̇0 + d1 cos ψ + d2 sin ψ
        let (d1, d2) = (qd[1] + om * q[2], qd[2] - om * q[1]);
        let wxy2 = w.x * w.x + w.y * w.y;
        // generalized forces: aerodynamic (station sums) plus the known inertial forcing
        // −S0 Ã_z − S1 ω_z ω_r − 2Ω S1 ω_r + M*(ω_x² + ω_y²) q, projected on 1, cos ψ, sin ψ
        let qmod = [
            qm0 / nw - s0 * at.z + ms * wxy2 * q[0],
            2.0 * qm1c / nw - s1 * (w.z + 2.0 * om) * w.x + ms * wxy2 * q[1],
            2.0 * qm1s / nw - s1 * (w.z + 2.0 * om) * w.y + ms * wxy2 * q[2],
        ];
        let (wf, z) = (self.mode.omega, self.damping_ratio);
        let c2 = 2.0 * z * wf;
        let k1 = wf * wf - om * om;
        let q_acc = [
            qmod[0] / ms - c2 * qd[0] - wf * wf * q[0],
            qmod[1] / ms - 2.0 * om * qd[2] - k1 * q[1] - c2 * (qd[1] + om * q[2]),
            qmod[2] / ms + 2.0 * om * qd[1] - k1 * q[2] - c2 * (qd[2] - om * q[1]),
        ];
        // known inertial hub loads (module doc): P = Nb S0 q0 k, P' = Nb S0 q̇0 k
        let k = Vector3::z();
        let p = k * (nb * s0 * q[0]);
        let pd = k * (nb * s0 * qd[0]);
        let jm = self.inertia(q);
        let mt = if self.mass_in_airframe { 0.0 } else { nb * self.blade_mass };
        let inertial_force = -at * mt - w.cross(&w.cross(&p)) - w.cross(&pd) * 2.0;
        // Nb⟨∫m ρ × (ω × ρ')⟩ = ω Nb M*⟨q q̇⟩ − Ω Nb (I_rr⟨e_t ω_r⟩ + S1 ω_z⟨e_t q⟩) − k Nb (S1⟨q̇ ω_r⟩ + M* ω_z⟨q q̇⟩)
        let qqd = q[0] * qd[0] + 0.5 * (q[1] * d1 + q[2] * d2);
        let et_wr = Vector3::new(-w.y, w.x, 0.0) * 0.5;
        let et_q = Vector3::new(-q[2], q[1], 0.0) * 0.5;
        let coriolis = w * (nb * ms * qqd)
            - (et_wr * irr + et_q * (s1 * w.z)) * (nb * om)
            - k * (nb * (s1 * 0.5 * (d1 * w.x + d2 * w.y) + ms * w.z * qqd));
        // Nb S1⟨e_t (q̈ + Ω² q)⟩ with the known q̈ harmonics: Nb S1 Ω (q̇1c, q̇1s, 0)
        let flap = Vector3::new(qd[1], qd[2], 0.0) * (nb * s1 * om);
        let inertial_moment = -p.cross(&at) - w.cross(&(jm * w)) - coriolis * 2.0 + flap;
        let aero_force = f_tot * scale;
        let aero_moment = m_tot * scale;
        let thrust = aero_force.z;
        let torque = -aero_moment.z;
        // inflow
        let rho_a = kin.density * self.area() * omr * omr;
        let mu = (v.x * v.x + v.y * v.y).sqrt() / omr;
        let forcing = InflowForcing {
            ct: thrust / rho_a,
            cs: cs * scale / (rho_a * self.radius),
            cc: cc * scale / (rho_a * self.radius),
            mu,
            mu_z: v.z / omr,
            psi_wake: if mu > 1e-9 { (-v.y).atan2(-v.x) } else { 0.0 },
        };
        let lambda_rate = pitt_peters_rates([lam[0], lam[1], lam[2]], &forcing, om, self.uniform_inflow);
        let skew = mu.atan2(lam[0] + forcing.mu_z);
        let mut l = RotorLoads {
            force: Vector3::zeros(),
            moment: Vector3::zeros(),
            aero_force,
            aero_moment,
            inertial_force,
            inertial_moment,
            thrust,
            torque,
            q_modal: [0.0; 3],
            q_acc,
            q_acc_known: q_acc,
            lambda_rate,
            forcing,
            skew,
        };
        self.complete(&mut l, q, qd, &Vector3::zeros(), &Vector3::zeros(), &q_acc);
        l
    }

    /// The rotor's inertia tensor about the hub, rotor frame (module doc):
    /// `J = Nb[(I_rr/2 + M*⟨q²⟩) (x xᵀ + y yᵀ) + I_rr k kᵀ − (S1/2)(q1c (x kᵀ + k xᵀ) + q1s (y kᵀ + k yᵀ))]`.
    pub fn inertia(&self, q: &[f64]) -> Matrix3<f64> {
        let nb = self.blades as f64;
        let (ms, s1, irr) = (self.mode.m_star, self.mode.s1, self.i_rr);
        let q2 = q[0] * q[0] + 0.5 * (q[1] * q[1] + q[2] * q[2]);
        let d = 0.5 * irr + ms * q2;
        let (xz, yz) = (-0.5 * s1 * q[1], -0.5 * s1 * q[2]);
        Matrix3::new(d, 0.0, xz, 0.0, d, yz, xz, yz, irr) * nb
    }

    /// The rotor's symmetric generalized mass in its unknown accelerations `y = (â, ω̇_R, q̈)`
    /// (the hub's acceleration beyond the known part, the body's angular acceleration, both
    /// rotor frame, and the flap accelerations), so that the rotor's d'Alembert loads are
    /// `−(F, M) = M_yy y + …` and its flap rows, weighted Nb, Nb/2, Nb/2, are
    /// `Nb(M* q̈0 + S0 â_z)`, `(Nb/2)(M* q̈1c − S1 ω̇_y)`, `(Nb/2)(M* q̈1s + S1 ω̇_x)`
    /// (module doc, docs/model.md §3).
    pub fn mass_matrix(&self, q: &[f64]) -> SMatrix<f64, 9, 9> {
        let nb = self.blades as f64;
        let (ms, s0, s1) = (self.mode.m_star, self.mode.s0, self.mode.s1);
        let mt = if self.mass_in_airframe { 0.0 } else { nb * self.blade_mass };
        let pz = nb * s0 * q[0];
        // [P]× with P = pz k
        let px = Matrix3::new(0.0, -pz, 0.0, pz, 0.0, 0.0, 0.0, 0.0, 0.0);
        let mut m = SMatrix::<f64, 9, 9>::zeros();
        m.fixed_view_mut::<3, 3>(0, 0).copy_from(&(Matrix3::identity() * mt));
        m.fixed_view_mut::<3, 3>(0, 3).copy_from(&(-px));
        m.fixed_view_mut::<3, 3>(3, 0).copy_from(&px);
        m.fixed_view_mut::<3, 3>(3, 3).copy_from(&self.inertia(q));
        let (c0, c1) = (nb * s0, 0.5 * nb * s1);
        // force z ↔ q̈0; moment y ↔ q̈1c (−); moment x ↔ q̈1s (+)
        m[(2, 6)] = c0;
        m[(6, 2)] = c0;
        m[(4, 7)] = -c1;
        m[(7, 4)] = -c1;
        m[(3, 8)] = c1;
        m[(8, 3)] = c1;
        m[(6, 6)] = nb * ms;
        m[(7, 7)] = 0.5 * nb * ms;
        m[(8, 8)] = 0.5 * nb * ms;
        m
    }

    /// The right-hand side that goes with [`Rotor::mass_matrix`]: the hub loads that do not
    /// depend on the unknown accelerations (aerodynamic and the known inertial ones) and the
    /// weighted flap rows `Nb M* q̈_known0`, `(Nb/2) M* q̈_known1c`, `(Nb/2) M* q̈_known1s`.
    pub fn known_loads(&self, l: &RotorLoads) -> SVector<f64, 9> {
        let nb = self.blades as f64;
        let ms = self.mode.m_star;
        let f = l.aero_force + l.inertial_force;
        let m = l.aero_moment + l.inertial_moment;
        let a = l.q_acc_known;
        SVector::<f64, 9>::from_column_slice(&[
            f.x,
            f.y,
            f.z,
            m.x,
            m.y,
            m.z,
            nb * ms * a[0],
            0.5 * nb * ms * a[1],
            0.5 * nb * ms * a[2],
        ])
    }

    /// Complete the loads with the unknown accelerations of the coupled solution (rotor frame):
    /// `a_hub = â = A(V̇ + ω̇ × r_h)`, `wdot = ω̇_R`, `qdd = q̈`. Sets the total hub loads
    /// `F = F_aero + F_known − Nb m_b â − ω̇ × P − Nb S0 q̈0 k`,
    /// `M = M_aero + M_known − P × â − J ω̇ + (Nb/2) S1 (−q̈1s, q̈1c, 0)`,
    /// the flap accelerations and their Newmark load `Q = M q̈ + C q̇ + K q` (module doc).
    pub fn complete(
        &self,
        l: &mut RotorLoads,
        q: &[f64],
        qd: &[f64],
        a_hub: &Vector3<f64>,
        wdot: &Vector3<f64>,
        qdd: &[f64; 3],
    ) {
        let nb = self.blades as f64;
        let (s0, s1) = (self.mode.s0, self.mode.s1);
        let mt = if self.mass_in_airframe { 0.0 } else { nb * self.blade_mass };
        let p = Vector3::z() * (nb * s0 * q[0]);
        l.force = l.aero_force + l.inertial_force - a_hub * mt - wdot.cross(&p) - Vector3::z() * (nb * s0 * qdd[0]);
        l.moment = l.aero_moment + l.inertial_moment - p.cross(a_hub) - self.inertia(q) * wdot
            + Vector3::new(-qdd[2], qdd[1], 0.0) * (0.5 * nb * s1);
        l.q_acc = *qdd;
        let (m, c, k) = self.mbc_matrices();
        for i in 0..3 {
            l.q_modal[i] = (0..3).map(|j| m[i * 3 + j] * qdd[j] + c[i * 3 + j] * qd[j] + k[i * 3 + j] * q[j]).sum();
        }
    }

    /// Map a body-axes vector into the rotor frame.
    pub fn to_rotor(&self, v: &Vector3<f64>) -> Vector3<f64> {
        self.frame * v
    }
    /// Map a body-axes pseudo-vector (angular velocity) into the rotor frame.
    pub fn to_rotor_pseudo(&self, v: &Vector3<f64>) -> Vector3<f64> {
        self.frame * v * self.det
    }
    /// Hub force and moment about the CG in body axes.
    pub fn body_loads(&self, l: &RotorLoads) -> (Vector3<f64>, Vector3<f64>) {
        let f = self.frame.transpose() * l.force;
        let m = self.frame.transpose() * l.moment * self.det + self.hub.cross(&f);
        (f, m)
    }
}

/// Coefficients of the least-squares polynomial of degree 8 in t² for atan(t) on [0, 1].
const ATAN_C: [f64; 9] = [
    0.9999999842426355,
    -0.3333306678069148,
    0.19992483578500278,
    -0.1420257051168455,
    0.10636754098037052,
    -0.07495445443098941,
    0.04258760746232912,
    -0.016005030501466417,
    0.0028340642984427465,
];

/// `atan2(y, x)` lane by lane by a least-squares polynomial of degree 8 in t² for atan(t) on
/// [0, 1] (maximum error 1.2e-8 rad over the whole circle), several times cheaper than libm's
/// in the rotor's inner loop. Continuous across the octant switches; written with selects
/// only. `atan2(0, 0) = 0`.
#[inline(always)]
pub fn fast_atan2(y: V, x: V) -> V {
    let (ax, ay) = (x.abs(), y.abs());
    let swap = ay.simd_gt(ax);
    let num = swap.select(ax, ay);
    let den = swap.select(ay, ax);
    let den = den.simd_eq(0.0).select(V::splat(1.0), den);
    let t = num / den;
    let t2 = t * t;
    let mut p = V::splat(ATAN_C[8]);
    for k in (0..8).rev() {
        p = p.mul_add(t2, V::splat(ATAN_C[k]));
    }
    let a = t * p;
    let a = swap.select(std::f64::consts::FRAC_PI_2 - a, a);
    let a = x.simd_lt(0.0).select(PI - a, a);
    y.simd_lt(0.0).select(-a, a)
}

/// [`fast_atan2`] of one pair (within 1.2e-8 rad of libm's `atan2`, several times cheaper).
#[inline]
pub fn fast_atan2_scalar(y: f64, x: f64) -> f64 {
    fast_atan2(V::splat(y), V::splat(x)).to_array()[0]
}

/// The flap slopes below which [`small_sin_cos_poly`] is used (the Taylor series' error is
/// below 1e-10 there).
pub const SMALL_SLOPE: f64 = 0.3;

/// `(sin β, cos β)` lane by lane by their Taylor series, accurate to 1e-10 for |β| < [`SMALL_SLOPE`].
#[inline(always)]
pub fn small_sin_cos_poly(b: V) -> (V, V) {
    // Horner in β² of the Taylor series to β⁹ and β⁸
    const S: [f64; 5] = [1.0, -1.0 / 6.0, 1.0 / 120.0, -1.0 / 5040.0, 1.0 / 362880.0];
    const C: [f64; 5] = [1.0, -1.0 / 2.0, 1.0 / 24.0, -1.0 / 720.0, 1.0 / 40320.0];
    let b2 = b * b;
    let (mut s, mut c) = (V::splat(S[4]), V::splat(C[4]));
    for k in (0..4).rev() {
        s = s.mul_add(b2, V::splat(S[k]));
        c = c.mul_add(b2, V::splat(C[k]));
    }
    (b * s, c)
}

#[cfg(test)]
mod tests {
    use super::*;
    #[test]
    fn fast_atan2_matches_libm_everywhere() {
        let mut worst = 0.0f64;
        for i in 0..2000 {
            let a = -PI + 2.0 * PI * (i as f64 + 0.37) / 2000.0;
            for r in [1e-3, 1.0, 250.0] {
                let (y, x) = (r * a.sin(), r * a.cos());
                worst = worst.max((fast_atan2_scalar(y, x) - y.atan2(x)).abs());
            }
        }
        assert!(worst < 2e-8, "worst error {worst}");
        assert_eq!(fast_atan2_scalar(0.0, 0.0), 0.0);
        assert!((fast_atan2_scalar(1.0, -1e-300) - PI / 2.0).abs() < 1e-8);
        // the lanes are independent
        let got = fast_atan2(V::from_array([1.0, -1.0, 0.5, -2.0]), V::from_array([1.0, 1.0, -3.0, -0.1])).to_array();
        for (g, (y, x)) in got.iter().zip([(1.0f64, 1.0), (-1.0, 1.0), (0.5, -3.0), (-2.0, -0.1)]) {
            assert!((g - y.atan2(x)).abs() < 2e-8);
        }
    }
    #[test]
    fn small_sin_cos_matches_libm() {
        for i in -60..=60 {
            let b = i as f64 * 0.005;
            let (s, c) = small_sin_cos_poly(V::splat(b));
            assert!((s.to_array()[0] - b.sin()).abs() < 1e-10 && (c.to_array()[0] - b.cos()).abs() < 1e-10, "{b}");
        }
    }

    /// The element loop written the plain way, one element at a time with libm's atan2 and
    /// sin/cos and the scalar airfoil, straight from the module doc's equations.
    fn reference_sums(
        rotor: &Rotor,
        kin: &RotorKinematics,
        pitch: &PitchInput,
        q: &[f64; 3],
        qd: &[f64; 3],
        lam: &[f64; 3],
    ) -> [f64; 11] {
        let (om, w, v) = (rotor.omega, kin.omega_body, kin.v_hub);
        let mut out = [0.0; 11];
        for ch in &rotor.chunks {
            for l in 0..LANES {
                let g = |x: V| x.to_array()[l];
                let (r, c, s, phi, dphi) = (g(ch.r), g(ch.c), g(ch.s), g(ch.phi), g(ch.dphi));
                if g(ch.weight) == 0.0 {
                    continue;
                }
                let qj = q[0] + q[1] * c + q[2] * s;
                let qdj = qd[0] + (qd[1] + om * q[2]) * c + (qd[2] - om * q[1]) * s;
                let theta = pitch.theta0 + pitch.a1c * g(ch.cp) + pitch.b1c * g(ch.sp)
                    - rotor.tan_delta3 * rotor.dphi_root * qj
                    + g(ch.twist);
                let rho = Vector3::new(r * c, r * s, phi * qj);
                let vel = v
                    + (w + Vector3::new(0.0, 0.0, om)).cross(&rho)
                    + Vector3::new(
                        0.0,
                        0.0,
                        phi * qdj + om * rotor.radius * (lam[0] + g(ch.r_over_r) * (lam[1] * s + lam[2] * c)),
                    );
                let (e_r, e_t) = (Vector3::new(c, s, 0.0), Vector3::new(-s, c, 0.0));
                let (sb, cb) = (dphi * qj).sin_cos();
                let n = Vector3::new(0.0, 0.0, cb) - e_r * sb;
                let (ut, up) = (vel.dot(&e_t), vel.dot(&n));
                let u = (ut * ut + up * up).sqrt();
                let (cl, cd) = rotor.airfoil.coefficients(theta - up.atan2(ut), u / kin.speed_of_sound);
                // the segment's width (the tip segment's differs) and its lift factor (0 beyond B·R)
                let qdyn = 0.5 * kin.density * rotor.chord * rotor.dr * u * u * g(ch.weight);
                let cl = cl * g(ch.lift);
                let (ft, fn_) = (-(qdyn * cd * ut + qdyn * cl * up) / u, (qdyn * cl * ut - qdyn * cd * up) / u);
                let f = e_t * ft + n * fn_;
                let m = rho.cross(&f);
                let vals =
                    [f.x, f.y, f.z, m.x, m.y, m.z, phi * f.z, phi * f.z * c, phi * f.z * s, r * f.z * s, r * f.z * c];
                for (o, x) in out.iter_mut().zip(vals) {
                    *o += x;
                }
            }
        }
        out
    }

    #[test]
    fn simd_element_loop_matches_the_plain_loop() {
        use crate::physics::aircraft::Aircraft;
        use crate::vocabulary::Parameters;
        // Nr·Nw = 7·9 = 63 is not a multiple of the lanes (padding); the tail rotor has the
        // linear airfoil; large flap states take the exact sin/cos path, the high speed puts
        // inboard elements in reverse flow and beyond stall
        let p = Parameters { nr: 7, nw: 9, ..Parameters::default() };
        let heli = crate::physics::helicopter::Helicopter::new(&p, &Aircraft::uh60a()).unwrap();
        let kin = RotorKinematics {
            v_hub: Vector3::new(-80.0, 4.0, 3.0),
            omega_body: Vector3::new(0.1, -0.2, 0.05),
            acc_hub: Vector3::new(0.5, 0.2, 9.8),
            density: 1.1,
            speed_of_sound: 335.0,
        };
        let pitch = PitchInput { theta0: 0.2, a1c: 0.03, b1c: -0.08 };
        for rotor in [&heli.main, &heli.tail] {
            let elements: usize =
                rotor.chunks.iter().map(|c| c.weight.to_array().iter().filter(|w| **w > 0.0).count()).sum();
            assert_eq!(elements, rotor.span_elements() * rotor.nw());
            for q in [[0.02, 0.01, -0.015], [0.9, -0.5, 0.6]] {
                let (qd, lam) = ([0.3, -0.2, 0.1], [0.05, 0.01, -0.02]);
                let reference = reference_sums(rotor, &kin, &pitch, &q, &qd, &lam);
                let sums = match &rotor.airfoil {
                    Airfoil::Tables { grid, cd_increment } => rotor.blade_sums(&kin, &pitch, &q, &qd, &lam, |a, m| {
                        Airfoil::tables_lanes(grid, *cd_increment, a, m)
                    }),
                    Airfoil::Linear { a, cl_max, d0, d1, d2 } => {
                        rotor.blade_sums(&kin, &pitch, &q, &qd, &lam, |x, _| {
                            Airfoil::linear_lanes(*a, *cl_max, *d0, *d1, *d2, x)
                        })
                    }
                };
                let got = [
                    sums.f_tot.x,
                    sums.f_tot.y,
                    sums.f_tot.z,
                    sums.m_tot.x,
                    sums.m_tot.y,
                    sums.m_tot.z,
                    sums.qm[0],
                    sums.qm[1],
                    sums.qm[2],
                    sums.cs,
                    sums.cc,
                ];
                let scale = reference.iter().fold(0.0f64, |m, x| m.max(x.abs()));
                for (i, (g, r)) in got.iter().zip(&reference).enumerate() {
                    // fast_atan2 is within 1.2e-8 rad of atan2; the sums within 1e-6 of their scale
                    assert!((g - r).abs() <= 1e-6 * scale, "sum {i}: {g} against {r} (scale {scale}, q {q:?})");
                }
            }
        }
    }
}

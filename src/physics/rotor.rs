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
//! symmetric `(6 + 3N)²` generalized mass (N modes: [`Rotor::hub_mass`], [`Rotor::flap_coupling`],
//! [`Rotor::flap_mass`]); [`crate::physics::helicopter`]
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
//!
//! ## Several flap modes (docs/model.md §3)
//! With N modes `w = Σ φ_i(r) q_i`, each with three multi-blade coordinates (mode major:
//! q0, q1c, q1s of mode 1, then mode 2, ...). The element kinematics sum the modes; each mode
//! has the equations above with its own `M*_i, S0_i, S1_i, ω_i` and its modal forces
//! `Σ φ_i f_z`; the hub loads sum the modes' `S0_i q_i`, `S1_i q_i`, `M*_i q_i²` (the modes are
//! orthogonal in the blade's mass: `∫mφ_iφ_j = 0`, kept diagonal).

use crate::physics::airfoil::Airfoil;
use crate::physics::blade::{FlapMode, MAX_MODES};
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
    /// The flap modes (1 to [`MAX_MODES`]; the tail rotor's one rigid mode), each normalised
    /// `φ_i(R) = R − e`, orthogonal in the blade's mass (docs/model.md §3).
    pub modes: Vec<FlapMode>,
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
    /// Slope φ' of the first mode at the tip (tip-path-plane angle = Σ φ_i'(R) q_i) and at the
    /// root (δ3 coupling).
    pub dphi_tip: f64,
    pub dphi_root: f64,
    /// φ_i'(R) and φ_i'(root) of every mode (the first [`Rotor::n_modes`] are used).
    pub dphi_tips: [f64; MAX_MODES],
    pub dphi_roots: [f64; MAX_MODES],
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
    phi: [V; MAX_MODES],
    dphi: [V; MAX_MODES],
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
    phi: [f64; MAX_MODES],
    dphi: [f64; MAX_MODES],
    twist: f64,
    c: f64,
    s: f64,
    cp: f64,
    sp: f64,
    weight: f64,
    lift: f64,
}

/// The sums of the blade-element loop (aerodynamic parts only): force and moment about the
/// hub in the rotor frame, modal forces Σφ_i f_z (·1, ·cos ψ, ·sin ψ) of each mode i (mode
/// major), lift moments Σ r f_z (·sin ψ, ·cos ψ).
#[derive(Debug, Clone, Copy)]
struct BladeSums {
    f_tot: Vector3<f64>,
    m_tot: Vector3<f64>,
    qm: [f64; 3 * MAX_MODES],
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
    /// ([`Rotor::mbc_matrices`]) that gives the flap accelerations `q_acc`, N m; mode major
    /// (q0, q1c, q1s of mode 1, then mode 2, ...), the first `3 n_modes` used.
    pub q_modal: [f64; 3 * MAX_MODES],
    /// Flap accelerations (q̈0, q̈1c, q̈1s of each mode), 1/s².
    pub q_acc: [f64; 3 * MAX_MODES],
    /// The flap accelerations with the unknown accelerations zero (the right-hand side of the
    /// coupled flap rows), 1/s².
    pub q_acc_known: [f64; 3 * MAX_MODES],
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
    /// The flap modes, 1 to [`MAX_MODES`] (see [`Rotor::modes`]).
    pub modes: Vec<FlapMode>,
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
        assert!(!s.modes.is_empty() && s.modes.len() <= MAX_MODES, "1 to MAX_MODES flap modes");
        let per_mode = |f: &dyn Fn(&FlapMode) -> f64| {
            let mut out = [0.0; MAX_MODES];
            for (o, m) in out.iter_mut().zip(&s.modes) {
                *o = f(m);
            }
            out
        };
        type Span = (f64, [f64; MAX_MODES], [f64; MAX_MODES], f64, f64, f64);
        let span: Vec<Span> = segments
            .iter()
            .map(|&(r, width, lift)| {
                let h = 0.5 * width * dr;
                let twist = (s.twist)((r - h) / s.radius, (r + h) / s.radius);
                (r, per_mode(&|m| m.phi(r)), per_mode(&|m| m.dphi(r)), twist, width, lift)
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
                let lane = |f: &dyn Fn(&ElementData) -> f64| V::from_array([f(&e[0]), f(&e[1]), f(&e[2]), f(&e[3])]);
                let modes = |f: fn(&ElementData, usize) -> f64| core::array::from_fn(|i| lane(&|d| f(d, i)));
                ElementChunk {
                    r: lane(&|d| d.r),
                    r_over_r: lane(&|d| d.r_over_r),
                    phi: modes(|d, i| d.phi[i]),
                    dphi: modes(|d, i| d.dphi[i]),
                    twist: lane(&|d| d.twist),
                    c: lane(&|d| d.c),
                    s: lane(&|d| d.s),
                    cp: lane(&|d| d.cp),
                    sp: lane(&|d| d.sp),
                    weight: lane(&|d| d.weight),
                    lift: lane(&|d| d.lift),
                }
            })
            .collect();
        let dphi_tips = per_mode(&|m| m.dphi(s.radius));
        let dphi_roots = per_mode(&|m| if m.is_rigid() { 1.0 } else { m.dphi(m.root + 1e-6) });
        let (dphi_tip, dphi_root) = (dphi_tips[0], dphi_roots[0]);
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
            dphi_tips,
            dphi_roots,
            modes: s.modes,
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

    /// Number of flap modes.
    pub fn n_modes(&self) -> usize {
        self.modes.len()
    }

    /// `Σ_i f(i)` over the modes, the first term first (one mode: `f(0)` itself).
    fn msum(&self, f: impl Fn(usize) -> f64) -> f64 {
        (1..self.modes.len()).fold(f(0), |a, i| a + f(i))
    }

    /// `Σ_i f(i)` of vectors over the modes, the first term first.
    fn vsum(&self, f: impl Fn(usize) -> Vector3<f64>) -> Vector3<f64> {
        (1..self.modes.len()).fold(f(0), |a, i| a + f(i))
    }

    /// The constant multi-blade structural matrices `M, C, K` of mode `i` (row-major 3×3, see
    /// the module doc), so that `M q̈ + C q̇ + K q = Q` (docs/model.md §3); the rotor's are block
    /// diagonal in the modes (orthogonal in the blade's mass and stiffness).
    pub fn mbc_matrices(&self, i: usize) -> ([f64; 9], [f64; 9], [f64; 9]) {
        let ms = self.modes[i].m_star;
        let (w, o, z) = (self.modes[i].omega, self.omega, self.damping_ratio);
        let c2 = 2.0 * z * w;
        let m = [ms, 0.0, 0.0, 0.0, ms, 0.0, 0.0, 0.0, ms];
        let c = [ms * c2, 0.0, 0.0, 0.0, ms * c2, ms * 2.0 * o, 0.0, -ms * 2.0 * o, ms * c2];
        let k = [ms * w * w, 0.0, 0.0, 0.0, ms * (w * w - o * o), ms * c2 * o, 0.0, -ms * c2 * o, ms * (w * w - o * o)];
        (m, c, k)
    }

    /// Loads of the rotor at one instant: blade-element summation, modal forces, flap
    /// accelerations, hub loads and inflow rates (docs/model.md §3-5), for the hub's known
    /// motion (see [`RotorLoads`]).
    /// `q`, `qd`: multi-blade flap coordinates and rates, mode major (q0, q1c, q1s of mode 1,
    /// then mode 2, ...; `3 n_modes` each); `lam`: (λ0, λ1s, λ1c).
    pub fn loads(&self, kin: &RotorKinematics, pitch: &PitchInput, q: &[f64], qd: &[f64], lam: &[f64]) -> RotorLoads {
        // one monomorphic element loop per number of modes
        let sums = match self.modes.len() {
            1 => self.sums_of::<1>(kin, pitch, q, qd, lam),
            2 => self.sums_of::<2>(kin, pitch, q, qd, lam),
            3 => self.sums_of::<3>(kin, pitch, q, qd, lam),
            _ => self.sums_of::<4>(kin, pitch, q, qd, lam),
        };
        self.finish_loads(kin, q, qd, lam, sums)
    }

    /// [`Rotor::blade_sums`] with `NM` modes and the rotor's airfoil.
    fn sums_of<const NM: usize>(
        &self,
        kin: &RotorKinematics,
        pitch: &PitchInput,
        q: &[f64],
        qd: &[f64],
        lam: &[f64],
    ) -> BladeSums {
        // the airfoil's `match` hoisted out of the element loop: one monomorphic loop per model
        match &self.airfoil {
            Airfoil::Tables { grid, cd_increment } => {
                let inc = *cd_increment;
                self.blade_sums::<NM, _>(kin, pitch, q, qd, lam, |alpha, mach| {
                    Airfoil::tables_lanes(grid, inc, alpha, mach)
                })
            }
            Airfoil::Linear { a, cl_max, d0, d1, d2 } => {
                let (a, cl_max, d0, d1, d2) = (*a, *cl_max, *d0, *d1, *d2);
                self.blade_sums::<NM, _>(kin, pitch, q, qd, lam, |alpha, _| {
                    Airfoil::linear_lanes(a, cl_max, d0, d1, d2, alpha)
                })
            }
        }
    }

    /// The blade-element summation over all Nr × Nw elements with the section coefficients
    /// `coeff(α, M)` of [`LANES`] elements at a time (docs/model.md §4; the equations in the module
    /// doc), for `NM` flap modes. Per element: flap `w = Σ φ_i q_ij`, slope `β = Σ φ_i' q_ij`,
    /// rate `ẇ = Σ φ_i q̇_ij` with the rotating-frame `q_ij = q0_i + q1c_i cos ψ + q1s_i sin ψ`;
    /// velocity `V_el`; `U_T`, `U_P`; α, M; lift and drag; the element force
    /// `f = F_t e_t + F_n n` and its moment `ρ × f`. The inertial modal forces of each station are
    /// added in closed form by the caller ([`Rotor::finish_loads`]). Written without branches in
    /// the element loop, except the rare exact fallbacks (|β| ≥ 0.3 rad: libm sin/cos; the linear
    /// airfoil beyond stall), decided per chunk.
    #[inline]
    fn blade_sums<const NM: usize, C: Fn(V, V) -> (V, V)>(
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
        // per mode: (q0, q1c, q1s) and the rotating-frame rate's harmonics
        let qm: [[V; 3]; NM] = core::array::from_fn(|i| [k(q[3 * i]), k(q[3 * i + 1]), k(q[3 * i + 2])]);
        let qdm: [[V; 3]; NM] = core::array::from_fn(|i| {
            [k(qd[3 * i]), k(qd[3 * i + 1] + om * q[3 * i + 2]), k(qd[3 * i + 2] - om * q[3 * i + 1])]
        });
        let theta_root: [f64; NM] = core::array::from_fn(|i| self.tan_delta3 * self.dphi_roots[i]);
        let zero = V::splat(0.0);
        // lane-wise accumulators: force, moment, Σ r f_z·(s, c), then Σφ_i f_z·(1, c, s) per mode
        let mut acc = [zero; 8 + 3 * MAX_MODES];
        for ch in &self.chunks {
            let (c, s, r) = (ch.c, ch.s, ch.r);
            let qj = qm[0][0] + qm[0][1] * c + qm[0][2] * s;
            let qdj = qdm[0][0] + qdm[0][1] * c + qdm[0][2] * s;
            let mut pz = ch.phi[0] * qj;
            let mut beta = ch.dphi[0] * qj;
            let mut wdot = ch.phi[0] * qdj;
            let mut pitch_flap = theta_root[0] * qj;
            for i in 1..NM {
                let qj = qm[i][0] + qm[i][1] * c + qm[i][2] * s;
                let qdj = qdm[i][0] + qdm[i][1] * c + qdm[i][2] * s;
                pz += ch.phi[i] * qj;
                beta += ch.dphi[i] * qj;
                wdot += ch.phi[i] * qdj;
                pitch_flap += theta_root[i] * qj;
            }
            let theta = pitch.theta0 + pitch.a1c * ch.cp + pitch.b1c * ch.sp - pitch_flap + ch.twist;
            let lam_j = lam[1] * s + lam[2] * c;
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
            let rez = r * ez;
            for (a, x) in acc.iter_mut().zip([
                ex,
                ey,
                ez,
                py * ez - pz * ey,
                pz * ex - px * ez,
                px * ey - py * ex,
                rez * s,
                rez * c,
            ]) {
                *a += x;
            }
            for i in 0..NM {
                let qa = ch.phi[i] * ez;
                acc[8 + 3 * i] += qa;
                acc[9 + 3 * i] += qa * c;
                acc[10 + 3 * i] += qa * s;
            }
        }
        let sum = |i: usize| acc[i].reduce_add();
        let mut qsum = [0.0; 3 * MAX_MODES];
        for (i, x) in qsum.iter_mut().enumerate().take(3 * NM) {
            *x = sum(8 + i);
        }
        BladeSums {
            f_tot: Vector3::new(sum(0), sum(1), sum(2)),
            m_tot: Vector3::new(sum(3), sum(4), sum(5)),
            qm: qsum,
            cs: sum(6),
            cc: sum(7),
        }
    }

    /// The inertial loads and the flap accelerations for the hub's known motion, the inflow
    /// rates (docs/model.md §3-5; the equations in the module doc, station sums in closed form,
    /// each mode with its own `M*_i, S0_i, S1_i, ω_i`).
    fn finish_loads(&self, kin: &RotorKinematics, q: &[f64], qd: &[f64], lam: &[f64], sums: BladeSums) -> RotorLoads {
        let BladeSums { f_tot, m_tot, qm, cs, cc } = sums;
        let om = self.omega;
        let omr = om * self.radius;
        let v = kin.v_hub;
        let w = kin.omega_body;
        let at = kin.acc_hub;
        let nw = self.nw as f64;
        let nb = self.blades as f64;
        let scale = nb / nw;
        let irr = self.i_rr;
        let n = self.modes.len();
        let wxy2 = w.x * w.x + w.y * w.y;
        let z = self.damping_ratio;
        let mut q_acc = [0.0; 3 * MAX_MODES];
        // station harmonics of each mode's rotating-frame rate q̇_j = q̇0 + d1 cos ψ + d2 sin ψ,
        // and ⟨q q̇⟩ (without M*)
        let (mut d1, mut d2, mut qqd) = ([0.0; MAX_MODES], [0.0; MAX_MODES], [0.0; MAX_MODES]);
        for i in 0..n {
            let (ms, s0, s1) = (self.modes[i].m_star, self.modes[i].s0, self.modes[i].s1);
            let (qi, qdi) = (&q[3 * i..3 * i + 3], &qd[3 * i..3 * i + 3]);
            let (qm0, qm1c, qm1s) = (qm[3 * i], qm[3 * i + 1], qm[3 * i + 2]);
            (d1[i], d2[i]) = (qdi[1] + om * qi[2], qdi[2] - om * qi[1]);
            qqd[i] = qi[0] * qdi[0] + 0.5 * (qi[1] * d1[i] + qi[2] * d2[i]);
            // generalized forces: aerodynamic (station sums) plus the known inertial forcing
            // −S0 Ã_z − S1 ω_z ω_r − 2Ω S1 ω_r + M*(ω_x² + ω_y²) q, projected on 1, cos ψ, sin ψ
            let qmod = [
                qm0 / nw - s0 * at.z + ms * wxy2 * qi[0],
                2.0 * qm1c / nw - s1 * (w.z + 2.0 * om) * w.x + ms * wxy2 * qi[1],
                2.0 * qm1s / nw - s1 * (w.z + 2.0 * om) * w.y + ms * wxy2 * qi[2],
            ];
            let wf = self.modes[i].omega;
            let c2 = 2.0 * z * wf;
            let k1 = wf * wf - om * om;
            q_acc[3 * i] = qmod[0] / ms - c2 * qdi[0] - wf * wf * qi[0];
            q_acc[3 * i + 1] = qmod[1] / ms - 2.0 * om * qdi[2] - k1 * qi[1] - c2 * (qdi[1] + om * qi[2]);
            q_acc[3 * i + 2] = qmod[2] / ms + 2.0 * om * qdi[1] - k1 * qi[2] - c2 * (qdi[2] - om * qi[1]);
        }
        let md = |i: usize| &self.modes[i];
        // known inertial hub loads (module doc): P = Nb Σ S0_i q0_i k, P' = Nb Σ S0_i q̇0_i k
        let k = Vector3::z();
        let p = k * self.msum(|i| nb * md(i).s0 * q[3 * i]);
        let pd = k * self.msum(|i| nb * md(i).s0 * qd[3 * i]);
        let jm = self.inertia(q);
        let mt = if self.mass_in_airframe { 0.0 } else { nb * self.blade_mass };
        let inertial_force = -at * mt - w.cross(&w.cross(&p)) - w.cross(&pd) * 2.0;
        // Nb⟨∫m ρ × (ω × ρ')⟩ = ω Nb Σ M*⟨q q̇⟩ − Ω Nb (I_rr⟨e_t ω_r⟩ + Σ S1 ω_z⟨e_t q⟩) − k Nb Σ (S1⟨q̇ ω_r⟩ + M* ω_z⟨q q̇⟩)
        let et_wr = Vector3::new(-w.y, w.x, 0.0) * 0.5;
        let et_q_s1 = self.vsum(|i| Vector3::new(-q[3 * i + 2], q[3 * i + 1], 0.0) * 0.5 * (md(i).s1 * w.z));
        let coriolis = w * self.msum(|i| nb * md(i).m_star * qqd[i])
            - (et_wr * irr + et_q_s1) * (nb * om)
            - k * (nb * self.msum(|i| md(i).s1 * 0.5 * (d1[i] * w.x + d2[i] * w.y) + md(i).m_star * w.z * qqd[i]));
        // Nb Σ S1⟨e_t (q̈ + Ω² q)⟩ with the known q̈ harmonics: Nb Σ S1 Ω (q̇1c, q̇1s, 0)
        let flap = self.vsum(|i| Vector3::new(qd[3 * i + 1], qd[3 * i + 2], 0.0) * (nb * md(i).s1 * om));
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
            q_modal: [0.0; 3 * MAX_MODES],
            q_acc,
            q_acc_known: q_acc,
            lambda_rate,
            forcing,
            skew,
        };
        self.complete(&mut l, q, qd, &Vector3::zeros(), &Vector3::zeros(), &q_acc[..3 * n]);
        l
    }

    /// The rotor's inertia tensor about the hub, rotor frame (module doc):
    /// `J = Nb[(I_rr/2 + Σ M*_i⟨q_i²⟩) (x xᵀ + y yᵀ) + I_rr k kᵀ − Σ (S1_i/2)(q1c_i (x kᵀ + k xᵀ) + q1s_i (y kᵀ + k yᵀ))]`
    /// (the modes orthogonal in the blade's mass: `⟨w²⟩ = Σ M*_i⟨q_i²⟩`).
    pub fn inertia(&self, q: &[f64]) -> Matrix3<f64> {
        let nb = self.blades as f64;
        let irr = self.i_rr;
        let w2 = self.msum(|i| {
            let qi = &q[3 * i..3 * i + 3];
            self.modes[i].m_star * (qi[0] * qi[0] + 0.5 * (qi[1] * qi[1] + qi[2] * qi[2]))
        });
        let d = 0.5 * irr + w2;
        let xz = self.msum(|i| -0.5 * self.modes[i].s1 * q[3 * i + 1]);
        let yz = self.msum(|i| -0.5 * self.modes[i].s1 * q[3 * i + 2]);
        Matrix3::new(d, 0.0, xz, 0.0, d, yz, xz, yz, irr) * nb
    }

    /// The hub block of the rotor's symmetric generalized mass in its unknown accelerations
    /// `y = (â, ω̇_R, q̈)` (the hub's acceleration beyond the known part, the body's angular
    /// acceleration, both rotor frame, and the flap accelerations), so that the rotor's
    /// d'Alembert loads are `−(F, M) = M_yy y + …`: `[m_t 𝟙, −[P]×; [P]×, J]` (module doc,
    /// docs/model.md §3). With [`Rotor::flap_coupling`] and [`Rotor::flap_mass`] it is the
    /// `(6 + 3N)²` generalized mass: the flap rows of mode i, weighted Nb, Nb/2, Nb/2, are
    /// `Nb(M*_i q̈0_i + S0_i â_z)`, `(Nb/2)(M*_i q̈1c_i − S1_i ω̇_y)`, `(Nb/2)(M*_i q̈1s_i + S1_i ω̇_x)`.
    pub fn hub_mass(&self, q: &[f64]) -> SMatrix<f64, 6, 6> {
        let nb = self.blades as f64;
        let mt = if self.mass_in_airframe { 0.0 } else { nb * self.blade_mass };
        let pz = self.msum(|i| nb * self.modes[i].s0 * q[3 * i]);
        // [P]× with P = pz k
        let px = Matrix3::new(0.0, -pz, 0.0, pz, 0.0, 0.0, 0.0, 0.0, 0.0);
        let mut m = SMatrix::<f64, 6, 6>::zeros();
        m.fixed_view_mut::<3, 3>(0, 0).copy_from(&(Matrix3::identity() * mt));
        m.fixed_view_mut::<3, 3>(0, 3).copy_from(&(-px));
        m.fixed_view_mut::<3, 3>(3, 0).copy_from(&px);
        m.fixed_view_mut::<3, 3>(3, 3).copy_from(&self.inertia(q));
        m
    }

    /// The generalized mass between the hub's `(â, ω̇_R)` (rows) and mode i's `q̈` (columns):
    /// force z ↔ q̈0: `Nb S0_i`; moment y ↔ q̈1c: `−Nb S1_i/2`; moment x ↔ q̈1s: `+Nb S1_i/2`.
    pub fn flap_coupling(&self, i: usize) -> SMatrix<f64, 6, 3> {
        let nb = self.blades as f64;
        let (c0, c1) = (nb * self.modes[i].s0, 0.5 * nb * self.modes[i].s1);
        let mut m = SMatrix::<f64, 6, 3>::zeros();
        m[(2, 0)] = c0;
        m[(4, 1)] = -c1;
        m[(3, 2)] = c1;
        m
    }

    /// The diagonal generalized mass of mode i's weighted flap rows: `Nb M*, (Nb/2) M*, (Nb/2) M*`
    /// (the modes orthogonal in the blade's mass).
    pub fn flap_mass(&self, i: usize) -> [f64; 3] {
        let nb = self.blades as f64;
        let ms = self.modes[i].m_star;
        [nb * ms, 0.5 * nb * ms, 0.5 * nb * ms]
    }

    /// The right-hand side that goes with [`Rotor::hub_mass`]: the hub loads that do not depend
    /// on the unknown accelerations (aerodynamic and the known inertial ones), and the weighted
    /// flap rows `Nb M*_i q̈_known0_i`, `(Nb/2) M*_i q̈_known1c_i`, `(Nb/2) M*_i q̈_known1s_i` (mode major).
    pub fn known_loads(&self, l: &RotorLoads) -> (SVector<f64, 6>, [f64; 3 * MAX_MODES]) {
        let f = l.aero_force + l.inertial_force;
        let m = l.aero_moment + l.inertial_moment;
        let a = l.q_acc_known;
        let mut rows = [0.0; 3 * MAX_MODES];
        for i in 0..self.modes.len() {
            let w = self.flap_mass(i);
            for j in 0..3 {
                rows[3 * i + j] = w[j] * a[3 * i + j];
            }
        }
        (SVector::<f64, 6>::from_column_slice(&[f.x, f.y, f.z, m.x, m.y, m.z]), rows)
    }

    /// Complete the loads with the unknown accelerations of the coupled solution (rotor frame):
    /// `a_hub = â = A(V̇ + ω̇ × r_h)`, `wdot = ω̇_R`, `qdd = q̈` (mode major). Sets the total hub loads
    /// `F = F_aero + F_known − Nb m_b â − ω̇ × P − Nb Σ S0_i q̈0_i k`,
    /// `M = M_aero + M_known − P × â − J ω̇ + (Nb/2) Σ S1_i (−q̈1s_i, q̈1c_i, 0)`,
    /// the flap accelerations and their Newmark load `Q = M q̈ + C q̇ + K q` (module doc).
    pub fn complete(
        &self,
        l: &mut RotorLoads,
        q: &[f64],
        qd: &[f64],
        a_hub: &Vector3<f64>,
        wdot: &Vector3<f64>,
        qdd: &[f64],
    ) {
        let nb = self.blades as f64;
        let n = self.modes.len();
        let md = |i: usize| &self.modes[i];
        let mt = if self.mass_in_airframe { 0.0 } else { nb * self.blade_mass };
        let p = Vector3::z() * self.msum(|i| nb * md(i).s0 * q[3 * i]);
        let mut force =
            l.aero_force + l.inertial_force - a_hub * mt - wdot.cross(&p) - Vector3::z() * (nb * md(0).s0 * qdd[0]);
        let mut moment = l.aero_moment + l.inertial_moment - p.cross(a_hub) - self.inertia(q) * wdot
            + Vector3::new(-qdd[2], qdd[1], 0.0) * (0.5 * nb * md(0).s1);
        for i in 1..n {
            force -= Vector3::z() * (nb * md(i).s0 * qdd[3 * i]);
            moment += Vector3::new(-qdd[3 * i + 2], qdd[3 * i + 1], 0.0) * (0.5 * nb * md(i).s1);
        }
        l.force = force;
        l.moment = moment;
        l.q_acc[..3 * n].copy_from_slice(&qdd[..3 * n]);
        for b in 0..n {
            let (m, c, k) = self.mbc_matrices(b);
            let (qb, qdb, qddb) = (&q[3 * b..3 * b + 3], &qd[3 * b..3 * b + 3], &qdd[3 * b..3 * b + 3]);
            for i in 0..3 {
                l.q_modal[3 * b + i] =
                    (0..3).map(|j| m[i * 3 + j] * qddb[j] + c[i * 3 + j] * qdb[j] + k[i * 3 + j] * qb[j]).sum();
            }
        }
    }

    /// The tip-path-plane angles `Σ_i φ_i'(R) (q0, q1c, q1s)_i` of the flap coordinates `q`
    /// (mode major), rad (docs/model.md §3).
    pub fn tip_flap(&self, q: &[f64]) -> [f64; 3] {
        core::array::from_fn(|j| self.msum(|i| self.dphi_tips[i] * q[3 * i + j]))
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
                let (r, c, s, phi, dphi) = (g(ch.r), g(ch.c), g(ch.s), g(ch.phi[0]), g(ch.dphi[0]));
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
                    Airfoil::Tables { grid, cd_increment } => {
                        rotor.blade_sums::<1, _>(&kin, &pitch, &q, &qd, &lam, |a, m| {
                            Airfoil::tables_lanes(grid, *cd_increment, a, m)
                        })
                    }
                    Airfoil::Linear { a, cl_max, d0, d1, d2 } => {
                        rotor.blade_sums::<1, _>(&kin, &pitch, &q, &qd, &lam, |x, _| {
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

    #[test]
    fn newmark_matrices_are_the_flap_equations_of_loads() {
        // `mbc_matrices` (the Newmark system M q̈ + C q̇ + K q = Q, Q = `q_modal`) and `loads`'
        // q_acc are two writings of the multi-blade flap equations of the module doc: they agree to
        // roundoff, with and without structural damping, for the elastic and the rigid mode
        use crate::physics::aircraft::Aircraft;
        use crate::vocabulary::Parameters;
        let kin = RotorKinematics {
            v_hub: Vector3::new(-50.0, 4.0, 3.0),
            omega_body: Vector3::new(0.1, -0.2, 0.05),
            acc_hub: Vector3::new(0.5, 0.2, -9.8),
            density: 1.1,
            speed_of_sound: 335.0,
        };
        let pitch = PitchInput { theta0: 0.2, a1c: 0.03, b1c: -0.08 };
        let (q, qd, lam) = ([0.05, 0.01, -0.02], [0.3, -0.2, 0.1], [0.05, 0.01, -0.02]);
        for elastic in [true, false] {
            let p = Parameters { nr: 5, nw: 8, elastic_blade: elastic, ..Parameters::default() };
            let heli = crate::physics::helicopter::Helicopter::new(&p, &Aircraft::uh60a()).unwrap();
            for zeta in [0.0, 0.03] {
                for base in [&heli.main, &heli.tail] {
                    let rotor = Rotor { damping_ratio: zeta, ..base.clone() };
                    let l = rotor.loads(&kin, &pitch, &q, &qd, &lam);
                    let (m, c, k) = rotor.mbc_matrices(0);
                    for i in 0..3 {
                        let terms: Vec<f64> = (0..3)
                            .flat_map(|j| [m[3 * i + j] * l.q_acc[j], c[3 * i + j] * qd[j], k[3 * i + j] * q[j]])
                            .collect();
                        let scale = terms.iter().fold(l.q_modal[i].abs(), |a, t| a.max(t.abs()));
                        let lhs: f64 = terms.iter().sum();
                        assert!(
                            (lhs - l.q_modal[i]).abs() <= 1e-12 * scale,
                            "elastic {elastic}, ζ {zeta}, row {i}: M q̈ + C q̇ + K q = {lhs}, Q = {}",
                            l.q_modal[i]
                        );
                    }
                }
            }
        }
    }
}

//! Blade flap structural dynamics: the flap modes of a main-rotor blade, clamped or hinged
//! (docs/model.md §3). This file: the FE model and the first mode of the paper's clamped blade;
//! [`modes`] (re-exported here): several modes, the hinged root with its spring, the
//! `blade_frequency` semantics and the modal integrals of a multi-mode rotor.
//!
//! # Model
//!
//! A blade is a beam from its root at radius `e` (flap hinge or clamp) to its tip `R`, with
//! piecewise-constant mass per length `m(r)` and flap bending stiffness `EI(r)`
//! ([`BladeStructure`]). Rotating at `Ω` (rad/s) it carries the centrifugal tension
//!
//! ```text
//! T(r) = Ω² ∫_r^R m(s) s ds        (exact: T is piecewise quadratic in r)
//! ```
//!
//! and its small out-of-plane (flap) motion `w(r, t)` obeys
//!
//! ```text
//! (EI w'')'' − (T w')' + m ẅ = 0 .
//! ```
//!
//! ## Finite elements
//!
//! Two-node Euler–Bernoulli elements with Hermite-cubic shape functions, DOFs `(w, w')` per node.
//! On an element of length `h`, with `ξ = (r − r_a)/h ∈ [0, 1]`,
//!
//! ```text
//! N1 = 1 − 3ξ² + 2ξ³      N2 = h (ξ − 2ξ² + ξ³)
//! N3 = 3ξ² − 2ξ³          N4 = h (−ξ² + ξ³)
//! w(r) = N1 w_a + N2 w'_a + N3 w_b + N4 w'_b
//! ```
//!
//! and the element matrices are
//!
//! ```text
//! K_b = ∫ EI N''ᵀ N'' dr        (bending)
//! K_g = ∫ T  N'ᵀ  N'  dr        (geometric stiffness from the centrifugal tension)
//! M   = ∫ m  Nᵀ   N   dr        (consistent mass)
//! ```
//!
//! Every integral is split at the breakpoints of the piecewise-constant data lying inside the
//! element and evaluated with 4-point Gauss–Legendre quadrature on each piece. On a piece `m`,
//! `EI` are constant and `T` is quadratic in `r`, so the integrands are polynomials of degree
//! ≤ 6 and the quadrature is exact: the tension varying along the element is integrated
//! exactly, and the mesh need not coincide with the data breakpoints.
//!
//! ## Mesh
//!
//! Nodes are placed at the data breakpoints, except that a breakpoint closer than 0.3 of the
//! nominal element length `(R − r_0)/n_elements` to the previous node (or to the tip) is
//! dropped; each remaining interval is split into equal elements of about the nominal length.
//! The element count is therefore close to, not exactly, `n_elements`. Tiny bays (the UH-60A
//! data have a 1.9 mm hinge-fitting bay of zero mass and zero EI and a 2.6 mm bay of
//! 1338 kg/m) are thereby *merged* into a neighbouring element: their mass and stiffness are
//! integrated exactly, and a zero-EI bay narrower than an element is bridged by the
//! C¹-continuous element field (it does not become an internal hinge). A zero mass
//! is floored at `1e-12 × max(m)` in the mass matrix only (so that `M` stays positive
//! definite even for a long massless bay); tension and modal integrals use the true mass.
//!
//! ## Boundary conditions
//!
//! * [`RootCondition::Hinged`]: `w(r_0) = 0`, slope free (articulated blade, pinned at the
//!   flap hinge `r_0 = s.r_m[0]`). [`BladeRoot::Hinged`] pins it at any hinge offset inside the
//!   data, with a rotational hinge spring `Kβ` on the root slope ([`modes`]).
//! * [`RootCondition::Clamped`]: `w = w' = 0`. Leading bays with `EI = 0` (hinge fittings) are
//!   read as rigid hardware belonging to the clamp: the clamp acts at the first breakpoint
//!   where `EI > 0` and `φ ≡ 0` inboard of it. The mode's `root` is still `s.r_m[0]`, so the
//!   normalisation `φ(R) = R − e` keeps `e = s.r_m[0]` for both root conditions.
//!
//! ## Eigenproblem
//!
//! With `K = s·K_b + K_g (+ K_s)` (`s` = EI scale factor, `K_s` the hinge spring), the free DOFs satisfy
//! `K φ = ω² M φ`. We factor `M = L Lᵀ` (Cholesky) and solve the standard symmetric problem
//! `(L⁻¹ K L⁻ᵀ) y = ω² y` with `nalgebra::SymmetricEigen`, then `φ = L⁻ᵀ y`.
//! `L⁻¹ K_b L⁻ᵀ` and `L⁻¹ K_g L⁻ᵀ` are formed once, so an evaluation at another `s` or `Ω` costs
//! one symmetric eigenvalue solve; the modes are its eigenvectors in ascending order.
//!
//! ## Stiffness scaling
//!
//! [`elastic_mode`] scales `EI(r)` by one factor `s` such that the first rotating frequency
//! equals a target. `ω₁(s)` increases monotonically with `s`; the root of
//! `ln ω₁(e^x) − ln ω_target` is bracketed in `x = ln s` by decades and then found by
//! Illinois false position (a safeguarded secant). As `s → 0` the blade becomes a clamped
//! string whose frequency, the *floor* [`frequency_floor`], is slightly above `Ω`
//! (UH-60A: 1.0378 Ω with the default mesh, tending to the hinged-string value ≈ 1.035 Ω as the
//! mesh is refined, because the clamped slope stiffens the first element of the FE string);
//! targets below `floor·(1 + 1e-3)` are rejected with [`BladeError::BelowFloor`]. The same search
//! on another mode (the hinged blade's first elastic mode) serves [`BladeModel::ei_scale_for`],
//! which names the attainable range ([`BladeError::Unattainable`]).
//!
//! ## Mode normalisation and modal integrals
//!
//! Modes are scaled so that `φ(R) = R − e`: the modal coordinate `q` is then an equivalent flap
//! angle in rad (the rigid articulated blade is exactly `φ = r − e`). With it
//!
//! ```text
//! m_star = ∫_e^R m φ² dr,   s0 = ∫_e^R m φ dr,   s1 = ∫_e^R m φ r dr
//! ```
//!
//! evaluated with the element shape functions (exact Gauss quadrature as above). For the rigid
//! blade `m_star = Iβ`, `s0 = Sβ`, `s1 = Iβ + e·Sβ`.
//!
//! ## Rigid articulated blade
//!
//! [`rigid_mode`]: hinge at `e`, optional hinge spring `Kβ`, `φ = r − e`,
//! `ω² = Ω² (1 + e·Sβ/Iβ) + Kβ/Iβ` (UH-60A GenHel values give 1.035/rev).

use nalgebra::{DMatrix, DVector, SymmetricEigen};
use std::fmt;

mod modes;
pub use modes::{flap_modes, Attainable, BladeModel, BladeModes, BladeRoot, MAX_MODES};

/// Nominal number of elements (38 for the UH-60A data). Against a 320-element reference the
/// UH-60A hinged flap1 is converged to 3e-7, flap2 to 3e-8, and the EI scale for a clamped
/// 46.39 rad/s target to 3.4e-5 (test `element_count_convergence`); the uniform non-rotating
/// cantilever is exact to 1e-7 with 16 elements already.
pub const DEFAULT_ELEMENTS: usize = 40;

/// Relative margin above the floor below which a target frequency is rejected.
const FLOOR_MARGIN: f64 = 1e-3;

/// Piecewise-constant spanwise blade properties: r_m has N+1 increasing boundaries (m, from rotor centre), the others N values.
#[derive(Clone, Debug)]
pub struct BladeStructure {
    pub r_m: Vec<f64>,
    pub mass_per_length: Vec<f64>,
    pub ei_flap: Vec<f64>,
}

/// Root boundary condition of the elastic blade (docs/model.md §3).
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum RootCondition {
    /// `w = w' = 0` at the root (hingeless / equivalent elastic blade).
    Clamped,
    /// `w = 0`, slope free (articulated blade pinned at the flap hinge).
    Hinged,
}

/// A first flap mode, elastic or rigid (docs/model.md §3), normalised so that `φ(R) = R − e`.
#[derive(Clone, Debug)]
pub struct FlapMode {
    /// Rotating natural frequency, rad/s.
    pub omega: f64,
    /// Rotor speed Ω used, rad/s.
    pub rotor_speed: f64,
    /// Root radius e (hinge / clamp), m.
    pub root: f64,
    /// Tip radius R, m.
    pub tip: f64,
    /// `∫ m φ² dr`, kg·m² (Iβ for the rigid blade).
    pub m_star: f64,
    /// `∫ m φ dr`, kg·m (Sβ for the rigid blade).
    pub s0: f64,
    /// `∫ m φ r dr`, kg·m² (Iβ + e·Sβ for the rigid blade).
    pub s1: f64,
    /// Factor applied to EI (1 for rigid).
    pub ei_scale: f64,
    /// Node radii of the FE mesh (empty for the rigid blade).
    nodes: Vec<f64>,
    /// Nodal values of φ.
    w: Vec<f64>,
    /// Nodal slopes dφ/dr.
    dw: Vec<f64>,
    rigid: bool,
}

impl FlapMode {
    /// Mode shape φ at radius `r` (m, from the rotor centre); 0 for `r <= root` (docs/model.md §3).
    /// Beyond the tip the shape is continued linearly with the tip slope.
    pub fn phi(&self, r: f64) -> f64 {
        if r <= self.root {
            return 0.0;
        }
        if self.rigid {
            return r - self.root;
        }
        let n = self.nodes.len();
        if r >= self.tip {
            return self.w[n - 1] + self.dw[n - 1] * (r - self.tip);
        }
        if r <= self.nodes[0] {
            return 0.0; // inboard of a clamp moved to the first EI > 0 point
        }
        let (i, xi, h) = self.locate(r);
        let nn = shape(xi, h);
        nn[0] * self.w[i] + nn[1] * self.dw[i] + nn[2] * self.w[i + 1] + nn[3] * self.dw[i + 1]
    }

    /// Slope dφ/dr at radius `r`; 0 for `r < root`, the outboard limit at `r = root`
    /// (docs/model.md §3).
    pub fn dphi(&self, r: f64) -> f64 {
        if r < self.root {
            return 0.0;
        }
        if self.rigid {
            return 1.0;
        }
        let n = self.nodes.len();
        if r >= self.tip {
            return self.dw[n - 1];
        }
        if r < self.nodes[0] {
            return 0.0;
        }
        let (i, xi, h) = self.locate(r);
        let d = dshape(xi, h);
        d[0] * self.w[i] + d[1] * self.dw[i] + d[2] * self.w[i + 1] + d[3] * self.dw[i + 1]
    }

    /// True for the rigid articulated blade of [`rigid_mode`] (docs/model.md §3).
    pub fn is_rigid(&self) -> bool {
        self.rigid
    }

    /// Element index, local coordinate and length for `nodes[0] <= r < tip`.
    fn locate(&self, r: f64) -> (usize, f64, f64) {
        let n = self.nodes.len();
        let j = self.nodes.partition_point(|&x| x <= r); // first node > r
        let i = j.saturating_sub(1).min(n - 2);
        let h = self.nodes[i + 1] - self.nodes[i];
        (i, (r - self.nodes[i]) / h, h)
    }
}

/// Errors of the blade-mode construction (docs/model.md §3).
#[derive(Debug, Clone, PartialEq)]
pub enum BladeError {
    /// The requested first flap frequency is below what an elastic blade can reach.
    BelowFloor { requested: f64, floor: f64 },
    /// A parameter is non-finite or out of range.
    InvalidParameter { name: &'static str, value: f64 },
    /// The stiffness-scaling root search failed.
    NoConvergence,
    /// `blade_frequency` is outside what the tuned mode (number `mode`, from 1) can reach by
    /// scaling EI: the attainable range is `min` to `max` (`None`: no upper limit).
    Unattainable { mode: usize, requested: f64, min: f64, max: Option<f64> },
}

impl fmt::Display for BladeError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            BladeError::BelowFloor { requested, floor } => write!(
                f,
                "requested first flap frequency {requested:.4} rad/s is below the floor \
                 {floor:.4} rad/s of the clamped elastic blade (EI -> 0, tension only); \
                 use a target above {floor:.4} rad/s or the rigid articulated blade"
            ),
            BladeError::InvalidParameter { name, value } => {
                write!(f, "invalid blade parameter {name} = {value}")
            }
            BladeError::NoConvergence => {
                write!(f, "blade stiffness scaling did not converge")
            }
            BladeError::Unattainable { mode, requested, min, max } => {
                let range = match max {
                    Some(max) => format!("{min:.4} to {max:.4} rad/s"),
                    None => format!("{min:.4} rad/s and above (no upper limit)"),
                };
                write!(
                    f,
                    "blade_frequency {requested:.4} rad/s cannot be reached by flap mode {mode}, the mode it \
                     sets, by scaling EI: the attainable range is {range}; 0 keeps the blade's own stiffness"
                )
            }
        }
    }
}

impl std::error::Error for BladeError {}

// ---------------------------------------------------------------------------------------------
// Shape functions and quadrature
// ---------------------------------------------------------------------------------------------

const GAUSS_X: [f64; 4] =
    [-0.861_136_311_594_052_6, -0.339_981_043_584_856_3, 0.339_981_043_584_856_3, 0.861_136_311_594_052_6];
const GAUSS_W: [f64; 4] =
    [0.347_854_845_137_453_8, 0.652_145_154_862_546_1, 0.652_145_154_862_546_1, 0.347_854_845_137_453_8];

fn shape(xi: f64, h: f64) -> [f64; 4] {
    let x2 = xi * xi;
    let x3 = x2 * xi;
    [1.0 - 3.0 * x2 + 2.0 * x3, h * (xi - 2.0 * x2 + x3), 3.0 * x2 - 2.0 * x3, h * (x3 - x2)]
}

fn dshape(xi: f64, h: f64) -> [f64; 4] {
    let x2 = xi * xi;
    [(6.0 * x2 - 6.0 * xi) / h, 1.0 - 4.0 * xi + 3.0 * x2, (6.0 * xi - 6.0 * x2) / h, 3.0 * x2 - 2.0 * xi]
}

fn ddshape(xi: f64, h: f64) -> [f64; 4] {
    [(12.0 * xi - 6.0) / (h * h), (6.0 * xi - 4.0) / h, (6.0 - 12.0 * xi) / (h * h), (6.0 * xi - 2.0) / h]
}

/// Piecewise data prepared for quadrature.
struct Data<'a> {
    s: &'a BladeStructure,
    /// `tail[k] = Σ_{j>k} m_j (r_{j+1}² − r_j²)/2`, so `T/Ω² = tail[k] + m_k (r_{k+1}² − r²)/2`.
    tail: Vec<f64>,
}

impl<'a> Data<'a> {
    fn new(s: &'a BladeStructure) -> Self {
        let n = s.mass_per_length.len();
        let mut tail = vec![0.0; n];
        for k in (0..n.saturating_sub(1)).rev() {
            let (a, b) = (s.r_m[k + 1], s.r_m[k + 2]);
            tail[k] = tail[k + 1] + s.mass_per_length[k + 1] * 0.5 * (b * b - a * a);
        }
        Data { s, tail }
    }

    /// Calls `f(r, weight, m, EI, T/Ω²)` at the exact quadrature points of `[a, b]`.
    fn quad(&self, a: f64, b: f64, mut f: impl FnMut(f64, f64, f64, f64, f64)) {
        let r = &self.s.r_m;
        for k in 0..self.s.mass_per_length.len() {
            let lo = r[k].max(a);
            let hi = r[k + 1].min(b);
            if hi <= lo {
                continue;
            }
            let (m, ei) = (self.s.mass_per_length[k], self.s.ei_flap[k]);
            let (c, d) = (0.5 * (lo + hi), 0.5 * (hi - lo));
            let rk1 = r[k + 1];
            for g in 0..4 {
                let x = c + d * GAUSS_X[g];
                let t = self.tail[k] + m * 0.5 * (rk1 * rk1 - x * x);
                f(x, d * GAUSS_W[g], m, ei, t);
            }
        }
    }
}

fn validate(s: &BladeStructure) -> Result<(), BladeError> {
    let n = s.mass_per_length.len();
    if n == 0 || s.r_m.len() != n + 1 {
        return Err(BladeError::InvalidParameter { name: "r_m.len", value: s.r_m.len() as f64 });
    }
    if s.ei_flap.len() != n {
        return Err(BladeError::InvalidParameter { name: "ei_flap.len", value: s.ei_flap.len() as f64 });
    }
    for (i, &r) in s.r_m.iter().enumerate() {
        if !r.is_finite() || r < 0.0 || (i > 0 && r <= s.r_m[i - 1]) {
            return Err(BladeError::InvalidParameter { name: "r_m", value: r });
        }
    }
    for &m in &s.mass_per_length {
        if !m.is_finite() || m < 0.0 {
            return Err(BladeError::InvalidParameter { name: "mass_per_length", value: m });
        }
    }
    for &ei in &s.ei_flap {
        if !ei.is_finite() || ei < 0.0 {
            return Err(BladeError::InvalidParameter { name: "ei_flap", value: ei });
        }
    }
    let mmax = s.mass_per_length.iter().cloned().fold(0.0, f64::max);
    if mmax <= 0.0 {
        return Err(BladeError::InvalidParameter { name: "mass_per_length", value: mmax });
    }
    if s.ei_flap.iter().all(|&e| e <= 0.0) {
        return Err(BladeError::InvalidParameter { name: "ei_flap", value: 0.0 });
    }
    Ok(())
}

fn check_positive(name: &'static str, v: f64) -> Result<(), BladeError> {
    if v.is_finite() && v > 0.0 {
        Ok(())
    } else {
        Err(BladeError::InvalidParameter { name, value: v })
    }
}

fn check_nonneg(name: &'static str, v: f64) -> Result<(), BladeError> {
    if v.is_finite() && v >= 0.0 {
        Ok(())
    } else {
        Err(BladeError::InvalidParameter { name, value: v })
    }
}

// ---------------------------------------------------------------------------------------------
// FE model
// ---------------------------------------------------------------------------------------------

/// The FE model reduced to the free DOFs and transformed to standard form.
#[derive(Clone)]
struct Model {
    nodes: Vec<f64>,
    /// Number of constrained leading DOFs (1 hinged, 2 clamped).
    n_fixed: usize,
    /// The radius `e` of the modes' normalisation `φ(R) = R − e` (the hinge; `s.r_m[0]` clamped).
    root: f64,
    /// Cholesky factor of the free mass matrix.
    l: DMatrix<f64>,
    /// `L⁻¹ K_b L⁻ᵀ`, `L⁻¹ K_g L⁻ᵀ` (K_g for Ω = 1).
    a_b: DMatrix<f64>,
    a_g: DMatrix<f64>,
    /// `L⁻¹ K_s L⁻ᵀ` of a hinge spring (None without one).
    a_s: Option<DMatrix<f64>>,
}

fn build_mesh(s: &BladeStructure, start: f64, n_elements: usize) -> Vec<f64> {
    let tip = *s.r_m.last().unwrap();
    let h0 = (tip - start) / n_elements.max(1) as f64;
    let mut keys = vec![start];
    for &b in &s.r_m {
        if b > start && b - keys.last().unwrap() >= 0.3 * h0 && tip - b >= 0.3 * h0 {
            keys.push(b);
        }
    }
    keys.push(tip);
    let mut nodes = vec![start];
    for w in keys.windows(2) {
        let n = ((w[1] - w[0]) / h0).round().max(1.0) as usize;
        for j in 1..=n {
            nodes.push(if j == n { w[1] } else { w[0] + (w[1] - w[0]) * j as f64 / n as f64 });
        }
    }
    nodes
}

/// Radius where the FE model starts: the hinge, or for a clamped root the first breakpoint
/// with EI > 0 (leading zero-EI bays are rigid fittings of the clamp).
fn fe_start(s: &BladeStructure, root: &BladeRoot) -> f64 {
    match root {
        BladeRoot::Hinged { offset, .. } => *offset,
        BladeRoot::Clamped => {
            let k = s.ei_flap.iter().position(|&e| e > 0.0).unwrap_or(0);
            s.r_m[k]
        }
    }
}

impl RootCondition {
    /// The root of [`fe_frequencies`] and [`elastic_mode_unscaled`]: hinged at `s.r_m[0]` without a spring.
    fn at(self, s: &BladeStructure) -> BladeRoot {
        match self {
            RootCondition::Clamped => BladeRoot::Clamped,
            RootCondition::Hinged => BladeRoot::Hinged { offset: s.r_m[0], spring: 0.0 },
        }
    }
}

impl Model {
    fn new(s: &BladeStructure, root: RootCondition, n_elements: usize) -> Model {
        Model::with_root(s, &root.at(s), n_elements)
    }

    /// Assembles the FE model; `root` is valid for `s` ([`BladeRoot::check`]).
    fn with_root(s: &BladeStructure, root: &BladeRoot, n_elements: usize) -> Model {
        let data = Data::new(s);
        let start = fe_start(s, root);
        let nodes = build_mesh(s, start, n_elements);
        let ndof = 2 * nodes.len();
        let mmax = s.mass_per_length.iter().cloned().fold(0.0, f64::max);
        let mfloor = 1e-12 * mmax;
        let mut kb = DMatrix::<f64>::zeros(ndof, ndof);
        let mut kg = DMatrix::<f64>::zeros(ndof, ndof);
        let mut mm = DMatrix::<f64>::zeros(ndof, ndof);
        for e in 0..nodes.len() - 1 {
            let (a, b) = (nodes[e], nodes[e + 1]);
            let h = b - a;
            let mut ke_b = [[0.0; 4]; 4];
            let mut ke_g = [[0.0; 4]; 4];
            let mut me = [[0.0; 4]; 4];
            data.quad(a, b, |r, wt, m, ei, t| {
                let xi = (r - a) / h;
                let n = shape(xi, h);
                let d = dshape(xi, h);
                let dd = ddshape(xi, h);
                let m = m.max(mfloor);
                for i in 0..4 {
                    for j in 0..4 {
                        ke_b[i][j] += wt * ei * dd[i] * dd[j];
                        ke_g[i][j] += wt * t * d[i] * d[j];
                        me[i][j] += wt * m * n[i] * n[j];
                    }
                }
            });
            for i in 0..4 {
                for j in 0..4 {
                    let (gi, gj) = (2 * e + i, 2 * e + j);
                    kb[(gi, gj)] += ke_b[i][j];
                    kg[(gi, gj)] += ke_g[i][j];
                    mm[(gi, gj)] += me[i][j];
                }
            }
        }
        let (n_fixed, root_radius, spring) = match *root {
            BladeRoot::Hinged { offset, spring } => (1, offset, spring),
            BladeRoot::Clamped => (2, s.r_m[0], 0.0),
        };
        let nf = ndof - n_fixed;
        let sub = |a: &DMatrix<f64>| a.view((n_fixed, n_fixed), (nf, nf)).into_owned();
        let mf = sub(&mm);
        let chol = nalgebra::Cholesky::new(mf).expect("blade mass matrix is not positive definite");
        let l = chol.l();
        let transform = |k: DMatrix<f64>| -> DMatrix<f64> {
            // L⁻¹ K L⁻ᵀ = L⁻¹ (L⁻¹ K)ᵀ for symmetric K.
            let x = l.solve_lower_triangular(&k).expect("singular Cholesky factor");
            let mut a = l.solve_lower_triangular(&x.transpose()).expect("singular Cholesky factor");
            let at = a.transpose();
            a += at;
            a *= 0.5;
            a
        };
        let a_b = transform(sub(&kb));
        let a_g = transform(sub(&kg));
        // the hinge spring Kβ on the root slope, the first free DOF of a hinged root
        let a_s = (spring > 0.0).then(|| {
            let mut ks = DMatrix::<f64>::zeros(nf, nf);
            ks[(0, 0)] = spring;
            transform(ks)
        });
        Model { nodes, n_fixed, root: root_radius, l, a_b, a_g, a_s }
    }

    fn matrix(&self, rotor_speed: f64, ei_scale: f64) -> DMatrix<f64> {
        let a = &self.a_b * ei_scale + &self.a_g * (rotor_speed * rotor_speed);
        match &self.a_s {
            Some(a_s) => a + a_s,
            None => a,
        }
    }

    /// Ascending ω² values.
    fn eigenvalues(&self, rotor_speed: f64, ei_scale: f64) -> Vec<f64> {
        let mut v: Vec<f64> = self.matrix(rotor_speed, ei_scale).symmetric_eigenvalues().iter().cloned().collect();
        v.sort_by(|a, b| a.partial_cmp(b).unwrap());
        v
    }

    fn first_omega(&self, rotor_speed: f64, ei_scale: f64) -> f64 {
        self.omega(rotor_speed, ei_scale, 0)
    }

    /// The frequency of mode `k` (0-based, ascending), rad/s.
    fn omega(&self, rotor_speed: f64, ei_scale: f64, k: usize) -> f64 {
        self.eigenvalues(rotor_speed, ei_scale)[k].max(0.0).sqrt()
    }

    /// Number of free DOFs (the most modes the model has).
    fn dofs(&self) -> usize {
        self.a_b.nrows()
    }

    /// First mode, normalised and with its modal integrals.
    fn first_mode(&self, s: &BladeStructure, rotor_speed: f64, ei_scale: f64) -> FlapMode {
        self.modes(s, rotor_speed, ei_scale, 1).pop().expect("one mode")
    }

    /// The first `n` modes (ascending frequency), normalised and with their modal integrals.
    fn modes(&self, s: &BladeStructure, rotor_speed: f64, ei_scale: f64, n: usize) -> Vec<FlapMode> {
        let eig = SymmetricEigen::new(self.matrix(rotor_speed, ei_scale));
        // ascending; of equal values the first index (a stable sort)
        let mut order: Vec<usize> = (0..eig.eigenvalues.len()).collect();
        order.sort_by(|&a, &b| eig.eigenvalues[a].partial_cmp(&eig.eigenvalues[b]).unwrap());
        order
            .iter()
            .take(n)
            .map(|&i| {
                let y: DVector<f64> = eig.eigenvectors.column(i).into_owned();
                self.mode_from(s, rotor_speed, ei_scale, eig.eigenvalues[i], &y)
            })
            .collect()
    }

    /// The mode of the standard-form eigenvector `y` with eigenvalue `lam` = ω²: `φ = L⁻ᵀ y`,
    /// scaled to `φ(R) = R − e`, and its modal integrals.
    fn mode_from(&self, s: &BladeStructure, rotor_speed: f64, ei_scale: f64, lam: f64, y: &DVector<f64>) -> FlapMode {
        let x = self.l.tr_solve_lower_triangular(y).expect("singular Cholesky factor");
        let nn = self.nodes.len();
        let mut full = vec![0.0; 2 * nn];
        for (i, v) in x.iter().enumerate() {
            full[self.n_fixed + i] = *v;
        }
        let root = self.root;
        let tip = *s.r_m.last().unwrap();
        let scale = (tip - root) / full[2 * nn - 2];
        let w: Vec<f64> = (0..nn).map(|i| full[2 * i] * scale).collect();
        let dw: Vec<f64> = (0..nn).map(|i| full[2 * i + 1] * scale).collect();
        let mut mode = FlapMode {
            omega: lam.max(0.0).sqrt(),
            rotor_speed,
            root,
            tip,
            m_star: 0.0,
            s0: 0.0,
            s1: 0.0,
            ei_scale,
            nodes: self.nodes.clone(),
            w,
            dw,
            rigid: false,
        };
        let data = Data::new(s);
        let (mut ms, mut s0, mut s1) = (0.0, 0.0, 0.0);
        for e in 0..nn - 1 {
            let (a, b) = (self.nodes[e], self.nodes[e + 1]);
            let h = b - a;
            data.quad(a, b, |r, wt, m, _, _| {
                let n = shape((r - a) / h, h);
                let p = n[0] * mode.w[e] + n[1] * mode.dw[e] + n[2] * mode.w[e + 1] + n[3] * mode.dw[e + 1];
                ms += wt * m * p * p;
                s0 += wt * m * p;
                s1 += wt * m * p * r;
            });
        }
        mode.m_star = ms;
        mode.s0 = s0;
        mode.s1 = s1;
        mode
    }
}

// ---------------------------------------------------------------------------------------------
// Public functions
// ---------------------------------------------------------------------------------------------

/// All natural frequencies (rad/s, ascending, first n_modes) of the FE model with EI scaled by ei_scale.
///
/// docs/model.md §3. `n_elements` is the nominal element count (see the module doc on the mesh);
/// fewer than `n_modes` values are returned if the model has fewer DOFs.
///
/// # Panics
/// On invalid structure data, negative or non-finite `rotor_speed` / `ei_scale`, or
/// `n_elements == 0`.
pub fn fe_frequencies(
    s: &BladeStructure,
    rotor_speed: f64,
    ei_scale: f64,
    root: RootCondition,
    n_elements: usize,
    n_modes: usize,
) -> Vec<f64> {
    assert_valid(s, rotor_speed, n_elements);
    if let Err(e) = check_nonneg("ei_scale", ei_scale) {
        panic!("{e}");
    }
    let model = Model::new(s, root, n_elements);
    model.eigenvalues(rotor_speed, ei_scale).into_iter().take(n_modes).map(|l| l.max(0.0).sqrt()).collect()
}

fn assert_valid(s: &BladeStructure, rotor_speed: f64, n_elements: usize) {
    let r = validate(s)
        .and_then(|_| check_nonneg("rotor_speed", rotor_speed))
        .and_then(|_| check_positive("n_elements", n_elements as f64));
    if let Err(e) = r {
        panic!("{e}");
    }
}

/// Lowest frequency reachable as EI -> 0 (clamped root), rad/s.
///
/// docs/model.md §3: the first frequency of the FE model with the bending stiffness removed
/// (`ei_scale = 0`, tension only), clamped at the first point with EI > 0. It is the limit of
/// [`elastic_mode`]'s scaling and lies slightly above `Ω` (the hinged string has `ω = Ω` for
/// zero offset); it is a property of the discretisation too (the clamped slope makes the
/// FE string a little stiffer than the continuous one).
///
/// # Panics
/// On invalid structure data, negative or non-finite `rotor_speed`, or `n_elements == 0`.
pub fn frequency_floor(s: &BladeStructure, rotor_speed: f64, n_elements: usize) -> f64 {
    assert_valid(s, rotor_speed, n_elements);
    Model::new(s, RootCondition::Clamped, n_elements).first_omega(rotor_speed, 0.0)
}

/// The elastic first flap mode with EI scaled to meet target_omega (clamped at s.r_m[0]).
///
/// docs/model.md §3. One factor `ei_scale` multiplies EI(r) everywhere so that the first rotating
/// frequency equals `target_omega` (relative accuracy ~1e-9, the eigenvalue round-off). Leading zero-EI bays are rigid
/// parts of the clamp (see the module doc).
///
/// # Errors
/// * [`BladeError::InvalidParameter`] for invalid structure data, a non-finite or negative
///   `rotor_speed`, a non-finite or non-positive `target_omega`, or `n_elements == 0`;
/// * [`BladeError::BelowFloor`] if `target_omega < floor·(1 + 1e-3)`, with
///   floor = [`frequency_floor`];
/// * [`BladeError::NoConvergence`] if the root search fails (not expected).
pub fn elastic_mode(
    s: &BladeStructure,
    rotor_speed: f64,
    target_omega: f64,
    n_elements: usize,
) -> Result<FlapMode, BladeError> {
    validate(s)?;
    check_nonneg("rotor_speed", rotor_speed)?;
    check_positive("target_omega", target_omega)?;
    check_positive("n_elements", n_elements as f64)?;
    let model = Model::new(s, RootCondition::Clamped, n_elements);
    let scale = model.scale_for(rotor_speed, target_omega, 0)?;
    Ok(model.first_mode(s, rotor_speed, scale))
}

impl Model {
    /// The EI scale that gives mode `k` (0-based) the frequency `target_omega` at `rotor_speed`
    /// (module doc, "Stiffness scaling"): `ω_k(s)` does not decrease with `s` (`K_b` is positive
    /// semi-definite), so the root of `ln ω_k(e^x) − ln ω_target` is bracketed in `x = ln s` by
    /// decades and found by Illinois false position. A target below `ω_k(0)·(1 + 1e-3)` is
    /// [`BladeError::BelowFloor`] with floor `ω_k(0)`.
    fn scale_for(&self, rotor_speed: f64, target_omega: f64, k: usize) -> Result<f64, BladeError> {
        let floor = self.omega(rotor_speed, 0.0, k);
        if target_omega < floor * (1.0 + FLOOR_MARGIN) {
            return Err(BladeError::BelowFloor { requested: target_omega, floor });
        }
        let ln_t = target_omega.ln();
        let g = |x: f64| self.omega(rotor_speed, x.exp(), k).ln() - ln_t;
        // Bracket in x = ln s by decades.
        let step = std::f64::consts::LN_10;
        let (mut xa, mut fa, mut xb, mut fb);
        let f0 = g(0.0);
        if f0 == 0.0 {
            return Ok(1.0);
        }
        if f0 < 0.0 {
            xa = 0.0;
            fa = f0;
            xb = step;
            fb = g(xb);
            while fb < 0.0 {
                xa = xb;
                fa = fb;
                xb += step;
                if xb > 40.0 * step {
                    return Err(BladeError::NoConvergence);
                }
                fb = g(xb);
            }
        } else {
            xb = 0.0;
            fb = f0;
            xa = -step;
            fa = g(xa);
            while fa > 0.0 {
                xb = xa;
                fb = fa;
                xa -= step;
                if xa < -40.0 * step {
                    return Err(BladeError::BelowFloor { requested: target_omega, floor });
                }
                fa = g(xa);
            }
        }
        // Illinois false position on [xa, xb], fa < 0 < fb.
        let mut side = 0i32;
        for _ in 0..200 {
            let x = (xa * fb - xb * fa) / (fb - fa);
            let fx = g(x);
            if fx.abs() < 1e-13 || (xb - xa).abs() < 1e-13 {
                return Ok(x.exp());
            }
            if fx < 0.0 {
                xa = x;
                fa = fx;
                if side == -1 {
                    fb *= 0.5;
                }
                side = -1;
            } else {
                xb = x;
                fb = fx;
                if side == 1 {
                    fa *= 0.5;
                }
                side = 1;
            }
        }
        Err(BladeError::NoConvergence)
    }
}

/// The elastic mode with the blade's own EI (scale 1).
///
/// docs/model.md §3. `Hinged` pins the blade at `s.r_m[0]` (articulated blade, the UH-60A fan plot);
/// `Clamped` clamps it (at the first point with EI > 0).
///
/// # Panics
/// On invalid structure data, negative or non-finite `rotor_speed`, or `n_elements == 0`.
pub fn elastic_mode_unscaled(s: &BladeStructure, rotor_speed: f64, root: RootCondition, n_elements: usize) -> FlapMode {
    assert_valid(s, rotor_speed, n_elements);
    Model::new(s, root, n_elements).first_mode(s, rotor_speed, 1.0)
}

/// Rigid articulated blade: hinge at `root`, hinge spring `k_beta` (N·m/rad),
/// `φ = r − e`, `ω² = Ω²(1 + e·Sβ/Iβ) + Kβ/Iβ` (docs/model.md §3).
///
/// `s_beta` is the first mass moment about the hinge (kg·m), `i_beta` the flap inertia about
/// the hinge (kg·m²); `m_star = Iβ`, `s0 = Sβ`, `s1 = Iβ + e·Sβ`.
///
/// # Panics
/// If `i_beta <= 0`, `tip <= root`, or any input is non-finite or (except `s_beta`) negative.
pub fn rigid_mode(root: f64, tip: f64, rotor_speed: f64, s_beta: f64, i_beta: f64, k_beta: f64) -> FlapMode {
    let r = check_nonneg("root", root)
        .and_then(|_| check_positive("tip - root", tip - root))
        .and_then(|_| check_nonneg("rotor_speed", rotor_speed))
        .and_then(|_| {
            if s_beta.is_finite() {
                Ok(())
            } else {
                Err(BladeError::InvalidParameter { name: "s_beta", value: s_beta })
            }
        })
        .and_then(|_| check_positive("i_beta", i_beta))
        .and_then(|_| check_nonneg("k_beta", k_beta));
    if let Err(e) = r {
        panic!("{e}");
    }
    let w2 = rotor_speed * rotor_speed * (1.0 + root * s_beta / i_beta) + k_beta / i_beta;
    FlapMode {
        omega: w2.max(0.0).sqrt(),
        rotor_speed,
        root,
        tip,
        m_star: i_beta,
        s0: s_beta,
        s1: i_beta + root * s_beta,
        ei_scale: 1.0,
        nodes: Vec::new(),
        w: Vec::new(),
        dw: Vec::new(),
        rigid: true,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn uniform(root: f64, tip: f64, m: f64, ei: f64) -> BladeStructure {
        BladeStructure { r_m: vec![root, tip], mass_per_length: vec![m], ei_flap: vec![ei] }
    }

    fn uh60a() -> BladeStructure {
        let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("resources/uh60a.json");
        let text = std::fs::read_to_string(&path).expect("read resources/uh60a.json");
        let v: serde_json::Value = serde_json::from_str(&text).expect("parse uh60a.json");
        let b = &v["blade_structure"];
        let get = |k: &str| -> Vec<f64> { b[k].as_array().unwrap().iter().map(|x| x.as_f64().unwrap()).collect() };
        BladeStructure {
            r_m: get("r_m"),
            mass_per_length: get("mass_per_length_kg_per_m"),
            ei_flap: get("ei_flap_n_m2"),
        }
    }

    const TWO_PI: f64 = 2.0 * std::f64::consts::PI;

    /// UH-60A blade natural frequencies against rotor speed, x = Ω/Ω0 with Ω0 = 27 rad/s,
    /// frequencies in Hz: (x, flap1_Hz, flap2_Hz). Copied from
    /// data/reference/uh60a_fanplot_bowen_davies.csv — source: ptrbortolotti/SONATA
    /// jobs/VariSpeed/uh60a_data_blade/fanplot_uh60a_bowen-davies-PhD.txt (digitised from the
    /// Bowen-Davies PhD thesis, UMD).
    const FANPLOT: [(f64, f64, f64); 11] = [
        (0.0, 0.311802, 3.14801),
        (0.1, 0.45936, 3.42893),
        (0.2, 0.95377, 3.98267),
        (0.3, 1.37672, 4.80109),
        (0.4, 1.78818, 5.72076),
        (0.5, 2.1961, 6.75091),
        (0.6, 2.6883, 7.7574),
        (0.7, 3.14798, 8.90787),
        (0.8, 3.58287, 9.9531),
        (0.9, 4.00726, 11.0895),
        (1.0, 4.48634, 12.2069),
    ];
    const OMEGA0: f64 = 27.0;

    /// Exact first root of 1 + cos βL cosh βL = 0.
    const BETA1_L: f64 = 1.875_104_068_711_961;

    fn rel(a: f64, b: f64) -> f64 {
        (a - b).abs() / b.abs()
    }

    // 1. Non-rotating uniform cantilever: ω1 = (β1 L)² √(EI/(m L⁴)) = 3.516 √(EI/(m L⁴)).
    #[test]
    fn nonrotating_cantilever_and_convergence() {
        let (l, m, ei) = (5.0, 12.0, 2.0e5);
        let s = uniform(0.0, l, m, ei);
        let exact = BETA1_L * BETA1_L * (ei / (m * l.powi(4))).sqrt();
        let mut prev = f64::INFINITY;
        for n in [1usize, 2, 4, 8, 16] {
            let w = fe_frequencies(&s, 0.0, 1.0, RootCondition::Clamped, n, 1)[0];
            let err = rel(w, exact);
            eprintln!("non-rotating cantilever: {n:3} elements, rel. error {err:.3e}");
            assert!(err < prev, "error must decrease with refinement");
            assert!(w >= exact * (1.0 - 1e-12), "FE (Rayleigh-Ritz) is an upper bound");
            prev = err;
        }
        let w = fe_frequencies(&s, 0.0, 1.0, RootCondition::Clamped, DEFAULT_ELEMENTS, 1)[0];
        assert!(rel(w, exact) < 1e-3);
        assert!(rel(w / (ei / (m * l.powi(4))).sqrt(), 3.516) < 1e-3);
    }

    // 2. Rotating uniform cantilever (root at 0): Southwell ω² = ω_nr² + K Ω².
    #[test]
    fn rotating_cantilever_southwell() {
        let s = uniform(0.0, 1.0, 1.0, 1.0);
        let w_nr = fe_frequencies(&s, 0.0, 1.0, RootCondition::Clamped, DEFAULT_ELEMENTS, 1)[0];
        let mut ks = Vec::new();
        for ratio in [0.01, 0.1, 0.5, 1.0, 2.0, 5.0] {
            let om = ratio * w_nr;
            let w = fe_frequencies(&s, om, 1.0, RootCondition::Clamped, DEFAULT_ELEMENTS, 1)[0];
            let k = (w * w - w_nr * w_nr) / (om * om);
            eprintln!("Southwell: Ω/ω_nr = {ratio:4}: K = {k:.5}");
            ks.push(k);
        }
        // Stiff-beam limit: first-order perturbation of the non-rotating mode,
        // K = ∫ T φ'² dr / ∫ m φ² dr with T = (1 − x²)/2 and the analytic cantilever mode φ,
        // evaluated here by midpoint quadrature independently of the FE model (≈ 1.1933).
        let b = BETA1_L;
        let sig = (b.cosh() + b.cos()) / (b.sinh() + b.sin());
        let n = 20000;
        let (mut num, mut den) = (0.0, 0.0);
        for i in 0..n {
            let x = (i as f64 + 0.5) / n as f64;
            let z = b * x;
            let p = z.cosh() - z.cos() - sig * (z.sinh() - z.sin());
            let dp = b * (z.sinh() + z.sin() - sig * (z.cosh() - z.cos()));
            num += 0.5 * (1.0 - x * x) * dp * dp;
            den += p * p;
        }
        let k0 = num / den;
        eprintln!("Southwell K(Ω→0) from the analytic mode: {k0:.5}");
        assert!(rel(k0, 1.1933) < 1e-4);
        assert!(rel(ks[0], k0) < 1e-4, "K(Ω→0) = {}", ks[0]);
        // Over the practical range Ω ≤ ω_nr, K stays within 2% of 1.19 ...
        for &k in &ks[..4] {
            assert!(rel(k, 1.19) < 0.02, "K = {k}");
        }
        // ... and K is monotone, tending to 1 (string, ω = Ω) for a very soft beam.
        for w in ks.windows(2) {
            assert!(w[1] < w[0]);
        }
        assert!(ks[5] > 1.0);
    }

    // 3. Hinged uniform blade with EI -> 0 is a rotating string: ω = Ω for e = 0, and with an
    //    offset close to the rigid-blade value √(1 + 3e/(2(R−e))) Ω.
    #[test]
    fn hinged_string_limit() {
        let om = 27.0;
        let s = uniform(0.0, 8.0, 10.0, 1.0e5);
        let w = fe_frequencies(&s, om, 0.0, RootCondition::Hinged, DEFAULT_ELEMENTS, 1)[0];
        // φ = r solves the string exactly, and the cubic elements contain it.
        assert!(rel(w, om) < 1e-9, "ω/Ω = {}", w / om);
        let w = fe_frequencies(&s, om, 1e-8, RootCondition::Hinged, DEFAULT_ELEMENTS, 1)[0];
        assert!(rel(w, om) < 1e-6);
        for e in [0.2, 0.4, 0.8] {
            let (r, m) = (8.0, 10.0);
            let s = uniform(e, r, m, 1.0e5);
            let w = fe_frequencies(&s, om, 0.0, RootCondition::Hinged, DEFAULT_ELEMENTS, 1)[0];
            let rigid = (1.0 + 1.5 * e / (r - e)).sqrt() * om;
            eprintln!("hinged string e = {e}: ω/Ω = {:.5}, rigid estimate {:.5}", w / om, rigid / om);
            // The linear shape is a Rayleigh trial function: the string lies just below it.
            assert!(w <= rigid * (1.0 + 1e-12));
            assert!(rel(w, rigid) < 2e-3);
        }
    }

    // 4. UH-60A fan plot (articulated blade, hinged at 0.381 m, EI scale 1).
    #[test]
    fn uh60a_fan_plot() {
        let s = uh60a();
        let mut max_err: f64 = 0.0;
        let mut max_err_corr: f64 = 0.0;
        let f0_data = FANPLOT[0].1 * TWO_PI;
        for &(x, f1, f2) in &FANPLOT[2..] {
            let om = x * OMEGA0;
            let w = fe_frequencies(&s, om, 1.0, RootCondition::Hinged, DEFAULT_ELEMENTS, 2);
            let (m1, m2) = (w[0] / TWO_PI, w[1] / TWO_PI);
            // The digitised curve has a non-zero non-rotating "flap1" (0.31 Hz): a root
            // restraint not in the pinned model. Adding it as ω² = ω_model² + ω_data(0)²
            // shows whether it explains the low-speed difference.
            let m1c = (w[0] * w[0] + f0_data * f0_data).sqrt() / TWO_PI;
            let (e1, e1c) = (rel(m1, f1), rel(m1c, f1));
            eprintln!(
                "fan plot x={x:.1}: flap1 {m1:.3} Hz vs {f1:.3} ({:+.1}%), with root \
                 restraint {m1c:.3} ({:+.1}%); flap2 {m2:.3} Hz vs {f2:.3} ({:+.1}%)",
                100.0 * (m1 / f1 - 1.0),
                100.0 * (m1c / f1 - 1.0),
                100.0 * (m2 / f2 - 1.0)
            );
            max_err = max_err.max(e1);
            max_err_corr = max_err_corr.max(e1c);
        }
        eprintln!(
            "fan plot flap1 max rel. error over x = 0.2..1.0: {:.2}% (pinned), {:.2}% (with root restraint)",
            100.0 * max_err,
            100.0 * max_err_corr
        );
        let w1 = fe_frequencies(&s, OMEGA0, 1.0, RootCondition::Hinged, DEFAULT_ELEMENTS, 1)[0];
        // At x = 1: within 2% (digitising error ~1%, data set simplified).
        assert!(rel(w1 / TWO_PI, 4.48634) < 0.02, "flap1 = {} Hz", w1 / TWO_PI);
        // Over the whole curve within 8% (worst at x = 0.2, see below); from x = 0.4 on within 2%.
        assert!(max_err < 0.08);
        for &(x, f1, _) in &FANPLOT[4..] {
            let w = fe_frequencies(&s, x * OMEGA0, 1.0, RootCondition::Hinged, DEFAULT_ELEMENTS, 1)[0];
            assert!(rel(w / TWO_PI, f1) < 0.02, "x = {x}");
        }
        // The low-speed deficit is explained by the data's own Ω = 0 value (a root restraint
        // the pinned model lacks): with it the whole curve agrees within 3%.
        assert!(max_err_corr < 0.03);
        // flap2 is reported, not asserted: it is +1.2% at x = 1 but up to +10% at x = 0.2, where
        // the digitised curve (3.15 Hz at Ω = 0) and the simplified 22-bay data set (the
        // Davis 1981 predesign properties, not the Bowen-Davies blade model) are least
        // trustworthy; the first flap mode is what the flight model uses.
    }

    // 5. Stiffness scaling to target frequencies; the floor.
    #[test]
    fn stiffness_scaling_hits_targets() {
        let s = uh60a();
        let om = 26.83;
        let mut prev = 0.0;
        for t in [42.90, 46.39, 61.78, 137.57, 149.15, 205.71] {
            let start = std::time::Instant::now();
            let m = elastic_mode(&s, om, t, DEFAULT_ELEMENTS).unwrap();
            let dt = start.elapsed();
            eprintln!(
                "target {t:7.2} rad/s ({:.3}/rev): ω = {:.8}, ei_scale = {:.6e}, \
                 m* = {:.2}, s0 = {:.2}, s1 = {:.2}, {:.1} ms",
                t / om,
                m.omega,
                m.ei_scale,
                m.m_star,
                m.s0,
                m.s1,
                dt.as_secs_f64() * 1e3
            );
            assert!(rel(m.omega, t) < 1e-6);
            let check = fe_frequencies(&s, om, m.ei_scale, RootCondition::Clamped, DEFAULT_ELEMENTS, 1);
            assert!(rel(check[0], t) < 1e-6);
            assert!(m.ei_scale > prev, "ei_scale must increase with target");
            assert!(!m.is_rigid());
            prev = m.ei_scale;
        }
        let floor = frequency_floor(&s, om, DEFAULT_ELEMENTS);
        eprintln!("UH-60A floor at Ω = {om}: {floor:.4} rad/s = {:.4}/rev", floor / om);
        assert!(floor > om && floor < 1.1 * om);
        match elastic_mode(&s, om, 1.01 * om, DEFAULT_ELEMENTS) {
            Err(e @ BladeError::BelowFloor { requested, floor: f }) => {
                assert_eq!(requested, 1.01 * om);
                assert_eq!(f, floor);
                assert_eq!(
                    e.to_string(),
                    format!(
                        "requested first flap frequency {:.4} rad/s is below the floor {floor:.4} rad/s of the clamped \
                         elastic blade (EI -> 0, tension only); use a target above {floor:.4} rad/s or the rigid articulated blade",
                        1.01 * om
                    )
                );
            }
            other => panic!("expected BelowFloor, got {other:?}"),
        }
        // Just above the floor (+ margin) is reachable.
        let m = elastic_mode(&s, om, floor * 1.002, DEFAULT_ELEMENTS).unwrap();
        assert!(rel(m.omega, floor * 1.002) < 1e-6);
        // Nonsense inputs are named.
        let (t_bad, o_bad) = ("target_omega", "rotor_speed");
        for (t, o, bad) in [
            (f64::NAN, om, t_bad),
            (0.0, om, t_bad),
            (-5.0, om, t_bad),
            (f64::INFINITY, om, t_bad),
            (40.0, f64::NAN, o_bad),
            (40.0, -1.0, o_bad),
        ] {
            match elastic_mode(&s, o, t, DEFAULT_ELEMENTS) {
                Err(BladeError::InvalidParameter { name, .. }) => assert_eq!(name, bad, "target {t}, rotor speed {o}"),
                other => panic!("expected InvalidParameter, got {other:?}"),
            }
        }
        let bad = BladeStructure { r_m: vec![1.0, 0.5], mass_per_length: vec![1.0], ei_flap: vec![1.0] };
        assert!(matches!(elastic_mode(&bad, om, 40.0, 10), Err(BladeError::InvalidParameter { name: "r_m", .. })));
    }

    // 6. Rigid articulated UH-60A blade (GenHel Sβ, Iβ): 1.035/rev.
    #[test]
    fn rigid_uh60a() {
        let m = rigid_mode(0.381, 8.1786, 27.0, 385.66, 2050.81, 0.0);
        eprintln!("rigid UH-60A: ω/Ω = {:.5}", m.omega / 27.0);
        assert!((m.omega / 27.0 - 1.035).abs() < 1e-3);
        assert!(m.is_rigid());
        assert_eq!(m.ei_scale, 1.0);
        // A hinge spring adds Kβ/Iβ.
        let k = rigid_mode(0.381, 8.1786, 27.0, 385.66, 2050.81, 2.0e4);
        assert!(rel(k.omega * k.omega - m.omega * m.omega, 2.0e4 / 2050.81) < 1e-12);
    }

    // 7. Normalisation φ(R) = R − e, φ(e) = 0, dphi consistent with phi.
    #[test]
    fn normalisation_and_slope() {
        let s = uh60a();
        let modes = vec![
            rigid_mode(0.381, 8.1786, 27.0, 385.66, 2050.81, 0.0),
            elastic_mode_unscaled(&s, 27.0, RootCondition::Hinged, DEFAULT_ELEMENTS),
            elastic_mode_unscaled(&s, 27.0, RootCondition::Clamped, DEFAULT_ELEMENTS),
            elastic_mode(&s, 26.83, 46.39, DEFAULT_ELEMENTS).unwrap(),
            elastic_mode(&uniform(0.5, 6.0, 8.0, 3e4), 30.0, 200.0, DEFAULT_ELEMENTS).unwrap(),
        ];
        for m in &modes {
            let (e, r) = (m.root, m.tip);
            assert!(rel(m.phi(r), r - e) < 1e-12, "φ(R) = {}", m.phi(r));
            assert_eq!(m.phi(e), 0.0);
            assert_eq!(m.phi(e - 0.1), 0.0);
            assert_eq!(m.dphi(e - 0.1), 0.0);
            let h = 1e-6;
            for k in 1..200 {
                let x = e + (r - e) * k as f64 / 200.0 + 1.234e-4;
                if x + h >= r {
                    continue;
                }
                let fd = (m.phi(x + h) - m.phi(x - h)) / (2.0 * h);
                assert!((fd - m.dphi(x)).abs() < 1e-6, "r = {x}: fd {fd} vs {}", m.dphi(x));
            }
            // Continued linearly beyond the tip.
            assert!(rel(m.phi(r + 0.1), r - e + 0.1 * m.dphi(r)) < 1e-12);
        }
    }

    fn trapezoid(a: f64, b: f64, n: usize, f: impl Fn(f64) -> f64) -> f64 {
        let h = (b - a) / n as f64;
        let mut sum = 0.5 * (f(a) + f(b));
        for i in 1..n {
            sum += f(a + h * i as f64);
        }
        sum * h
    }

    // 8. Modal integrals.
    #[test]
    fn modal_integrals() {
        // Rigid: the definitions.
        let m = rigid_mode(0.381, 8.1786, 27.0, 385.66, 2050.81, 0.0);
        assert_eq!(m.m_star, 2050.81);
        assert_eq!(m.s0, 385.66);
        assert!(rel(m.s1, 2050.81 + 0.381 * 385.66) < 1e-15);

        // A very stiff hinged uniform blade is the rigid blade: same ω, φ, integrals, up to
        // O(Ω²/ω_bending²) ~ 1e-5 here (EI much larger only adds round-off: the rigid mode
        // sits below bending eigenvalues ~ EI/(m h⁴)).
        let (e, r, mu) = (0.4, 8.0, 10.0);
        let s = uniform(e, r, mu, 1e9);
        let el = elastic_mode_unscaled(&s, 27.0, RootCondition::Hinged, DEFAULT_ELEMENTS);
        let l = r - e;
        let (sb, ib) = (mu * l * l / 2.0, mu * l.powi(3) / 3.0);
        let rg = rigid_mode(e, r, 27.0, sb, ib, 0.0);
        assert!(rel(el.omega, rg.omega) < 1e-5);
        assert!(rel(el.m_star, ib) < 1e-5 && rel(el.s0, sb) < 1e-5 && rel(el.s1, rg.s1) < 1e-5);
        for k in 0..=20 {
            let x = e + (r - e) * k as f64 / 20.0;
            assert!((el.phi(x) - rg.phi(x)).abs() < 2e-5 * (r - e), "r = {x}: {} vs {}", el.phi(x), rg.phi(x));
        }

        // A very stiff clamped uniform blade: φ is the non-rotating cantilever mode, and the
        // integrals agree with a 2000-interval trapezoid sum of the interpolated shape.
        let (e, r, mu) = (0.0, 6.0, 12.0);
        let s = uniform(e, r, mu, 1e12);
        let el = elastic_mode_unscaled(&s, 27.0, RootCondition::Clamped, DEFAULT_ELEMENTS);
        let b = BETA1_L / (r - e);
        let sig = (BETA1_L.cosh() + BETA1_L.cos()) / (BETA1_L.sinh() + BETA1_L.sin());
        let exact = |x: f64| {
            let z = b * (x - e);
            z.cosh() - z.cos() - sig * (z.sinh() - z.sin())
        };
        let norm = (r - e) / exact(r);
        for k in 0..=50 {
            let x = e + (r - e) * k as f64 / 50.0;
            assert!((el.phi(x) - norm * exact(x)).abs() < 1e-5 * (r - e), "r = {x}");
        }
        let s0 = trapezoid(e, r, 2000, |x| mu * el.phi(x));
        let ms = trapezoid(e, r, 2000, |x| mu * el.phi(x).powi(2));
        let s1 = trapezoid(e, r, 2000, |x| mu * el.phi(x) * x);
        eprintln!("stiff clamped uniform: s0 {} vs {}, m* {} vs {}, s1 {} vs {}", el.s0, s0, el.m_star, ms, el.s1, s1);
        assert!(rel(el.s0, s0) < 1e-4 && rel(el.m_star, ms) < 1e-4 && rel(el.s1, s1) < 1e-4);
        // Classical property of the cantilever mode: ∫_0^L φ² dx = L φ(L)² / 4.
        assert!(rel(el.m_star, mu * (r - e) * (r - e).powi(2) / 4.0) < 1e-5);
        // Analytic cantilever-mode values (tip-normalised): ∫φ² = L·(tip/2)²·... check s0 too.
        let s0_exact = trapezoid(e, r, 20000, |x| mu * norm * exact(x));
        assert!(rel(el.s0, s0_exact) < 1e-4);

        // UH-60A (non-uniform, with the zero-mass/zero-EI fitting bay): same consistency.
        let s = uh60a();
        for el in [
            elastic_mode_unscaled(&s, 27.0, RootCondition::Hinged, DEFAULT_ELEMENTS),
            elastic_mode(&s, 26.83, 46.39, DEFAULT_ELEMENTS).unwrap(),
        ] {
            // Integrate exactly bay by bay (fine trapezoid inside each bay).
            let (mut s0, mut ms) = (0.0, 0.0);
            for k in 0..s.mass_per_length.len() {
                let (a, b) = (s.r_m[k], s.r_m[k + 1]);
                let mk = s.mass_per_length[k];
                s0 += trapezoid(a, b, 200, |x| mk * el.phi(x));
                ms += trapezoid(a, b, 200, |x| mk * el.phi(x).powi(2));
            }
            assert!(rel(el.s0, s0) < 1e-4 && rel(el.m_star, ms) < 1e-4);
        }
    }

    // DEFAULT_ELEMENTS converges: UH-60A hinged flap1 / flap2 and the scaled clamped mode.
    #[test]
    fn element_count_convergence() {
        let s = uh60a();
        let reference = fe_frequencies(&s, 27.0, 1.0, RootCondition::Hinged, 320, 2);
        let ref_scale = elastic_mode(&s, 26.83, 46.39, 320).unwrap().ei_scale;
        for n in [5usize, 10, 20, 40, 80, 160] {
            let f = fe_frequencies(&s, 27.0, 1.0, RootCondition::Hinged, n, 2);
            let sc = elastic_mode(&s, 26.83, 46.39, n).unwrap().ei_scale;
            let floor = frequency_floor(&s, 26.83, n);
            let n_h = Model::new(&s, RootCondition::Hinged, n).nodes.len() - 1;
            let n_c = Model::new(&s, RootCondition::Clamped, n).nodes.len() - 1;
            eprintln!(
                "n = {n:3} ({n_h} hinged / {n_c} clamped elements): hinged flap1 {:.6} Hz ({:.1e}), flap2 {:.5} Hz ({:.1e}); \
                 ei_scale(46.39) {sc:.6} ({:.1e}); floor {:.4}/rev",
                f[0] / TWO_PI,
                rel(f[0], reference[0]),
                f[1] / TWO_PI,
                rel(f[1], reference[1]),
                rel(sc, ref_scale),
                floor / 26.83
            );
            if n == DEFAULT_ELEMENTS {
                assert!(rel(f[0], reference[0]) < 1e-4);
                assert!(rel(f[1], reference[1]) < 1e-3);
                assert!(rel(sc, ref_scale) < 1e-3);
            }
        }
    }
}

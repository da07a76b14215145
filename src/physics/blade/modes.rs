//! Several flap modes of the elastic blade, clamped or hinged, with the modal integrals a rotor
//! with several modes needs (docs/model.md §3).
//!
//! # Root conditions ([`BladeRoot`])
//!
//! * `Clamped`: the paper's cantilever, `w = w' = 0` at the first breakpoint with `EI > 0`
//!   (the single mode of [`super::elastic_mode`]; its first mode is that mode bit for bit).
//! * `Hinged { offset, spring }`: `w(e) = 0` at the flap hinge `e = offset` (m from the rotor
//!   centre; the aircraft file's hinge offset), the slope restrained by a rotational hinge
//!   spring `Kβ = spring` (N·m/rad, 0 for the UH-60A): the strain energy gains `½ Kβ w'(e)²`, so
//!   `Kβ` adds to the stiffness on the root-slope DOF. The data inboard of the hinge (hub parts)
//!   are not part of the modes. Mode 1 of the hinged blade is the (nearly rigid) flap mode,
//!   `ω² ≈ Ω²(1 + e Sβ/Iβ) + Kβ/Iβ`, mode 2 the first elastic flap mode.
//!
//! # Blade frequency
//!
//! `blade_frequency` sets the frequency of the *tuned mode* ([`BladeRoot::tuned_mode`]): the
//! first mode of a clamped blade (the paper's meaning), the first elastic mode (mode 2) of a
//! hinged one, by one factor `s` on `EI(r)` (the search of [`super::elastic_mode`] on that
//! mode); 0 keeps the blade's own stiffness (`s = 1`). `ω_k(s)` does not decrease with `s`, and
//! an elastic mode's frequency grows without bound with `s`, so the attainable range is
//! `[ω_k(0)·(1 + 1e-3), ∞)`: `ω_k(0)` is the mode of the rotating string (tension, and the hinge
//! spring, only). A target outside it is [`BladeError::Unattainable`], naming the range.
//!
//! # Modal integrals ([`BladeModes`])
//!
//! With every mode normalised `φ_i(R) = R − e`, `T(r) = Ω² ∫_r^R m s ds` and the EI scale `s`:
//!
//! ```text
//! M_ij = ∫ m φ_i φ_j dr              generalized mass (M_ii = FlapMode::m_star)
//! S0_i = ∫ m φ_i dr,  S1_i = ∫ m φ_i r dr
//! G_ij = ∫ (T/Ω²) φ_i' φ_j' dr        centrifugal stiffness per Ω²
//! B_ij = ∫ EI φ_i'' φ_j'' dr          bending stiffness of the unscaled EI
//! K_ij = s B_ij + Ω² G_ij + Kβ φ_i'(e) φ_j'(e)   generalized stiffness
//! ```
//!
//! all by the exact Gauss quadrature of the FE model. The FE eigenvectors are orthogonal in the
//! FE mass and stiffness matrices, so `M` and `K` are diagonal to round-off with
//! `K_ii = ω_i² M_ii` (the mass matrix's floor of `1e-12·max m` on massless bays is the only
//! difference between the FE mass and `∫ m φ_i φ_j`). `G` and `B` are not diagonal: `G` couples
//! the modes when the tension changes (another rotor speed; the body's yaw rate, docs/model.md
//! §3), and `∂(ω_i²)/∂(Ω²) = G_ii/M_ii` at fixed EI.

use super::{
    check_nonneg, check_positive, ddshape, dshape, shape, validate, BladeError, BladeStructure, Data, FlapMode, Model,
    FLOOR_MARGIN,
};
use nalgebra::DMatrix;
use std::fmt;

/// The most flap modes a rotor carries (the range 1..=4 of the FMU's `blade_modes`, issue 12).
pub const MAX_MODES: usize = 4;

/// Root condition of the elastic blade (module doc, docs/model.md §3).
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum BladeRoot {
    /// The paper's cantilever, clamped at the first point with `EI > 0`.
    Clamped,
    /// Pinned at `offset` (m from the rotor centre) with a rotational hinge spring `spring`
    /// (N·m/rad, ≥ 0).
    Hinged { offset: f64, spring: f64 },
}

impl BladeRoot {
    /// The mode (0-based) whose frequency `blade_frequency` sets: the first of a clamped blade,
    /// the first elastic one (the second) of a hinged blade.
    pub fn tuned_mode(&self) -> usize {
        match self {
            BladeRoot::Clamped => 0,
            BladeRoot::Hinged { .. } => 1,
        }
    }

    /// Refuses a hinge outside the blade data (`s.r_m[0] ≤ offset < R`) or a negative or
    /// non-finite spring, naming it.
    pub fn check(&self, s: &BladeStructure) -> Result<(), BladeError> {
        if let BladeRoot::Hinged { offset, spring } = *self {
            let tip = *s.r_m.last().expect("validated structure");
            if !(offset.is_finite() && offset >= s.r_m[0] && offset < tip) {
                return Err(BladeError::InvalidParameter { name: "hinge_offset", value: offset });
            }
            check_nonneg("hinge_spring", spring)?;
        }
        Ok(())
    }
}

impl fmt::Display for BladeRoot {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            BladeRoot::Clamped => write!(f, "clamped"),
            BladeRoot::Hinged { offset, spring } => write!(f, "hinged at {offset} m (hinge spring {spring} N m/rad)"),
        }
    }
}

/// The frequencies `blade_frequency` can give the tuned mode, rad/s (module doc).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Attainable {
    pub min: f64,
    /// `None`: no upper limit.
    pub max: Option<f64>,
}

/// The first flap modes of a blade with their modal integrals (module doc, docs/model.md §3).
#[derive(Clone, Debug)]
pub struct BladeModes {
    pub root: BladeRoot,
    /// Rotor speed Ω, rad/s.
    pub rotor_speed: f64,
    /// The factor on EI(r) (1: the blade's own stiffness).
    pub ei_scale: f64,
    /// The modes, ascending frequency, each normalised `φ(R) = R − e` with `m_star = M_ii`,
    /// `s0 = S0_i`, `s1 = S1_i`.
    pub modes: Vec<FlapMode>,
    /// `M_ij = ∫ m φ_i φ_j`, kg·m².
    pub mass: DMatrix<f64>,
    /// `K_ij = s B_ij + Ω² G_ij + Kβ φ_i'(e) φ_j'(e)`, N·m.
    pub stiffness: DMatrix<f64>,
    /// `G_ij = ∫ (T/Ω²) φ_i' φ_j'`, kg·m².
    pub centrifugal: DMatrix<f64>,
    /// `B_ij = ∫ EI φ_i'' φ_j''` of the unscaled EI, N·m.
    pub bending: DMatrix<f64>,
}

impl BladeModes {
    /// Number of modes.
    pub fn len(&self) -> usize {
        self.modes.len()
    }

    /// Never true (at least one mode).
    pub fn is_empty(&self) -> bool {
        self.modes.is_empty()
    }

    /// The rotating natural frequencies, rad/s, ascending.
    pub fn frequencies(&self) -> Vec<f64> {
        self.modes.iter().map(|m| m.omega).collect()
    }
}

/// The FE model of one blade with its root condition, assembled once; evaluated at any rotor
/// speed and EI scale (one symmetric eigenvalue solve each; docs/model.md §3).
#[derive(Clone)]
pub struct BladeModel {
    structure: BladeStructure,
    root: BladeRoot,
    model: Model,
}

impl fmt::Debug for BladeModel {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "BladeModel({}, {} elements)", self.root, self.elements())
    }
}

impl BladeModel {
    /// Assembles the model of `s` with `root` on a mesh of about `n_elements` elements
    /// ([`super::DEFAULT_ELEMENTS`] is converged for four modes).
    ///
    /// # Errors
    /// [`BladeError::InvalidParameter`] for invalid structure data, a hinge outside the data or
    /// a negative spring ([`BladeRoot::check`]), or `n_elements == 0`.
    pub fn new(s: &BladeStructure, root: BladeRoot, n_elements: usize) -> Result<BladeModel, BladeError> {
        validate(s)?;
        root.check(s)?;
        check_positive("n_elements", n_elements as f64)?;
        Ok(BladeModel { structure: s.clone(), root, model: Model::with_root(s, &root, n_elements) })
    }

    pub fn root(&self) -> BladeRoot {
        self.root
    }

    /// Number of elements of the mesh.
    pub fn elements(&self) -> usize {
        self.model.nodes.len() - 1
    }

    /// Number of free DOFs: the most modes the model has.
    pub fn max_modes(&self) -> usize {
        self.model.dofs()
    }

    fn check_speed_scale(&self, rotor_speed: f64, ei_scale: f64, n: usize) -> Result<(), BladeError> {
        check_nonneg("rotor_speed", rotor_speed)?;
        check_nonneg("ei_scale", ei_scale)?;
        if n == 0 || n > self.max_modes() {
            return Err(BladeError::InvalidParameter { name: "n_modes", value: n as f64 });
        }
        Ok(())
    }

    /// The first `n` rotating natural frequencies (rad/s, ascending) at `rotor_speed` with EI
    /// scaled by `ei_scale`.
    pub fn frequencies(&self, rotor_speed: f64, ei_scale: f64, n: usize) -> Result<Vec<f64>, BladeError> {
        self.check_speed_scale(rotor_speed, ei_scale, n)?;
        Ok(self.model.eigenvalues(rotor_speed, ei_scale).into_iter().take(n).map(|l| l.max(0.0).sqrt()).collect())
    }

    /// The frequencies `blade_frequency` can give the tuned mode at `rotor_speed` (module doc).
    pub fn attainable(&self, rotor_speed: f64) -> Result<Attainable, BladeError> {
        check_nonneg("rotor_speed", rotor_speed)?;
        let floor = self.model.omega(rotor_speed, 0.0, self.root.tuned_mode());
        Ok(Attainable { min: floor * (1.0 + FLOOR_MARGIN), max: None })
    }

    /// The EI scale that `blade_frequency` (rad/s) implies at `rotor_speed`: the factor that
    /// gives the tuned mode that frequency; 1 for `blade_frequency = 0` (module doc).
    ///
    /// # Errors
    /// [`BladeError::Unattainable`] naming the attainable range; [`BladeError::InvalidParameter`]
    /// for a negative or non-finite value; [`BladeError::NoConvergence`] (not expected).
    pub fn ei_scale_for(&self, rotor_speed: f64, blade_frequency: f64) -> Result<f64, BladeError> {
        check_nonneg("rotor_speed", rotor_speed)?;
        check_nonneg("blade_frequency", blade_frequency)?;
        if blade_frequency == 0.0 {
            return Ok(1.0);
        }
        let k = self.root.tuned_mode();
        self.model.scale_for(rotor_speed, blade_frequency, k).map_err(|e| match e {
            BladeError::BelowFloor { requested, floor } => {
                BladeError::Unattainable { mode: k + 1, requested, min: floor * (1.0 + FLOOR_MARGIN), max: None }
            }
            other => other,
        })
    }

    /// The first `n` modes at `rotor_speed` with EI scaled by `ei_scale`, normalised, with their
    /// modal integrals (module doc).
    pub fn modes(&self, rotor_speed: f64, ei_scale: f64, n: usize) -> Result<BladeModes, BladeError> {
        self.check_speed_scale(rotor_speed, ei_scale, n)?;
        let modes = self.model.modes(&self.structure, rotor_speed, ei_scale, n);
        let (mass, centrifugal, bending) = self.integrals(&modes);
        let spring = match self.root {
            BladeRoot::Hinged { spring, .. } => spring,
            BladeRoot::Clamped => 0.0,
        };
        let slope = DMatrix::from_fn(n, 1, |i, _| modes[i].dw[0]);
        let stiffness =
            &bending * ei_scale + &centrifugal * (rotor_speed * rotor_speed) + &slope * slope.transpose() * spring;
        Ok(BladeModes { root: self.root, rotor_speed, ei_scale, modes, mass, stiffness, centrifugal, bending })
    }

    /// `M_ij`, `G_ij`, `B_ij` of the modes (module doc), exact Gauss quadrature per element.
    fn integrals(&self, modes: &[FlapMode]) -> (DMatrix<f64>, DMatrix<f64>, DMatrix<f64>) {
        let n = modes.len();
        let (mut mm, mut gg, mut bb) = (DMatrix::zeros(n, n), DMatrix::zeros(n, n), DMatrix::zeros(n, n));
        let data = Data::new(&self.structure);
        let nodes = &self.model.nodes;
        // (φ, φ', φ'') of every mode at one quadrature point
        let mut v = vec![[0.0; 3]; n];
        for e in 0..nodes.len() - 1 {
            let (a, b) = (nodes[e], nodes[e + 1]);
            let h = b - a;
            data.quad(a, b, |r, wt, m, ei, t| {
                let xi = (r - a) / h;
                let shapes = [shape(xi, h), dshape(xi, h), ddshape(xi, h)];
                for (vi, mode) in v.iter_mut().zip(modes) {
                    let dofs = [mode.w[e], mode.dw[e], mode.w[e + 1], mode.dw[e + 1]];
                    for (x, sh) in vi.iter_mut().zip(&shapes) {
                        *x = sh[0] * dofs[0] + sh[1] * dofs[1] + sh[2] * dofs[2] + sh[3] * dofs[3];
                    }
                }
                for i in 0..n {
                    for j in 0..n {
                        mm[(i, j)] += wt * m * v[i][0] * v[j][0];
                        gg[(i, j)] += wt * t * v[i][1] * v[j][1];
                        bb[(i, j)] += wt * ei * v[i][2] * v[j][2];
                    }
                }
            });
        }
        (mm, gg, bb)
    }
}

/// The first `n_modes` flap modes of `s` with `root` at `rotor_speed`, EI scaled as
/// `blade_frequency` implies (0: the blade's own EI), on about `n_elements` elements
/// (module doc, docs/model.md §3). With `BladeRoot::Clamped` and one mode this is
/// [`super::elastic_mode`], bit for bit.
///
/// # Errors
/// As [`BladeModel::new`], [`BladeModel::ei_scale_for`] and [`BladeModel::modes`] (`n_modes`
/// between 1 and the model's DOFs).
pub fn flap_modes(
    s: &BladeStructure,
    root: BladeRoot,
    rotor_speed: f64,
    blade_frequency: f64,
    n_modes: usize,
    n_elements: usize,
) -> Result<BladeModes, BladeError> {
    let model = BladeModel::new(s, root, n_elements)?;
    let scale = model.ei_scale_for(rotor_speed, blade_frequency)?;
    model.modes(rotor_speed, scale, n_modes)
}

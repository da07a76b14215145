//! Linearization about a trim (docs/model.md §10): the state-space matrices `A = ∂f/∂x`,
//! `B = ∂f/∂u` of `Ẋ = f(X, U)` by central differences, the eigenvalues with each mode named by
//! the states that take part in it most, and the quasi-static six-degree-of-freedom derivatives
//! in the form of Hilbert's NASA TM-85890.
//!
//! - Steps: `h_j = factor · scale_j`, the scales ([`state_scale`]) one "unit" of each state
//!   (1 m/s, 1 deg/s, 1 deg, 0.01 of inflow, 1 deg of flap, Ω·1 deg of flap rate, 1 m), 1 % of
//!   stick for the inputs; central differences are second-order in h, so a step study
//!   ([`step_study`]) over factors 10⁻¹, 10⁻², 10⁻³ shows both the truncation and the roundoff
//!   error.
//! - Modes: the eigenvalues of A without the four navigation states (ψ, north, east, down,
//!   whose columns are zero or nearly so: each gives a root at the origin). Participation
//!   factors `p_i = |l_i r_i|` (right eigenvector r, left eigenvector l, from inverse iteration)
//!   do not depend on the states' units; a mode is named by the states whose participation is
//!   at least a quarter of the largest, at most three, joined by '+'.
//! - Quasi-static derivatives: the rotor states (inflow, flap and flap rates) are residualized,
//!   `A_qs = A_ss − A_sf A_ff⁻¹ A_fs`, `B_qs = B_s − A_sf A_ff⁻¹ B_f` (s the body, attitude and
//!   position states), the rotor following the body at every instant. With the coupled
//!   accelerations this carries the blades' inertia: the quasi-static rotor of a stiff blade
//!   adds its rotational inertia to the airframe's. The velocities are then referred to the
//!   aircraft's centre of mass (TM-85890's reference; the model's body origin is the CG of the
//!   airframe without the main-rotor blades, 0.11 m below it): `V_cg = V + ω × r_cg`, a
//!   similarity transform of `A_qs`. The derivatives are the rows u̇ … ṙ of that matrix over
//!   u … r, less the kinematic terms of the body axes (`u̇ = X − qw + rv …`:
//!   `X_q = ∂u̇/∂q + w₀` etc.), i.e. force and moment derivatives per unit mass and inertia
//!   (moments: the primed form, `ṗ` per unit of each state, the product of inertia included);
//!   and the control derivatives per % of stick.

use crate::physics::controls::Sticks;
use crate::physics::helicopter::{Helicopter, StateVec, N_STATES};
use crate::trim::Trim;
use nalgebra::{Complex, DMatrix, DVector};

/// The state names in the order of the state vector (docs/model.md §1).
pub const STATE_NAMES: [&str; N_STATES] = [
    "u",
    "v",
    "w",
    "p",
    "q",
    "r",
    "phi",
    "theta",
    "psi",
    "north",
    "east",
    "down",
    "lambda0",
    "lambda1s",
    "lambda1c",
    "lambda0_tail",
    "q0",
    "q1c",
    "q1s",
    "q0_tail",
    "q1c_tail",
    "q1s_tail",
    "q0_dot",
    "q1c_dot",
    "q1s_dot",
    "q0_tail_dot",
    "q1c_tail_dot",
    "q1s_tail_dot",
];

/// The inputs: the four stick deltas, percent of travel.
pub const INPUT_NAMES: [&str; 4] = ["collective", "lateral", "longitudinal", "pedal"];
pub const N_INPUTS: usize = 4;

/// The navigation states left out of the modes (ψ, north, east, down).
const NAVIGATION: [usize; 4] = [8, 9, 10, 11];
/// The first rotor state (inflow, then flap): states below are the body's.
const FIRST_ROTOR_STATE: usize = 12;

/// The step factors of the step study; the linearization uses the middle one.
pub const STEP_FACTORS: [f64; 3] = [1e-1, 1e-2, 1e-3];
pub const STEP_FACTOR: f64 = 1e-2;

/// The unit each state is perturbed in (see the module doc): `h_j = factor · state_scale`.
pub fn state_scale(h: &Helicopter, j: usize) -> f64 {
    let deg = 1f64.to_radians();
    match j {
        0..=2 => 1.0,
        3..=8 => deg,
        9..=11 => 1.0,
        12..=15 => 0.01,
        16..=18 => deg,
        19..=21 => deg,
        22..=24 => h.main.omega * deg,
        _ => h.tail.omega * deg,
    }
}

/// The linear model at one trim.
#[derive(Debug, Clone)]
pub struct Linearization {
    /// 28 × 28, in the state order of [`STATE_NAMES`].
    pub a: DMatrix<f64>,
    /// 28 × 4, inputs [`INPUT_NAMES`] (per % of stick).
    pub b: DMatrix<f64>,
    /// The step factor used.
    pub factor: f64,
}

/// A and B at the trim by central differences with steps `factor · scale` (module doc).
pub fn linearize(h: &Helicopter, trim: &Trim, factor: f64) -> Linearization {
    let f = |x: &StateVec, s: &Sticks| h.eval(0.0, x, s, &nalgebra::Vector3::zeros()).dx;
    let mut a = DMatrix::<f64>::zeros(N_STATES, N_STATES);
    for j in 0..N_STATES {
        let d = factor * state_scale(h, j);
        let (mut xp, mut xm) = (trim.state, trim.state);
        xp[j] += d;
        xm[j] -= d;
        let (fp, fm) = (f(&xp, &trim.sticks), f(&xm, &trim.sticks));
        for i in 0..N_STATES {
            a[(i, j)] = (fp[i] - fm[i]) / (2.0 * d);
        }
    }
    let mut b = DMatrix::<f64>::zeros(N_STATES, N_INPUTS);
    for j in 0..N_INPUTS {
        let d = factor; // percent of stick
        let (mut sp, mut sm) = (trim.sticks.as_array(), trim.sticks.as_array());
        sp[j] += d;
        sm[j] -= d;
        let (fp, fm) = (f(&trim.state, &Sticks::from_array(sp)), f(&trim.state, &Sticks::from_array(sm)));
        for i in 0..N_STATES {
            b[(i, j)] = (fp[i] - fm[i]) / (2.0 * d);
        }
    }
    Linearization { a, b, factor }
}

/// One eigenvalue (of a complex pair, the one with positive imaginary part) and its name.
#[derive(Debug, Clone)]
pub struct Mode {
    pub eigenvalue: Complex<f64>,
    /// The dominant states, joined by '+'.
    pub name: String,
    /// Participation of each state of [`modal_states`], summing to 1.
    pub participation: Vec<f64>,
}

impl Mode {
    /// Undamped natural frequency |λ|, rad/s.
    pub fn frequency(&self) -> f64 {
        self.eigenvalue.norm()
    }
    /// Damping ratio −Re λ / |λ| (1 for a stable real root, −1 for an unstable one).
    pub fn damping_ratio(&self) -> f64 {
        let n = self.eigenvalue.norm();
        if n > 0.0 {
            -self.eigenvalue.re / n
        } else {
            0.0
        }
    }
    /// Time to double (Re λ > 0) or to half (Re λ < 0) the amplitude, ln 2 / |Re λ|, s.
    pub fn time_to_double_or_half(&self) -> f64 {
        std::f64::consts::LN_2 / self.eigenvalue.re.abs()
    }
}

/// The states the modes are computed over: all but the navigation states.
pub fn modal_states() -> Vec<usize> {
    (0..N_STATES).filter(|j| !NAVIGATION.contains(j)).collect()
}

/// A vector of the null space of `m` (nearly singular) by inverse iteration.
fn inverse_iteration(m: &DMatrix<Complex<f64>>) -> DVector<Complex<f64>> {
    let n = m.nrows();
    let lu = m.clone().lu();
    let mut v = DVector::from_fn(n, |i, _| Complex::new(1.0 + 0.1 * i as f64, 0.05 * i as f64));
    for _ in 0..3 {
        if let Some(w) = lu.solve(&v) {
            let norm = w.norm();
            if norm.is_finite() && norm > 0.0 {
                v = w / Complex::new(norm, 0.0);
            }
        }
    }
    v
}

/// The modes of A (module doc), sorted by frequency.
pub fn modes(a: &DMatrix<f64>) -> Vec<Mode> {
    let idx = modal_states();
    let n = idx.len();
    let am = DMatrix::from_fn(n, n, |i, j| a[(idx[i], idx[j])]);
    let ac = am.map(|x| Complex::new(x, 0.0));
    let act = ac.transpose();
    let scale = am.amax().max(1.0);
    let mut out = Vec::new();
    for lam in am.complex_eigenvalues().iter() {
        if lam.im < 0.0 {
            continue;
        }
        // a shift just off the eigenvalue keeps the iteration matrix invertible
        let mu = lam + Complex::new(1e-10 * scale, 1e-10 * scale);
        let shift = |m: &DMatrix<Complex<f64>>| m - DMatrix::<Complex<f64>>::identity(n, n) * mu;
        let r = inverse_iteration(&shift(&ac));
        let l = inverse_iteration(&shift(&act));
        let p: Vec<f64> = (0..n).map(|i| (l[i] * r[i]).norm()).collect();
        let total: f64 = p.iter().sum();
        let p: Vec<f64> = p.iter().map(|x| x / total).collect();
        let mut order: Vec<usize> = (0..n).collect();
        order.sort_by(|&i, &j| p[j].total_cmp(&p[i]));
        let name = order
            .iter()
            .take(3)
            .filter(|&&i| p[i] >= 0.25 * p[order[0]])
            .map(|&i| STATE_NAMES[idx[i]])
            .collect::<Vec<_>>()
            .join("+");
        out.push(Mode { eigenvalue: *lam, name, participation: p });
    }
    out.sort_by(|x, y| x.frequency().total_cmp(&y.frequency()));
    out
}

/// The names of the derivatives in [`Derivatives::values`]: X, Y, Z, L, M, N over u … r, then
/// over the four inputs (col, lat, lon, ped).
pub fn derivative_names() -> Vec<String> {
    let rows = ["X", "Y", "Z", "L", "M", "N"];
    let states = ["u", "v", "w", "p", "q", "r"];
    let inputs = ["col", "lat", "lon", "ped"];
    let mut names = Vec::new();
    for r in rows {
        for s in states {
            names.push(format!("{r}{s}"));
        }
    }
    for r in rows {
        for i in inputs {
            names.push(format!("{r}{i}"));
        }
    }
    names
}

/// The quasi-static 6-DOF derivatives (module doc) and the residualized matrices.
#[derive(Debug, Clone)]
pub struct Derivatives {
    /// In the order of [`derivative_names`]: 36 stability derivatives (SI: 1/s, m/(s rad),
    /// rad/(m s), 1/s), then 24 control derivatives (m/s² and rad/s² per % of stick).
    pub values: Vec<f64>,
    /// `A_qs` (12 × 12, states u … down, the velocities of the centre of mass) and `B_qs` (12 × 4).
    pub a_qs: DMatrix<f64>,
    pub b_qs: DMatrix<f64>,
}

/// Residualize the rotor states, refer the velocities to the centre of mass and read off the
/// derivatives (module doc).
pub fn quasi_static_derivatives(h: &Helicopter, lin: &Linearization, trim: &Trim) -> Option<Derivatives> {
    let s = FIRST_ROTOR_STATE;
    let nf = N_STATES - s;
    let a = &lin.a;
    let a_ss = a.view((0, 0), (s, s));
    let a_sf = a.view((0, s), (s, nf));
    let a_fs = a.view((s, 0), (nf, s));
    let a_ff = a.view((s, s), (nf, nf)).into_owned();
    let lu = a_ff.lu();
    let x_fs = lu.solve(&a_fs.into_owned())?;
    let x_fb = lu.solve(&lin.b.view((s, 0), (nf, N_INPUTS)).into_owned())?;
    let a_qs = a_ss - a_sf * x_fs;
    let b_qs = lin.b.view((0, 0), (s, N_INPUTS)) - a_sf * x_fb;
    // x_cg = S x with V_cg = V + ω × r_cg = V − [r_cg]× ω: A_cg = S A S⁻¹, B_cg = S B
    let rc = h.centre_of_mass();
    let skew = nalgebra::Matrix3::new(0.0, -rc.z, rc.y, rc.z, 0.0, -rc.x, -rc.y, rc.x, 0.0);
    let mut sm = DMatrix::<f64>::identity(s, s);
    let mut sm_inv = DMatrix::<f64>::identity(s, s);
    for i in 0..3 {
        for j in 0..3 {
            sm[(i, 3 + j)] = -skew[(i, j)];
            sm_inv[(i, 3 + j)] = skew[(i, j)];
        }
    }
    let a_qs = &sm * a_qs * &sm_inv;
    let b_qs = &sm * b_qs;
    let mut x_cg = [0.0; 6];
    let v_cg = nalgebra::Vector3::new(trim.state[0], trim.state[1], trim.state[2])
        + nalgebra::Vector3::new(trim.state[3], trim.state[4], trim.state[5]).cross(&rc);
    x_cg[..3].copy_from_slice(v_cg.as_slice());
    x_cg[3..].copy_from_slice(&trim.state[3..6]);
    let (u0, v0, w0) = (x_cg[0], x_cg[1], x_cg[2]);
    let (p0, q0, r0) = (trim.state[3], trim.state[4], trim.state[5]);
    // the kinematic terms of u̇ = X − qw + rv, v̇ = Y − ru + pw, ẇ = Z − pv + qu, per state
    let kin = |row: usize, col: usize| -> f64 {
        match (row, col) {
            (0, 1) => r0,
            (0, 2) => -q0,
            (0, 4) => -w0,
            (0, 5) => v0,
            (1, 0) => -r0,
            (1, 2) => p0,
            (1, 3) => w0,
            (1, 5) => -u0,
            (2, 0) => q0,
            (2, 1) => -p0,
            (2, 3) => -v0,
            (2, 4) => u0,
            _ => 0.0,
        }
    };
    let mut values = Vec::with_capacity(60);
    for row in 0..6 {
        for col in 0..6 {
            values.push(a_qs[(row, col)] - kin(row, col));
        }
    }
    for row in 0..6 {
        for i in 0..N_INPUTS {
            values.push(b_qs[(row, i)]);
        }
    }
    Some(Derivatives { values, a_qs, b_qs })
}

/// The derivatives of one unit, in [`Derivatives::values`]' order: for each of X … N the
/// velocity derivatives (u, v, w), the rate derivatives (p, q, r) and the control derivatives.
fn derivative_groups() -> Vec<Vec<usize>> {
    let mut g = Vec::new();
    for row in 0..6 {
        g.push((0..3).map(|k| row * 6 + k).collect());
        g.push((3..6).map(|k| row * 6 + k).collect());
        g.push((0..N_INPUTS).map(|k| 36 + row * N_INPUTS + k).collect());
    }
    g
}

/// The step study at one trim: for each factor of [`STEP_FACTORS`], the largest change of a
/// column of A (relative to that column's largest entry), of a derivative (relative to the
/// largest of its unit: the same force or moment over u, v, w, over p, q, r, or over the
/// sticks) and of the eigenvalues (absolute, 1/s; each matched to the nearest) against the next
/// smaller factor.
pub fn step_study(h: &Helicopter, trim: &Trim) -> Vec<StepStudyRow> {
    let lins: Vec<Linearization> = STEP_FACTORS.iter().map(|&f| linearize(h, trim, f)).collect();
    let mut rows = Vec::new();
    for k in 0..lins.len() - 1 {
        let (x, y) = (&lins[k], &lins[k + 1]);
        let mut col_change = 0.0f64;
        for j in 0..N_STATES {
            let big = y.a.column(j).amax();
            if big > 0.0 {
                col_change = col_change.max((x.a.column(j) - y.a.column(j)).amax() / big);
            }
        }
        let der = |l: &Linearization| quasi_static_derivatives(h, l, trim).map(|d| d.values);
        let deriv_change = match (der(x), der(y)) {
            (Some(dx), Some(dy)) => derivative_groups()
                .iter()
                .map(|g| {
                    let big = g.iter().fold(0.0f64, |m, &i| m.max(dy[i].abs()));
                    g.iter().map(|&i| (dx[i] - dy[i]).abs() / big.max(1e-300)).fold(0.0f64, f64::max)
                })
                .fold(0.0f64, f64::max),
            _ => f64::NAN,
        };
        let (ex, ey) = (modes(&x.a), modes(&y.a));
        let eig_change = ex
            .iter()
            .map(|m| ey.iter().map(|n| (m.eigenvalue - n.eigenvalue).norm()).fold(f64::INFINITY, f64::min))
            .fold(0.0f64, f64::max);
        rows.push(StepStudyRow {
            factor: x.factor,
            against: y.factor,
            a_column_change: col_change,
            derivative_change: deriv_change,
            eigenvalue_change: eig_change,
        });
    }
    rows
}

/// One line of [`step_study`].
#[derive(Debug, Clone, Copy)]
pub struct StepStudyRow {
    pub factor: f64,
    pub against: f64,
    pub a_column_change: f64,
    pub derivative_change: f64,
    pub eigenvalue_change: f64,
}

//! The Newmark-β method for the second-order system `M ẍ + C ẋ + K x = F(t, x, ẋ)` with constant
//! dense `M, C, K` (docs/model.md §11), with average acceleration (γ = ½, β = ¼) and the
//! state-dependent load iterated (and optionally linearised) inside the step.
//!
//! N. M. Newmark, "A method of computation for structural dynamics", J. Eng. Mech. Div.
//! ASCE 85 (1959) 67-94. With `Δ = h`:
//!
//! ```text
//! x_{n+1} = x_n + h v_n + h² [ (½ − β) a_n + β a_{n+1} ]
//! v_{n+1} = v_n + h [ (1 − γ) a_n + γ a_{n+1} ]
//! M a_{n+1} + C v_{n+1} + K x_{n+1} = F(t_{n+1}, x_{n+1}, v_{n+1})
//! ```
//!
//! With predictors `x̃ = x_n + h v_n + h²(½ − β) a_n`, `ṽ = v_n + h(1 − γ) a_n` and optional
//! approximate load Jacobians `Kx ≈ ∂F/∂x`, `Cx ≈ ∂F/∂ẋ`, the acceleration solves
//!
//! ```text
//! S a_{n+1} = F(x, v) − Kx x − Cx v − (C − Cx) ṽ − (K − Kx) x̃,
//! S = M + γ h (C − Cx) + β h² (K − Kx),
//! ```
//!
//! where the right-hand side is evaluated at the previous iterate of `a_{n+1}`
//! (fixed-point iteration; the first iterate is `a_n`). `S` is LU-factored (nalgebra's LU with
//! partial pivoting) once per step size (cached). γ = ½, β = ¼ (the trapezoidal rule on the first-order form) is
//! second order, unconditionally stable and conserves the energy of linear undamped (and
//! gyroscopic) systems exactly. The matrices and vectors are nalgebra's fixed-size ones (the
//! dimension is a const parameter), so nothing is allocated on the heap.

use nalgebra::{Const, DimMin, SMatrix, SVector, LU};

/// γ of average acceleration.
const GAMMA: f64 = 0.5;
/// β of average acceleration.
const BETA: f64 = 0.25;

/// The LU factors of an `N×N` matrix.
type Lu<const N: usize> = LU<f64, Const<N>, Const<N>>;

/// The LU factors (partial pivoting) of `a`; `None` if `a` is not finite or numerically singular:
/// a pivot of magnitude ≤ 1e-2 ε max|a_ij|.
fn factor<const N: usize>(a: SMatrix<f64, N, N>) -> Option<Lu<N>>
where
    Const<N>: DimMin<Const<N>, Output = Const<N>>,
{
    if !a.iter().all(|v| v.is_finite()) {
        return None;
    }
    let scale = a.iter().fold(0.0f64, |m, v| m.max(v.abs()));
    let tiny = scale * f64::EPSILON * 1e-2;
    let lu = LU::new(a);
    if scale > 0.0 && lu.u().diagonal().iter().all(|d| d.abs() > tiny) {
        Some(lu)
    } else {
        None
    }
}

/// Solve `A x = b` in place with the factors of [`factor`] (whose pivots are not zero).
fn solve<const N: usize>(lu: &Lu<N>, b: &mut SVector<f64, N>)
where
    Const<N>: DimMin<Const<N>, Output = Const<N>>,
{
    let solved = lu.solve_mut(b);
    debug_assert!(solved, "the pivots were checked by `factor`");
}

/// Newmark-β integrator (average acceleration) for `M ẍ + C ẋ + K x = F(t, x, ẋ)` with constant
/// dense `N×N` matrices `M, C, K` (docs/model.md §11).
#[derive(Debug, Clone)]
pub struct Newmark<const N: usize>
where
    Const<N>: DimMin<Const<N>, Output = Const<N>>,
{
    /// Relative tolerance on the change of the acceleration iterate (default 1e-10):
    /// converged if `max|Δa| ≤ tol·max|a| + abs_tol`.
    pub tol: f64,
    /// Absolute tolerance on the change of the acceleration iterate (default 1e-12).
    pub abs_tol: f64,
    /// Maximum load evaluations per step (default 20; 0 is treated as 1, which gives a
    /// linearly implicit step when load Jacobians are set).
    pub max_iter: usize,

    m: SMatrix<f64, N, N>,
    /// C and K as given (the effective ones are these minus the load Jacobians).
    c_raw: SMatrix<f64, N, N>,
    k_raw: SMatrix<f64, N, N>,
    kx: SMatrix<f64, N, N>,
    cx: SMatrix<f64, N, N>,
    c_eff: SMatrix<f64, N, N>,
    k_eff: SMatrix<f64, N, N>,
    has_jac: bool,
    /// The step size (its bits) `S` was factored for, and its factors (`None`: singular).
    s_lu: Option<(u64, Option<Lu<N>>)>,
    /// The factors of `M` (`None`: singular), once computed.
    m_lu: Option<Option<Lu<N>>>,
    xp: SVector<f64, N>,
    vp: SVector<f64, N>,
    xt: SVector<f64, N>,
    vt: SVector<f64, N>,
    a_it: SVector<f64, N>,
    rhs: SVector<f64, N>,
    rhs0: SVector<f64, N>,
    fbuf: SVector<f64, N>,
    converged: bool,
    singular: bool,
}

impl<const N: usize> Default for Newmark<N>
where
    Const<N>: DimMin<Const<N>, Output = Const<N>>,
{
    fn default() -> Self {
        Self::new()
    }
}

impl<const N: usize> Newmark<N>
where
    Const<N>: DimMin<Const<N>, Output = Const<N>>,
{
    /// A Newmark integrator for `N` degrees of freedom (docs/model.md §11); the matrices start
    /// as `M = I`, `C = K = 0`.
    pub fn new() -> Self {
        let z = SMatrix::<f64, N, N>::zeros();
        let v = SVector::<f64, N>::zeros();
        Newmark {
            tol: 1e-10,
            abs_tol: 1e-12,
            max_iter: 20,
            m: SMatrix::identity(),
            c_raw: z,
            k_raw: z,
            kx: z,
            cx: z,
            c_eff: z,
            k_eff: z,
            has_jac: false,
            s_lu: None,
            m_lu: None,
            xp: v,
            vp: v,
            xt: v,
            vt: v,
            a_it: v,
            rhs: v,
            rhs0: v,
            fbuf: v,
            converged: true,
            singular: false,
        }
    }

    /// Set the constant matrices, row-major `N×N` each (docs/model.md §11). The effective matrix is
    /// factored lazily on the next step and cached by step size.
    pub fn set_matrices(&mut self, m: &[f64], c: &[f64], k: &[f64]) {
        assert!(m.len() == N * N && c.len() == N * N && k.len() == N * N, "matrix size");
        self.m = SMatrix::from_row_slice(m);
        self.c_raw = SMatrix::from_row_slice(c);
        self.k_raw = SMatrix::from_row_slice(k);
        self.m_lu = None;
        self.rebuild_effective();
    }

    /// Set approximate load Jacobians `kx ≈ ∂F/∂x`, `cx ≈ ∂F/∂ẋ` (row-major `N×N`), docs/model.md
    /// §11. They are moved into the implicit effective matrix (`K − kx`, `C − cx`); only the
    /// remainder `F − kx x − cx ẋ` is iterated. Exact Jacobians of a linear load give
    /// convergence in one solve (two load evaluations to confirm it).
    pub fn set_load_jacobians(&mut self, kx: &[f64], cx: &[f64]) {
        assert!(kx.len() == N * N && cx.len() == N * N, "jacobian size");
        self.kx = SMatrix::from_row_slice(kx);
        self.cx = SMatrix::from_row_slice(cx);
        self.has_jac = kx.iter().chain(cx.iter()).any(|&v| v != 0.0);
        self.rebuild_effective();
    }

    /// Whether the last [`step`](Self::step) met the iteration tolerance (docs/model.md §11).
    pub fn last_converged(&self) -> bool {
        self.converged
    }

    /// Whether the last step / initial acceleration met a singular (or non-finite) matrix; the
    /// outputs were then set to NaN (docs/model.md §11).
    pub fn last_singular(&self) -> bool {
        self.singular
    }

    fn rebuild_effective(&mut self) {
        self.c_eff = self.c_raw - self.cx;
        self.k_eff = self.k_raw - self.kx;
        self.s_lu = None;
    }

    /// The factors of `S = M + γh C_eff + βh² K_eff` for the step `h`, `None` if singular.
    fn effective_factors(&mut self, h: f64) -> Option<&Lu<N>> {
        let key = h.to_bits();
        if !matches!(self.s_lu, Some((k, _)) if k == key) {
            let (gh, bh2) = (GAMMA * h, BETA * h * h);
            self.s_lu = Some((key, factor(self.m + self.c_eff * gh + self.k_eff * bh2)));
        }
        self.s_lu.as_ref().and_then(|(_, lu)| lu.as_ref())
    }

    /// Consistent initial acceleration `a = M⁻¹ (F(t, x, v) − C v − K x)` (docs/model.md §11).
    pub fn initial_acceleration<E, F>(
        &mut self,
        load: &mut F,
        t: f64,
        x: &[f64],
        v: &[f64],
        a: &mut [f64],
    ) -> Result<(), E>
    where
        F: FnMut(f64, &[f64], &[f64], &mut [f64]) -> Result<(), E>,
    {
        let m = self.m;
        let m_lu = self.m_lu.get_or_insert_with(|| factor(m));
        load(t, x, v, self.fbuf.as_mut_slice())?;
        self.singular = m_lu.is_none();
        let Some(lu) = m_lu else {
            a.fill(f64::NAN);
            return Ok(());
        };
        assert!(x.len() == N && v.len() == N && a.len() == N, "state size");
        let (xs, vs) = (SVector::<f64, N>::from_column_slice(x), SVector::<f64, N>::from_column_slice(v));
        let mut acc = self.fbuf - self.c_raw * vs - self.k_raw * xs;
        solve(lu, &mut acc);
        a.copy_from_slice(acc.as_slice());
        Ok(())
    }

    /// Advance `(t, x, v, a)` (`N` values each) by `h` (docs/model.md §11); `a` must be consistent at `t` (see
    /// [`initial_acceleration`](Self::initial_acceleration)). The load is evaluated at `t + h`
    /// on the iterates; returns the number of load evaluations. If the iteration does not meet
    /// the tolerance within `max_iter`, the last iterate is returned and
    /// [`last_converged`](Self::last_converged) is `false`. An `Err` from the load leaves
    /// `x, v, a` unchanged.
    pub fn step<E, F>(
        &mut self,
        load: &mut F,
        t: f64,
        h: f64,
        x: &mut [f64],
        v: &mut [f64],
        a: &mut [f64],
    ) -> Result<usize, E>
    where
        F: FnMut(f64, &[f64], &[f64], &mut [f64]) -> Result<(), E>,
    {
        assert!(x.len() == N && v.len() == N && a.len() == N, "state size");
        self.converged = false;
        self.singular = false;
        if h == 0.0 {
            self.converged = true;
            return Ok(0);
        }
        if self.effective_factors(h).is_none() {
            self.singular = true;
            for s in [&mut *x, &mut *v, &mut *a] {
                s.fill(f64::NAN);
            }
            return Ok(0);
        }
        let (g, b) = (GAMMA, BETA);
        let (gh, bh2) = (g * h, b * h * h);
        for i in 0..N {
            self.xp[i] = x[i] + h * v[i] + h * h * (0.5 - b) * a[i];
            self.vp[i] = v[i] + h * (1.0 - g) * a[i];
        }
        self.rhs0 = -(self.c_eff * self.vp) - self.k_eff * self.xp;
        self.a_it = SVector::from_column_slice(a);
        let t1 = t + h;
        let max_iter = self.max_iter.max(1);
        let mut iters = 0;
        while iters < max_iter {
            self.xt = self.xp + self.a_it * bh2;
            self.vt = self.vp + self.a_it * gh;
            load(t1, self.xt.as_slice(), self.vt.as_slice(), self.fbuf.as_mut_slice())?;
            iters += 1;
            self.rhs = self.fbuf + self.rhs0;
            if self.has_jac {
                self.rhs -= self.kx * self.xt + self.cx * self.vt;
            }
            let Some((_, Some(lu))) = self.s_lu.as_ref() else { unreachable!("factored above") };
            solve(lu, &mut self.rhs);
            let (mut dmax, mut amax) = (0.0f64, 0.0f64);
            for i in 0..N {
                dmax = dmax.max((self.rhs[i] - self.a_it[i]).abs());
                amax = amax.max(self.rhs[i].abs());
            }
            core::mem::swap(&mut self.a_it, &mut self.rhs);
            if !(dmax.is_finite() && amax.is_finite()) {
                break;
            }
            if dmax <= self.tol * amax + self.abs_tol {
                self.converged = true;
                break;
            }
        }
        for i in 0..N {
            x[i] = self.xp[i] + bh2 * self.a_it[i];
            v[i] = self.vp[i] + gh * self.a_it[i];
            a[i] = self.a_it[i];
        }
        Ok(iters)
    }
}

#[cfg(test)]
mod tests {
    use super::super::test_problems::{order, R};
    use super::super::EmbeddedRk;
    use super::*;

    fn no_load(_t: f64, _x: &[f64], _v: &[f64], f: &mut [f64]) -> R {
        f.iter_mut().for_each(|e| *e = 0.0);
        Ok(())
    }

    fn newmark_osc(omega: f64, h: f64, steps: usize) -> (f64, f64, Newmark<1>) {
        let mut nm = Newmark::<1>::new();
        nm.set_matrices(&[1.0], &[0.0], &[omega * omega]);
        let (mut x, mut v, mut a) = ([1.0], [0.0], [0.0]);
        nm.initial_acceleration(&mut no_load, 0.0, &x, &v, &mut a).unwrap();
        let mut t = 0.0;
        for _ in 0..steps {
            nm.step(&mut no_load, t, h, &mut x, &mut v, &mut a).unwrap();
            t += h;
        }
        (x[0], v[0], nm)
    }

    #[test]
    fn second_order_on_undamped_oscillator() {
        let omega = 2.0;
        let t_end = 5.0;
        let e = |steps: usize| {
            let (x, v, _) = newmark_osc(omega, t_end / steps as f64, steps);
            let (xe, ve) = ((omega * t_end).cos(), -omega * (omega * t_end).sin());
            ((x - xe).powi(2) + ((v - ve) / omega).powi(2)).sqrt()
        };
        let (e1, e2, e3) = (e(100), e(200), e(400));
        let (p1, p2) = (order(e1, e2), order(e2, e3));
        eprintln!("Newmark errors {e1:e} {e2:e} {e3:e}; ratios {:.3} {:.3}; orders {p1:.3} {p2:.3}", e1 / e2, e2 / e3);
        assert!((e2 / e3 - 4.0).abs() < 0.2, "ratio {}", e2 / e3);
    }

    #[test]
    fn energy_and_unconditional_stability() {
        let omega = 3.0;
        let energy = |x: f64, v: f64| 0.5 * v * v + 0.5 * omega * omega * x * x;
        let e0 = energy(1.0, 0.0);
        let (x, v, nm) = newmark_osc(omega, 0.01, 10_000);
        let rel = (energy(x, v) - e0).abs() / e0;
        eprintln!("Newmark energy drift over 1e4 steps: {rel:e}");
        assert!(rel <= 1e-12);
        assert!(nm.last_converged());
        // h ω = 10: no growth (and energy still conserved), 1000 steps.
        let mut nm = Newmark::<1>::new();
        nm.set_matrices(&[1.0], &[0.0], &[omega * omega]);
        let h = 10.0 / omega;
        let (mut x, mut v, mut a) = ([1.0], [0.0], [0.0]);
        nm.initial_acceleration(&mut no_load, 0.0, &x, &v, &mut a).unwrap();
        let mut emax = 0.0f64;
        for k in 0..1000 {
            nm.step(&mut no_load, k as f64 * h, h, &mut x, &mut v, &mut a).unwrap();
            emax = emax.max(energy(x[0], v[0]));
            assert!(x[0].abs() <= 1.0 + 1e-12);
        }
        eprintln!("hω = 10: max energy / E0 - 1 = {:e}", emax / e0 - 1.0);
        assert!(emax / e0 - 1.0 <= 1e-12);
    }

    #[test]
    fn velocity_load_iteration_matches_structural_damping() {
        let (omega, c, f0, big_omega) = (4.0, 0.8, 2.0, 3.0);
        let h = 0.02;
        let steps = 500;
        let forcing = move |t: f64| f0 * (big_omega * t).cos();
        // Reference: damping in C.
        let mut nm_ref = Newmark::<1>::new();
        nm_ref.set_matrices(&[1.0], &[c], &[omega * omega]);
        let mut lref = |t: f64, _x: &[f64], _v: &[f64], f: &mut [f64]| -> R {
            f[0] = forcing(t);
            Ok(())
        };
        let mut sr = ([0.5], [0.0], [0.0]);
        nm_ref.initial_acceleration(&mut lref, 0.0, &sr.0, &sr.1, &mut sr.2).unwrap();
        // Damping through the load closure.
        let mut lv = |t: f64, _x: &[f64], v: &[f64], f: &mut [f64]| -> R {
            f[0] = forcing(t) - c * v[0];
            Ok(())
        };
        let mut nm = Newmark::<1>::new();
        nm.tol = 1e-14;
        nm.abs_tol = 1e-15;
        nm.max_iter = 100;
        nm.set_matrices(&[1.0], &[0.0], &[omega * omega]);
        let mut s = sr;
        nm.initial_acceleration(&mut lv, 0.0, &s.0, &s.1, &mut s.2).unwrap();
        assert!((s.2[0] - sr.2[0]).abs() < 1e-15);
        // Same with the exact load Jacobian folded in.
        let mut nj = Newmark::<1>::new();
        nj.tol = 1e-14;
        nj.abs_tol = 1e-15;
        nj.set_matrices(&[1.0], &[0.0], &[omega * omega]);
        nj.set_load_jacobians(&[0.0], &[-c]);
        let mut sj = sr;
        let (mut it_fp, mut it_jac) = (0, 0);
        let mut maxdiff = 0.0f64;
        for k in 0..steps {
            let t = k as f64 * h;
            nm_ref.step(&mut lref, t, h, &mut sr.0, &mut sr.1, &mut sr.2).unwrap();
            it_fp += nm.step(&mut lv, t, h, &mut s.0, &mut s.1, &mut s.2).unwrap();
            assert!(nm.last_converged());
            let iterations = nj.step(&mut lv, t, h, &mut sj.0, &mut sj.1, &mut sj.2).unwrap();
            it_jac += iterations;
            assert!(nj.last_converged());
            assert!(iterations <= 2);
            maxdiff = maxdiff
                .max((s.0[0] - sr.0[0]).abs())
                .max((s.1[0] - sr.1[0]).abs())
                .max((sj.0[0] - sr.0[0]).abs())
                .max((sj.1[0] - sr.1[0]).abs());
        }
        eprintln!(
            "damping via load: max diff {maxdiff:e}; mean iterations fixed-point {:.2}, with Jacobian {:.2}",
            it_fp as f64 / steps as f64,
            it_jac as f64 / steps as f64
        );
        assert!(maxdiff <= 1e-9);
        assert!(it_fp > it_jac);
        // Iteration limit: with max_iter = 1 and a strong velocity load the flag says "not converged".
        let mut nl = Newmark::<1>::new();
        nl.max_iter = 1;
        nl.set_matrices(&[1.0], &[0.0], &[omega * omega]);
        let mut s1 = ([0.5], [0.0], [0.0]);
        nl.initial_acceleration(&mut lv, 0.0, &s1.0, &s1.1, &mut s1.2).unwrap();
        assert_eq!(nl.step(&mut lv, 0.0, h, &mut s1.0, &mut s1.1, &mut s1.2).unwrap(), 1);
        assert!(!nl.last_converged());
        assert!(s1.0[0].is_finite());
    }

    #[test]
    fn gyroscopic_two_dof() {
        // M = I, K = diag(k1, k2), C = [[0, g], [−g, 0]] (skew, gyroscopic): energy
        // ½vᵀv + ½xᵀKx is exactly conserved by the trapezoidal rule; compare with a tight
        // Dormand-Prince reference for second order convergence.
        let (k1, k2, g) = (4.0, 9.0, 1.5);
        let m = [1.0, 0.0, 0.0, 1.0];
        let c = [0.0, g, -g, 0.0];
        let k = [k1, 0.0, 0.0, k2];
        let t_end = 4.0;
        let mut rhs = |_t: f64, y: &[f64], d: &mut [f64]| -> R {
            d[0] = y[2];
            d[1] = y[3];
            d[2] = -k1 * y[0] - g * y[3];
            d[3] = -k2 * y[1] + g * y[2];
            Ok(())
        };
        let mut dp = EmbeddedRk::new(&super::super::DormandPrince, 4, 1e-12, 1e-12);
        let (mut t, mut yref) = (0.0, [1.0, 0.0, 0.0, 0.5]);
        dp.integrate(&mut rhs, &mut t, &mut yref, t_end).unwrap();
        let energy = |x: &[f64; 2], v: &[f64; 2]| {
            0.5 * (v[0] * v[0] + v[1] * v[1]) + 0.5 * (k1 * x[0] * x[0] + k2 * x[1] * x[1])
        };
        let run = |steps: usize| {
            let mut nm = Newmark::<2>::new();
            nm.set_matrices(&m, &c, &k);
            let (mut x, mut v, mut a) = ([1.0, 0.0], [0.0, 0.5], [0.0; 2]);
            let e0 = energy(&x, &v);
            nm.initial_acceleration(&mut no_load, 0.0, &x, &v, &mut a).unwrap();
            let h = t_end / steps as f64;
            let mut drift = 0.0f64;
            for s in 0..steps {
                nm.step(&mut no_load, s as f64 * h, h, &mut x, &mut v, &mut a).unwrap();
                drift = drift.max((energy(&x, &v) - e0).abs() / e0);
            }
            let err = ((x[0] - yref[0]).powi(2)
                + (x[1] - yref[1]).powi(2)
                + (v[0] - yref[2]).powi(2)
                + (v[1] - yref[3]).powi(2))
            .sqrt();
            (err, drift)
        };
        let ((e1, d1), (e2, d2), (e3, d3)) = (run(200), run(400), run(800));
        eprintln!(
            "gyroscopic 2-DOF errors {e1:e} {e2:e} {e3:e}, ratios {:.3} {:.3}; energy drift {:e}",
            e1 / e2,
            e2 / e3,
            d1.max(d2).max(d3)
        );
        assert!((e2 / e3 - 4.0).abs() < 0.2);
        assert!(d1.max(d2).max(d3) <= 1e-12);
    }

    #[test]
    fn coupled_nonlinear_load_and_singular() {
        // Stiffening spring through the load: x'' + x = −x³ (Duffing), energy
        // ½v² + ½x² + ¼x⁴. The implicit midpoint-like average acceleration is not exactly
        // energy conserving for the nonlinear case, but with the iteration converged the
        // drift is O(h²) and bounded.
        let mut nm = Newmark::<1>::new();
        nm.set_matrices(&[1.0], &[0.0], &[1.0]);
        let mut duff = |_t: f64, x: &[f64], _v: &[f64], f: &mut [f64]| -> R {
            f[0] = -x[0] * x[0] * x[0];
            Ok(())
        };
        let (mut x, mut v, mut a) = ([1.0], [0.0], [0.0]);
        nm.initial_acceleration(&mut duff, 0.0, &x, &v, &mut a).unwrap();
        let en = |x: f64, v: f64| 0.5 * v * v + 0.5 * x * x + 0.25 * x.powi(4);
        let e0 = en(x[0], v[0]);
        let h = 0.01;
        let mut drift = 0.0f64;
        for s in 0..2000 {
            nm.step(&mut duff, s as f64 * h, h, &mut x, &mut v, &mut a).unwrap();
            assert!(nm.last_converged());
            drift = drift.max((en(x[0], v[0]) - e0).abs() / e0);
        }
        eprintln!("Duffing energy drift {drift:e}");
        assert!(drift < 1e-3);
        // Load error propagates and leaves the state unchanged.
        let mut bad = |_t: f64, _x: &[f64], _v: &[f64], _f: &mut [f64]| -> Result<(), i32> { Err(7) };
        let (x0, v0, a0) = (x, v, a);
        assert_eq!(nm.step(&mut bad, 0.0, h, &mut x, &mut v, &mut a), Err(7));
        assert_eq!((x, v, a), (x0, v0, a0));
        // Singular effective matrix -> NaN + flag.
        let mut ns = Newmark::<1>::new();
        ns.set_matrices(&[0.0], &[0.0], &[0.0]);
        let (mut x, mut v, mut a) = ([1.0], [0.0], [0.0]);
        ns.step(&mut no_load, 0.0, 0.1, &mut x, &mut v, &mut a).unwrap();
        assert!(ns.last_singular() && x[0].is_nan());
    }

    #[test]
    fn factor_pivots_and_detects_singular_matrices() {
        // needs pivoting (zero leading entry); the solution of a known right-hand side
        let a = SMatrix::<f64, 3, 3>::from_row_slice(&[0.0, 2.0, 1.0, 1.0, 1.0, 1.0, 2.0, 1.0, 3.0]);
        let xs = SVector::<f64, 3>::new(1.0, -2.0, 3.0);
        let mut b = a * xs;
        solve(&factor(a).expect("regular"), &mut b);
        // a well-conditioned 3×3 system: the solution to a few ulp
        assert!((b - xs).amax() < 1e-14, "{b}");
        // rank 1, zero, not finite
        assert!(factor(SMatrix::<f64, 2, 2>::from_row_slice(&[1.0, 2.0, 2.0, 4.0])).is_none());
        assert!(factor(SMatrix::<f64, 2, 2>::zeros()).is_none());
        assert!(factor(SMatrix::<f64, 2, 2>::from_row_slice(&[1.0, f64::NAN, 0.0, 1.0])).is_none());
    }
}

//! Several flap modes of the elastic blade, clamped or hinged (docs/model.md §3): known analytical
//! cases for each capability (rotating string, cantilever and pinned-free beams, Southwell
//! coefficients, hinge spring), convergence with elements, orthogonality, the modal integrals,
//! the `blade_frequency` semantics, and the UH-60A against Bowen-Davies.

use helielastic::physics::aircraft::Aircraft;
use helielastic::physics::blade::{
    elastic_mode, flap_modes, frequency_floor, BladeError, BladeModel, BladeRoot, BladeStructure, DEFAULT_ELEMENTS,
};
use helielastic::physics::helicopter::blade_structure;
use std::f64::consts::PI;

fn uniform(root: f64, tip: f64, m: f64, ei: f64) -> BladeStructure {
    BladeStructure { r_m: vec![root, tip], mass_per_length: vec![m], ei_flap: vec![ei] }
}

fn rel(a: f64, b: f64) -> f64 {
    (a - b).abs() / b.abs()
}

fn hinged_at(s: &BladeStructure, spring: f64) -> BladeRoot {
    BladeRoot::Hinged { offset: s.r_m[0], spring }
}

/// The UH-60A blade of the bundled aircraft file, hinged at its hinge offset with its spring.
fn uh60a() -> (BladeStructure, BladeRoot) {
    let a = Aircraft::uh60a();
    let root =
        BladeRoot::Hinged { offset: a.main_rotor.hinge_offset_m, spring: a.main_rotor.rigid_blade.spring_n_m_per_rad };
    (blade_structure(&a), root)
}

/// The `n` first roots (n ≥ 1) of `f` at or above `from`, bracketed on a grid of step `dx` and
/// bisected (independent of the code under test).
fn roots(f: impl Fn(f64) -> f64, from: f64, dx: f64, n: usize) -> Vec<f64> {
    let mut out = Vec::new();
    let mut a = from;
    while out.len() < n {
        let b = a + dx;
        if f(a).signum() != f(b).signum() && (f(a) - f(b)).abs() < 1e3 {
            let (mut lo, mut hi) = (a, b);
            for _ in 0..200 {
                let mid = 0.5 * (lo + hi);
                if f(lo).signum() == f(mid).signum() {
                    lo = mid
                } else {
                    hi = mid
                }
            }
            out.push(0.5 * (lo + hi));
        }
        a = b;
    }
    out
}

/// βL of the uniform cantilever: 1 + cos βL cosh βL = 0.
fn cantilever_roots(n: usize) -> Vec<f64> {
    roots(|x| 1.0 + x.cos() * x.cosh(), 0.5, 1e-3, n)
}

/// βL of the uniform pinned-free beam's elastic modes: tan βL = tanh βL, i.e. sin βL cosh βL − cos βL sinh βL = 0.
fn pinned_free_roots(n: usize) -> Vec<f64> {
    roots(|x| x.sin() * x.cosh() - x.cos() * x.sinh(), 1.0, 1e-3, n)
}

// ---------------------------------------------------------------------------------------------
// Known analytical cases
// ---------------------------------------------------------------------------------------------

/// The uniform rotating string pinned at the axis (EI = 0, e = 0): `((1 − x²) w')' + 2(ω/Ω)² w = 0`
/// is Legendre's equation, regular at the tip for `P_ν`, and `w(0) = 0` takes the odd ones:
/// `(ω/Ω)² = ν(ν + 1)/2 = 1, 6, 15, 28` for ν = 1, 3, 5, 7, with shapes `P_ν(r/R)`.
#[test]
fn hinged_rotating_string_is_legendre() {
    let (r, om) = (8.0, 27.0);
    let s = uniform(0.0, r, 10.0, 1.0e5);
    let exact = [1.0f64, 6.0, 15.0, 28.0].map(|k| k.sqrt() * om);
    let mut prev = [f64::INFINITY; 4];
    for n in [5usize, 10, 20, 40, 80] {
        let blade = BladeModel::new(&s, hinged_at(&s, 0.0), n).unwrap();
        let w = blade.frequencies(om, 0.0, 4).unwrap();
        for i in 0..4 {
            let e = rel(w[i], exact[i]);
            eprintln!(
                "string, {n} elements: mode {}: ω/Ω = {:.8} (exact {:.8}), rel. error {e:.2e}",
                i + 1,
                w[i] / om,
                exact[i] / om
            );
            // P1 and P3 are cubics, which the Hermite elements contain: exact to round-off
            if i < 2 {
                assert!(e < 1e-9, "mode {} with {n} elements: {e}", i + 1);
            } else {
                // Rayleigh-Ritz: an upper bound, converging as the mesh is refined
                assert!(w[i] >= exact[i] * (1.0 - 1e-12));
                assert!(e < prev[i] || e < 1e-10, "mode {}: {e} after {}", i + 1, prev[i]);
                prev[i] = e;
            }
        }
    }
    // with the default mesh, modes 3-4 within 1e-6 (the quintic and septic on 40 cubics)
    let blade = BladeModel::new(&s, hinged_at(&s, 0.0), DEFAULT_ELEMENTS).unwrap();
    let w = blade.frequencies(om, 0.0, 4).unwrap();
    assert!(rel(w[2], exact[2]) < 1e-6 && rel(w[3], exact[3]) < 1e-6);
    // the shapes: φ_ν = R P_ν(r/R) (normalised φ(R) = R − e = R, P_ν(1) = 1)
    let modes = blade.modes(om, 0.0, 4).unwrap();
    let legendre: [fn(f64) -> f64; 4] = [
        |x: f64| x,
        |x: f64| (5.0 * x.powi(3) - 3.0 * x) / 2.0,
        |x: f64| (63.0 * x.powi(5) - 70.0 * x.powi(3) + 15.0 * x) / 8.0,
        |x: f64| (429.0 * x.powi(7) - 693.0 * x.powi(5) + 315.0 * x.powi(3) - 35.0 * x) / 16.0,
    ];
    for (i, (m, p)) in modes.modes.iter().zip(legendre).enumerate() {
        // P1, P3 exact; P5, P7 interpolated: the shape error is about the square root of the
        // frequency error (the Rayleigh quotient is stationary), ≈ 1e-4 for 1e-8
        let tol = if i < 2 { 1e-9 } else { 1e-4 };
        for k in 1..=40 {
            let x = k as f64 / 40.0;
            assert!((m.phi(x * r) - r * p(x)).abs() < tol * r, "r/R = {x}: {} vs {}", m.phi(x * r), r * p(x));
        }
    }
    // the attainable range of blade_frequency (mode 2 of the hinged blade) starts at the
    // string's √6 Ω (times the margin 1 + 1e-3 of docs/model.md §3)
    let min = blade.attainable(om).unwrap().min;
    assert!(rel(min, 6f64.sqrt() * om * (1.0 + 1e-3)) < 1e-9, "{min}");
}

/// The uniform non-rotating cantilever: `ω_n = (β_n L)² √(EI/(m L⁴))` with
/// `1 + cos βL cosh βL = 0` (βL = 1.8751, 4.6941, 7.8548, 10.9955).
#[test]
fn nonrotating_cantilever_modes_1_to_4() {
    let (l, m, ei): (f64, f64, f64) = (5.0, 12.0, 2.0e5);
    let s = uniform(0.0, l, m, ei);
    let beta = cantilever_roots(4);
    assert!((beta[0] - 1.875_104_068_711_961).abs() < 1e-9);
    let scale = (ei / (m * l.powi(4))).sqrt();
    let mut prev = [f64::INFINITY; 4];
    for n in [4usize, 8, 16, 32] {
        let w = BladeModel::new(&s, BladeRoot::Clamped, n).unwrap().frequencies(0.0, 1.0, 4).unwrap();
        for i in 0..4 {
            let exact = beta[i] * beta[i] * scale;
            let e = rel(w[i], exact);
            eprintln!("cantilever, {n} elements: mode {}: rel. error {e:.2e}", i + 1);
            assert!(w[i] >= exact * (1.0 - 1e-12), "Rayleigh-Ritz upper bound");
            // the Hermite cubic's frequency error falls as h⁴: ×1/16 per halving (12-20 allowed),
            // once the mesh resolves the mode (16 elements on for four modes)
            if n > 8 {
                let ratio = prev[i] / e;
                assert!(ratio > 12.0 && ratio < 20.0, "mode {}: error ratio {ratio} at {n} elements", i + 1);
            }
            prev[i] = e;
        }
    }
    let w = BladeModel::new(&s, BladeRoot::Clamped, DEFAULT_ELEMENTS).unwrap().frequencies(0.0, 1.0, 4).unwrap();
    for i in 0..4 {
        // 40 elements: the fourth mode's 1e-5 of 32 elements × (32/40)⁴
        assert!(rel(w[i], beta[i] * beta[i] * scale) < 5e-6, "mode {}", i + 1);
    }
}

/// The uniform non-rotating pinned-free beam (the hinged blade at rest without a spring): a rigid
/// mode at ω = 0, then `ω_n = (β_n L)² √(EI/(m L⁴))` with `tan βL = tanh βL`
/// (βL = 3.9266, 7.0686, 10.2102).
#[test]
fn nonrotating_hinged_blade_is_the_pinned_free_beam() {
    let (e, r, m, ei): (f64, f64, f64, f64) = (0.5, 6.0, 9.0, 1.5e5);
    let s = uniform(e, r, m, ei);
    let l = r - e;
    let beta = pinned_free_roots(3);
    assert!((beta[0] - 3.926_602_312_047_919).abs() < 1e-9, "{}", beta[0]);
    let scale = (ei / (m * l.powi(4))).sqrt();
    let w = BladeModel::new(&s, hinged_at(&s, 0.0), DEFAULT_ELEMENTS).unwrap().frequencies(0.0, 1.0, 4).unwrap();
    // the rigid mode: zero to the round-off of ω² (≈ 1e-12 of the largest eigenvalue)
    assert!(w[0] < 1e-3 * w[1], "rigid mode at rest: {}", w[0]);
    for i in 0..3 {
        let exact = beta[i] * beta[i] * scale;
        eprintln!("pinned-free mode {}: {:.6} rad/s vs {exact:.6}", i + 2, w[i + 1]);
        // on 40 elements the h⁴ error of a mode with up to three nodes (cantilever test): < 1e-5
        assert!(rel(w[i + 1], exact) < 1e-5);
        assert!(w[i + 1] >= exact * (1.0 - 1e-12), "Rayleigh-Ritz upper bound");
    }
}

/// Southwell's `ω_n² = ω_n,0² + K_n Ω²`: in the stiff limit `K_n` is the first-order perturbation
/// `∫ T φ_n'² dr / (Ω² ∫ m φ_n² dr)` of the non-rotating mode, evaluated here by midpoint
/// quadrature on the analytic mode shapes (uniform blade from the axis, `T = mΩ²(R² − r²)/2`):
/// cantilever modes 1-3 (1.1933, 6.4782, 17.860) and the pinned-free beam's elastic modes 1-2.
/// Its rigid mode has `φ = r` and `ω = Ω` exactly at any Ω and EI (`φ'' = 0`).
#[test]
fn southwell_coefficients_of_the_stiff_limit() {
    fn k_of(shape: &dyn Fn(f64) -> (f64, f64)) -> f64 {
        let n = 40_000;
        let (mut num, mut den) = (0.0, 0.0);
        for i in 0..n {
            let x = (i as f64 + 0.5) / n as f64;
            let (p, dp) = shape(x);
            num += 0.5 * (1.0 - x * x) * dp * dp;
            den += p * p;
        }
        num / den
    }
    let cantilever = |b: f64| {
        let sig = (b.cosh() + b.cos()) / (b.sinh() + b.sin());
        move |x: f64| {
            let z = b * x;
            (z.cosh() - z.cos() - sig * (z.sinh() - z.sin()), b * (z.sinh() + z.sin() - sig * (z.cosh() - z.cos())))
        }
    };
    // pinned-free: φ = sin βx + (sin βL / sinh βL) sinh βx (zero moment and shear at the tip)
    let pinned = |b: f64| {
        let c = b.sin() / b.sinh();
        move |x: f64| ((b * x).sin() + c * (b * x).sinh(), b * ((b * x).cos() + c * (b * x).cosh()))
    };
    let s = uniform(0.0, 1.0, 1.0, 1.0);
    let cases: Vec<(BladeRoot, usize, f64)> = cantilever_roots(3)
        .into_iter()
        .enumerate()
        .map(|(i, b)| (BladeRoot::Clamped, i, k_of(&cantilever(b))))
        .chain(pinned_free_roots(2).into_iter().enumerate().map(|(i, b)| (hinged_at(&s, 0.0), i + 1, k_of(&pinned(b)))))
        .collect();
    for (root, i, k_exact) in cases {
        let blade = BladeModel::new(&s, root, DEFAULT_ELEMENTS).unwrap();
        let lam = |om: f64| blade.frequencies(om, 1.0, 4).unwrap()[i].powi(2);
        // K from λ(Ω) − λ(0) = K Ω² + c Ω⁴ + … at Ω and 2Ω, Richardson-extrapolated (the c Ω⁴
        // term out): at Ω = 2 % of the lowest elastic frequency what is left, O((KΩ²/Δλ)²) with
        // Δλ the gap to the neighbouring modes, is below 1e-5, and so is the eigenvalue
        // round-off (≈ 1e-7 rad²/s² here) against K Ω²
        let rest = blade.frequencies(0.0, 1.0, 4).unwrap();
        let om = 0.02 * rest.iter().cloned().find(|&w| w > 1e-3 * rest[3]).unwrap();
        let (k1, k2) = ((lam(om) - lam(0.0)) / (om * om), (lam(2.0 * om) - lam(0.0)) / (4.0 * om * om));
        let k_fe = (4.0 * k1 - k2) / 3.0;
        eprintln!("Southwell {root:?} mode {}: K = {k_fe:.5} (analytic mode: {k_exact:.5})", i + 1);
        assert!(rel(k_fe, k_exact) < 1e-4, "{root:?} mode {}: {k_fe} vs {k_exact}", i + 1);
    }
    let blade = BladeModel::new(&s, hinged_at(&s, 0.0), DEFAULT_ELEMENTS).unwrap();
    for om in [3.0, 10.0, 100.0, 1000.0] {
        // to the eigenvalue round-off ε λ_max/Ω² (λ_max ≈ 3e9 here): < 1e-7 from Ω = 3
        assert!(rel(blade.frequencies(om, 1.0, 1).unwrap()[0], om) < 1e-7, "rigid mode at Ω = {om}");
    }
}

/// The rigid flap mode with a hinge spring: a very stiff hinged blade has
/// `ω² = Ω²(1 + e Sβ/Iβ) + Kβ/Iβ` (docs/model.md §3), up to `O(Ω²/ω_bending²)`.
#[test]
fn hinge_spring_adds_k_over_i_to_the_rigid_mode() {
    let (e, r, mu): (f64, f64, f64) = (0.4, 8.0, 10.0);
    let l = r - e;
    let (s_beta, i_beta) = (mu * l * l / 2.0, mu * l.powi(3) / 3.0);
    let ei = 1e9;
    let s = uniform(e, r, mu, ei);
    for (om, spring) in [(27.0, 0.0), (27.0, 2.0e3), (27.0, 2.0e4), (0.0, 2.0e4)] {
        let blade = BladeModel::new(&s, hinged_at(&s, spring), DEFAULT_ELEMENTS).unwrap();
        let w = blade.frequencies(om, 1.0, 2).unwrap();
        let exact = (om * om * (1.0 + e * s_beta / i_beta) + spring / i_beta).sqrt();
        eprintln!("hinge spring {spring} N m/rad at Ω = {om}: ω1 = {:.8}, rigid blade {exact:.8}", w[0]);
        // bending ω2 ≈ 1.6e4 rad/s here: (ω1/ω2)² ≈ 3e-6 (the spring is 2 % of ω1² at 2e4, all
        // of it at rest); the blade's bending compliance in series with the spring softens it
        // by a relative O(Kβ L/EI) ≤ 1.5e-4, and bends the mode as much
        let tol = 1e-5 + spring * l / ei;
        assert!(rel(w[0], exact) < tol, "{} vs {exact}", w[0]);
        let m = blade.modes(om, 1.0, 1).unwrap();
        assert!(rel(m.modes[0].m_star, i_beta) < 2.0 * tol && rel(m.modes[0].s0, s_beta) < 2.0 * tol);
    }
    // the spring lies on the hinge: the clamped blade ignores nothing, a hinge inside the data
    // leaves the inboard part out (uniform blade from 0 hinged at e = the same blade from e)
    let long = uniform(0.0, r, mu, 3e5);
    let short = uniform(e, r, mu, 3e5);
    let a = BladeModel::new(&long, BladeRoot::Hinged { offset: e, spring: 1e4 }, DEFAULT_ELEMENTS).unwrap();
    let b = BladeModel::new(&short, hinged_at(&short, 1e4), DEFAULT_ELEMENTS).unwrap();
    let (fa, fb) = (a.frequencies(27.0, 1.0, 4).unwrap(), b.frequencies(27.0, 1.0, 4).unwrap());
    for i in 0..4 {
        assert!(rel(fa[i], fb[i]) < 1e-6, "mode {}: {} vs {}", i + 1, fa[i], fb[i]);
    }
}

// ---------------------------------------------------------------------------------------------
// Numerics: convergence, orthogonality, the modal integrals
// ---------------------------------------------------------------------------------------------

/// The UH-60A blade's four modes, hinged and clamped (own EI and the paper's 46.39 rad/s), against
/// a 160-element reference: the default mesh is converged far below the data's accuracy. (The
/// limit moves with the mesh at the 1e-5 level: the 1.9 mm zero-EI and 2.6 mm bays at the root
/// lie inside the first element, whose length sets how they act; a finer reference meets the
/// round-off of the stiff blade's lowest eigenvalue, ε λ_max ∝ n⁴.)
#[test]
fn uh60a_modes_converge_with_elements() {
    let (s, hinged) = uh60a();
    for (root, bf) in [(hinged, 0.0), (BladeRoot::Clamped, 0.0), (BladeRoot::Clamped, 46.39)] {
        let at = |n: usize| flap_modes(&s, root, 26.83, bf, 4, n).unwrap();
        let reference = at(160);
        let (coarse, default) = (at(10), at(DEFAULT_ELEMENTS));
        for i in 0..4 {
            let e = |m: &helielastic::physics::blade::BladeModes| rel(m.modes[i].omega, reference.modes[i].omega);
            eprintln!(
                "{root:?} bf {bf}: mode {}: rel. error 10 elements {:.1e}, {DEFAULT_ELEMENTS}: {:.1e}",
                i + 1,
                e(&coarse),
                e(&default)
            );
            assert!(e(&default) < 1e-4, "mode {}", i + 1);
            assert!(e(&default) < e(&coarse) || e(&default) < 1e-5, "mode {}", i + 1);
            assert!(rel(default.modes[i].m_star, reference.modes[i].m_star) < 1e-3);
        }
        assert!(rel(default.ei_scale, reference.ei_scale) < 1e-4);
    }
}

/// The modes are orthogonal in the mass and in the stiffness (`M_ij`, `K_ij` diagonal to
/// round-off), `K_ii = ω_i² M_ii`, and the centrifugal integral is the slope of the frequency
/// in Ω² (Hellmann-Feynman: `∂ω_i²/∂Ω² = G_ii/M_ii` at fixed EI), docs/model.md §3.
#[test]
fn modes_are_orthogonal_and_integrals_consistent() {
    let (s, hinged) = uh60a();
    let stiff = uniform(0.3, 7.0, 11.0, 2e5);
    let cases = [
        (s.clone(), hinged, 0.0),
        (s.clone(), BladeRoot::Hinged { offset: 0.381, spring: 5e4 }, 0.0),
        (s.clone(), BladeRoot::Clamped, 46.39),
        (stiff.clone(), hinged_at(&stiff, 1e4), 120.0),
    ];
    let om = 26.83;
    for (s, root, bf) in cases {
        let blade = BladeModel::new(&s, root, DEFAULT_ELEMENTS).unwrap();
        let scale = blade.ei_scale_for(om, bf).unwrap();
        let m = blade.modes(om, scale, 4).unwrap();
        // the symmetric eigensolver's round-off: |δ(ω²)| ≲ 10 ε ω_max² (backward stable)
        let w_max = *blade.frequencies(om, scale, blade.max_modes()).unwrap().last().unwrap();
        let tol = 10.0 * f64::EPSILON * w_max * w_max;
        for i in 0..4 {
            let w = m.modes[i].omega;
            assert_eq!(m.mass[(i, i)], m.modes[i].m_star);
            let k_over_m = m.stiffness[(i, i)] / m.mass[(i, i)];
            assert!((k_over_m - w * w).abs() < tol, "{root:?} mode {}: {k_over_m} vs {}", i + 1, w * w);
            for j in 0..4 {
                if i != j {
                    // the FE eigenvectors are orthogonal to that round-off; the mass floor on the
                    // UH-60A's massless bay (1e-12 of max m) is below it
                    let mij = (m.mass[(i, i)] * m.mass[(j, j)]).sqrt();
                    let mo = m.mass[(i, j)].abs() / mij;
                    let ko = m.stiffness[(i, j)].abs() / mij;
                    eprintln!("{root:?} ({i},{j}): M {mo:.1e}, K {ko:.1e} rad²/s² (round-off {tol:.1e})");
                    assert!(mo < 1e-10 && ko < tol, "{root:?} ({i},{j}): M {mo:.1e}, K {ko:.1e}");
                }
                assert!(rel(m.mass[(i, j)], m.mass[(j, i)]) < 1e-9 || m.mass[(i, j)].abs() < 1e-9);
                assert!(rel(m.centrifugal[(i, j)], m.centrifugal[(j, i)]) < 1e-12);
            }
            // Hellmann-Feynman, by central differences in Ω² over ±1 %: the truncation error is
            // the third derivative's, ≈ (h K/Δω²)² ≈ 1e-8 relative; a smaller step meets the
            // eigenvalue round-off (1e-16 of the largest eigenvalue, ≈ 1e-4 rad²/s² absolute)
            let h = 1e-2 * om * om;
            let f = |o2: f64| blade.frequencies(o2.sqrt(), scale, 4).unwrap()[i].powi(2);
            let slope = (f(om * om + h) - f(om * om - h)) / (2.0 * h);
            let g = m.centrifugal[(i, i)] / m.mass[(i, i)];
            assert!(rel(slope, g) < 1e-6, "{root:?} mode {}: dω²/dΩ² {slope} vs G/M {g}", i + 1);
        }
        // S0, S1 of each mode against a trapezoid sum of m φ (·r) bay by bay, relative to
        // ∫ m |φ| (·r): the rule's error on intervals of at most 0.5 mm, h² φ''/(12 φ) ≈ 1e-7
        for md in &m.modes {
            let (mut s0, mut s1, mut a0, mut a1) = (0.0, 0.0, 0.0, 0.0);
            for k in 0..s.mass_per_length.len() {
                let (a, b) = (s.r_m[k], s.r_m[k + 1]);
                let n = ((b - a) / 5e-4).ceil() as usize;
                for j in 0..=n {
                    let x = a + (b - a) * j as f64 / n as f64;
                    let wt = if j == 0 || j == n { 0.5 } else { 1.0 } * (b - a) / n as f64 * s.mass_per_length[k];
                    let p = md.phi(x);
                    (s0, s1, a0, a1) = (s0 + wt * p, s1 + wt * p * x, a0 + wt * p.abs(), a1 + wt * p.abs() * x);
                }
            }
            assert!(
                (md.s0 - s0).abs() < 1e-6 * a0 && (md.s1 - s1).abs() < 1e-6 * a1,
                "{root:?}: {} {s0} {} {s1}",
                md.s0,
                md.s1
            );
        }
    }
}

// ---------------------------------------------------------------------------------------------
// blade_frequency and the API's promises
// ---------------------------------------------------------------------------------------------

/// With one clamped mode the new API is the paper's elastic mode bit for bit (the FMU's outputs
/// do not change), and so is the first of four modes.
#[test]
fn one_clamped_mode_is_the_papers_mode_bit_for_bit() {
    let (s, _) = uh60a();
    for (om, bf) in [(26.83, 46.39), (26.83, 149.15), (27.0, 61.78)] {
        let old = elastic_mode(&s, om, bf, DEFAULT_ELEMENTS).unwrap();
        for n in [1, 4] {
            let new = flap_modes(&s, BladeRoot::Clamped, om, bf, n, DEFAULT_ELEMENTS).unwrap();
            let m = &new.modes[0];
            for (a, b) in [(m.omega, old.omega), (m.m_star, old.m_star), (m.s0, old.s0), (m.s1, old.s1)] {
                assert_eq!(a.to_bits(), b.to_bits(), "{n} modes at {bf}");
            }
            assert_eq!(new.ei_scale.to_bits(), old.ei_scale.to_bits());
            for k in 0..=300 {
                let r = 0.3 + 8.0 * k as f64 / 300.0;
                assert_eq!(m.phi(r).to_bits(), old.phi(r).to_bits());
                assert_eq!(m.dphi(r).to_bits(), old.dphi(r).to_bits());
            }
        }
    }
}

/// `blade_frequency` is the first mode of the clamped blade and the first elastic mode (mode 2) of
/// the hinged one; 0 is the blade's own stiffness; the EI scale is reported; values out of reach
/// are refused naming the attainable range.
#[test]
fn blade_frequency_semantics() {
    let (s, hinged) = uh60a();
    let om = 26.83;
    // clamped: the paper's meaning
    let c = flap_modes(&s, BladeRoot::Clamped, om, 46.39, 3, DEFAULT_ELEMENTS).unwrap();
    assert!(rel(c.modes[0].omega, 46.39) < 1e-6);
    assert!(c.ei_scale > 30.0 && c.ei_scale < 37.0, "the paper's blade is EI × 33.5: {}", c.ei_scale);
    // hinged: the first elastic mode; the rigid flap stays near 1.035/rev whatever EI
    for target in [80.0, 100.0, 200.0] {
        let h = flap_modes(&s, hinged, om, target, 3, DEFAULT_ELEMENTS).unwrap();
        assert!(rel(h.modes[1].omega, target) < 1e-6, "{target}: {}", h.modes[1].omega);
        assert!((h.modes[0].omega / om - 1.035).abs() < 0.01, "rigid flap {}", h.modes[0].omega / om);
    }
    // 0: unscaled
    for root in [hinged, BladeRoot::Clamped] {
        let own = flap_modes(&s, root, om, 0.0, 4, DEFAULT_ELEMENTS).unwrap();
        assert_eq!(own.ei_scale, 1.0);
        let direct = BladeModel::new(&s, root, DEFAULT_ELEMENTS).unwrap().frequencies(om, 1.0, 4).unwrap();
        assert_eq!(own.frequencies(), direct);
    }
    // the hinged UH-60A's own first elastic mode is about 2.8/rev (docs/model.md §3)
    let own = flap_modes(&s, hinged, 27.0, 0.0, 2, DEFAULT_ELEMENTS).unwrap();
    assert!((own.modes[1].omega / 27.0 - 2.8).abs() < 0.1);
    // out of reach: the paper's 46.39 rad/s is below the hinged blade's mode 2 at EI -> 0
    let blade = BladeModel::new(&s, hinged, DEFAULT_ELEMENTS).unwrap();
    let range = blade.attainable(om).unwrap();
    assert_eq!(range.max, None);
    match flap_modes(&s, hinged, om, 46.39, 2, DEFAULT_ELEMENTS) {
        Err(e @ BladeError::Unattainable { mode: 2, requested, min, max: None }) => {
            assert_eq!(requested, 46.39);
            assert_eq!(min, range.min);
            assert!(e.to_string().contains(&format!("{min:.4} rad/s")), "{e}");
        }
        other => panic!("expected Unattainable, got {other:?}"),
    }
    // the range is what it says: its minimum (plus a little) is reached
    let h = flap_modes(&s, hinged, om, range.min * 1.0001, 2, DEFAULT_ELEMENTS).unwrap();
    assert!(rel(h.modes[1].omega, range.min * 1.0001) < 1e-6);
    // clamped: the range starts at the floor of frequency_floor
    let cmin = BladeModel::new(&s, BladeRoot::Clamped, DEFAULT_ELEMENTS).unwrap().attainable(om).unwrap().min;
    assert_eq!(cmin, frequency_floor(&s, om, DEFAULT_ELEMENTS) * (1.0 + 1e-3));
    assert!(matches!(
        flap_modes(&s, BladeRoot::Clamped, om, 20.0, 1, DEFAULT_ELEMENTS),
        Err(BladeError::Unattainable { mode: 1, .. })
    ));
    // nonsense is named
    let bad = |r: Result<_, BladeError>| match r {
        Err(BladeError::InvalidParameter { name, .. }) => name,
        other => panic!("expected InvalidParameter, got {other:?}"),
    };
    assert_eq!(bad(flap_modes(&s, hinged, om, -1.0, 1, DEFAULT_ELEMENTS)), "blade_frequency");
    assert_eq!(bad(flap_modes(&s, hinged, om, f64::NAN, 1, DEFAULT_ELEMENTS)), "blade_frequency");
    assert_eq!(bad(flap_modes(&s, hinged, om, 0.0, 0, DEFAULT_ELEMENTS)), "n_modes");
    assert_eq!(bad(flap_modes(&s, hinged, om, 0.0, 10_000, DEFAULT_ELEMENTS)), "n_modes");
    assert_eq!(bad(flap_modes(&s, hinged, -1.0, 0.0, 1, DEFAULT_ELEMENTS)), "rotor_speed");
    let off = |offset: f64, spring: f64| flap_modes(&s, BladeRoot::Hinged { offset, spring }, om, 0.0, 1, 40);
    assert_eq!(bad(off(0.2, 0.0)), "hinge_offset");
    assert_eq!(bad(off(9.0, 0.0)), "hinge_offset");
    assert_eq!(bad(off(0.381, -1.0)), "hinge_spring");
}

// ---------------------------------------------------------------------------------------------
// External data
// ---------------------------------------------------------------------------------------------

/// The hinged UH-60A blade against the Bowen-Davies fan plot (data/reference/
/// uh60a_fanplot_bowen_davies.csv, Ω0 = 27 rad/s) at the operating speed: the rigid flap (flap1)
/// and the first elastic mode (flap2) within 3 % (the curves are digitised, about 1 %, and the
/// structural data are the 22-bay Davis 1981 set, not Bowen-Davies' blade model). The third mode
/// is reported, not asserted: it is 12 % above the data's flap3 (docs/results.md, "Blade modes").
#[test]
fn uh60a_hinged_against_bowen_davies() {
    let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("data/reference/uh60a_fanplot_bowen_davies.csv");
    let text = std::fs::read_to_string(path).unwrap();
    let mut lines = text.lines().skip(1);
    let header: Vec<&str> = lines.next().unwrap().split(',').collect();
    let col = |name: &str| header.iter().position(|h| *h == name).unwrap();
    let row: Vec<f64> = lines
        .map(|l| l.split(',').map(|x| x.parse::<f64>().unwrap()).collect::<Vec<_>>())
        .find(|r| r[0] == 1.0)
        .unwrap();
    let (s, hinged) = uh60a();
    let m = flap_modes(&s, hinged, 27.0, 0.0, 3, DEFAULT_ELEMENTS).unwrap();
    let hz: Vec<f64> = m.frequencies().iter().map(|w| w / (2.0 * PI)).collect();
    for (i, name) in ["flap1_Hz", "flap2_Hz", "flap3_Hz"].iter().enumerate() {
        let d = row[col(name)];
        eprintln!(
            "mode {}: {:.3} Hz vs Bowen-Davies {name} {d:.3} Hz ({:+.1} %)",
            i + 1,
            hz[i],
            100.0 * (hz[i] / d - 1.0)
        );
        if i < 2 {
            assert!(rel(hz[i], d) < 0.03, "mode {}", i + 1);
        }
    }
}

//! Dynamic inflow: three-state Pitt-Peters (Peters & HaQuang 1988) for the main rotor, its
//! uniform first row for the tail rotor (docs/model.md §5, §6).
//!
//! States `λ = (λ0, λ1s, λ1c)`: induced velocity `v_i(r, ψ) = ΩR [λ0 + (r/R)(λ1s sin ψ + λ1c cos ψ)]`,
//! positive down through the disc, ψ from the downstream (tail) direction. The equations are
//! `M λ̇ / Ω + V L⁻¹ λ = C`, with `M = diag(8/3π, 16/45π, 16/45π)`, `V = diag(V_T, V_m, V_m)`,
//! `V_T = √(μ² + λ_t²)`, `V_m = (μ² + λ_t (λ_t + λ0)) / V_T`, `λ_t = λ0 + μ_z`, and the wake-skew
//! matrix `L` written in the frame of the wake's downstream direction with `X = tan(χ/2)`:
//! `L = [[1/2, 0, −15πX/64], [0, 2(1+X²), 0], [15πX/64, 0, 2(1−X²)]]`. (Pitt-Peters write it with
//! negative moment diagonals and forcing `(C_T, −C_L, −C_M)`; in this module's all-positive
//! convention one coupling term changes sign. The symmetric form with positive diagonals has
//! `det L < 0` in edgewise flight, and its inflow would diverge: the test
//! `edgewise_inflow_is_stable` checks the eigenvalues.) The forcing is
//! `C = (C_T, C_s, C_c)`: thrust coefficient and the sine and cosine first moments of the blade
//! lift, `Σ F_z r sin ψ / (ρ π R² (ΩR)² R)`; a heavier-loaded side gets more inflow.
//! In hover this gives momentum theory, `λ0 = √(C_T/2)`.

use std::f64::consts::PI;

/// Aerodynamic forcing and flight condition of one rotor, nondimensional.
#[derive(Debug, Clone, Copy, Default)]
pub struct InflowForcing {
    pub ct: f64,
    pub cs: f64,
    pub cc: f64,
    /// In-plane advance ratio |V_inplane| / ΩR.
    pub mu: f64,
    /// Axial velocity ratio, positive when the hub moves along its thrust axis (air down through the disc).
    pub mu_z: f64,
    /// Azimuth of the wake's downstream direction in the rotor frame, rad.
    pub psi_wake: f64,
}

/// Rates `dλ/dt` (1/s) of the three Pitt-Peters states; `uniform` keeps only λ0 (tail rotor).
pub fn pitt_peters_rates(lam: [f64; 3], f: &InflowForcing, omega: f64, uniform: bool) -> [f64; 3] {
    let lt = lam[0] + f.mu_z;
    let vt = (f.mu * f.mu + lt * lt).sqrt().max(1e-6);
    let vm = ((f.mu * f.mu + lt * (lt + lam[0])) / vt).max(1e-6);
    let m0 = 8.0 / (3.0 * PI);
    if uniform {
        return [omega * (f.ct - 2.0 * vt * lam[0]) / m0, 0.0, 0.0];
    }
    let m1 = 16.0 / (45.0 * PI);
    let x = f.mu / (vt + lt.abs()); // tan(χ/2), bounded by 1
    let (sw, cw) = f.psi_wake.sin_cos();
    // harmonics in the wake frame (c' along the downstream direction)
    let lc = lam[2] * cw + lam[1] * sw;
    let ls = -lam[2] * sw + lam[1] * cw;
    let cc = f.cc * cw + f.cs * sw;
    let cs = -f.cc * sw + f.cs * cw;
    // L⁻¹ of [[a,0,−b],[0,d,0],[b,0,e]]
    let (a, b, d, e) = (0.5, 15.0 * PI * x / 64.0, 2.0 * (1.0 + x * x), 2.0 * (1.0 - x * x));
    let det = a * e + b * b;
    let (i00, i02, i20, i22) = (e / det, b / det, -b / det, a / det);
    let r0 = f.ct - vt * (i00 * lam[0] + i02 * lc);
    let rs = cs - vm * ls / d;
    let rc = cc - vm * (i20 * lam[0] + i22 * lc);
    let d0 = omega * r0 / m0;
    let dls = omega * rs / m1;
    let dlc = omega * rc / m1;
    // back to the rotor frame
    [d0, dls * cw + dlc * sw, dlc * cw - dls * sw]
}

#[cfg(test)]
mod tests {
    use super::*;
    #[test]
    fn hover_steady_state_is_momentum_theory() {
        // λ0 = √(CT/2) makes the rate vanish (Glauert/momentum theory in hover).
        let ct = 0.0065;
        let f = InflowForcing { ct, ..Default::default() };
        let l0 = (ct / 2.0).sqrt();
        let r = pitt_peters_rates([l0, 0.0, 0.0], &f, 27.0, false);
        assert!(r[0].abs() < 1e-12, "{r:?}");
        // and it is a stable equilibrium: more inflow gives a negative rate
        assert!(pitt_peters_rates([l0 * 1.1, 0.0, 0.0], &f, 27.0, false)[0] < 0.0);
    }
    /// The steady state of the three states under constant forcing, by explicit Euler over 20 s
    /// (step 1 ms, stable: the fastest rate here is < 100 /s; the slowest, hover λ0 at
    /// Ω·2λ0/M0 ≈ 3.6 /s, leaves e^-70 of the start's error).
    fn steady(f: &InflowForcing) -> [f64; 3] {
        let mut lam = [0.01, 0.0, 0.0];
        for _ in 0..20000 {
            let r = pitt_peters_rates(lam, f, 27.0, false);
            for i in 0..3 {
                lam[i] += 1e-3 * r[i];
            }
        }
        lam
    }

    #[test]
    fn axial_climb_is_momentum_theory() {
        // climb at μz: λ0 (λ0 + μz) · 2 = CT, so λ0 = −μz/2 + √((μz/2)² + CT/2) (Glauert)
        let ct = 0.0065;
        for mu_z in [0.0, 0.01, 0.05] {
            let lam = steady(&InflowForcing { ct, mu_z, ..Default::default() });
            let exact = -mu_z / 2.0 + ((mu_z / 2.0).powi(2) + ct / 2.0).sqrt();
            assert!((lam[0] - exact).abs() < 1e-12, "μz {mu_z}: {lam:?} against {exact}");
            // an axisymmetric load leaves no harmonics
            assert!(lam[1].abs() < 1e-15 && lam[2].abs() < 1e-15);
        }
    }

    #[test]
    fn forward_flight_is_glauert_with_pitt_peters_fore_aft_gradient() {
        // Pitt & Peters (1981): under a thrust-only load the steady inflow is Glauert's uniform
        // λ0 = CT/(2 V_T) exactly (the skew coupling of L cancels in λ0), with the fore-aft gradient
        // λ1c = (15π/32) tan(χ/2) λ0 (more inflow downstream), χ the wake skew angle from the shaft,
        // tan χ = μ/λ; no lateral gradient. Exact: only the 1e-12 convergence of `steady`.
        for (ct, mu) in [(0.006, 0.05), (0.006, 0.1), (0.006, 0.3), (0.004, 0.4)] {
            let lam = steady(&InflowForcing { ct, mu, psi_wake: 0.0, ..Default::default() });
            let vt = (mu * mu + lam[0] * lam[0]).sqrt();
            assert!((lam[0] - ct / (2.0 * vt)).abs() < 1e-12, "μ {mu}: {lam:?}");
            let chi = mu.atan2(lam[0]);
            let kappa = 15.0 * PI / 32.0 * (chi / 2.0).tan();
            assert!((lam[2] - kappa * lam[0]).abs() < 1e-12, "μ {mu}: λ1c {} against {}", lam[2], kappa * lam[0]);
            assert!(lam[1].abs() < 1e-15, "μ {mu}: {lam:?}");
        }
    }

    #[test]
    fn moment_loads_tilt_the_inflow_towards_the_loaded_side() {
        // in hover (no skew) the moment equations decouple, the moment diagonal of L is 2 and
        // V_m = 2 λ0: λ1s = 2 C_s / V_m, λ1c = 2 C_c / V_m; a heavier-loaded side gets more inflow
        let (ct, cs, cc) = (0.0065, 2e-4, -1e-4);
        let lam = steady(&InflowForcing { ct, cs, cc, ..Default::default() });
        let vm = 2.0 * lam[0];
        assert!((lam[0] - (ct / 2.0).sqrt()).abs() < 1e-12);
        assert!((lam[1] - 2.0 * cs / vm).abs() < 1e-12 && (lam[2] - 2.0 * cc / vm).abs() < 1e-12, "{lam:?}");
    }

    #[test]
    fn edgewise_inflow_is_stable() {
        // the linearised inflow dynamics must decay at every skew angle (all eigenvalues of the
        // 3×3 Jacobian with negative real parts; checked via trace/minors of the c-block and the s-row)
        for mu in [0.0, 0.05, 0.1, 0.2, 0.3, 0.4] {
            let f = InflowForcing { ct: 0.006, mu, ..Default::default() };
            let base = [0.02, 0.0, 0.0];
            let r0 = pitt_peters_rates(base, &f, 27.0, false);
            let mut j = [[0.0; 3]; 3];
            for k in 0..3 {
                let mut l = base;
                l[k] += 1e-7;
                let r = pitt_peters_rates(l, &f, 27.0, false);
                for i in 0..3 {
                    j[i][k] = (r[i] - r0[i]) / 1e-7;
                }
            }
            // block (λ0, λ1c) and λ1s decouple
            let (a, b, c, d) = (j[0][0], j[0][2], j[2][0], j[2][2]);
            assert!(a + d < 0.0 && a * d - b * c > 0.0 && j[1][1] < 0.0, "mu {mu}: {j:?}");
        }
    }
    #[test]
    fn wake_frame_rotation_is_consistent() {
        // rotating the flight direction by 90° rotates the steady harmonics by 90°
        let run = |psi_wake: f64| {
            let f = InflowForcing { ct: 0.006, mu: 0.2, psi_wake, ..Default::default() };
            let mut lam = [0.01, 0.0, 0.0];
            for _ in 0..20000 {
                let r = pitt_peters_rates(lam, &f, 27.0, false);
                for i in 0..3 {
                    lam[i] += 1e-3 * r[i];
                }
            }
            lam
        };
        let a = run(0.0);
        let b = run(PI / 2.0);
        assert!((a[0] - b[0]).abs() < 1e-9 && (a[2] - b[1]).abs() < 1e-9 && b[2].abs() < 1e-9, "{a:?} {b:?}");
    }

    #[test]
    fn steady_inflow_is_the_skewed_l_matrix_times_the_loads() {
        // Pitt & Peters: at steady state V L⁻¹ λ = C, so λ = L (C_T/V_T, C_s/V_m, C_c/V_m) with, in
        // the wake frame (ψ_wake = 0), X = tan(χ/2), V_T = √(μ² + λt²) and the mass-flow parameter
        // V_m = (μ² + λt (λt + λ0)) / V_T (the module doc's L and sign convention):
        // λ0 = C_T/(2V_T) − (15πX/64) C_c/V_m, λ1s = 2(1+X²) C_s/V_m, λ1c = (15πX/64) C_T/V_T + 2(1−X²) C_c/V_m
        for (mu, mu_z) in [(0.08, 0.0), (0.25, 0.0), (0.15, 0.02), (0.35, -0.004)] {
            let f = InflowForcing { ct: 0.0065, cs: 4e-4, cc: -3e-4, mu, mu_z, psi_wake: 0.0 };
            let lam = steady(&f);
            let lt = lam[0] + mu_z;
            let vt = (mu * mu + lt * lt).sqrt();
            let vm = (mu * mu + lt * (lt + lam[0])) / vt;
            let x = (mu.atan2(lt) / 2.0).tan();
            let b = 15.0 * PI * x / 64.0;
            let want = [
                f.ct / (2.0 * vt) - b * f.cc / vm,
                2.0 * (1.0 + x * x) * f.cs / vm,
                b * f.ct / vt + 2.0 * (1.0 - x * x) * f.cc / vm,
            ];
            for k in 0..3 {
                assert!((lam[k] - want[k]).abs() < 1e-12, "μ {mu}, μz {mu_z}: λ {lam:?} against {want:?}");
            }
        }
    }

    #[test]
    fn inflow_starts_with_the_apparent_mass_of_pitt_peters() {
        // from λ = 0 a load step accelerates the inflow by Ω M⁻¹ C, with Pitt-Peters' apparent
        // masses (potential flow of an impulsively loaded disc) M = diag(8/(3π), 16/(45π), 16/(45π))
        let omega = 27.0;
        let f = InflowForcing { ct: 0.0065, cs: 4e-4, cc: -3e-4, mu: 0.1, ..Default::default() };
        let r = pitt_peters_rates([0.0; 3], &f, omega, false);
        let (m0, m1) = (8.0 / (3.0 * PI), 16.0 / (45.0 * PI));
        let want = [omega * f.ct / m0, omega * f.cs / m1, omega * f.cc / m1];
        for k in 0..3 {
            assert!((r[k] - want[k]).abs() < 1e-12 * want[k].abs(), "{r:?} against {want:?}");
        }
        // the uniform (tail-rotor) model keeps λ0's equation and no harmonics
        let u = pitt_peters_rates([0.02, 0.01, -0.01], &f, omega, true);
        let vt = (f.mu * f.mu + 0.02f64.powi(2)).sqrt();
        assert!((u[0] - omega * (f.ct - 2.0 * vt * 0.02) / m0).abs() < 1e-12 && u[1] == 0.0 && u[2] == 0.0);
    }

    #[test]
    fn rotating_the_flight_direction_and_the_loads_rotates_the_inflow() {
        // the physics does not know where ψ = 0 is: turning the wake's downstream direction by δ
        // and the load distribution with it turns the steady inflow distribution by δ
        // (a first harmonic a cos ψ + b sin ψ turned by δ: (a, b) → (a cos δ − b sin δ, b cos δ + a sin δ))
        let turn = |c: f64, s: f64, d: f64| (c * d.cos() - s * d.sin(), s * d.cos() + c * d.sin());
        let (cs, cc) = (4e-4, -3e-4);
        let base = steady(&InflowForcing { ct: 0.0065, cs, cc, mu: 0.2, mu_z: 0.01, psi_wake: 0.0 });
        for d in [0.7, 2.0, -1.2] {
            let (cc2, cs2) = turn(cc, cs, d);
            let lam = steady(&InflowForcing { ct: 0.0065, cs: cs2, cc: cc2, mu: 0.2, mu_z: 0.01, psi_wake: d });
            let (lc, ls) = turn(base[2], base[1], d);
            assert!((lam[0] - base[0]).abs() < 1e-12, "δ {d}: {lam:?}");
            assert!(
                (lam[2] - lc).abs() < 1e-12 && (lam[1] - ls).abs() < 1e-12,
                "δ {d}: {lam:?} against {base:?} turned"
            );
        }
    }
}

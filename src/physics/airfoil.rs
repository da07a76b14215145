//! Section aerodynamics: the SC1095 tables of GenHel and a linear lift-curve model (docs/model.md §4).

use crate::physics::aircraft::{Aircraft, AirfoilData};
use crate::physics::tables::{Uniform1, UniformGrid2};
use std::f64::consts::PI;
/// Four sections at once (the rotor's SIMD lanes).
type V = wide::f64x4;

/// Lift and drag coefficients of a blade section against angle of attack (rad) and Mach number.
#[derive(Debug, Clone)]
pub enum Airfoil {
    /// One grid in Mach and angle of attack over the full circle (−180° … 180°): the
    /// Mach-dependent tables where they are given (|α| ≤ 32° for the SC1095), the Mach-independent
    /// full-circle table (reverse flow) beyond, on the same angle nodes (docs/model.md §4).
    Tables { grid: UniformGrid2, cd_increment: f64 },
    /// `Cl = a α` saturated at ±cl_max, `Cd = d0 + d1 α + d2 α²`; beyond stall a flat plate
    /// (`Cl = sin 2α`, `Cd = 2 sin² α`) so that reverse flow stays bounded.
    Linear { a: f64, cl_max: f64, d0: f64, d1: f64, d2: f64 },
}

impl Airfoil {
    /// The tabulated airfoil of the aircraft file (`airfoil` block; SC1095 from GenHel for the
    /// UH-60A). The bounded tables and the full-circle table are merged into one grid over
    /// the full circle with the bounded tables' angle step: at its nodes it holds the bounded
    /// tables' values where |α| ≤ their limit and the full-circle table's values beyond (for
    /// the UH-60A file both tables have 2° nodes on the same lattice, so every value is a table
    /// value). One branch-free bilinear lookup then serves every angle; between the last bounded
    /// node (32°) and the next full-circle node (34°) the coefficients are interpolated between
    /// the two tables instead of jumping from one to the other.
    pub fn from_tables(t: &AirfoilData) -> Result<Airfoil, String> {
        let aoa = &t.aoa_deg;
        if aoa.len() < 2 {
            return Err("airfoil table needs two angles or more".into());
        }
        let step = aoa[1] - aoa[0];
        let n = (360.0 / step).round() as usize;
        if !(step > 0.0) || n < 2 || ((n as f64) * step - 360.0).abs() > 1e-9 * 360.0 {
            return Err(format!("airfoil angle step {step}° does not divide the full circle"));
        }
        let bounded = aoa[aoa.len() - 1].min(-aoa[0]);
        let cl_full = Uniform1::new(&t.full_range_aoa_deg, &t.full_range_cl)?;
        let cd_full = Uniform1::new(&t.full_range_aoa_deg, &t.full_range_cd)?;
        let deg: Vec<f64> = (0..=n).map(|j| -180.0 + j as f64 * step).collect();
        let merged = |table: &[Vec<f64>], full: &Uniform1| -> Vec<Vec<f64>> {
            table
                .iter()
                .map(|row| {
                    deg.iter()
                        .map(|&d| {
                            if d.abs() <= bounded + 1e-9 {
                                let k = ((d - aoa[0]) / step).round() as usize;
                                row[k.min(row.len() - 1)]
                            } else {
                                full.eval(d)
                            }
                        })
                        .collect()
                })
                .collect()
        };
        Ok(Airfoil::Tables {
            grid: UniformGrid2::new(&t.mach, &deg, &merged(&t.cl, &cl_full), &merged(&t.cd, &cd_full))?,
            cd_increment: t.cd_increment,
        })
    }

    /// The tail rotor's linear model from the aircraft data.
    pub fn tail_linear(a: &Aircraft) -> Airfoil {
        let t = &a.tail_rotor;
        Airfoil::Linear { a: t.lift_slope_per_rad, cl_max: t.cl_max, d0: t.drag_d0, d1: t.drag_d1, d2: t.drag_d2 }
    }

    /// (Cl, Cd) at angle of attack `alpha` (rad, any value; wrapped to [−π, π]) and Mach `mach`.
    #[inline]
    pub fn coefficients(&self, alpha: f64, mach: f64) -> (f64, f64) {
        match self {
            Airfoil::Tables { grid, cd_increment } => {
                Self::tables_coefficients(grid, *cd_increment, wrap_pi(alpha), mach)
            }
            Airfoil::Linear { a, cl_max, d0, d1, d2 } => Self::linear_coefficients(*a, *cl_max, *d0, *d1, *d2, alpha),
        }
    }

    /// [`Airfoil::coefficients`] of the tabulated airfoil, for `alpha` already in [−π, π].
    #[inline(always)]
    pub fn tables_coefficients(grid: &UniformGrid2, cd_increment: f64, alpha: f64, mach: f64) -> (f64, f64) {
        let (cl, cd) = grid.eval(mach, alpha * (180.0 / PI));
        (cl, cd + cd_increment)
    }

    /// [`Airfoil::coefficients`] of the tabulated airfoil for four sections at once, branch-free
    /// (the rotor's element loop). `alpha` must lie within (−3π, 3π) (the blade pitch plus or
    /// minus an inflow angle always does): one wrap by selects brings it into [−π, π], exactly
    /// as [`wrap_pi`] does there.
    #[inline(always)]
    pub fn tables_lanes(grid: &UniformGrid2, cd_increment: f64, alpha: V, mach: V) -> (V, V) {
        let a = alpha.simd_gt(PI).select(alpha - 2.0 * PI, alpha);
        let a = a.simd_lt(-PI).select(a + 2.0 * PI, a);
        let (cl, cd) = grid.eval_lanes(mach, a * (180.0 / PI));
        (cl, cd + cd_increment)
    }

    /// [`Airfoil::coefficients`] of the linear airfoil (for loops that hoist the `match`).
    #[inline(always)]
    pub fn linear_coefficients(a: f64, cl_max: f64, d0: f64, d1: f64, d2: f64, alpha: f64) -> (f64, f64) {
        let alpha = wrap_pi(alpha);
        let stall = cl_max / a;
        if alpha.abs() <= stall {
            (a * alpha, d0 + d1 * alpha + d2 * alpha * alpha)
        } else {
            // beyond stall: a flat plate sin 2α, scaled to be continuous at stall and
            // bounded by cl_max; drag at least the flat plate's 2 sin²α
            let cl = (cl_max * (2.0 * alpha).sin() / (2.0 * stall).sin()).clamp(-cl_max, cl_max);
            (cl, (d0 + d1 * stall + d2 * stall * stall).max(2.0 * alpha.sin().powi(2)))
        }
    }

    /// [`Airfoil::linear_coefficients`] for four sections at once: the attached-flow polynomial
    /// in lanes when every |α| is below stall (the usual case), the exact scalar model lane by
    /// lane otherwise. Same values as the scalar function.
    #[inline(always)]
    pub fn linear_lanes(a: f64, cl_max: f64, d0: f64, d1: f64, d2: f64, alpha: V) -> (V, V) {
        let stall = cl_max / a;
        if alpha.abs().simd_le(stall).all() {
            (alpha * a, d0 + d1 * alpha + d2 * alpha * alpha)
        } else {
            let (mut cl, mut cd) = ([0.0; 4], [0.0; 4]);
            for (k, &x) in alpha.to_array().iter().enumerate() {
                (cl[k], cd[k]) = Self::linear_coefficients(a, cl_max, d0, d1, d2, x);
            }
            (V::from_array(cl), V::from_array(cd))
        }
    }
}

/// Wrap an angle into [−π, π].
#[inline]
pub fn wrap_pi(a: f64) -> f64 {
    if (-PI..=PI).contains(&a) {
        a
    } else {
        a - 2.0 * PI * ((a + PI) / (2.0 * PI)).floor()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    fn sc1095() -> Airfoil {
        Airfoil::from_tables(&Aircraft::uh60a().airfoil).unwrap()
    }
    #[test]
    fn sc1095_lift_slope_is_near_thin_airfoil_theory() {
        // thin-airfoil theory's 2π/rad with Prandtl-Glauert's 1/√(1−M²) is the inviscid value;
        // real sections reach 85-100 % of it below the critical Mach number (the boundary layer
        // decambers them: Abbott & von Doenhoff's measured slopes are 0.9-0.97 of 2π)
        let af = sc1095();
        let d = 4f64.to_radians();
        for m in [0.1, 0.3, 0.5, 0.6] {
            let slope = (af.coefficients(d, m).0 - af.coefficients(-0.0, m).0) / d;
            let thin = 2.0 * PI / (1.0 - m * m).sqrt();
            assert!(
                (0.85..=1.0).contains(&(slope / thin)),
                "M {m}: slope {slope} /rad, {} of thin-airfoil theory",
                slope / thin
            );
        }
    }
    #[test]
    fn merged_grid_holds_both_tables_at_their_nodes() {
        let data = Aircraft::uh60a().airfoil;
        let af = sc1095();
        let inc = data.cd_increment;
        for (i, &m) in data.mach.iter().enumerate() {
            for (j, &d) in data.aoa_deg.iter().enumerate() {
                let (cl, cd) = af.coefficients(d.to_radians(), m);
                assert!((cl - data.cl[i][j]).abs() < 1e-12 && (cd - data.cd[i][j] - inc).abs() < 1e-12, "M {m} α {d}");
            }
            for (j, &d) in data.full_range_aoa_deg.iter().enumerate() {
                if d.abs() <= 32.0 {
                    continue;
                }
                let (cl, cd) = af.coefficients(d.to_radians(), m);
                assert!(
                    (cl - data.full_range_cl[j]).abs() < 1e-12 && (cd - data.full_range_cd[j] - inc).abs() < 1e-12,
                    "M {m} α {d}"
                );
            }
        }
    }
    #[test]
    fn reverse_flow_is_bounded() {
        let af = sc1095();
        for k in -36..=36 {
            let (cl, cd) = af.coefficients(k as f64 * 5f64.to_radians(), 0.2);
            assert!(cl.abs() < 2.0 && (0.0..2.5).contains(&cd), "alpha {} cl {cl} cd {cd}", k * 5);
        }
    }
    #[test]
    fn linear_airfoil_stalls_without_a_lift_jump_or_a_drag_drop_and_is_a_flat_plate_at_90_degrees() {
        // a section whose attached-flow drag polynomial at stall (0.026) exceeds the flat
        // plate's 2 sin²α there (0.020): separation cannot lower the drag, so the post-stall
        // drag starts from the polynomial's value; lift is continuous (a·α_s = cl_max); at 90°
        // the plate's normal force 2 sin α is all drag, CD = 2 (Hoerner's 2-D plate 1.98-2.0)
        let (a, cl_max, d0, d1, d2) = (6.0, 0.6, 0.02, 0.01, 0.5);
        let stall = cl_max / a;
        let eps = 1e-9; // the coefficients' slopes are O(1-10) per rad: jumps > 1e-7 are not continuity
        let (cl_below, cd_below) = Airfoil::linear_coefficients(a, cl_max, d0, d1, d2, stall - eps);
        let (cl_above, cd_above) = Airfoil::linear_coefficients(a, cl_max, d0, d1, d2, stall + eps);
        assert!((cl_above - cl_below).abs() < 1e-7, "lift {cl_below} -> {cl_above}");
        assert!(cd_above >= cd_below - 1e-7, "drag {cd_below} -> {cd_above}");
        let (cl90, cd90) = Airfoil::linear_coefficients(a, cl_max, d0, d1, d2, PI / 2.0);
        assert!(cl90.abs() < 1e-12 && (cd90 - 2.0).abs() < 1e-12, "90°: cl {cl90} cd {cd90}");
    }
    #[test]
    fn wrap() {
        assert!((wrap_pi(3.0 * PI) - PI).abs() < 1e-12 || (wrap_pi(3.0 * PI) + PI).abs() < 1e-12);
        assert!((wrap_pi(-0.5 - 2.0 * PI) + 0.5).abs() < 1e-12);
    }
}

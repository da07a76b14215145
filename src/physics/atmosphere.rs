//! ISA atmosphere and the MIL-F-8785C low-altitude wind shear (docs/model.md §8).

use nalgebra::Vector3;

/// Density, speed of sound at a geometric altitude, troposphere of the ISA (ICAO Doc 7488):
/// `T = 288.15 − 0.0065 h`, `p = 101325 (T/288.15)^5.25588`, `ρ = p/(R T)`, `a = √(γ R T)`.
#[derive(Debug, Clone, Copy)]
pub struct Air {
    pub density: f64,
    pub speed_of_sound: f64,
}

pub const G0: f64 = 9.80665;
const R_AIR: f64 = 287.053;

/// ISA at altitude `h` (m), clamped to the troposphere [−500, 11000] m.
pub fn isa(h: f64) -> Air {
    let h = h.clamp(-500.0, 11_000.0);
    let t = 288.15 - 0.0065 * h;
    let p = 101_325.0 * (t / 288.15).powf(G0 / (0.0065 * R_AIR));
    Air { density: p / (R_AIR * t), speed_of_sound: (1.4 * R_AIR * t).sqrt() }
}

/// MIL-F-8785C wind shear: `u_w(h) = W20 ln(h/z0) / ln(6.096/z0)`, h the height above ground (m).
/// The standard covers 1 m < h < 300 m; above, the formula is evaluated as the paper did (docs/model.md §8).
/// Below z0 the wind is zero.
pub fn wind_shear_speed(w20: f64, z0: f64, h: f64) -> f64 {
    if h <= z0 {
        return 0.0;
    }
    w20 * (h / z0).ln() / (6.096 / z0).ln()
}

/// The built-in MIL-F-8785C shear (docs/model.md §8).
#[derive(Debug, Clone, Copy)]
pub struct WindShear {
    pub w20: f64,
    pub z0: f64,
    pub start_time: f64,
    pub from_heading: f64,
}

impl WindShear {
    /// Wind NED (m/s) at height h, blowing from `from_heading`, when `on`.
    pub fn wind_ned(&self, on: bool, h: f64) -> Vector3<f64> {
        if self.w20 == 0.0 || !on {
            return Vector3::zeros();
        }
        let s = wind_shear_speed(self.w20, self.z0, h);
        -Vector3::new(self.from_heading.cos(), self.from_heading.sin(), 0.0) * s
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    #[test]
    fn isa_sea_level_and_tropopause_values() {
        // ICAO standard atmosphere (Doc 7488) at geopotential altitudes (the model takes h as
        // geopotential: h²/R_E = 19 m at 11 km), density kg/m³ and speed of sound m/s as the table
        // prints them (half a unit of the last digit, plus 2e-5 relative for R = 287.053 against
        // the standard's 287.05287):
        for (h, rho, a, drho, da) in [
            (0.0, 1.225, 340.29, 5e-4, 5e-3),
            (1000.0, 1.1116, 336.43, 5e-5, 5e-3),
            (2000.0, 1.0065, 332.53, 5e-5, 5e-3),
            (5000.0, 0.73612, 320.53, 5e-6, 5e-3),
            (11000.0, 0.36392, 295.07, 5e-6, 5e-3),
        ] {
            let air = isa(h);
            assert!((air.density - rho).abs() < drho + 2e-5 * rho, "h = {h}: ρ {}", air.density);
            assert!((air.speed_of_sound - a).abs() < da + 2e-5 * a, "h = {h}: a {}", air.speed_of_sound);
        }
        // outside the troposphere the model holds the bounds' values (documented clamp)
        assert_eq!(isa(15_000.0).density, isa(11_000.0).density);
        assert_eq!(isa(-900.0).density, isa(-500.0).density);
        assert!(isa(-500.0).density > isa(0.0).density);
    }

    /// The rows (h in m, u_w/W20 for z0 = 0.15 ft, for z0 = 2 ft) of
    /// data/reference/mil_f_8785c_wind_shear_examples.csv.
    fn mil_f_8785c_examples() -> Vec<[f64; 3]> {
        let path =
            std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("data/reference/mil_f_8785c_wind_shear_examples.csv");
        let text = std::fs::read_to_string(&path).expect("read the MIL-F-8785C examples");
        let rows: Vec<[f64; 3]> = text
            .lines()
            .filter(|l| l.starts_with(|c: char| c.is_ascii_digit()))
            .map(|l| {
                let v: Vec<f64> = l.split(',').map(|x| x.parse().expect("a number")).collect();
                [v[0], v[2], v[3]]
            })
            .collect();
        assert_eq!(rows.len(), 10, "the file has ten example heights");
        rows
    }

    #[test]
    fn shear_matches_mil_f_8785c_examples() {
        // The standard's roughness lengths in feet, converted exactly (the file's "0.046 m" and
        // "0.61 m" are these rounded): z0 = 0.15 ft (terminal phases) and 2 ft (other phases).
        let (z0_c, z0_other) = (0.15 * 0.3048, 2.0 * 0.3048);
        for [h, r_c, r_other] in mil_f_8785c_examples() {
            // the file prints the ratios to 4 decimals (trailing zeros dropped): half a unit of the last one
            let tol = 0.5e-4 + 1e-12;
            let (a, b) = (wind_shear_speed(1.0, z0_c, h), wind_shear_speed(1.0, z0_other, h));
            assert!((a - r_c).abs() < tol, "h = {h} m, z0 = 0.15 ft: {a} against {r_c}");
            assert!((b - r_other).abs() < tol, "h = {h} m, z0 = 2 ft: {b} against {r_other}");
            // the profile is proportional to W20 (the file is for W20 = 1 m/s)
            assert!((wind_shear_speed(-7.5, z0_other, h) + 7.5 * r_other).abs() < 7.5 * tol);
        }
        // W20 is the wind at 20 ft (6.096 m) by definition, for any roughness
        for z0 in [0.001, z0_c, z0_other, 3.0] {
            assert!((wind_shear_speed(2.5, z0, 6.096) - 2.5).abs() < 1e-12);
        }
        // at and below the roughness length the log profile would reverse: no wind there
        assert_eq!(wind_shear_speed(2.5, z0_other, z0_other), 0.0);
        assert_eq!(wind_shear_speed(2.5, z0_other, 0.5 * z0_other), 0.0);
        assert!(wind_shear_speed(2.5, z0_other, 1.001 * z0_other) > 0.0);
    }

    #[test]
    fn shear_blows_from_its_heading_once_on() {
        // "blowing from ψ": the air moves towards ψ + π, horizontally (NED)
        let s = WindShear { w20: 3.0, z0: 0.6096, start_time: 0.5, from_heading: 0.7 };
        let w = s.wind_ned(true, 100.0);
        let speed = wind_shear_speed(3.0, 0.6096, 100.0);
        assert!((w.x + speed * 0.7f64.cos()).abs() < 1e-12 && (w.y + speed * 0.7f64.sin()).abs() < 1e-12);
        assert_eq!(w.z, 0.0);
        assert_eq!(s.wind_ned(false, 100.0), Vector3::zeros());
        assert_eq!(WindShear { w20: 0.0, ..s }.wind_ned(true, 100.0), Vector3::zeros());
    }
}

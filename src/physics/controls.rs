//! Control rigging: stick positions (percent of full travel) to blade angles (docs/model.md §9).
//!
//! Linear mixing fitted to the GenHel samples (`uh60_genhel_control_mixing_samples.csv`), with
//! the crossfeeds of collective into the cyclics and the tail rotor and of pedal into the
//! longitudinal cyclic. Conventions: collective 0 % = full down; lateral 100 % = full right;
//! longitudinal 100 % = full forward; pedal 100 % = full right.

use crate::physics::aircraft::{Linear1, RiggingData};

/// Stick positions, percent of full travel.
#[derive(Debug, Clone, Copy, PartialEq, Default, serde::Serialize, serde::Deserialize)]
pub struct Sticks {
    pub collective: f64,
    pub lateral: f64,
    pub longitudinal: f64,
    pub pedal: f64,
}

impl Sticks {
    pub fn centred() -> Sticks {
        Sticks { collective: 50.0, lateral: 50.0, longitudinal: 50.0, pedal: 50.0 }
    }
    pub fn as_array(&self) -> [f64; 4] {
        [self.collective, self.lateral, self.longitudinal, self.pedal]
    }
    pub fn from_array(a: [f64; 4]) -> Sticks {
        Sticks { collective: a[0], lateral: a[1], longitudinal: a[2], pedal: a[3] }
    }
}

/// Blade angles, rad: main-rotor collective, lateral and longitudinal cyclic, tail-rotor collective.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct BladeAngles {
    pub theta0: f64,
    pub a1c: f64,
    pub b1c: f64,
    pub theta0_tail: f64,
}

fn mix(l: &Linear1, s: &Sticks) -> f64 {
    (l.at_50
        + l.per_pct_collective * (s.collective - 50.0)
        + l.per_pct_lateral * (s.lateral - 50.0)
        + l.per_pct_longitudinal * (s.longitudinal - 50.0)
        + l.per_pct_pedal * (s.pedal - 50.0))
        .to_radians()
}

/// Blade angles from stick positions (linear GenHel mixing, docs/model.md §9).
pub fn blade_angles(rig: &RiggingData, s: &Sticks) -> BladeAngles {
    BladeAngles {
        theta0: mix(&rig.theta0_main_deg, s),
        a1c: mix(&rig.a1c_deg, s),
        b1c: mix(&rig.b1c_deg, s),
        theta0_tail: mix(&rig.theta0_tail_deg, s),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::physics::aircraft::Aircraft;
    #[test]
    fn rigging_reproduces_the_genhel_ranges() {
        // uh60a_model_parameters.csv: collective 10.11-25.75 deg; TR 29.9-0.07 deg over the pedal;
        // collective gain 1.564 deg/in over 10 in.
        let a = Aircraft::uh60a();
        let at =
            |c, l, lo, p| blade_angles(&a.rigging, &Sticks { collective: c, lateral: l, longitudinal: lo, pedal: p });
        assert!((at(0.0, 50.0, 50.0, 50.0).theta0.to_degrees() - 10.11).abs() < 0.01);
        assert!((at(100.0, 50.0, 50.0, 50.0).theta0.to_degrees() - 25.75).abs() < 0.01);
        assert!((at(50.0, 50.0, 50.0, 0.0).theta0_tail.to_degrees() - 29.9).abs() < 0.01);
        assert!((at(50.0, 50.0, 50.0, 100.0).theta0_tail.to_degrees() - 0.07).abs() < 0.01);
        // forward stick lowers B1c (pitch on the advancing side), right stick lowers A1c
        assert!(at(50.0, 50.0, 100.0, 50.0).b1c < at(50.0, 50.0, 0.0, 50.0).b1c);
        assert!(at(50.0, 100.0, 50.0, 50.0).a1c < at(50.0, 0.0, 50.0, 50.0).a1c);
    }

    #[test]
    fn collective_and_lateral_rigging_are_the_genhel_mixing_samples() {
        // data/reference/uh60_genhel_control_mixing_samples.csv (J-GenHel's mixing, each stick
        // moved alone from 50 %): the main-rotor collective θ0 (out3) and the lateral cyclic
        // A1c (out1) at every sample, to the file's 4 decimals (half a unit, plus 1e-4 deg for
        // the linear fit through the 0/50/100 % samples rounded to 4 decimals)
        let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
            .join("data/reference/uh60_genhel_control_mixing_samples.csv");
        let text = std::fs::read_to_string(path).expect("read the mixing samples");
        let a = Aircraft::uh60a();
        let mut n = 0;
        for line in text.lines().filter(|l| l.starts_with(|c: char| c.is_ascii_lowercase()) && !l.starts_with("axis")) {
            let f: Vec<&str> = line.split(',').collect();
            let pct: f64 = f[1].parse().unwrap();
            let (out1, out3): (f64, f64) = (f[2].parse().unwrap(), f[4].parse().unwrap());
            let mut s = Sticks::centred();
            match f[0] {
                "lat" => s.lateral = pct,
                "lon" => s.longitudinal = pct,
                "col" => s.collective = pct,
                "ped" => s.pedal = pct,
                other => panic!("axis {other}"),
            }
            let b = blade_angles(&a.rigging, &s);
            assert!((b.theta0.to_degrees() - out3).abs() < 1.5e-4, "{line}: θ0 {}", b.theta0.to_degrees());
            assert!((b.a1c.to_degrees() - out1).abs() < 1.5e-4, "{line}: A1c {}", b.a1c.to_degrees());
            n += 1;
        }
        assert_eq!(n, 12, "four axes × three samples");
    }
}

//! `heli blade-modes`: the main-rotor blade's rotating flap modes (docs/model.md §3), clamped or
//! hinged, at one rotor speed or over a range of them (a fan plot), as CSV.

use crate::options::{self, HasModel, Model, Opt, Parsed};
use helielastic::physics::blade::{BladeModel, BladeRoot, DEFAULT_ELEMENTS, MAX_MODES};
use helielastic::physics::helicopter::blade_structure;
use helielastic::vocabulary::Parameters;

pub const SUMMARY: &str = "the blade's rotating flap modes (clamped or hinged), or their fan plot, CSV to stdout";

/// The root condition asked for (the hinge's offset and spring come from the aircraft file).
#[derive(Clone, Copy, Debug, PartialEq)]
enum Root {
    Clamped,
    Hinged,
}

struct Settings {
    model: Model,
    root: Root,
    modes: usize,
    /// `--blade-frequency`, if given.
    blade_frequency: Option<f64>,
    /// The rotor-speed ratios of `--fan-plot`.
    fan_plot: Option<Vec<f64>>,
    integrals: bool,
}

impl Default for Settings {
    fn default() -> Settings {
        Settings {
            model: Model::default(),
            root: Root::Clamped,
            modes: MAX_MODES,
            blade_frequency: None,
            fan_plot: None,
            integrals: false,
        }
    }
}

impl HasModel for Settings {
    fn model(&mut self) -> &mut Model {
        &mut self.model
    }
}

fn opts() -> Vec<Opt<Settings>> {
    vec![
        options::aircraft(),
        Opt::value(
            "--root",
            "ROOT",
            "clamped (default: the paper's cantilever at the first point with EI > 0) or hinged (at the \
             aircraft file's main_rotor.hinge_offset_m, with its hinge spring main_rotor.rigid_blade.\
             spring_n_m_per_rad)",
            |s: &mut Settings, v| {
                s.root = match v {
                    "clamped" => Root::Clamped,
                    "hinged" => Root::Hinged,
                    o => return Err(format!("`{o}`: use clamped or hinged")),
                };
                Ok(())
            },
        ),
        Opt::value(
            "--modes",
            "N",
            format!("number of flap modes, from 1 (default {MAX_MODES})"),
            |s: &mut Settings, v| {
                let n = options::whole(v)?;
                if n < 1 {
                    return Err(format!("`{v}`: at least one mode"));
                }
                s.modes = n as usize;
                Ok(())
            },
        ),
        options::rotor_speed(),
        Opt::value(
            "--blade-frequency",
            "W",
            format!(
                "rad/s, the frequency EI is scaled to (one factor, at the rotor speed of --rotor-speed): of the \
                 first flap mode of the clamped blade, of the first elastic flap mode (mode 2) of the hinged \
                 blade; 0 = the blade's own stiffness. Default: {} for the clamped blade (the model's default), \
                 0 for the hinged one",
                Parameters::default().blade_frequency
            ),
            |s: &mut Settings, v| {
                s.blade_frequency = Some(options::number(v)?);
                Ok(())
            },
        ),
        Opt::value(
            "--fan-plot",
            "A:B:STEP",
            "the modes at the rotor speeds (A to B in steps of STEP) × the rotor speed of --rotor-speed, with \
             EI scaled once at that speed",
            |s: &mut Settings, v| {
                s.fan_plot = Some(ratios(v)?);
                Ok(())
            },
        ),
        Opt::switch(
            "--integrals",
            "add each mode's generalized mass ∫mφ² (kg m²) and mass moments ∫mφ (kg m), ∫mφr (kg m²)",
            |s: &mut Settings| s.integrals = true,
        ),
    ]
}

const OUTPUT_HELP: &str = "\
OUTPUT: a header and one CSV row per mode: mode (1 = lowest), frequency_rad_s (rotating natural
frequency, rad/s) and per_rev (frequency / rotor speed); with --fan-plot a first column
rotor_speed_ratio and one row per ratio and mode (per_rev is empty at ratio 0); with
--integrals the columns generalized_mass_kg_m2, s0_kg_m, s1_kg_m2. Every mode is normalised to
phi(R) = R - e (the modal coordinate is an equivalent tip flap angle). On stderr: the root, the
element count and the EI scale.
";

pub fn help() -> String {
    options::help(
        &format!("heli blade-modes: {SUMMARY} (docs/model.md §3)"),
        "heli blade-modes [OPTIONS]",
        &opts(),
        OUTPUT_HELP,
    )
}

/// The ratios of `--fan-plot A:B:STEP` (A to B inclusive; a single value A is one ratio).
fn ratios(spec: &str) -> Result<Vec<f64>, String> {
    let parts: Vec<f64> = spec.split(':').map(options::number).collect::<Result<_, _>>()?;
    let list = match parts.as_slice() {
        [a] => vec![*a],
        [a, b, step] if *step > 0.0 && b >= a => {
            let n = ((b - a) / step + 1e-9).floor() as usize;
            (0..=n).map(|i| a + i as f64 * step).collect()
        }
        _ => return Err("use A:B:STEP (B >= A, STEP > 0) or one ratio".into()),
    };
    match list.iter().find(|x| !(x.is_finite() && **x >= 0.0)) {
        Some(x) => Err(format!("the ratio {x} is not a rotor speed ratio (>= 0)")),
        None => Ok(list),
    }
}

/// `heli blade-modes [OPTIONS]`.
pub fn run(args: &[String]) -> Result<(), String> {
    let mut s = Settings::default();
    match options::parse("blade-modes", args, &opts(), &mut s)? {
        Parsed::Help => {
            print!("{}", help());
            return Ok(());
        }
        Parsed::Run(positional) => {
            if let Some(p) = positional.first() {
                return Err(format!("blade-modes: unexpected argument `{p}`; see heli help blade-modes"));
            }
        }
    }
    print!("{}", table(&s)?);
    Ok(())
}

/// The CSV of the settings (its summary line on stderr).
fn table(s: &Settings) -> Result<String, String> {
    let a = &s.model.aircraft;
    let omega = s.model.params.rotor_speed;
    if !(omega.is_finite() && omega > 0.0) {
        return Err(format!("blade-modes: --rotor-speed {omega}: the rotor speed must be positive"));
    }
    let (root, default_frequency) = match s.root {
        Root::Clamped => (BladeRoot::Clamped, Parameters::default().blade_frequency),
        Root::Hinged => (
            BladeRoot::Hinged {
                offset: a.main_rotor.hinge_offset_m,
                spring: a.main_rotor.rigid_blade.spring_n_m_per_rad,
            },
            0.0,
        ),
    };
    let blade_frequency = s.blade_frequency.unwrap_or(default_frequency);
    let err = |e: helielastic::physics::blade::BladeError| format!("blade-modes: {e}");
    let blade = BladeModel::new(&blade_structure(a), root, DEFAULT_ELEMENTS).map_err(err)?;
    if s.modes > blade.max_modes() {
        return Err(format!("blade-modes: --modes {}: the blade's FE model has {} modes", s.modes, blade.max_modes()));
    }
    let scale = blade.ei_scale_for(omega, blade_frequency).map_err(err)?;
    eprintln!(
        "heli blade-modes: {} blade, {root}, {} elements, EI scale {scale:.6} ({}) at {omega} rad/s",
        a.name,
        blade.elements(),
        if blade_frequency == 0.0 {
            "the blade's own stiffness".to_string()
        } else {
            format!("blade_frequency {blade_frequency} rad/s")
        }
    );
    let fan = s.fan_plot.is_some();
    let mut out = String::new();
    if fan {
        out += "rotor_speed_ratio,";
    }
    out += "mode,frequency_rad_s,per_rev";
    if s.integrals {
        out += ",generalized_mass_kg_m2,s0_kg_m,s1_kg_m2";
    }
    out += "\n";
    for &x in s.fan_plot.as_deref().unwrap_or(&[1.0]) {
        let speed = x * omega;
        let modes = blade.modes(speed, scale, s.modes).map_err(err)?;
        for (i, m) in modes.modes.iter().enumerate() {
            if fan {
                out += &format!("{x:.4},");
            }
            let per_rev = if speed > 0.0 { format!("{:.6}", m.omega / speed) } else { String::new() };
            out += &format!("{},{:.6},{per_rev}", i + 1, m.omega);
            if s.integrals {
                out += &format!(",{:.6},{:.6},{:.6}", m.m_star, m.s0, m.s1);
            }
            out += "\n";
        }
    }
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn settings(a: &[&str]) -> Result<Settings, String> {
        let mut s = Settings::default();
        let args: Vec<String> = a.iter().map(|x| x.to_string()).collect();
        options::parse("blade-modes", &args, &opts(), &mut s)?;
        Ok(s)
    }

    fn rows(csv: &str) -> Vec<Vec<String>> {
        csv.lines().map(|l| l.split(',').map(str::to_string).collect()).collect()
    }

    #[test]
    fn fan_plot_ratios() {
        assert_eq!(ratios("0:1.2:0.05").unwrap().len(), 25);
        assert!((ratios("0:1.2:0.05").unwrap()[24] - 1.2).abs() < 1e-12);
        assert_eq!(ratios("0.5").unwrap(), [0.5]);
        assert!(ratios("1:0:0.1").is_err());
        assert!(ratios("0:1:0").is_err());
        assert!(ratios("0:1").is_err());
        assert!(ratios("-1").is_err());
        assert!(ratios("0:x:1").is_err());
    }

    #[test]
    fn one_row_per_mode_with_the_interface_columns() {
        let csv = table(&settings(&["--root", "hinged", "--rotor-speed", "27"]).unwrap()).unwrap();
        let r = rows(&csv);
        assert_eq!(r[0], ["mode", "frequency_rad_s", "per_rev"]);
        assert_eq!(r.len(), 1 + MAX_MODES);
        // the hinged UH-60A's first mode is the rigid flap, about 1.035/rev (docs/model.md §3)
        let p: f64 = r[1][2].parse().unwrap();
        assert!((p - 1.035).abs() < 0.01, "{p}");
        // per_rev is frequency / rotor speed, and the modes ascend
        for w in r[1..].windows(2) {
            assert!(w[1][1].parse::<f64>().unwrap() > w[0][1].parse::<f64>().unwrap());
        }
        let f: f64 = r[2][1].parse().unwrap();
        assert!((f / 27.0 - r[2][2].parse::<f64>().unwrap()).abs() < 1e-6);
    }

    #[test]
    fn fan_plot_rows_and_the_empty_per_rev_at_rest() {
        let s = settings(&["--root", "hinged", "--modes", "2", "--fan-plot", "0:1:0.5", "--integrals"]).unwrap();
        let r = rows(&table(&s).unwrap());
        assert_eq!(
            r[0],
            [
                "rotor_speed_ratio",
                "mode",
                "frequency_rad_s",
                "per_rev",
                "generalized_mass_kg_m2",
                "s0_kg_m",
                "s1_kg_m2"
            ]
        );
        assert_eq!(r.len(), 1 + 3 * 2);
        assert_eq!(r[1][0], "0.0000");
        assert_eq!(r[1][3], "", "per_rev undefined at rest");
        assert_eq!(r[6][0], "1.0000");
    }

    #[test]
    fn the_blade_frequency_sets_the_tuned_mode_and_is_refused_out_of_range() {
        // clamped: the first mode; hinged: the second
        let r = rows(&table(&settings(&["--blade-frequency", "46.39", "--modes", "1"]).unwrap()).unwrap());
        assert!((r[1][1].parse::<f64>().unwrap() - 46.39).abs() < 1e-5);
        let r = rows(&table(&settings(&["--root", "hinged", "--blade-frequency", "90"]).unwrap()).unwrap());
        assert!((r[2][1].parse::<f64>().unwrap() - 90.0).abs() < 1e-5);
        let e = table(&settings(&["--root", "hinged", "--blade-frequency", "46.39"]).unwrap()).err().unwrap();
        assert!(e.contains("flap mode 2") && e.contains("attainable range"), "{e}");
        assert!(settings(&["--root", "pinned"]).is_err());
        assert!(settings(&["--modes", "0"]).is_err());
        assert!(table(&settings(&["--modes", "1000"]).unwrap()).is_err());
    }
}

//! `heli linearize`: the state-space model at trims over airspeed, its modes and the
//! quasi-static derivatives (docs/model.md §10; the library's `helielastic::linearize`).

use crate::options::{self, HasModel, Model, Opt, Parsed};
use crate::trim::{speeds, trim_in_sweep, trim_row, TRIM_HEADER};
use helielastic::linearize::{
    derivative_names, linearize, modes, quasi_static_derivatives, step_study, INPUT_NAMES, STATE_NAMES, STEP_FACTOR,
};
use helielastic::physics::helicopter::Helicopter;
use helielastic::trim::{Trim, TrimCondition, TrimMethod, TrimOptions};
use helielastic::vocabulary::units::KNOT;
use std::path::{Path, PathBuf};

pub const SUMMARY: &str = "linear model (A, B), modes and derivatives at trims over airspeed, CSV and a root locus";

struct Settings {
    model: Model,
    speed: Option<String>,
    knots: bool,
    out: Option<PathBuf>,
    plots: bool,
}

impl HasModel for Settings {
    fn model(&mut self) -> &mut Model {
        &mut self.model
    }
}

fn opts() -> Vec<Opt<Settings>> {
    vec![
        Opt::value(
            "--speed",
            "A[:B[:STEP]]",
            "true airspeeds, m/s (kt with --knots): A; A:B; A:B:STEP (required)",
            |s: &mut Settings, v| {
                s.speed = Some(v.to_string());
                Ok(())
            },
        ),
        Opt::switch("--knots", "read --speed in knots (1 kt = 1852/3600 m/s)", |s: &mut Settings| s.knots = true),
        options::blade_frequency(options::blade_frequency_help()),
        options::rigid(),
        options::nr(),
        options::nw(),
        options::mass(),
        options::altitude(),
        options::rotor_speed(),
        options::aircraft(),
        Opt::value("--out", "DIR", "output folder (required; created if missing)", |s: &mut Settings, v| {
            s.out = Some(PathBuf::from(v));
            Ok(())
        }),
        Opt::switch("--no-plots", "write the CSVs only", |s: &mut Settings| s.plots = false),
    ]
}

const OUTPUT_HELP: &str = "\
At each airspeed, from the Levenberg-Marquardt trim (each speed starting from the last; a speed
whose equilibrium needs a control outside its 0..100 % travel is reported on stderr, naming the
control and its position, and left out of the files; exit status 1 at the end):
  DIR/A_<speed>.csv, DIR/B_<speed>.csv  A = df/dx (28 x 28) and B = df/du (28 x 4) of
      dx/dt = f(x, u) by central differences (steps 0.01 of a unit per state: 1 m/s, 1 deg/s,
      1 deg, 0.01 of inflow, 1 deg of flap, Omega x 1 deg of flap rate, 1 m; 0.01 % of stick).
      <speed> is the airspeed as --speed gives it (kt with --knots). Header: `state` and the
      state names (A) or the inputs collective,lateral,longitudinal,pedal (B, per % of stick);
      one row per state, named in the first column. States: u,v,w (m/s) p,q,r (rad/s) phi,
      theta,psi (rad) north,east,down (m) lambda0,lambda1s,lambda1c,lambda0_tail, the flap
      coordinates q0,q1c,q1s (main) and q0_tail,q1c_tail,q1s_tail (rad) and their rates.
  DIR/modes.csv  speed_m_s,mode,real,imag,frequency,damping_ratio,time_to_double_or_half: the
      eigenvalues of A without psi, north, east and down (one row per real root and per complex
      pair, imag > 0), real and imag in 1/s, frequency |lambda| (rad/s), damping ratio
      -real/|lambda|, ln 2/|real| (s: to double if real > 0, to half if < 0); the mode named by
      the states that take part most (participation factors, joined by '+').
  DIR/derivatives.csv  speed_m_s and the quasi-static 6-DOF derivatives in TM-85890's form
      (rotor and inflow states residualized; force and moment per unit mass and inertia, the
      kinematic terms of the body axes removed): Xu,Xv,Xw,Xp,Xq,Xr, Yu..Yr, Zu..Zr, Lu..Lr,
      Mu..Mr, Nu..Nr (SI: 1/s, m/(s rad), rad/(m s), 1/s), then Xcol,Xlat,Xlon,Xped .. Nped
      (m/s^2 and rad/s^2 per % of stick).
  DIR/step_study.csv  speed_m_s,step_factor,against,a_column_change,derivative_change,
      eigenvalue_change: A, the derivatives and the eigenvalues with steps of 0.1, 0.01 and 0.001
      units, each against the next smaller one (largest relative change of a column of A, of a
      derivative; largest eigenvalue shift, 1/s).
  DIR/trim.csv  the trims, in the columns of heli trim.
  DIR/modes.png  the root locus over airspeed, by the repository's scripts/plot_modes.py with
      matplotlib (the venv of scripts/setup-venv; see heli help simulate for where heli looks);
      without it (or with --no-plots) only the CSVs are written.
";

pub fn help() -> String {
    options::help(
        &format!("heli linearize: {SUMMARY} (docs/model.md §10)"),
        "heli linearize --speed A[:B[:STEP]] --out DIR [OPTIONS]",
        &opts(),
        OUTPUT_HELP,
    )
}

/// A number as a file name shows it: at most six decimals, no trailing zeros.
fn label(x: f64) -> String {
    let s = format!("{:.6}", x);
    let s = s.trim_end_matches('0').trim_end_matches('.');
    if s == "-0" {
        "0".into()
    } else {
        s.into()
    }
}

fn write_file(path: &Path, text: &str) -> Result<(), String> {
    std::fs::write(path, text).map_err(|e| format!("{}: {e}", path.display()))
}

/// A matrix as CSV: a header of `state` and the column names, one row per state.
fn matrix_csv(m: &nalgebra::DMatrix<f64>, columns: &[&str]) -> String {
    let mut s = format!("state,{}\n", columns.join(","));
    for (i, name) in STATE_NAMES.iter().enumerate() {
        s += name;
        for j in 0..m.ncols() {
            s += &format!(",{:.9e}", m[(i, j)]);
        }
        s += "\n";
    }
    s
}

/// `heli linearize --speed … --out DIR [OPTIONS]`.
pub fn run(args: &[String]) -> Result<(), String> {
    let mut s = Settings { model: Model::default(), speed: None, knots: false, out: None, plots: true };
    match options::parse("linearize", args, &opts(), &mut s)? {
        Parsed::Help => {
            print!("{}", help());
            return Ok(());
        }
        Parsed::Run(positional) => {
            if let Some(p) = positional.first() {
                return Err(format!("linearize: unexpected argument `{p}`; see heli help linearize"));
            }
        }
    }
    let spec = s.speed.clone().ok_or("linearize: --speed is required; see heli help linearize")?;
    let dir = s.out.clone().ok_or("linearize: --out DIR is required; see heli help linearize")?;
    let params = &s.model.params;
    params.validate().map_err(|e| e.to_string())?;
    let list = speeds(&spec, s.knots)?;
    let unit = if s.knots { KNOT } else { 1.0 };
    let heli = Helicopter::new(params, &s.model.aircraft).map_err(|e| e.to_string())?;
    std::fs::create_dir_all(&dir).map_err(|e| format!("{}: {e}", dir.display()))?;
    let mut modes_csv = String::from("speed_m_s,mode,real,imag,frequency,damping_ratio,time_to_double_or_half\n");
    let mut deriv_csv = format!("speed_m_s,{}\n", derivative_names().join(","));
    let mut study_csv =
        String::from("speed_m_s,step_factor,against,a_column_change,derivative_change,eigenvalue_change\n");
    let mut trim_csv = format!("{TRIM_HEADER}\n");
    let topts = TrimOptions { max_seconds: None, progress: true };
    let mut prev: Option<Trim> = None;
    let mut left_out = Vec::new();
    for v in list {
        let cond = TrimCondition::level(v, params.initial_altitude);
        let method = TrimMethod::LevenbergMarquardt;
        let t = match trim_in_sweep(&heli, &cond, method, prev.as_ref(), &topts) {
            Ok(t) => t,
            // no equilibrium within the controls' travel: said for this speed, the sweep goes on
            Err(e) if !e.outside_travel.is_empty() => {
                eprintln!("heli: trim at {v} m/s: {e} (no linear model at this speed)");
                left_out.push(v);
                continue;
            }
            Err(e) => return Err(format!("trim at {v} m/s: {e}")),
        };
        trim_csv += &format!("{}\n", trim_row(&heli, v, &t));
        let lin = linearize(&heli, &t, STEP_FACTOR);
        let name = label(v / unit);
        write_file(&dir.join(format!("A_{name}.csv")), &matrix_csv(&lin.a, &STATE_NAMES))?;
        write_file(&dir.join(format!("B_{name}.csv")), &matrix_csv(&lin.b, &INPUT_NAMES))?;
        for m in modes(&lin.a) {
            modes_csv += &format!(
                "{v:.4},{},{:.9e},{:.9e},{:.9e},{:.9e},{:.9e}\n",
                m.name,
                m.eigenvalue.re,
                m.eigenvalue.im,
                m.frequency(),
                m.damping_ratio(),
                m.time_to_double_or_half()
            );
        }
        let d = quasi_static_derivatives(&heli, &lin, &t)
            .ok_or(format!("at {v} m/s: the rotor states' block of A is singular"))?;
        deriv_csv += &format!("{v:.4}");
        for x in &d.values {
            deriv_csv += &format!(",{x:.9e}");
        }
        deriv_csv += "\n";
        for r in step_study(&heli, &t) {
            study_csv += &format!(
                "{v:.4},{},{},{:.3e},{:.3e},{:.3e}\n",
                r.factor, r.against, r.a_column_change, r.derivative_change, r.eigenvalue_change
            );
        }
        prev = Some(t);
    }
    write_file(&dir.join("modes.csv"), &modes_csv)?;
    write_file(&dir.join("derivatives.csv"), &deriv_csv)?;
    write_file(&dir.join("step_study.csv"), &study_csv)?;
    write_file(&dir.join("trim.csv"), &trim_csv)?;
    if s.plots {
        crate::simulate::python_script("scripts/plot_modes.py", &[dir.as_os_str()]);
    }
    println!("{}", dir.display());
    if left_out.is_empty() {
        Ok(())
    } else {
        Err(format!("no trim within the controls' travel at {left_out:?} m/s (left out of the files)"))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn file_labels() {
        assert_eq!(label(100.0), "100");
        assert_eq!(label(51.44), "51.44");
        assert_eq!(label(100.0 * KNOT / KNOT), "100");
        assert_eq!(label(0.0), "0");
        assert_eq!(label(12.5), "12.5");
    }
}

//! `heli simulate SCENARIO`: the paper's scenarios (docs/model.md §11), one CSV per case and the
//! plots.

use crate::options::{self, HasModel, Model, Opt, Parsed};
use helielastic::simulation::Simulation;
use helielastic::vocabulary::units::KNOT;
use helielastic::vocabulary::{Inputs, Outputs, Parameters};
use std::io::Write;
use std::path::{Path, PathBuf};

pub const SUMMARY: &str = "run one of the paper's scenarios, CSV and PNG plots into results/SCENARIO/";

struct Settings {
    model: Model,
    /// Whether `--blade-frequency` was given (the wind-shear scenario sets its own).
    blade_frequency_given: bool,
    step: f64,
    dir: Option<PathBuf>,
    plots: bool,
}

impl HasModel for Settings {
    fn model(&mut self) -> &mut Model {
        &mut self.model
    }
}

fn opts() -> Vec<Opt<Settings>> {
    let blade_frequency = Opt::value(
        "--blade-frequency",
        "W",
        format!(
            "first flap frequency of the elastic case of collective-step, rad/s (default {}; wind-shear \
             runs its own 46.39 and 149.15 and refuses this option)",
            Parameters::default().blade_frequency
        ),
        |s: &mut Settings, v| {
            s.model.params.blade_frequency = options::number(v)?;
            s.blade_frequency_given = true;
            Ok(())
        },
    );
    vec![
        Opt::value("--step", "H", "communication step (output interval), s (default 0.01)", |s: &mut Settings, v| {
            s.step = options::number(v)?;
            if !(s.step > 0.0) {
                return Err(format!("`{v}`: the step must be positive"));
            }
            Ok(())
        }),
        options::integrator(),
        blade_frequency,
        options::nr(),
        options::nw(),
        options::mass(),
        options::rotor_speed(),
        options::aircraft(),
        Opt::value("--dir", "DIR", "output folder (default results/SCENARIO)", |s: &mut Settings, v| {
            s.dir = Some(PathBuf::from(v));
            Ok(())
        }),
        Opt::switch("--no-plots", "write the CSVs only", |s: &mut Settings| s.plots = false),
    ]
}

const SCENARIOS_HELP: &str = "\
SCENARIOS (each case from its own trim; airspeed, altitude and blade model are the scenario's):
  collective-step  100 kt (51.444 m/s), 1600.2 m: collective +0.5 in (+5 % of the 10 in travel)
                   at 1 s, elastic and rigid blades, 10 s (paper Figs. 7-8)
  wind-shear       252 km/h (70 m/s), 600 m: MIL-F-8785C shear W20 = 1 m/s, z0 = 0.61 m, from
                   ahead from 0.5 s; elastic 46.39 rad/s, elastic 149.15 rad/s (the paper's
                   \"rigid\") and the articulated rigid blade, 20 s (paper Fig. 9)

OUTPUT: DIR/CASE.csv per case (elastic.csv, rigid.csv; elastic_46.39.csv, elastic_149.15.csv,
rigid.csv): time (s) and the FMU's 36 outputs in SI units (m/s, rad, rad/s, m, N, W, N m;
sticks in percent), one row per communication point; the folder's name on stdout, each case's
wall time on stderr. Then DIR/SCENARIO.png and DIR/summary.csv (amplitudes, frequencies,
settling times), drawn by the repository's scripts/plot_scenario.py with matplotlib (the venv
of scripts/setup-venv): heli looks for the script in the current folder, then in the clone it
was built from; without it (or with --no-plots) only the CSVs are written.
";

pub fn help() -> String {
    options::help(
        &format!("heli simulate: {SUMMARY} (docs/model.md §11)"),
        "heli simulate SCENARIO [OPTIONS]",
        &opts(),
        SCENARIOS_HELP,
    )
}

/// One case of a scenario: a label and its parameters.
struct Case {
    label: String,
    params: Parameters,
}

/// A scenario: its cases, its duration (s) and its input schedule.
type Scenario = (Vec<Case>, f64, fn(f64) -> Inputs);

/// The paper's scenarios (docs/model.md §11): their cases, duration, and the input schedule.
fn scenario(name: &str, s: &Settings) -> Result<Scenario, String> {
    let base = &s.model.params;
    let mut cases = Vec::new();
    match name {
        "collective-step" => {
            for (label, elastic) in [("elastic", true), ("rigid", false)] {
                let mut p = base.clone();
                p.initial_airspeed = 100.0 * KNOT;
                p.initial_altitude = 1600.2;
                p.elastic_blade = elastic;
                cases.push(Case { label: label.into(), params: p });
            }
            // 0.5 in of the 10 in collective travel = +5 % at 1 s
            fn u(t: f64) -> Inputs {
                Inputs { collective_delta: if t >= 1.0 { 5.0 } else { 0.0 }, ..Default::default() }
            }
            Ok((cases, 10.0, u))
        }
        "wind-shear" => {
            if s.blade_frequency_given {
                return Err(
                    "simulate wind-shear: --blade-frequency does not apply (the scenario runs 46.39 and 149.15 rad/s)"
                        .into(),
                );
            }
            for (label, elastic, w) in
                [("elastic_46.39", true, 46.39), ("elastic_149.15", true, 149.15), ("rigid", false, 46.39)]
            {
                let mut p = base.clone();
                p.initial_airspeed = 252.0 / 3.6;
                p.initial_altitude = 600.0;
                p.elastic_blade = elastic;
                p.blade_frequency = w;
                p.wind_shear_w20 = 1.0;
                p.wind_shear_z0 = 0.61;
                p.wind_shear_start_time = 0.5;
                cases.push(Case { label: label.into(), params: p });
            }
            fn u(_: f64) -> Inputs {
                Inputs::default()
            }
            Ok((cases, 20.0, u))
        }
        other => Err(format!("unknown scenario `{other}`: use collective-step or wind-shear")),
    }
}

pub const OUTPUT_HEADER: &str = "time,u,v,w,p,q,r,phi,theta,psi,north,east,altitude,vertical_speed,airspeed,beta0,beta1c,beta1s,lambda0,lambda1c,lambda1s,thrust,main_rotor_power,rotor_X,rotor_Y,rotor_Z,rotor_L,rotor_M,rotor_N,theta0_main,A1c,B1c,theta0_tail,collective_pct,lateral_pct,longitudinal_pct,pedal_pct";

pub fn output_row(t: f64, o: &Outputs) -> String {
    let v = [
        o.u,
        o.v,
        o.w,
        o.p,
        o.q,
        o.r,
        o.phi,
        o.theta,
        o.psi,
        o.north,
        o.east,
        o.altitude,
        o.vertical_speed,
        o.airspeed,
        o.beta0,
        o.beta1c,
        o.beta1s,
        o.lambda0,
        o.lambda1c,
        o.lambda1s,
        o.thrust,
        o.main_rotor_power,
        o.rotor_x,
        o.rotor_y,
        o.rotor_z,
        o.rotor_l,
        o.rotor_m,
        o.rotor_n,
        o.theta0_main,
        o.a1c,
        o.b1c,
        o.theta0_tail,
        o.collective_pct,
        o.lateral_pct,
        o.longitudinal_pct,
        o.pedal_pct,
    ];
    let mut s = format!("{t:.4}");
    for x in v {
        s.push_str(&format!(",{x:.9e}"));
    }
    s
}

/// `heli simulate SCENARIO [OPTIONS]`: one CSV per case in DIR (default results/SCENARIO), then
/// the plots (scripts/plot_scenario.py).
pub fn run(args: &[String]) -> Result<(), String> {
    let mut s = Settings { model: Model::default(), blade_frequency_given: false, step: 0.01, dir: None, plots: true };
    let name = match options::parse("simulate", args, &opts(), &mut s)? {
        Parsed::Help => {
            print!("{}", help());
            return Ok(());
        }
        Parsed::Run(positional) => match positional.as_slice() {
            [name] => name.clone(),
            [] => return Err("simulate needs a scenario: collective-step or wind-shear; see heli help simulate".into()),
            [_, extra, ..] => return Err(format!("simulate: unexpected argument `{extra}`; see heli help simulate")),
        },
    };
    s.model.params.validate().map_err(|e| e.to_string())?;
    let (cases, duration, input) = scenario(&name, &s)?;
    let step = s.step;
    let dir = s.dir.clone().unwrap_or_else(|| PathBuf::from("results").join(&name));
    std::fs::create_dir_all(&dir).map_err(|e| format!("{}: {e}", dir.display()))?;
    for case in cases {
        let wall = std::time::Instant::now();
        let mut sim =
            Simulation::new(case.params, &s.model.aircraft, 0.0).map_err(|e| format!("{}: {e}", case.label))?;
        let path = dir.join(format!("{}.csv", case.label));
        let mut f = std::io::BufWriter::new(std::fs::File::create(&path).map_err(|e| e.to_string())?);
        writeln!(f, "{OUTPUT_HEADER}").map_err(|e| e.to_string())?;
        writeln!(f, "{}", output_row(0.0, &sim.outputs())).map_err(|e| e.to_string())?;
        let n = (duration / step).round() as usize;
        for k in 0..n {
            let t = k as f64 * step;
            sim.set_inputs(input(t)).map_err(|e| e.to_string())?;
            sim.advance((k + 1) as f64 * step).map_err(|e| format!("{} at t = {t}: {e}", case.label))?;
            writeln!(f, "{}", output_row(sim.time(), &sim.outputs())).map_err(|e| e.to_string())?;
        }
        eprintln!(
            "{}: {} s simulated in {:.2} s wall -> {}",
            case.label,
            duration,
            wall.elapsed().as_secs_f64(),
            path.display()
        );
    }
    if s.plots {
        plot(&name, &dir);
    }
    println!("{}", dir.display());
    Ok(())
}

/// The plots of a scenario by the repository's `scripts/plot_scenario.py`.
fn plot(name: &str, dir: &Path) {
    python_script("scripts/plot_scenario.py", &[std::ffi::OsStr::new(name), dir.as_os_str()]);
}

/// Run one of the repository's plotting scripts with `args`: the one in the current folder, else
/// the one of the clone this binary was built from; the venv's Python if there is one. Says on
/// stderr when it could not (the CSVs are written anyway).
pub fn python_script(script: &str, args: &[&std::ffi::OsStr]) {
    let root = if Path::new(script).exists() { Path::new("") } else { Path::new(env!("CARGO_MANIFEST_DIR")) };
    let venv = root.join(".venv/bin/python");
    let py = if venv.exists() { venv } else { PathBuf::from("python3") };
    let status = std::process::Command::new(&py).arg(root.join(script)).args(args).status();
    match status {
        Ok(st) if st.success() => {}
        _ => eprintln!(
            "heli: plots not written (needs {} and matplotlib: scripts/setup-venv); the CSVs are written",
            root.join(script).display()
        ),
    }
}

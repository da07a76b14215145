//! `heli trim`: trim sweeps over airspeed (docs/model.md §10), one CSV row per speed.

use crate::options::{self, HasModel, Model, Opt, Parsed};
use helielastic::physics::helicopter::{ix, Helicopter};
use helielastic::trim::{trim_from_with, trim_with, Trim, TrimCondition, TrimFailure, TrimMethod, TrimOptions};
use helielastic::vocabulary::units::KNOT;
use std::io::Write;
use std::path::PathBuf;

pub const SUMMARY: &str = "trim for level flight at one or more airspeeds, CSV to stdout or --out";

struct Settings {
    model: Model,
    speed: String,
    knots: bool,
    method: TrimMethod,
    max_seconds: Option<f64>,
    keep_going: bool,
    out: Option<PathBuf>,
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
            "true airspeeds, m/s (kt with --knots): A; A:B (those two); A:B:STEP (A to B in steps of STEP); \
             default 0:70:5",
            |s: &mut Settings, v| {
                s.speed = v.to_string();
                Ok(())
            },
        ),
        Opt::switch("--knots", "read --speed in knots (1 kt = 1852/3600 m/s)", |s: &mut Settings| s.knots = true),
        Opt::value(
            "--method",
            "M",
            "levenberg-marquardt (default; also `lm`, `newton`) or gradient (the paper's gradient descent on \
             the six fuselage equations)",
            |s: &mut Settings, v| {
                s.method = match v {
                    "levenberg-marquardt" | "lm" | "newton" => TrimMethod::LevenbergMarquardt,
                    "gradient" => TrimMethod::GradientDescent,
                    o => return Err(format!("`{o}`: use levenberg-marquardt or gradient")),
                };
                Ok(())
            },
        ),
        Opt::value(
            "--max-seconds",
            "S",
            "give up a trim after S seconds of wall time (per speed; default: no limit). A trim that \
             runs longer than a second reports its iteration and residual on stderr every second",
            |s: &mut Settings, v| {
                let x: f64 = v.parse().map_err(|_| format!("`{v}` is not a number"))?;
                if !(x > 0.0) {
                    return Err(format!("`{v}`: must be positive"));
                }
                s.max_seconds = Some(x);
                Ok(())
            },
        ),
        options::blade_frequency(options::blade_frequency_help()),
        options::rigid(),
        options::nr(),
        options::nw(),
        options::mass(),
        options::altitude(),
        options::rotor_speed(),
        options::aircraft(),
        Opt::value("--out", "FILE", "write the CSV to FILE instead of stdout", |s: &mut Settings, v| {
            s.out = Some(PathBuf::from(v));
            Ok(())
        }),
        Opt::switch(
            "--keep-going",
            "in a sweep, report a speed that does not trim on stderr, leave its row out and go on (exit \
             status 1 at the end). A speed whose equilibrium needs a control outside its 0..100 % travel \
             is always reported so (naming the control and the position) and the sweep goes on",
            |s: &mut Settings| s.keep_going = true,
        ),
    ]
}

const OUTPUT_HELP: &str = "\
OUTPUT: a header and one CSV row per speed, each column named with its unit: speed_m_s,
speed_kt, the four stick positions (percent of travel: collective 0 = full down, lateral
100 = full right, longitudinal 100 = full forward, pedal 100 = full right), the blade angles
theta0_main, a1c, b1c, theta0_tail (deg), pitch and roll attitude (deg), the main rotor's
tip-path-plane angles beta0, beta1c, beta1s (deg) and inflow lambda0, lambda1s, lambda1c (of
the tip speed), power_kw, the main-rotor hub force rotor_x/y/z_n (N, body axes) and moment
rotor_l/m/n_nm (N m, about the hub), then iterations, model evaluations and the wall time
(seconds). Each speed of a sweep starts from the previous trim.
";

pub fn help() -> String {
    options::help(&format!("heli trim: {SUMMARY} (docs/model.md §10)"), "heli trim [OPTIONS]", &opts(), OUTPUT_HELP)
}

/// `heli trim [OPTIONS]`.
pub fn run(args: &[String]) -> Result<(), String> {
    let mut s = Settings {
        model: Model::default(),
        speed: "0:70:5".to_string(),
        knots: false,
        method: TrimMethod::LevenbergMarquardt,
        max_seconds: None,
        keep_going: false,
        out: None,
    };
    match options::parse("trim", args, &opts(), &mut s)? {
        Parsed::Help => {
            print!("{}", help());
            return Ok(());
        }
        Parsed::Run(positional) => {
            if let Some(p) = positional.first() {
                return Err(format!("trim: unexpected argument `{p}`; see heli help trim"));
            }
        }
    }
    let params = &s.model.params;
    params.validate().map_err(|e| e.to_string())?;
    let list = speeds(&s.speed, s.knots)?;
    let heli = Helicopter::new(params, &s.model.aircraft).map_err(|e| e.to_string())?;
    let mut out: Box<dyn Write> = match &s.out {
        Some(p) => Box::new(std::fs::File::create(p).map_err(|e| e.to_string())?),
        None => Box::new(std::io::stdout()),
    };
    writeln!(out, "{}", TRIM_HEADER).map_err(|e| e.to_string())?;
    let mut prev: Option<Trim> = None;
    let mut failed = Vec::new();
    let topts = TrimOptions { max_seconds: s.max_seconds, progress: true };
    for v in list {
        let cond = TrimCondition::level(v, params.initial_altitude);
        let t = trim_in_sweep(&heli, &cond, s.method, prev.as_ref(), &topts);
        match t {
            Ok(t) => {
                writeln!(out, "{}", trim_row(&heli, v, &t)).map_err(|e| e.to_string())?;
                prev = Some(t);
            }
            // no equilibrium within the controls' travel is an answer about the aircraft, not a
            // failure of the method: said for this speed, and the sweep goes on
            Err(e) if s.keep_going || !e.outside_travel.is_empty() => {
                eprintln!("heli: trim at {v} m/s: {e}");
                failed.push(v);
            }
            Err(e) => return Err(format!("trim at {v} m/s: {e}")),
        }
    }
    if failed.is_empty() {
        Ok(())
    } else {
        Err(format!("no trim at {failed:?} m/s (rows left out)"))
    }
}

/// One trim of a sweep: from the previous speed's trim if there is one, else (or if that fails)
/// from the cold start.
pub fn trim_in_sweep(
    heli: &Helicopter,
    cond: &TrimCondition,
    method: TrimMethod,
    prev: Option<&Trim>,
    topts: &TrimOptions,
) -> Result<Trim, TrimFailure> {
    match prev {
        Some(p) => trim_from_with(heli, cond, method, Some(p), topts).or_else(|_| trim_with(heli, cond, method, topts)),
        None => trim_with(heli, cond, method, topts),
    }
}

/// The airspeeds (m/s) of `--speed A`, `A:B` or `A:B:STEP`, given in knots if `knots`.
pub fn speeds(spec: &str, knots: bool) -> Result<Vec<f64>, String> {
    let parts: Vec<f64> = spec
        .split(':')
        .map(|s| s.parse::<f64>().map_err(|_| format!("--speed: `{s}` is not a number")))
        .collect::<Result<_, _>>()?;
    let k = if knots { KNOT } else { 1.0 };
    let v = match parts.as_slice() {
        [a] => vec![*a],
        [a, b] => vec![*a, *b],
        [a, b, s] if *s > 0.0 => {
            let n = ((b - a) / s + 1e-9).floor() as usize;
            (0..=n).map(|i| a + i as f64 * s).collect()
        }
        _ => return Err("--speed: use A, A:B or A:B:STEP (STEP > 0)".into()),
    };
    Ok(v.into_iter().map(|x| x * k).collect())
}

pub const TRIM_HEADER: &str = "speed_m_s,speed_kt,collective_pct,lateral_pct,longitudinal_pct,pedal_pct,theta0_main_deg,a1c_deg,b1c_deg,theta0_tail_deg,pitch_deg,roll_deg,beta0_deg,beta1c_deg,beta1s_deg,lambda0,lambda1s,lambda1c,power_kw,rotor_x_n,rotor_y_n,rotor_z_n,rotor_l_nm,rotor_m_nm,rotor_n_nm,iterations,evaluations,seconds";

pub fn trim_row(h: &Helicopter, v: f64, t: &Trim) -> String {
    let e = h.eval(0.0, &t.state, &t.sticks, &nalgebra::Vector3::zeros());
    let x = &t.state;
    let tip = h.main.dphi_tip;
    let s = t.sticks;
    format!("{:.3},{:.2},{:.4},{:.4},{:.4},{:.4},{:.4},{:.4},{:.4},{:.4},{:.4},{:.4},{:.4},{:.4},{:.4},{:.6},{:.6},{:.6},{:.2},{:.1},{:.1},{:.1},{:.1},{:.1},{:.1},{},{},{:.4}",
        v, v / KNOT, s.collective, s.lateral, s.longitudinal, s.pedal,
        e.angles.theta0.to_degrees(), e.angles.a1c.to_degrees(), e.angles.b1c.to_degrees(), e.angles.theta0_tail.to_degrees(),
        x[7].to_degrees(), x[6].to_degrees(),
        (tip * x[ix::FLAP]).to_degrees(), (tip * x[ix::FLAP + 1]).to_degrees(), (tip * x[ix::FLAP + 2]).to_degrees(),
        x[ix::LAM], x[ix::LAM + 1], x[ix::LAM + 2], e.main.torque * h.main.omega / 1000.0,
        e.main_force_body.x, e.main_force_body.y, e.main_force_body.z,
        e.main_hub_moment_body.x, e.main_hub_moment_body.y, e.main_hub_moment_body.z,
        t.iterations, t.evaluations, t.seconds)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn speed_lists() {
        assert_eq!(speeds("0:70:5", false).unwrap().len(), 15);
        assert_eq!(speeds("0:70:5", false).unwrap()[14], 70.0);
        assert_eq!(speeds("10:20", false).unwrap(), [10.0, 20.0]);
        // knots convert exactly once: 100 kt = 185.2 km/h
        assert_eq!(speeds("100", true).unwrap(), [100.0 * KNOT]);
        assert!(speeds("0:70:0", false).is_err());
        assert!(speeds("0:fast", false).is_err());
    }
}

//! `heli-bench`: HeliElastic's real-time-factor and scaling measurements (docs/performance.md).
//!
//! Times are on-CPU times of the measuring thread (CLOCK_THREAD_CPUTIME_ID), which do not
//! count the time the thread waits for a core; wall-clock times are printed next to them.
//!
//! ```text
//! heli-bench rtf  [--integrator 0|1|2] [--input-every-step] [--seconds 60] [--step 0.01] [--nr 10] [--nw 20] [--reps 3]
//!                 [--rigid] [--no-get] [--trace] [--newmark-step S]  real-time factor through the C ABI (fmi2DoStep + fmi2GetReal)
//! heli-bench grid [--seconds 2] [--reps 1]  cost per 0.01 s step (Simulation::advance) and per
//!                                           Helicopter::eval for Nr × Nw, with a + b·Nr·Nw fits
//! heli-bench trim [--reps 10]               trim::trim (Newton) at 100 kt, Nr = 10, Nw = 20
//! heli-bench outputs [--seconds 10] [--integrator 0] [--collective-delta 0]
//!                                           all outputs after the flight (a step input at 1 s)
//! heli-bench accuracy [--seconds 10] [--collective-delta 1] [--integrator 0] [--rel-tol 1e-6]
//!                 [--abs-tol 1e-8] [--newmark-step 0.005] [--ref-rel-tol 1e-10] [--ref-integrator 1]
//!                 [--rigid] [--blade-frequency W]
//!                                           library run against a fine reference (step input at 1 s,
//!                                           0.01 s communication steps): worst |Δ| / range per output
//! heli-bench kernel NAME N                  run NAME (loads | eval | dostep | dostep1 | dostep2 | trim | grid-step NR NW
//!                                           | newmark | newmark-factor: Newmark steps of the blade modes,
//!                                           the effective matrix factored once / every step)
//!                                           N times after the set-up, for instruction counting with
//!                                           valgrind --tool=callgrind (count(N) − count(0)) / N
//! ```

#[path = "../../benches/common/fmu.rs"]
mod fmu;
#[path = "../../benches/common/model.rs"]
mod model;

use fmu::{output_vrs, Fmu};
use helielastic::trim::{self, TrimCondition, TrimMethod};
use helielastic::vocabulary::units::KNOT;
use helielastic::vocabulary::IntegratorKind;
use std::hint::black_box;
use std::time::Instant;

/// On-CPU time of this thread, seconds: the first field of `/proc/thread-self/schedstat`
/// (nanoseconds spent running, Linux), read without any `unsafe` (the FMI layer is the only
/// place of the crate with `unsafe`).
fn thread_cpu() -> f64 {
    let text = std::fs::read_to_string("/proc/thread-self/schedstat").expect("/proc/thread-self/schedstat (Linux)");
    let ns: u64 = text.split_whitespace().next().and_then(|v| v.parse().ok()).expect("schedstat: run time in ns");
    ns as f64 * 1e-9
}

/// CPU and wall seconds of `f`.
fn timed<T>(f: impl FnOnce() -> T) -> (T, f64, f64) {
    let (c0, w0) = (thread_cpu(), Instant::now());
    let r = f();
    let (c1, w1) = (thread_cpu(), w0.elapsed().as_secs_f64());
    (r, c1 - c0, w1)
}

fn median(v: &mut [f64]) -> f64 {
    v.sort_by(|a, b| a.partial_cmp(b).unwrap());
    let n = v.len();
    if n % 2 == 1 {
        v[n / 2]
    } else {
        0.5 * (v[n / 2 - 1] + v[n / 2])
    }
}

struct Args(Vec<String>);
impl Args {
    fn get<T: std::str::FromStr>(&self, name: &str, default: T) -> T {
        match self.0.iter().position(|a| a == name) {
            Some(i) => self.0.get(i + 1).and_then(|v| v.parse().ok()).unwrap_or_else(|| panic!("bad value for {name}")),
            None => default,
        }
    }
    fn flag(&self, name: &str) -> bool {
        self.0.iter().any(|a| a == name)
    }
}

fn integrator_kind(i: i32) -> IntegratorKind {
    IntegratorKind::from_index(i).unwrap_or(IntegratorKind::NewmarkDormandPrince)
}

// ------------------------------------------------------------------------------------ rtf

fn rtf(a: &Args) {
    let integrator: i32 = a.get("--integrator", 0);
    let seconds: f64 = a.get("--seconds", 60.0);
    let h: f64 = a.get("--step", 0.01);
    let nr: i32 = a.get("--nr", 10);
    let nw: i32 = a.get("--nw", 20);
    let reps: usize = a.get("--reps", 3);
    let get = !a.flag("--no-get");
    let elastic = !a.flag("--rigid");
    // closed-loop pattern: a new collective input before every step (0.1 % of travel, 1 Hz)
    let vary = a.flag("--input-every-step");
    let newmark_step: Option<f64> =
        a.0.iter().position(|x| x == "--newmark-step").map(|_| a.get("--newmark-step", 0.0));
    let steps = (seconds / h).round() as usize;
    let vrs = output_vrs();
    let mut out = vec![0.0; vrs.len()];
    let (mut cpu, mut wall, mut init) = (Vec::new(), Vec::new(), Vec::new());
    for rep in 0..reps {
        let mut params = vec![
            ("Nr", fmu::Val::Int(nr)),
            ("Nw", fmu::Val::Int(nw)),
            ("elastic_blade", fmu::Val::Bool(elastic)),
            ("integrator", fmu::Val::Int(integrator)),
        ];
        if let Some(s) = newmark_step {
            params.push(("newmark_max_step", fmu::Val::Real(s)));
        }
        let (mut f, c_init, _) = timed(|| Fmu::new(&format!("rtf{rep}"), &params));
        init.push(c_init);
        let trace = a.flag("--trace");
        let seg = (10.0 / h).round() as usize;
        let (mut seg_cpu, mut seg_t) = (thread_cpu(), 0.0);
        let ((), c, w) = timed(|| {
            for k in 0..steps {
                if vary {
                    f.set_real(fmu::vr("collective_delta"), 0.1 * (std::f64::consts::TAU * k as f64 * h).sin());
                }
                f.step(h);
                if get {
                    f.get_reals(&vrs, &mut out);
                    black_box(&out);
                }
                if trace && (k + 1) % seg == 0 {
                    // per 10 s: cost per step and the flight state (u, theta, altitude, airspeed)
                    let now = thread_cpu();
                    let mut o = [0.0; 4];
                    f.get_reals(&[fmu::vr("u"), fmu::vr("theta"), fmu::vr("altitude"), fmu::vr("airspeed")], &mut o);
                    eprintln!("  t = {:6.1} s: {:7.1} us/step  u = {:7.2} m/s  theta = {:6.2} deg  altitude = {:8.1} m  airspeed = {:6.2} m/s",
                        f.t, (now - seg_cpu) / seg as f64 * 1e6, o[0], o[1].to_degrees(), o[2], o[3]);
                    let _ = seg_t;
                    seg_t = f.t;
                    seg_cpu = now;
                }
            }
        });
        cpu.push(c);
        wall.push(w);
    }
    let best_cpu = cpu.iter().cloned().fold(f64::INFINITY, f64::min);
    let best_wall = wall.iter().cloned().fold(f64::INFINITY, f64::min);
    let med_cpu = median(&mut cpu.clone());
    println!(
        "rtf integrator={integrator} Nr={nr} Nw={nw} {} h={h} s, {seconds} s simulated, {steps} fmi2DoStep{}{}, {reps} runs",
        if elastic { "elastic" } else { "rigid" },
        if get { " + fmi2GetReal(all outputs)" } else { "" },
        if vary { " + fmi2SetReal(collective_delta) before each" } else { "" }
    );
    println!(
        "  real-time factor: best {:.0}x  median {:.0}x (on-CPU)   best {:.0}x (wall)",
        seconds / best_cpu,
        seconds / med_cpu,
        seconds / best_wall
    );
    println!(
        "  per step: {:.1} us (best on-CPU), {:.1} us median;  instantiate+init (with trim): {:.1} ms median",
        best_cpu / steps as f64 * 1e6,
        med_cpu / steps as f64 * 1e6,
        median(&mut init) * 1e3
    );
}

// ------------------------------------------------------------------------------------ grid

/// Weighted least squares y ≈ a + b x with weights 1/y² (relative errors).
fn fit_relative(x: &[f64], y: &[f64]) -> (f64, f64) {
    let (mut sw, mut sx, mut sy, mut sxx, mut sxy) = (0.0, 0.0, 0.0, 0.0, 0.0);
    for (&xi, &yi) in x.iter().zip(y) {
        let w = 1.0 / (yi * yi);
        sw += w;
        sx += w * xi;
        sy += w * yi;
        sxx += w * xi * xi;
        sxy += w * xi * yi;
    }
    let b = (sw * sxy - sx * sy) / (sw * sxx - sx * sx);
    let a = (sy - b * sx) / sw;
    (a, b)
}

/// Ordinary least squares y ≈ a + b x.
fn fit_ols(x: &[f64], y: &[f64]) -> (f64, f64) {
    let n = x.len() as f64;
    let (mx, my) = (x.iter().sum::<f64>() / n, y.iter().sum::<f64>() / n);
    let sxy: f64 = x.iter().zip(y).map(|(a, b)| (a - mx) * (b - my)).sum();
    let sxx: f64 = x.iter().map(|a| (a - mx) * (a - mx)).sum();
    let b = sxy / sxx;
    (my - b * mx, b)
}

fn report_fit(what: &str, unit: &str, nn: &[(i32, i32)], y: &[f64]) {
    let x: Vec<f64> = nn.iter().map(|&(r, w)| (r * w) as f64).collect();
    for (name, (a, b)) in [("relative-weighted LSQ", fit_relative(&x, y)), ("ordinary LSQ", fit_ols(&x, y))] {
        let mut worst = (0.0f64, 0.0f64);
        for (xi, yi) in x.iter().zip(y) {
            let fit = a + b * xi;
            worst.0 = worst.0.max(((fit - yi) / yi).abs());
            worst.1 = worst.1.max(((yi - a) - b * xi).abs() / (b * xi));
        }
        println!(
            "  {what} fit ({name}): a = {a:.2} {unit}, b = {:.4} {unit} per Nr*Nw;  max |fit - meas|/meas = {:.1} %;  max |(meas - a) - b*Nr*Nw|/(b*Nr*Nw) = {:.1} %",
            b,
            worst.0 * 100.0,
            worst.1 * 100.0
        );
    }
}

fn grid(a: &Args) {
    let seconds: f64 = a.get("--seconds", 2.0);
    let reps: usize = a.get("--reps", 1);
    let integrator = integrator_kind(a.get("--integrator", 0));
    let h = 0.01;
    let steps = (seconds / h).round() as usize;
    let nrs = [5, 10, 20, 40];
    let nws = [12, 20, 40, 80];
    let mut nn = Vec::new();
    let (mut step_us, mut eval_us) = (Vec::new(), Vec::new());
    println!("grid: {integrator:?}, Simulation::advance in {h} s steps over {seconds} s after the trim; best of {reps}; on-CPU times");
    println!(
        "{:>4} {:>4} {:>7} {:>12} {:>12} {:>10} {:>12}",
        "Nr", "Nw", "Nr*Nw", "us/step", "us/eval", "evals/step", "RTF"
    );
    for &nr in &nrs {
        for &nw in &nws {
            let mut best_step = f64::INFINITY;
            let mut best_eval = f64::INFINITY;
            for _ in 0..reps {
                let mut sim = model::trimmed(nr, nw, integrator);
                let ((), c, _) = timed(|| {
                    for k in 1..=steps {
                        sim.advance(k as f64 * h).expect("advance");
                    }
                });
                best_step = best_step.min(c / steps as f64);
                let (x, s) = (*sim.state(), sim.trim_sticks());
                let heli = sim.helicopter();
                let wind = nalgebra::Vector3::zeros();
                let n_eval = (200_000 / (nr * nw) as usize).max(200);
                let ((), c, _) = timed(|| {
                    for _ in 0..n_eval {
                        black_box(heli.eval(0.0, black_box(&x), &s, &wind));
                    }
                });
                best_eval = best_eval.min(c / n_eval as f64);
            }
            nn.push((nr, nw));
            step_us.push(best_step * 1e6);
            eval_us.push(best_eval * 1e6);
            println!(
                "{nr:>4} {nw:>4} {:>7} {:>12.1} {:>12.2} {:>10.1} {:>11.0}x",
                nr * nw,
                best_step * 1e6,
                best_eval * 1e6,
                best_step / best_eval,
                h / best_step
            );
        }
    }
    report_fit("per step", "us", &nn, &step_us);
    report_fit("per eval", "us", &nn, &eval_us);
}

// ------------------------------------------------------------------------------------ trim

fn trim_bench(a: &Args) {
    let reps: usize = a.get("--reps", 10);
    let nr: i32 = a.get("--nr", 10);
    let nw: i32 = a.get("--nw", 20);
    let sim = model::trimmed(nr, nw, IntegratorKind::NewmarkDormandPrince);
    let heli = sim.helicopter();
    let cond = TrimCondition::level(100.0 * KNOT, 1600.2);
    let mut cpu = Vec::new();
    let mut last = None;
    // 20 trims per timed block: the thread CPU clock of some VMs ticks in milliseconds
    const BLOCK: usize = 20;
    for _ in 0..reps {
        let (t, c, _) = timed(|| {
            (0..BLOCK)
                .map(|_| trim::trim(heli, &cond, TrimMethod::LevenbergMarquardt).expect("trim"))
                .next_back()
                .unwrap()
        });
        cpu.push(c / BLOCK as f64);
        last = Some(t);
    }
    let t = last.unwrap();
    let best = cpu.iter().cloned().fold(f64::INFINITY, f64::min);
    println!(
        "trim Newton 100 kt Nr={nr} Nw={nw}: best {:.2} ms, median {:.2} ms (on-CPU, {reps} runs); {} iterations, {} evaluations ({:.1} us each)",
        best * 1e3,
        median(&mut cpu) * 1e3,
        t.iterations,
        t.evaluations,
        best / t.evaluations as f64 * 1e6
    );
}

// ------------------------------------------------------------------------------------ outputs

/// All outputs after `--seconds` of flight (C ABI), one `name value` a line: to compare a
/// faster variant of the model against the reference.
fn outputs(a: &Args) {
    let integrator: i32 = a.get("--integrator", 0);
    let seconds: f64 = a.get("--seconds", 10.0);
    let input: f64 = a.get("--collective-delta", 0.0);
    let mut f = Fmu::standard(a.get("--nr", 10), a.get("--nw", 20), integrator);
    let steps = (seconds / 0.01).round() as usize;
    for k in 0..steps {
        if k == 100 && input != 0.0 {
            f.set_real(fmu::vr("collective_delta"), input);
        }
        f.step(0.01);
    }
    let vrs = output_vrs();
    let mut out = vec![0.0; vrs.len()];
    f.get_reals(&vrs, &mut out);
    for (r, x) in vrs.iter().zip(&out) {
        let name = helielastic::vocabulary::variables::by_vr(*r).map_or("?", |v| v.name);
        println!("{name} {x:.12e}");
    }
}

// ------------------------------------------------------------------------------------ accuracy

/// Every output at every 0.01 s communication point (by name, from the serialized `Outputs`).
fn record(p: helielastic::vocabulary::Parameters, seconds: f64, delta: f64) -> (Vec<String>, Vec<Vec<f64>>) {
    use helielastic::simulation::Simulation;
    use helielastic::vocabulary::Inputs;
    let mut sim = Simulation::new(p, &helielastic::physics::aircraft::Aircraft::uh60a(), 0.0).expect("simulation");
    let names: Vec<String> = match serde_json::to_value(sim.outputs()).unwrap() {
        serde_json::Value::Object(m) => m.keys().cloned().collect(),
        _ => unreachable!(),
    };
    let row = |o: helielastic::vocabulary::Outputs| -> Vec<f64> {
        let v = serde_json::to_value(o).unwrap();
        names.iter().map(|n| v[n].as_f64().unwrap()).collect()
    };
    let mut rows = vec![row(sim.outputs())];
    let steps = (seconds / 0.01).round() as usize;
    for k in 1..=steps {
        if k == 101 {
            sim.set_inputs(Inputs { collective_delta: delta, ..Inputs::default() }).unwrap();
        }
        sim.advance(k as f64 * 0.01).expect("advance");
        rows.push(row(sim.outputs()));
        if k == 100 || k == steps {
            eprintln!(
                "  {:?} at {:.2} s: Runge-Kutta {:?}",
                sim.parameters().integrator,
                k as f64 * 0.01,
                sim.integrator_stats()
            );
        }
    }
    (names, rows)
}

/// The run given by the options against a fine reference: for each output the largest
/// difference over the run as a fraction of the reference's range over the run.
fn accuracy(a: &Args) {
    use helielastic::vocabulary::Parameters;
    let seconds: f64 = a.get("--seconds", 10.0);
    let delta: f64 = a.get("--collective-delta", 1.0);
    let d = Parameters {
        elastic_blade: !a.flag("--rigid"),
        blade_frequency: a.get("--blade-frequency", Parameters::default().blade_frequency),
        ..Parameters::default()
    };
    let p = Parameters {
        integrator: integrator_kind(a.get("--integrator", 0)),
        rel_tol: a.get("--rel-tol", d.rel_tol),
        abs_tol: a.get("--abs-tol", d.abs_tol),
        newmark_max_step: a.get("--newmark-step", d.newmark_max_step),
        ..d.clone()
    };
    let rrt: f64 = a.get("--ref-rel-tol", 1e-10);
    let r = Parameters {
        integrator: integrator_kind(a.get("--ref-integrator", 1)),
        rel_tol: rrt,
        abs_tol: a.get("--ref-abs-tol", rrt * 1e-2),
        newmark_max_step: a.get("--ref-newmark-step", 0.00125),
        ..d
    };
    let ((names, run), c, _) = timed(|| record(p.clone(), seconds, delta));
    let ((_, reference), cr, _) = timed(|| record(r.clone(), seconds, delta));
    println!("accuracy: {seconds} s, collective {delta:+} % at 1 s; run {:?} rel_tol {:e} abs_tol {:e} newmark {} ({:.1} us/step); reference {:?} rel_tol {:e} abs_tol {:e} ({:.1} us/step)",
        p.integrator, p.rel_tol, p.abs_tol, p.newmark_max_step, c / (run.len() - 1) as f64 * 1e6,
        r.integrator, r.rel_tol, r.abs_tol, cr / (run.len() - 1) as f64 * 1e6);
    let mut worst = (0.0f64, String::new());
    let skip =
        ["collective_pct", "lateral_pct", "longitudinal_pct", "pedal_pct", "theta0_main", "a1c", "b1c", "theta0_tail"];
    for (j, n) in names.iter().enumerate() {
        if skip.contains(&n.as_str()) {
            continue;
        }
        let (lo, hi) =
            reference.iter().fold((f64::INFINITY, f64::NEG_INFINITY), |m, row| (m.0.min(row[j]), m.1.max(row[j])));
        let range = (hi - lo).max(1e-12);
        let dmax = run.iter().zip(&reference).map(|(x, y)| (x[j] - y[j]).abs()).fold(0.0, f64::max);
        let (k_at, _) = run.iter().zip(&reference).enumerate().fold((0, 0.0), |m, (k, (x, y))| {
            if (x[j] - y[j]).abs() > m.1 {
                (k, (x[j] - y[j]).abs())
            } else {
                m
            }
        });
        let rel = dmax / range;
        println!(
            "  {n:>18}: range {range:11.4e}  max|Δ| {dmax:10.3e}  = {rel:9.3e} of range (at {:.2} s)",
            k_at as f64 * 0.01
        );
        if rel > worst.0 {
            worst = (rel, n.clone());
        }
    }
    println!("  worst: {:.3e} of the range of {}", worst.0, worst.1);
}

// ------------------------------------------------------------------------------------ kernel

/// The operation under test, separated so that a profile names it.
#[inline(never)]
fn kernel(a: &Args) {
    let name = a.0.get(1).cloned().unwrap_or_default();
    let n: usize = a.0.get(2).and_then(|v| v.parse().ok()).expect("kernel NAME N");
    match name.as_str() {
        "loads" => {
            let sim = model::trimmed(10, 20, IntegratorKind::NewmarkDormandPrince);
            let (_, _, call) = model::trimmed_call(&sim);
            for _ in 0..n {
                black_box(black_box(&call).call(sim.helicopter()));
            }
        }
        "eval" => {
            let sim = model::trimmed(10, 20, IntegratorKind::NewmarkDormandPrince);
            let (x, s, _) = model::trimmed_call(&sim);
            let w = nalgebra::Vector3::zeros();
            for _ in 0..n {
                black_box(sim.helicopter().eval(0.0, black_box(&x), &s, &w));
            }
        }
        "dostep" | "dostep1" | "dostep2" => {
            let mut f = Fmu::standard(
                10,
                20,
                match name.as_str() {
                    "dostep1" => 1,
                    "dostep2" => 2,
                    _ => 0,
                },
            );
            let vrs = output_vrs();
            let mut out = vec![0.0; vrs.len()];
            for _ in 0..n {
                f.step(0.01);
                f.get_reals(&vrs, &mut out);
            }
            black_box(&out);
        }
        "trim" => {
            let sim = model::trimmed(10, 20, IntegratorKind::NewmarkDormandPrince);
            let cond = TrimCondition::level(100.0 * KNOT, 1600.2);
            for _ in 0..n {
                black_box(trim::trim(sim.helicopter(), &cond, TrimMethod::LevenbergMarquardt).expect("trim"));
            }
        }
        "grid-step" => {
            let nr: i32 = a.0.get(3).and_then(|v| v.parse().ok()).expect("NR");
            let nw: i32 = a.0.get(4).and_then(|v| v.parse().ok()).expect("NW");
            let mut sim = model::trimmed(nr, nw, IntegratorKind::NewmarkDormandPrince);
            for k in 1..=n {
                sim.advance(k as f64 * 0.01).expect("advance");
            }
        }
        "newmark" | "newmark-factor" => {
            let sim = model::trimmed(10, 20, IntegratorKind::NewmarkDormandPrince);
            let mut nm = model::newmark_fixture(&sim);
            black_box(model::newmark_steps(&mut nm, n, name == "newmark-factor"));
        }
        other => panic!("unknown kernel `{other}`"),
    }
}

fn main() {
    let argv: Vec<String> = std::env::args().skip(1).collect();
    let a = Args(argv);
    match a.0.first().map(String::as_str) {
        Some("rtf") => rtf(&a),
        Some("grid") => grid(&a),
        Some("trim") => trim_bench(&a),
        Some("kernel") => kernel(&a),
        Some("outputs") => outputs(&a),
        Some("accuracy") => accuracy(&a),
        _ => {
            eprintln!("usage: heli-bench rtf|grid|trim|kernel ... (see the source's header)");
            std::process::exit(2);
        }
    }
}

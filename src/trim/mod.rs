//! Trim: the controls and attitudes for steady flight (docs/model.md §10).
//!
//! Unknowns: the four stick positions and the pitch and roll attitudes, for a given airspeed,
//! altitude, flight-path angle and sideslip. The periodic states (multi-blade flap of both
//! rotors, inflow) are part of the same equilibrium: their rates vanish too.
//!
//! Two methods:
//! - [`TrimMethod::LevenbergMarquardt`] (default): all 16 unknowns at once (6 trim variables
//!   and the 10 periodic states), Levenberg-Marquardt on the scaled residuals with a
//!   forward-difference Jacobian ([`levenberg_marquardt`]).
//! - [`TrimMethod::GradientDescent`]: the paper's method, gradient descent on `J = ½ Σ fᵢ²` of
//!   the six fuselage equations, the periodic states solved inside each iteration
//!   ([`gradient`]).
//!
//! Converged means all body accelerations below 1e-6 g and 1e-6 rad/s², and the periodic
//! states steady (scaled rates below 1e-9), for both methods. An equilibrium that needs a
//! control outside its travel (0..100 %) is no trim: it is refused, naming the control and the
//! position it would need.

mod gradient;
mod levenberg_marquardt;

use crate::physics::atmosphere::G0;
use crate::physics::controls::Sticks;
use crate::physics::helicopter::{ix, Helicopter, StateVec, N_STATES};
use std::time::Instant;

/// The trim method.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum TrimMethod {
    /// Levenberg-Marquardt on all 16 unknowns (the default).
    LevenbergMarquardt,
    /// The paper's gradient descent on the six body equations.
    GradientDescent,
}

/// Limits and reporting of a trim.
#[derive(Debug, Clone, Copy, Default)]
pub struct TrimOptions {
    /// Wall-clock limit, s (none: the iteration limits only).
    pub max_seconds: Option<f64>,
    /// Print the iteration and the residual to stderr about once a second once the trim has
    /// run for more than a second (for the command line; the FMU never prints).
    pub progress: bool,
}

/// The flight condition to trim for.
#[derive(Debug, Clone, Copy)]
pub struct TrimCondition {
    /// True airspeed, m/s.
    pub airspeed: f64,
    /// Altitude, m.
    pub altitude: f64,
    /// Flight-path angle (climb positive), rad.
    pub gamma: f64,
    /// Sideslip, rad.
    pub sideslip: f64,
    /// Heading, rad.
    pub heading: f64,
}

impl TrimCondition {
    pub fn level(airspeed: f64, altitude: f64) -> TrimCondition {
        TrimCondition { airspeed, altitude, gamma: 0.0, sideslip: 0.0, heading: 0.0 }
    }
}

/// A converged trim.
#[derive(Debug, Clone)]
pub struct Trim {
    pub sticks: Sticks,
    pub state: StateVec,
    pub iterations: usize,
    pub evaluations: usize,
    pub seconds: f64,
    /// Largest translational acceleration left, m/s², and angular, rad/s².
    pub residual_linear: f64,
    pub residual_angular: f64,
}

/// A trim that did not converge: how far it got.
#[derive(Debug, Clone)]
pub struct TrimFailure {
    pub iterations: usize,
    pub residual_linear: f64,
    pub residual_angular: f64,
    pub reason: String,
    /// Not empty when the equations converged but need controls outside their travel: each
    /// such control's name and the position it would need, % (outside 0..100).
    pub outside_travel: Vec<(&'static str, f64)>,
}

impl std::fmt::Display for TrimFailure {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        if !self.outside_travel.is_empty() {
            let needs: Vec<String> = self.outside_travel.iter().map(|(c, x)| format!("the {c} at {x:.1} %")).collect();
            return write!(
                f,
                "no trim within the controls' travel (0..100 %): the equilibrium needs {}{}",
                needs.join(" and "),
                if self.reason.is_empty() { String::new() } else { format!(" ({})", self.reason) }
            );
        }
        write!(f, "no convergence after {} iterations ({}): largest residual {:.3e} m/s² and {:.3e} rad/s² (limits {:.1e} and 1e-6)",
            self.iterations, self.reason, self.residual_linear, self.residual_angular, 1e-6 * G0)
    }
}

const TOL_LIN: f64 = 1e-6 * G0;
const TOL_ANG: f64 = 1e-6;
const TOL_PERIODIC: f64 = 1e-9;

/// The state for the trim variables `v = [coll, lat, lon, ped (fractions of travel), θ, φ]` and
/// the periodic states `z = [q main 3, q tail 3, λ main 3, λ tail]` (docs/model.md §10).
fn build_state(c: &TrimCondition, theta: f64, phi: f64, z: &[f64]) -> StateVec {
    let mut x = [0.0; N_STATES];
    let v = c.airspeed;
    // body velocity with sideslip β and the α that gives flight-path angle γ:
    // vertical NED speed = −V sin γ = −sθ u + sφ cθ v + cφ cθ w
    let (sb, cb) = c.sideslip.sin_cos();
    let (a, b) = (phi.cos() * theta.cos() * cb, -theta.sin() * cb);
    let rhs = -c.gamma.sin() - phi.sin() * theta.cos() * sb;
    let rr = (a * a + b * b).sqrt();
    let alpha = (rhs / rr).clamp(-1.0, 1.0).asin() - b.atan2(a);
    x[0] = v * cb * alpha.cos();
    x[1] = v * sb;
    x[2] = v * cb * alpha.sin();
    x[6] = phi;
    x[7] = theta;
    x[8] = c.heading;
    x[11] = -c.altitude;
    x[ix::FLAP..ix::FLAP + 3].copy_from_slice(&z[0..3]);
    x[ix::FLAP_T..ix::FLAP_T + 3].copy_from_slice(&z[3..6]);
    x[ix::LAM..ix::LAM + 3].copy_from_slice(&z[6..9]);
    x[ix::LAM_T] = z[9];
    x
}

/// Scaled residuals: 6 body accelerations (in units of the tolerances' base: g and rad/s²),
/// then the 10 periodic-state rates (flap accelerations / Ω², inflow rates / Ω).
fn residuals(h: &Helicopter, c: &TrimCondition, v: &[f64], z: &[f64], out: &mut [f64]) {
    let sticks = Sticks::from_array([v[0] * 100.0, v[1] * 100.0, v[2] * 100.0, v[3] * 100.0]);
    let x = build_state(c, v[4], v[5], z);
    let e = h.eval(0.0, &x, &sticks, &nalgebra::Vector3::zeros());
    for k in 0..3 {
        out[k] = e.dx[k] / G0;
        out[3 + k] = e.dx[3 + k];
    }
    let (om, omt) = (h.main.omega, h.tail.omega);
    for k in 0..3 {
        out[6 + k] = e.dx[ix::FLAP_D + k] / (om * om);
        out[9 + k] = e.dx[ix::FLAP_TD + k] / (omt * omt);
        out[12 + k] = e.dx[ix::LAM + k] / om;
    }
    out[15] = e.dx[ix::LAM_T] / omt;
}

/// Largest body acceleration (m/s², rad/s²) and scaled periodic rate of the residuals.
fn norms(r: &[f64]) -> (f64, f64, f64) {
    let lin = r[0..3].iter().fold(0.0f64, |m, v| m.max(v.abs())) * G0;
    let ang = r[3..6].iter().fold(0.0f64, |m, v| m.max(v.abs()));
    let per = r[6..16].iter().fold(0.0f64, |m, v| m.max(v.abs()));
    (lin, ang, per)
}

fn converged(r: &[f64]) -> bool {
    let (l, a, p) = norms(r);
    l < TOL_LIN && a < TOL_ANG && p < TOL_PERIODIC
}

/// A failure with the residuals where the method stopped.
fn failure(iterations: usize, r: &[f64], reason: impl Into<String>) -> TrimFailure {
    let (l, a, _) = norms(r);
    TrimFailure {
        iterations,
        residual_linear: l,
        residual_angular: a,
        reason: reason.into(),
        outside_travel: Vec::new(),
    }
}

/// The names of the four controls, in the order of `Sticks::as_array`.
pub const CONTROL_NAMES: [&str; 4] = ["collective", "lateral stick", "longitudinal stick", "pedal"];

/// The controls of `sticks` (%) outside their travel 0..100 %, with their positions.
fn outside_travel(sticks: &Sticks) -> Vec<(&'static str, f64)> {
    CONTROL_NAMES.into_iter().zip(sticks.as_array()).filter(|&(_, x)| !(0.0..=100.0).contains(&x)).collect()
}

/// Initial guess: centred sticks, level attitude, momentum-theory inflow.
fn initial_guess(h: &Helicopter, c: &TrimCondition) -> [f64; 16] {
    let rho = crate::physics::atmosphere::isa(c.altitude).density;
    let ct = h.mass * G0 / (rho * h.main.area() * h.main.tip_speed().powi(2));
    let mu = c.airspeed / h.main.tip_speed();
    // λ0 from Glauert's λ0 = CT / (2 √(μ² + λ0²)) by a few fixed-point steps
    let mut l0 = (ct / 2.0).sqrt();
    for _ in 0..50 {
        l0 = 0.5 * l0 + 0.5 * ct / (2.0 * (mu * mu + l0 * l0).sqrt());
    }
    let mut g = [0.0; 16];
    g[0..4].copy_from_slice(&[0.5, 0.5, 0.5, 0.5]);
    g[4] = 0.0;
    g[5] = 0.0;
    g[6] = 0.05; // coning
    g[6 + 6] = l0;
    g[6 + 9] = 0.05;
    g
}

/// Forward differences of the 16 scaled residuals with respect to each of the N unknowns `x`
/// (step 1e-7·(1 + |x_j|)): `column(j, d)` receives `d = ∂r/∂x_j`.
fn fd_columns<const N: usize>(
    x: &[f64; N],
    r0: &[f64; 16],
    mut eval: impl FnMut(&[f64; N]) -> [f64; 16],
    mut column: impl FnMut(usize, &[f64; 16]),
) {
    for j in 0..N {
        let mut xp = *x;
        let step = 1e-7 * (1.0 + x[j].abs());
        xp[j] += step;
        let rp = eval(&xp);
        let mut d = [0.0; 16];
        for i in 0..16 {
            d[i] = (rp[i] - r0[i]) / step;
        }
        column(j, &d);
    }
}

/// The time limit and the progress lines of one trim.
struct Clock {
    start: Instant,
    limit: Option<f64>,
    progress: bool,
    last_print: f64,
    label: &'static str,
}

impl Clock {
    fn new(opts: &TrimOptions, label: &'static str) -> Clock {
        Clock { start: Instant::now(), limit: opts.max_seconds, progress: opts.progress, last_print: 0.0, label }
    }
    fn seconds(&self) -> f64 {
        self.start.elapsed().as_secs_f64()
    }
    /// Err(reason) once the time limit is passed; a progress line once a second after the first.
    fn tick(&mut self, iteration: usize, r: &[f64]) -> Result<(), String> {
        let t = self.seconds();
        if self.progress && t >= 1.0 && t - self.last_print >= 1.0 {
            let (l, a, p) = norms(r);
            eprintln!(
                "heli trim ({}): iteration {iteration}, {t:.1} s: residual {l:.3e} m/s², {a:.3e} rad/s², periodic {p:.1e}",
                self.label
            );
            self.last_print = t;
        }
        match self.limit {
            Some(lim) if t > lim => Err(format!("time limit of {lim} s reached")),
            _ => Ok(()),
        }
    }
}

/// The untrimmed starting state: level attitude, centred sticks, momentum-theory inflow.
pub fn untrimmed_state(h: &Helicopter, c: &TrimCondition) -> StateVec {
    let g = initial_guess(h, c);
    build_state(c, 0.0, 0.0, &g[6..16])
}

/// Trim the helicopter at a flight condition from the cold start (docs/model.md §10), with the
/// default options.
pub fn trim(h: &Helicopter, c: &TrimCondition, method: TrimMethod) -> Result<Trim, TrimFailure> {
    trim_with(h, c, method, &TrimOptions::default())
}

/// Trim from the cold start. With Levenberg-Marquardt, a cold start that fails at speed is
/// followed by a continuation in airspeed: trims 10 m/s apart from hover up to the requested
/// speed, each starting from the previous one (the iterations and time reported add up all of
/// them). The gradient descent always runs from the cold start.
pub fn trim_with(
    h: &Helicopter,
    c: &TrimCondition,
    method: TrimMethod,
    opts: &TrimOptions,
) -> Result<Trim, TrimFailure> {
    let t0 = Instant::now();
    let cold = trim_from_with(h, c, method, None, opts);
    let found_outside = matches!(&cold, Err(e) if !e.outside_travel.is_empty());
    if cold.is_ok() || found_outside || method != TrimMethod::LevenbergMarquardt || c.airspeed <= 10.0 {
        return cold;
    }
    let (mut iterations, mut evaluations) = (0, 0);
    let mut prev: Option<Trim> = None;
    let n = (c.airspeed / 10.0).ceil() as usize;
    for k in 0..=n {
        let v = (k as f64 * 10.0).min(c.airspeed);
        let ck = TrimCondition { airspeed: v, ..*c };
        let t = trim_from_with(h, &ck, method, prev.as_ref(), opts).map_err(|e| TrimFailure {
            reason: match e.reason.as_str() {
                "" => format!("continuation in airspeed stopped at {v} m/s"),
                r => format!("continuation in airspeed stopped at {v} m/s: {r}"),
            },
            ..e
        })?;
        iterations += t.iterations;
        evaluations += t.evaluations;
        prev = Some(t);
    }
    let mut t = prev.expect("at least one step");
    t.iterations = iterations;
    t.evaluations = evaluations;
    t.seconds = t0.elapsed().as_secs_f64();
    Ok(t)
}

/// Trim starting from a previous trim's state (for sweeps), with the default options.
pub fn trim_from(
    h: &Helicopter,
    c: &TrimCondition,
    method: TrimMethod,
    start: Option<&Trim>,
) -> Result<Trim, TrimFailure> {
    trim_from_with(h, c, method, start, &TrimOptions::default())
}

/// Trim starting from a previous trim's state, or from the cold guess.
pub fn trim_from_with(
    h: &Helicopter,
    c: &TrimCondition,
    method: TrimMethod,
    start: Option<&Trim>,
    opts: &TrimOptions,
) -> Result<Trim, TrimFailure> {
    let t0 = Instant::now();
    let mut u = initial_guess(h, c);
    if let Some(s) = start {
        let a = s.sticks.as_array();
        for k in 0..4 {
            u[k] = a[k] / 100.0;
        }
        u[4] = s.state[7];
        u[5] = s.state[6];
        u[6..9].copy_from_slice(&s.state[ix::FLAP..ix::FLAP + 3]);
        u[9..12].copy_from_slice(&s.state[ix::FLAP_T..ix::FLAP_T + 3]);
        u[12..15].copy_from_slice(&s.state[ix::LAM..ix::LAM + 3]);
        u[15] = s.state[ix::LAM_T];
    }
    let mut evals = 0;
    let iterations = match method {
        TrimMethod::LevenbergMarquardt => {
            let mut clock = Clock::new(opts, "Levenberg-Marquardt");
            levenberg_marquardt::solve(h, c, &mut u, 100, &mut evals, &mut clock)?
        }
        TrimMethod::GradientDescent => {
            let mut clock = Clock::new(opts, "gradient descent");
            gradient::solve(h, c, &mut u, 1_000_000, &mut evals, &mut clock)?
        }
    };
    let mut r = [0.0; 16];
    residuals(h, c, &u[0..6], &u[6..16], &mut r);
    let (l, a, _) = norms(&r);
    let sticks = Sticks::from_array([u[0] * 100.0, u[1] * 100.0, u[2] * 100.0, u[3] * 100.0]);
    let outside = outside_travel(&sticks);
    if !outside.is_empty() {
        return Err(TrimFailure { outside_travel: outside, ..failure(iterations, &r, "") });
    }
    Ok(Trim {
        sticks,
        state: build_state(c, u[4], u[5], &u[6..16]),
        iterations,
        evaluations: evals,
        seconds: t0.elapsed().as_secs_f64(),
        residual_linear: l,
        residual_angular: a,
    })
}

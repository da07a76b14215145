//! Newmark on the blade modal system (docs/model.md §11), one fixed-size instance per number of
//! main-rotor flap modes (`3N + 3` degrees of freedom: nothing is allocated while stepping).

use crate::integrate::Newmark;
use crate::physics::blade::MAX_MODES;

/// [`Newmark`] over the blade degrees of freedom of a model with 1 to [`MAX_MODES`] main-rotor
/// flap modes (6, 9, 12 or 15).
// one instance lives inside each Simulation, built once and never moved on the stepping path:
// the variants' sizes (up to 17.7 kB for 15 degrees of freedom) cost nothing there, and boxing
// them would put an indirection in every Newmark step
#[allow(clippy::large_enum_variant)]
#[derive(Debug, Clone)]
pub enum BladeNewmark {
    One(Newmark<6>),
    Two(Newmark<9>),
    Three(Newmark<12>),
    Four(Newmark<15>),
}

/// `$body` with `$n` the instance inside `$self`.
macro_rules! each {
    ($self:expr, $n:ident => $body:expr) => {
        match $self {
            BladeNewmark::One($n) => $body,
            BladeNewmark::Two($n) => $body,
            BladeNewmark::Three($n) => $body,
            BladeNewmark::Four($n) => $body,
        }
    };
}

impl BladeNewmark {
    /// The integrator of a model with `modes` main-rotor flap modes.
    pub fn new(modes: usize) -> BladeNewmark {
        const _: () = assert!(MAX_MODES == 4, "one variant per mode count");
        match modes {
            1 => BladeNewmark::One(Newmark::new()),
            2 => BladeNewmark::Two(Newmark::new()),
            3 => BladeNewmark::Three(Newmark::new()),
            _ => BladeNewmark::Four(Newmark::new()),
        }
    }
    /// The one-mode instance (the paper's configuration), if this is one.
    pub fn one_mode(&self) -> Option<&Newmark<6>> {
        match self {
            BladeNewmark::One(n) => Some(n),
            _ => None,
        }
    }
    /// See [`Newmark::max_iter`].
    pub fn set_max_iter(&mut self, k: usize) {
        each!(self, n => n.max_iter = k)
    }
    /// See [`Newmark::set_matrices`].
    pub fn set_matrices(&mut self, m: &[f64], c: &[f64], k: &[f64]) {
        each!(self, n => n.set_matrices(m, c, k))
    }
    /// See [`Newmark::set_load_jacobians`].
    pub fn set_load_jacobians(&mut self, kx: &[f64], cx: &[f64]) {
        each!(self, n => n.set_load_jacobians(kx, cx))
    }
    /// See [`Newmark::last_singular`].
    pub fn last_singular(&self) -> bool {
        each!(self, n => n.last_singular())
    }
    /// See [`Newmark::step`].
    pub fn step<E, F>(
        &mut self,
        load: &mut F,
        t: f64,
        h: f64,
        x: &mut [f64],
        v: &mut [f64],
        a: &mut [f64],
    ) -> Result<usize, E>
    where
        F: FnMut(f64, &[f64], &[f64], &mut [f64]) -> Result<(), E>,
    {
        each!(self, n => n.step(load, t, h, x, v, a))
    }
}

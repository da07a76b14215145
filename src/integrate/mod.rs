//! Time integrators of HeliElastic (docs/model.md §11), numerics only: they know nothing of
//! helicopters.
//!
//! * [`EmbeddedRk`]: an adaptive explicit embedded Runge-Kutta pair with FSAL and dense output,
//!   the pair given by its [`Tableau`]: step-size control, initial step, landing on
//!   communication points and statistics are written once in `embedded.rs`;
//!   * [`DormandPrince`]: the pair 5(4) of Dormand & Prince (6 evaluations per step, 4th-order
//!     dense output); it integrates all states in `integrator = 1` and the slow states of the
//!     iterated staggered scheme `integrator = 0`;
//!   * [`BogackiShampine`]: the pair 3(2) of Bogacki & Shampine (3 evaluations per step, cubic
//!     Hermite dense output); it integrates the slow states of `integrator = 2`, Newmark with
//!     the loads linearised within the step;
//! * [`Newmark`]: the Newmark-β method for the blade modal system `M ẍ + C ẋ + K x = F(t, x, ẋ)`.
//!
//! No stepping routine allocates on the heap: every work buffer is allocated in `new` (the FMU's
//! `fmi2DoStep` is checked with a counting allocator).

mod bogacki_shampine;
mod dormand_prince;
mod embedded;
mod newmark;
#[cfg(test)]
mod test_problems;

pub use bogacki_shampine::BogackiShampine;
pub use dormand_prince::DormandPrince;
pub use embedded::{EmbeddedRk, RkStats, StepError, Tableau};
pub use newmark::Newmark;

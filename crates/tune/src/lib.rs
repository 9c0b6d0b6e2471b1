//! Tuning scenario values: the solvers (Nelder–Mead, a local search, and CMA-ES, a global one,
//! both on a box, both a [`Solver`]), the objective they minimise over a point's runs (in [`objective`]) and a
//! whole session over scenario files (in [`session`]: what `spacearm tune` runs).
//!
//! Both solvers minimise a cost `f(x)` over a box `lo ≤ x ≤ hi` ([`Bounds`]); every point they
//! evaluate lies in the box. A cost may be `+∞` (a run that diverged) and NaN counts as `+∞`;
//! what a search returns is always the best point it evaluated, the start included, so it is
//! never worse than the start. The start must have [`Bounds::dim`] coordinates.
#![warn(missing_docs)]

mod cmaes;
mod nelder_mead;
pub mod objective;
pub mod session;
mod solver;

pub use cmaes::{CmaEs, CmaOutcome, CmaStop, Generation};
pub use nelder_mead::{Bounds, NelderMead, Outcome, Simplex, Stop};
pub use solver::{Found, Progress, Solver, check_start};

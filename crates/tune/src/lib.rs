//! Tuning scenario values: the solvers (Nelder–Mead, a local search, and CMA-ES, a global one,
//! both on a box, both a [`Solver`]), the objective they minimise over a point's runs (in [`objective`]) and a
//! whole session over scenario files (in [`session`]: what `spacearm tune` runs).

mod cmaes;
mod nelder_mead;
pub mod objective;
pub mod session;
mod solver;

pub use cmaes::{CmaEs, CmaOutcome, CmaStop, Generation};
pub use nelder_mead::{Bounds, NelderMead, Outcome, Simplex, Stop};
pub use solver::{Found, Progress, Solver};

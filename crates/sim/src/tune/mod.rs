//! Tuning scenario values: the solver (Nelder–Mead on a box, in [`nelder_mead`]) and the
//! objective it minimises over a point's runs (in [`objective`]).

mod nelder_mead;
pub mod objective;

pub use nelder_mead::{Bounds, NelderMead, Outcome, Simplex, Stop};

//! The one error type of the simulation crate.

use thiserror::Error;

#[derive(Debug, Error)]
#[non_exhaustive]
pub enum SimError {
    /// A scenario or model value is out of its domain; `key` is its path in the file.
    #[error("{key}: {reason}")]
    Invalid { key: String, reason: String },
    /// The model rejected a computation (e.g. an unreachable IK target).
    #[error(transparent)]
    Model(#[from] spacearm_model::ModelError),
    /// The fuzzy engine failed (e.g. an input out of range under the `error` policy).
    #[error("fuzzy engine: {0}")]
    Fuzzy(String),
    /// The closed loop could not continue (a state went non-finite, the integrator gave up).
    #[error("simulation stopped at t = {t} s: {reason}")]
    Diverged { t: f64, reason: String },
}

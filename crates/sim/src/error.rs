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
    /// The closed loop could not continue: a state or torque went non-finite or beyond its
    /// physical bound (see [`crate::closed_loop::MAX_RATE`]), or the integrator failed.
    #[error("simulation stopped at t = {t:?} s: {reason}")]
    Diverged { t: f64, reason: String },
    /// The run used up the integration work it may do (see
    /// [`crate::closed_loop::WorkLimit`]) without a sign of divergence.
    #[error("simulation stopped at t = {t:?} s: {reason}")]
    WorkLimit { t: f64, reason: String },
}

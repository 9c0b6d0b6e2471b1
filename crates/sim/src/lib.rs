//! Trajectories, controllers, the closed loop, metrics and scenarios.

pub mod arm_spec;
pub mod error;

pub use error::SimError;

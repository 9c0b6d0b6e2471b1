//! Trajectories, controllers, the closed loop, metrics and scenarios.

pub mod arm_spec;
pub mod error;
pub mod record;

pub use error::SimError;
pub use record::Record;

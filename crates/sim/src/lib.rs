//! Trajectories, controllers, the closed loop, metrics and scenarios.

pub mod adrc;
pub mod closed_loop;
pub mod computed_torque;
pub mod controller;
pub mod error;
pub mod fuzzy_pid;
pub mod ik3d;
pub mod joint_trajectory;
pub mod load;
mod markdown;
pub mod metrics;
pub mod paper;
pub mod plant;
pub mod record;
pub mod reference;
pub mod rng;
pub mod scenario;
pub mod study;
pub mod sweep;
pub mod tde;
pub mod trajectory;
pub mod tune;

pub use error::SimError;
pub use metrics::Metrics;
pub use record::Record;

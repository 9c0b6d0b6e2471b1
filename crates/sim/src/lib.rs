//! Trajectories, controllers, the closed loop, metrics and scenarios.

pub mod closed_loop;
pub mod controller;
pub mod controllers;
pub mod error;
pub mod ik;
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
pub mod trajectory;
pub mod tune;
pub mod values;

pub use error::SimError;
pub use metrics::Metrics;
pub use record::Record;

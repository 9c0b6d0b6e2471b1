//! The simulation core of spacearm: the robot interface both engines implement (the planar
//! arm's and the URDF trees'), the closed loop (controller sampled with zero-order hold, plant
//! integrated between samples), the controllers as a registry of kinds, task- and joint-space
//! references with their inverse kinematics, records and metrics. Typed errors
//! ([`SimError`]); no scenario files, no I/O (see `spacearm-scenario` for those).
#![warn(missing_docs)]

pub mod closed_loop;
pub mod controller;
// Documented with the no_std control crate.
#[allow(missing_docs)]
pub mod controllers;
pub mod defaults;
pub mod error;
pub mod ik;
pub mod joint_trajectory;
pub mod metrics;
pub mod plant;
pub mod record;
pub mod reference;
pub mod rng;
pub mod settings;
pub mod trajectory;
pub mod values;

pub use error::SimError;
pub use metrics::Metrics;
pub use record::Record;

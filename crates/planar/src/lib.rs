//! Planar serial chains on a fixed or free-floating base: dynamics, kinematics, integrators.
//!
//! The [`Model`] (an [`Arm`] on a [`Mount`]) is validated once and never changes; per-state
//! results go into a [`Data`] made by [`Model::data`], reused across calls with no allocation.
//! Conventions follow the paper's eq. (1) and (4): angles counter-clockwise from +y, a link at
//! absolute angle φ points along (−sin φ, cos φ), gravity along −y.
//!
//! ```
//! use spacearm_planar::{Model, Mount};
//! let model = Model::paper_table4(Mount::FreeFloating);
//! let mut data = model.data();
//! let q = [0.0, 0.0, 0.0, 0.3, -0.4];
//! let qdd = model.forward_dynamics(&mut data, &q, &[0.0; 5], &[1.0, 0.0]).unwrap();
//! assert_eq!(qdd.len(), 5);
//! ```

mod aba;
mod chain;
mod data;
mod dynamics;
mod error;
mod fast;

mod keyword;
mod kinematics;
mod plant;
mod recursion;
mod solve;

pub use chain::{Arm, BaseBody, Link, MAX_GRAVITY, Model, Mount};
pub use data::Data;
pub use error::ModelError;
pub use kinematics::{Elbow, two_link_ik, two_link_jacobian, two_link_joint_rates, wrap_angle};
pub use plant::ArmOde;

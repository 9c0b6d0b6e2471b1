//! Planar serial chains on a fixed or free-floating base: dynamics, kinematics, and the arm as
//! an ODE ([`ArmOde`]) for the integrators of `spacearm-integrate`.
//!
//! The [`Model`] (an [`Arm`] on a [`Mount`]) is validated once and never changes; per-state
//! results go into a [`Data`] made by [`Model::data`], reused across calls with no allocation.
//! Conventions follow the paper's eq. (1) and (4): angles counter-clockwise from +y, a link at
//! absolute angle φ points along (−sin φ, cos φ), gravity along −y.
//!
//! Units are SI throughout: lengths in m, masses in kg, inertias in kg·m², angles in rad,
//! torques in N·m, gravity in m/s². Generalized coordinates are `q = [q1..qn]` (relative joint
//! angles) on a fixed mount and `q = [x0, y0, θ0, q1..qn]` on a free one (base centroid in m,
//! base attitude in rad), with `q̇` in the same order; a joint torque vector always has n
//! entries (the base is never actuated). Generalized forces on a free base are the force on
//! the base centroid (N, two entries) and the torque about it (N·m) ahead of the joint torques.
//!
//! Every function that takes a state checks it first: a vector of the wrong length is
//! [`ModelError::Dimension`], a NaN or infinite entry [`ModelError::NotFinite`], both naming
//! the argument (`"q"`, `"qd"`, `"tau"`, `"a"`).
//!
//! ```
//! use spacearm_planar::{Model, Mount};
//! let model = Model::paper_table4(Mount::FreeFloating);
//! let mut data = model.data();
//! let q = [0.0, 0.0, 0.0, 0.3, -0.4];
//! let qdd = model.forward_dynamics(&mut data, &q, &[0.0; 5], &[1.0, 0.0]).unwrap();
//! assert_eq!(qdd.len(), 5);
//! ```
#![warn(missing_docs)]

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

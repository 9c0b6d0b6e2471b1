//! Rigid-body dynamics of 3D kinematic trees (serial chains and branches) from URDF, on a fixed
//! base or a free-flying spacecraft, with numbers that compare directly with Pinocchio's.
//!
//! A [`Model`] is validated once and never changes; every algorithm writes into a [`Data`] made
//! by [`Model::data`] and returns references into it, with no allocation on the hot path.
//!
//! ```
//! use spacearm_spatial::{Base, Model};
//! let urdf = include_str!("../models/paper_arm.urdf");
//! let model = Model::from_urdf(urdf, "paper_arm.urdf", Base::ORBIT).unwrap();
//! let mut data = model.data();
//! let q = model.neutral(); // [x y z qx qy qz qw, q1, q2]
//! let v = vec![0.0; model.nv()]; // [v ω (base frame), q̇1, q̇2]
//! let vdot = model.forward_dynamics(&mut data, &q, &v, &[1.0, 0.0]).unwrap();
//! assert_eq!(vdot.len(), 8);
//! ```
//!
//! # Conventions (Pinocchio's, stated once)
//!
//! - **World**: z up; gravity of magnitude g along −z (URDF's convention). Potential energy is
//!   Σ m g z_c, zero at z = 0.
//! - **Spatial vectors**: a [`Motion`] `[v; ω]` and a [`Force`] `[f; n]`, linear part first,
//!   inside the crate and at the API. A motion is the velocity of the point at the frame origin
//!   and the angular velocity; a force is the force and the moment about the frame origin.
//! - **Transforms**: `aMb` ([`Transform`]) places frame b in frame a: `p_a = R p_b + t`.
//! - **Inertias**: [`Inertia`] holds mass, centre of mass and rotational inertia about the centre
//!   of mass (kept internally about the frame origin, so that sums are additions).
//! - **Trees**: joint i moves body i; joints are in topological order with parent indices
//!   (depth first from the root link, children in the order of the description — Pinocchio's
//!   order on the shipped models and the branched test tree), so every algorithm is a forward
//!   and a backward pass. [`Model::joints`] gives each joint's `idx_q` and `idx_v`. Fixed joints are merged at load: the child
//!   link's inertia is added into its parent body and the link stays addressable as a
//!   [`Frame`]. Every link is a frame.
//! - **Fixed base** ([`Base::Fixed`]): the root link's frame is the world frame, and links fixed
//!   to it do not move (their mass counts nowhere: not in the centre of mass, energies, momenta).
//!   q = `[q1..qn]`, v = `[q̇1..q̇n]`.
//! - **Free-flyer** ([`Base::FreeFlyer`]): the root link is the body of a 6-DOF root joint on
//!   SE(3). q = `[x y z qx qy qz qw, q1..qn]` (position of the root link frame in the world, unit
//!   quaternion scalar last), v = `[v ω, q̇1..q̇n]` with `v` and `ω` the base twist expressed in the
//!   base frame (so dx/dt = R v). nq = 7 + n, nv = 6 + n. The base is unactuated: forward
//!   dynamics takes n joint torques; inverse dynamics returns the base wrench `[f; n]` (base
//!   frame) in its first six entries.
//! - **Accelerations**: v̇ is the time derivative of v, for the free-flyer the derivative of the
//!   body-frame twist (the spatial acceleration in the base frame), as in Pinocchio.
//! - **Jacobians**: [`Model::frame_jacobian`] is 6 × nv, Pinocchio's `LOCAL_WORLD_ALIGNED`:
//!   rows 0–2 give the velocity of the frame's origin, rows 3–5 its angular velocity, both in
//!   world axes. [`Model::generalized_jacobian`] is J* = J_m − J_b H_b⁻¹ H_bm (6 × n).
//! - **Momentum**: [`Model::momentum`] is about the world origin, world axes.
//! - **Derivatives** ([`Model::rnea_derivatives`], [`Model::aba_derivatives`],
//!   [`Model::generalized_jacobian_derivative`]): along the tangent space, as Pinocchio's: column
//!   k is d/dε at q ⊕ ε e_k ([`Model::integrate_configuration`], Pinocchio's `integrate`: on a
//!   free-flyer the pose times exp(ε e_k), a twist in the base frame), so every matrix has nv
//!   columns; rows and the other columns in v's order.
//! - **Units**: SI (m, kg, s, rad, N, N·m).
//! - **Errors**: one [`SpatialError`]; loading errors name the file (the name passed in), the
//!   line and the element; every input is bounded ([`limits`]); nothing panics on any input.
//! - **Allocation**: none after [`Model::data`]; the results of matrix-valued algorithms live in
//!   [`Data`] and are returned by reference.

mod aba;
mod algebra;
mod articulated;
mod build;
mod config;
mod data;
mod dense;
mod deriv_data;
mod derivatives;
mod description;
mod dynamics;
mod error;
mod generalized;
mod joint;
mod kinematics;
mod model;
mod plant;
mod urdf;

/// Bounds on everything read from input, checked before anything is allocated per element.
pub mod limits {
    /// Largest URDF text, bytes.
    pub const MAX_BYTES: usize = 16 << 20;
    /// Most XML nodes in a URDF (elements, text, comments).
    pub const MAX_XML_NODES: u32 = 1_000_000;
    /// Most links in a description.
    pub const MAX_LINKS: usize = 1000;
    /// Most joints in a description.
    pub const MAX_JOINTS: usize = 1000;
    /// Longest link or joint name, bytes.
    pub const MAX_NAME: usize = 256;
    /// Largest coordinate of an origin, m (a space station is about 100 m across).
    pub const MAX_LENGTH: f64 = 1e4;
    /// Largest mass of a link, kg.
    pub const MAX_MASS: f64 = 1e9;
    /// Largest entry of an inertia tensor, kg·m².
    pub const MAX_INERTIA: f64 = 1e12;
    /// Largest joint limit, effort or velocity.
    pub const MAX_LIMIT: f64 = 1e9;
    /// Largest gravity, m/s² (about 100 Earth gravities; the planar crate's bound).
    pub const MAX_GRAVITY: f64 = 1000.0;
}

pub use algebra::{
    Force, Inertia, M3, Motion, Transform, V3, axis_angle, quaternion_matrix, rpy_matrix, skew,
};
pub use data::Data;
pub use description::{
    Inertial, JointDescription, JointType, Limits, LinkDescription, RobotDescription,
};
pub use error::{Location, SpatialError, printable};
pub use model::{Base, Frame, Joint, JointKind, Model};
pub use plant::TreeOde;
pub use urdf::parse as parse_urdf;

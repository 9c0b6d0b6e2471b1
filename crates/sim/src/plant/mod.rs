//! What the closed loop drives and what everything above it asks of a robot: one abstraction
//! over the planar arm of `spacearm-planar` and the spatial trees of `spacearm-spatial`.
//!
//! Two traits, for two kinds of caller:
//!
//! - [`Robot`], object-safe: sizes and names, the dynamics (mass matrix, bias, gravity,
//!   forward and inverse dynamics), frames (placement, Jacobian, generalized Jacobian),
//!   momentum and energies, the same arm on another base, and a run of the closed loop.
//!   Controllers, the IK, the scenario builder, records, figures, the animation and the Python
//!   `Model` hold an `Arc<dyn Robot>` and never ask which engine is behind it.
//! - [`Plant`], generic: what the closed loop integrates between samples (the plant as an ODE
//!   with the torque held, and what a record needs at every sample). The loop is monomorphised
//!   over it, so the paper's planar runs keep the fast stack kernel of `spacearm-planar`.
//!
//! Both engines implement both (`plant/planar.rs` and `plant/tree.rs`); nothing else names an engine but the
//! scenario's `[plant]` section, which chooses one.

mod planar;
mod skeleton;
mod tree;

use std::any::Any;
use std::fmt::Debug;
use std::sync::Arc;

use nalgebra::DMatrix;
use spacearm_integrate::OdeSystem;
use spacearm_spatial::{Base, Force, RobotDescription, Transform};

use crate::controller::DynController;
use crate::error::SimError;
use crate::record::Record;
use crate::reference::JointReference;
use crate::settings::{Integrator, SensorNoise};

pub use planar::{END_EFFECTOR, planar_description};
pub use skeleton::{Skeleton, base_side};
pub use tree::TreePlant;

/// A plant the closed loop can integrate between samples, with a held joint torque.
pub trait Plant: Robot + Sized {
    /// The plant as an ODE over `[q; v]` with the torque held.
    type Ode<'m>: OdeSystem<Vec<f64>, Error = Self::OdeError>
    where
        Self: 'm;
    /// What the ODE's derivative can fail with.
    type OdeError: std::fmt::Display;
    /// Scratch for [`Plant::end_effector_position`].
    type Scratch;

    /// The ODE of this plant, no torque held yet.
    fn ode(&self) -> Self::Ode<'_>;
    /// Hold `tau` (one per joint) until changed.
    fn hold(ode: &mut Self::Ode<'_>, tau: &[f64]) -> Res;
    /// Scratch made once per run.
    fn scratch(&self) -> Self::Scratch;
    /// End-effector position in the world, m (z = 0 for the planar arm).
    fn end_effector_position(&self, s: &mut Self::Scratch, q: &[f64]) -> Res<[f64; 3]>;
    /// Largest |τ| the plant accepts within a control period `dt` (see
    /// [`crate::closed_loop::MAX_RATE`], passed as `max_rate`).
    fn torque_bound(&self, dt: f64, max_rate: f64) -> f64;
    /// Record the base pose at configuration `q`, or (None) the pose this free plant starts
    /// from at a release, while the ground still holds it.
    fn record_base(&self, q: Option<&[f64]>, rec: &mut Record);
    /// The state `[q; v]` of this free plant released at rest with joints at `q`, `qd`: joint 1
    /// stays where the ground held it.
    fn released_state(&self, q: &[f64], qd: &[f64]) -> Vec<f64>;
}

/// What a robot's queries return: a value or the engine's error.
pub type Res<T = ()> = Result<T, SimError>;
/// A dense matrix of a robot's queries (mass matrix, Jacobians).
pub type Mat = DMatrix<f64>;
/// Points of a drawn robot, per kept sample (see [`Skeleton`]), world frame, m.
pub type Points = Vec<Vec<[f64; 3]>>;
/// A robot's state as its queries take it: (q, v).
pub type State<'a> = (&'a [f64], &'a [f64]);

/// The world a robot moves in: the paper's vertical plane (x, y; gravity along −y, rotations
/// about z) or space (x, y, z; gravity along −z).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum World {
    /// The planar arm's x–y plane.
    Plane,
    /// Three dimensions.
    Space,
}

impl World {
    /// Rows of a 6-row frame Jacobian `[v; ω]` (world axes) that move in this world: the
    /// position rows, then the rotation rows.
    pub fn task_rows(self) -> (&'static [usize], &'static [usize]) {
        match self {
            World::Plane => (&[0, 1], &[5]),
            World::Space => (&[0, 1, 2], &[3, 4, 5]),
        }
    }

    /// Coordinates of a position in this world (2 or 3).
    pub fn dims(self) -> usize {
        self.task_rows().0.len()
    }
}

/// Sizes of a robot's coordinates. The joints come last in q and in v, from `joint_q` and
/// `joint_v` (0 on a fixed base).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Sizes {
    /// Configuration coordinates.
    pub nq: usize,
    /// Velocity coordinates.
    pub nv: usize,
    /// Actuated joints.
    pub joints: usize,
    /// Index of joint 1 in q.
    pub joint_q: usize,
    /// Index of joint 1 in v (the base's velocity coordinates before it).
    pub joint_v: usize,
}

/// A robot's scratch for the queries of [`Robot`], made by [`Robot::workspace`]: each engine
/// keeps its own data inside, so that no query allocates.
pub struct Workspace(Box<dyn Scratch>);

/// What a workspace can hold: an engine's scratch, which a run may clone with its state.
trait Scratch: Any + Send {
    fn clone_box(&self) -> Box<dyn Scratch>;
    fn as_any_mut(&mut self) -> &mut dyn Any;
}

impl<T: Any + Send + Clone> Scratch for T {
    fn clone_box(&self) -> Box<dyn Scratch> {
        Box::new(self.clone())
    }
    fn as_any_mut(&mut self) -> &mut dyn Any {
        self
    }
}

impl Workspace {
    /// Wrap an engine's scratch.
    pub fn new<T: Any + Send + Clone>(data: T) -> Self {
        Workspace(Box::new(data))
    }

    /// The engine's scratch, if this workspace holds a `T`.
    pub fn get<T: Any>(&mut self) -> Result<&mut T, SimError> {
        self.0
            .as_any_mut()
            .downcast_mut::<T>()
            .ok_or_else(|| SimError::Invalid {
                key: "plant".into(),
                reason: "a workspace of another robot (make one with Robot::workspace)".into(),
            })
    }
}

impl Clone for Workspace {
    fn clone(&self) -> Self {
        Workspace(self.0.clone_box())
    }
}

impl Debug for Workspace {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str("Workspace")
    }
}

/// A robot, whatever engine computes it: an immutable model, queried with a [`Workspace`].
///
/// Conventions are the engine's and are stated once, in ARCHITECTURE.md: the planar arm's are
/// the paper's (angles from +y, gravity along −y, q = `[x0, y0, θ0, q…]` on a free base), a
/// tree's are Pinocchio's (z up, q = `[x y z qx qy qz qw, q…]`, v = `[v ω (base frame), q̇…]`).
/// Every 6-row quantity is `[linear; angular]` in world axes (Pinocchio's
/// LOCAL_WORLD_ALIGNED); a planar arm's has zeros out of its plane.
pub trait Robot: Debug + Send + Sync + Any {
    /// Coordinate sizes.
    fn sizes(&self) -> Sizes;
    /// The world it moves in.
    fn world(&self) -> World;
    /// On a free-floating (free-flying) base.
    fn is_free(&self) -> bool;
    /// Gravity acting on it, m/s² (along −y in the plane, −z in space).
    fn gravity(&self) -> f64;
    /// Names of the configuration coordinates, in q's order.
    fn coordinate_names(&self) -> Vec<String>;
    /// Name and unit of generalized velocity `i`, for messages.
    fn velocity_name(&self, i: usize) -> (String, &'static str);
    /// Names of the frames (the planar arm has one, `end_effector`).
    fn frame_names(&self) -> Vec<String>;
    /// The frame of a name.
    fn frame_id(&self, name: &str) -> Res<usize>;
    /// The frame tracked as the end effector.
    fn end_effector(&self) -> usize;
    /// The configuration with the base at the origin, unrotated, and every joint at 0.
    fn neutral(&self) -> Vec<f64>;
    /// Scratch for the queries below.
    fn workspace(&self) -> Workspace;

    /// Mass matrix M(q), nv × nv, into `out`.
    fn mass_matrix(&self, ws: &mut Workspace, q: &[f64], out: &mut Mat) -> Res;
    /// Bias h(q, v) = C(q, v) v + G(q), nv values, into `out`.
    fn bias(&self, ws: &mut Workspace, q: &[f64], v: &[f64], out: &mut [f64]) -> Res;
    /// Gravity torques G(q) under the robot's own gravity, nv values into `out`.
    fn gravity_vector(&self, ws: &mut Workspace, q: &[f64], out: &mut [f64]) -> Res;
    /// Gravity torques G(q) under gravity `g` (m/s², along the world's down), whatever the
    /// robot's own: what a controller's ground model computes. nv values into `out`.
    fn gravity_torques(&self, ws: &mut Workspace, q: &[f64], g: f64, out: &mut [f64]) -> Res;
    /// Forward dynamics v̇ (nv values) under one torque per joint, into `out`.
    fn forward_dynamics(&self, ws: &mut Workspace, s: State, tau: &[f64], out: &mut [f64]) -> Res;
    /// Inverse dynamics M(q) a + h(q, v) (nv values: a free base's wrench first), into `out`.
    fn inverse_dynamics(&self, ws: &mut Workspace, s: State, a: &[f64], out: &mut [f64]) -> Res;
    /// Placement of `frame` in the world.
    fn frame_placement(&self, ws: &mut Workspace, q: &[f64], frame: usize) -> Res<Transform>;
    /// Jacobian of `frame`, 6 × nv, world axes, into `out`.
    fn frame_jacobian(&self, ws: &mut Workspace, q: &[f64], frame: usize, out: &mut Mat) -> Res;
    /// Generalized Jacobian J* = J_m − J_b H_b⁻¹ H_bm of frame `f`, 6 × joints, into `out`: the
    /// frame's twist per joint rate at zero momentum, the base reacting freely (the joint
    /// columns of the Jacobian on a fixed base).
    fn generalized_jacobian(&self, ws: &mut Workspace, q: &[f64], f: usize, out: &mut Mat) -> Res;
    /// Kinetic energy, J.
    fn kinetic_energy(&self, ws: &mut Workspace, q: &[f64], v: &[f64]) -> Res<f64>;
    /// Potential energy in the robot's gravity, J.
    fn potential_energy(&self, ws: &mut Workspace, q: &[f64]) -> Res<f64>;
    /// Centre of mass of every moving body, world frame.
    fn center_of_mass(&self, ws: &mut Workspace, q: &[f64]) -> Res<[f64; 3]>;
    /// Total momentum about the world origin, world axes.
    fn momentum(&self, ws: &mut Workspace, q: &[f64], v: &[f64]) -> Res<Force>;
    /// The base rows of M v that a system momentum `h` (about the world origin, world axes)
    /// gives at configuration `q`: what H_b v_b + H_bm q̇ equals (none on a fixed base).
    fn base_momentum(&self, q: &[f64], h: &Force) -> Res<Vec<f64>>;
    /// dq/dt for velocity `v` at `q`, into `dq`.
    fn configuration_rate(&self, q: &[f64], v: &[f64], dq: &mut [f64]) -> Res;
    /// Put `q` back on its manifold (a unit quaternion); nothing in a vector space.
    fn normalize(&self, q: &mut [f64]);
    /// The same arm on another base: bolted down with gravity g, or free-floating.
    fn on_base(&self, base: Base) -> Result<Arc<dyn Robot>, SimError>;
    /// The robot drawn as points, with its base body when `base_body` (a record with a base
    /// pose); `None` when it has no base body to draw.
    fn skeleton(&self, base_body: bool) -> Option<Skeleton>;
    /// Where each point of [`Robot::skeleton`] is at each sample `rows` of `rec` (its joint
    /// angles and, with the base body, its recorded base pose), world frame.
    fn skeleton_points(&self, rec: &Record, rows: &[usize], base_body: bool) -> Res<Points>;
    /// The same robot as a tree description (links, joints, inertias) for the spatial engine.
    fn description(&self) -> RobotDescription;
    /// Run the closed loop on this robot (see [`Job`]).
    fn simulate(&self, job: &Job) -> Res<Record>;
    /// For the few choices that only one engine offers (the planar arm's closed-form IK).
    fn as_any(&self) -> &dyn Any;
}

impl dyn Robot {
    /// The planar arm behind this robot, if it is one.
    pub fn planar(&self) -> Option<&spacearm_planar::Model> {
        self.as_any().downcast_ref()
    }

    /// The diagonal of M(q): the inertia each coordinate feels with the others held.
    pub fn inertia_diagonal(&self, q: &[f64]) -> Res<Vec<f64>> {
        let nv = self.sizes().nv;
        let mut m = DMatrix::zeros(nv, nv);
        self.mass_matrix(&mut self.workspace(), q, &mut m)?;
        Ok((0..nv).map(|i| m[(i, i)]).collect())
    }
}

/// One run of the closed loop on a robot whose engine the caller need not know (see [`Robot::simulate`]): everything [`simulate_with`](crate::closed_loop::simulate_with) takes but the plant.
#[derive(Clone, Copy)]
pub struct Job<'a> {
    /// The desired joint motion; one control period per step of its grid.
    pub reference: &'a JointReference,
    /// The controller (a new state is made for the run).
    pub controller: &'a dyn DynController,
    /// Starting state `[q; v]`.
    pub x0: &'a [f64],
    /// How the plant is integrated between samples.
    pub integrator: Integrator,
    /// The sample of a ground-to-orbit release, and the same arm in orbit (same engine).
    pub release: Option<(usize, &'a dyn Robot)>,
    /// See [`RunOptions::torque_limit`](crate::closed_loop::RunOptions::torque_limit).
    pub torque_limit: Option<&'a [f64]>,
    /// See [`RunOptions::progress`](crate::closed_loop::RunOptions::progress).
    pub progress: Option<&'a dyn Fn(usize, usize)>,
    /// See [`RunOptions::noise`](crate::closed_loop::RunOptions::noise).
    pub noise: Option<SensorNoise>,
}

impl std::fmt::Debug for Job<'_> {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Job")
            .field("controller", &self.controller)
            .field("integrator", &self.integrator)
            .field("release", &self.release.map(|(k, _)| k))
            .finish_non_exhaustive()
    }
}

//! The validated, immutable [`Model`]: joints in topological order with their parent indices,
//! the inertia each joint moves, and frames (every link, moving or merged) apart from joints.

use crate::algebra::{Inertia, M3, Transform, V3};
use crate::articulated::Sym3;
use crate::description::Limits;
use crate::error::SpatialError;

/// How the tree is attached to the world.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Base {
    /// The root link is bolted to the world (its frame is the world frame); gravity `g`
    /// (m/s², 0 ≤ g ≤ [`crate::limits::MAX_GRAVITY`]) along −z.
    Fixed { g: f64 },
    /// The root link is a free body (6-DOF root joint on SE(3)), unactuated; gravity `g` along −z,
    /// 0 in orbit (see [`Base::ORBIT`]).
    FreeFlyer { g: f64 },
}

impl Base {
    /// A free-flyer with no gravity: a spacecraft in orbit.
    pub const ORBIT: Base = Base::FreeFlyer { g: 0.0 };

    pub fn gravity(&self) -> f64 {
        match *self {
            Base::Fixed { g } | Base::FreeFlyer { g } => g,
        }
    }

    pub fn is_free(&self) -> bool {
        matches!(self, Base::FreeFlyer { .. })
    }
}

/// The motion a joint allows, in its own frame.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum JointKind {
    /// The root of a free-flying model: q = `[x y z qx qy qz qw]`, v = `[v ω]` in the body frame.
    FreeFlyer,
    /// Rotation about a unit axis, within limits.
    Revolute { axis: V3 },
    /// Rotation about a unit axis without limits.
    Continuous { axis: V3 },
    /// Translation along a unit axis.
    Prismatic { axis: V3 },
}

impl JointKind {
    /// Number of configuration coordinates.
    pub fn nq(&self) -> usize {
        match self {
            JointKind::FreeFlyer => 7,
            _ => 1,
        }
    }

    /// Number of velocity coordinates.
    pub fn nv(&self) -> usize {
        match self {
            JointKind::FreeFlyer => 6,
            _ => 1,
        }
    }
}

/// A joint of the compiled tree; joint i moves body i.
#[derive(Debug, Clone, PartialEq)]
pub struct Joint {
    pub name: String,
    pub kind: JointKind,
    /// The joint whose body carries this one; `None` for the world.
    pub parent: Option<usize>,
    /// Placement of this joint's frame in its parent joint's frame (or the world) at q = 0.
    pub placement: Transform,
    /// First index of this joint in q.
    pub idx_q: usize,
    /// First index of this joint in v.
    pub idx_v: usize,
    pub limits: Option<Limits>,
    /// Source line (0 for the free-flyer root or a joint built in code).
    pub line: usize,
}

/// A named frame: every link of the description, the moving ones at their joint's origin and
/// the merged ones (fixed joints) where their fixed joints put them.
#[derive(Debug, Clone, PartialEq)]
pub struct Frame {
    pub name: String,
    /// The joint whose body carries the frame; `None` when it is fixed to the world.
    pub parent: Option<usize>,
    /// Placement of the frame in its joint's frame (or the world).
    pub placement: Transform,
    /// Joints (fixed ones included) between the root link and this link.
    pub depth: usize,
    pub line: usize,
}

/// Marker of "no parent" in the hot arrays.
pub(crate) const WORLD: usize = usize::MAX;

/// What a joint does, reduced to what the algorithms need: its axis is z of its (aligned) frame.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) enum Motion1 {
    Revolute,
    Prismatic,
    FreeFlyer,
}

/// The per-joint data the algorithms read, packed apart from names and limits. Frames are the
/// aligned joint frames (z along the axis), not the description's link frames.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Hot {
    pub parent: usize,
    /// Aligned parent frame → aligned joint frame at q = 0.
    pub placement: Transform,
    pub motion: Motion1,
    pub iq: usize,
    pub iv: usize,
    /// Inertia of the body the joint moves (merged links included), aligned joint frame.
    pub inertia: Inertia,
    /// The same inertia as the ABA reads it: centre of mass and rotational inertia about it.
    pub com: V3,
    pub centroidal: Sym3,
    /// Where this joint's support lies in `Model::support`.
    pub support: (usize, usize),
    /// The velocity coordinates of its subtree (itself included): in topological order they
    /// are `iv .. iv + subtree_nv`.
    pub subtree_nv: usize,
}

impl Hot {
    /// Velocity coordinates of the joint: 6 for the free-flyer, 1 otherwise.
    #[inline(always)]
    pub fn nv(&self) -> usize {
        if self.motion == Motion1::FreeFlyer {
            6
        } else {
            1
        }
    }
}

/// A validated kinematic tree on a base. It never changes; everything per state lives in
/// [`crate::Data`]. Built by [`Model::new`] or [`Model::from_urdf`].
///
/// Joints are in topological order (a parent before its children): depth first from the root
/// link, children in the order their joints appear in the description.
#[derive(Debug, Clone, PartialEq)]
pub struct Model {
    pub(crate) name: String,
    pub(crate) file: String,
    pub(crate) base: Base,
    pub(crate) joints: Vec<Joint>,
    pub(crate) hot: Vec<Hot>,
    pub(crate) frames: Vec<Frame>,
    /// Per joint: the rotation A of its aligned frame in its link frame (A ẑ = axis).
    pub(crate) align: Vec<M3>,
    /// Per joint: the inertia it moves in its link frame (what [`Model::body_inertia`] shows).
    pub(crate) inertias: Vec<Inertia>,
    /// Per frame: its placement in its joint's aligned frame.
    pub(crate) frame_in_joint: Vec<Transform>,
    pub(crate) nq: usize,
    pub(crate) nv: usize,
    pub(crate) total_mass: f64,
    pub(crate) end_effector: usize,
    /// Every joint's support (`Hot::support` indexes it): the velocity coordinates of the joint
    /// and of every joint above it, its own first, then up to the root. The derivative passes
    /// pair a joint's rows with exactly these columns.
    pub(crate) support: Vec<usize>,
}

impl Model {
    /// The robot's name (URDF `<robot name>`).
    pub fn name(&self) -> &str {
        &self.name
    }

    /// The name errors carry (the file passed at load).
    pub fn file(&self) -> &str {
        &self.file
    }

    pub fn base(&self) -> Base {
        self.base
    }

    /// Gravity along −z, m/s².
    pub fn gravity(&self) -> f64 {
        self.base.gravity()
    }

    /// Configuration size: n, or 7 + n on a free-flyer.
    pub fn nq(&self) -> usize {
        self.nq
    }

    /// Velocity size: n, or 6 + n on a free-flyer.
    pub fn nv(&self) -> usize {
        self.nv
    }

    /// Number of actuated joints n.
    pub fn n_actuated(&self) -> usize {
        self.nv - self.base_dofs()
    }

    /// Velocity coordinates of the base ahead of the joints: 0 or 6.
    pub fn base_dofs(&self) -> usize {
        if self.base.is_free() { 6 } else { 0 }
    }

    /// Joints in topological order (the free-flyer root first, if any).
    pub fn joints(&self) -> &[Joint] {
        &self.joints
    }

    /// Inertia moved by joint i, in its frame (links merged through fixed joints included).
    pub fn body_inertia(&self, joint: usize) -> Option<Inertia> {
        self.inertias.get(joint).copied()
    }

    pub fn frames(&self) -> &[Frame] {
        &self.frames
    }

    /// Index of the frame (link) called `name`.
    pub fn frame_id(&self, name: &str) -> Result<usize, SpatialError> {
        self.frames
            .iter()
            .position(|f| f.name == name)
            .ok_or_else(|| SpatialError::UnknownFrame {
                name: crate::error::printable(name),
            })
    }

    /// The default end-effector frame: the last link of the longest chain (the deepest link; the
    /// first in topological order among equals).
    pub fn end_effector(&self) -> usize {
        self.end_effector
    }

    /// Mass of every moving body.
    pub fn total_mass(&self) -> f64 {
        self.total_mass
    }

    /// The neutral configuration: zero joints, and on a free-flyer the base at the origin with
    /// the identity quaternion.
    pub fn neutral(&self) -> Vec<f64> {
        let mut q = vec![0.0; self.nq];
        if self.base.is_free() {
            q[6] = 1.0;
        }
        q
    }

    /// Velocity coordinates of joint i and of the joints above it, i's own first.
    #[inline(always)]
    pub(crate) fn support(&self, i: usize) -> &[usize] {
        let (start, end) = self.hot[i].support;
        &self.support[start..end]
    }

    pub(crate) fn check_frame(&self, frame: usize) -> Result<&Frame, SpatialError> {
        self.frames.get(frame).ok_or(SpatialError::FrameIndex {
            index: frame,
            count: self.frames.len(),
        })
    }
}

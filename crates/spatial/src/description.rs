//! A robot as plain data before validation: links, joints, where each came from. The URDF reader
//! produces one; code can build one directly (tests, generated chains). [`crate::Model::new`]
//! checks it once and compiles it.

use crate::algebra::{M3, Transform, V3};

/// The kind of a joint as written in a description.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum JointType {
    /// Rotation about the axis, within limits.
    Revolute,
    /// Rotation about the axis without limits (URDF `continuous`).
    Continuous,
    /// Translation along the axis.
    Prismatic,
    /// No motion: the child link is merged into the parent body and kept as a frame.
    Fixed,
}

impl JointType {
    pub fn name(self) -> &'static str {
        match self {
            JointType::Revolute => "revolute",
            JointType::Continuous => "continuous",
            JointType::Prismatic => "prismatic",
            JointType::Fixed => "fixed",
        }
    }
}

/// Joint limits as read (kept as data: the dynamics does not enforce them).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Limits {
    /// rad or m.
    pub lower: f64,
    /// rad or m.
    pub upper: f64,
    /// N·m or N.
    pub effort: f64,
    /// rad/s or m/s.
    pub velocity: f64,
}

/// A link's `<inertial>`: mass and the inertia tensor about the centre of mass, in the inertial
/// frame placed at `origin` in the link frame.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Inertial {
    pub origin: Transform,
    /// kg.
    pub mass: f64,
    /// `[ixx, ixy, ixz, iyy, iyz, izz]`, kg·m², about the centre of mass, inertial-frame axes.
    pub inertia: [f64; 6],
    /// 1-based source line (0 when built in code).
    pub line: usize,
}

impl Inertial {
    /// The tensor as a symmetric matrix in the inertial frame.
    pub fn tensor(&self) -> M3 {
        let [xx, xy, xz, yy, yz, zz] = self.inertia;
        M3::new(xx, xy, xz, xy, yy, yz, xz, yz, zz)
    }
}

/// A link: a rigid body, massless when it has no inertial.
#[derive(Debug, Clone, PartialEq)]
pub struct LinkDescription {
    pub name: String,
    pub inertial: Option<Inertial>,
    pub line: usize,
}

/// A joint from a parent link to a child link.
#[derive(Debug, Clone, PartialEq)]
pub struct JointDescription {
    pub name: String,
    pub kind: JointType,
    pub parent: String,
    pub child: String,
    /// Placement of the joint frame (= the child link frame at q = 0) in the parent link frame.
    pub origin: Transform,
    /// Axis in the joint frame; normalised by the model, and a zero axis is an error there.
    pub axis: V3,
    pub limits: Option<Limits>,
    pub line: usize,
}

/// A whole robot as plain data. `file` is the name errors carry (a path, or any label).
#[derive(Debug, Clone, PartialEq)]
pub struct RobotDescription {
    pub file: String,
    pub name: String,
    pub links: Vec<LinkDescription>,
    pub joints: Vec<JointDescription>,
}

impl RobotDescription {
    /// An empty description whose errors will name `file`.
    pub fn new(file: impl Into<String>, name: impl Into<String>) -> Self {
        RobotDescription {
            file: file.into(),
            name: name.into(),
            links: Vec::new(),
            joints: Vec::new(),
        }
    }

    /// Add a link (no source line).
    pub fn link(&mut self, name: &str, inertial: Option<Inertial>) -> &mut Self {
        self.links.push(LinkDescription {
            name: name.to_string(),
            inertial,
            line: 0,
        });
        self
    }

    /// Add a joint (no limits, no source line).
    pub fn joint(
        &mut self,
        name: &str,
        kind: JointType,
        parent: &str,
        child: &str,
        origin: Transform,
        axis: V3,
    ) -> &mut Self {
        self.joints.push(JointDescription {
            name: name.to_string(),
            kind,
            parent: parent.to_string(),
            child: child.to_string(),
            origin,
            axis,
            limits: None,
            line: 0,
        });
        self
    }
}

//! What the closed loop drives: the planar arm of `spacearm-model` or a spatial tree of
//! `spacearm-spatial` (read from URDF), behind one trait, [`Plant`].
//!
//! The closed loop is generic over [`Plant`], so the planar paper runs are the same
//! monomorphised code they were before this trait existed (the fast stack path of
//! `spacearm-model` inside [`ArmOde`]), and a tree runs through [`TreeOde`] with its base
//! quaternion projected after every step. Controllers see joint angles and rates only: a plant
//! says where its joints sit in q and v ([`Plant::joint_offsets`]).

use spacearm_model::integrate::OdeSystem;
use spacearm_model::{ArmOde, Model};
use spacearm_spatial::{Base, RobotDescription, TreeOde};

use crate::error::SimError;
use crate::record::Record;

/// A plant the closed loop can integrate between samples, with a held joint torque.
pub trait Plant {
    /// The plant as an ODE over `[q; v]` with the torque held.
    type Ode<'m>: OdeSystem<Vec<f64>, Error = Self::OdeError>
    where
        Self: 'm;
    type OdeError: std::fmt::Display;
    /// Scratch for [`Plant::end_effector`].
    type Scratch;

    /// Configuration size.
    fn nq(&self) -> usize;
    /// Velocity size.
    fn nv(&self) -> usize;
    /// Actuated joints.
    fn n_joints(&self) -> usize;
    /// Index of joint 1 in q and in v (0 on a fixed base).
    fn joint_offsets(&self) -> (usize, usize);
    /// On a free-floating (free-flying) base.
    fn is_free(&self) -> bool;
    fn ode(&self) -> Self::Ode<'_>;
    /// Hold `tau` (one per joint) until changed.
    fn hold(ode: &mut Self::Ode<'_>, tau: &[f64]) -> Result<(), SimError>;
    fn scratch(&self) -> Self::Scratch;
    /// End-effector position in the world, m (z = 0 for the planar arm).
    fn end_effector(&self, s: &mut Self::Scratch, q: &[f64]) -> Result<[f64; 3], SimError>;
    /// Largest |τ| the plant accepts within a control period `dt` (see
    /// [`crate::closed_loop::MAX_RATE`], passed as `max_rate`).
    fn torque_bound(&self, dt: f64, max_rate: f64) -> f64;
    /// Name and unit of generalized velocity `i`.
    fn velocity_name(&self, i: usize) -> (String, &'static str);
    /// Record the base pose at configuration `q`, or (None) the pose this free plant starts
    /// from at a release, while the ground still holds it.
    fn record_base(&self, q: Option<&[f64]>, rec: &mut Record);
    /// The state `[q; v]` of this free plant released at rest with joints at `q`, `qd`: joint 1
    /// stays where the ground held it.
    fn released_state(&self, q: &[f64], qd: &[f64]) -> Vec<f64>;
    /// Record the end effector in three coordinates (a tree) rather than two.
    fn spatial(&self) -> bool {
        false
    }
}

impl Plant for Model {
    type Ode<'m> = ArmOde<'m>;
    type OdeError = spacearm_model::ModelError;
    type Scratch = spacearm_model::Data;

    fn nq(&self) -> usize {
        Model::nq(self)
    }
    fn nv(&self) -> usize {
        Model::nq(self)
    }
    fn n_joints(&self) -> usize {
        Model::n_joints(self)
    }
    fn joint_offsets(&self) -> (usize, usize) {
        (self.base_dofs(), self.base_dofs())
    }
    fn is_free(&self) -> bool {
        self.mount().is_free()
    }
    fn ode(&self) -> ArmOde<'_> {
        ArmOde::new(self)
    }
    #[inline]
    fn hold(ode: &mut ArmOde<'_>, tau: &[f64]) -> Result<(), SimError> {
        Ok(ode.set_torque(tau)?)
    }
    fn scratch(&self) -> spacearm_model::Data {
        self.data()
    }
    #[inline]
    fn end_effector(&self, s: &mut spacearm_model::Data, q: &[f64]) -> Result<[f64; 3], SimError> {
        let p = Model::end_effector(self, s, q)?;
        Ok([p.x, p.y, 0.0])
    }

    /// Enough to take the largest inertia any joint can feel, J = Σ (I + m R²) over the moving
    /// bodies with R the distance from joint 1 (or the base centroid) to the tip, to `max_rate`
    /// within one period, to balance the Coriolis and centrifugal torques at that rate (at most
    /// 2 J ω²) and to hold the whole arm up against gravity (m g R).
    fn torque_bound(&self, dt: f64, max_rate: f64) -> f64 {
        let arm = self.arm();
        let mut reach = self.reach();
        let mut inertia = 0.0;
        if let (true, Some(base)) = (self.mount().is_free(), arm.base) {
            reach += base.b;
            inertia += base.inertia + base.mass * reach * reach;
        }
        for l in &arm.links {
            inertia += l.inertia + l.mass * reach * reach;
        }
        inertia * (max_rate / dt + 2.0 * max_rate * max_rate)
            + self.total_mass() * self.gravity() * reach
    }

    fn velocity_name(&self, i: usize) -> (String, &'static str) {
        match (self.base_dofs(), i) {
            (3, 0) => ("the base's velocity along x".into(), "m/s"),
            (3, 1) => ("the base's velocity along y".into(), "m/s"),
            (3, 2) => ("the base's rotation rate".into(), "rad/s"),
            (nb, _) => (format!("joint {}'s rate", i + 1 - nb), "rad/s"),
        }
    }

    #[inline]
    fn record_base(&self, q: Option<&[f64]>, rec: &mut Record) {
        let [x, y, angle] = match q {
            Some(q) => [q[0], q[1], q[2]],
            None => [0.0, -self.base_to_joint1(), 0.0],
        };
        rec.base_x.push(x);
        rec.base_y.push(y);
        rec.base_angle.push(angle);
    }

    fn released_state(&self, q: &[f64], qd: &[f64]) -> Vec<f64> {
        // The base centroid below joint 1 by b0, attitude 0, at rest.
        let mut x = vec![0.0, -self.base_to_joint1(), 0.0];
        x.extend_from_slice(q);
        x.extend([0.0; 3]);
        x.extend_from_slice(qd);
        x
    }
}

/// A spatial tree as a plant: its description (kept so that the same arm can be rebuilt on
/// another base or with another gravity), the compiled model and the end-effector frame.
#[derive(Debug, Clone)]
pub struct TreePlant {
    pub description: RobotDescription,
    pub model: spacearm_spatial::Model,
    /// The frame tracked as the end effector (the model's default unless chosen).
    pub frame: usize,
}

impl TreePlant {
    /// Compile `description` on `base`; the end effector is frame `frame`, or the model's default.
    pub fn new(
        description: RobotDescription,
        base: Base,
        frame: Option<&str>,
    ) -> Result<Self, SimError> {
        let model = spacearm_spatial::Model::new(&description, base)?;
        let frame = match frame {
            Some(name) => model.frame_id(name)?,
            None => model.end_effector(),
        };
        Ok(TreePlant {
            description,
            model,
            frame,
        })
    }

    /// The same arm on another base (ground to orbit, or a ground model with another g).
    pub fn rebased(&self, base: Base) -> Result<Self, SimError> {
        let name = &self.model.frames()[self.frame].name;
        TreePlant::new(self.description.clone(), base, Some(name))
    }

    /// Distance bound R from the root link's origin to any body's centre of mass or any frame,
    /// in every configuration: the sum of the joint offsets along the chain, plus the offset.
    pub fn reach(&self) -> f64 {
        let joints = self.model.joints();
        let mut chain = vec![0.0; joints.len()];
        for (i, j) in joints.iter().enumerate() {
            let up = j.parent.map_or(0.0, |p| chain[p]);
            chain[i] = up + j.placement.translation.norm();
        }
        let bodies = (0..joints.len()).map(|i| {
            let com = self.model.body_inertia(i).map_or(0.0, |b| b.com().norm());
            chain[i] + com
        });
        let frames = self
            .model
            .frames()
            .iter()
            .map(|f| f.parent.map_or(0.0, |p| chain[p]) + f.placement.translation.norm());
        bodies.chain(frames).fold(0.0, f64::max)
    }
}

impl Plant for TreePlant {
    type Ode<'m> = TreeOde<'m>;
    type OdeError = spacearm_spatial::SpatialError;
    type Scratch = spacearm_spatial::Data;

    fn nq(&self) -> usize {
        self.model.nq()
    }
    fn nv(&self) -> usize {
        self.model.nv()
    }
    fn n_joints(&self) -> usize {
        self.model.n_actuated()
    }
    fn joint_offsets(&self) -> (usize, usize) {
        let b = self.model.base_dofs();
        (self.model.nq() - self.model.n_actuated(), b)
    }
    fn is_free(&self) -> bool {
        self.model.base().is_free()
    }
    fn ode(&self) -> TreeOde<'_> {
        TreeOde::new(&self.model)
    }
    #[inline]
    fn hold(ode: &mut TreeOde<'_>, tau: &[f64]) -> Result<(), SimError> {
        Ok(ode.set_torque(tau)?)
    }
    fn scratch(&self) -> spacearm_spatial::Data {
        self.model.data()
    }
    #[inline]
    fn end_effector(
        &self,
        s: &mut spacearm_spatial::Data,
        q: &[f64],
    ) -> Result<[f64; 3], SimError> {
        let p = self.model.frame_placement(s, q, self.frame)?.translation;
        Ok([p.x, p.y, p.z])
    }

    /// As the planar bound: Σ (tr I_c + m R²) (ω/dt + 2ω²) + M g R, with R of [`TreePlant::reach`]
    /// (the trace bounds every principal moment).
    fn torque_bound(&self, dt: f64, max_rate: f64) -> f64 {
        let reach = self.reach();
        let inertia: f64 = (0..self.model.joints().len())
            .filter_map(|i| self.model.body_inertia(i))
            .map(|b| b.inertia_com().trace() + b.mass() * reach * reach)
            .sum();
        inertia * (max_rate / dt + 2.0 * max_rate * max_rate)
            + self.model.total_mass() * self.model.gravity() * reach
    }

    fn velocity_name(&self, i: usize) -> (String, &'static str) {
        const BASE: [&str; 6] = [
            "the base's velocity along its x",
            "the base's velocity along its y",
            "the base's velocity along its z",
            "the base's rotation rate about its x",
            "the base's rotation rate about its y",
            "the base's rotation rate about its z",
        ];
        let b = self.model.base_dofs();
        match BASE.get(i).filter(|_| i < b) {
            Some(name) => (name.to_string(), if i < 3 { "m/s" } else { "rad/s" }),
            None => (format!("joint {}'s rate", i + 1 - b), "rad/s"),
        }
    }

    #[inline]
    fn record_base(&self, q: Option<&[f64]>, rec: &mut Record) {
        let pose = match q {
            Some(q) => [q[0], q[1], q[2], q[3], q[4], q[5], q[6]],
            // The ground held the root link at the world origin, unrotated.
            None => [0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 1.0],
        };
        rec.base_x.push(pose[0]);
        rec.base_y.push(pose[1]);
        rec.base_z.push(pose[2]);
        rec.base_quat.push([pose[3], pose[4], pose[5], pose[6]]);
    }

    fn released_state(&self, q: &[f64], qd: &[f64]) -> Vec<f64> {
        let mut x = vec![0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 1.0];
        x.extend_from_slice(q);
        x.extend([0.0; 6]);
        x.extend_from_slice(qd);
        x
    }

    fn spatial(&self) -> bool {
        true
    }
}

/// The plant of a scenario: the planar arm or a spatial tree.
#[derive(Debug, Clone)]
pub enum PlantModel {
    Planar(Model),
    Spatial(Box<TreePlant>),
}

impl PlantModel {
    /// The planar model, if this is one.
    pub fn planar(&self) -> Option<&Model> {
        match self {
            PlantModel::Planar(m) => Some(m),
            PlantModel::Spatial(_) => None,
        }
    }

    /// The spatial tree, if this is one.
    pub fn tree(&self) -> Option<&TreePlant> {
        match self {
            PlantModel::Planar(_) => None,
            PlantModel::Spatial(t) => Some(t),
        }
    }

    pub fn is_free(&self) -> bool {
        match self {
            PlantModel::Planar(m) => m.mount().is_free(),
            PlantModel::Spatial(t) => t.model.base().is_free(),
        }
    }

    /// Gravity acting on the plant, m/s².
    pub fn gravity(&self) -> f64 {
        match self {
            PlantModel::Planar(m) => m.gravity(),
            PlantModel::Spatial(t) => t.model.gravity(),
        }
    }

    pub fn n_joints(&self) -> usize {
        match self {
            PlantModel::Planar(m) => m.n_joints(),
            PlantModel::Spatial(t) => t.model.n_actuated(),
        }
    }

    pub fn nq(&self) -> usize {
        match self {
            PlantModel::Planar(m) => m.nq(),
            PlantModel::Spatial(t) => t.model.nq(),
        }
    }

    /// Index of joint 1 in q and in v.
    pub fn joint_offsets(&self) -> (usize, usize) {
        match self {
            PlantModel::Planar(m) => Plant::joint_offsets(m),
            PlantModel::Spatial(t) => t.joint_offsets(),
        }
    }
}

//! A spatial tree (`spacearm-spatial`, from URDF) as a [`Robot`] and a [`Plant`], in
//! Pinocchio's conventions (z up; a free-flyer's q = `[x y z qx qy qz qw, q…]` and v =
//! `[v ω (base frame), q̇…]`).

use std::any::Any;
use std::sync::Arc;

use spacearm_spatial::{Base, Data, Force, RobotDescription, Transform, TreeOde};

use super::Job;
use super::{Mat, Plant, Points, Res, Robot, Sizes, Skeleton, State, Workspace, World, skeleton};
use crate::closed_loop::run_job;
use crate::error::SimError;
use crate::record::Record;

fn data(ws: &mut Workspace) -> Result<&mut Data, SimError> {
    ws.get::<Data>()
}

/// A spatial tree as a plant: its description (kept so that the same arm can be rebuilt on
/// another base or with another gravity), the compiled model and the end-effector frame.
#[derive(Debug, Clone)]
pub struct TreePlant {
    /// The tree as parsed (from URDF), before it was compiled on a base.
    pub description: RobotDescription,
    /// The compiled model: fixed or free-flyer base, gravity along −z (Pinocchio's
    /// conventions: free-flyer q = [x y z qx qy qz qw, q…], v = [v ω (base frame), q̇…]).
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

    fn ode(&self) -> TreeOde<'_> {
        TreeOde::new(&self.model)
    }
    #[inline]
    fn hold(ode: &mut TreeOde<'_>, tau: &[f64]) -> Res {
        Ok(ode.set_torque(tau)?)
    }
    fn scratch(&self) -> spacearm_spatial::Data {
        self.model.data()
    }
    #[inline]
    fn end_effector_position(&self, s: &mut spacearm_spatial::Data, q: &[f64]) -> Res<[f64; 3]> {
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
}

/// Names of a free-flyer's base coordinates, in q's order.
const FREE_FLYER_Q: [&str; 7] = ["x", "y", "z", "qx", "qy", "qz", "qw"];

impl Robot for TreePlant {
    fn sizes(&self) -> Sizes {
        let m = &self.model;
        Sizes {
            nq: m.nq(),
            nv: m.nv(),
            joints: m.n_actuated(),
            joint_q: m.nq() - m.n_actuated(),
            joint_v: m.base_dofs(),
        }
    }
    fn world(&self) -> World {
        World::Space
    }
    fn is_free(&self) -> bool {
        self.model.base().is_free()
    }
    fn gravity(&self) -> f64 {
        self.model.gravity()
    }
    /// The free-flyer's seven coordinates, then the joints by name in the model's order.
    fn coordinate_names(&self) -> Vec<String> {
        let m = &self.model;
        let base = if m.base().is_free() {
            &FREE_FLYER_Q[..]
        } else {
            &[]
        };
        let joints = m
            .joints()
            .iter()
            .filter(|j| j.parent.is_some() || !m.base().is_free())
            .map(|j| j.name.clone());
        base.iter()
            .map(|s| (*s).to_string())
            .chain(joints)
            .collect()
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
    fn frame_names(&self) -> Vec<String> {
        self.model.frames().iter().map(|f| f.name.clone()).collect()
    }
    fn frame_id(&self, name: &str) -> Res<usize> {
        Ok(self.model.frame_id(name)?)
    }
    fn end_effector(&self) -> usize {
        self.frame
    }
    fn neutral(&self) -> Vec<f64> {
        self.model.neutral()
    }
    fn workspace(&self) -> Workspace {
        Workspace::new(self.model.data())
    }

    fn mass_matrix(&self, ws: &mut Workspace, q: &[f64], out: &mut Mat) -> Res {
        out.copy_from(self.model.mass_matrix(data(ws)?, q)?);
        Ok(())
    }
    fn bias(&self, ws: &mut Workspace, q: &[f64], v: &[f64], out: &mut [f64]) -> Res {
        out.copy_from_slice(self.model.bias(data(ws)?, q, v)?.as_slice());
        Ok(())
    }
    fn gravity_vector(&self, ws: &mut Workspace, q: &[f64], out: &mut [f64]) -> Res {
        out.copy_from_slice(self.model.gravity_vector(data(ws)?, q)?.as_slice());
        Ok(())
    }
    /// g times the unit-gravity torques (gravity torques are linear in g).
    fn gravity_torques(&self, ws: &mut Workspace, q: &[f64], g: f64, out: &mut [f64]) -> Res {
        let unit = self.model.gravity_regressor(data(ws)?, q)?;
        for (o, u) in out.iter_mut().zip(unit.iter()) {
            *o = g * u;
        }
        Ok(())
    }
    fn forward_dynamics(&self, ws: &mut Workspace, s: State, tau: &[f64], out: &mut [f64]) -> Res {
        out.copy_from_slice(
            self.model
                .forward_dynamics(data(ws)?, s.0, s.1, tau)?
                .as_slice(),
        );
        Ok(())
    }
    fn inverse_dynamics(&self, ws: &mut Workspace, s: State, a: &[f64], out: &mut [f64]) -> Res {
        out.copy_from_slice(
            self.model
                .inverse_dynamics(data(ws)?, s.0, s.1, a)?
                .as_slice(),
        );
        Ok(())
    }
    fn frame_placement(&self, ws: &mut Workspace, q: &[f64], frame: usize) -> Res<Transform> {
        Ok(self.model.frame_placement(data(ws)?, q, frame)?)
    }
    fn frame_jacobian(&self, ws: &mut Workspace, q: &[f64], frame: usize, out: &mut Mat) -> Res {
        out.copy_from(self.model.frame_jacobian(data(ws)?, q, frame)?);
        Ok(())
    }
    fn generalized_jacobian(&self, ws: &mut Workspace, q: &[f64], f: usize, out: &mut Mat) -> Res {
        out.copy_from(self.model.generalized_jacobian(data(ws)?, q, f)?);
        Ok(())
    }
    fn kinetic_energy(&self, ws: &mut Workspace, q: &[f64], v: &[f64]) -> Res<f64> {
        Ok(self.model.kinetic_energy(data(ws)?, q, v)?)
    }
    fn potential_energy(&self, ws: &mut Workspace, q: &[f64]) -> Res<f64> {
        Ok(self.model.potential_energy(data(ws)?, q)?)
    }
    fn center_of_mass(&self, ws: &mut Workspace, q: &[f64]) -> Res<[f64; 3]> {
        let c = self.model.center_of_mass(data(ws)?, q)?;
        Ok([c.x, c.y, c.z])
    }
    fn momentum(&self, ws: &mut Workspace, q: &[f64], v: &[f64]) -> Res<Force> {
        Ok(self.model.momentum(data(ws)?, q, v)?)
    }
    /// The momentum in the base frame, about the base origin: the base rows of M v.
    fn base_momentum(&self, q: &[f64], h: &Force) -> Res<Vec<f64>> {
        if !self.model.base().is_free() {
            return Ok(Vec::new());
        }
        let r = spacearm_spatial::quaternion_matrix([q[3], q[4], q[5], q[6]]).ok_or_else(|| {
            SimError::Invalid {
                key: "initial".into(),
                reason: "the base quaternion is zero".into(),
            }
        })?;
        let placement = Transform::new(r, nalgebra::Vector3::new(q[0], q[1], q[2]));
        Ok(placement.act_inv_force(h).to_vector().as_slice().to_vec())
    }
    fn configuration_rate(&self, q: &[f64], v: &[f64], dq: &mut [f64]) -> Res {
        Ok(self.model.configuration_rate(q, v, dq)?)
    }
    fn normalize(&self, q: &mut [f64]) {
        self.model.normalize_configuration(q);
    }
    fn on_base(&self, base: Base) -> Result<Arc<dyn Robot>, SimError> {
        Ok(Arc::new(self.rebased(base)?))
    }
    fn description(&self) -> RobotDescription {
        self.description.clone()
    }
    fn skeleton(&self, base_body: bool) -> Option<Skeleton> {
        skeleton::tree_skeleton(self, base_body).map(|l| l.skeleton)
    }
    /// From the tree's forward kinematics at the recorded configuration.
    fn skeleton_points(&self, rec: &Record, rows: &[usize], base_body: bool) -> Res<Points> {
        let layout = skeleton::tree_skeleton(self, base_body).ok_or_else(|| SimError::Invalid {
            key: "record".into(),
            reason: "a base pose recorded for an arm on a fixed base".into(),
        })?;
        let model = &self.model;
        let mut d = model.data();
        let mut q = vec![0.0; model.nq()];
        let mut points = Vec::with_capacity(rows.len());
        for &k in rows {
            let joints_at = if base_body {
                q[..3].copy_from_slice(&[rec.base_x[k], rec.base_y[k], rec.base_z[k]]);
                q[3..7].copy_from_slice(&rec.base_quat[k]);
                7
            } else {
                0
            };
            for (qj, recorded) in q[joints_at..].iter_mut().zip(&rec.q) {
                *qj = recorded[k];
            }
            let ee = model.frame_placement(&mut d, &q, self.frame)?.translation;
            let placements = model.forward_kinematics(&mut d, &q)?;
            points.push(layout.points(placements, ee));
        }
        Ok(points)
    }
    fn simulate(&self, job: &Job) -> Res<Record> {
        run_job(self, job)
    }
    fn as_any(&self) -> &dyn Any {
        self
    }
}

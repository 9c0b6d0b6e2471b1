//! The paper's planar arm (`spacearm-planar`) as a [`Robot`] and a [`Plant`]: its fast kernel
//! behind the common interface, in the paper's conventions (the x–y plane, angles from +y,
//! gravity along −y, q = `[x0, y0, θ0, q…]` on a free base).

use std::any::Any;
use std::sync::Arc;

use nalgebra::{Matrix3, Vector3};
use spacearm_planar::{ArmOde, Data, Model, Mount};
use spacearm_spatial::{Base, Force, RobotDescription, Transform};

use super::Job;
use super::{Mat, Plant, Points, Res, Robot, Sizes, Skeleton, State, Workspace, World, skeleton};
use crate::closed_loop::run_job;
use crate::error::SimError;
use crate::record::Record;

/// The name of the planar arm's one frame.
pub const END_EFFECTOR: &str = "end_effector";

fn data(ws: &mut Workspace) -> Result<&mut Data, SimError> {
    ws.get::<Data>()
}

/// The end effector's absolute angle, rad from +y: the base's attitude and every joint.
fn tool_angle(model: &Model, q: &[f64]) -> f64 {
    let b = model.base_dofs();
    let base = if b == 3 { q[2] } else { 0.0 };
    base + q[b..].iter().sum::<f64>()
}

impl Plant for Model {
    type Ode<'m> = ArmOde<'m>;
    type OdeError = spacearm_planar::ModelError;
    type Scratch = Data;

    fn ode(&self) -> ArmOde<'_> {
        ArmOde::new(self)
    }
    #[inline]
    fn hold(ode: &mut ArmOde<'_>, tau: &[f64]) -> Res {
        Ok(ode.set_torque(tau)?)
    }
    fn scratch(&self) -> Data {
        self.data()
    }
    #[inline]
    fn end_effector_position(&self, s: &mut Data, q: &[f64]) -> Res<[f64; 3]> {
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

impl Robot for Model {
    fn sizes(&self) -> Sizes {
        let b = self.base_dofs();
        Sizes {
            nq: self.nq(),
            nv: self.nq(),
            joints: self.n_joints(),
            joint_q: b,
            joint_v: b,
        }
    }
    fn world(&self) -> World {
        World::Plane
    }
    fn is_free(&self) -> bool {
        self.mount().is_free()
    }
    fn gravity(&self) -> f64 {
        Model::gravity(self)
    }
    fn coordinate_names(&self) -> Vec<String> {
        let base = if self.mount().is_free() {
            &["x0", "y0", "theta0"][..]
        } else {
            &[]
        };
        base.iter()
            .map(|s| (*s).to_string())
            .chain((1..=self.n_joints()).map(|j| format!("q{j}")))
            .collect()
    }
    fn velocity_name(&self, i: usize) -> (String, &'static str) {
        match (self.base_dofs(), i) {
            (3, 0) => ("the base's velocity along x".into(), "m/s"),
            (3, 1) => ("the base's velocity along y".into(), "m/s"),
            (3, 2) => ("the base's rotation rate".into(), "rad/s"),
            (nb, _) => (format!("joint {}'s rate", i + 1 - nb), "rad/s"),
        }
    }
    fn frame_names(&self) -> Vec<String> {
        vec![END_EFFECTOR.into()]
    }
    fn frame_id(&self, name: &str) -> Res<usize> {
        if name == END_EFFECTOR {
            Ok(0)
        } else {
            Err(SimError::Invalid {
                key: format!("frame {name:?}"),
                reason: format!("a planar arm has one frame, \"{END_EFFECTOR}\""),
            })
        }
    }
    fn end_effector(&self) -> usize {
        0
    }
    fn neutral(&self) -> Vec<f64> {
        vec![0.0; self.nq()]
    }
    fn workspace(&self) -> Workspace {
        Workspace::new(self.data())
    }

    fn mass_matrix(&self, ws: &mut Workspace, q: &[f64], out: &mut Mat) -> Res {
        out.copy_from(Model::mass_matrix(self, data(ws)?, q)?);
        Ok(())
    }
    fn bias(&self, ws: &mut Workspace, q: &[f64], v: &[f64], out: &mut [f64]) -> Res {
        out.copy_from_slice(Model::bias(self, data(ws)?, q, v)?.as_slice());
        Ok(())
    }
    fn gravity_vector(&self, ws: &mut Workspace, q: &[f64], out: &mut [f64]) -> Res {
        out.copy_from_slice(Model::gravity_vector(self, data(ws)?, q)?.as_slice());
        Ok(())
    }
    fn gravity_torques(&self, ws: &mut Workspace, q: &[f64], g: f64, out: &mut [f64]) -> Res {
        Ok(self.gravity_into(data(ws)?, q, g, out)?)
    }
    fn forward_dynamics(&self, ws: &mut Workspace, s: State, tau: &[f64], out: &mut [f64]) -> Res {
        out.copy_from_slice(Model::forward_dynamics(self, data(ws)?, s.0, s.1, tau)?);
        Ok(())
    }
    fn inverse_dynamics(&self, ws: &mut Workspace, s: State, a: &[f64], out: &mut [f64]) -> Res {
        out.copy_from_slice(Model::inverse_dynamics(self, data(ws)?, s.0, s.1, a)?.as_slice());
        Ok(())
    }
    fn frame_placement(&self, ws: &mut Workspace, q: &[f64], frame: usize) -> Res<Transform> {
        check_frame(frame)?;
        let p = Model::end_effector(self, data(ws)?, q)?;
        let r = nalgebra::Rotation3::from_axis_angle(&Vector3::z_axis(), tool_angle(self, q));
        Ok(Transform::new(*r.matrix(), Vector3::new(p.x, p.y, 0.0)))
    }
    fn frame_jacobian(&self, ws: &mut Workspace, q: &[f64], frame: usize, out: &mut Mat) -> Res {
        check_frame(frame)?;
        let j = self.jacobian(data(ws)?, q)?;
        out.fill(0.0);
        out.rows_mut(0, 2).copy_from(j);
        // The tool turns with the base's attitude and every joint.
        let b = self.base_dofs();
        for c in b.saturating_sub(1)..self.nq() {
            out[(5, c)] = 1.0;
        }
        Ok(())
    }
    fn generalized_jacobian(&self, ws: &mut Workspace, q: &[f64], f: usize, out: &mut Mat) -> Res {
        check_frame(f)?;
        let d = data(ws)?;
        let js = Model::generalized_jacobian(self, d, q)?;
        out.fill(0.0);
        out.rows_mut(0, 2).copy_from(js);
        let n = self.n_joints();
        if !self.mount().is_free() {
            out.row_mut(5).fill(1.0);
            return Ok(());
        }
        // ω = θ̇0 + Σ q̇ with θ̇0 the base's reaction −(H_b⁻¹ H_bm q̇)₂ (M is left in `d`).
        let m = &d.mass_matrix;
        let hb = m.view((0, 0), (3, 3)).into_owned();
        let chol = hb.cholesky().ok_or(SimError::Invalid {
            key: "plant".into(),
            reason: "the base's inertia matrix is not positive definite".into(),
        })?;
        let reaction = chol.solve(&m.view((0, 3), (3, n)).into_owned());
        for c in 0..n {
            out[(5, c)] = 1.0 - reaction[(2, c)];
        }
        Ok(())
    }
    fn kinetic_energy(&self, ws: &mut Workspace, q: &[f64], v: &[f64]) -> Res<f64> {
        Ok(Model::kinetic_energy(self, data(ws)?, q, v)?)
    }
    fn potential_energy(&self, ws: &mut Workspace, q: &[f64]) -> Res<f64> {
        Ok(Model::potential_energy(self, data(ws)?, q)?)
    }
    fn center_of_mass(&self, ws: &mut Workspace, q: &[f64]) -> Res<[f64; 3]> {
        let c = Model::center_of_mass(self, data(ws)?, q)?;
        Ok([c.x, c.y, 0.0])
    }
    fn momentum(&self, ws: &mut Workspace, q: &[f64], v: &[f64]) -> Res<Force> {
        let d = data(ws)?;
        let p = self.linear_momentum(d, q, v)?;
        let l = self.angular_momentum(d, q, v)?;
        Ok(Force::new(
            Vector3::new(p.x, p.y, 0.0),
            Vector3::new(0.0, 0.0, l),
        ))
    }
    /// The base rows of M: [P; L_O − c₀ × P] (the angle's about the base centroid c₀).
    fn base_momentum(&self, q: &[f64], h: &Force) -> Res<Vec<f64>> {
        if !self.mount().is_free() {
            return Ok(Vec::new());
        }
        let (p, l) = (h.linear, h.angular.z);
        Ok(vec![p.x, p.y, l - (q[0] * p.y - q[1] * p.x)])
    }
    fn configuration_rate(&self, _q: &[f64], v: &[f64], dq: &mut [f64]) -> Res {
        dq.copy_from_slice(v);
        Ok(())
    }
    fn normalize(&self, _q: &mut [f64]) {}
    fn on_base(&self, base: Base) -> Result<Arc<dyn Robot>, SimError> {
        let mount = match base {
            Base::Fixed { g } => Mount::Fixed { g },
            Base::FreeFlyer { g: 0.0 } => Mount::FreeFloating,
            Base::FreeFlyer { g } => {
                return Err(SimError::Invalid {
                    key: "plant.g".into(),
                    reason: format!(
                        "got {g:?}, but the planar arm's free-floating base is in orbit (no gravity)"
                    ),
                });
            }
        };
        Ok(Arc::new(self.remount(mount)?))
    }
    fn description(&self) -> RobotDescription {
        planar_description(self)
    }
    fn skeleton(&self, base_body: bool) -> Option<Skeleton> {
        skeleton::planar_skeleton(self, base_body)
    }
    fn skeleton_points(&self, rec: &Record, rows: &[usize], base_body: bool) -> Res<Points> {
        Ok(rows
            .iter()
            .map(|&k| {
                let base = base_body.then(|| [rec.base_x[k], rec.base_y[k], rec.base_angle[k]]);
                let q: Vec<f64> = rec.q.iter().map(|qj| qj[k]).collect();
                skeleton::planar_points(self, &q, base)
            })
            .collect())
    }
    fn simulate(&self, job: &Job) -> Res<Record> {
        run_job(self, job)
    }
    fn as_any(&self) -> &dyn Any {
        self
    }
}

fn check_frame(frame: usize) -> Res {
    if frame == 0 {
        Ok(())
    } else {
        Err(SimError::Invalid {
            key: "frame".into(),
            reason: format!("frame {frame}: a planar arm has one frame, 0 (\"{END_EFFECTOR}\")"),
        })
    }
}

/// The planar arm as a tree for the spatial engine, in its world (z up): the arm's plane is
/// x–z (planar x → x, planar y → z), its counter-clockwise angles are rotations about −y, and
/// a free base is the root link (the base body, centroid at its origin) with joint 1 b0 above
/// it; on a fixed base joint 1 is at the world origin. Inertias out of the plane are those of a
/// thin plate in it (half the in-plane moment about each in-plane axis), which planar motion
/// never excites.
pub fn planar_description(model: &Model) -> RobotDescription {
    use spacearm_spatial::{Inertial, JointType};
    let arm = model.arm();
    let plate = |m: f64, i: f64, along: f64| Inertial {
        origin: Transform::new(Matrix3::identity(), Vector3::new(0.0, 0.0, along)),
        mass: m,
        // (ixx, ixy, ixz, iyy, iyz, izz): the in-plane moment about y.
        inertia: [i / 2.0, 0.0, 0.0, i, 0.0, i / 2.0],
        line: 0,
    };
    let at = |z: f64| Transform::new(Matrix3::identity(), Vector3::new(0.0, 0.0, z));
    let mut d = RobotDescription::new("planar", "planar_arm");
    let base = arm.base.filter(|_| model.mount().is_free());
    d.link("base", base.map(|b| plate(b.mass, b.inertia, 0.0)));
    let mut parent = "base".to_string();
    let mut offset = base.map_or(0.0, |b| b.b);
    for (k, l) in arm.links.iter().enumerate() {
        let name = format!("link{}", k + 1);
        d.link(&name, Some(plate(l.mass, l.inertia, l.a)));
        let joint = format!("joint{}", k + 1);
        let axis = -Vector3::y();
        d.joint(
            &joint,
            JointType::Continuous,
            &parent,
            &name,
            at(offset),
            axis,
        );
        parent = name;
        offset = l.length();
    }
    d.link(END_EFFECTOR, None);
    let axis = Vector3::z();
    d.joint(
        "tool",
        JointType::Fixed,
        &parent,
        END_EFFECTOR,
        at(offset),
        axis,
    );
    d
}

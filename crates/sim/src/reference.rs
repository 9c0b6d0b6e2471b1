//! Joint references from a task-space path: closed-form IK with q̇_d = J⁻¹ẋ_d, or, on a
//! free-floating base, resolved rates through the generalized Jacobian.
//!
//! The task frame is anchored at joint 1's starting position, with axes along the base's
//! starting attitude; for a fixed base it is the world frame.

use nalgebra::{DVector, Matrix2, Vector2, Vector3};
use spacearm_integrate::{OdeSystem, Rk4};
use spacearm_planar::{Data, Elbow, Model, ModelError, two_link_ik, two_link_joint_rates};

use crate::error::{Input, SimError};
use crate::trajectory::Trajectory;

/// How desired joint motion is derived from the task-space path.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum IkMode {
    /// The paper's reading: joint references as if the base stayed where it started. On a free
    /// base the end effector follows the path relative to the (drifting) base, not the world.
    #[default]
    BaseFrame,
    /// Resolved rates q̇_d = J*⁻¹ ẋ_d with the generalized Jacobian, integrated along the
    /// zero-momentum motion the base would make under perfect joint tracking, so the end
    /// effector follows the path in the inertial frame while the base drifts. With a release,
    /// the ground's IK until it and these rates after it, with the momentum the arm has then
    /// (see [`release_joint_reference`]).
    GeneralizedJacobian,
}

spacearm_planar::keyword_serde!(IkMode {
    BaseFrame = "base-frame",
    GeneralizedJacobian = "generalized-jacobian"
});

impl IkMode {
    /// The keyword in scenario files (`ik.mode`).
    pub fn name(self) -> &'static str {
        match self {
            IkMode::BaseFrame => "base-frame",
            IkMode::GeneralizedJacobian => "generalized-jacobian",
        }
    }
}

/// Gain of the closed-loop IK correction K (x_d − x̂) in the resolved-rate integration, 1/s.
/// It only removes the integration drift of the reference itself; 20/s is far above the path's
/// bandwidth (0.63 rad/s for the paper's circle) and far below the 1/dt = 100/s stability edge.
pub const CLIK_GAIN: f64 = 20.0;

/// Desired joint motion at every control instant (one value per joint), and the desired end
/// effector in the world.
#[derive(Debug, Clone, PartialEq)]
pub struct JointReference {
    /// Sample times, s: 0, dt, 2·dt, …
    pub t: Vec<f64>,
    /// Desired joint positions `q[sample][joint]`, rad (m for a prismatic joint).
    pub q: Vec<Vec<f64>>,
    /// Desired joint rates `qd[sample][joint]`, rad/s.
    pub qd: Vec<Vec<f64>>,
    /// Desired joint accelerations (for computed torque): exact for a joint-space path; for a
    /// task-space path, differences of `qd` over the grid (see [`rate_differences`]).
    pub qdd: Vec<Vec<f64>>,
    /// Desired end-effector position, world frame (z = 0 for the planar arm).
    pub x_world: Vec<Vector3<f64>>,
    /// Joint 1's starting position and the base's starting attitude (the planar task frame;
    /// zero for a spatial tree, whose task frame is the world).
    pub anchor: Vector2<f64>,
    /// The base's starting attitude θ0, rad (see `anchor`).
    pub anchor_angle: f64,
}

impl JointReference {
    /// An empty reference with room for `samples` samples, in the task frame anchored at
    /// `anchor` with attitude `anchor_angle`.
    pub fn with_capacity(samples: usize, anchor: Vector2<f64>, anchor_angle: f64) -> Self {
        JointReference {
            t: Vec::with_capacity(samples),
            q: Vec::with_capacity(samples),
            qd: Vec::with_capacity(samples),
            qdd: Vec::new(),
            x_world: Vec::with_capacity(samples),
            anchor,
            anchor_angle,
        }
    }
}

/// A planar point in the world as a 3-vector (z = 0).
fn lift(p: Vector2<f64>) -> Vector3<f64> {
    Vector3::new(p.x, p.y, 0.0)
}

fn rot(a: f64) -> Matrix2<f64> {
    let (s, c) = a.sin_cos();
    Matrix2::new(c, -s, s, c)
}

fn at_time(t: f64, e: ModelError) -> SimError {
    SimError::Input {
        input: Input::Path,
        reason: format!("at t = {t:?} s: {e}"),
    }
}

/// Joint 1's world position for base pose (x0, y0, θ0): the base centroid plus b0 along the
/// base's +y axis. On a fixed base, the origin.
pub fn joint1_position(model: &Model, base: [f64; 3]) -> Vector2<f64> {
    if model.mount().is_free() {
        let b0 = model.base_to_joint1();
        Vector2::new(base[0] - b0 * base[2].sin(), base[1] + b0 * base[2].cos())
    } else {
        Vector2::zeros()
    }
}

/// Build the reference at t_k = k·dt, k = 0..=steps. `base0` is the free base's starting pose
/// (ignored on a fixed base). The model must have two links.
pub fn joint_reference(
    model: &Model,
    path: &Trajectory,
    mode: IkMode,
    elbow: Elbow,
    base0: [f64; 3],
    dt: f64,
    steps: usize,
) -> Result<JointReference, SimError> {
    let links = &model.arm().links;
    if links.len() != 2 {
        return Err(SimError::Model(ModelError::IkNeedsTwoLinks {
            links: links.len(),
        }));
    }
    let (l1, l2) = (links[0].length(), links[1].length());
    let free = model.mount().is_free();
    let anchor = joint1_position(model, base0);
    let anchor_angle = if free { base0[2] } else { 0.0 };
    let r = rot(anchor_angle);
    let mut out = JointReference::with_capacity(steps + 1, anchor, anchor_angle);
    if mode == IkMode::BaseFrame || !free {
        for t in (0..=steps).map(|k| k as f64 * dt) {
            let p = path.sample(t);
            let mut q = two_link_ik(l1, l2, p.p, elbow).map_err(|e| at_time(t, e))?;
            // IK returns angles in (−π, π]; keep the reference continuous across ±π.
            if let Some(prev) = out.q.last() {
                for (a, b) in q.iter_mut().zip(prev) {
                    *a += std::f64::consts::TAU * ((b - *a) / std::f64::consts::TAU).round();
                }
            }
            let qd = two_link_joint_rates(l1, l2, q, p.v).map_err(|e| at_time(t, e))?;
            out.t.push(t);
            out.q.push(q.to_vec());
            out.qd.push(vec![qd.x, qd.y]);
            out.x_world.push(lift(anchor + r * p.p));
        }
        out.qdd = rate_differences(&out.t, &out.qd);
        return Ok(out);
    }

    // Resolved rates on the predicted zero-momentum motion; state (x0, y0, θ0, q1, q2).
    let p0 = path.sample(0.0);
    let q0 = two_link_ik(l1, l2, p0.p, elbow).map_err(|e| at_time(0.0, e))?;
    let s = vec![base0[0], base0[1], base0[2], q0[0], q0[1]];
    let mut rates = ResolvedRates {
        model,
        data: model.data(),
        path,
        anchor,
        r,
        momentum: None,
        joint_rates: [0.0; 2],
    };
    resolve(&mut rates, s, (dt, 0, steps), &mut out)?;
    out.qdd = rate_differences(&out.t, &out.qd);
    Ok(out)
}

/// q̈ from the rates of a reference sampled on a grid: central differences inside, one-sided at
/// the ends (second-order accurate inside: the reference's own q̇ is only known at the samples
/// for a task-space path). A jump in the rates (a release) shows as a spike over one sample.
pub fn rate_differences(t: &[f64], qd: &[Vec<f64>]) -> Vec<Vec<f64>> {
    let n = t.len();
    (0..n)
        .map(|k| {
            if n < 2 {
                return vec![0.0; qd[k].len()];
            }
            let (a, b) = (k.saturating_sub(1), (k + 1).min(n - 1));
            let h = t[b] - t[a];
            qd[b]
                .iter()
                .zip(&qd[a])
                .map(|(y1, y0)| (y1 - y0) / h)
                .collect()
        })
        .collect()
}

/// Integrate the resolved rates from state `s` at sample `k0` to sample `steps`, recording
/// every sample into `out`.
fn resolve(
    rates: &mut ResolvedRates<'_>,
    mut s: Vec<f64>,
    (dt, k0, steps): (f64, usize, usize),
    out: &mut JointReference,
) -> Result<(), SimError> {
    let mut rk = Rk4::new(&s);
    let mut ds = s.clone();
    for k in k0..=steps {
        let t = k as f64 * dt;
        // Joint rates at the sample itself, for the controller's q̇_d.
        rates.derivative(t, &s, &mut ds)?;
        out.t.push(t);
        out.q.push(vec![s[3], s[4]]);
        out.qd.push(rates.joint_rates.to_vec());
        out.x_world
            .push(lift(rates.anchor + rates.r * rates.path.sample(t).p));
        if k < steps {
            // Four substeps per control period keep the reference's own error far below
            // the tracking errors it is compared with.
            rk.integrate(rates, t, &mut s, t + dt, 4)?;
        }
    }
    Ok(())
}

/// The references of the 2-link arm bolted to the ground (`ground`) and released into orbit
/// (`orbit`, the same arm free-floating) at sample `at_step`: the ground's closed-form IK up
/// to the release, then resolved rates through J* of the arm in orbit from the references'
/// own state at the release — base at rest, its centroid below joint 1 as the release puts
/// it, joints at their reference angles and rates — carrying the momentum those rates give
/// the system (see `ResolvedRates::momentum`).
pub fn release_joint_reference(
    (ground, orbit): (&Model, &Model),
    path: &Trajectory,
    elbow: Elbow,
    (dt, steps, at_step): (f64, usize, usize),
) -> Result<JointReference, SimError> {
    let mut out = joint_reference(
        ground,
        path,
        IkMode::BaseFrame,
        elbow,
        [0.0; 3],
        dt,
        at_step,
    )?;
    let (q, qd) = (out.q.pop().expect("sample"), out.qd.pop().expect("sample"));
    out.t.pop();
    out.x_world.pop();
    let s = vec![0.0, -orbit.base_to_joint1(), 0.0, q[0], q[1]];
    let v = [0.0, 0.0, 0.0, qd[0], qd[1]];
    let mut d = orbit.data();
    let linear = orbit.linear_momentum(&mut d, &s, &v)?;
    let angular = orbit.angular_momentum(&mut d, &s, &v)?;
    let mut rates = ResolvedRates {
        model: orbit,
        data: orbit.data(),
        path,
        anchor: Vector2::zeros(),
        r: Matrix2::identity(),
        momentum: Some((linear, angular)),
        joint_rates: [0.0; 2],
    };
    resolve(&mut rates, s, (dt, at_step, steps), &mut out)?;
    // The release sample keeps the ground's rates (those the arm has when it is let go).
    out.qd[at_step] = qd;
    out.qdd = rate_differences(&out.t, &out.qd);
    Ok(out)
}

/// ṡ for the predicted free-floating motion: q̇_m = J*⁻¹(ẋ_d + K(x_d − x̂)), q̇_b = −H_b⁻¹H_bm q̇_m.
struct ResolvedRates<'a> {
    model: &'a Model,
    data: Data,
    path: &'a Trajectory,
    anchor: Vector2<f64>,
    r: Matrix2<f64>,
    /// The system's linear momentum and angular momentum about the world origin, when not
    /// zero (an arm released while it moves); both conserved. The base rows of M give the
    /// generalized momentum [P; L_O − c₀ × P] (the angle's about the base centroid c₀), so the
    /// base drifts by H_b⁻¹ of it, and the end effector by J_b H_b⁻¹ of it, which the CLIK
    /// takes out of the commanded velocity.
    momentum: Option<(Vector2<f64>, f64)>,
    joint_rates: [f64; 2],
}

impl OdeSystem<Vec<f64>> for ResolvedRates<'_> {
    type Error = SimError;

    fn derivative(&mut self, t: f64, s: &Vec<f64>, ds: &mut Vec<f64>) -> Result<(), SimError> {
        let m = self.model;
        let p = self.path.sample(t);
        let x_d = self.anchor + self.r * p.p;
        let v_d = self.r * p.v;
        let x = m.end_effector(&mut self.data, s)?;
        let jstar = m.generalized_jacobian(&mut self.data, s)?;
        let js = Matrix2::new(jstar[(0, 0)], jstar[(0, 1)], jstar[(1, 0)], jstar[(1, 1)]);
        let mut cmd = v_d + (x_d - x) * CLIK_GAIN;
        let det = js.determinant();
        if det.abs() < 1e-9 {
            return Err(at_time(
                t,
                ModelError::SingularJacobian { determinant: det },
            ));
        }
        let mm = m.mass_matrix(&mut self.data, s)?;
        let hbm = mm.view((0, 3), (3, 2)).into_owned();
        let hb = mm
            .view((0, 0), (3, 3))
            .into_owned()
            .cholesky()
            .ok_or_else(|| {
                at_time(
                    t,
                    ModelError::NotPositiveDefinite {
                        pivot: 0,
                        value: f64::NAN,
                    },
                )
            })?;
        let drift = match self.momentum {
            None => None,
            Some((p, l)) => {
                let pb = DVector::from_column_slice(&[p.x, p.y, l - (s[0] * p.y - s[1] * p.x)]);
                let v0 = hb.solve(&pb);
                let j = m.jacobian(&mut self.data, s)?;
                let jb = j.view((0, 0), (2, 3)) * &v0;
                cmd -= Vector2::new(jb[0], jb[1]);
                Some(v0)
            }
        };
        let qm = js.try_inverse().expect("determinant checked") * cmd;
        // The base's reaction to the joints (and, with momentum, its drift).
        let qb = hb.solve(&(hbm * qm));
        let qb: DVector<f64> = match drift {
            None => -qb,
            Some(v0) => v0 - qb,
        };
        ds[..3].copy_from_slice(qb.as_slice());
        ds[3] = qm.x;
        ds[4] = qm.y;
        self.joint_rates = [qm.x, qm.y];
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use spacearm_planar::{Arm, Mount};

    /// Whatever the state, the resolved rates with momentum (P, L_O) keep it: the base rates
    /// they give, with the joint rates, carry linear momentum P and angular momentum L_O about
    /// the world origin (checked against the model's own momenta, at displaced, turned bases).
    #[test]
    fn resolved_rates_keep_the_momentum_given() {
        let model = Model::new(Arm::paper_table4(), Mount::FreeFloating).unwrap();
        let path = Trajectory::paper_circle();
        let (p, l) = (Vector2::new(0.8, -0.3), 0.45);
        let mut rates = ResolvedRates {
            model: &model,
            data: model.data(),
            path: &path,
            anchor: Vector2::zeros(),
            r: Matrix2::identity(),
            momentum: Some((p, l)),
            joint_rates: [0.0; 2],
        };
        for s in [
            vec![0.0, -0.5, 0.0, 0.3, 1.2],
            vec![0.4, -0.9, 0.7, -0.6, 1.9],
        ] {
            let mut ds = vec![0.0; 5];
            rates.derivative(0.3, &s, &mut ds).unwrap();
            let mut d = model.data();
            let got_p = model.linear_momentum(&mut d, &s, &ds).unwrap();
            let got_l = model.angular_momentum(&mut d, &s, &ds).unwrap();
            assert!((got_p - p).norm() < 1e-12, "{got_p} against {p}");
            assert!((got_l - l).abs() < 1e-12, "{got_l} against {l}");
        }
    }
}

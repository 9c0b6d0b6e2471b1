//! Task-space references for any robot: end-effector paths in its world and their inverse
//! kinematics by damped least squares (position task, or position and a held orientation;
//! posture in the nullspace) on a fixed base, or through the generalized Jacobian on a
//! free-floating base. One algorithm for every arm: a tree's task is 3D (rows x, y, z and, held,
//! the three rotations), the planar arm's is its plane's (x, y and, held, the rotation about z).
//! (The paper's 2-link arm also has its closed form, [`crate::reference`].)
//!
//! Both are closed-loop IK (CLIK) integrations of the joint rates
//! q̇ = J⁺_λ (ẋ_d + K (x_d − x(q))) + (I − J⁺_λ J) k_p (q_posture − q), with
//! J⁺_λ = Jᵀ (J Jᵀ + λ² I)⁻¹ the damped pseudo-inverse of the k × n task Jacobian. On a free
//! base J is the task part of J* and the base follows the zero-momentum reaction
//! v_b = −H_b⁻¹ H_bm q̇ (a base starting at rest keeps zero momentum under perfect joint
//! tracking), so the end effector follows the path in the inertial frame while the base drifts.

use nalgebra::{Cholesky, DMatrix, DVector, Dyn, Matrix3, Vector3};
use spacearm_integrate::{OdeSystem, Rk4};
use spacearm_spatial::Force;

use crate::error::{Input, SimError};
use crate::plant::{Robot, Workspace, World};
use crate::reference::{CLIK_GAIN, JointReference};
use crate::trajectory::Trajectory;

type V3 = Vector3<f64>;

/// A desired end-effector path in the world, with its velocity.
#[derive(Debug, Clone, PartialEq)]
pub enum Path3 {
    /// A planar path (a circle, a CSV of t, x, y) drawn in a plane of the world:
    /// p = origin + p₂.x u + p₂.y w, with u, w orthonormal axes of the plane.
    InPlane {
        /// The path in the plane's coordinates (p₂.x along `u`, p₂.y along `w`), m.
        path: Trajectory,
        /// Where the plane's coordinates are zero, world frame, m.
        origin: V3,
        /// The plane's first axis (unit).
        u: V3,
        /// The plane's second axis (unit, orthogonal to `u`).
        w: V3,
    },
    /// Rest-to-rest straight move with the quintic time law s(τ) = 10τ³ − 15τ⁴ + 6τ⁵.
    PointToPoint {
        /// Start point, world frame, m.
        from: V3,
        /// End point, world frame, m.
        to: V3,
        /// When the move begins, s.
        start: f64,
        /// How long it lasts, s.
        duration: f64,
    },
}

impl Path3 {
    /// Position and velocity at time t.
    pub fn sample(&self, t: f64) -> (V3, V3) {
        match self {
            Path3::InPlane { path, origin, u, w } => {
                let p = path.sample(t);
                (origin + u * p.p.x + w * p.p.y, u * p.v.x + w * p.v.y)
            }
            Path3::PointToPoint {
                from,
                to,
                start,
                duration,
            } => {
                let tau = (t - start) / duration;
                let (s, rate) = crate::trajectory::quintic(tau, *duration);
                // At rest outside the move (the rate's formula gives 0 at both ends anyway).
                let ds = if (0.0..1.0).contains(&tau.clamp(0.0, 1.0)) && t >= *start {
                    rate
                } else {
                    0.0
                };
                (from + (to - from) * s, (to - from) * ds)
            }
        }
    }
}

/// In-plane axes (u, w) of the plane with unit normal `n`: u is world x projected onto the plane
/// (world y when n is nearly along x), w = n × u; for n = z they are x and y, so a circle with
/// the default normal runs counter-clockwise seen from above, as the planar one does in its plane.
pub fn plane_axes(n: &V3) -> Option<(V3, V3, V3)> {
    let norm = n.norm();
    if !(norm.is_finite() && norm > 1e-9) {
        return None;
    }
    let n = n / norm;
    let seed = if n.x.abs() < 0.9 { V3::x() } else { V3::y() };
    let u = (seed - n * n.dot(&seed)).normalize();
    Some((n, u, n.cross(&u)))
}

/// The IK's settings (scenario keys `ik.damping`, `ik.posture`, `ik.posture_gain`).
#[derive(Debug, Clone, PartialEq)]
pub struct DlsSettings {
    /// λ of J⁺_λ, m.
    pub damping: f64,
    /// Joint angles the nullspace pulls towards, and the IK's starting guess, rad.
    pub posture: Vec<f64>,
    /// k_p of the nullspace pull, 1/s.
    pub posture_gain: f64,
    /// Hold the end-effector frame's orientation at its start (a 6-row task: position and the
    /// rotation error log(R₀ Rᵀ)), rather than leave it free (the 3-row position task).
    pub hold_orientation: bool,
}

/// Newton iterations of the start solve; residual it must reach, m.
const START_ITERATIONS: usize = 500;
const START_TOLERANCE: f64 = 1e-9;

/// The damped least-squares step Δq = J⁺_λ c + (I − J⁺_λ J) z for a 3 × n position Jacobian.
fn dls_step(j: &DMatrix<f64>, c: &V3, z: &DVector<f64>, damping: f64) -> Option<DVector<f64>> {
    let a: Matrix3<f64> = Matrix3::from_fn(|r, k| j.row(r).dot(&j.row(k)))
        + Matrix3::identity() * (damping * damping);
    let chol = a.cholesky()?;
    let jz = V3::from_fn(|r, _| j.row(r).dot(&z.transpose()));
    let y = chol.solve(&(c - jz));
    let mut dq = z.clone();
    for r in 0..3 {
        dq.axpy(y[r], &j.row(r).transpose(), 1.0);
    }
    Some(dq)
}

/// The damped least-squares step for a k × n task Jacobian (k = 6: position and orientation).
fn dls_step_k(
    j: &DMatrix<f64>,
    c: &DVector<f64>,
    z: &DVector<f64>,
    damping: f64,
) -> Option<DVector<f64>> {
    let k = j.nrows();
    let a = j * j.transpose() + DMatrix::identity(k, k) * (damping * damping);
    let y = a.cholesky()?.solve(&(c - j * z));
    Some(z + j.transpose() * y)
}

/// The rotation (world axes, rad) that takes the frame's orientation `r` to `held`: the
/// orientation part of the 6-row task, log(R₀ Rᵀ).
fn orientation_error(held: &Matrix3<f64>, r: &Matrix3<f64>) -> V3 {
    nalgebra::Rotation3::from_matrix_unchecked(held * r.transpose()).scaled_axis()
}

/// The 6-row task of a held orientation: the commanded linear velocity `c` above the CLIK pull
/// towards `held` (the desired angular velocity is zero).
fn held_task(c: &V3, (held, r): (&Matrix3<f64>, &Matrix3<f64>)) -> DVector<f64> {
    let w = orientation_error(held, r) * CLIK_GAIN;
    DVector::from_column_slice(&[c.x, c.y, c.z, w.x, w.y, w.z])
}

/// The damped least-squares rates for the task rows `j` (the position rows, and the rotation
/// rows with a held orientation) and the commanded linear velocity `c` (world, 3D).
fn task_step(
    (j, world): (&DMatrix<f64>, World),
    c: &V3,
    (held, r): (Option<&Matrix3<f64>>, &Matrix3<f64>),
    z: &DVector<f64>,
    damping: f64,
) -> Option<DVector<f64>> {
    let (pos, rot) = world.task_rows();
    match (held, world) {
        // The 3-row position task of a tree, on the stack.
        (None, World::Space) => dls_step(j, c, z, damping),
        (Some(held), World::Space) => dls_step_k(j, &held_task(c, (held, r)), z, damping),
        (held, World::Plane) => {
            let mut task: Vec<f64> = pos.iter().map(|&i| c[i]).collect();
            if let Some(held) = held {
                let w = orientation_error(held, r) * CLIK_GAIN;
                task.extend(rot.iter().map(|&i| w[i - 3]));
            }
            dls_step_k(j, &DVector::from_vec(task), z, damping)
        }
    }
}

fn at_time(t: f64, reason: impl std::fmt::Display) -> SimError {
    SimError::Input {
        input: Input::Path,
        reason: format!("at t = {t:?} s: {reason}"),
    }
}

/// The task's rows of a 6 × nv Jacobian, joint columns from `first`: the position rows of the
/// robot's world, and its rotation rows too when the orientation is `held`.
fn task_rows(
    j: &DMatrix<f64>,
    world: World,
    (first, n): (usize, usize),
    held: bool,
) -> DMatrix<f64> {
    match world {
        // Rows 0–2 (the origin's velocity), and 3–5 (the angular velocity) when held.
        World::Space => j
            .view((0, first), (if held { 6 } else { 3 }, n))
            .into_owned(),
        World::Plane => {
            let (pos, rot) = world.task_rows();
            let rows: Vec<usize> = pos
                .iter()
                .chain(if held { rot } else { &[] })
                .copied()
                .collect();
            DMatrix::from_fn(rows.len(), n, |r, c| j[(rows[r], first + c)])
        }
    }
}

/// The same arm bolted at its root with no gravity: what the IK reads its kinematics from.
pub fn kinematic_model(robot: &dyn Robot) -> Result<std::sync::Arc<dyn Robot>, SimError> {
    robot.on_base(spacearm_spatial::Base::Fixed { g: 0.0 })
}

/// The joint configuration that puts the end-effector frame at `target` (base at its neutral
/// pose), from the posture by damped Newton steps; an error when out of reach.
pub fn solve_start(
    fixed: &dyn Robot,
    frame: usize,
    target: &V3,
    s: &DlsSettings,
) -> Result<Vec<f64>, SimError> {
    let mut ws = fixed.workspace();
    let world = fixed.world();
    let mut q = DVector::from_column_slice(&s.posture);
    let n = q.len();
    let nv = fixed.sizes().nv;
    let zero = DVector::zeros(n);
    let mut full = DMatrix::zeros(6, nv);
    let mut residual = f64::INFINITY;
    for _ in 0..START_ITERATIONS {
        let x = fixed
            .frame_placement(&mut ws, q.as_slice(), frame)?
            .translation;
        let e = target - x;
        residual = e.norm();
        if residual < START_TOLERANCE {
            return Ok(q.as_slice().to_vec());
        }
        fixed.frame_jacobian(&mut ws, q.as_slice(), frame, &mut full)?;
        let j = task_rows(&full, world, (0, n), false);
        let dq = task_step(
            (&j, world),
            &e,
            (None, &Matrix3::identity()),
            &zero,
            s.damping,
        )
        .ok_or_else(|| at_time(0.0, "the IK's damped system is singular"))?;
        q += dq;
    }
    Err(at_time(
        0.0,
        format!(
            "the path starts at ({:.4}, {:.4}, {:.4}) m, which the end effector cannot reach from \
             ik.posture (closest {residual:.3e} m away); move the path or change ik.posture",
            target.x, target.y, target.z
        ),
    ))
}

/// CLIK of a fixed base (or a free base read in its starting frame): state q (n).
struct FixedRates<'a> {
    robot: &'a dyn Robot,
    ws: Workspace,
    jacobian: DMatrix<f64>,
    frame: usize,
    path: &'a Path3,
    s: &'a DlsSettings,
    /// The orientation held (world), when [`DlsSettings::hold_orientation`].
    held: Option<Matrix3<f64>>,
    rates: Vec<f64>,
}

impl OdeSystem<Vec<f64>> for FixedRates<'_> {
    type Error = SimError;

    fn derivative(&mut self, t: f64, q: &Vec<f64>, dq: &mut Vec<f64>) -> Result<(), SimError> {
        let (xd, vd) = self.path.sample(t);
        let placement = self.robot.frame_placement(&mut self.ws, q, self.frame)?;
        let (x, rot) = (placement.translation, placement.rotation);
        let n = q.len();
        let world = self.robot.world();
        self.robot
            .frame_jacobian(&mut self.ws, q, self.frame, &mut self.jacobian)?;
        let j = task_rows(&self.jacobian, world, (0, n), self.held.is_some());
        let z = DVector::from_fn(n, |i, _| self.s.posture_gain * (self.s.posture[i] - q[i]));
        let c = vd + (xd - x) * CLIK_GAIN;
        let r = task_step(
            (&j, world),
            &c,
            (self.held.as_ref(), &rot),
            &z,
            self.s.damping,
        )
        .ok_or_else(|| at_time(t, "the IK's damped system is singular"))?;
        dq.copy_from_slice(r.as_slice());
        self.rates.copy_from_slice(r.as_slice());
        Ok(())
    }
}

/// CLIK through the generalized Jacobian: state q (nq) of the free robot, base included.
struct FreeRates<'a> {
    robot: &'a dyn Robot,
    ws: Workspace,
    frame: usize,
    path: &'a Path3,
    s: &'a DlsSettings,
    /// The system's spatial momentum about the world origin, world axes, when it is not zero
    /// (an arm released into orbit while it moves); conserved, so the base carries it.
    momentum: Option<Force>,
    /// The orientation held (world), when [`DlsSettings::hold_orientation`] (zero momentum only).
    held: Option<Matrix3<f64>>,
    /// Scratch: J* (6 × n), J (6 × nv), M (nv × nv).
    jstar: DMatrix<f64>,
    jacobian: DMatrix<f64>,
    mass: DMatrix<f64>,
    v: Vec<f64>,
    rates: Vec<f64>,
}

impl<'a> FreeRates<'a> {
    fn new(
        (robot, frame): (&'a dyn Robot, usize),
        (path, s): (&'a Path3, &'a DlsSettings),
        momentum: Option<Force>,
        held: Option<Matrix3<f64>>,
    ) -> Self {
        let sizes = robot.sizes();
        FreeRates {
            robot,
            ws: robot.workspace(),
            frame,
            path,
            s,
            momentum,
            held,
            jstar: DMatrix::zeros(6, sizes.joints),
            jacobian: DMatrix::zeros(6, sizes.nv),
            mass: DMatrix::zeros(sizes.nv, sizes.nv),
            v: vec![0.0; sizes.nv],
            rates: vec![0.0; sizes.joints],
        }
    }

    /// Joint rates from J*, then the base twist that keeps the momentum what it is: zero, or
    /// the momentum given (`momentum`).
    fn velocity(&mut self, t: f64, q: &[f64]) -> Result<(), SimError> {
        let (xd, vd) = self.path.sample(t);
        let sizes = self.robot.sizes();
        let (n, nb, jq) = (sizes.joints, sizes.joint_v, sizes.joint_q);
        let world = self.robot.world();
        let placement = self.robot.frame_placement(&mut self.ws, q, self.frame)?;
        let (x, rot) = (placement.translation, placement.rotation);
        self.robot
            .generalized_jacobian(&mut self.ws, q, self.frame, &mut self.jstar)?;
        let j = task_rows(&self.jstar, world, (0, n), self.held.is_some());
        let z = DVector::from_fn(n, |i, _| {
            self.s.posture_gain * (self.s.posture[i] - q[jq + i])
        });
        let mut c = vd + (xd - x) * CLIK_GAIN;
        self.robot.mass_matrix(&mut self.ws, q, &mut self.mass)?;
        let m = &self.mass;
        let hbm = m.view((0, nb), (nb, n)).into_owned();
        let hb = m
            .view((0, 0), (nb, nb))
            .into_owned()
            .cholesky()
            .ok_or_else(|| at_time(t, "the base inertia is not positive definite"))?;
        // With momentum h (base rows), H_b v_b + H_bm q̇ = h: the base drifts by H_b⁻¹ h
        // whatever the joints do, which moves the end effector by J_b H_b⁻¹ h.
        let drift = match self.momentum {
            None => None,
            Some(h) => Some(self.drift(t, q, (&h, &hb), &mut c)?),
        };
        let qm = task_step(
            (&j, world),
            &c,
            (self.held.as_ref(), &rot),
            &z,
            self.s.damping,
        )
        .ok_or_else(|| at_time(t, "the IK's damped system is singular"))?;
        let vb = hb.solve(&(hbm * &qm));
        for k in 0..nb {
            self.v[k] = match &drift {
                None => -vb[k],
                Some(v0) => v0[k] - vb[k],
            };
        }
        self.v[nb..].copy_from_slice(qm.as_slice());
        self.rates.copy_from_slice(qm.as_slice());
        Ok(())
    }

    /// The base velocity H_b⁻¹ h that momentum `h` (world) gives at `q` (`hb`: H_b's Cholesky
    /// factor there), with the end effector's share of it taken out of the commanded
    /// velocity `c`.
    fn drift(
        &mut self,
        t: f64,
        q: &[f64],
        (h, hb): (&Force, &Cholesky<f64, Dyn>),
        c: &mut V3,
    ) -> Result<DVector<f64>, SimError> {
        let base_rows = self.robot.base_momentum(q, h).map_err(|e| at_time(t, e))?;
        let nb = base_rows.len();
        let v0 = hb.solve(&DVector::from_vec(base_rows));
        self.robot
            .frame_jacobian(&mut self.ws, q, self.frame, &mut self.jacobian)?;
        let rows = self.robot.world().dims();
        let jb = self.jacobian.view((0, 0), (rows, nb)) * &v0;
        for (i, v) in jb.iter().enumerate() {
            c[i] -= v;
        }
        Ok(v0)
    }
}

impl OdeSystem<Vec<f64>> for FreeRates<'_> {
    type Error = SimError;

    fn derivative(&mut self, t: f64, q: &Vec<f64>, dq: &mut Vec<f64>) -> Result<(), SimError> {
        self.velocity(t, q)?;
        self.robot.configuration_rate(q, &self.v, dq)
    }

    fn project(&mut self, q: &mut Vec<f64>) {
        self.robot.normalize(q);
    }
}

/// Integrate a CLIK system over the grid, recording q (joints from `first`) and q̇ at every
/// sample. Four RK4 substeps per period keep the reference's own error far below the tracking
/// errors it is compared with (as the planar resolved rates do).
fn integrate_reference<S: OdeSystem<Vec<f64>, Error = SimError>>(
    sys: &mut S,
    rates: impl Fn(&S) -> Vec<f64>,
    mut q: Vec<f64>,
    first: usize,
    (path, dt, k0, steps): (&Path3, f64, usize, usize),
) -> Result<JointReference, SimError> {
    let mut out = JointReference::with_capacity(steps + 1, nalgebra::Vector2::zeros(), 0.0);
    let mut rk = Rk4::new(&q);
    let mut dq = q.clone();
    for k in k0..=steps {
        let t = k as f64 * dt;
        sys.derivative(t, &q, &mut dq)?;
        out.t.push(t);
        out.q.push(q[first..].to_vec());
        out.qd.push(rates(sys));
        out.x_world.push(path.sample(t).0);
        if k < steps {
            rk.integrate(sys, t, &mut q, t + dt, 4)?;
        }
    }
    out.qdd = crate::reference::rate_differences(&out.t, &out.qd);
    Ok(out)
}

/// Joint references for `robot` (fixed, or free with `generalized` resolved rates) along
/// `path` at t_k = k·dt, k = 0..=steps; `fixed` is the same arm bolted at its root (the IK's
/// model on the ground, and the base-frame reading on a free base). The base starts at the
/// origin, at rest, unrotated.
pub fn tree_reference(
    (robot, fixed, frame): (&dyn Robot, &dyn Robot, usize),
    path: &Path3,
    generalized: bool,
    s: &DlsSettings,
    (dt, steps): (f64, usize),
) -> Result<JointReference, SimError> {
    let q0 = solve_start(fixed, frame, &path.sample(0.0).0, s)?;
    let n = q0.len();
    // The start's orientation (the base starts unrotated, so fixed and free agree on it).
    let held = if s.hold_orientation {
        Some(
            fixed
                .frame_placement(&mut fixed.workspace(), &q0, frame)?
                .rotation,
        )
    } else {
        None
    };
    if generalized && robot.is_free() {
        let jq = robot.sizes().joint_q;
        let mut q = robot.neutral();
        q[jq..].copy_from_slice(&q0);
        let mut sys = FreeRates::new((robot, frame), (path, s), None, held);
        integrate_reference(&mut sys, |s| s.rates.clone(), q, jq, (path, dt, 0, steps))
    } else {
        let mut sys = FixedRates {
            robot: fixed,
            ws: fixed.workspace(),
            jacobian: DMatrix::zeros(6, fixed.sizes().nv),
            frame,
            path,
            s,
            held,
            rates: vec![0.0; n],
        };
        integrate_reference(&mut sys, |s| s.rates.clone(), q0, 0, (path, dt, 0, steps))
    }
}

/// Joint references for an arm on the ground released into orbit at sample `at_step`: on the
/// ground (the fixed `ground` arm's kinematics) up to the release, then through the
/// generalized Jacobian of `orbit` (the same arm free-floating) from the reference's own
/// state at the release: the base at rest where the ground held it, the joints at their
/// references' angles and rates, so the system carries the momentum those rates give it,
/// which the resolved rates account for. The end effector keeps following `path` in the
/// world while the base drifts.
pub fn release_reference(
    (orbit, ground, frame): (&dyn Robot, &dyn Robot, usize),
    path: &Path3,
    s: &DlsSettings,
    (dt, steps, at_step): (f64, usize, usize),
) -> Result<JointReference, SimError> {
    let mut out = tree_reference((ground, ground, frame), path, false, s, (dt, at_step))?;
    let sizes = orbit.sizes();
    let (q_rel, qd_rel) = (out.q[at_step].clone(), out.qd[at_step].clone());
    let mut q = orbit.neutral();
    q[sizes.joint_q..].copy_from_slice(&q_rel);
    let mut v = vec![0.0; sizes.nv];
    v[sizes.joint_v..].copy_from_slice(&qd_rel);
    let momentum = orbit.momentum(&mut orbit.workspace(), &q, &v)?;
    // Held orientation is refused by the scenario layer with a release (the drift's share of
    // the rotation is not taken out).
    let mut sys = FreeRates::new((orbit, frame), (path, s), Some(momentum), None);
    let after = integrate_reference(
        &mut sys,
        |s| s.rates.clone(),
        q,
        sizes.joint_q,
        (path, dt, at_step, steps),
    )?;
    // The release sample is the ground's (the rates the arm has when it is let go).
    out.t.extend_from_slice(&after.t[1..]);
    out.q.extend_from_slice(&after.q[1..]);
    out.qd.extend_from_slice(&after.qd[1..]);
    out.x_world.extend_from_slice(&after.x_world[1..]);
    out.qdd = crate::reference::rate_differences(&out.t, &out.qd);
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::plant::TreePlant;
    use spacearm_spatial::Base;

    /// Whatever the state, the resolved rates with a momentum h keep the system's momentum h:
    /// the base twist they give, with the joint rates, has momentum h about the world origin
    /// (the identity the released arm's references rest on). Checked at rotated, displaced
    /// base poses and bent joints, against the tree's own momentum.
    #[test]
    fn resolved_rates_keep_the_momentum_given() {
        let urdf = include_str!("../../spatial/models/spacecraft7.urdf");
        let desc = spacearm_spatial::parse_urdf(urdf, "spacecraft7.urdf").unwrap();
        let tree = TreePlant::new(desc.clone(), Base::ORBIT, None).unwrap();
        let fixed = TreePlant::new(desc, Base::Fixed { g: 0.0 }, None).unwrap();
        let frame = tree.frame;
        let s = DlsSettings {
            damping: 0.05,
            posture: vec![0.0, 1.2, 0.0, 1.6, 0.0, 1.2, 0.0],
            posture_gain: 1.0,
            hold_orientation: false,
        };
        let mut d = fixed.workspace();
        let start = fixed
            .frame_placement(&mut d, &s.posture, frame)
            .unwrap()
            .translation;
        let path = Path3::PointToPoint {
            from: start,
            to: start + V3::new(0.0, 0.1, -0.05),
            start: 0.0,
            duration: 2.0,
        };
        let h = Force::new(V3::new(3.0, -1.5, 0.7), V3::new(-2.0, 0.4, 1.1));
        let mut sys = FreeRates::new((&tree, frame), (&path, &s), Some(h), None);
        let (c, sn) = (0.3f64.cos(), 0.3f64.sin());
        for (k, quat) in [[0.0, 0.0, 0.0, 1.0], [sn * 0.6, sn * 0.8, 0.0, c]]
            .into_iter()
            .enumerate()
        {
            let mut q = Robot::neutral(&tree);
            q[..3].copy_from_slice(&[0.4, -0.2, 0.9 * k as f64]);
            q[3..7].copy_from_slice(&quat);
            q[7..].copy_from_slice(&[0.1, 1.0, -0.2, 1.4, 0.3, 1.1, -0.1]);
            sys.velocity(0.7, &q).unwrap();
            let got = tree
                .model
                .momentum(&mut tree.model.data(), &q, &sys.v)
                .unwrap();
            let err = (got.linear - h.linear).norm() + (got.angular - h.angular).norm();
            assert!(err < 1e-9, "pose {k}: momentum {got:?} against {h:?}");
        }
    }
}

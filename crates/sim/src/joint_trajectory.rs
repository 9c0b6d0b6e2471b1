//! Joint-space paths: q_d(t), q̇_d(t), q̈_d(t) given directly, for any number of joints (no
//! IK). A rest-to-rest quintic through timed waypoints, or a cubic spline through the rows of
//! a CSV of `t, q1 … qn` (the task-space CSV's spline, see [`crate::trajectory`]).

use crate::error::SimError;
use crate::reference::JointReference;
use crate::trajectory::{Columns, hermite, parse_table};

/// Desired joint motion at one instant, written into caller buffers of one value per joint.
pub struct JointSample<'a> {
    /// Desired positions, rad (m for a prismatic joint).
    pub q: &'a mut [f64],
    /// Desired rates, rad/s (m/s).
    pub qd: &'a mut [f64],
    /// Desired accelerations, rad/s² (m/s²).
    pub qdd: &'a mut [f64],
}

/// A joint-space path.
#[derive(Debug, Clone, PartialEq)]
pub enum JointPath {
    /// Waypoint i at time t_i; between two, q = q_i + (q_{i+1} − q_i)·s(τ) with the quintic
    /// s(τ) = 10τ³ − 15τ⁴ + 6τ⁵, τ = (t − t_i)/(t_{i+1} − t_i): the arm stops (zero velocity
    /// and acceleration) at every waypoint, so position, velocity and acceleration are
    /// continuous. Before the first time and after the last it rests at the end waypoints.
    Quintic(Waypoints),
    /// A C¹ cubic Hermite spline through the rows (Catmull–Rom tangents, one-sided at the ends),
    /// resting at the end rows outside them; q̈ is piecewise linear.
    Spline(Waypoints),
}

/// Validated waypoints: at least two, finite, strictly increasing times, one value per joint.
#[derive(Debug, Clone, PartialEq)]
pub struct Waypoints {
    t: Vec<f64>,
    q: Vec<Vec<f64>>,
    /// Catmull–Rom tangents dq/dt at each waypoint (used by the spline only).
    m: Vec<Vec<f64>>,
}

impl Waypoints {
    /// `times` and `points` as given in a scenario (`key` is the section, e.g. `trajectory`):
    /// as many times as points, at least two, each point with `joints` finite values, times
    /// finite and strictly increasing.
    pub fn new(
        key: &str,
        times: &[f64],
        points: &[Vec<f64>],
        joints: usize,
    ) -> Result<Self, SimError> {
        let bad = |k: String, reason: String| SimError::Invalid { key: k, reason };
        if points.len() < 2 {
            return Err(bad(
                format!("{key}.waypoints"),
                format!("{} waypoints, expected at least 2", points.len()),
            ));
        }
        if times.len() != points.len() {
            return Err(bad(
                format!("{key}.times"),
                format!(
                    "{} times for {} waypoints, expected one time per waypoint",
                    times.len(),
                    points.len()
                ),
            ));
        }
        for (i, p) in points.iter().enumerate() {
            if p.len() != joints {
                return Err(bad(
                    format!("{key}.waypoints[{i}]"),
                    format!("{} values, expected {joints} (one per joint)", p.len()),
                ));
            }
            if let Some(v) = p.iter().find(|v| !v.is_finite()) {
                return Err(bad(
                    format!("{key}.waypoints[{i}]"),
                    format!("got {v:?}, expected finite angles (rad or m)"),
                ));
            }
        }
        for (i, &t) in times.iter().enumerate() {
            if !t.is_finite() {
                return Err(bad(
                    format!("{key}.times[{i}]"),
                    format!("got {t:?}, expected a finite time in s"),
                ));
            }
            if i > 0 && t <= times[i - 1] {
                return Err(bad(
                    format!("{key}.times[{i}]"),
                    format!(
                        "t = {t:?} does not increase (times[{}] = {:?})",
                        i - 1,
                        times[i - 1]
                    ),
                ));
            }
        }
        let n = times.len();
        let m = (0..n)
            .map(|i| {
                let (a, b) = (i.saturating_sub(1), (i + 1).min(n - 1));
                let h = times[b] - times[a];
                (0..joints)
                    .map(|j| (points[b][j] - points[a][j]) / h)
                    .collect()
            })
            .collect();
        Ok(Waypoints {
            t: times.to_vec(),
            q: points.to_vec(),
            m,
        })
    }

    /// Rows `t, q1 … qn` of a CSV (comma or whitespace separated, optional header), as the
    /// task-space CSV is read; `what` names the file in errors.
    pub fn parse(text: &str, what: &str) -> Result<Self, SimError> {
        let rows = parse_table(text, what, Columns::AsFirstRow)?;
        let times: Vec<f64> = rows.iter().map(|r| r[0]).collect();
        let points: Vec<Vec<f64>> = rows.iter().map(|r| r[1..].to_vec()).collect();
        let joints = points.first().map_or(0, Vec::len);
        Waypoints::new(what, &times, &points, joints).map_err(|e| match e {
            SimError::Invalid { reason, .. } => SimError::Invalid {
                key: what.to_string(),
                reason,
            },
            other => other,
        })
    }

    /// Joints per waypoint.
    pub fn joints(&self) -> usize {
        self.q[0].len()
    }

    /// The waypoints' times, s, strictly increasing.
    pub fn times(&self) -> &[f64] {
        &self.t
    }

    /// The waypoints, one joint vector per time.
    pub fn points(&self) -> &[Vec<f64>] {
        &self.q
    }

    /// The segment i with t_i ≤ t < t_{i+1} and the normalised time τ in it, or the waypoint
    /// the path rests at outside the times.
    fn locate(&self, t: f64) -> Result<(usize, f64), usize> {
        let n = self.t.len();
        if t <= self.t[0] {
            return Err(0);
        }
        if t >= self.t[n - 1] {
            return Err(n - 1);
        }
        let i = self.t.partition_point(|&ti| ti <= t) - 1;
        Ok((i, (t - self.t[i]) / (self.t[i + 1] - self.t[i])))
    }
}

impl JointPath {
    /// The waypoints the path runs through.
    pub fn waypoints(&self) -> &Waypoints {
        match self {
            JointPath::Quintic(w) | JointPath::Spline(w) => w,
        }
    }

    /// Joints per waypoint.
    pub fn joints(&self) -> usize {
        self.waypoints().joints()
    }

    /// (q, q̇, q̈) at `t`, in new vectors (see [`JointPath::sample`] to fill given ones).
    pub fn at(&self, t: f64) -> (Vec<f64>, Vec<f64>, Vec<f64>) {
        let n = self.joints();
        let (mut q, mut qd, mut qdd) = (vec![0.0; n], vec![0.0; n], vec![0.0; n]);
        self.sample(
            t,
            &mut JointSample {
                q: &mut q,
                qd: &mut qd,
                qdd: &mut qdd,
            },
        );
        (q, qd, qdd)
    }

    /// q_d, q̇_d, q̈_d at time t.
    pub fn sample(&self, t: f64, out: &mut JointSample) {
        let w = self.waypoints();
        let (i, s) = match w.locate(t) {
            Ok(seg) => seg,
            Err(k) => {
                out.q.copy_from_slice(&w.q[k]);
                out.qd.fill(0.0);
                out.qdd.fill(0.0);
                return;
            }
        };
        let h = w.t[i + 1] - w.t[i];
        let (q0, q1) = (&w.q[i], &w.q[i + 1]);
        match self {
            JointPath::Quintic(_) => {
                let p = s * s * s * (10.0 - 15.0 * s + 6.0 * s * s);
                let dp = 30.0 * s * s * (1.0 - s) * (1.0 - s) / h;
                let ddp = 60.0 * s * (1.0 - s) * (1.0 - 2.0 * s) / (h * h);
                for j in 0..q0.len() {
                    let dq = q1[j] - q0[j];
                    out.q[j] = q0[j] + dq * p;
                    out.qd[j] = dq * dp;
                    out.qdd[j] = dq * ddp;
                }
            }
            JointPath::Spline(_) => {
                let b = hermite(s);
                let (m0, m1) = (&w.m[i], &w.m[i + 1]);
                for j in 0..q0.len() {
                    let c = [q0[j], h * m0[j], q1[j], h * m1[j]];
                    let dot = |basis: [f64; 4]| (0..4).map(|k| basis[k] * c[k]).sum::<f64>();
                    out.q[j] = dot(b.value);
                    out.qd[j] = dot(b.slope) / h;
                    out.qdd[j] = dot(b.curvature) / (h * h);
                }
            }
        }
    }
}

/// The joint reference at t_k = k·dt, k = 0..=steps, straight from `path` (q̈_d exact), with the
/// desired end effector `end_effector(q_d)` in the world and the planar task frame `anchor`
/// (joint 1's start and the base's starting attitude; zero for a URDF arm).
pub fn joint_space_reference(
    path: &JointPath,
    (dt, steps): (f64, usize),
    (anchor, anchor_angle): (nalgebra::Vector2<f64>, f64),
    mut end_effector: impl FnMut(&[f64]) -> Result<nalgebra::Vector3<f64>, SimError>,
) -> Result<JointReference, SimError> {
    let mut out = JointReference {
        t: Vec::with_capacity(steps + 1),
        q: Vec::with_capacity(steps + 1),
        qd: Vec::with_capacity(steps + 1),
        qdd: Vec::with_capacity(steps + 1),
        x_world: Vec::with_capacity(steps + 1),
        anchor,
        anchor_angle,
    };
    for k in 0..=steps {
        let t = k as f64 * dt;
        let (q, qd, qdd) = path.at(t);
        out.x_world.push(end_effector(&q)?);
        out.t.push(t);
        out.q.push(q);
        out.qd.push(qd);
        out.qdd.push(qdd);
    }
    Ok(out)
}

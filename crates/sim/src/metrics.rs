//! Tracking and effort metrics of a run, in radians, metres and N·m. RMS values are over every
//! recorded sample.

use serde::Serialize;

use crate::record::Record;

/// Window at the end of a run over which the final error is averaged, s.
pub const FINAL_WINDOW: f64 = 1.0;

/// What a run's [`Record`] amounts to: per-joint tracking errors (rad, or m for a prismatic
/// joint), end-effector errors (m), effort (N·m), the gains a scheduler reached, the drift of
/// a free base, and the counters of what went out of its design range. `summary.json` holds
/// these for every run.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Metrics {
    /// RMS of e = q_d − q per joint.
    pub rms_joint_error: Vec<f64>,
    /// Largest |e| per joint.
    pub max_joint_error: Vec<f64>,
    /// Mean |e| over the last second, per joint: the steady-state error.
    pub final_joint_error: Vec<f64>,
    /// RMS of the end-effector distance from the desired point, world frame.
    pub rms_task_error: f64,
    /// Largest end-effector distance from the desired point.
    pub max_task_error: f64,
    /// Mean end-effector distance over the last second.
    pub final_task_error: f64,
    /// Largest |τ| per joint, N·m.
    pub max_abs_torque: Vec<f64>,
    /// RMS of τ per joint, N·m.
    pub rms_torque: Vec<f64>,
    /// Smallest and largest gains reached, per joint (a plain PID keeps them constant).
    pub kp_range: Vec<[f64; 2]>,
    /// The same for ki.
    pub ki_range: Vec<[f64; 2]>,
    /// The same for kd.
    pub kd_range: Vec<[f64; 2]>,
    /// Free base only: how far the base (the planar base's centroid, a tree's root link
    /// origin) ended from where it started, m.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub base_displacement: Option<f64>,
    #[serde(skip_serializing_if = "Option::is_none")]
    /// Free base only: its attitude change over the run, rad: θ0(end) − θ0(start), signed, for
    /// the planar arm; the angle of the rotation between the first and last quaternion, ≥ 0,
    /// for a tree.
    pub base_rotation: Option<f64>,
    /// Samples at which the fuzzy system fired no rule for some output.
    pub fuzzy_fallbacks: usize,
    /// Samples at which a scaled fuzzy input was outside its universe.
    pub fuzzy_saturations: usize,
    /// Samples at which an actuator limit clipped the commanded torque.
    pub torque_limited_samples: usize,
    /// An adaptive controller's gravity estimate at the end of the run, m/s².
    #[serde(skip_serializing_if = "Option::is_none")]
    pub final_gravity_estimate: Option<f64>,
}

/// The worst joint's value of a per-joint metric (they are all ≥ 0; 0 for no joints; NaN when
/// any is NaN).
pub fn worst(v: &[f64]) -> f64 {
    // NaN wins: a joint whose error is not a number is the worst (f64::max would drop it).
    v.iter().fold(0.0, |m, &x| {
        if x.is_nan() || m.is_nan() {
            f64::NAN
        } else {
            m.max(x)
        }
    })
}

fn rms(v: &[f64]) -> f64 {
    if v.is_empty() {
        return 0.0;
    }
    (v.iter().map(|x| x * x).sum::<f64>() / v.len() as f64).sqrt()
}

fn max_abs(v: &[f64]) -> f64 {
    v.iter().fold(0.0, |m, x| m.max(x.abs()))
}

fn range(v: &[f64]) -> [f64; 2] {
    v.iter()
        .fold([f64::INFINITY, f64::NEG_INFINITY], |[lo, hi], &x| {
            [lo.min(x), hi.max(x)]
        })
}

/// Distance between the base positions at samples `a` and `b` of a spatial record.
fn spatial_distance(rec: &Record, a: usize, b: usize) -> f64 {
    let d = |v: &[f64]| v[b] - v[a];
    d(&rec.base_x).hypot(d(&rec.base_y)).hypot(d(&rec.base_z))
}

/// Angle of the rotation from attitude `a` to attitude `b` (unit quaternions, scalar last), rad:
/// 2 atan2(|vector part|, scalar part) of a⁻¹ ⊗ b, in [0, π].
fn rotation_angle(a: [f64; 4], b: [f64; 4]) -> f64 {
    let dot = a[0] * b[0] + a[1] * b[1] + a[2] * b[2] + a[3] * b[3];
    let [ax, ay, az, aw] = a;
    let [bx, by, bz, bw] = b;
    // Vector part of conj(a) ⊗ b.
    let x = aw * bx - ax * bw - (ay * bz - az * by);
    let y = aw * by - ay * bw - (az * bx - ax * bz);
    let z = aw * bz - az * bw - (ax * by - ay * bx);
    2.0 * (x * x + y * y + z * z).sqrt().atan2(dot.abs())
}

impl Metrics {
    /// The metrics of `rec`; an empty record gives zeros and empty lists.
    pub fn of(rec: &Record) -> Metrics {
        // The gains a PID-like controller published (none for others).
        let ranges = |name: &str| -> Vec<[f64; 2]> {
            rec.joint_signal(name)
                .map(|g| g.iter().map(|v| range(v)).collect())
                .unwrap_or_default()
        };
        let n = rec.len();
        let t_end = rec.t.last().copied().unwrap_or(0.0);
        // Samples inside the final window (at least the last one).
        let first_final = rec
            .t
            .partition_point(|&t| t < t_end - FINAL_WINDOW - 1e-9)
            .min(n.saturating_sub(1));
        let mean_abs = |v: &[f64]| {
            let w = &v[first_final..];
            if w.is_empty() {
                0.0
            } else {
                w.iter().map(|x| x.abs()).sum::<f64>() / w.len() as f64
            }
        };
        let task: Vec<f64> = if rec.spatial() {
            (0..n)
                .map(|k| {
                    let (dx, dy) = (rec.x_des[k] - rec.x[k], rec.y_des[k] - rec.y[k]);
                    (dx.hypot(dy)).hypot(rec.z_des[k] - rec.z[k])
                })
                .collect()
        } else {
            (0..n)
                .map(|k| (rec.x_des[k] - rec.x[k]).hypot(rec.y_des[k] - rec.y[k]))
                .collect()
        };
        let (base_displacement, base_rotation) = if rec.free_base() && rec.spatial() && n > 0 {
            (
                Some(spatial_distance(rec, 0, n - 1)),
                Some(rotation_angle(rec.base_quat[0], rec.base_quat[n - 1])),
            )
        } else if rec.free_base() && n > 0 {
            (
                Some((rec.base_x[n - 1] - rec.base_x[0]).hypot(rec.base_y[n - 1] - rec.base_y[0])),
                Some(rec.base_angle[n - 1] - rec.base_angle[0]),
            )
        } else {
            (None, None)
        };
        Metrics {
            rms_joint_error: rec.e.iter().map(|e| rms(e)).collect(),
            max_joint_error: rec.e.iter().map(|e| max_abs(e)).collect(),
            final_joint_error: rec.e.iter().map(|e| mean_abs(e)).collect(),
            rms_task_error: rms(&task),
            max_task_error: max_abs(&task),
            final_task_error: mean_abs(&task),
            max_abs_torque: rec.tau.iter().map(|v| max_abs(v)).collect(),
            rms_torque: rec.tau.iter().map(|v| rms(v)).collect(),
            kp_range: ranges("kp"),
            ki_range: ranges("ki"),
            kd_range: ranges("kd"),
            base_displacement,
            base_rotation,
            fuzzy_fallbacks: rec.counter("fuzzy_fallbacks"),
            fuzzy_saturations: rec.counter("fuzzy_saturations"),
            torque_limited_samples: rec.torque_limited_samples,
            final_gravity_estimate: rec.signal("g_hat").and_then(|g| g.last().copied()),
        }
    }
}

//! The claims of the paper's conclusions, judged from the numbers with the threshold of each
//! stated in its evidence.

use serde::Serialize;

use spacearm_sim::metrics::{Metrics, worst};

/// "Tracks well": RMS joint error and mean |e| over the last second both at most this, on every
/// joint. 0.01 rad (0.57°) moves the tip of a 1 m link by 1 cm, 3.6 % of the circle's radius,
/// about where a plot of the path starts to visibly leave the circle.
pub const TRACK_TOLERANCE: f64 = 0.01;

/// "A steady-state error": mean |e| over the last second above [`TRACK_TOLERANCE`] on some joint
/// and at least this many times the same controller's error on the ground.
pub const STEADY_STATE_RATIO: f64 = 10.0;

/// One claim of the paper and its verdict.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Claim {
    /// `C1` to `C6`, in the order of the paper's conclusions.
    pub id: &'static str,
    /// The claim as the paper makes it, with the figures it rests on.
    pub statement: &'static str,
    /// Whether the numbers bear it out, by the threshold stated in `evidence`.
    pub holds: bool,
    /// The numbers the verdict rests on, and its threshold, in one paragraph.
    pub evidence: String,
}

/// Whether a run tracks well, and a sentence saying why.
pub fn tracks_well(m: &Metrics) -> (bool, String) {
    let (rms, fin) = (worst(&m.rms_joint_error), worst(&m.final_joint_error));
    let ok = rms <= TRACK_TOLERANCE && fin <= TRACK_TOLERANCE;
    (
        ok,
        format!("worst-joint RMS error {rms:.4} rad, final error {fin:.4} rad"),
    )
}

fn fmt_list(v: &[f64], digits: usize) -> String {
    let parts: Vec<String> = v.iter().map(|x| format!("{x:.digits$}")).collect();
    format!("[{}]", parts.join(", "))
}

/// The metrics of the six cases, by name.
pub struct PaperResults<'a> {
    /// Fig. 9: PID with gravity compensation, ground.
    pub pid_ground: &'a Metrics,
    /// Fig. 10: the same PID in orbit.
    pub pid_space: &'a Metrics,
    /// Fig. 12: fuzzy PID, ground at 9.8 m/s².
    pub fuzzy_ground: &'a Metrics,
    /// Fig. 13: fuzzy PID in orbit.
    pub fuzzy_space: &'a Metrics,
    /// Fig. 14: fuzzy PID, ground at 4.9 m/s².
    pub fuzzy_g49: &'a Metrics,
    /// Fig. 15: fuzzy PID, ground at 1.0 m/s².
    pub fuzzy_g10: &'a Metrics,
}

/// Judge the paper's conclusions from the numbers, each with its threshold in the evidence:
/// C1 to C6 in order. The metrics must be of two-joint runs (C4 and C5 compare per joint).
pub fn judge(r: &PaperResults) -> Vec<Claim> {
    let tol = format!(
        "Threshold: RMS and final (mean |e| over the last second) joint error <= {TRACK_TOLERANCE} rad on every joint"
    );
    let (c1, e1) = tracks_well(r.pid_ground);
    let (g3, eg3) = tracks_well(r.fuzzy_ground);
    let (s3, es3) = tracks_well(r.fuzzy_space);
    let fin_space = worst(&r.pid_space.final_joint_error);
    let fin_ground = worst(&r.pid_ground.final_joint_error).max(f64::MIN_POSITIVE);
    let c2 = fin_space > TRACK_TOLERANCE && fin_space >= STEADY_STATE_RATIO * fin_ground;
    let c4 = r
        .fuzzy_ground
        .rms_torque
        .iter()
        .zip(&r.fuzzy_space.rms_torque)
        .all(|(g, s)| g > s);
    let series = [r.fuzzy_ground, r.fuzzy_g49, r.fuzzy_g10];
    let c5 = (0..r.fuzzy_ground.rms_torque.len()).all(|j| {
        series
            .windows(2)
            .all(|w| w[0].rms_torque[j] > w[1].rms_torque[j])
    });
    let better = |f: &Metrics, p: &Metrics| worst(&f.rms_joint_error) < worst(&p.rms_joint_error);
    let c6g = better(r.fuzzy_ground, r.pid_ground);
    let c6s = better(r.fuzzy_space, r.pid_space);
    vec![
        Claim {
            id: "C1",
            statement: "PID with gravity compensation tracks the circle well on the ground (Fig. 9).",
            holds: c1,
            evidence: format!(
                "fig09-pid-ground: {e1}; task-space RMS error {:.4} m. {tol}.",
                r.pid_ground.rms_task_error
            ),
        },
        Claim {
            id: "C2",
            statement: "The same PID leaves a steady-state tracking error in space (Fig. 10).",
            holds: c2,
            evidence: format!(
                "fig10-pid-space: final joint error {} rad against {} rad on the ground; the 9.8 m/s² compensation G(q) \
                 acts as a constant disturbance in orbit, peak torque {} N·m. Threshold: final error > {TRACK_TOLERANCE} rad on \
                 some joint and >= {STEADY_STATE_RATIO}x the ground value.",
                fmt_list(&r.pid_space.final_joint_error, 4),
                fmt_list(&r.pid_ground.final_joint_error, 4),
                fmt_list(&r.pid_space.max_abs_torque, 1),
            ),
        },
        Claim {
            id: "C3",
            statement: "The fuzzy PID tracks well both on the ground and in space (Figs. 12-13).",
            holds: g3 && s3,
            evidence: format!(
                "fig12-fuzzy-ground: {eg3} ({}); fig13-fuzzy-space: {es3} ({}). {tol}.",
                if g3 { "tracks" } else { "does not track" },
                if s3 { "tracks" } else { "does not track" },
            ),
        },
        Claim {
            id: "C4",
            statement: "The fuzzy PID needs larger torques on the ground than in space (Figs. 12-13).",
            holds: c4,
            evidence: format!(
                "RMS torque per joint: ground {} N·m, space {} N·m. Threshold: ground > space on every joint.",
                fmt_list(&r.fuzzy_ground.rms_torque, 2),
                fmt_list(&r.fuzzy_space.rms_torque, 2),
            ),
        },
        Claim {
            id: "C5",
            statement: "A smaller g gives smaller torques (Figs. 12, 14, 15).",
            holds: c5,
            evidence: format!(
                "RMS torque per joint at g = 9.8, 4.9, 1.0 m/s²: {}, {}, {} N·m. Threshold: strictly decreasing on every joint.",
                fmt_list(&r.fuzzy_ground.rms_torque, 2),
                fmt_list(&r.fuzzy_g49.rms_torque, 2),
                fmt_list(&r.fuzzy_g10.rms_torque, 2),
            ),
        },
        Claim {
            id: "C6",
            statement: "The fuzzy PID performs better than the conventional PID (section 5).",
            holds: c6g && c6s,
            evidence: format!(
                "worst-joint RMS error, fuzzy vs PID: ground {:.4} vs {:.4} rad, space {:.4} vs {:.4} rad. Threshold: fuzzy lower in both.",
                worst(&r.fuzzy_ground.rms_joint_error),
                worst(&r.pid_ground.rms_joint_error),
                worst(&r.fuzzy_space.rms_joint_error),
                worst(&r.pid_space.rms_joint_error),
            ),
        },
    ]
}

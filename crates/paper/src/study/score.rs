//! What one run of the study scores, and the cost the tuner minimises: the tracking error
//! plus a price on effort, under an actuator budget every controller shares.

use serde::Serialize;

use spacearm_sim::metrics::{Metrics, worst};
use spacearm_sim::record::Record;

/// Actuator limits of the paper's arm, N·m: holding it on the circle at 9.8 m/s² takes up to
/// 38.8 N·m at joint 1 and 10.4 N·m at joint 2 (|G(q_d)| along the path), so each has about
/// half as much again for the motion and for rejecting what the controller does not know.
pub const TORQUE_LIMIT: [f64; 2] = [60.0, 20.0];

/// Price of effort, rad: a run whose RMS torque equals the limit on its busiest joint pays
/// this much on top of its error. Small next to the 0.01 rad threshold of "tracks well", so
/// it decides between controllers that track alike, not whether they track.
pub const EFFORT_PRICE: f64 = 0.002;

/// The budget all controllers are tuned and judged under.
#[derive(Debug, Clone, PartialEq, Serialize, serde::Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Budget {
    /// Peak torque per joint, N·m: the actuators saturate there.
    pub torque_limit: Vec<f64>,
    /// See [`EFFORT_PRICE`].
    pub effort_price: f64,
}

impl Default for Budget {
    fn default() -> Self {
        Budget {
            torque_limit: TORQUE_LIMIT.to_vec(),
            effort_price: EFFORT_PRICE,
        }
    }
}

/// One run's numbers, worst joint where per joint.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Score {
    /// RMS joint error, rad.
    pub rms_error: f64,
    /// Mean |e| over the last second, rad.
    pub final_error: f64,
    /// Largest |e|, rad.
    pub peak_error: f64,
    /// Largest |τ| per joint, N·m.
    pub peak_torque: Vec<f64>,
    /// RMS τ per joint, N·m.
    pub rms_torque: Vec<f64>,
    /// Torque sign changes per second on the busiest joint: chattering.
    pub sign_changes_per_s: f64,
    /// Fraction of samples at which an actuator saturated.
    pub saturated: f64,
}

/// Sign changes of τ per second, the most of any joint.
pub fn chattering(rec: &Record) -> f64 {
    let duration = match (rec.t.first(), rec.t.last()) {
        (Some(a), Some(b)) if b > a => b - a,
        _ => return 0.0,
    };
    let most = rec
        .tau
        .iter()
        .map(|tau| tau.windows(2).filter(|w| w[0] * w[1] < 0.0).count())
        .max()
        .unwrap_or(0);
    most as f64 / duration
}

impl Score {
    /// The score of one run from its record and metrics (worst joint where per joint).
    pub fn of(rec: &Record, m: &Metrics) -> Score {
        Score {
            rms_error: worst(&m.rms_joint_error),
            final_error: worst(&m.final_joint_error),
            peak_error: worst(&m.max_joint_error),
            peak_torque: m.max_abs_torque.clone(),
            rms_torque: m.rms_torque.clone(),
            sign_changes_per_s: chattering(rec),
            saturated: m.torque_limited_samples as f64 / rec.len().max(1) as f64,
        }
    }

    /// Whether the run meets the paper's "tracks well": RMS and final error within the
    /// tolerance on every joint.
    pub fn tracks_well(&self) -> bool {
        let tol = crate::TRACK_TOLERANCE;
        self.rms_error <= tol && self.final_error <= tol
    }
}

impl Budget {
    /// RMS torque of the busiest joint as a fraction of its limit.
    pub fn effort(&self, s: &Score) -> f64 {
        s.rms_torque
            .iter()
            .zip(&self.torque_limit)
            .fold(0.0, |m, (t, l)| m.max(t / l))
    }

    /// What one run costs: the larger of its RMS and final errors, plus the price of its
    /// effort. Both errors count because "tracks well" asks for both.
    pub fn cost(&self, s: &Score) -> f64 {
        s.rms_error.max(s.final_error) + self.effort_price * self.effort(s)
    }

    /// What a controller costs over its runs (one per environment): the worst run's cost,
    /// infinite when a run failed (`None`), 0 for no runs.
    pub fn worst<'a>(&self, runs: impl IntoIterator<Item = Option<&'a Score>>) -> f64 {
        runs.into_iter().fold(0.0f64, |worst, s| {
            worst.max(s.map_or(f64::INFINITY, |s| self.cost(s)))
        })
    }
}

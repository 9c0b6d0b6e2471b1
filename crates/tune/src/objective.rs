//! What a tuned point costs: the worst, over the scenarios that must all be served, of one
//! run's error plus a weight on its effort. A run that fails (diverges) makes the point as bad
//! as it gets.

use serde::Serialize;

use spacearm_sim::metrics::{Metrics, worst};

/// What one run costs.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum Cost {
    /// Worst joint's RMS tracking error, rad.
    Rms,
    /// Worst joint's mean |e| over the last second, rad.
    Final,
    /// RMS end-effector error, m.
    Task,
}

impl std::str::FromStr for Cost {
    type Err = String;

    fn from_str(s: &str) -> Result<Self, String> {
        match s {
            "rms" => Ok(Cost::Rms),
            "final" => Ok(Cost::Final),
            "task" => Ok(Cost::Task),
            other => Err(format!(
                "unknown cost {other:?}, expected rms (worst-joint RMS error), final (worst-joint mean |e| over the last second) or task (RMS end-effector error)"
            )),
        }
    }
}

impl Cost {
    /// What the cost measures, with its unit.
    pub fn description(self) -> &'static str {
        match self {
            Cost::Rms => "worst-joint RMS joint error (rad)",
            Cost::Final => "worst-joint mean |e| over the last second (rad)",
            Cost::Task => "RMS task error (m)",
        }
    }
}

/// The objective of a tuning run.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Objective {
    /// What each run's error is measured by.
    pub cost: Cost,
    /// Weight on effort: W × the worst joint's RMS torque (N·m) is added to each run's cost.
    pub effort: f64,
}

impl Objective {
    /// How the runs' costs combine, in words (for a summary file).
    pub const COMBINED: &'static str = "maximum over the scenarios of (per-run cost + effort_weight x worst-joint RMS torque); a failed run costs infinity";

    /// One run's cost.
    pub fn run_cost(&self, m: &Metrics) -> f64 {
        let error = match self.cost {
            Cost::Rms => worst(&m.rms_joint_error),
            Cost::Final => worst(&m.final_joint_error),
            Cost::Task => m.rms_task_error,
        };
        error + self.effort * worst(&m.rms_torque)
    }

    /// A point's cost from its runs' metrics (`None` for a run that failed): the worst of
    /// them, infinity when any failed or cost NaN, 0 for no runs.
    pub fn point_cost<'a>(&self, runs: impl IntoIterator<Item = Option<&'a Metrics>>) -> f64 {
        runs.into_iter().fold(0.0f64, |c, m| {
            // A run whose cost is not a number is as bad as a failed one (max ignores NaN).
            let run = m.map_or(f64::INFINITY, |m| self.run_cost(m));
            c.max(if run.is_nan() { f64::INFINITY } else { run })
        })
    }
}

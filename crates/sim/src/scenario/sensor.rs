//! `[sensor]`: noise on what the controller measures (beyond the paper, which has none).

use serde::{Deserialize, Serialize};

use crate::closed_loop::SensorNoise;
use crate::error::SimError;
use crate::values::non_negative;

/// `[sensor]`. Defaults: no noise.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct SensorSpec {
    /// Standard deviation of the noise on each joint angle, rad.
    pub q_noise: f64,
    /// Standard deviation of independent noise on each joint rate, rad/s.
    pub qd_noise: f64,
    /// The rate carries the angle noise differenced over the control period,
    /// (n_k − n_{k−1})/dt, as a rate differenced from the noisy angles does (√2·σ/dt, but
    /// correlated with the angle noise and between samples); `qd_noise` adds to it.
    #[serde(skip_serializing_if = "std::ops::Not::not")]
    pub qd_differenced: bool,
    /// Seed of the noise: the same seed, the same run.
    pub seed: u64,
}

impl Default for SensorSpec {
    fn default() -> Self {
        SensorSpec {
            q_noise: 0.0,
            qd_noise: 0.0,
            qd_differenced: false,
            seed: 1,
        }
    }
}

impl SensorSpec {
    /// The noise of a run, `None` when there is none.
    pub fn build(&self) -> Result<Option<SensorNoise>, SimError> {
        let q = non_negative("sensor.q_noise", self.q_noise)?;
        let qd = non_negative("sensor.qd_noise", self.qd_noise)?;
        Ok((q > 0.0 || qd > 0.0).then_some(SensorNoise {
            q,
            qd,
            differenced: self.qd_differenced,
            seed: self.seed,
        }))
    }
}

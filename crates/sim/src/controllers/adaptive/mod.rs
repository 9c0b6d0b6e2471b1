//! `kind = "pid-adaptive-gravity"`: beyond the paper, a PID whose gravity compensation learns
//! g online (one parameter of the arm's gravity regressor), so that the same controller carries
//! the arm on the ground and stops pushing against a missing gravity in orbit.

pub mod law;

use serde::{Deserialize, Serialize};

use super::pid::PidGains;
use super::{BuildContext, Built, Kind};
use crate::controller::{ErrorRate, GravityModel};
use crate::error::SimError;
use crate::paper::params;
use crate::values::{Gains, finite, non_negative};
use law::AdaptiveGravityPid;

/// `[controller.adaptive]`: the gravity estimate of `pid-adaptive-gravity`.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct AdaptiveSettings {
    /// Starting estimate ĝ(0), m/s² (the ground value the arm was tuned with).
    pub initial_g: f64,
    /// Adaptation gain γ in dĝ/dt = γ·φ(q)ᵀ(ė + λe).
    pub gain: f64,
    /// λ, 1/s.
    pub lambda: f64,
}

impl Default for AdaptiveSettings {
    fn default() -> Self {
        AdaptiveSettings {
            initial_g: params::G,
            gain: 10.0,
            lambda: 5.0,
        }
    }
}

/// `kind = "pid-adaptive-gravity"`: the PID gains and `[controller.adaptive]`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct AdaptiveGravitySpec {
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub kp: Option<Gains>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub ki: Option<Gains>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub kd: Option<Gains>,
    #[serde(default)]
    pub derivative: ErrorRate,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub adaptive: Option<AdaptiveSettings>,
}

impl AdaptiveGravitySpec {
    /// The paper's gains and the default estimate.
    pub fn paper() -> Self {
        let g = PidGains::paper();
        AdaptiveGravitySpec {
            kp: g.kp,
            ki: g.ki,
            kd: g.kd,
            derivative: ErrorRate::Rate,
            adaptive: Some(AdaptiveSettings::default()),
        }
    }

    pub fn gains(&self) -> PidGains {
        PidGains {
            kp: self.kp.clone(),
            ki: self.ki.clone(),
            kd: self.kd.clone(),
        }
    }
}

impl Kind for AdaptiveGravitySpec {
    const KIND: &'static str = "pid-adaptive-gravity";
    const DESCRIPTION: &'static str = "PID + adaptive gravity estimate";

    fn build(&self, cx: &BuildContext) -> Result<Built<Self>, SimError> {
        let (g, written) = self.gains().resolve(cx.joints())?;
        let a = self.adaptive.unwrap_or_default();
        finite("controller.adaptive.initial_g", a.initial_g)?;
        non_negative("controller.adaptive.gain", a.gain)?;
        non_negative("controller.adaptive.lambda", a.lambda)?;
        let controller = AdaptiveGravityPid {
            pid: super::pid::law::Pid {
                kp: g.kp,
                ki: g.ki,
                kd: g.kd,
                derivative: self.derivative,
                gravity: None,
            },
            regressor: GravityModel::new(cx.plant, 1.0)?,
            initial_g: a.initial_g,
            gain: a.gain,
            lambda: a.lambda,
        };
        Ok(Built {
            controller: Box::new(controller),
            resolved: AdaptiveGravitySpec {
                kp: written.kp,
                ki: written.ki,
                kd: written.kd,
                adaptive: Some(a),
                ..self.clone()
            },
        })
    }
}

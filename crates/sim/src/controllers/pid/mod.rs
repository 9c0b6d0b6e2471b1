//! `kind = "pid"` and `kind = "pid-gravity"`: a PID per joint, the second with the gravity
//! torques of a ground model of the arm added (the paper's conventional controller). Gains
//! default to the paper's (kp⁰ = 250, ki⁰ = 1, kd⁰ = 50 on every joint).

pub mod law;

use serde::{Deserialize, Serialize};

use super::{BuildContext, Built, Kind, per_joint};
use crate::controller::{ErrorRate, GravityModel};
use crate::error::SimError;
use crate::paper::params;
use crate::values::{Gains, gravity};
use law::Pid;

/// The PID gains of a section, as written: one number or one per joint each.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct PidGains {
    pub kp: Option<Gains>,
    pub ki: Option<Gains>,
    pub kd: Option<Gains>,
}

/// Gains resolved per joint.
#[derive(Debug, Clone, PartialEq)]
pub struct PerJoint {
    pub kp: Vec<f64>,
    pub ki: Vec<f64>,
    pub kd: Vec<f64>,
}

impl PidGains {
    /// The paper's gains on every joint.
    pub fn paper() -> Self {
        PidGains {
            kp: Some(Gains::All(params::KP0)),
            ki: Some(Gains::All(params::KI0)),
            kd: Some(Gains::All(params::KD0)),
        }
    }

    /// One gain per joint each (the paper's where not given), and the gains as they resolve.
    pub fn resolve(&self, joints: usize) -> Result<(PerJoint, PidGains), SimError> {
        let gains = PerJoint {
            kp: per_joint("controller.kp", self.kp.as_ref(), params::KP0, joints)?,
            ki: per_joint("controller.ki", self.ki.as_ref(), params::KI0, joints)?,
            kd: per_joint("controller.kd", self.kd.as_ref(), params::KD0, joints)?,
        };
        let written = PidGains {
            kp: Some(Gains::PerJoint(gains.kp.clone())),
            ki: Some(Gains::PerJoint(gains.ki.clone())),
            kd: Some(Gains::PerJoint(gains.kd.clone())),
        };
        Ok((gains, written))
    }
}

/// `kind = "pid"`: τ = kp·e + ki·∫e + kd·ė, no model of anything.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PidSpec {
    /// kp per joint, N·m/rad: one number or one per joint (default the paper's 250).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub kp: Option<Gains>,
    /// ki, N·m/(rad·s) (default 1).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub ki: Option<Gains>,
    /// kd, N·m·s/rad (default 50).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub kd: Option<Gains>,
    /// Source of ė in the derivative term: `rate` (q̇_d − q̇) or `difference`.
    #[serde(default)]
    pub derivative: ErrorRate,
}

/// `kind = "pid-gravity"`: the PID plus G(q; g_model) of the arm bolted to the ground.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PidGravitySpec {
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub kp: Option<Gains>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub ki: Option<Gains>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub kd: Option<Gains>,
    #[serde(default)]
    pub derivative: ErrorRate,
    /// Gravity of the controller's ground model, m/s² (default 9.8, the paper's).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub gravity_model_g: Option<f64>,
}

impl PidSpec {
    /// The paper's gains, nothing else set.
    pub fn paper() -> Self {
        let g = PidGains::paper();
        PidSpec {
            kp: g.kp,
            ki: g.ki,
            kd: g.kd,
            derivative: ErrorRate::Rate,
        }
    }

    pub fn gains(&self) -> PidGains {
        PidGains {
            kp: self.kp.clone(),
            ki: self.ki.clone(),
            kd: self.kd.clone(),
        }
    }

    fn with_gains(&self, g: PidGains) -> Self {
        PidSpec {
            kp: g.kp,
            ki: g.ki,
            kd: g.kd,
            ..self.clone()
        }
    }
}

impl PidGravitySpec {
    /// The paper's conventional controller: its gains and a 9.8 m/s² ground model.
    pub fn paper() -> Self {
        let g = PidGains::paper();
        PidGravitySpec {
            kp: g.kp,
            ki: g.ki,
            kd: g.kd,
            derivative: ErrorRate::Rate,
            gravity_model_g: Some(params::G),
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

impl Kind for PidSpec {
    const KIND: &'static str = "pid";
    const DESCRIPTION: &'static str = "PID";

    fn build(&self, cx: &BuildContext) -> Result<Built<Self>, SimError> {
        let (g, written) = self.gains().resolve(cx.joints())?;
        Ok(Built {
            controller: Box::new(Pid {
                kp: g.kp,
                ki: g.ki,
                kd: g.kd,
                derivative: self.derivative,
                gravity: None,
            }),
            resolved: self.with_gains(written),
        })
    }
}

impl Kind for PidGravitySpec {
    const KIND: &'static str = "pid-gravity";
    const DESCRIPTION: &'static str = "PID + ground gravity model";

    fn build(&self, cx: &BuildContext) -> Result<Built<Self>, SimError> {
        let (g, written) = self.gains().resolve(cx.joints())?;
        let g_model = self.gravity_model_g.unwrap_or(params::G);
        let model = GravityModel::new(cx.plant, gravity("controller.gravity_model_g", g_model)?)?;
        Ok(Built {
            controller: Box::new(Pid {
                kp: g.kp,
                ki: g.ki,
                kd: g.kd,
                derivative: self.derivative,
                gravity: Some(model),
            }),
            resolved: PidGravitySpec {
                kp: written.kp,
                ki: written.ki,
                kd: written.kd,
                gravity_model_g: Some(g_model),
                ..self.clone()
            },
        })
    }

    fn gravity_model_g(&self) -> Option<f64> {
        self.gravity_model_g
    }
}

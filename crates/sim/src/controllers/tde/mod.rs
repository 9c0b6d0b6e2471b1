//! `kind = "tde"`: beyond the paper, model-free time-delay estimation control. Defaults: M̄
//! half the inertia each joint feels on the ground at the start (TDE needs M̄ below the true
//! inertia, which is lower in orbit), ω_n = 10 rad/s.

pub mod law;

use serde::{Deserialize, Serialize};

use super::{BuildContext, Built, Kind, nominal_inertia, per_joint_positive};
use crate::error::SimError;
use crate::values::{Gains, bad};
use law::Tde;

/// Default TDE bandwidth ω_n, rad/s.
pub const TDE_BANDWIDTH: f64 = 10.0;
/// Default TDE inertia estimate as a fraction of the inertia each joint feels on the ground.
pub const TDE_INERTIA_FRACTION: f64 = 0.5;

/// `[controller.tde]`. Defaults: M̄ half the inertia each joint feels on the ground at the
/// start (TDE needs M̄ below the true inertia, which is lower in orbit), ω_n = 10 rad/s.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, Default)]
#[serde(deny_unknown_fields, default)]
pub struct TdeSettings {
    /// Constant inertia estimate M̄, kg·m²: one number or one per joint.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub inertia: Option<Gains>,
    /// Bandwidth ω_n of the error dynamics, rad/s.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub bandwidth: Option<Gains>,
}

/// `kind = "tde"`: `[controller.tde]`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, Default)]
#[serde(deny_unknown_fields)]
pub struct TdeSpec {
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub tde: Option<TdeSettings>,
}

impl Kind for TdeSpec {
    const KIND: &'static str = "tde";
    const DESCRIPTION: &'static str = "TDE";

    fn build(&self, cx: &BuildContext) -> Result<Built<Self>, SimError> {
        let spec = self.tde.clone().unwrap_or_default();
        let n = cx.joints();
        let nominal = nominal_inertia(cx.plant, cx.q_start)?;
        let inertia = per_joint_positive(
            "controller.tde.inertia",
            &spec.inertia,
            nominal.iter().map(|i| TDE_INERTIA_FRACTION * i).collect(),
        )?;
        let bandwidth = per_joint_positive(
            "controller.tde.bandwidth",
            &spec.bandwidth,
            vec![TDE_BANDWIDTH; n],
        )?;
        if bandwidth.iter().any(|w| !w.is_finite()) {
            return Err(bad("controller.tde.bandwidth", "expected finite values"));
        }
        let resolved = TdeSettings {
            inertia: Some(Gains::PerJoint(inertia.clone())),
            bandwidth: Some(Gains::PerJoint(bandwidth.clone())),
        };
        Ok(Built {
            controller: Box::new(Tde { inertia, bandwidth }),
            resolved: TdeSpec {
                tde: Some(resolved),
            },
        })
    }
}

//! `kind = "computed-torque"`: beyond the paper, model-based inverse-dynamics control: the
//! error dynamics it imposes, and its nominal model (the plant as designed: the ground model on
//! a fixed base, the zero-momentum joint dynamics on a free-floating one; see [`law`]).

pub mod law;

use serde::{Deserialize, Serialize};
use spacearm_spatial::Base;

use super::{BuildContext, Built, Kind};
use crate::error::SimError;
use crate::values::{Gains, bad, gravity, positive};
use law::ComputedTorque;

/// Default natural frequency ω_n of each joint's error, rad/s: as ADRC's and TDE's bandwidth,
/// far above the paper's circle (0.63 rad/s) and a tenth of 1/dt at the paper's 0.01 s period.
pub const CT_NATURAL_FREQUENCY: f64 = 10.0;
/// Default damping ratio ζ: critical, the fastest error decay without overshoot.
pub const CT_DAMPING_RATIO: f64 = 1.0;

/// One positive, finite value per joint at `key`, `default` where not given.
fn per_joint(
    key: &str,
    given: &Option<Gains>,
    default: f64,
    n: usize,
) -> Result<Vec<f64>, SimError> {
    let v = given
        .as_ref()
        .unwrap_or(&Gains::All(default))
        .resolve(key, n)?;
    for (j, x) in v.iter().enumerate() {
        positive(&format!("{key}[{j}]"), *x)?;
        if !x.is_finite() {
            return Err(bad(format!("{key}[{j}]"), "expected a finite value"));
        }
    }
    Ok(v)
}

/// `[controller.computed_torque]`: K_p = ω_n², K_d = 2ζω_n per joint.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, Default)]
#[serde(deny_unknown_fields, default)]
pub struct ComputedTorqueSettings {
    /// ω_n, rad/s: one number or one per joint.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub natural_frequency: Option<Gains>,
    /// ζ (dimensionless): one number or one per joint.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub damping_ratio: Option<Gains>,
}

/// `kind = "computed-torque"`: the nominal model's gravity on a fixed base (default the
/// plant's own) and `[controller.computed_torque]`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, Default)]
#[serde(deny_unknown_fields)]
pub struct ComputedTorqueSpec {
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub gravity_model_g: Option<f64>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub computed_torque: Option<ComputedTorqueSettings>,
}

impl Kind for ComputedTorqueSpec {
    const KIND: &'static str = "computed-torque";
    const DESCRIPTION: &'static str = "computed torque (inverse dynamics)";

    fn build(&self, cx: &BuildContext) -> Result<Built<Self>, SimError> {
        let spec = self.computed_torque.clone().unwrap_or_default();
        let n = cx.joints();
        let omega = per_joint(
            "controller.computed_torque.natural_frequency",
            &spec.natural_frequency,
            CT_NATURAL_FREQUENCY,
            n,
        )?;
        let zeta = per_joint(
            "controller.computed_torque.damping_ratio",
            &spec.damping_ratio,
            CT_DAMPING_RATIO,
            n,
        )?;
        let plant = cx.plant;
        let (model, g_model) = if plant.is_free() {
            if let Some(g) = self.gravity_model_g {
                return Err(bad(
                    "controller.gravity_model_g",
                    format!(
                        "got {g:?}, but on a free-floating base computed torque inverts the \
                         zero-momentum dynamics, which have no gravity; remove it"
                    ),
                ));
            }
            (plant.on_base(Base::ORBIT)?, None)
        } else {
            // The plant's own gravity unless told otherwise (the nominal model is exact).
            let g = gravity(
                "controller.gravity_model_g",
                self.gravity_model_g.unwrap_or(plant.gravity()),
            )?;
            (plant.on_base(Base::Fixed { g })?, Some(g))
        };
        let resolved = ComputedTorqueSpec {
            gravity_model_g: g_model,
            computed_torque: Some(ComputedTorqueSettings {
                natural_frequency: Some(Gains::PerJoint(omega.clone())),
                damping_ratio: Some(Gains::PerJoint(zeta.clone())),
            }),
        };
        Ok(Built {
            controller: Box::new(ComputedTorque::from_frequency(model, &omega, &zeta)),
            resolved,
        })
    }

    fn gravity_model_g(&self) -> Option<f64> {
        self.gravity_model_g
    }
}

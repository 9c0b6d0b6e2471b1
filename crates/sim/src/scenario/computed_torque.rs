//! `[controller.computed_torque]`: the error dynamics computed torque imposes, and its nominal
//! model (the plant as designed: the ground model on a fixed base, the zero-momentum joint
//! dynamics on a free-floating one; see [`crate::computed_torque`]).

use spacearm_spatial::Base;

use super::controller::{AnyController, ComputedTorqueSpec, ControllerSpec};
use super::values::{Gains, bad, gravity, positive};
use crate::computed_torque::ComputedTorque;
use crate::controller::ErrorRate;
use crate::error::SimError;
use crate::plant::Robot;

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

impl ControllerSpec {
    pub(super) fn computed_torque(
        &self,
        plant: &dyn Robot,
        resolved: &mut ControllerSpec,
    ) -> Result<AnyController, SimError> {
        if self.derivative != ErrorRate::Rate {
            return Err(bad(
                "controller.derivative",
                "computed torque imposes its error dynamics with ė = q̇_d − q̇; remove it",
            ));
        }
        let spec = self.computed_torque.clone().unwrap_or_default();
        let n = plant.sizes().joints;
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
        let model = if plant.is_free() {
            if let Some(g) = self.gravity_model_g {
                return Err(bad(
                    "controller.gravity_model_g",
                    format!(
                        "got {g:?}, but on a free-floating base computed torque inverts the \
                         zero-momentum dynamics, which have no gravity; remove it"
                    ),
                ));
            }
            resolved.gravity_model_g = None;
            plant.on_base(Base::ORBIT)?
        } else {
            // The plant's own gravity unless told otherwise (the nominal model is exact).
            let g = gravity(
                "controller.gravity_model_g",
                self.gravity_model_g.unwrap_or(plant.gravity()),
            )?;
            resolved.gravity_model_g = Some(g);
            plant.on_base(Base::Fixed { g })?
        };
        resolved.computed_torque = Some(ComputedTorqueSpec {
            natural_frequency: Some(Gains::PerJoint(omega.clone())),
            damping_ratio: Some(Gains::PerJoint(zeta.clone())),
        });
        Ok(AnyController::ComputedTorque(
            ComputedTorque::from_frequency(model, &omega, &zeta),
        ))
    }
}

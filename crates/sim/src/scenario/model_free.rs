//! Building the model-free controllers of `[controller]`: ADRC and TDE, with defaults taken
//! from the arm's inertia at the start, the control period and the actuator limits.

use spacearm_spatial::Base;

use super::controller::{AdrcSpec, AnyController, ControllerSpec, LoopSetting, TdeSpec};
use super::values::{Gains, bad, positive};
use crate::adrc::{Adrc, FalGains};
use crate::error::SimError;
use crate::plant::Robot;
use crate::tde::Tde;

/// The default ADRC observer is at most this many radians of the sampling rate: ω_o·dt ≤ 0.4.
/// The torque is held over each period, which delays it by dt/2 on average; at the observer's
/// bandwidth that costs ω_o·dt/2 = 0.2 rad (11°) of phase, small enough that the continuous
/// design (all poles at −ω_o) still describes the sampled loop. At dt = 0.01 s: 40 rad/s.
pub const ADRC_OBSERVER_DT: f64 = 0.4;
/// Default ratio ω_o / ω_c: the observer several times faster than the loop it serves, so the
/// loop sees the disturbance estimate settled (Gao's rule of thumb is 3 to 5).
pub const ADRC_OBSERVER_RATIO: f64 = 4.0;
/// With actuator limits, the default ω_c of joint j keeps the feedback linear up to this error,
/// rad: M_jj ω_c² · 0.1 rad ≤ τ_max,j, so a 0.1 rad (5.7°) error asks for at most the whole
/// actuator and the loop does not saturate where its pole placement is meant to hold.
pub const ADRC_LINEAR_ERROR: f64 = 0.1;
/// Default TDE bandwidth ω_n, rad/s.
pub const TDE_BANDWIDTH: f64 = 10.0;
/// Default TDE inertia estimate as a fraction of the inertia each joint feels on the ground.
pub const TDE_INERTIA_FRACTION: f64 = 0.5;

/// The inertia each joint feels at `q` with the others held: the diagonal of the ground
/// model's mass matrix (the arm bolted down, whatever its mount now).
fn nominal_inertia(plant: &dyn Robot, q: &[f64]) -> Result<Vec<f64>, SimError> {
    plant.on_base(Base::Fixed { g: 0.0 })?.inertia_diagonal(q)
}

/// One positive value per joint, `default` per joint when not given.
fn per_joint_positive(
    key: &str,
    given: &Option<Gains>,
    default: Vec<f64>,
) -> Result<Vec<f64>, SimError> {
    let v = match given {
        Some(g) => g.resolve(key, default.len())?,
        None => default,
    };
    for (j, x) in v.iter().enumerate() {
        positive(&format!("{key}[{j}]"), *x)?;
    }
    Ok(v)
}

/// The default ADRC controller bandwidth ω_c per joint: the sampling limit of the observer
/// divided by the observer ratio, ω_c = [`ADRC_OBSERVER_DT`] / ([`ADRC_OBSERVER_RATIO`] dt), and
/// with actuator limits no more than √(τ_max,j / (M_jj · [`ADRC_LINEAR_ERROR`])).
pub fn adrc_controller_bandwidth(inertia: &[f64], setting: LoopSetting) -> Vec<f64> {
    let sampled = ADRC_OBSERVER_DT / (ADRC_OBSERVER_RATIO * setting.dt);
    inertia
        .iter()
        .enumerate()
        .map(|(j, m)| {
            let budget = setting
                .torque_limit
                .and_then(|l| l.get(j))
                .map_or(f64::INFINITY, |t| (t / (m * ADRC_LINEAR_ERROR)).sqrt());
            sampled.min(budget)
        })
        .collect()
}

impl ControllerSpec {
    pub(super) fn adrc(
        &self,
        plant: &dyn Robot,
        q_start: &[f64],
        setting: LoopSetting,
        resolved: &mut ControllerSpec,
    ) -> Result<AnyController, SimError> {
        let spec = self.adrc.clone().unwrap_or_default();
        let inertia = nominal_inertia(plant, q_start)?;
        let wc = per_joint_positive(
            "controller.adrc.controller_bandwidth",
            &spec.controller_bandwidth,
            adrc_controller_bandwidth(&inertia, setting),
        )?;
        let wo = per_joint_positive(
            "controller.adrc.observer_bandwidth",
            &spec.observer_bandwidth,
            wc.iter().map(|w| ADRC_OBSERVER_RATIO * w).collect(),
        )?;
        let b0 = per_joint_positive(
            "controller.adrc.b0",
            &spec.b0,
            inertia.iter().map(|i| 1.0 / i).collect(),
        )?;
        let fal = match spec.fal_delta {
            None => None,
            Some(delta) => Some(FalGains {
                delta: positive("controller.adrc.fal_delta", delta)?,
            }),
        };
        resolved.adrc = Some(AdrcSpec {
            controller_bandwidth: Some(Gains::PerJoint(wc.clone())),
            observer_bandwidth: Some(Gains::PerJoint(wo.clone())),
            b0: Some(Gains::PerJoint(b0.clone())),
            fal_delta: spec.fal_delta,
        });
        Ok(AnyController::Adrc(Adrc {
            b0,
            observer_bandwidth: wo,
            controller_bandwidth: wc,
            fal,
        }))
    }

    pub(super) fn tde(
        &self,
        plant: &dyn Robot,
        q_start: &[f64],
        resolved: &mut ControllerSpec,
    ) -> Result<AnyController, SimError> {
        let spec = self.tde.clone().unwrap_or_default();
        let n = plant.sizes().joints;
        let nominal = nominal_inertia(plant, q_start)?;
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
        resolved.tde = Some(TdeSpec {
            inertia: Some(Gains::PerJoint(inertia.clone())),
            bandwidth: Some(Gains::PerJoint(bandwidth.clone())),
        });
        Ok(AnyController::Tde(Tde { inertia, bandwidth }))
    }
}

//! `kind = "adrc"`: beyond the paper, model-free active disturbance rejection control, an
//! extended state observer per joint. Defaults come from the arm: b₀ from the inertia each
//! joint feels on the ground at the start, ω_c from the sampling rate and the actuators,
//! ω_o = 4 ω_c.

pub mod law;

use serde::{Deserialize, Serialize};

use super::{BuildContext, Built, Kind, nominal_inertia, per_joint_positive};
use crate::error::SimError;
use crate::values::{Gains, positive};
use law::{Adrc, FalGains};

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
/// The default ADRC controller bandwidth ω_c per joint: the sampling limit of the observer
/// divided by the observer ratio, ω_c = [`ADRC_OBSERVER_DT`] / ([`ADRC_OBSERVER_RATIO`] dt), and
/// with actuator limits no more than √(τ_max,j / (M_jj · [`ADRC_LINEAR_ERROR`])).
pub fn adrc_controller_bandwidth(inertia: &[f64], cx: &BuildContext) -> Vec<f64> {
    let sampled = ADRC_OBSERVER_DT / (ADRC_OBSERVER_RATIO * cx.dt);
    inertia
        .iter()
        .enumerate()
        .map(|(j, m)| {
            let budget = cx
                .torque_limit
                .and_then(|l| l.get(j))
                .map_or(f64::INFINITY, |t| (t / (m * ADRC_LINEAR_ERROR)).sqrt());
            sampled.min(budget)
        })
        .collect()
}

/// `[controller.adrc]`: bandwidths and the nominal input gain. Defaults come from the arm: b₀
/// from the inertia each joint feels on the ground at the start; ω_c = 10 rad/s, ω_o = 4 ω_c.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, Default)]
#[serde(deny_unknown_fields, default)]
pub struct AdrcSettings {
    /// Controller bandwidth ω_c, rad/s: one number or one per joint.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub controller_bandwidth: Option<Gains>,
    /// Observer bandwidth ω_o, rad/s.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub observer_bandwidth: Option<Gains>,
    /// Nominal input gain b₀, 1/(kg·m²).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub b0: Option<Gains>,
    /// Width δ of fal's linear zone, rad: given, the observer uses Han's nonlinear gains.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub fal_delta: Option<f64>,
}

/// `kind = "adrc"`: `[controller.adrc]`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, Default)]
#[serde(deny_unknown_fields)]
pub struct AdrcSpec {
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub adrc: Option<AdrcSettings>,
}

impl Kind for AdrcSpec {
    const KIND: &'static str = "adrc";
    const DESCRIPTION: &'static str = "ADRC (linear ESO)";

    fn build(&self, cx: &BuildContext) -> Result<Built<Self>, SimError> {
        let spec = self.adrc.clone().unwrap_or_default();
        let inertia = nominal_inertia(cx.plant, cx.q_start)?;
        let wc = per_joint_positive(
            "controller.adrc.controller_bandwidth",
            &spec.controller_bandwidth,
            adrc_controller_bandwidth(&inertia, cx),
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
        let resolved = AdrcSettings {
            controller_bandwidth: Some(Gains::PerJoint(wc.clone())),
            observer_bandwidth: Some(Gains::PerJoint(wo.clone())),
            b0: Some(Gains::PerJoint(b0.clone())),
            fal_delta: spec.fal_delta,
        };
        Ok(Built {
            controller: Box::new(Adrc {
                b0,
                observer_bandwidth: wo,
                controller_bandwidth: wc,
                fal,
            }),
            resolved: AdrcSpec {
                adrc: Some(resolved),
            },
        })
    }
}

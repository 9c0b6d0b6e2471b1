//! Where the study's controllers must track: the three environments of the paper's question,
//! and the perturbations of the robustness check.

use crate::{RELEASE_AT, params};
use spacearm_scenario::{
    BaseKind, BodyScales, Gains, Perturbation, ReleaseSpec, Scenario, SensorSpec,
};
use spacearm_sim::controllers::ControllerSection;

/// An environment every controller must serve with the same settings.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Environment {
    /// Bolted to the ground at 9.8 m/s², 10 s.
    Ground,
    /// Free-floating, no gravity, 10 s.
    Orbit,
    /// 10 s on the ground, released, 10 s free-floating: one run.
    Release,
}

impl Environment {
    /// The three environments, in table order.
    pub const ALL: [Environment; 3] = [
        Environment::Ground,
        Environment::Orbit,
        Environment::Release,
    ];

    /// The name tables and scenario names use.
    pub fn name(self) -> &'static str {
        match self {
            Environment::Ground => "ground",
            Environment::Orbit => "orbit",
            Environment::Release => "release",
        }
    }
}

/// Standard deviation of the angle noise of the robustness check, rad (about a 16-bit encoder).
pub const ANGLE_NOISE: f64 = 1e-4;

/// A change to the plant or the loop that the tuned controllers did not see.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Variant {
    /// As tuned.
    Nominal,
    /// Every body's mass and inertia +20 %.
    Heavier,
    /// Every body's mass and inertia −20 %.
    Lighter,
    /// A 5 kg point mass at the end effector.
    Payload,
    /// Noise on the measured angles (σ = [`ANGLE_NOISE`]), and on the rates the same noise
    /// differenced over the control period, (n_k − n_{k−1})/dt, as a rate differenced from the
    /// angles carries.
    Noise,
    /// A control period of 0.02 s instead of 0.01 s (the plant still integrated at 0.01 s).
    SlowControl,
}

impl Variant {
    /// Every variant, [`Variant::Nominal`] first.
    pub const ALL: [Variant; 6] = [
        Variant::Nominal,
        Variant::Heavier,
        Variant::Lighter,
        Variant::Payload,
        Variant::Noise,
        Variant::SlowControl,
    ];

    /// The label tables use.
    pub fn name(self) -> &'static str {
        match self {
            Variant::Nominal => "nominal",
            Variant::Heavier => "mass+20%",
            Variant::Lighter => "mass-20%",
            Variant::Payload => "payload 5 kg",
            Variant::Noise => "q noise 1e-4",
            Variant::SlowControl => "dt 0.02",
        }
    }

    fn apply(self, s: &mut Scenario) {
        let perturb = |s: &mut Scenario, p: Perturbation| s.plant.perturbation = Some(p);
        match self {
            Variant::Nominal => {}
            Variant::Heavier | Variant::Lighter => {
                let k = if self == Variant::Heavier { 1.2 } else { 0.8 };
                perturb(
                    s,
                    Perturbation {
                        mass_scale: k,
                        inertia_scale: BodyScales::All(k),
                        ..Perturbation::default()
                    },
                );
            }
            Variant::Payload => perturb(
                s,
                Perturbation {
                    payload_mass: 5.0,
                    ..Perturbation::default()
                },
            ),
            Variant::Noise => {
                s.sensor = Some(SensorSpec {
                    q_noise: ANGLE_NOISE,
                    qd_noise: 0.0,
                    qd_differenced: true,
                    seed: 1,
                });
            }
            Variant::SlowControl => {
                s.simulation.substeps *= 2;
                s.simulation.dt *= 2.0;
            }
        }
    }
}

/// The scenario of one run: the paper's arm, circle and settings, `controller` with the
/// actuators limited to `torque_limit`, in `env`, changed by `variant`.
pub fn scenario(
    name: &str,
    controller: &ControllerSection,
    torque_limit: &[f64],
    env: Environment,
    variant: Variant,
) -> Scenario {
    let (base, g) = match env {
        Environment::Orbit => (BaseKind::Free, None),
        Environment::Ground | Environment::Release => (BaseKind::Fixed, Some(params::G)),
    };
    let description = format!("study: {name} in {}, {}", env.name(), variant.name());
    let mut s = crate::paper_scenario(
        &format!("study-{name}-{}", env.name()),
        &description,
        base,
        g,
        controller.clone(),
    );
    s.plant.torque_limit = Some(Gains::PerJoint(torque_limit.to_vec()));
    if env == Environment::Release {
        s.simulation.duration = 2.0 * RELEASE_AT;
        s.release = Some(ReleaseSpec { at: RELEASE_AT });
    }
    variant.apply(&mut s);
    s
}

//! `[controller]`: which controller, its gains, and the fuzzy scheduler or gravity estimate.

use serde::{Deserialize, Serialize};
use spacearm_fuzzy::{Engine, EngineOptions, Resolution};
use spacearm_model::Model;

use super::Resources;
use super::values::{Gains, bad, finite, gravity, non_negative};
use crate::controller::{AdaptiveGravityPid, ErrorRate, GravityModel, Pid};
use crate::error::SimError;
use crate::fuzzy_pid::{FuzzyPid, FuzzyPidParams, GainFloor, TableAssignment};
use crate::paper::params;

/// The fuzzy systems shipped with spacearm, by preset name (`fis = "preset:<name>"`).
pub const FIS_PRESETS: &[(&str, &str)] = &[
    ("paper", include_str!("../../../../presets/fuzzy_pid.fis")),
    (
        "classic-ranges",
        include_str!("../../../../presets/fuzzy_pid_classic_ranges.fis"),
    ),
];

/// Text of a shipped fuzzy system.
pub fn fis_preset(name: &str) -> Option<&'static str> {
    FIS_PRESETS
        .iter()
        .find(|(n, _)| *n == name)
        .map(|(_, t)| *t)
}

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ControllerKind {
    Pid,
    PidGravity,
    FuzzyPid,
    /// Beyond the paper: PID with a gravity estimate learnt online.
    PidAdaptiveGravity,
}

spacearm_model::keyword_serde!(ControllerKind {
    Pid = "pid",
    PidGravity = "pid-gravity",
    FuzzyPid = "fuzzy-pid",
    PidAdaptiveGravity = "pid-adaptive-gravity"
});

impl ControllerKind {
    pub fn name(self) -> &'static str {
        match self {
            ControllerKind::Pid => "pid",
            ControllerKind::PidGravity => "pid-gravity",
            ControllerKind::FuzzyPid => "fuzzy-pid",
            ControllerKind::PidAdaptiveGravity => "pid-adaptive-gravity",
        }
    }
}

/// `[controller.fuzzy]`: the gain scheduler of a fuzzy PID. Defaults are the paper's.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct FuzzySpec {
    /// `preset:paper` (the default), `preset:classic-ranges`, or a .fis path relative to the scenario.
    pub fis: String,
    pub ke: f64,
    pub kec: f64,
    pub k1: f64,
    pub k2: f64,
    pub k3: f64,
    /// Which printed table drives kp and kd: `as-printed` or `swapped`.
    pub tables: TableAssignment,
    /// The fuzzy input ec: `rate` (ė, rad/s) or `difference` (e_k − e_{k−1}, rad per sample).
    pub ec: ErrorRate,
    /// Clamp ke·e and kec·ec to the input universes.
    pub saturate_inputs: bool,
    /// `none` (gains may go negative, eq. 8 as written) or `zero`.
    pub gain_floor: GainFloor,
    /// Defuzzification: `exact`, `matlab:N` or `midpoint:N`.
    pub resolution: String,
}

impl Default for FuzzySpec {
    fn default() -> Self {
        FuzzySpec {
            fis: "preset:paper".into(),
            ke: params::KE,
            kec: params::KEC,
            k1: params::K1,
            k2: params::K2,
            k3: params::K3,
            tables: TableAssignment::AsPrinted,
            ec: ErrorRate::Rate,
            saturate_inputs: true,
            gain_floor: GainFloor::None,
            resolution: "exact".into(),
        }
    }
}

/// `[controller.adaptive]`: the gravity estimate of `pid-adaptive-gravity`.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct AdaptiveSpec {
    /// Starting estimate ĝ(0), m/s² (the ground value the arm was tuned with).
    pub initial_g: f64,
    /// Adaptation gain γ in dĝ/dt = γ·φ(q)ᵀ(ė + λe).
    pub gain: f64,
    /// λ, 1/s.
    pub lambda: f64,
}

impl Default for AdaptiveSpec {
    fn default() -> Self {
        AdaptiveSpec {
            initial_g: params::G,
            gain: 10.0,
            lambda: 5.0,
        }
    }
}

fn kp0() -> Gains {
    Gains::All(params::KP0)
}
fn ki0() -> Gains {
    Gains::All(params::KI0)
}
fn kd0() -> Gains {
    Gains::All(params::KD0)
}

/// `[controller]`. `kind` is required; the gains default to the paper's.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ControllerSpec {
    pub kind: ControllerKind,
    /// Gains (kp⁰, ki⁰, kd⁰ for a fuzzy PID): one number or one per joint.
    #[serde(default = "kp0")]
    pub kp: Gains,
    #[serde(default = "ki0")]
    pub ki: Gains,
    #[serde(default = "kd0")]
    pub kd: Gains,
    /// Source of ė in the derivative term: `rate` (q̇_d − q̇) or `difference`.
    #[serde(default)]
    pub derivative: ErrorRate,
    /// Gravity of the controller's ground model, m/s². Required meaning for `pid-gravity`
    /// (default 9.8); for `fuzzy-pid` present means "add gravity compensation", absent none.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub gravity_model_g: Option<f64>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub fuzzy: Option<FuzzySpec>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub adaptive: Option<AdaptiveSpec>,
}

impl ControllerSpec {
    /// A controller of `kind` with the paper's gains and nothing else set.
    pub fn paper(kind: ControllerKind) -> Self {
        ControllerSpec {
            kind,
            kp: kp0(),
            ki: ki0(),
            kd: kd0(),
            derivative: ErrorRate::Rate,
            gravity_model_g: None,
            fuzzy: None,
            adaptive: None,
        }
    }
}

/// The controller of a case.
#[derive(Debug, Clone)]
pub enum AnyController {
    Pid(Pid),
    Fuzzy(Box<FuzzyPid>),
    Adaptive(AdaptiveGravityPid),
}

/// Gains resolved per joint.
struct PerJoint {
    kp: Vec<f64>,
    ki: Vec<f64>,
    kd: Vec<f64>,
}

impl ControllerSpec {
    /// The controller for `plant`, and this section resolved (gains per joint, the model's g,
    /// the scheduler or estimate written out).
    pub fn build(
        &self,
        plant: &Model,
        res: &Resources,
    ) -> Result<(AnyController, ControllerSpec), SimError> {
        let n = plant.n_joints();
        let gains = PerJoint {
            kp: self.kp.resolve("controller.kp", n)?,
            ki: self.ki.resolve("controller.ki", n)?,
            kd: self.kd.resolve("controller.kd", n)?,
        };
        let mut resolved = self.clone();
        resolved.kp = Gains::PerJoint(gains.kp.clone());
        resolved.ki = Gains::PerJoint(gains.ki.clone());
        resolved.kd = Gains::PerJoint(gains.kd.clone());
        if self.adaptive.is_some() && self.kind != ControllerKind::PidAdaptiveGravity {
            return Err(bad(
                "controller.adaptive",
                format!(
                    "given for kind = \"{}\"; it applies to \"pid-adaptive-gravity\" only",
                    self.kind.name()
                ),
            ));
        }
        if self.fuzzy.is_some() && self.kind != ControllerKind::FuzzyPid {
            return Err(bad(
                "controller.fuzzy",
                format!(
                    "given for kind = \"{}\"; it applies to \"fuzzy-pid\" only",
                    self.kind.name()
                ),
            ));
        }
        let controller = match self.kind {
            ControllerKind::PidAdaptiveGravity => self.adaptive_pid(plant, gains, &mut resolved)?,
            ControllerKind::Pid | ControllerKind::PidGravity => {
                self.pid(plant, gains, &mut resolved)?
            }
            ControllerKind::FuzzyPid => self.fuzzy_pid(plant, gains, res, &mut resolved)?,
        };
        Ok((controller, resolved))
    }

    fn gravity_model(&self, plant: &Model, g: f64) -> Result<GravityModel, SimError> {
        GravityModel::new(plant, gravity("controller.gravity_model_g", g)?)
    }

    fn pid(
        &self,
        plant: &Model,
        gains: PerJoint,
        resolved: &mut ControllerSpec,
    ) -> Result<AnyController, SimError> {
        let gravity = match (self.kind, self.gravity_model_g) {
            (ControllerKind::Pid, Some(_)) => {
                return Err(bad(
                    "controller.gravity_model_g",
                    "given for kind = \"pid\"; use kind = \"pid-gravity\" for gravity compensation",
                ));
            }
            (ControllerKind::Pid, None) => None,
            (_, g) => {
                let g = g.unwrap_or(params::G);
                resolved.gravity_model_g = Some(g);
                Some(self.gravity_model(plant, g)?)
            }
        };
        Ok(AnyController::Pid(Pid {
            kp: gains.kp,
            ki: gains.ki,
            kd: gains.kd,
            derivative: self.derivative,
            gravity,
        }))
    }

    fn adaptive_pid(
        &self,
        plant: &Model,
        gains: PerJoint,
        resolved: &mut ControllerSpec,
    ) -> Result<AnyController, SimError> {
        if self.fuzzy.is_some() || self.gravity_model_g.is_some() {
            return Err(bad(
                if self.fuzzy.is_some() {
                    "controller.fuzzy"
                } else {
                    "controller.gravity_model_g"
                },
                "given for kind = \"pid-adaptive-gravity\"; its gravity estimate starts at controller.adaptive.initial_g",
            ));
        }
        let a = self.adaptive.unwrap_or_default();
        finite("controller.adaptive.initial_g", a.initial_g)?;
        non_negative("controller.adaptive.gain", a.gain)?;
        non_negative("controller.adaptive.lambda", a.lambda)?;
        resolved.adaptive = Some(a);
        Ok(AnyController::Adaptive(AdaptiveGravityPid {
            pid: Pid {
                kp: gains.kp,
                ki: gains.ki,
                kd: gains.kd,
                derivative: self.derivative,
                gravity: None,
            },
            regressor: GravityModel::new(plant, 1.0)?,
            initial_g: a.initial_g,
            gain: a.gain,
            lambda: a.lambda,
        }))
    }

    fn fuzzy_pid(
        &self,
        plant: &Model,
        gains: PerJoint,
        res: &Resources,
        resolved: &mut ControllerSpec,
    ) -> Result<AnyController, SimError> {
        let f = self.fuzzy.clone().unwrap_or_default();
        let engine = engine(&f, res)?;
        for (key, v) in [
            ("ke", f.ke),
            ("kec", f.kec),
            ("k1", f.k1),
            ("k2", f.k2),
            ("k3", f.k3),
        ] {
            finite(&format!("controller.fuzzy.{key}"), v)?;
        }
        let gravity = match self.gravity_model_g {
            Some(g) => Some(self.gravity_model(plant, g)?),
            None => None,
        };
        let params = FuzzyPidParams {
            kp0: gains.kp,
            ki0: gains.ki,
            kd0: gains.kd,
            ke: f.ke,
            kec: f.kec,
            k1: f.k1,
            k2: f.k2,
            k3: f.k3,
            derivative: self.derivative,
            ec: f.ec,
            saturate_inputs: f.saturate_inputs,
            gain_floor: f.gain_floor,
            tables: f.tables,
            gravity,
        };
        let controller = FuzzyPid::new(params, engine).map_err(|e| match e {
            SimError::Input { reason, .. } => {
                bad("controller.fuzzy.fis", format!("{}: {reason}", f.fis))
            }
            other => other,
        })?;
        resolved.fuzzy = Some(f);
        Ok(AnyController::Fuzzy(Box::new(controller)))
    }
}

/// The fuzzy engine of `[controller.fuzzy]`: a shipped preset or the loaded file's text.
fn engine(f: &FuzzySpec, res: &Resources) -> Result<Engine, SimError> {
    let text = match f.fis.strip_prefix("preset:") {
        Some(name) => fis_preset(name).ok_or_else(|| {
            let names: Vec<&str> = FIS_PRESETS.iter().map(|(n, _)| *n).collect();
            bad(
                "controller.fuzzy.fis",
                format!(
                    "unknown preset \"{name}\", expected one of {}",
                    names.join(", ")
                ),
            )
        })?,
        None => res.fis_text.as_deref().ok_or_else(|| {
            bad(
                "controller.fuzzy.fis",
                format!("\"{}\" was not loaded", f.fis),
            )
        })?,
    };
    let system = spacearm_fuzzy::parse_fis(text)
        .map_err(|e| bad("controller.fuzzy.fis", format!("{}: {e}", f.fis)))?;
    let resolution: Resolution = f
        .resolution
        .parse()
        .map_err(|e| bad("controller.fuzzy.resolution", format!("{e}")))?;
    Engine::new(
        &system,
        EngineOptions {
            resolution,
            ..Default::default()
        },
    )
    .map_err(|e| bad("controller.fuzzy.fis", format!("{}: {e}", f.fis)))
}

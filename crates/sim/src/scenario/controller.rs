//! `[controller]`: which controller, its gains, and the fuzzy scheduler or gravity estimate.

use crate::plant::Robot;
use serde::{Deserialize, Serialize};
use spacearm_fuzzy::{Engine, EngineOptions, Resolution};

use super::Resources;
use super::values::{Gains, bad, finite, gravity, non_negative};
use crate::adrc::Adrc;
use crate::computed_torque::ComputedTorque;
use crate::controller::{AdaptiveGravityPid, ErrorRate, GravityModel, Pid};
use crate::error::SimError;
use crate::fuzzy_pid::{FuzzyPid, FuzzyPidParams, GainFloor, GainScheduling, TableAssignment};
use crate::paper::params;
use crate::tde::Tde;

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
    /// Beyond the paper, model-free: active disturbance rejection control.
    Adrc,
    /// Beyond the paper, model-free: time-delay estimation control.
    Tde,
    /// Beyond the paper, model-based: computed torque (inverse dynamics) from the nominal model.
    ComputedTorque,
}

spacearm_model::keyword_serde!(ControllerKind {
    Pid = "pid",
    PidGravity = "pid-gravity",
    FuzzyPid = "fuzzy-pid",
    PidAdaptiveGravity = "pid-adaptive-gravity",
    Adrc = "adrc",
    Tde = "tde",
    ComputedTorque = "computed-torque"
});

impl ControllerKind {
    pub fn name(self) -> &'static str {
        match self {
            ControllerKind::Pid => "pid",
            ControllerKind::PidGravity => "pid-gravity",
            ControllerKind::FuzzyPid => "fuzzy-pid",
            ControllerKind::PidAdaptiveGravity => "pid-adaptive-gravity",
            ControllerKind::Adrc => "adrc",
            ControllerKind::Tde => "tde",
            ControllerKind::ComputedTorque => "computed-torque",
        }
    }

    /// Whether the controller is a PID with the gains kp, ki, kd.
    pub fn has_pid_gains(self) -> bool {
        !matches!(
            self,
            ControllerKind::Adrc | ControllerKind::Tde | ControllerKind::ComputedTorque
        )
    }

    /// The section holding this kind's own settings, for kinds without PID gains.
    fn section(self) -> &'static str {
        match self {
            ControllerKind::ComputedTorque => "computed_torque",
            other => other.name(),
        }
    }
}

/// `[controller.fuzzy]`: the gain scheduler of a fuzzy PID. Defaults are the paper's.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct FuzzySpec {
    /// `preset:paper` (the default), `preset:classic-ranges`, or a .fis, .fll or .fcl path relative
    /// to the scenario (the format by the extension; anything else reads as .fis).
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
    /// `absolute` (eq. 8: kp = kp⁰ + k1·ΔKp) or `relative` (kp = kp⁰·(1 + k1·ΔKp)).
    pub scheduling: GainScheduling,
    /// The least firing strength at which a rule fires, in [0, 1]; unset, 0 (MATLAB's
    /// evalfis). fuzzylite 6 skips rules below 1e-6.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub firing_threshold: Option<f64>,
    /// Whose mom, som and lom: `matlab` or `fuzzylite` (6); unset, the file's (fuzzylite for
    /// FLL and FCL, matlab for a .fis).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub maxima: Option<String>,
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
            scheduling: GainScheduling::Absolute,
            firing_threshold: None,
            maxima: None,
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

/// `[controller.adrc]`: bandwidths and the nominal input gain. Defaults come from the arm: b₀
/// from the inertia each joint feels on the ground at the start; ω_c = 10 rad/s, ω_o = 4 ω_c.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, Default)]
#[serde(deny_unknown_fields, default)]
pub struct AdrcSpec {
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

/// `[controller.tde]`. Defaults: M̄ half the inertia each joint feels on the ground at the
/// start (TDE needs M̄ below the true inertia, which is lower in orbit), ω_n = 10 rad/s.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, Default)]
#[serde(deny_unknown_fields, default)]
pub struct TdeSpec {
    /// Constant inertia estimate M̄, kg·m²: one number or one per joint.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub inertia: Option<Gains>,
    /// Bandwidth ω_n of the error dynamics, rad/s.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub bandwidth: Option<Gains>,
}

/// `[controller.computed_torque]`: K_p = ω_n², K_d = 2ζω_n per joint.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, Default)]
#[serde(deny_unknown_fields, default)]
pub struct ComputedTorqueSpec {
    /// ω_n, rad/s: one number or one per joint.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub natural_frequency: Option<Gains>,
    /// ζ (dimensionless): one number or one per joint.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub damping_ratio: Option<Gains>,
}

/// `[controller]`. `kind` is required; the PIDs' gains default to the paper's.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ControllerSpec {
    pub kind: ControllerKind,
    /// Gains of the PIDs (kp⁰, ki⁰, kd⁰ for a fuzzy PID): one number or one per joint.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub kp: Option<Gains>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub ki: Option<Gains>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub kd: Option<Gains>,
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
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub adrc: Option<AdrcSpec>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub tde: Option<TdeSpec>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub computed_torque: Option<ComputedTorqueSpec>,
}

impl ControllerSpec {
    /// A controller of `kind` with nothing set: every value at its default (the model-free
    /// kinds have no PID gains).
    pub fn bare(kind: ControllerKind) -> Self {
        ControllerSpec {
            kp: None,
            ki: None,
            kd: None,
            ..ControllerSpec::paper(kind)
        }
    }

    /// A controller of `kind` with the paper's gains and nothing else set.
    pub fn paper(kind: ControllerKind) -> Self {
        ControllerSpec {
            kind,
            kp: Some(Gains::All(params::KP0)),
            ki: Some(Gains::All(params::KI0)),
            kd: Some(Gains::All(params::KD0)),
            derivative: ErrorRate::Rate,
            gravity_model_g: None,
            fuzzy: None,
            adaptive: None,
            adrc: None,
            tde: None,
            computed_torque: None,
        }
    }
}

/// What the loop around a controller sets: the control period and the actuator limits.
#[derive(Debug, Clone, Copy)]
pub struct LoopSetting<'a> {
    /// Control period, s.
    pub dt: f64,
    /// Largest |τ| per joint, N·m, if the actuators saturate.
    pub torque_limit: Option<&'a [f64]>,
}

/// The controller of a case.
#[derive(Debug, Clone)]
pub enum AnyController {
    Pid(Pid),
    Fuzzy(Box<FuzzyPid>),
    Adaptive(AdaptiveGravityPid),
    Adrc(Adrc),
    Tde(Tde),
    ComputedTorque(ComputedTorque),
}

impl AnyController {
    /// The controller, whatever its kind, as the closed loop runs it.
    pub fn as_dyn(&self) -> &dyn crate::controller::DynController {
        match self {
            AnyController::Pid(c) => c,
            AnyController::Fuzzy(c) => c.as_ref(),
            AnyController::Adaptive(c) => c,
            AnyController::Adrc(c) => c,
            AnyController::Tde(c) => c,
            AnyController::ComputedTorque(c) => c,
        }
    }
}

/// Gains resolved per joint.
struct PerJoint {
    kp: Vec<f64>,
    ki: Vec<f64>,
    kd: Vec<f64>,
}

impl ControllerSpec {
    /// The controller for `plant` in a loop of `setting` (ADRC's defaults depend on it), and
    /// this section resolved (gains per joint, the model's g,
    /// the scheduler or estimate written out).
    pub fn build(
        &self,
        plant: &dyn Robot,
        res: &Resources,
        q_start: &[f64],
        setting: LoopSetting,
    ) -> Result<(AnyController, ControllerSpec), SimError> {
        self.check_sections()?;
        let mut resolved = self.clone();
        let controller = match self.kind {
            ControllerKind::Adrc => self.adrc(plant, q_start, setting, &mut resolved)?,
            ControllerKind::Tde => self.tde(plant, q_start, &mut resolved)?,
            ControllerKind::ComputedTorque => self.computed_torque(plant, &mut resolved)?,
            kind => {
                let gains = self.pid_gains(plant.sizes().joints, &mut resolved)?;
                match kind {
                    ControllerKind::PidAdaptiveGravity => {
                        self.adaptive_pid(plant, gains, &mut resolved)?
                    }
                    ControllerKind::FuzzyPid => self.fuzzy_pid(plant, gains, res, &mut resolved)?,
                    _ => self.pid(plant, gains, &mut resolved)?,
                }
            }
        };
        Ok((controller, resolved))
    }

    /// Each optional section belongs to one kind; the gains to the PIDs.
    fn check_sections(&self) -> Result<(), SimError> {
        let kind = self.kind;
        let sections = [
            (
                "controller.adaptive",
                self.adaptive.is_some(),
                ControllerKind::PidAdaptiveGravity,
            ),
            (
                "controller.fuzzy",
                self.fuzzy.is_some(),
                ControllerKind::FuzzyPid,
            ),
            ("controller.adrc", self.adrc.is_some(), ControllerKind::Adrc),
            ("controller.tde", self.tde.is_some(), ControllerKind::Tde),
            (
                "controller.computed_torque",
                self.computed_torque.is_some(),
                ControllerKind::ComputedTorque,
            ),
        ];
        if let Some((key, _, owner)) = sections
            .iter()
            .find(|(_, given, owner)| *given && *owner != kind)
        {
            return Err(bad(
                *key,
                format!(
                    "given for kind = \"{}\"; it applies to \"{}\" only",
                    kind.name(),
                    owner.name()
                ),
            ));
        }
        if !kind.has_pid_gains() {
            let given = [("kp", &self.kp), ("ki", &self.ki), ("kd", &self.kd)];
            if let Some((key, _)) = given.iter().find(|(_, g)| g.is_some()) {
                return Err(bad(
                    format!("controller.{key}"),
                    format!(
                        "given for kind = \"{}\", which has no PID gains; see [controller.{}]",
                        kind.name(),
                        kind.section()
                    ),
                ));
            }
            if self.gravity_model_g.is_some() && kind != ControllerKind::ComputedTorque {
                return Err(bad(
                    "controller.gravity_model_g",
                    format!("given for kind = \"{}\", which is model-free", kind.name()),
                ));
            }
        }
        Ok(())
    }

    /// The PID gains per joint (the paper's where not given), written out in `resolved`.
    fn pid_gains(&self, n: usize, resolved: &mut ControllerSpec) -> Result<PerJoint, SimError> {
        let resolve = |key: &str, g: &Option<Gains>, paper: f64| {
            g.as_ref().unwrap_or(&Gains::All(paper)).resolve(key, n)
        };
        let gains = PerJoint {
            kp: resolve("controller.kp", &self.kp, params::KP0)?,
            ki: resolve("controller.ki", &self.ki, params::KI0)?,
            kd: resolve("controller.kd", &self.kd, params::KD0)?,
        };
        resolved.kp = Some(Gains::PerJoint(gains.kp.clone()));
        resolved.ki = Some(Gains::PerJoint(gains.ki.clone()));
        resolved.kd = Some(Gains::PerJoint(gains.kd.clone()));
        Ok(gains)
    }

    fn gravity_model(&self, plant: &dyn Robot, g: f64) -> Result<GravityModel, SimError> {
        ground_gravity(plant, gravity("controller.gravity_model_g", g)?)
    }

    fn pid(
        &self,
        plant: &dyn Robot,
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
        plant: &dyn Robot,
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
            regressor: ground_gravity(plant, 1.0)?,
            initial_g: a.initial_g,
            gain: a.gain,
            lambda: a.lambda,
        }))
    }

    fn fuzzy_pid(
        &self,
        plant: &dyn Robot,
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
            scheduling: f.scheduling,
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

/// The ground gravity model of `plant` with gravity `g`.
fn ground_gravity(plant: &dyn Robot, g: f64) -> Result<GravityModel, SimError> {
    GravityModel::new(plant, g)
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
    // .fis, .fll or .fcl by the file's extension (presets are .fis).
    let format =
        spacearm_fuzzy::Format::from_extension(&f.fis).unwrap_or(spacearm_fuzzy::Format::Fis);
    let doc = spacearm_fuzzy::parse(text, format)
        .map_err(|e| bad("controller.fuzzy.fis", format!("{}: {e}", f.fis)))?;
    let resolution: Resolution = f
        .resolution
        .parse()
        .map_err(|e| bad("controller.fuzzy.resolution", format!("{e}")))?;
    let file = doc.options();
    let firing_threshold = match f.firing_threshold {
        None => file.firing_threshold,
        Some(t) if (0.0..=1.0).contains(&t) => t,
        Some(t) => {
            return Err(bad(
                "controller.fuzzy.firing_threshold",
                format!("got {t:?}, expected a number in [0, 1] (fuzzylite 6's is 1e-6)"),
            ));
        }
    };
    let maxima = match &f.maxima {
        None => file.maxima,
        Some(m) => m.parse().map_err(|e| bad("controller.fuzzy.maxima", e))?,
    };
    let options = EngineOptions {
        resolution,
        firing_threshold,
        maxima,
        ..file
    };
    Engine::new(&doc.system, options)
        .map_err(|e| bad("controller.fuzzy.fis", format!("{}: {e}", f.fis)))
}

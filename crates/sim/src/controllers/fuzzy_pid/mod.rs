//! `kind = "fuzzy-pid"`: the paper's fuzzy PID (eq. 8), its gains retuned online per joint by
//! a fuzzy system read from a MATLAB `.fis` (or FLL, FCL) file, optionally with a ground
//! gravity model. Defaults are the paper's.

pub mod law;

use std::collections::BTreeMap;

use serde::{Deserialize, Serialize};
use spacearm_fuzzy::{Engine, EngineOptions, Resolution};

use super::pid::PidGains;
use super::{BuildContext, Built, Kind};
use crate::controller::{ErrorRate, GravityModel};
use crate::error::SimError;
use crate::paper::params;
use crate::values::{Gains, bad, finite, gravity};
use law::{FuzzyPid, FuzzyPidParams, GainFloor, GainScheduling, TableAssignment};

/// The key of the fuzzy system's file.
const FIS_KEY: &str = "controller.fuzzy.fis";

/// The fuzzy systems shipped with spacearm, by preset name (`fis = "preset:<name>"`).
pub const FIS_PRESETS: &[(&str, &str)] = &[
    (
        "paper",
        include_str!("../../../../../presets/fuzzy_pid.fis"),
    ),
    (
        "classic-ranges",
        include_str!("../../../../../presets/fuzzy_pid_classic_ranges.fis"),
    ),
];

/// Text of a shipped fuzzy system.
pub fn fis_preset(name: &str) -> Option<&'static str> {
    FIS_PRESETS
        .iter()
        .find(|(n, _)| *n == name)
        .map(|(_, t)| *t)
}

/// `[controller.fuzzy]`: the gain scheduler of a fuzzy PID. Defaults are the paper's.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct FuzzySettings {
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

impl Default for FuzzySettings {
    fn default() -> Self {
        FuzzySettings {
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

/// `kind = "fuzzy-pid"`: kp⁰, ki⁰, kd⁰ (the gains the scheduler moves), the ground gravity
/// model when `gravity_model_g` is given, and `[controller.fuzzy]`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct FuzzyPidSpec {
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub kp: Option<Gains>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub ki: Option<Gains>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub kd: Option<Gains>,
    #[serde(default)]
    pub derivative: ErrorRate,
    /// Present: add G(q; g_model) of a ground model (absent, as in the paper: none).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub gravity_model_g: Option<f64>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub fuzzy: Option<FuzzySettings>,
}

impl FuzzyPidSpec {
    /// The paper's fuzzy PID: its gains, the paper's fuzzy system and scalings.
    pub fn paper() -> Self {
        let g = PidGains::paper();
        FuzzyPidSpec {
            kp: g.kp,
            ki: g.ki,
            kd: g.kd,
            derivative: ErrorRate::Rate,
            gravity_model_g: None,
            fuzzy: Some(FuzzySettings::default()),
        }
    }

    pub fn gains(&self) -> PidGains {
        PidGains {
            kp: self.kp.clone(),
            ki: self.ki.clone(),
            kd: self.kd.clone(),
        }
    }

    /// The settings of `[controller.fuzzy]`, created at their defaults when absent.
    pub fn fuzzy_mut(&mut self) -> &mut FuzzySettings {
        self.fuzzy.get_or_insert_with(FuzzySettings::default)
    }
}

impl Kind for FuzzyPidSpec {
    const KIND: &'static str = "fuzzy-pid";
    const DESCRIPTION: &'static str = "fuzzy PID (eq. 8)";

    fn build(&self, cx: &BuildContext) -> Result<Built<Self>, SimError> {
        let (gains, written) = self.gains().resolve(cx.joints())?;
        let f = self.fuzzy.clone().unwrap_or_default();
        let engine = engine(&f, cx.files)?;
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
            Some(g) => Some(GravityModel::new(
                cx.plant,
                gravity("controller.gravity_model_g", g)?,
            )?),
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
            SimError::Input { reason, .. } => bad(FIS_KEY, format!("{}: {reason}", f.fis)),
            other => other,
        })?;
        Ok(Built {
            controller: Box::new(controller),
            resolved: FuzzyPidSpec {
                kp: written.kp,
                ki: written.ki,
                kd: written.kd,
                fuzzy: Some(f),
                ..self.clone()
            },
        })
    }

    /// The fuzzy system's file, unless it is a shipped preset.
    fn files(&self) -> Vec<(&'static str, &str)> {
        self.fuzzy
            .as_ref()
            .map(|f| f.fis.as_str())
            .filter(|f| !f.starts_with("preset:"))
            .map(|f| (FIS_KEY, f))
            .into_iter()
            .collect()
    }

    fn set_file(&mut self, key: &str, path: String) {
        if let (FIS_KEY, Some(f)) = (key, self.fuzzy.as_mut()) {
            f.fis = path;
        }
    }

    fn gravity_model_g(&self) -> Option<f64> {
        self.gravity_model_g
    }
}

/// The fuzzy engine of `[controller.fuzzy]`: a shipped preset or the loaded file's text.
fn engine(f: &FuzzySettings, files: &BTreeMap<String, String>) -> Result<Engine, SimError> {
    let text = match f.fis.strip_prefix("preset:") {
        Some(name) => fis_preset(name).ok_or_else(|| {
            let names: Vec<&str> = FIS_PRESETS.iter().map(|(n, _)| *n).collect();
            bad(
                FIS_KEY,
                format!(
                    "unknown preset \"{name}\", expected one of {}",
                    names.join(", ")
                ),
            )
        })?,
        None => files
            .get(FIS_KEY)
            .map(String::as_str)
            .ok_or_else(|| bad(FIS_KEY, format!("\"{}\" was not loaded", f.fis)))?,
    };
    // .fis, .fll or .fcl by the file's extension (presets are .fis).
    let format =
        spacearm_fuzzy::Format::from_extension(&f.fis).unwrap_or(spacearm_fuzzy::Format::Fis);
    let doc =
        spacearm_fuzzy::parse(text, format).map_err(|e| bad(FIS_KEY, format!("{}: {e}", f.fis)))?;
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
    Engine::new(&doc.system, options).map_err(|e| bad(FIS_KEY, format!("{}: {e}", f.fis)))
}

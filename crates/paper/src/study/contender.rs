//! The controllers of the study and the parameters the tuner may move for each.

use spacearm_sim::controllers::adaptive::AdaptiveGravitySpec;
use spacearm_sim::controllers::adrc::{AdrcSettings, AdrcSpec};
use spacearm_sim::controllers::fuzzy_pid::law::{GainFloor, GainScheduling};
use spacearm_sim::controllers::fuzzy_pid::{FuzzyPidSpec, FuzzySettings};
use spacearm_sim::controllers::pid::{PidGravitySpec, PidSpec};
use spacearm_sim::controllers::tde::{TdeSettings, TdeSpec};
use spacearm_sim::controllers::{ControllerSection, Kind};
use spacearm_sim::error::SimError;

/// One controller of the study, from its starting point to what the tuner moves.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Contender {
    /// PID, no model of anything.
    Pid,
    /// PID with the ground's 9.8 m/s² gravity model (the paper's baseline).
    PidGravity,
    /// The paper's fuzzy PID (eq. 8 as written, absolute scheduling), its kp⁰, ki⁰, kd⁰ tuned.
    PaperFuzzy,
    /// PID whose gravity compensation learns g online (needs the arm's gravity regressor).
    AdaptiveGravity,
    /// Linear ADRC: an extended state observer per joint.
    Adrc,
    /// Time-delay estimation control.
    Tde,
    /// The fuzzy PID with relative scheduling, its gains, scalings and input gains tuned.
    TunedFuzzy,
}

impl Contender {
    /// Every contender, in the study's table order.
    pub const ALL: [Contender; 7] = [
        Contender::Pid,
        Contender::PidGravity,
        Contender::PaperFuzzy,
        Contender::AdaptiveGravity,
        Contender::Adrc,
        Contender::Tde,
        Contender::TunedFuzzy,
    ];

    /// The name presets and tables use.
    pub fn name(self) -> &'static str {
        match self {
            Contender::Pid => "pid",
            Contender::PidGravity => "pid-gravity",
            Contender::PaperFuzzy => "fuzzy-pid-paper",
            Contender::AdaptiveGravity => "pid-adaptive-gravity",
            Contender::Adrc => "adrc",
            Contender::Tde => "tde",
            Contender::TunedFuzzy => "fuzzy-pid-relative",
        }
    }

    /// The contender of a [`Contender::name`], if any.
    pub fn from_name(name: &str) -> Option<Contender> {
        Contender::ALL.into_iter().find(|c| c.name() == name)
    }

    /// A short label for tables.
    pub fn description(self) -> &'static str {
        match self {
            Contender::Pid => "PID",
            Contender::PidGravity => "PID + 9.8 m/s² gravity model",
            Contender::PaperFuzzy => "fuzzy PID, eq. 8 (absolute scheduling)",
            Contender::AdaptiveGravity => "PID + adaptive gravity estimate",
            Contender::Adrc => "ADRC (linear ESO)",
            Contender::Tde => "TDE",
            Contender::TunedFuzzy => "fuzzy PID, relative scheduling",
        }
    }

    /// Whether the controller needs no model of the arm's dynamics. ADRC's b₀ and TDE's M̄ are
    /// one constant per joint (a gain, not a model); the gravity model and the adaptive
    /// estimate need the arm's gravity regressor.
    pub fn model_free(self) -> bool {
        !matches!(self, Contender::PidGravity | Contender::AdaptiveGravity)
    }

    /// The starting point: the paper's gains, or the documented defaults.
    pub fn start(self) -> ControllerSection {
        match self {
            Contender::Pid => ControllerSection::new(PidSpec::paper()),
            Contender::PidGravity => ControllerSection::new(PidGravitySpec::paper()),
            Contender::PaperFuzzy => crate::fuzzy_pid(),
            Contender::AdaptiveGravity => ControllerSection::new(AdaptiveGravitySpec::paper()),
            Contender::Adrc => ControllerSection::new(AdrcSpec {
                adrc: Some(AdrcSettings::default()),
            }),
            Contender::Tde => ControllerSection::new(TdeSpec {
                tde: Some(TdeSettings::default()),
            }),
            Contender::TunedFuzzy => ControllerSection::new(FuzzyPidSpec {
                fuzzy: Some(FuzzySettings {
                    scheduling: GainScheduling::Relative,
                    // Relative scalings of ±30 % keep every gain positive; the floor makes
                    // that hold whatever the tuner picks.
                    k2: 0.1,
                    k3: 0.1,
                    gain_floor: GainFloor::Zero,
                    ..FuzzySettings::default()
                }),
                ..FuzzyPidSpec::paper()
            }),
        }
    }

    /// What the tuner moves for an arm of `joints` joints, in order: every key a dotted
    /// scenario key with its range.
    pub fn knobs(self, joints: usize) -> Vec<Knob> {
        let per_joint = |name: &str, range: (f64, f64)| {
            (0..joints)
                .map(|j| Knob::new(format!("controller.{name}[{j}]"), range))
                .collect::<Vec<_>>()
        };
        let one =
            |name: &str, range: (f64, f64)| vec![Knob::new(format!("controller.{name}"), range)];
        let pid = || {
            [
                per_joint("kp", KP),
                per_joint("ki", KI),
                per_joint("kd", KD),
            ]
            .concat()
        };
        match self {
            Contender::Pid | Contender::PidGravity | Contender::PaperFuzzy => pid(),
            Contender::AdaptiveGravity => [
                pid(),
                one("adaptive.gain", (1e-2, 1e3)),
                one("adaptive.lambda", (0.1, 100.0)),
            ]
            .concat(),
            Contender::Adrc => [
                per_joint("adrc.controller_bandwidth", BANDWIDTH),
                per_joint("adrc.observer_bandwidth", (2.0, 300.0)),
                per_joint("adrc.b0", (1e-2, 100.0)),
            ]
            .concat(),
            Contender::Tde => [
                per_joint("tde.inertia", (1e-2, 20.0)),
                per_joint("tde.bandwidth", BANDWIDTH),
            ]
            .concat(),
            Contender::TunedFuzzy => [
                pid(),
                one("fuzzy.k1", SCALING),
                one("fuzzy.k2", SCALING),
                one("fuzzy.k3", SCALING),
                one("fuzzy.ke", (0.1, 1000.0)),
                one("fuzzy.kec", (0.01, 100.0)),
            ]
            .concat(),
        }
    }
}

/// Ranges searched, in the key's unit. Wide enough that the actuator budget, not the box, is
/// what stops the gains: kp = 1e4 N·m/rad asks for the whole 60 N·m at 6 mrad. Bandwidths stay
/// below 1/(2 dt) = 50 rad/s for the loop and 300 rad/s for observers.
const KP: (f64, f64) = (1.0, 1e4);
const KI: (f64, f64) = (1e-2, 1e4);
const KD: (f64, f64) = (0.1, 1e3);
const BANDWIDTH: (f64, f64) = (1.0, 50.0);
/// Relative scalings: |ΔK| ≤ 3, so 1/3 is the largest that never reverses a gain.
const SCALING: (f64, f64) = (1e-3, 1.0 / 3.0);

/// One tuned parameter: a dotted scenario key and its range. Every one is positive and spans
/// decades, so the tuner moves its logarithm between the bounds.
#[derive(Debug, Clone, PartialEq)]
pub struct Knob {
    /// The scenario key it sets (`controller.kp[1]`, `controller.fuzzy.k2`).
    pub key: String,
    /// The range searched, in the key's unit.
    pub bounds: (f64, f64),
}

impl Knob {
    fn new(key: String, bounds: (f64, f64)) -> Self {
        Knob { key, bounds }
    }

    /// The value in a resolved controller (every default written out).
    pub fn get(&self, c: &ControllerSection) -> Option<f64> {
        let table = scenario_table(c).ok()?;
        spacearm_scenario::load::get_key(&table, &self.key).and_then(toml::Value::as_float)
    }
}

/// `{controller = c}`: the table the knobs' keys address.
fn scenario_table(c: &ControllerSection) -> Result<toml::Table, SimError> {
    let section = toml::Table::try_from(c).map_err(|e| SimError::Invalid {
        key: "controller".into(),
        reason: e.to_string(),
    })?;
    let mut t = toml::Table::new();
    t.insert("controller".into(), toml::Value::Table(section));
    Ok(t)
}

/// `c` with every knob set to its value, through the scenario's own keys (so a value a spec
/// refuses is refused as it would be in a file).
pub fn with_knobs(
    c: &ControllerSection,
    set: &[(&Knob, f64)],
) -> Result<ControllerSection, SimError> {
    let mut table = scenario_table(c)?;
    for (knob, v) in set {
        spacearm_scenario::load::set_key(&mut table, &knob.key, toml::Value::Float(*v)).map_err(
            |e| SimError::Invalid {
                key: knob.key.clone(),
                reason: format!("{e:#}"),
            },
        )?;
    }
    let section = table
        .remove("controller")
        .unwrap_or(toml::Value::Table(toml::Table::new()));
    section
        .try_into()
        .map_err(|e: toml::de::Error| SimError::Invalid {
            key: "controller".into(),
            reason: e.message().to_string(),
        })
}

/// The kind a contender's controller is of (its spec's `KIND`).
pub fn kind_of(c: Contender) -> &'static str {
    match c {
        Contender::Pid => PidSpec::KIND,
        Contender::PidGravity => PidGravitySpec::KIND,
        Contender::PaperFuzzy | Contender::TunedFuzzy => FuzzyPidSpec::KIND,
        Contender::AdaptiveGravity => AdaptiveGravitySpec::KIND,
        Contender::Adrc => AdrcSpec::KIND,
        Contender::Tde => TdeSpec::KIND,
    }
}

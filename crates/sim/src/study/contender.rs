//! The controllers of the study and the parameters the tuner may move for each.

use crate::fuzzy_pid::{GainFloor, GainScheduling};
use crate::paper::params;
use crate::scenario::{
    AdaptiveSpec, AdrcSpec, ControllerKind, ControllerSpec, FuzzySpec, Gains, TdeSpec,
};

/// Joints of the study's arm (the paper's).
pub const JOINTS: usize = 2;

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
    pub const ALL: [Contender; 7] = [
        Contender::Pid,
        Contender::PidGravity,
        Contender::PaperFuzzy,
        Contender::AdaptiveGravity,
        Contender::Adrc,
        Contender::Tde,
        Contender::TunedFuzzy,
    ];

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

    pub fn from_name(name: &str) -> Option<Contender> {
        Contender::ALL.into_iter().find(|c| c.name() == name)
    }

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
    pub fn start(self) -> ControllerSpec {
        match self {
            Contender::Pid => ControllerSpec::paper(ControllerKind::Pid),
            Contender::PidGravity => ControllerSpec {
                gravity_model_g: Some(params::G),
                ..ControllerSpec::paper(ControllerKind::PidGravity)
            },
            Contender::PaperFuzzy => crate::paper::fuzzy_pid(),
            Contender::AdaptiveGravity => ControllerSpec {
                adaptive: Some(AdaptiveSpec::default()),
                ..ControllerSpec::paper(ControllerKind::PidAdaptiveGravity)
            },
            Contender::Adrc => ControllerSpec {
                adrc: Some(AdrcSpec::default()),
                ..ControllerSpec::bare(ControllerKind::Adrc)
            },
            Contender::Tde => ControllerSpec {
                tde: Some(TdeSpec::default()),
                ..ControllerSpec::bare(ControllerKind::Tde)
            },
            Contender::TunedFuzzy => ControllerSpec {
                fuzzy: Some(FuzzySpec {
                    scheduling: GainScheduling::Relative,
                    // Relative scalings of ±30 % keep every gain positive; the floor makes
                    // that hold whatever the tuner picks.
                    k2: 0.1,
                    k3: 0.1,
                    gain_floor: GainFloor::Zero,
                    ..FuzzySpec::default()
                }),
                ..crate::paper::fuzzy_pid()
            },
        }
    }

    /// What the tuner moves, in order.
    pub fn knobs(self) -> Vec<Knob> {
        let per_joint = |f: fn(usize) -> Knob| (0..JOINTS).map(f).collect::<Vec<_>>();
        let pid = || {
            [
                per_joint(Knob::Kp),
                per_joint(Knob::Ki),
                per_joint(Knob::Kd),
            ]
            .concat()
        };
        match self {
            Contender::Pid | Contender::PidGravity | Contender::PaperFuzzy => pid(),
            Contender::AdaptiveGravity => {
                [pid(), vec![Knob::AdaptationGain, Knob::AdaptationLambda]].concat()
            }
            Contender::Adrc => [
                per_joint(Knob::ControllerBandwidth),
                per_joint(Knob::ObserverBandwidth),
                per_joint(Knob::B0),
            ]
            .concat(),
            Contender::Tde => [per_joint(Knob::TdeInertia), per_joint(Knob::TdeBandwidth)].concat(),
            Contender::TunedFuzzy => [
                pid(),
                vec![Knob::K1, Knob::K2, Knob::K3, Knob::Ke, Knob::Kec],
            ]
            .concat(),
        }
    }
}

/// One tuned parameter. Every one is positive and spans decades, so the tuner moves its
/// logarithm between the bounds.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Knob {
    Kp(usize),
    Ki(usize),
    Kd(usize),
    AdaptationGain,
    AdaptationLambda,
    ControllerBandwidth(usize),
    ObserverBandwidth(usize),
    B0(usize),
    TdeInertia(usize),
    TdeBandwidth(usize),
    K1,
    K2,
    K3,
    Ke,
    Kec,
}

/// Set joint `j` of per-joint gains (all joints start at `fill`).
fn set_joint(g: &mut Option<Gains>, j: usize, v: f64, fill: f64) {
    let mut all = match g.take() {
        Some(Gains::PerJoint(v)) if v.len() == JOINTS => v,
        Some(Gains::All(x)) => vec![x; JOINTS],
        _ => vec![fill; JOINTS],
    };
    all[j] = v;
    *g = Some(Gains::PerJoint(all));
}

fn get_joint(g: &Option<Gains>, j: usize) -> Option<f64> {
    match g {
        Some(Gains::All(x)) => Some(*x),
        Some(Gains::PerJoint(v)) => v.get(j).copied(),
        None => None,
    }
}

impl Knob {
    /// The scenario key it sets.
    pub fn key(self) -> String {
        let j = |name: &str, j: usize| format!("controller.{name}[{j}]");
        match self {
            Knob::Kp(i) => j("kp", i),
            Knob::Ki(i) => j("ki", i),
            Knob::Kd(i) => j("kd", i),
            Knob::AdaptationGain => "controller.adaptive.gain".into(),
            Knob::AdaptationLambda => "controller.adaptive.lambda".into(),
            Knob::ControllerBandwidth(i) => j("adrc.controller_bandwidth", i),
            Knob::ObserverBandwidth(i) => j("adrc.observer_bandwidth", i),
            Knob::B0(i) => j("adrc.b0", i),
            Knob::TdeInertia(i) => j("tde.inertia", i),
            Knob::TdeBandwidth(i) => j("tde.bandwidth", i),
            Knob::K1 => "controller.fuzzy.k1".into(),
            Knob::K2 => "controller.fuzzy.k2".into(),
            Knob::K3 => "controller.fuzzy.k3".into(),
            Knob::Ke => "controller.fuzzy.ke".into(),
            Knob::Kec => "controller.fuzzy.kec".into(),
        }
    }

    /// The range searched, in the key's unit. Wide enough that the actuator budget, not the
    /// box, is what stops the gains: kp = 1e4 N·m/rad asks for the whole 60 N·m at 6 mrad.
    /// Bandwidths stay below 1/(2 dt) = 50 rad/s for the loop and 300 rad/s for observers.
    pub fn bounds(self) -> (f64, f64) {
        match self {
            Knob::Kp(_) => (1.0, 1e4),
            Knob::Ki(_) => (1e-2, 1e4),
            Knob::Kd(_) => (0.1, 1e3),
            Knob::AdaptationGain => (1e-2, 1e3),
            Knob::AdaptationLambda => (0.1, 100.0),
            Knob::ControllerBandwidth(_) => (1.0, 50.0),
            Knob::ObserverBandwidth(_) => (2.0, 300.0),
            Knob::B0(_) => (1e-2, 100.0),
            Knob::TdeInertia(_) => (1e-2, 20.0),
            Knob::TdeBandwidth(_) => (1.0, 50.0),
            // Relative scalings: |ΔK| ≤ 3, so 1/3 is the largest that never reverses a gain.
            Knob::K1 | Knob::K2 | Knob::K3 => (1e-3, 1.0 / 3.0),
            Knob::Ke => (0.1, 1000.0),
            Knob::Kec => (0.01, 100.0),
        }
    }

    /// The value in a resolved controller (every default written out).
    pub fn get(self, c: &ControllerSpec) -> Option<f64> {
        let fuzzy = c.fuzzy.as_ref();
        match self {
            Knob::Kp(j) => get_joint(&c.kp, j),
            Knob::Ki(j) => get_joint(&c.ki, j),
            Knob::Kd(j) => get_joint(&c.kd, j),
            Knob::AdaptationGain => c.adaptive.map(|a| a.gain),
            Knob::AdaptationLambda => c.adaptive.map(|a| a.lambda),
            Knob::ControllerBandwidth(j) => c
                .adrc
                .as_ref()
                .and_then(|a| get_joint(&a.controller_bandwidth, j)),
            Knob::ObserverBandwidth(j) => c
                .adrc
                .as_ref()
                .and_then(|a| get_joint(&a.observer_bandwidth, j)),
            Knob::B0(j) => c.adrc.as_ref().and_then(|a| get_joint(&a.b0, j)),
            Knob::TdeInertia(j) => c.tde.as_ref().and_then(|t| get_joint(&t.inertia, j)),
            Knob::TdeBandwidth(j) => c.tde.as_ref().and_then(|t| get_joint(&t.bandwidth, j)),
            Knob::K1 => fuzzy.map(|f| f.k1),
            Knob::K2 => fuzzy.map(|f| f.k2),
            Knob::K3 => fuzzy.map(|f| f.k3),
            Knob::Ke => fuzzy.map(|f| f.ke),
            Knob::Kec => fuzzy.map(|f| f.kec),
        }
    }

    /// Set the value (the section it belongs to is created when missing).
    pub fn set(self, c: &mut ControllerSpec, v: f64) {
        match self {
            Knob::Kp(j) => set_joint(&mut c.kp, j, v, params::KP0),
            Knob::Ki(j) => set_joint(&mut c.ki, j, v, params::KI0),
            Knob::Kd(j) => set_joint(&mut c.kd, j, v, params::KD0),
            Knob::AdaptationGain => c.adaptive.get_or_insert_with(AdaptiveSpec::default).gain = v,
            Knob::AdaptationLambda => {
                c.adaptive.get_or_insert_with(AdaptiveSpec::default).lambda = v
            }
            Knob::ControllerBandwidth(j) => set_joint(
                &mut c
                    .adrc
                    .get_or_insert_with(Default::default)
                    .controller_bandwidth,
                j,
                v,
                v,
            ),
            Knob::ObserverBandwidth(j) => set_joint(
                &mut c
                    .adrc
                    .get_or_insert_with(Default::default)
                    .observer_bandwidth,
                j,
                v,
                v,
            ),
            Knob::B0(j) => set_joint(&mut c.adrc.get_or_insert_with(Default::default).b0, j, v, v),
            Knob::TdeInertia(j) => set_joint(
                &mut c.tde.get_or_insert_with(Default::default).inertia,
                j,
                v,
                v,
            ),
            Knob::TdeBandwidth(j) => set_joint(
                &mut c.tde.get_or_insert_with(Default::default).bandwidth,
                j,
                v,
                v,
            ),
            Knob::K1 | Knob::K2 | Knob::K3 | Knob::Ke | Knob::Kec => {
                let f = c.fuzzy.get_or_insert_with(FuzzySpec::default);
                match self {
                    Knob::K1 => f.k1 = v,
                    Knob::K2 => f.k2 = v,
                    Knob::K3 => f.k3 = v,
                    Knob::Ke => f.ke = v,
                    _ => f.kec = v,
                }
            }
        }
    }
}

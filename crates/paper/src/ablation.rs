//! The ablation: each choice the paper leaves open changed alone from its default.

use spacearm_planar::Elbow;

use super::claims::tracks_well;
use spacearm_scenario::{BaseKind, Scenario};
use spacearm_sim::controller::ErrorRate;
use spacearm_sim::controllers::fuzzy_pid::law::{GainFloor, TableAssignment};
use spacearm_sim::controllers::fuzzy_pid::{FuzzyPidSpec, FuzzySettings};
use spacearm_sim::metrics::Metrics;
use spacearm_sim::reference::IkMode;

/// One alternative to a default choice in the ablation.
#[derive(Debug, Clone)]
pub struct Variant {
    /// The choice, as the scenario key that sets it.
    pub option: &'static str,
    /// The value used, as written in a scenario.
    pub value: &'static str,
    /// Why this alternative is plausible.
    pub note: &'static str,
    /// Change a scenario (the paper's ground or space case, as written) to this alternative.
    pub apply: fn(&mut Scenario),
}

/// The fuzzy PID of the ablation's scenarios (the paper's cases it varies are all fuzzy PIDs).
fn fuzzy_pid(s: &mut Scenario) -> &mut FuzzyPidSpec {
    s.controller
        .get_mut::<FuzzyPidSpec>()
        .expect("the ablation varies the paper's fuzzy PID")
}

fn fuzzy(s: &mut Scenario) -> &mut FuzzySettings {
    fuzzy_pid(s).fuzzy_mut()
}

/// The open choices, each changed alone from the default. The first entry is the default itself.
pub fn ablation_variants() -> Vec<Variant> {
    vec![
        Variant {
            option: "(defaults)",
            value: "-",
            note: "every choice at its documented default",
            apply: |_| {},
        },
        Variant {
            option: "controller.fuzzy.tables",
            value: "swapped",
            note: "Table 1 drives kp and Table 3 kd, as in the classic fuzzy-PID tables",
            apply: |s| fuzzy(s).tables = TableAssignment::Swapped,
        },
        Variant {
            option: "controller.fuzzy.fis",
            value: "preset:classic-ranges",
            note: "output universes of the classic MATLAB fuzzy-PID example instead of [-3, 3], with the paper's k1, k2, k3",
            apply: |s| fuzzy(s).fis = "preset:classic-ranges".into(),
        },
        Variant {
            option: "controller.fuzzy.ec",
            value: "difference",
            note: "ec = e_k - e_(k-1) per sample instead of the rate de/dt",
            apply: |s| fuzzy(s).ec = ErrorRate::Difference,
        },
        Variant {
            option: "controller.fuzzy.saturate_inputs",
            value: "false",
            note: "scaled inputs beyond the universe are fuzzified as they are (MATLAB evalfis)",
            apply: |s| fuzzy(s).saturate_inputs = false,
        },
        Variant {
            option: "controller.fuzzy.gain_floor",
            value: "zero",
            note: "scheduled gains clipped at zero",
            apply: |s| fuzzy(s).gain_floor = GainFloor::Zero,
        },
        Variant {
            option: "controller.gravity_model_g",
            value: "9.8",
            note: "the fuzzy PID also adds the 9.8 m/s² gravity compensation the PID has",
            apply: |s| fuzzy_pid(s).gravity_model_g = Some(9.8),
        },
        Variant {
            option: "controller.gravity_model_g + gain_floor",
            value: "9.8, zero",
            note: "gravity compensation with gains clipped at zero",
            apply: |s| {
                fuzzy_pid(s).gravity_model_g = Some(9.8);
                fuzzy(s).gain_floor = GainFloor::Zero;
            },
        },
        Variant {
            option: "controller.derivative",
            value: "difference",
            note: "derivative term from a backward difference of sampled errors",
            apply: |s| fuzzy_pid(s).derivative = ErrorRate::Difference,
        },
        Variant {
            option: "controller.fuzzy.resolution",
            value: "matlab:101",
            note: "centroid on MATLAB's 101-point grid instead of exactly",
            apply: |s| fuzzy(s).resolution = "matlab:101".into(),
        },
        Variant {
            option: "ik.elbow",
            value: "negative",
            note: "the other inverse-kinematics branch (elbow up)",
            apply: |s| s.ik.elbow = Elbow::Negative,
        },
        Variant {
            option: "ik.mode",
            value: "generalized-jacobian",
            note: "space case only: references that keep the end effector on the circle in the inertial frame",
            apply: |s| {
                if s.plant.base == BaseKind::Free {
                    s.ik.mode = IkMode::GeneralizedJacobian;
                }
            },
        },
    ]
}

/// One row of the ablation table: a variant and its (ground, space) metrics, or why a run
/// failed.
#[derive(Debug, Clone)]
pub struct AblationRow {
    /// The alternative tried.
    pub variant: Variant,
    /// The metrics of the fuzzy PID's ground case (Fig. 12) and space case (Fig. 13) under it,
    /// or the error of the first run that failed.
    pub outcome: Result<(Metrics, Metrics), String>,
}

impl AblationRow {
    /// Whether C3 holds under this variant (both runs track well); `None` if a run failed.
    pub fn c3(&self) -> Option<bool> {
        self.outcome
            .as_ref()
            .ok()
            .map(|(g, s)| tracks_well(g).0 && tracks_well(s).0)
    }
}

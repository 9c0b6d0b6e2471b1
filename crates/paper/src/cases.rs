//! The runs: the six cases of the paper's section 4, and the runs shown beyond it.

use spacearm_planar::Elbow;

use crate::params;
use spacearm_scenario::{
    BaseKind, IkSpec, InitialSpec, PlantSpec, ReleaseSpec, Scenario, SimulationSpec, TrajectorySpec,
};
use spacearm_sim::controllers::ControllerSection;
use spacearm_sim::controllers::adaptive::AdaptiveGravitySpec;
use spacearm_sim::controllers::fuzzy_pid::FuzzyPidSpec;
use spacearm_sim::controllers::pid::PidGravitySpec;
use spacearm_sim::reference::IkMode;

/// The six simulations of section 4, in the paper's figure order.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum PaperCase {
    /// Fig. 9: PID with gravity compensation on the ground.
    Fig09PidGround,
    /// Fig. 10: the same PID, still compensating 9.8 m/s², in orbit.
    Fig10PidSpace,
    /// Fig. 12: the fuzzy PID on the ground.
    Fig12FuzzyGround,
    /// Fig. 13: the fuzzy PID in orbit.
    Fig13FuzzySpace,
    /// Fig. 14: the fuzzy PID at g = 4.9 m/s².
    Fig14FuzzyG49,
    /// Fig. 15: the fuzzy PID at g = 1.0 m/s².
    Fig15FuzzyG10,
}

impl PaperCase {
    /// Every case, in the paper's figure order (the order of [`crate::Reproduction::runs`]).
    pub const ALL: [PaperCase; 6] = [
        PaperCase::Fig09PidGround,
        PaperCase::Fig10PidSpace,
        PaperCase::Fig12FuzzyGround,
        PaperCase::Fig13FuzzySpace,
        PaperCase::Fig14FuzzyG49,
        PaperCase::Fig15FuzzyG10,
    ];

    /// The case's name: its scenario's `name`, its folder and CSV.
    pub fn name(self) -> &'static str {
        match self {
            PaperCase::Fig09PidGround => "fig09-pid-ground",
            PaperCase::Fig10PidSpace => "fig10-pid-space",
            PaperCase::Fig12FuzzyGround => "fig12-fuzzy-ground",
            PaperCase::Fig13FuzzySpace => "fig13-fuzzy-space",
            PaperCase::Fig14FuzzyG49 => "fig14-fuzzy-ground-g4.9",
            PaperCase::Fig15FuzzyG10 => "fig15-fuzzy-ground-g1.0",
        }
    }

    /// One sentence saying what the case is (the scenario's `description`).
    pub fn description(self) -> &'static str {
        match self {
            PaperCase::Fig09PidGround => {
                "Fig. 9: PID with gravity compensation (9.8 m/s²) on the ground"
            }
            PaperCase::Fig10PidSpace => {
                "Fig. 10: the same PID, still compensating 9.8 m/s², on the free-floating base"
            }
            PaperCase::Fig12FuzzyGround => "Fig. 12: fuzzy PID on the ground",
            PaperCase::Fig13FuzzySpace => "Fig. 13: fuzzy PID on the free-floating base",
            PaperCase::Fig14FuzzyG49 => "Fig. 14: fuzzy PID on the ground at g = 4.9 m/s²",
            PaperCase::Fig15FuzzyG10 => "Fig. 15: fuzzy PID on the ground at g = 1.0 m/s²",
        }
    }

    /// The scenario as the paper gives it (every open choice at its documented default).
    pub fn scenario(self) -> Scenario {
        let (base, g, controller) = match self {
            PaperCase::Fig09PidGround => (BaseKind::Fixed, Some(params::G), pid_gravity()),
            PaperCase::Fig10PidSpace => (BaseKind::Free, None, pid_gravity()),
            PaperCase::Fig12FuzzyGround => (BaseKind::Fixed, Some(params::G), fuzzy_pid()),
            PaperCase::Fig13FuzzySpace => (BaseKind::Free, None, fuzzy_pid()),
            PaperCase::Fig14FuzzyG49 => (BaseKind::Fixed, Some(4.9), fuzzy_pid()),
            PaperCase::Fig15FuzzyG10 => (BaseKind::Fixed, Some(1.0), fuzzy_pid()),
        };
        scenario(self.name(), self.description(), base, g, controller)
    }
}

/// The six runs of section 4, in the paper's figure order.
pub fn cases() -> Vec<Scenario> {
    PaperCase::ALL.iter().map(|c| c.scenario()).collect()
}

/// Runs beyond the paper, shown after its results: a PID whose gravity compensation learns g,
/// on the ground and in orbit; task-space tracking on the drifting base through the generalized
/// Jacobian; and three controllers carried through a ground-to-orbit release
/// (10 s bolted down, then 10 s free-floating, one run each).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum BeyondCase {
    /// PID with a gravity estimate learnt online from 9.8 m/s², on the ground.
    AdaptiveGround,
    /// The same adaptive PID on the free-floating base, where it should learn g = 0.
    AdaptiveSpace,
    /// The paper's fuzzy PID in orbit, references through the generalized Jacobian (the end
    /// effector on the circle in the inertial frame, not the base's).
    OrbitTaskSpace,
    /// The paper's PID with its fixed 9.8 m/s² model through a release at [`RELEASE_AT`].
    ReleasePid,
    /// The paper's fuzzy PID through a release.
    ReleaseFuzzy,
    /// The adaptive PID through a release.
    ReleaseAdaptive,
}

/// When the release runs leave the ground, s (they last twice as long).
pub const RELEASE_AT: f64 = 10.0;

impl BeyondCase {
    /// Every run beyond the paper, in report order (the order of [`crate::Reproduction::beyond`]).
    pub const ALL: [BeyondCase; 6] = [
        BeyondCase::AdaptiveGround,
        BeyondCase::AdaptiveSpace,
        BeyondCase::OrbitTaskSpace,
        BeyondCase::ReleasePid,
        BeyondCase::ReleaseFuzzy,
        BeyondCase::ReleaseAdaptive,
    ];

    /// The three runs through a ground-to-orbit release.
    pub const RELEASES: [BeyondCase; 3] = [
        BeyondCase::ReleasePid,
        BeyondCase::ReleaseFuzzy,
        BeyondCase::ReleaseAdaptive,
    ];

    /// The run's name: its scenario's `name`, its folder and CSV.
    pub fn name(self) -> &'static str {
        match self {
            BeyondCase::AdaptiveGround => "beyond-adaptive-ground",
            BeyondCase::AdaptiveSpace => "beyond-adaptive-space",
            BeyondCase::OrbitTaskSpace => "beyond-orbit-task-space",
            BeyondCase::ReleasePid => "beyond-release-pid",
            BeyondCase::ReleaseFuzzy => "beyond-release-fuzzy",
            BeyondCase::ReleaseAdaptive => "beyond-release-adaptive",
        }
    }

    /// One sentence saying what the run is (the scenario's `description`).
    pub fn description(self) -> &'static str {
        match self {
            BeyondCase::AdaptiveGround => {
                "PID with adaptive gravity compensation (starts at 9.8 m/s²) on the ground"
            }
            BeyondCase::AdaptiveSpace => {
                "PID with adaptive gravity compensation (starts at 9.8 m/s²) on the free-floating base"
            }
            BeyondCase::OrbitTaskSpace => {
                "The paper's fuzzy PID in orbit with references through the generalized Jacobian (end effector on the circle in the inertial frame)"
            }
            BeyondCase::ReleasePid => {
                "Ground to orbit in one run: the paper's PID with its fixed 9.8 m/s² model, released at 10 s"
            }
            BeyondCase::ReleaseFuzzy => {
                "Ground to orbit in one run: the paper's fuzzy PID, released at 10 s"
            }
            BeyondCase::ReleaseAdaptive => {
                "Ground to orbit in one run: PID with adaptive gravity compensation, released at 10 s"
            }
        }
    }

    /// The run's scenario: the paper's arm, circle and settings with this run's controller,
    /// base and (for the releases) 20 s with a release at [`RELEASE_AT`].
    pub fn scenario(self) -> Scenario {
        let ground = (BaseKind::Fixed, Some(params::G));
        let ((base, g), controller) = match self {
            BeyondCase::AdaptiveGround => (ground, adaptive()),
            BeyondCase::AdaptiveSpace => ((BaseKind::Free, None), adaptive()),
            BeyondCase::OrbitTaskSpace => ((BaseKind::Free, None), fuzzy_pid()),
            BeyondCase::ReleasePid => (ground, pid_gravity()),
            BeyondCase::ReleaseFuzzy => (ground, fuzzy_pid()),
            BeyondCase::ReleaseAdaptive => (ground, adaptive()),
        };
        let mut s = scenario(self.name(), self.description(), base, g, controller);
        if self == BeyondCase::OrbitTaskSpace {
            s.ik.mode = IkMode::GeneralizedJacobian;
        }
        if BeyondCase::RELEASES.contains(&self) {
            s.simulation.duration = 2.0 * RELEASE_AT;
            s.release = Some(ReleaseSpec { at: RELEASE_AT });
        }
        s
    }
}

/// The runs beyond the paper, in [`BeyondCase::ALL`] order.
pub fn beyond_cases() -> Vec<Scenario> {
    BeyondCase::ALL.iter().map(|c| c.scenario()).collect()
}

pub(crate) fn scenario(
    name: &str,
    description: &str,
    base: BaseKind,
    g: Option<f64>,
    controller: ControllerSection,
) -> Scenario {
    Scenario {
        name: Some(name.to_string()),
        description: Some(description.to_string()),
        plant: PlantSpec {
            base,
            g,
            preset: Some("table4".into()),
            arm: None,
            torque_limit: None,
            perturbation: None,
            model: None,
            frame: None,
        },
        trajectory: TrajectorySpec::default(),
        ik: IkSpec {
            mode: IkMode::BaseFrame,
            elbow: Elbow::Positive,
            ..IkSpec::default()
        },
        controller,
        simulation: SimulationSpec::default(),
        initial: InitialSpec::default(),
        release: None,
        sensor: None,
    }
}

fn pid_gravity() -> ControllerSection {
    ControllerSection::new(PidGravitySpec::paper())
}

/// The paper's fuzzy PID with every open choice at its default (see `docs/choices.md`).
pub fn fuzzy_pid() -> ControllerSection {
    ControllerSection::new(FuzzyPidSpec::paper())
}

/// Beyond the paper: its PID gains with gravity compensation learnt from 9.8 m/s².
fn adaptive() -> ControllerSection {
    ControllerSection::new(AdaptiveGravitySpec::paper())
}

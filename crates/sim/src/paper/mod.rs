//! The paper's section 4 as data: its six simulation cases, the claims of its conclusions judged
//! from the numbers, and an ablation over the choices the paper leaves open.

use serde::Serialize;

pub mod params;

use spacearm_model::Elbow;

use crate::controller::ErrorRate;
use crate::fuzzy_pid::{GainFloor, TableAssignment};
use crate::metrics::{Metrics, worst};
use crate::reference::IkMode;
use crate::scenario::{
    BaseKind, ControllerKind, ControllerSpec, FuzzySpec, IkSpec, InitialSpec, PlantSpec, Scenario,
    SimulationSpec, TrajectorySpec,
};

/// "Tracks well": RMS joint error and mean |e| over the last second both at most this, on every
/// joint. 0.01 rad (0.57°) moves the tip of a 1 m link by 1 cm, 3.6 % of the circle's radius,
/// about where a plot of the path starts to visibly leave the circle.
pub const TRACK_TOLERANCE: f64 = 0.01;

/// "A steady-state error": mean |e| over the last second above [`TRACK_TOLERANCE`] on some joint
/// and at least this many times the same controller's error on the ground.
pub const STEADY_STATE_RATIO: f64 = 10.0;

fn scenario(
    name: &str,
    description: &str,
    base: BaseKind,
    g: Option<f64>,
    controller: ControllerSpec,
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
        },
        trajectory: TrajectorySpec::default(),
        ik: IkSpec {
            mode: IkMode::BaseFrame,
            elbow: Elbow::Positive,
        },
        controller,
        simulation: SimulationSpec::default(),
        initial: InitialSpec::default(),
        release: None,
    }
}

fn pid_gravity() -> ControllerSpec {
    ControllerSpec {
        gravity_model_g: Some(params::G),
        ..ControllerSpec::paper(ControllerKind::PidGravity)
    }
}

/// The paper's fuzzy PID with every open choice at its default (see `docs/choices.md`).
pub fn fuzzy_pid() -> ControllerSpec {
    ControllerSpec {
        fuzzy: Some(FuzzySpec::default()),
        ..ControllerSpec::paper(ControllerKind::FuzzyPid)
    }
}

/// The six runs of section 4, in the paper's figure order.
pub fn cases() -> Vec<Scenario> {
    vec![
        scenario(
            "fig09-pid-ground",
            "Fig. 9: PID with gravity compensation (9.8 m/s²) on the ground",
            BaseKind::Fixed,
            Some(9.8),
            pid_gravity(),
        ),
        scenario(
            "fig10-pid-space",
            "Fig. 10: the same PID, still compensating 9.8 m/s², on the free-floating base",
            BaseKind::Free,
            None,
            pid_gravity(),
        ),
        scenario(
            "fig12-fuzzy-ground",
            "Fig. 12: fuzzy PID on the ground",
            BaseKind::Fixed,
            Some(9.8),
            fuzzy_pid(),
        ),
        scenario(
            "fig13-fuzzy-space",
            "Fig. 13: fuzzy PID on the free-floating base",
            BaseKind::Free,
            None,
            fuzzy_pid(),
        ),
        scenario(
            "fig14-fuzzy-ground-g4.9",
            "Fig. 14: fuzzy PID on the ground at g = 4.9 m/s²",
            BaseKind::Fixed,
            Some(4.9),
            fuzzy_pid(),
        ),
        scenario(
            "fig15-fuzzy-ground-g1.0",
            "Fig. 15: fuzzy PID on the ground at g = 1.0 m/s²",
            BaseKind::Fixed,
            Some(1.0),
            fuzzy_pid(),
        ),
    ]
}

/// One claim of the paper and its verdict.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Claim {
    pub id: &'static str,
    pub statement: &'static str,
    pub holds: bool,
    pub evidence: String,
}

/// Whether a run tracks well, and a sentence saying why.
pub fn tracks_well(m: &Metrics) -> (bool, String) {
    let (rms, fin) = (worst(&m.rms_joint_error), worst(&m.final_joint_error));
    let ok = rms <= TRACK_TOLERANCE && fin <= TRACK_TOLERANCE;
    (
        ok,
        format!("worst-joint RMS error {rms:.4} rad, final error {fin:.4} rad"),
    )
}

fn fmt_list(v: &[f64], digits: usize) -> String {
    let parts: Vec<String> = v.iter().map(|x| format!("{x:.digits$}")).collect();
    format!("[{}]", parts.join(", "))
}

/// The metrics of the six cases, by name.
pub struct PaperResults<'a> {
    pub pid_ground: &'a Metrics,
    pub pid_space: &'a Metrics,
    pub fuzzy_ground: &'a Metrics,
    pub fuzzy_space: &'a Metrics,
    pub fuzzy_g49: &'a Metrics,
    pub fuzzy_g10: &'a Metrics,
}

/// Judge the paper's conclusions from the numbers, each with its threshold in the evidence.
pub fn judge(r: &PaperResults) -> Vec<Claim> {
    let tol = format!(
        "Threshold: RMS and final (mean |e| over the last second) joint error <= {TRACK_TOLERANCE} rad on every joint"
    );
    let (c1, e1) = tracks_well(r.pid_ground);
    let (g3, eg3) = tracks_well(r.fuzzy_ground);
    let (s3, es3) = tracks_well(r.fuzzy_space);
    let fin_space = worst(&r.pid_space.final_joint_error);
    let fin_ground = worst(&r.pid_ground.final_joint_error).max(f64::MIN_POSITIVE);
    let c2 = fin_space > TRACK_TOLERANCE && fin_space >= STEADY_STATE_RATIO * fin_ground;
    let c4 = r
        .fuzzy_ground
        .rms_torque
        .iter()
        .zip(&r.fuzzy_space.rms_torque)
        .all(|(g, s)| g > s);
    let series = [r.fuzzy_ground, r.fuzzy_g49, r.fuzzy_g10];
    let c5 = (0..r.fuzzy_ground.rms_torque.len()).all(|j| {
        series
            .windows(2)
            .all(|w| w[0].rms_torque[j] > w[1].rms_torque[j])
    });
    let better = |f: &Metrics, p: &Metrics| worst(&f.rms_joint_error) < worst(&p.rms_joint_error);
    let c6g = better(r.fuzzy_ground, r.pid_ground);
    let c6s = better(r.fuzzy_space, r.pid_space);
    vec![
        Claim {
            id: "C1",
            statement: "PID with gravity compensation tracks the circle well on the ground (Fig. 9).",
            holds: c1,
            evidence: format!(
                "fig09-pid-ground: {e1}; task-space RMS error {:.4} m. {tol}.",
                r.pid_ground.rms_task_error
            ),
        },
        Claim {
            id: "C2",
            statement: "The same PID leaves a steady-state tracking error in space (Fig. 10).",
            holds: c2,
            evidence: format!(
                "fig10-pid-space: final joint error {} rad against {} rad on the ground; the 9.8 m/s² compensation G(q) \
                 acts as a constant disturbance in orbit, peak torque {} N·m. Threshold: final error > {TRACK_TOLERANCE} rad on \
                 some joint and >= {STEADY_STATE_RATIO}x the ground value.",
                fmt_list(&r.pid_space.final_joint_error, 4),
                fmt_list(&r.pid_ground.final_joint_error, 4),
                fmt_list(&r.pid_space.max_abs_torque, 1),
            ),
        },
        Claim {
            id: "C3",
            statement: "The fuzzy PID tracks well both on the ground and in space (Figs. 12-13).",
            holds: g3 && s3,
            evidence: format!(
                "fig12-fuzzy-ground: {eg3} ({}); fig13-fuzzy-space: {es3} ({}). {tol}.",
                if g3 { "tracks" } else { "does not track" },
                if s3 { "tracks" } else { "does not track" },
            ),
        },
        Claim {
            id: "C4",
            statement: "The fuzzy PID needs larger torques on the ground than in space (Figs. 12-13).",
            holds: c4,
            evidence: format!(
                "RMS torque per joint: ground {} N·m, space {} N·m. Threshold: ground > space on every joint.",
                fmt_list(&r.fuzzy_ground.rms_torque, 2),
                fmt_list(&r.fuzzy_space.rms_torque, 2),
            ),
        },
        Claim {
            id: "C5",
            statement: "A smaller g gives smaller torques (Figs. 12, 14, 15).",
            holds: c5,
            evidence: format!(
                "RMS torque per joint at g = 9.8, 4.9, 1.0 m/s²: {}, {}, {} N·m. Threshold: strictly decreasing on every joint.",
                fmt_list(&r.fuzzy_ground.rms_torque, 2),
                fmt_list(&r.fuzzy_g49.rms_torque, 2),
                fmt_list(&r.fuzzy_g10.rms_torque, 2),
            ),
        },
        Claim {
            id: "C6",
            statement: "The fuzzy PID performs better than the conventional PID (section 5).",
            holds: c6g && c6s,
            evidence: format!(
                "worst-joint RMS error, fuzzy vs PID: ground {:.4} vs {:.4} rad, space {:.4} vs {:.4} rad. Threshold: fuzzy lower in both.",
                worst(&r.fuzzy_ground.rms_joint_error),
                worst(&r.pid_ground.rms_joint_error),
                worst(&r.fuzzy_space.rms_joint_error),
                worst(&r.pid_space.rms_joint_error),
            ),
        },
    ]
}

/// One alternative to a default choice in the ablation.
#[derive(Debug, Clone)]
pub struct Variant {
    /// The choice, as the scenario key that sets it.
    pub option: &'static str,
    /// The value used, as written in a scenario.
    pub value: &'static str,
    /// Why this alternative is plausible.
    pub note: &'static str,
    pub apply: fn(&mut Scenario),
}

fn fuzzy(s: &mut Scenario) -> &mut FuzzySpec {
    s.controller.fuzzy.get_or_insert_with(FuzzySpec::default)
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
            apply: |s| s.controller.gravity_model_g = Some(9.8),
        },
        Variant {
            option: "controller.gravity_model_g + gain_floor",
            value: "9.8, zero",
            note: "gravity compensation with gains clipped at zero",
            apply: |s| {
                s.controller.gravity_model_g = Some(9.8);
                fuzzy(s).gain_floor = GainFloor::Zero;
            },
        },
        Variant {
            option: "controller.derivative",
            value: "difference",
            note: "derivative term from a backward difference of sampled errors",
            apply: |s| s.controller.derivative = ErrorRate::Difference,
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

/// Largest |G(q_d)| per joint along a case's joint reference, on its own plant: the torque a
/// controller without gravity compensation must find from its error and integral terms.
pub fn gravity_load(case: &crate::scenario::Case) -> Result<Vec<f64>, crate::SimError> {
    let model = &case.plant;
    let mut d = model.data();
    let nb = model.base_dofs();
    let mut q = vec![0.0; model.nq()];
    let mut g = vec![0.0; model.nq()];
    let mut worst = vec![0.0f64; model.n_joints()];
    for qd in &case.reference.q {
        q[nb..].copy_from_slice(qd);
        model.gravity_into(&mut d, &q, model.gravity(), &mut g)?;
        for (w, v) in worst.iter_mut().zip(&g[nb..]) {
            *w = w.max(v.abs());
        }
    }
    Ok(worst)
}

/// Runs beyond the paper, shown after its results: a PID whose gravity compensation learns g,
/// on the ground and in orbit; task-space tracking on the drifting base through the generalized
/// Jacobian; and three controllers carried through a ground-to-orbit release
/// (10 s bolted down, then 10 s free-floating, one run each).
pub fn beyond_cases() -> Vec<Scenario> {
    let adaptive = ControllerSpec {
        kind: ControllerKind::PidAdaptiveGravity,
        gravity_model_g: None,
        adaptive: Some(crate::scenario::AdaptiveSpec::default()),
        ..pid_gravity()
    };
    let released = |mut s: Scenario| {
        s.simulation.duration = 20.0;
        s.release = Some(crate::scenario::ReleaseSpec { at: 10.0 });
        s
    };
    vec![
        scenario(
            "beyond-adaptive-ground",
            "PID with adaptive gravity compensation (starts at 9.8 m/s²) on the ground",
            BaseKind::Fixed,
            Some(9.8),
            adaptive.clone(),
        ),
        scenario(
            "beyond-adaptive-space",
            "PID with adaptive gravity compensation (starts at 9.8 m/s²) on the free-floating base",
            BaseKind::Free,
            None,
            adaptive.clone(),
        ),
        {
            let mut s = scenario(
                "beyond-orbit-task-space",
                "The paper's fuzzy PID in orbit with references through the generalized Jacobian (end effector on the circle in the inertial frame)",
                BaseKind::Free,
                None,
                fuzzy_pid(),
            );
            s.ik.mode = IkMode::GeneralizedJacobian;
            s
        },
        released(scenario(
            "beyond-release-pid",
            "Ground to orbit in one run: the paper's PID with its fixed 9.8 m/s² model, released at 10 s",
            BaseKind::Fixed,
            Some(9.8),
            pid_gravity(),
        )),
        released(scenario(
            "beyond-release-fuzzy",
            "Ground to orbit in one run: the paper's fuzzy PID, released at 10 s",
            BaseKind::Fixed,
            Some(9.8),
            fuzzy_pid(),
        )),
        released(scenario(
            "beyond-release-adaptive",
            "Ground to orbit in one run: PID with adaptive gravity compensation, released at 10 s",
            BaseKind::Fixed,
            Some(9.8),
            adaptive,
        )),
    ]
}

//! Scenario files (TOML): what to simulate, with every open choice explicit. A [`Scenario`] is
//! plain serialisable data; [`Scenario::build`] validates it into a runnable [`Case`] and
//! returns the fully resolved scenario (defaults filled in) to be written beside the results.

use serde::de::{self, Deserializer, SeqAccess, Visitor};
use serde::{Deserialize, Serialize};
use spacearm_fuzzy::{Engine, EngineOptions, Resolution};
use spacearm_model::{Elbow, MAX_GRAVITY, Model, Mount};

use crate::arm_spec::ArmSpec;
use crate::closed_loop::{
    Integrator, MAX_REFERENCE_RATE, Release, RunOptions, WorkLimit, check_work, simulate_with,
};
use crate::controller::{AdaptiveGravityPid, ErrorRate, GravityModel, Pid};
use crate::error::SimError;
use crate::fuzzy_pid::{FuzzyPid, FuzzyPidParams, GainFloor, TableAssignment};
use crate::record::Record;
use crate::reference::{IkMode, JointReference, joint_reference};
use crate::trajectory::{Samples, Trajectory};

/// The fuzzy systems shipped with spacearm, by preset name (`fis = "preset:<name>"`).
pub const FIS_PRESETS: &[(&str, &str)] = &[
    ("paper", include_str!("../../../presets/fuzzy_pid.fis")),
    (
        "classic-ranges",
        include_str!("../../../presets/fuzzy_pid_classic_ranges.fis"),
    ),
];

/// Text of a shipped fuzzy system.
pub fn fis_preset(name: &str) -> Option<&'static str> {
    FIS_PRESETS
        .iter()
        .find(|(n, _)| *n == name)
        .map(|(_, t)| *t)
}

fn bad(key: impl Into<String>, reason: impl Into<String>) -> SimError {
    SimError::Invalid {
        key: key.into(),
        reason: reason.into(),
    }
}

/// Deserialize a unit enum from its keyword, with errors that list every keyword: toml's own
/// enum support says only "wanted string or table" for `base = 1.0`.
macro_rules! keyword_enum {
    ($ty:ident { $($variant:ident = $text:literal),+ $(,)? }) => {
        impl<'de> Deserialize<'de> for $ty {
            fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
                const NAMES: &[&str] = &[$($text),+];
                struct V;
                impl<'de> Visitor<'de> for V {
                    type Value = $ty;
                    fn expecting(&self, f: &mut std::fmt::Formatter) -> std::fmt::Result {
                        let names: Vec<String> = NAMES.iter().map(|n| format!("\"{n}\"")).collect();
                        write!(f, "one of {}", names.join(", "))
                    }
                    fn visit_str<E: de::Error>(self, v: &str) -> Result<$ty, E> {
                        match v {
                            $($text => Ok($ty::$variant),)+
                            _ => Err(E::unknown_variant(v, NAMES)),
                        }
                    }
                }
                d.deserialize_str(V)
            }
        }
    };
}

/// One gain for every joint, or one per joint.
#[derive(Debug, Clone, PartialEq, Serialize)]
#[serde(untagged)]
pub enum Gains {
    All(f64),
    PerJoint(Vec<f64>),
}

impl<'de> Deserialize<'de> for Gains {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        struct V;
        impl<'de> Visitor<'de> for V {
            type Value = Gains;
            fn expecting(&self, f: &mut std::fmt::Formatter) -> std::fmt::Result {
                f.write_str("a number, or a list with one number per joint")
            }
            fn visit_f64<E: de::Error>(self, v: f64) -> Result<Gains, E> {
                Ok(Gains::All(v))
            }
            fn visit_i64<E: de::Error>(self, v: i64) -> Result<Gains, E> {
                Ok(Gains::All(v as f64))
            }
            fn visit_u64<E: de::Error>(self, v: u64) -> Result<Gains, E> {
                Ok(Gains::All(v as f64))
            }
            fn visit_seq<A: SeqAccess<'de>>(self, mut seq: A) -> Result<Gains, A::Error> {
                let mut v = Vec::new();
                while let Some(x) = seq.next_element::<f64>()? {
                    v.push(x);
                }
                Ok(Gains::PerJoint(v))
            }
        }
        d.deserialize_any(V)
    }
}

impl Gains {
    fn resolve(&self, key: &str, joints: usize) -> Result<Vec<f64>, SimError> {
        let v = match self {
            Gains::All(g) => vec![*g; joints],
            Gains::PerJoint(v) if v.len() == joints => v.clone(),
            Gains::PerJoint(v) => {
                return Err(bad(
                    key,
                    format!(
                        "{} values, expected one number or {joints} (one per joint)",
                        v.len()
                    ),
                ));
            }
        };
        if let Some(x) = v.iter().find(|x| !x.is_finite()) {
            return Err(bad(key, format!("got {x:?}, expected finite gains")));
        }
        Ok(v)
    }
}

#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum BaseKind {
    Fixed,
    Free,
}

/// `[plant]`: the arm and where it is.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PlantSpec {
    /// `fixed` (ground, gravity) or `free` (orbit, free-floating base).
    pub base: BaseKind,
    /// Gravity along −y, m/s² (fixed base only; default 9.8).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub g: Option<f64>,
    /// A named arm (`table4`, the default), or give `[plant.arm]` instead.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub preset: Option<String>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub arm: Option<ArmSpec>,
    /// Actuator limit |τ| ≤ limit, N·m: one number or one per joint; absent, unlimited (the
    /// paper gives none).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub torque_limit: Option<Gains>,
}

/// `[trajectory]`: the end-effector path in the task frame.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "kebab-case", try_from = "TrajectoryFields")]
pub enum TrajectorySpec {
    /// Eq. (9) by default: centre (0.85, 0) m, radius 0.28 m, period 10 s, phase 0.
    Circle {
        center: [f64; 2],
        radius: f64,
        period: f64,
        phase: f64,
    },
    /// Quintic rest-to-rest move.
    PointToPoint {
        from: [f64; 2],
        to: [f64; 2],
        start: f64,
        duration: f64,
    },
    /// CSV of t, x, y (path relative to the scenario file).
    Csv { file: String },
}

/// Every key a `[trajectory]` table may hold, read as a plain struct so that a bad value is
/// reported at its own key (`trajectory.radius`): serde's internally tagged enums buffer the
/// table and lose the key and position.
#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct TrajectoryFields {
    kind: TrajectoryKind,
    center: Option<[f64; 2]>,
    radius: Option<f64>,
    period: Option<f64>,
    phase: Option<f64>,
    from: Option<[f64; 2]>,
    to: Option<[f64; 2]>,
    start: Option<f64>,
    duration: Option<f64>,
    file: Option<String>,
}

#[derive(Clone, Copy, PartialEq, Eq)]
enum TrajectoryKind {
    Circle,
    PointToPoint,
    Csv,
}

keyword_enum!(TrajectoryKind { Circle = "circle", PointToPoint = "point-to-point", Csv = "csv" });

impl TryFrom<TrajectoryFields> for TrajectorySpec {
    type Error = String;

    fn try_from(f: TrajectoryFields) -> Result<Self, String> {
        let (kind, keys) = match f.kind {
            TrajectoryKind::Circle => ("circle", &["center", "radius", "period", "phase"][..]),
            TrajectoryKind::PointToPoint => {
                ("point-to-point", &["from", "to", "start", "duration"][..])
            }
            TrajectoryKind::Csv => ("csv", &["file"][..]),
        };
        let given = [
            ("center", f.center.is_some()),
            ("radius", f.radius.is_some()),
            ("period", f.period.is_some()),
            ("phase", f.phase.is_some()),
            ("from", f.from.is_some()),
            ("to", f.to.is_some()),
            ("start", f.start.is_some()),
            ("duration", f.duration.is_some()),
            ("file", f.file.is_some()),
        ];
        if let Some((key, _)) = given.iter().find(|(k, g)| *g && !keys.contains(k)) {
            return Err(format!(
                "`{key}` does not apply to kind = \"{kind}\", which takes {}",
                keys.join(", ")
            ));
        }
        let needs = |key: &str| format!("kind = \"{kind}\" needs `{key}`");
        Ok(match f.kind {
            TrajectoryKind::Circle => TrajectorySpec::Circle {
                center: f.center.unwrap_or_else(default_center),
                radius: f.radius.unwrap_or_else(default_radius),
                period: f.period.unwrap_or_else(default_period),
                phase: f.phase.unwrap_or(0.0),
            },
            TrajectoryKind::PointToPoint => TrajectorySpec::PointToPoint {
                from: f.from.ok_or_else(|| needs("from"))?,
                to: f.to.ok_or_else(|| needs("to"))?,
                start: f.start.unwrap_or(0.0),
                duration: f.duration.ok_or_else(|| needs("duration"))?,
            },
            TrajectoryKind::Csv => TrajectorySpec::Csv {
                file: f.file.ok_or_else(|| needs("file"))?,
            },
        })
    }
}

fn default_center() -> [f64; 2] {
    [0.85, 0.0]
}
fn default_radius() -> f64 {
    0.28
}
fn default_period() -> f64 {
    10.0
}

impl Default for TrajectorySpec {
    fn default() -> Self {
        TrajectorySpec::Circle {
            center: default_center(),
            radius: default_radius(),
            period: default_period(),
            phase: 0.0,
        }
    }
}

#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Default)]
#[serde(rename_all = "kebab-case")]
pub enum IkModeSpec {
    #[default]
    BaseFrame,
    GeneralizedJacobian,
}

#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Default)]
#[serde(rename_all = "kebab-case")]
pub enum ElbowSpec {
    #[default]
    Positive,
    Negative,
}

/// `[ik]`: how joint references are derived.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, Default)]
#[serde(deny_unknown_fields)]
pub struct IkSpec {
    #[serde(default)]
    pub mode: IkModeSpec,
    #[serde(default)]
    pub elbow: ElbowSpec,
}

#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum ControllerKind {
    Pid,
    PidGravity,
    FuzzyPid,
    /// Beyond the paper: PID with a gravity estimate learnt online.
    PidAdaptiveGravity,
}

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

#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Default)]
#[serde(rename_all = "kebab-case")]
pub enum RateSpec {
    #[default]
    Rate,
    Difference,
}

impl RateSpec {
    fn to_rate(self) -> ErrorRate {
        match self {
            RateSpec::Rate => ErrorRate::Rate,
            RateSpec::Difference => ErrorRate::Difference,
        }
    }
}

#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Default)]
#[serde(rename_all = "kebab-case")]
pub enum TablesSpec {
    #[default]
    AsPrinted,
    Swapped,
}

#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Default)]
#[serde(rename_all = "kebab-case")]
pub enum GainFloorSpec {
    #[default]
    None,
    Zero,
}

/// `[controller.fuzzy]`: the gain scheduler of a fuzzy PID. Defaults are the paper's.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct FuzzySpec {
    /// `preset:paper` (the default), `preset:classic-ranges`, or a .fis path relative to the scenario.
    #[serde(default = "default_fis")]
    pub fis: String,
    #[serde(default = "default_ke")]
    pub ke: f64,
    #[serde(default = "default_kec")]
    pub kec: f64,
    #[serde(default = "default_k1")]
    pub k1: f64,
    #[serde(default = "default_k2")]
    pub k2: f64,
    #[serde(default = "default_k3")]
    pub k3: f64,
    /// Which printed table drives kp and kd: `as-printed` or `swapped`.
    #[serde(default)]
    pub tables: TablesSpec,
    /// The fuzzy input ec: `rate` (ė, rad/s) or `difference` (e_k − e_{k−1}, rad per sample).
    #[serde(default)]
    pub ec: RateSpec,
    /// Clamp ke·e and kec·ec to the input universes.
    #[serde(default = "default_true")]
    pub saturate_inputs: bool,
    /// `none` (gains may go negative, eq. 8 as written) or `zero`.
    #[serde(default)]
    pub gain_floor: GainFloorSpec,
    /// Defuzzification: `exact`, `matlab:N` or `midpoint:N`.
    #[serde(default = "default_resolution")]
    pub resolution: String,
}

fn default_fis() -> String {
    "preset:paper".into()
}
fn default_ke() -> f64 {
    10.0
}
fn default_kec() -> f64 {
    1.0
}
fn default_k1() -> f64 {
    0.1
}
fn default_k2() -> f64 {
    20.0
}
fn default_k3() -> f64 {
    1.0
}
fn default_true() -> bool {
    true
}
fn default_resolution() -> String {
    "exact".into()
}

impl Default for FuzzySpec {
    fn default() -> Self {
        FuzzySpec {
            fis: default_fis(),
            ke: default_ke(),
            kec: default_kec(),
            k1: default_k1(),
            k2: default_k2(),
            k3: default_k3(),
            tables: TablesSpec::default(),
            ec: RateSpec::default(),
            saturate_inputs: true,
            gain_floor: GainFloorSpec::default(),
            resolution: default_resolution(),
        }
    }
}

/// `[controller]`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ControllerSpec {
    pub kind: ControllerKind,
    /// Gains (kp⁰, ki⁰, kd⁰ for a fuzzy PID): one number or one per joint. Default the paper's
    /// 250, 1, 50.
    #[serde(default = "default_kp")]
    pub kp: Gains,
    #[serde(default = "default_ki")]
    pub ki: Gains,
    #[serde(default = "default_kd")]
    pub kd: Gains,
    /// Source of ė in the derivative term: `rate` (q̇_d − q̇) or `difference`.
    #[serde(default)]
    pub derivative: RateSpec,
    /// Gravity of the controller's ground model, m/s². Required meaning for `pid-gravity`
    /// (default 9.8); for `fuzzy-pid` present means "add gravity compensation", absent none.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub gravity_model_g: Option<f64>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub fuzzy: Option<FuzzySpec>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub adaptive: Option<AdaptiveSpec>,
}

/// `[controller.adaptive]`: the gravity estimate of `pid-adaptive-gravity`.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct AdaptiveSpec {
    /// Starting estimate ĝ(0), m/s² (default 9.8: the ground value the arm was tuned with).
    #[serde(default = "default_initial_g")]
    pub initial_g: f64,
    /// Adaptation gain γ in dĝ/dt = γ·φ(q)ᵀ(ė + λe) (default 10).
    #[serde(default = "default_adaptation_gain")]
    pub gain: f64,
    /// λ, 1/s (default 5).
    #[serde(default = "default_adaptation_lambda")]
    pub lambda: f64,
}

fn default_initial_g() -> f64 {
    9.8
}
fn default_adaptation_gain() -> f64 {
    10.0
}
fn default_adaptation_lambda() -> f64 {
    5.0
}

impl Default for AdaptiveSpec {
    fn default() -> Self {
        AdaptiveSpec {
            initial_g: default_initial_g(),
            gain: default_adaptation_gain(),
            lambda: default_adaptation_lambda(),
        }
    }
}

fn default_kp() -> Gains {
    Gains::All(250.0)
}
fn default_ki() -> Gains {
    Gains::All(1.0)
}
fn default_kd() -> Gains {
    Gains::All(50.0)
}

#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Default)]
#[serde(rename_all = "kebab-case")]
pub enum IntegratorSpec {
    #[default]
    Rk4,
    Dopri5,
}

/// `[simulation]`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SimulationSpec {
    /// Run length, s (default 10).
    #[serde(default = "default_duration")]
    pub duration: f64,
    /// Control period, s (default 0.01); the torque is held over it.
    #[serde(default = "default_dt")]
    pub dt: f64,
    /// `rk4` (default) or `dopri5`.
    #[serde(default)]
    pub integrator: IntegratorSpec,
    /// RK4 plant steps per control period (default 1).
    #[serde(default = "default_substeps")]
    pub substeps: usize,
    /// Dormand–Prince tolerances.
    #[serde(default = "default_rtol")]
    pub rtol: f64,
    #[serde(default = "default_atol")]
    pub atol: f64,
}

fn default_duration() -> f64 {
    10.0
}
fn default_dt() -> f64 {
    0.01
}
fn default_substeps() -> usize {
    1
}
fn default_rtol() -> f64 {
    1e-9
}
fn default_atol() -> f64 {
    1e-12
}

impl Default for SimulationSpec {
    fn default() -> Self {
        SimulationSpec {
            duration: default_duration(),
            dt: default_dt(),
            integrator: IntegratorSpec::default(),
            substeps: default_substeps(),
            rtol: default_rtol(),
            atol: default_atol(),
        }
    }
}

/// Smallest `simulation.rtol`: ten times the f64 precision, as Hairer's DOPRI5 requires. Below
/// it the error estimate is rounding noise, and the step shrinks until the integrator gives up
/// (at rtol = atol = 1e-300 at the very first step).
pub const MIN_RTOL: f64 = 10.0 * f64::EPSILON;

/// A validated `[simulation]`: the run length, the control period, the number of periods and
/// the integrator.
struct Grid {
    duration: f64,
    dt: f64,
    steps: usize,
    integrator: Integrator,
}

impl SimulationSpec {
    /// Validate the grid and the integrator, and refuse before any work a run whose RK4 steps
    /// exceed [`MAX_PLANT_STEPS`](crate::closed_loop::MAX_PLANT_STEPS).
    fn grid(&self) -> Result<Grid, SimError> {
        let duration = positive("simulation.duration", self.duration)?;
        let dt = positive("simulation.dt", self.dt)?;
        if dt > duration {
            return Err(bad(
                "simulation.dt",
                format!("{dt:?} s is longer than the run (simulation.duration = {duration:?} s)"),
            ));
        }
        let steps_f = (duration / dt).round();
        if (steps_f * dt - duration).abs() > 1e-9 * duration.max(1.0) {
            return Err(bad(
                "simulation.duration",
                format!("{duration:?} s is not a whole number of control periods dt = {dt:?} s"),
            ));
        }
        if steps_f + 1.0 > MAX_SAMPLES as f64 {
            return Err(bad(
                "simulation.dt",
                format!("{:e} samples, at most {MAX_SAMPLES} allowed", steps_f + 1.0),
            ));
        }
        let steps = steps_f as usize;
        let integrator = match self.integrator {
            IntegratorSpec::Rk4 => {
                if self.substeps == 0 || self.substeps > 10_000 {
                    return Err(bad(
                        "simulation.substeps",
                        format!("got {}, expected 1 to 10000", self.substeps),
                    ));
                }
                Integrator::Rk4 {
                    substeps: self.substeps,
                }
            }
            IntegratorSpec::Dopri5 => {
                if !(self.rtol.is_finite() && self.rtol >= MIN_RTOL) {
                    return Err(bad(
                        "simulation.rtol",
                        format!(
                            "got {:?}, expected at least {MIN_RTOL:.1e} (ten times the f64 precision)",
                            self.rtol
                        ),
                    ));
                }
                Integrator::DormandPrince {
                    rtol: self.rtol,
                    atol: positive("simulation.atol", self.atol)?,
                }
            }
        };
        check_work(steps, integrator, WorkLimit::default())?;
        Ok(Grid {
            duration,
            dt,
            steps,
            integrator,
        })
    }
}

/// `[initial]`: starting state. Defaults: q(0) = q_d(0), q̇(0) = 0, a free base at rest at the
/// origin with θ0 = 0.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, Default)]
#[serde(deny_unknown_fields)]
pub struct InitialSpec {
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub q: Option<Vec<f64>>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub qd: Option<Vec<f64>>,
    /// Free base pose [x0, y0, θ0].
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub base: Option<[f64; 3]>,
    /// Free base velocity [ẋ0, ẏ0, θ̇0].
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub base_velocity: Option<[f64; 3]>,
}

/// `[release]`: beyond the paper, a ground-to-orbit transition in one run. The arm starts
/// bolted to the ground (`plant.base = "fixed"`) and at `at` seconds is released into orbit on
/// a free-floating base, at rest, joint 1 where it was; the controller keeps running.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ReleaseSpec {
    /// Release time, s: a whole number of control periods, strictly inside the run.
    pub at: f64,
}

keyword_enum!(BaseKind { Fixed = "fixed", Free = "free" });
keyword_enum!(IkModeSpec { BaseFrame = "base-frame", GeneralizedJacobian = "generalized-jacobian" });
keyword_enum!(ElbowSpec { Positive = "positive", Negative = "negative" });
keyword_enum!(ControllerKind { Pid = "pid", PidGravity = "pid-gravity", FuzzyPid = "fuzzy-pid", PidAdaptiveGravity = "pid-adaptive-gravity" });
keyword_enum!(RateSpec { Rate = "rate", Difference = "difference" });
keyword_enum!(TablesSpec { AsPrinted = "as-printed", Swapped = "swapped" });
keyword_enum!(GainFloorSpec { None = "none", Zero = "zero" });
keyword_enum!(IntegratorSpec { Rk4 = "rk4", Dopri5 = "dopri5" });

/// A whole scenario file.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Scenario {
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub name: Option<String>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub description: Option<String>,
    pub plant: PlantSpec,
    #[serde(default)]
    pub trajectory: TrajectorySpec,
    #[serde(default)]
    pub ik: IkSpec,
    pub controller: ControllerSpec,
    #[serde(default)]
    pub simulation: SimulationSpec,
    #[serde(default)]
    pub initial: InitialSpec,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub release: Option<ReleaseSpec>,
}

/// What a scenario refers to outside itself, loaded by the caller (the library does no I/O).
#[derive(Debug, Clone, Default)]
pub struct Resources {
    /// Text of the .fis the scenario names when it is a file, not a preset.
    pub fis_text: Option<String>,
    /// Samples of a `csv` trajectory.
    pub samples: Option<Samples>,
}

/// The controller of a case.
#[derive(Debug, Clone)]
pub enum AnyController {
    Pid(Pid),
    Fuzzy(Box<FuzzyPid>),
    Adaptive(AdaptiveGravityPid),
}

/// A validated scenario, ready to run.
#[derive(Debug, Clone)]
pub struct Case {
    pub name: String,
    pub plant: Model,
    pub reference: JointReference,
    pub controller: AnyController,
    pub x0: Vec<f64>,
    pub integrator: Integrator,
    /// Ground-to-orbit release: the sample at which it happens and the orbiting plant.
    pub release: Option<(usize, Model)>,
    /// Actuator limits per joint, N·m.
    pub torque_limit: Option<Vec<f64>>,
    /// The scenario with every default filled in.
    pub resolved: Scenario,
}

impl Case {
    pub fn run(&self) -> Result<Record, SimError> {
        self.run_reporting(None)
    }

    /// [`Case::run`], calling `progress(periods done, periods in all)` at most about 100 times.
    pub fn run_with_progress(&self, progress: &dyn Fn(usize, usize)) -> Result<Record, SimError> {
        self.run_reporting(Some(progress))
    }

    fn run_reporting(&self, progress: Option<&dyn Fn(usize, usize)>) -> Result<Record, SimError> {
        let (p, r, x0, i) = (&self.plant, &self.reference, &self.x0[..], self.integrator);
        let o = RunOptions {
            release: self.release.as_ref().map(|(at_step, orbit)| Release {
                at_step: *at_step,
                orbit,
            }),
            torque_limit: self.torque_limit.as_deref(),
            progress,
            ..RunOptions::default()
        };
        match &self.controller {
            AnyController::Pid(c) => simulate_with(p, o, r, c, x0, i),
            AnyController::Fuzzy(c) => simulate_with(p, o, r, c.as_ref(), x0, i),
            AnyController::Adaptive(c) => simulate_with(p, o, r, c, x0, i),
        }
    }
}

fn finite(key: &str, v: f64) -> Result<f64, SimError> {
    if v.is_finite() {
        Ok(v)
    } else {
        Err(bad(key, format!("got {v:?}, expected a finite number")))
    }
}

/// Gravity in [0, [`MAX_GRAVITY`]] m/s².
fn gravity(key: &str, g: f64) -> Result<f64, SimError> {
    if (0.0..=MAX_GRAVITY).contains(&g) {
        Ok(g)
    } else {
        Err(bad(
            key,
            format!("got {g:?}, expected 0 <= g <= {MAX_GRAVITY} m/s² (along -y)"),
        ))
    }
}

/// A finite value with |v| ≤ `max` (in `unit`).
fn bounded(key: &str, v: f64, max: f64, unit: &str) -> Result<f64, SimError> {
    if v.abs() <= max {
        Ok(v)
    } else {
        Err(bad(
            key,
            format!("got {v:?}, expected a value within ±{max} {unit}"),
        ))
    }
}

fn positive(key: &str, v: f64) -> Result<f64, SimError> {
    if v.is_finite() && v > 0.0 {
        Ok(v)
    } else {
        Err(bad(key, format!("got {v:?}, expected a positive number")))
    }
}

/// Longest scenario name, in characters.
pub const MAX_NAME_LEN: usize = 64;

/// A scenario name is a label that also names the result files and folder (`<name>.csv`,
/// `out/simulate/<name>`): 1 to [`MAX_NAME_LEN`] characters among `A–Z a–z 0–9 . _ -`, starting
/// with a letter or digit. So it can never be a path (`/abs`, `../x`, `a/b`) or empty.
pub fn check_name(name: &str) -> Result<(), SimError> {
    let shown = || {
        let mut s: String = name.chars().take(MAX_NAME_LEN).collect();
        if name.chars().count() > MAX_NAME_LEN {
            s.push('…');
        }
        format!("{s:?}")
    };
    let allowed = |c: char| c.is_ascii_alphanumeric() || matches!(c, '.' | '_' | '-');
    let reason = if name.is_empty() {
        "is empty".to_string()
    } else if name.chars().count() > MAX_NAME_LEN {
        format!("is longer than {MAX_NAME_LEN} characters")
    } else if let Some(c) = name.chars().find(|c| !allowed(*c)) {
        format!("contains {c:?}")
    } else if !name.starts_with(|c: char| c.is_ascii_alphanumeric()) {
        "does not start with a letter or digit".to_string()
    } else {
        return Ok(());
    };
    Err(bad(
        "name",
        format!(
            "{} {reason}; a name is 1 to {MAX_NAME_LEN} letters, digits, '.', '_' or '-', starting with a letter or digit (it names the result files)",
            shown()
        ),
    ))
}

/// A valid name made from any text (a file stem): other characters become '-'.
pub fn name_from(text: &str) -> String {
    let mut s: String = text
        .chars()
        .map(|c| {
            if c.is_ascii_alphanumeric() || matches!(c, '.' | '_' | '-') {
                c
            } else {
                '-'
            }
        })
        .take(MAX_NAME_LEN)
        .collect();
    if !s.starts_with(|c: char| c.is_ascii_alphanumeric()) {
        s.insert(0, 's');
        s.truncate(MAX_NAME_LEN);
    }
    s
}

/// Largest number of control samples a run may have (10 s at 10 µs).
pub const MAX_SAMPLES: usize = 1_000_000;

/// Largest |initial angle| of a joint or of the free base, rad: 16 turns. The controllers act on
/// the raw angle error (no wrapping), so a start k turns from the reference asks the arm to
/// unwind k turns; nothing anyone means lies beyond this, and at 1e300 the error torque alone
/// overflows.
pub const MAX_INITIAL_ANGLE: f64 = 100.0;

/// Largest |initial base position| coordinate, m. At 1e6 m a position still resolves 1e-10 m,
/// far below the millimetres the task metrics report; much further out the arm's motion drowns
/// in rounding.
pub const MAX_BASE_OFFSET: f64 = 1e6;

impl Scenario {
    /// A name for outputs: the scenario's own, or `fallback` made into a valid name (see
    /// [`check_name`]).
    pub fn name_or(&self, fallback: &str) -> String {
        self.name.clone().unwrap_or_else(|| name_from(fallback))
    }

    /// Which file, if any, the scenario needs loaded into [`Resources`].
    pub fn fis_file(&self) -> Option<&str> {
        self.controller
            .fuzzy
            .as_ref()
            .map(|f| f.fis.as_str())
            .filter(|f| !f.starts_with("preset:"))
    }

    pub fn csv_file(&self) -> Option<&str> {
        match &self.trajectory {
            TrajectorySpec::Csv { file } => Some(file),
            _ => None,
        }
    }

    /// Validate everything and build the runnable case.
    pub fn build(&self, fallback_name: &str, res: &Resources) -> Result<Case, SimError> {
        if let Some(name) = &self.name {
            check_name(name)?;
        }
        let mut resolved = self.clone();

        // Plant.
        let mount = match (self.plant.base, self.plant.g) {
            (BaseKind::Fixed, g) => {
                let g = gravity("plant.g", g.unwrap_or(9.8))?;
                resolved.plant.g = Some(g);
                Mount::Fixed { g }
            }
            (BaseKind::Free, Some(g)) => {
                return Err(bad(
                    "plant.g",
                    format!("got {g:?}, but a free-floating base has no gravity; remove plant.g"),
                ));
            }
            (BaseKind::Free, None) => Mount::FreeFloating,
        };
        let arm = match (&self.plant.preset, &self.plant.arm) {
            (Some(_), Some(_)) => {
                return Err(bad(
                    "plant.arm",
                    "given together with plant.preset; use one",
                ));
            }
            (Some(p), None) if p == "table4" => ArmSpec::paper_table4(),
            (Some(p), None) => {
                return Err(bad(
                    "plant.preset",
                    format!("\"{p}\" is unknown, expected \"table4\""),
                ));
            }
            (None, Some(a)) => a.clone(),
            (None, None) => ArmSpec::paper_table4(),
        };
        let plant = arm.to_model(mount, "plant.arm.")?;
        resolved.plant.preset = None;
        resolved.plant.arm = Some(arm);
        let n = plant.n_joints();
        if n != 2 {
            return Err(bad(
                "plant.arm.links",
                format!("{n} links; the closed-form IK of the trajectory needs exactly 2"),
            ));
        }
        let torque_limit = match &self.plant.torque_limit {
            None => None,
            Some(g) => {
                let v = g.resolve("plant.torque_limit", n)?;
                if let Some(x) = v.iter().find(|x| **x <= 0.0) {
                    return Err(bad(
                        "plant.torque_limit",
                        format!("got {x:?}, expected a positive limit in N·m"),
                    ));
                }
                Some(v)
            }
        };

        // Simulation grid.
        let Grid {
            duration,
            dt,
            steps,
            integrator,
        } = self.simulation.grid()?;

        // Ground-to-orbit release.
        let release = match self.release {
            None => None,
            Some(ReleaseSpec { at }) => {
                if mount.is_free() {
                    return Err(bad(
                        "release",
                        "the arm must start on the ground: set plant.base = \"fixed\"",
                    ));
                }
                let at = positive("release.at", at)?;
                let k = (at / dt).round();
                if (k * dt - at).abs() > 1e-9 * at.max(1.0) || k as usize >= steps {
                    return Err(bad(
                        "release.at",
                        format!(
                            "got {at:?} s, expected a whole number of control periods (dt = {dt:?} s) before the end ({duration:?} s)"
                        ),
                    ));
                }
                // The same arm, as resolved above, on a free-floating base.
                let arm = resolved
                    .plant
                    .arm
                    .as_ref()
                    .expect("the arm is resolved before the release");
                Some((k as usize, arm.to_model(Mount::FreeFloating, "plant.arm.")?))
            }
        };

        // Trajectory.
        let path = match &self.trajectory {
            TrajectorySpec::Circle {
                center,
                radius,
                period,
                phase,
            } => {
                let c = [
                    finite("trajectory.center[0]", center[0])?,
                    finite("trajectory.center[1]", center[1])?,
                ];
                let period = finite("trajectory.period", *period)?;
                if period == 0.0 {
                    return Err(bad(
                        "trajectory.period",
                        "got 0, expected a non-zero period (negative runs clockwise)",
                    ));
                }
                Trajectory::Circle {
                    center: c.into(),
                    radius: positive("trajectory.radius", *radius)?,
                    period,
                    phase: finite("trajectory.phase", *phase)?,
                }
            }
            TrajectorySpec::PointToPoint {
                from,
                to,
                start,
                duration,
            } => Trajectory::PointToPoint {
                from: [
                    finite("trajectory.from[0]", from[0])?,
                    finite("trajectory.from[1]", from[1])?,
                ]
                .into(),
                to: [
                    finite("trajectory.to[0]", to[0])?,
                    finite("trajectory.to[1]", to[1])?,
                ]
                .into(),
                start: finite("trajectory.start", *start)?,
                duration: positive("trajectory.duration", *duration)?,
            },
            TrajectorySpec::Csv { file } => Trajectory::Samples(
                res.samples
                    .clone()
                    .ok_or_else(|| bad("trajectory.file", format!("\"{file}\" was not loaded")))?,
            ),
        };

        // IK and initial state.
        let mode = match self.ik.mode {
            IkModeSpec::BaseFrame => IkMode::BaseFrame,
            IkModeSpec::GeneralizedJacobian => IkMode::GeneralizedJacobian,
        };
        if mode == IkMode::GeneralizedJacobian && !mount.is_free() {
            return Err(bad(
                "ik.mode",
                "generalized-jacobian needs plant.base = \"free\"",
            ));
        }
        let elbow = match self.ik.elbow {
            ElbowSpec::Positive => Elbow::Positive,
            ElbowSpec::Negative => Elbow::Negative,
        };
        let init = &self.initial;
        if !mount.is_free() && (init.base.is_some() || init.base_velocity.is_some()) {
            return Err(bad(
                "initial.base",
                "only a free-floating base has a base pose; remove it or set plant.base = \"free\"",
            ));
        }
        let base0 = init.base.unwrap_or([0.0; 3]);
        let base_v0 = init.base_velocity.unwrap_or([0.0; 3]);
        for (i, v) in base0.iter().enumerate() {
            let (max, unit) = [(MAX_BASE_OFFSET, "m"); 2]
                .get(i)
                .copied()
                .unwrap_or((MAX_INITIAL_ANGLE, "rad"));
            bounded(&format!("initial.base[{i}]"), *v, max, unit)?;
        }
        for (i, v) in base_v0.iter().enumerate() {
            let unit = if i < 2 { "m/s" } else { "rad/s" };
            let key = format!("initial.base_velocity[{i}]");
            bounded(&key, *v, MAX_REFERENCE_RATE, unit)?;
        }
        if mode == IkMode::GeneralizedJacobian && base_v0 != [0.0; 3] {
            return Err(bad(
                "initial.base_velocity",
                "generalized-jacobian references assume the arm starts at rest (zero momentum); remove the base velocity",
            ));
        }
        let reference = joint_reference(&plant, &path, mode, elbow, base0, dt, steps)?;
        let joint_values = |key: &str, v: &Option<Vec<f64>>, default: Vec<f64>, max, unit| match v {
            None => Ok(default),
            Some(v) if v.len() != n => Err(bad(
                key,
                format!("{} values, expected {n} (one per joint)", v.len()),
            )),
            Some(v) => {
                for (i, x) in v.iter().enumerate() {
                    bounded(&format!("{key}[{i}]"), *x, max, unit)?;
                }
                Ok(v.clone())
            }
        };
        let q_ref = reference.q[0].to_vec();
        let q0 = joint_values("initial.q", &init.q, q_ref, MAX_INITIAL_ANGLE, "rad")?;
        let qd0 = joint_values(
            "initial.qd",
            &init.qd,
            vec![0.0; n],
            MAX_REFERENCE_RATE,
            "rad/s",
        )?;
        if mode == IkMode::GeneralizedJacobian && qd0.iter().any(|v| *v != 0.0) {
            return Err(bad(
                "initial.qd",
                "generalized-jacobian references assume the arm starts at rest; remove initial.qd",
            ));
        }
        let mut x0 = Vec::with_capacity(2 * plant.nq());
        if mount.is_free() {
            x0.extend(base0);
        }
        x0.extend(&q0);
        if mount.is_free() {
            x0.extend(base_v0);
        }
        x0.extend(&qd0);
        resolved.initial = InitialSpec {
            q: Some(q0),
            qd: Some(qd0),
            base: mount.is_free().then_some(base0),
            base_velocity: mount.is_free().then_some(base_v0),
        };

        // Controller.
        let c = &self.controller;
        let kp = c.kp.resolve("controller.kp", n)?;
        let ki = c.ki.resolve("controller.ki", n)?;
        let kd = c.kd.resolve("controller.kd", n)?;
        resolved.controller.kp = Gains::PerJoint(kp.clone());
        resolved.controller.ki = Gains::PerJoint(ki.clone());
        resolved.controller.kd = Gains::PerJoint(kd.clone());
        let gravity_model =
            |g: f64| GravityModel::new(&plant, gravity("controller.gravity_model_g", g)?);
        let derivative = c.derivative.to_rate();
        if c.adaptive.is_some() && c.kind != ControllerKind::PidAdaptiveGravity {
            return Err(bad(
                "controller.adaptive",
                format!(
                    "given for kind = \"{}\"; it applies to \"pid-adaptive-gravity\" only",
                    c.kind.name()
                ),
            ));
        }
        let controller = match c.kind {
            ControllerKind::PidAdaptiveGravity => {
                if c.fuzzy.is_some() || c.gravity_model_g.is_some() {
                    return Err(bad(
                        if c.fuzzy.is_some() {
                            "controller.fuzzy"
                        } else {
                            "controller.gravity_model_g"
                        },
                        "given for kind = \"pid-adaptive-gravity\"; its gravity estimate starts at controller.adaptive.initial_g",
                    ));
                }
                let a = c.adaptive.unwrap_or_default();
                finite("controller.adaptive.initial_g", a.initial_g)?;
                for (key, v) in [("gain", a.gain), ("lambda", a.lambda)] {
                    if !(v.is_finite() && v >= 0.0) {
                        return Err(bad(
                            format!("controller.adaptive.{key}"),
                            format!("got {v:?}, expected a finite value >= 0"),
                        ));
                    }
                }
                resolved.controller.adaptive = Some(a);
                AnyController::Adaptive(AdaptiveGravityPid {
                    pid: Pid {
                        kp,
                        ki,
                        kd,
                        derivative,
                        gravity: None,
                    },
                    regressor: GravityModel::new(&plant, 1.0)?,
                    initial_g: a.initial_g,
                    gain: a.gain,
                    lambda: a.lambda,
                })
            }
            ControllerKind::Pid | ControllerKind::PidGravity => {
                if c.fuzzy.is_some() {
                    return Err(bad(
                        "controller.fuzzy",
                        format!(
                            "given for kind = \"{}\"; it applies to \"fuzzy-pid\" only",
                            c.kind.name()
                        ),
                    ));
                }
                let gravity = match (c.kind, c.gravity_model_g) {
                    (ControllerKind::Pid, Some(_)) => {
                        return Err(bad(
                            "controller.gravity_model_g",
                            "given for kind = \"pid\"; use kind = \"pid-gravity\" for gravity compensation",
                        ));
                    }
                    (ControllerKind::Pid, None) => None,
                    (_, g) => {
                        let g = g.unwrap_or(9.8);
                        resolved.controller.gravity_model_g = Some(g);
                        Some(gravity_model(g)?)
                    }
                };
                AnyController::Pid(Pid {
                    kp,
                    ki,
                    kd,
                    derivative,
                    gravity,
                })
            }
            ControllerKind::FuzzyPid => {
                let f = c.fuzzy.clone().unwrap_or_default();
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
                let engine = Engine::new(
                    &system,
                    EngineOptions {
                        resolution,
                        ..Default::default()
                    },
                )
                .map_err(|e| bad("controller.fuzzy.fis", format!("{}: {e}", f.fis)))?;
                for (key, v) in [
                    ("ke", f.ke),
                    ("kec", f.kec),
                    ("k1", f.k1),
                    ("k2", f.k2),
                    ("k3", f.k3),
                ] {
                    finite(&format!("controller.fuzzy.{key}"), v)?;
                }
                let gravity = c.gravity_model_g.map(gravity_model).transpose()?;
                let params = FuzzyPidParams {
                    kp0: kp,
                    ki0: ki,
                    kd0: kd,
                    ke: f.ke,
                    kec: f.kec,
                    k1: f.k1,
                    k2: f.k2,
                    k3: f.k3,
                    derivative,
                    ec: f.ec.to_rate(),
                    saturate_inputs: f.saturate_inputs,
                    gain_floor: match f.gain_floor {
                        GainFloorSpec::None => GainFloor::None,
                        GainFloorSpec::Zero => GainFloor::Zero,
                    },
                    tables: match f.tables {
                        TablesSpec::AsPrinted => TableAssignment::AsPrinted,
                        TablesSpec::Swapped => TableAssignment::Swapped,
                    },
                    gravity,
                };
                resolved.controller.fuzzy = Some(f);
                AnyController::Fuzzy(Box::new(FuzzyPid::new(params, engine)?))
            }
        };
        let name = self.name_or(fallback_name);
        resolved.name = Some(name.clone());
        Ok(Case {
            name,
            plant,
            reference,
            controller,
            x0,
            integrator,
            release,
            torque_limit,
            resolved,
        })
    }
}

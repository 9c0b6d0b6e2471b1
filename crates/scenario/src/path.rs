//! `[trajectory]`: the end-effector path in the task frame.

use serde::{Deserialize, Serialize};

use super::Resources;
use super::initial::MAX_INITIAL_ANGLE;
use spacearm_sim::error::SimError;
use spacearm_sim::joint_trajectory::{JointPath, Waypoints};
use spacearm_sim::trajectory::Trajectory;
use spacearm_sim::values::{bad, finite, positive};

/// `[trajectory]`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "kebab-case", try_from = "TrajectoryFields")]
pub enum TrajectorySpec {
    /// Eq. (9) by default: centre (0.85, 0) m, radius 0.28 m, period 10 s, phase 0. For a URDF
    /// arm the centre has three values and the circle lies in the plane through it normal to
    /// `normal` (default: world z); absent, the centre is placed so that the circle starts at
    /// the end effector in `ik.posture` (see docs/choices.md).
    Circle {
        /// Centre, m: (x, y) in the planar task frame (joint 1 at the origin), (x, y, z) in
        /// the world for a URDF arm.
        #[serde(default, skip_serializing_if = "Option::is_none")]
        center: Option<Vec<f64>>,
        /// Radius, m (positive, at most [`MAX_RADIUS`]).
        radius: f64,
        /// Time of one lap, s; non-zero, negative runs clockwise.
        period: f64,
        /// Angle on the circle at t = 0, rad, from the plane's first axis (+x for the planar
        /// arm), positive towards its second (+y).
        phase: f64,
        /// Normal of the circle's plane, for a URDF arm only.
        #[serde(default, skip_serializing_if = "Option::is_none")]
        normal: Option<[f64; 3]>,
    },
    /// Quintic rest-to-rest move. For a URDF arm `from` and `to` have three values, and `from`
    /// defaults to the end effector in `ik.posture`.
    PointToPoint {
        /// Start point, m (required for the planar arm).
        #[serde(default, skip_serializing_if = "Option::is_none")]
        from: Option<Vec<f64>>,
        /// End point, m.
        to: Vec<f64>,
        /// When the move begins, s (default 0); the end effector rests at `from` before.
        start: f64,
        /// How long the move lasts, s (positive); it rests at `to` after.
        duration: f64,
    },
    /// CSV of t, x, y (path relative to the scenario file). For a URDF arm the (x, y) are
    /// coordinates in the plane through `center` normal to `normal` (as the circle's).
    Csv {
        /// The CSV file, relative to the scenario (absolute in the resolved scenario).
        file: String,
        /// Origin of the samples' plane, m, for a URDF arm only.
        #[serde(default, skip_serializing_if = "Option::is_none")]
        center: Option<Vec<f64>>,
        /// Normal of the samples' plane, for a URDF arm only.
        #[serde(default, skip_serializing_if = "Option::is_none")]
        normal: Option<[f64; 3]>,
    },
    /// Joint space: rest-to-rest quintics between `waypoints` (one angle per joint, rad; m for
    /// a prismatic joint) reached at `times` (s, strictly increasing). No IK: any number of
    /// joints, planar or URDF.
    JointQuintic {
        /// When each waypoint is reached, s, strictly increasing.
        times: Vec<f64>,
        /// One joint vector per time.
        waypoints: Vec<Vec<f64>>,
    },
    /// Joint space: a CSV of `t, q1 … qn` (path relative to the scenario file) through which a
    /// cubic spline runs, as through the task-space CSV's rows.
    JointCsv {
        /// The CSV file, relative to the scenario (absolute in the resolved scenario).
        file: String,
    },
}

/// The circle of eq. (9): centre (0.85, 0) m, radius 0.28 m, period 10 s.
const CENTER: [f64; 2] = [0.85, 0.0];
const RADIUS: f64 = 0.28;
const PERIOD: f64 = 10.0;

impl Default for TrajectorySpec {
    fn default() -> Self {
        TrajectorySpec::Circle {
            center: Some(CENTER.to_vec()),
            radius: RADIUS,
            period: PERIOD,
            phase: 0.0,
            normal: None,
        }
    }
}

/// Every key a `[trajectory]` table may hold, read as a plain struct so that a bad value is
/// reported at its own key (`trajectory.radius`): serde's internally tagged enums buffer the
/// table and lose the key and position.
#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct TrajectoryFields {
    kind: TrajectoryKind,
    center: Option<Vec<f64>>,
    normal: Option<[f64; 3]>,
    radius: Option<f64>,
    period: Option<f64>,
    phase: Option<f64>,
    from: Option<Vec<f64>>,
    to: Option<Vec<f64>>,
    start: Option<f64>,
    duration: Option<f64>,
    file: Option<String>,
    times: Option<Vec<f64>>,
    waypoints: Option<Vec<Vec<f64>>>,
}

#[derive(Clone, Copy, PartialEq, Eq)]
enum TrajectoryKind {
    Circle,
    PointToPoint,
    Csv,
    JointQuintic,
    JointCsv,
}

spacearm_planar::keyword_serde!(TrajectoryKind {
    Circle = "circle",
    PointToPoint = "point-to-point",
    Csv = "csv",
    JointQuintic = "joint-quintic",
    JointCsv = "joint-csv"
});

impl TryFrom<TrajectoryFields> for TrajectorySpec {
    type Error = String;

    fn try_from(f: TrajectoryFields) -> Result<Self, String> {
        let (kind, keys) = match f.kind {
            TrajectoryKind::Circle => (
                "circle",
                &["center", "radius", "period", "phase", "normal"][..],
            ),
            TrajectoryKind::PointToPoint => {
                ("point-to-point", &["from", "to", "start", "duration"][..])
            }
            TrajectoryKind::Csv => ("csv", &["file", "center", "normal"][..]),
            TrajectoryKind::JointQuintic => ("joint-quintic", &["times", "waypoints"][..]),
            TrajectoryKind::JointCsv => ("joint-csv", &["file"][..]),
        };
        let given = [
            ("center", f.center.is_some()),
            ("normal", f.normal.is_some()),
            ("radius", f.radius.is_some()),
            ("period", f.period.is_some()),
            ("phase", f.phase.is_some()),
            ("from", f.from.is_some()),
            ("to", f.to.is_some()),
            ("start", f.start.is_some()),
            ("duration", f.duration.is_some()),
            ("file", f.file.is_some()),
            ("times", f.times.is_some()),
            ("waypoints", f.waypoints.is_some()),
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
                center: f.center,
                radius: f.radius.unwrap_or(RADIUS),
                period: f.period.unwrap_or(PERIOD),
                phase: f.phase.unwrap_or(0.0),
                normal: f.normal,
            },
            TrajectoryKind::PointToPoint => TrajectorySpec::PointToPoint {
                from: f.from,
                to: f.to.ok_or_else(|| needs("to"))?,
                start: f.start.unwrap_or(0.0),
                duration: f.duration.ok_or_else(|| needs("duration"))?,
            },
            TrajectoryKind::Csv => TrajectorySpec::Csv {
                file: f.file.ok_or_else(|| needs("file"))?,
                center: f.center,
                normal: f.normal,
            },
            TrajectoryKind::JointQuintic => TrajectorySpec::JointQuintic {
                times: f.times.ok_or_else(|| needs("times"))?,
                waypoints: f.waypoints.ok_or_else(|| needs("waypoints"))?,
            },
            TrajectoryKind::JointCsv => TrajectorySpec::JointCsv {
                file: f.file.ok_or_else(|| needs("file"))?,
            },
        })
    }
}

/// `N` finite coordinates at `key`.
pub(super) fn coordinates<const N: usize>(key: &str, p: &[f64]) -> Result<[f64; N], SimError> {
    if p.len() != N {
        let arm = if N == 2 {
            "the planar arm (three for a URDF arm)"
        } else {
            "a URDF arm (two for the planar arm)"
        };
        return Err(bad(
            key,
            format!("{} values, expected {N} for {arm}", p.len()),
        ));
    }
    let mut out = [0.0; N];
    for (i, (o, v)) in out.iter_mut().zip(p).enumerate() {
        *o = finite(&format!("{key}[{i}]"), *v)?;
    }
    Ok(out)
}

fn point(key: &str, p: &[f64]) -> Result<nalgebra::Vector2<f64>, SimError> {
    Ok(coordinates::<2>(key, p)?.into())
}

/// Keys of `[trajectory]` that only a URDF arm reads.
fn refuse_spatial_keys(normal: &Option<[f64; 3]>, key: &str) -> Result<(), SimError> {
    match normal {
        Some(_) => Err(bad(
            key,
            "applies to a URDF arm (plant.model) only; the planar arm moves in its own plane",
        )),
        None => Ok(()),
    }
}

impl TrajectorySpec {
    /// Whether the path is given in joint space (no IK).
    pub fn is_joint_space(&self) -> bool {
        matches!(
            self,
            TrajectorySpec::JointQuintic { .. } | TrajectorySpec::JointCsv { .. }
        )
    }

    /// The joint-space path for an arm of `joints` joints, or None for a task-space path; a
    /// CSV's rows come from `res`.
    pub fn joint_path(
        &self,
        res: &Resources,
        joints: usize,
    ) -> Result<Option<JointPath>, SimError> {
        Ok(Some(match self {
            TrajectorySpec::JointQuintic { times, waypoints } => {
                JointPath::Quintic(Waypoints::new("trajectory", times, waypoints, joints)?)
            }
            TrajectorySpec::JointCsv { file } => {
                let w = res
                    .joint_waypoints
                    .clone()
                    .ok_or_else(|| bad("trajectory.file", format!("\"{file}\" was not loaded")))?;
                if w.joints() != joints {
                    return Err(bad(
                        "trajectory.file",
                        format!(
                            "\"{file}\" has {} joint columns after t, the arm has {joints} joints",
                            w.joints()
                        ),
                    ));
                }
                JointPath::Spline(w)
            }
            _ => return Ok(None),
        }))
        .and_then(|path| {
            // As initial angles are: the reference starts the arm at its first waypoint.
            let w = path.as_ref().map(JointPath::waypoints);
            let far = w.and_then(|w| {
                w.points().iter().enumerate().find_map(|(i, p)| {
                    p.iter()
                        .find(|v| v.abs() > MAX_INITIAL_ANGLE)
                        .map(|v| (i, *v))
                })
            });
            match (far, self) {
                (None, _) => Ok(path),
                (Some((i, v)), TrajectorySpec::JointQuintic { .. }) => Err(bad(
                    format!("trajectory.waypoints[{i}]"),
                    format!("{v:?}, expected within ±{MAX_INITIAL_ANGLE} (rad or m)"),
                )),
                (Some((i, v)), _) => Err(bad(
                    "trajectory.file",
                    format!(
                        "data row {}: {v:?}, expected joint values within ±{MAX_INITIAL_ANGLE} (rad or m)",
                        i + 1
                    ),
                )),
            }
        })
    }

    /// The path; a CSV path takes its samples from `res`.
    pub fn build(&self, res: &Resources) -> Result<Trajectory, SimError> {
        Ok(match self {
            TrajectorySpec::Circle {
                center,
                radius,
                period,
                phase,
                normal,
            } => {
                refuse_spatial_keys(normal, "trajectory.normal")?;
                let center = point("trajectory.center", center.as_deref().unwrap_or(&CENTER))?;
                circle(center, *radius, *period, *phase)?
            }
            TrajectorySpec::PointToPoint {
                from,
                to,
                start,
                duration,
            } => Trajectory::PointToPoint {
                from: point(
                    "trajectory.from",
                    from.as_deref().ok_or_else(|| {
                        bad("trajectory.from", "missing; the planar arm needs it")
                    })?,
                )?,
                to: point("trajectory.to", to)?,
                start: finite("trajectory.start", *start)?,
                duration: positive("trajectory.duration", *duration)?,
            },
            TrajectorySpec::Csv {
                file,
                center,
                normal,
            } => {
                refuse_spatial_keys(normal, "trajectory.normal")?;
                if center.is_some() {
                    refuse_spatial_keys(&Some([0.0; 3]), "trajectory.center")?;
                }
                Trajectory::Samples(samples(res, file)?)
            }
            TrajectorySpec::JointQuintic { .. } | TrajectorySpec::JointCsv { .. } => {
                return Err(bad(
                    "trajectory.kind",
                    "a joint-space path has no end-effector path (build it with joint_path)",
                ));
            }
        })
    }

    /// This section with the planar defaults written out (the centre of eq. 9).
    pub fn resolved_planar(&self) -> TrajectorySpec {
        let mut out = self.clone();
        if let TrajectorySpec::Circle { center, .. } = &mut out {
            center.get_or_insert_with(|| CENTER.to_vec());
        }
        out
    }
}

/// The samples of a `csv` path, loaded by the caller.
pub(super) fn samples(
    res: &Resources,
    file: &str,
) -> Result<spacearm_sim::trajectory::Samples, SimError> {
    res.samples
        .clone()
        .ok_or_else(|| bad("trajectory.file", format!("\"{file}\" was not loaded")))
}

/// Largest circle radius a scenario accepts, m: a kilometre, far beyond any arm's reach, so that
/// an absurd radius is named as such rather than as an unreachable IK target of infinite distance.
pub const MAX_RADIUS: f64 = 1e3;

/// A circle (in the planar task frame, or in a plane's coordinates) with checked keys.
pub(super) fn circle(
    center: nalgebra::Vector2<f64>,
    radius: f64,
    period: f64,
    phase: f64,
) -> Result<Trajectory, SimError> {
    let period = finite("trajectory.period", period)?;
    if period == 0.0 {
        return Err(bad(
            "trajectory.period",
            "got 0, expected a non-zero period (negative runs clockwise)",
        ));
    }
    let radius = positive("trajectory.radius", radius)?;
    if radius > MAX_RADIUS {
        return Err(bad(
            "trajectory.radius",
            format!("got {radius:e} m, expected at most {MAX_RADIUS:e} m"),
        ));
    }
    Ok(Trajectory::Circle {
        center,
        radius,
        period,
        phase: finite("trajectory.phase", phase)?,
    })
}

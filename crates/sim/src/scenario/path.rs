//! `[trajectory]`: the end-effector path in the task frame.

use serde::{Deserialize, Serialize};

use super::Resources;
use super::values::{bad, finite, positive};
use crate::error::SimError;
use crate::trajectory::Trajectory;

/// `[trajectory]`.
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

/// The circle of eq. (9): centre (0.85, 0) m, radius 0.28 m, period 10 s.
const CENTER: [f64; 2] = [0.85, 0.0];
const RADIUS: f64 = 0.28;
const PERIOD: f64 = 10.0;

impl Default for TrajectorySpec {
    fn default() -> Self {
        TrajectorySpec::Circle {
            center: CENTER,
            radius: RADIUS,
            period: PERIOD,
            phase: 0.0,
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

spacearm_model::keyword_serde!(TrajectoryKind {
    Circle = "circle",
    PointToPoint = "point-to-point",
    Csv = "csv"
});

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
                center: f.center.unwrap_or(CENTER),
                radius: f.radius.unwrap_or(RADIUS),
                period: f.period.unwrap_or(PERIOD),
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

fn point(key: &str, p: [f64; 2]) -> Result<nalgebra::Vector2<f64>, SimError> {
    Ok([
        finite(&format!("{key}[0]"), p[0])?,
        finite(&format!("{key}[1]"), p[1])?,
    ]
    .into())
}

impl TrajectorySpec {
    /// The path; a CSV path takes its samples from `res`.
    pub fn build(&self, res: &Resources) -> Result<Trajectory, SimError> {
        Ok(match self {
            TrajectorySpec::Circle {
                center,
                radius,
                period,
                phase,
            } => {
                let center = point("trajectory.center", *center)?;
                let period = finite("trajectory.period", *period)?;
                if period == 0.0 {
                    return Err(bad(
                        "trajectory.period",
                        "got 0, expected a non-zero period (negative runs clockwise)",
                    ));
                }
                Trajectory::Circle {
                    center,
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
                from: point("trajectory.from", *from)?,
                to: point("trajectory.to", *to)?,
                start: finite("trajectory.start", *start)?,
                duration: positive("trajectory.duration", *duration)?,
            },
            TrajectorySpec::Csv { file } => Trajectory::Samples(
                res.samples
                    .clone()
                    .ok_or_else(|| bad("trajectory.file", format!("\"{file}\" was not loaded")))?,
            ),
        })
    }
}

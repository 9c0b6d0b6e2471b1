//! Task-space paths for the end effector: the paper's circle (eq. 9), a quintic point-to-point
//! move, and user samples of (t, x, y). Positions are in the task frame (see `reference`).

use nalgebra::Vector2;

use crate::error::SimError;

/// Desired end-effector position and velocity at one instant.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TaskPoint {
    /// Desired end-effector position, m.
    pub p: Vector2<f64>,
    /// Its velocity, m/s.
    pub v: Vector2<f64>,
}

/// A desired end-effector path p_d(t) with its velocity.
#[derive(Debug, Clone, PartialEq)]
pub enum Trajectory {
    /// p = c + r (cos(ωt + φ0), sin(ωt + φ0)), ω = 2π / period (counter-clockwise for period > 0).
    /// The paper's eq. (9): c = (0.85, 0), r = 0.28, period 10 s (ω = π/5), φ0 = 0.
    Circle {
        /// c, m.
        center: Vector2<f64>,
        /// r, m.
        radius: f64,
        /// Time of one lap, s (negative: clockwise).
        period: f64,
        /// φ0, rad.
        phase: f64,
    },
    /// Rest-to-rest move from `from` to `to` starting at `start` and lasting `duration`, with the
    /// quintic time law s(τ) = 10τ³ − 15τ⁴ + 6τ⁵ (zero velocity and acceleration at both ends).
    PointToPoint {
        /// Start point, m.
        from: Vector2<f64>,
        /// End point, m.
        to: Vector2<f64>,
        /// When the move begins, s.
        start: f64,
        /// How long it lasts, s.
        duration: f64,
    },
    /// Samples (t, x, y) with strictly increasing t, interpolated by a C¹ cubic Hermite spline
    /// (Catmull–Rom tangents, one-sided at the ends). Before the first sample and after the last
    /// the end effector rests at the end points.
    Samples(Samples),
}

/// At most 40 characters of a piece of input, quoted, for an error message.
fn shorten(field: &str) -> String {
    let mut s: String = field.chars().take(40).collect();
    if field.chars().count() > 40 {
        s.push('…');
    }
    format!("{s:?}")
}

/// Validated (t, x, y) samples.
#[derive(Debug, Clone, PartialEq)]
pub struct Samples {
    t: Vec<f64>,
    p: Vec<Vector2<f64>>,
    /// Tangents dp/dt at each sample.
    m: Vec<Vector2<f64>>,
}

impl Samples {
    /// At least two samples, finite values, strictly increasing times. `what` names the source
    /// (the file) for errors; rows are reported 1-based among the data rows.
    pub fn new(rows: &[(f64, f64, f64)], what: &str) -> Result<Self, SimError> {
        if rows.len() < 2 {
            return Err(SimError::Invalid {
                key: what.to_string(),
                reason: format!(
                    "{} samples, expected at least 2 rows of t, x, y",
                    rows.len()
                ),
            });
        }
        for (i, &(t, x, y)) in rows.iter().enumerate() {
            if !(t.is_finite() && x.is_finite() && y.is_finite()) {
                return Err(SimError::Invalid {
                    key: format!("{what} row {}", i + 1),
                    reason: format!("({t}, {x}, {y}) is not finite"),
                });
            }
            if i > 0 && t <= rows[i - 1].0 {
                return Err(SimError::Invalid {
                    key: format!("{what} row {}", i + 1),
                    reason: format!("t = {t} does not increase (previous t = {})", rows[i - 1].0),
                });
            }
        }
        let t: Vec<f64> = rows.iter().map(|r| r.0).collect();
        let p: Vec<Vector2<f64>> = rows.iter().map(|r| Vector2::new(r.1, r.2)).collect();
        let n = t.len();
        let m = (0..n)
            .map(|i| {
                let (a, b) = (i.saturating_sub(1), (i + 1).min(n - 1));
                (p[b] - p[a]) / (t[b] - t[a])
            })
            .collect();
        Ok(Samples { t, p, m })
    }

    /// Read `t, x, y` rows from CSV text: comma- or whitespace-separated, `#` comments and
    /// blank lines skipped, an optional header row. Errors name `what` (the file) and the
    /// line, and quote at most 40 characters of a bad field.
    pub fn parse(text: &str, what: &str) -> Result<Self, SimError> {
        let rows: Vec<(f64, f64, f64)> = parse_table(text, what, Columns::TaskXy)?
            .into_iter()
            .map(|r| (r[0], r[1], r[2]))
            .collect();
        Samples::new(&rows, what)
    }

    /// The samples as `(t, x, y)` rows, s and m.
    pub fn rows(&self) -> impl Iterator<Item = (f64, f64, f64)> + '_ {
        self.t.iter().zip(&self.p).map(|(&t, p)| (t, p.x, p.y))
    }

    fn sample(&self, t: f64) -> TaskPoint {
        let n = self.t.len();
        if t <= self.t[0] {
            return TaskPoint {
                p: self.p[0],
                v: Vector2::zeros(),
            };
        }
        if t >= self.t[n - 1] {
            return TaskPoint {
                p: self.p[n - 1],
                v: Vector2::zeros(),
            };
        }
        // Interval i with t_i <= t < t_{i+1}.
        let i = self.t.partition_point(|&ti| ti <= t) - 1;
        let h = self.t[i + 1] - self.t[i];
        let s = (t - self.t[i]) / h;
        let [h00, h10, h01, h11] = hermite(s).value;
        let [d00, d10, d01, d11] = hermite(s).slope;
        let (p0, p1, m0, m1) = (self.p[i], self.p[i + 1], self.m[i], self.m[i + 1]);
        TaskPoint {
            p: p0 * h00 + m0 * (h * h10) + p1 * h01 + m1 * (h * h11),
            v: (p0 * d00 + p1 * d01) / h + m0 * d10 + m1 * d11,
        }
    }
}

/// The cubic Hermite basis at s ∈ [0, 1] (for p0, h·m0, p1, h·m1) and its first and second
/// derivatives in s; shared by the task-space and the joint-space splines.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Hermite {
    pub value: [f64; 4],
    pub slope: [f64; 4],
    pub curvature: [f64; 4],
}

#[inline]
pub(crate) fn hermite(s: f64) -> Hermite {
    let (s2, s3) = (s * s, s * s * s);
    Hermite {
        value: [
            2.0 * s3 - 3.0 * s2 + 1.0,
            s3 - 2.0 * s2 + s,
            -2.0 * s3 + 3.0 * s2,
            s3 - s2,
        ],
        slope: [
            6.0 * s2 - 6.0 * s,
            3.0 * s2 - 4.0 * s + 1.0,
            -6.0 * s2 + 6.0 * s,
            3.0 * s2 - 2.0 * s,
        ],
        curvature: [
            12.0 * s - 6.0,
            6.0 * s - 4.0,
            -12.0 * s + 6.0,
            6.0 * s - 2.0,
        ],
    }
}

/// How many columns a CSV table has.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum Columns {
    /// `t, x, y`.
    TaskXy,
    /// `t, q1 … qn`: as many as the first data row, at least two.
    AsFirstRow,
}

/// One data row of a table: its numbers, and the line it was read from.
type Row = (usize, Vec<f64>);

/// Split one line into its fields and parse them: the numbers, the count, and the first bad
/// field (column and text).
/// The numbers of one row's fields (NaN for a field that is not one), and the first such field
/// with its column.
fn fields<'a>(raw: impl Iterator<Item = &'a str>) -> (Vec<f64>, Option<(usize, &'a str)>) {
    let mut values = Vec::new();
    let mut bad = None;
    for (c, f) in raw.enumerate() {
        match f.parse::<f64>() {
            Ok(x) => values.push(x),
            Err(_) => {
                bad = bad.or(Some((c, f)));
                values.push(f64::NAN);
            }
        }
    }
    (values, bad)
}

/// The line (from 1) where the record the csv crate places at byte `byte` of `text` starts:
/// the crate's own line count skips blank lines, and its offset is where it began skipping
/// blank lines (and, with `comments`, lines starting with `#`).
pub fn record_line(text: &str, byte: u64, comments: bool) -> usize {
    let bytes = text.as_bytes();
    let mut at = usize::try_from(byte)
        .unwrap_or(bytes.len())
        .min(bytes.len());
    loop {
        while at < bytes.len() && bytes[at].is_ascii_whitespace() {
            at += 1;
        }
        if comments && at < bytes.len() && bytes[at] == b'#' {
            while at < bytes.len() && bytes[at] != b'\n' {
                at += 1;
            }
        } else {
            break;
        }
    }
    bytes[..at].iter().filter(|&&b| b == b'\n').count() + 1
}

/// The rows of CSV text with their line numbers, read by the csv crate (quoted fields, `#`
/// comments, trimmed), each field further split on whitespace so that whitespace-separated
/// files read as well; blank and comment lines skipped.
fn records(text: &str, what: &str) -> Result<Vec<(usize, Vec<String>)>, SimError> {
    let mut reader = csv::ReaderBuilder::new()
        .has_headers(false)
        .flexible(true)
        .trim(csv::Trim::All)
        .comment(Some(b'#'))
        .from_reader(text.as_bytes());
    let mut out = Vec::new();
    let mut record = csv::StringRecord::new();
    loop {
        let more = reader
            .read_record(&mut record)
            .map_err(|e| SimError::Invalid {
                key: what.to_string(),
                reason: format!("not CSV: {}", shorten(&e.to_string())),
            })?;
        if !more {
            return Ok(out);
        }
        let line = record_line(text, record.position().map_or(0, csv::Position::byte), true);
        let split: Vec<String> = record
            .iter()
            .flat_map(str::split_whitespace)
            .map(str::to_string)
            .collect();
        // Blank, and comments after leading blanks (the csv crate sees `#` only first).
        if split.is_empty() || split[0].starts_with('#') {
            continue;
        }
        out.push((line, split));
    }
}

/// Read a table of `t, …` rows from CSV text: comma- or whitespace-separated, `#` comments and
/// blank lines skipped, an optional header row; every value finite, t strictly increasing and
/// the motion between rows finite. Errors name `what` (the file) and the line, and quote at
/// most 40 characters of a bad field.
pub(crate) fn parse_table(
    text: &str,
    what: &str,
    columns: Columns,
) -> Result<Vec<Vec<f64>>, SimError> {
    let at = |line: usize, reason: String| SimError::Invalid {
        key: format!("{what}:{line}"),
        reason,
    };
    let mut rows: Vec<Row> = Vec::new();
    let mut first = true;
    for (line_no, raw) in records(text, what)? {
        let (v, bad) = fields(raw.iter().map(String::as_str));
        // A task table reads its first three fields; a longer row is a count error.
        let bad = bad.filter(|(c, _)| columns != Columns::TaskXy || *c < 3);
        if std::mem::take(&mut first) && bad.is_some() {
            continue; // a header row such as `t,x,y`
        }
        if let Some((c, f)) = bad {
            return Err(at(
                line_no,
                format!("column {}: expected a number, found {}", c + 1, shorten(f)),
            ));
        }
        let width = match (columns, rows.first()) {
            (Columns::TaskXy, _) => 3,
            (Columns::AsFirstRow, Some((_, r))) => r.len(),
            (Columns::AsFirstRow, None) => v.len().max(2),
        };
        if v.len() != width {
            let names = match (columns, rows.first()) {
                (Columns::TaskXy, _) => "(t, x, y)".to_string(),
                (_, Some((l, _))) => format!("(t and one per joint, as line {l})"),
                (_, None) => "(t and at least one joint)".to_string(),
            };
            return Err(at(
                line_no,
                format!("expected {width} columns {names}, found {}", v.len()),
            ));
        }
        if let Some(c) = v.iter().position(|x| !x.is_finite()) {
            return Err(at(
                line_no,
                format!(
                    "column {}: expected a finite number, found {:?}",
                    c + 1,
                    v[c]
                ),
            ));
        }
        if let Some((previous_line, last)) = rows.last() {
            let t0 = last[0];
            if v[0] <= t0 {
                return Err(at(
                    line_no,
                    format!(
                        "t = {:?} does not increase (line {previous_line} has t = {t0:?})",
                        v[0]
                    ),
                ));
            }
            let speed = (1..width)
                .map(|c| (v[c] - last[c]) / (v[0] - t0))
                .fold(0.0, f64::hypot);
            if !speed.is_finite() {
                return Err(at(
                    line_no,
                    format!(
                        "the path from line {previous_line} moves faster than a number can hold"
                    ),
                ));
            }
        }
        rows.push((line_no, v));
    }
    Ok(rows.into_iter().map(|(_, v)| v).collect())
}

impl Trajectory {
    /// The paper's eq. (9).
    pub fn paper_circle() -> Self {
        Trajectory::Circle {
            center: Vector2::new(0.85, 0.0),
            radius: 0.28,
            period: 10.0,
            phase: 0.0,
        }
    }

    /// Desired position and velocity at time t.
    pub fn sample(&self, t: f64) -> TaskPoint {
        match self {
            Trajectory::Circle {
                center,
                radius,
                period,
                phase,
            } => {
                let w = std::f64::consts::TAU / period;
                let (s, c) = (w * t + phase).sin_cos();
                TaskPoint {
                    p: center + Vector2::new(c, s) * *radius,
                    v: Vector2::new(-s, c) * (radius * w),
                }
            }
            Trajectory::PointToPoint {
                from,
                to,
                start,
                duration,
            } => {
                let (s, ds) = quintic((t - start) / duration, *duration);
                TaskPoint {
                    p: from + (to - from) * s,
                    v: (to - from) * ds,
                }
            }
            Trajectory::Samples(samples) => samples.sample(t),
        }
    }
}

/// The rest-to-rest quintic time law at τ = (t − t₀)/T, clamped to [0, 1]: s = 10τ³ − 15τ⁴ + 6τ⁵
/// and its rate ds/dt = 30τ²(1 − τ)²/T (the same for a planar and a 3D move).
pub fn quintic(tau: f64, duration: f64) -> (f64, f64) {
    let tau = tau.clamp(0.0, 1.0);
    let s = tau * tau * tau * (10.0 - 15.0 * tau + 6.0 * tau * tau);
    (s, 30.0 * tau * tau * (1.0 - tau) * (1.0 - tau) / duration)
}

//! The figures of closed-loop runs ([`Record`]s): one case's set, a signal compared across runs,
//! end-effector paths, bar charts and series over iterations. Each returns [`Figure`]s; the
//! caller renders and stores them.

use spacearm_sim::Record;

use crate::figure::{Bar, Figure, Marker, MarkerShape, Panel, Series, Stroke, VLine};
use crate::palette::{self, DESIRED, EVENT, START};

pub use crate::lap::{one_lap, one_lap_of};

/// Why a figure cannot be made from the data given.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
pub enum FigureError {
    /// The record (of the case named) is empty.
    #[error("cannot chart {0}: the record has no samples")]
    NoSamples(String),
    /// The record (of the case named) has no joint signals.
    #[error("cannot chart {0}: the record has no joints")]
    NoJoints(String),
    /// A comparison was asked of no runs.
    #[error("nothing to compare: no runs given")]
    NoRuns,
    /// A bar chart was asked of no bars.
    #[error("no bars to draw")]
    NoBars,
    /// A series chart was asked of no panels or no x values.
    #[error("nothing to draw")]
    Nothing,
}

/// What one case's figures are about.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CaseInfo<'a> {
    /// Short machine name of the case (e.g. `fig12-fuzzy-ground`), shown beside the title.
    pub name: &'a str,
    /// Human title (e.g. "Fuzzy PID, fixed base, g = 9.8 m/s²").
    pub title: &'a str,
    /// Time of a ground-to-orbit release, s: marked on every time plot and on the path.
    pub release_at: Option<f64>,
}

/// A per-joint signal of a [`Record`], for [`compare_runs`].
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Signal {
    /// Joint torque τ, N·m.
    Tau,
    /// Joint error e = q_d − q, rad.
    Error,
    /// Proportional gain in force.
    Kp,
    /// Integral gain in force.
    Ki,
    /// Derivative gain in force.
    Kd,
    /// Measured joint angle q, rad.
    Q,
}

impl Signal {
    /// The signal's series, one per joint; empty when the run's controller does not publish
    /// it (a controller without gains).
    pub fn series(self, r: &Record) -> &[Vec<f64>] {
        match self {
            Signal::Tau => &r.tau,
            Signal::Error => &r.e,
            Signal::Kp => r.joint_signal("kp").unwrap_or_default(),
            Signal::Ki => r.joint_signal("ki").unwrap_or_default(),
            Signal::Kd => r.joint_signal("kd").unwrap_or_default(),
            Signal::Q => &r.q,
        }
    }

    /// Axis label for joint `j` (0-based), with units.
    pub fn axis_label(self, j: usize) -> String {
        let n = j + 1;
        match self {
            Signal::Tau => format!("joint {n} torque τ (N·m)"),
            Signal::Error => format!("joint {n} error e (rad)"),
            Signal::Kp => format!("joint {n} kp (N·m/rad)"),
            Signal::Ki => format!("joint {n} ki (N·m/(rad·s))"),
            Signal::Kd => format!("joint {n} kd (N·m·s/rad)"),
            Signal::Q => format!("joint {n} angle q (rad)"),
        }
    }
}

/// The label of the release line and marker.
pub const RELEASE: &str = "release";

/// One case's figures with their file stems: `joints`, `errors`, `torques`, `gains`, `path`,
/// on a free base `base`, and for an adaptive controller `gravity-estimate`.
pub fn case_figures(
    info: &CaseInfo,
    record: &Record,
) -> Result<Vec<(&'static str, Figure)>, FigureError> {
    check_record(record, info.name)?;
    let title = |what: &str| {
        if info.title.is_empty() {
            what.to_string()
        } else {
            format!("{}: {what}", info.title)
        }
    };
    let fig = |what: &str, panels: Vec<Panel>| {
        let mut panels = panels;
        for p in panels.iter_mut().filter(|p| p.shared_x) {
            mark_release(p, info.release_at);
        }
        Figure::new(title(what), info.name, panels)
    };
    let mut figures = vec![
        ("joints", fig("joint tracking", joint_panels(record))),
        ("errors", fig("joint errors", vec![error_panel(record)])),
        ("torques", fig("joint torques", torque_panels(record))),
        ("gains", fig("controller gains", gain_panels(record))),
    ];
    let release = info.release_at.and_then(|at| sample_at(&record.t, at));
    let views = crate::path_figures::path_views(record, release.map(|k| (k, RELEASE)));
    let path_title = if record.spatial() {
        "end-effector path (top, front, side)"
    } else {
        "end-effector path"
    };
    figures.push(("path", fig(path_title, views)));
    if record.free_base() {
        let base = crate::path_figures::base_panels(record);
        figures.push(("base", fig("base drift", base)));
    }
    if let Some(g_hat) = record.signal("g_hat") {
        let mut g = Panel::time("gravity estimate ĝ (m/s²)");
        g.series
            .push(Series::time(&record.t, g_hat, palette::run(0), Stroke::Solid).label("ĝ"));
        figures.push(("gravity-estimate", fig("gravity estimate", vec![g])));
    }
    Ok(figures)
}

fn mark_release(panel: &mut Panel, at: Option<f64>) {
    if let Some(x) = at.filter(|x| x.is_finite()) {
        panel.vlines.push(VLine {
            x,
            label: RELEASE.into(),
            colour: EVENT,
        });
    }
}

fn joint_panels(record: &Record) -> Vec<Panel> {
    let t = &record.t;
    (0..record.joints())
        .map(|j| {
            let mut p = Panel::time(format!("joint {} angle (rad)", j + 1));
            if let Some(q_des) = record.q_des.get(j) {
                p.series
                    .push(Series::time(t, q_des, DESIRED, Stroke::Dashed).label("desired"));
            }
            p.series.push(
                Series::time(t, &record.q[j], palette::joint(j), Stroke::Solid).label("actual"),
            );
            p
        })
        .collect()
}

fn error_panel(record: &Record) -> Panel {
    let mut p = Panel::time("joint error e = q_d − q (rad)");
    for (j, e) in record.e.iter().enumerate() {
        p.series.push(
            Series::time(&record.t, e, palette::joint(j), Stroke::Solid)
                .label(format!("joint {}", j + 1)),
        );
    }
    p
}

/// One panel per joint: the shoulder torque is often several times the elbow's.
fn torque_panels(record: &Record) -> Vec<Panel> {
    record
        .tau
        .iter()
        .enumerate()
        .map(|(j, tau)| {
            let mut p = Panel::time(Signal::Tau.axis_label(j));
            p.series.push(
                Series::time(&record.t, tau, palette::joint(j), Stroke::Solid)
                    .label(format!("joint {}", j + 1)),
            );
            p
        })
        .collect()
}

/// The paper's Fig. 11: one panel per gain, one line per joint.
fn gain_panels(record: &Record) -> Vec<Panel> {
    [
        (Signal::Kp, "kp (N·m/rad)"),
        (Signal::Ki, "ki (N·m/(rad·s))"),
        (Signal::Kd, "kd (N·m·s/rad)"),
    ]
    .into_iter()
    .map(|(signal, label)| {
        let mut p = Panel::time(label);
        for (j, g) in signal.series(record).iter().enumerate() {
            p.series.push(
                Series::time(&record.t, g, palette::joint(j), Stroke::Solid)
                    .label(format!("joint {}", j + 1)),
            );
        }
        p
    })
    .collect()
}

fn start_marker(at: (f64, f64)) -> Marker {
    Marker {
        at,
        colour: START,
        shape: MarkerShape::Circle,
        label: Some("start".into()),
    }
}

/// The first sample at or after `at`.
fn sample_at(t: &[f64], at: f64) -> Option<usize> {
    let slack = 1e-9 * at.abs().max(1.0);
    t.iter().position(|&s| s >= at - slack)
}

/// The desired end-effector path, one lap of it when it repeats (a two-lap circle is drawn
/// once, so its dashes do not interleave with themselves).
fn desired_path(record: &Record) -> Series {
    let n = one_lap(&record.x_des, &record.y_des);
    Series::xy(
        &record.x_des[..n],
        &record.y_des[..n],
        DESIRED,
        Stroke::Dashed,
    )
    .label("desired")
}

/// One figure comparing the same signal across several runs: one panel per joint, one line per
/// run, a legend with the run labels. For [`Signal::Q`] the desired angle is drawn too when all
/// runs share it. A release time is marked on every panel.
pub fn compare_runs(
    title: &str,
    signal: Signal,
    runs: &[(&str, &Record)],
    release_at: Option<f64>,
) -> Result<Figure, FigureError> {
    check_runs(runs)?;
    let joints = runs.iter().map(|(_, r)| r.joints()).max().unwrap_or(0);
    let panels = (0..joints)
        .map(|j| {
            let mut p = Panel::time(signal.axis_label(j));
            if signal == Signal::Q
                && let Some(q_des) = shared_desired(runs, j)
            {
                p.series.push(
                    Series::time(&runs[0].1.t, q_des, DESIRED, Stroke::Dashed).label("desired"),
                );
            }
            for (k, (label, r)) in runs.iter().enumerate() {
                if let Some(y) = signal.series(r).get(j) {
                    p.series
                        .push(Series::time(&r.t, y, palette::run(k), Stroke::Solid).label(*label));
                }
            }
            mark_release(&mut p, release_at);
            p
        })
        .collect();
    Ok(Figure::new(title, "", panels))
}

/// End-effector paths of several runs over the desired path (of the first run, one lap) in one
/// x–y panel with equal scales.
pub fn compare_paths(title: &str, runs: &[(&str, &Record)]) -> Result<Figure, FigureError> {
    check_runs(runs)?;
    let first = runs[0].1;
    let mut p = Panel::xy();
    p.series.push(desired_path(first));
    for (k, (label, r)) in runs.iter().enumerate() {
        p.series
            .push(Series::xy(&r.x, &r.y, palette::run(k), Stroke::Solid).label(*label));
    }
    if let (Some(&x), Some(&y)) = (first.x_des.first(), first.y_des.first()) {
        p.markers.push(start_marker((x, y)));
    }
    Ok(Figure::new(title, "", vec![p]))
}

/// A horizontal bar chart (e.g. RMS errors per case): one bar per label, the first on top,
/// value printed at the bar's end. Negative values grow to the left of zero.
pub fn bar_chart(
    title: &str,
    value_label: &str,
    bars: &[(&str, f64)],
) -> Result<Figure, FigureError> {
    if bars.is_empty() {
        return Err(FigureError::NoBars);
    }
    let bars = bars
        .iter()
        .map(|(l, v)| Bar {
            label: (*l).to_string(),
            value: *v,
        })
        .collect();
    Ok(Figure::new(title, "", vec![Panel::bars(value_label, bars)]))
}

/// One panel of [`series_chart`]: its y label and its `(label, values)` lines.
#[derive(Debug, Clone, PartialEq)]
pub struct SeriesPanel {
    /// The panel's y caption, with its unit.
    pub y_label: String,
    /// One line per entry: its legend label and its values, one per x.
    pub lines: Vec<(String, Vec<f64>)>,
}

/// Series over a common, non-decreasing x (iterations of a tuner, say): one panel per entry,
/// one line per series.
pub fn series_chart(
    title: &str,
    x_label: &str,
    x: &[f64],
    panels: &[SeriesPanel],
) -> Result<Figure, FigureError> {
    if x.is_empty() || panels.is_empty() {
        return Err(FigureError::Nothing);
    }
    let panels = panels
        .iter()
        .map(|panel| {
            let mut p = Panel::time(panel.y_label.clone());
            p.x_label = x_label.to_string();
            for (k, (label, y)) in panel.lines.iter().enumerate() {
                p.series
                    .push(Series::time(x, y, palette::run(k), Stroke::Solid).label(label.clone()));
            }
            p
        })
        .collect();
    Ok(Figure::new(title, "", panels))
}

fn check_record(r: &Record, what: &str) -> Result<(), FigureError> {
    if r.is_empty() {
        return Err(FigureError::NoSamples(what.to_string()));
    }
    if r.joints() == 0 {
        return Err(FigureError::NoJoints(what.to_string()));
    }
    Ok(())
}

fn check_runs(runs: &[(&str, &Record)]) -> Result<(), FigureError> {
    if runs.is_empty() {
        return Err(FigureError::NoRuns);
    }
    for (label, r) in runs {
        check_record(r, &format!("run \"{label}\""))?;
    }
    Ok(())
}

/// Joint `j`'s desired angle if every run has the same one (otherwise a single dashed line
/// would misrepresent some of them).
fn shared_desired<'r>(runs: &[(&str, &'r Record)], j: usize) -> Option<&'r [f64]> {
    let (_, first) = runs[0];
    let q = first.q_des.get(j)?;
    runs.iter()
        .all(|(_, r)| r.t == first.t && r.q_des.get(j) == Some(q))
        .then_some(q.as_slice())
}

#[cfg(test)]
mod tests;

//! Charts of simulation results, each written as PNG and as SVG with the same layout.
//!
//! A chart is first described as plain data (a `Figure` of `Panel`s holding lines and
//! markers in data units) and then rendered once per backend, so the PNG and the SVG cannot drift
//! apart and the record is walked only once per figure. Legends sit in a strip right of the plot
//! so that they never hide data; x–y panels get equal scales on both axes.

use std::path::Path;

use anyhow::{Context, Result, anyhow, bail};
use plotters::coord::Shift;
use plotters::coord::ranged1d::Ranged;
use plotters::coord::types::RangedCoordf64;
use plotters::element::DashedPathElement;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};
use spacearm_sim::Record;

use crate::plot::{FONT, ensure_font};

/// What one chart set is about: shown in titles.
pub struct CaseInfo<'a> {
    /// Short machine name of the case (e.g. `fig12-fuzzy-ground`), shown beside the title.
    pub name: &'a str,
    /// Human title (e.g. "Fuzzy PID, fixed base, g = 9.8 m/s²").
    pub title: &'a str,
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
    /// The signal's per-joint series; empty when the run's controller does not publish it
    /// (a controller without gains).
    fn series(self, r: &Record) -> &[Vec<f64>] {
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
    fn axis_label(self, j: usize) -> String {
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

// ---------------------------------------------------------------------------------------------
// Public entry points
// ---------------------------------------------------------------------------------------------

/// Writes, into `dir` (which exists), for one run: `joints`, `errors`, `torques`, `gains`,
/// `path`, on a free base `base`, and for an adaptive controller `gravity-estimate`, each as
/// `.png` and `.svg`. Returns the file names written
/// (relative to `dir`).
pub fn case_charts(dir: &Path, info: &CaseInfo, record: &Record) -> Result<Vec<String>> {
    check_record(record, info.name)?;
    let title = |what: &str| {
        if info.title.is_empty() {
            what.to_string()
        } else {
            format!("{}: {what}", info.title)
        }
    };
    let joints = record.joints();
    let t = &record.t;

    let mut figures = Vec::with_capacity(6);

    let panels = (0..joints)
        .map(|j| {
            let mut p = Panel::time(format!("joint {} angle (rad)", j + 1));
            if let Some(q_des) = record.q_des.get(j) {
                p.lines
                    .push(Line::time(t, q_des, DESIRED, Stroke::Dashed).label("desired"));
            }
            p.lines
                .push(Line::time(t, &record.q[j], joint_colour(j), Stroke::Solid).label("actual"));
            p
        })
        .collect();
    figures.push((
        "joints",
        Figure::new(title("joint tracking"), info.name, panels),
    ));

    let mut errors = Panel::time("joint error e = q_d − q (rad)".to_string());
    for (j, e) in record.e.iter().enumerate() {
        errors.lines.push(
            Line::time(t, e, joint_colour(j), Stroke::Solid).label(format!("joint {}", j + 1)),
        );
    }
    figures.push((
        "errors",
        Figure::new(title("joint errors"), info.name, vec![errors]),
    ));

    // One panel per joint: the shoulder torque is often several times the elbow's.
    let panels = record
        .tau
        .iter()
        .enumerate()
        .map(|(j, tau)| {
            let mut p = Panel::time(Signal::Tau.axis_label(j));
            p.lines.push(
                Line::time(t, tau, joint_colour(j), Stroke::Solid)
                    .label(format!("joint {}", j + 1)),
            );
            p
        })
        .collect();
    figures.push((
        "torques",
        Figure::new(title("joint torques"), info.name, panels),
    ));

    // The paper's Fig. 11: one panel per gain, one line per joint.
    let panels = [
        (Signal::Kp, "kp (N·m/rad)"),
        (Signal::Ki, "ki (N·m/(rad·s))"),
        (Signal::Kd, "kd (N·m·s/rad)"),
    ]
    .into_iter()
    .map(|(signal, label)| {
        let mut p = Panel::time(label.to_string());
        for (j, g) in signal.series(record).iter().enumerate() {
            p.lines.push(
                Line::time(t, g, joint_colour(j), Stroke::Solid).label(format!("joint {}", j + 1)),
            );
        }
        p
    })
    .collect();
    figures.push((
        "gains",
        Figure::new(title("controller gains"), info.name, panels),
    ));

    let mut path = Panel::xy();
    path.lines
        .push(Line::xy(&record.x_des, &record.y_des, DESIRED, Stroke::Dashed).label("desired"));
    path.lines
        .push(Line::xy(&record.x, &record.y, joint_colour(0), Stroke::Solid).label("actual"));
    if let (Some(&x), Some(&y)) = (record.x.first(), record.y.first()) {
        path.markers.push(Marker {
            at: (x, y),
            colour: START,
            label: Some("start".into()),
        });
    }
    figures.push((
        "path",
        Figure::new(title("end-effector path"), info.name, vec![path]),
    ));

    if record.free_base() {
        let mut pos = Panel::time("base position (m)".to_string());
        pos.lines
            .push(Line::time(t, &record.base_x, RUNS[0], Stroke::Solid).label("base x"));
        pos.lines
            .push(Line::time(t, &record.base_y, RUNS[1], Stroke::Solid).label("base y"));
        let mut att = Panel::time("base attitude θ0 (rad)".to_string());
        att.lines
            .push(Line::time(t, &record.base_angle, RUNS[2], Stroke::Solid).label("base θ0"));
        figures.push((
            "base",
            Figure::new(title("base drift"), info.name, vec![pos, att]),
        ));
    }

    if let Some(g_hat) = record.signal("g_hat") {
        let mut g = Panel::time("gravity estimate ĝ (m/s²)".to_string());
        g.lines
            .push(Line::time(t, g_hat, RUNS[0], Stroke::Solid).label("ĝ"));
        figures.push((
            "gravity-estimate",
            Figure::new(title("gravity estimate"), info.name, vec![g]),
        ));
    }

    let mut written = Vec::with_capacity(2 * figures.len());
    for (stem, fig) in &figures {
        written.extend(write_figure(dir, stem, fig)?);
    }
    Ok(written)
}

/// One figure comparing the same signal across several runs: one panel per joint, one line per
/// run, a legend with the run labels. For [`Signal::Q`] the desired angle is drawn too when all
/// runs share it.
pub fn compare_runs(
    dir: &Path,
    file_stem: &str,
    title: &str,
    signal: Signal,
    runs: &[(&str, &Record)],
) -> Result<Vec<String>> {
    check_runs(runs)?;
    let joints = runs.iter().map(|(_, r)| r.joints()).max().unwrap_or(0);
    let panels = (0..joints)
        .map(|j| {
            let mut p = Panel::time(signal.axis_label(j));
            if signal == Signal::Q
                && let Some(q_des) = shared_desired(runs, j)
            {
                p.lines.push(
                    Line::time(&runs[0].1.t, q_des, DESIRED, Stroke::Dashed).label("desired"),
                );
            }
            for (k, (label, r)) in runs.iter().enumerate() {
                if let Some(y) = signal.series(r).get(j) {
                    p.lines
                        .push(Line::time(&r.t, y, run_colour(k), Stroke::Solid).label(*label));
                }
            }
            p
        })
        .collect();
    write_figure(dir, file_stem, &Figure::new(title.to_string(), "", panels))
}

/// End-effector paths of several runs over the desired path (of the first run) in one x–y panel
/// with equal scales.
pub fn compare_paths(
    dir: &Path,
    file_stem: &str,
    title: &str,
    runs: &[(&str, &Record)],
) -> Result<Vec<String>> {
    check_runs(runs)?;
    let first = runs[0].1;
    let mut p = Panel::xy();
    p.lines
        .push(Line::xy(&first.x_des, &first.y_des, DESIRED, Stroke::Dashed).label("desired"));
    for (k, (label, r)) in runs.iter().enumerate() {
        p.lines
            .push(Line::xy(&r.x, &r.y, run_colour(k), Stroke::Solid).label(*label));
    }
    if let (Some(&x), Some(&y)) = (first.x_des.first(), first.y_des.first()) {
        p.markers.push(Marker {
            at: (x, y),
            colour: START,
            label: Some("start".into()),
        });
    }
    write_figure(dir, file_stem, &Figure::new(title.to_string(), "", vec![p]))
}

/// A horizontal bar chart (e.g. RMS errors per case for the report): one bar per label, value
/// printed at the bar's end. Negative values grow to the left of zero.
pub fn bar_chart(
    dir: &Path,
    file_stem: &str,
    title: &str,
    value_label: &str,
    bars: &[(&str, f64)],
) -> Result<Vec<String>> {
    if bars.is_empty() {
        bail!("bar chart {file_stem}: no bars to draw");
    }
    let p = Panel {
        kind: PanelKind::Bars {
            bars: bars.iter().map(|(l, v)| ((*l).to_string(), *v)).collect(),
        },
        x_label: value_label.to_string(),
        y_label: String::new(),
        lines: Vec::new(),
        markers: Vec::new(),
    };
    write_figure(dir, file_stem, &Figure::new(title.to_string(), "", vec![p]))
}

/// One panel of [`series_chart`]: its y label and its `(label, values)` lines.
pub struct SeriesPanel {
    pub y_label: String,
    pub lines: Vec<(String, Vec<f64>)>,
}

/// Series over a common, non-decreasing x (iterations of a tuner, say): one panel per entry,
/// one line per series.
pub fn series_chart(
    dir: &Path,
    file_stem: &str,
    title: &str,
    x_label: &str,
    x: &[f64],
    panels: &[SeriesPanel],
) -> Result<Vec<String>> {
    if x.is_empty() || panels.is_empty() {
        bail!("chart {file_stem}: nothing to draw");
    }
    let panels = panels
        .iter()
        .map(|panel| {
            let mut p = Panel::time(panel.y_label.clone());
            p.x_label = x_label.to_string();
            for (k, (label, y)) in panel.lines.iter().enumerate() {
                p.lines
                    .push(Line::time(x, y, run_colour(k), Stroke::Solid).label(label.clone()));
            }
            p
        })
        .collect();
    write_figure(dir, file_stem, &Figure::new(title.to_string(), "", panels))
}

fn check_record(r: &Record, what: &str) -> Result<()> {
    if r.is_empty() {
        bail!("cannot chart {what}: the record has no samples");
    }
    if r.joints() == 0 {
        bail!("cannot chart {what}: the record has no joints");
    }
    Ok(())
}

fn check_runs(runs: &[(&str, &Record)]) -> Result<()> {
    if runs.is_empty() {
        bail!("nothing to compare: no runs given");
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

// ---------------------------------------------------------------------------------------------
// Figure description
// ---------------------------------------------------------------------------------------------

const DESIRED: RGBColor = BLACK;
/// Start markers: white with a black rim, a colour no data line uses.
const START: RGBColor = WHITE;
/// Joint colours: joint 1 blue, joint 2 red, then green and purple.
const JOINTS: [RGBColor; 4] = [
    RGBColor(31, 119, 180),
    RGBColor(214, 39, 40),
    RGBColor(44, 160, 44),
    RGBColor(148, 103, 189),
];
/// Run colours, the familiar "tab10" order so runs keep their colour across figures.
const RUNS: [RGBColor; 10] = [
    RGBColor(31, 119, 180),
    RGBColor(255, 127, 14),
    RGBColor(44, 160, 44),
    RGBColor(214, 39, 40),
    RGBColor(148, 103, 189),
    RGBColor(140, 86, 75),
    RGBColor(227, 119, 194),
    RGBColor(127, 127, 127),
    RGBColor(188, 189, 34),
    RGBColor(23, 190, 207),
];

fn joint_colour(j: usize) -> RGBColor {
    JOINTS[j % JOINTS.len()]
}

fn run_colour(k: usize) -> RGBColor {
    RUNS[k % RUNS.len()]
}

#[derive(Clone, Copy, PartialEq, Eq)]
enum Stroke {
    Solid,
    Dashed,
}

struct Line {
    points: Vec<(f64, f64)>,
    colour: RGBColor,
    stroke: Stroke,
    label: Option<String>,
    /// x never decreases (a time series): the renderer may thin it per pixel column.
    time_series: bool,
}

impl Line {
    fn time(t: &[f64], y: &[f64], colour: RGBColor, stroke: Stroke) -> Self {
        Line {
            points: t.iter().copied().zip(y.iter().copied()).collect(),
            colour,
            stroke,
            label: None,
            time_series: true,
        }
    }

    fn xy(x: &[f64], y: &[f64], colour: RGBColor, stroke: Stroke) -> Self {
        Line {
            time_series: false,
            ..Line::time(x, y, colour, stroke)
        }
    }

    fn label(mut self, label: impl Into<String>) -> Self {
        self.label = Some(label.into());
        self
    }
}

struct Marker {
    at: (f64, f64),
    colour: RGBColor,
    label: Option<String>,
}

enum PanelKind {
    /// x is time: the x range is exactly the sampled interval.
    Time,
    /// x–y plane: equal scales, both ranges padded.
    Plane,
    /// Horizontal bars, one per label.
    Bars { bars: Vec<(String, f64)> },
}

struct Panel {
    kind: PanelKind,
    x_label: String,
    y_label: String,
    lines: Vec<Line>,
    markers: Vec<Marker>,
}

impl Panel {
    fn time(y_label: String) -> Self {
        Panel {
            kind: PanelKind::Time,
            x_label: "t (s)".into(),
            y_label,
            lines: Vec::new(),
            markers: Vec::new(),
        }
    }

    fn xy() -> Self {
        Panel {
            kind: PanelKind::Plane,
            x_label: "x (m)".into(),
            y_label: "y (m)".into(),
            lines: Vec::new(),
            markers: Vec::new(),
        }
    }

    fn legend(&self) -> impl Iterator<Item = LegendEntry<'_>> {
        let lines = self.lines.iter().filter_map(|l| {
            l.label.as_deref().map(|label| LegendEntry {
                label,
                colour: l.colour,
                glyph: Glyph::Line(l.stroke),
            })
        });
        let markers = self.markers.iter().filter_map(|m| {
            m.label.as_deref().map(|label| LegendEntry {
                label,
                colour: m.colour,
                glyph: Glyph::Dot,
            })
        });
        lines.chain(markers)
    }
}

struct LegendEntry<'a> {
    label: &'a str,
    colour: RGBColor,
    glyph: Glyph,
}

enum Glyph {
    Line(Stroke),
    Dot,
}

struct Figure {
    title: String,
    name: String,
    panels: Vec<Panel>,
    width: u32,
    height: u32,
}

// Layout, px. One panel fills the classic 1000×650; stacked panels get a fixed height each so
// that their plots stay readable.
const WIDTH: u32 = 1000;
const SINGLE_HEIGHT: u32 = 650;
const TITLE_HEIGHT: u32 = 44;
const STACKED_PANEL_HEIGHT: u32 = 290;
const Y_LABEL_AREA: u32 = 78;
const X_LABEL_AREA_BOTTOM: u32 = 48;
const X_LABEL_AREA_INNER: u32 = 26;
const BAR_LABEL_AREA_MAX: u32 = 320;
const TITLE_SIZE: f64 = 20.0;
const DESC_SIZE: f64 = 15.0;
const TICK_SIZE: f64 = 13.0;
const LEGEND_SIZE: f64 = 14.0;
const LINE_WIDTH: u32 = 2;
const DASH: u32 = 9;
const GAP: u32 = 6;
const MARKER_RADIUS: f64 = 5.5;
const X_TICKS: usize = 11;
const Y_TICKS: usize = 7;

impl Figure {
    fn new(title: String, name: &str, panels: Vec<Panel>) -> Self {
        let n = panels.len().max(1) as u32;
        let height = if n == 1 {
            SINGLE_HEIGHT
        } else {
            TITLE_HEIGHT + n * STACKED_PANEL_HEIGHT
        };
        Figure {
            title,
            name: name.to_string(),
            panels,
            width: WIDTH,
            height,
        }
    }

    /// Width of the legend strip right of the plots: the widest label plus its glyph, the same
    /// for every panel so that the plots line up.
    fn legend_width(&self) -> u32 {
        let font = (FONT, LEGEND_SIZE).into_font();
        let widest = self
            .panels
            .iter()
            .flat_map(Panel::legend)
            .map(|e| font.box_size(e.label).map(|(w, _)| w).unwrap_or(100))
            .max();
        match widest {
            Some(w) => (w + 56).clamp(110, 360),
            None => 16,
        }
    }
}

// ---------------------------------------------------------------------------------------------
// Rendering
// ---------------------------------------------------------------------------------------------

fn write_figure(dir: &Path, stem: &str, fig: &Figure) -> Result<Vec<String>> {
    ensure_font();
    let png_name = format!("{stem}.png");
    let png = dir.join(&png_name);
    {
        let root = BitMapBackend::new(&png, (fig.width, fig.height)).into_drawing_area();
        render(fig, &root, true).with_context(|| format!("drawing {}", png.display()))?;
        root.present()
            .map_err(|e| anyhow!("{e}"))
            .with_context(|| format!("writing {}", png.display()))?;
    }

    // Render the SVG into memory and write it in one go: no half-written file on a drawing error.
    let svg_name = format!("{stem}.svg");
    let svg = dir.join(&svg_name);
    let mut text = String::with_capacity(256 * 1024);
    {
        let root = SVGBackend::with_string(&mut text, (fig.width, fig.height)).into_drawing_area();
        render(fig, &root, false).with_context(|| format!("drawing {}", svg.display()))?;
        root.present()
            .map_err(|e| anyhow!("{e}"))
            .with_context(|| format!("drawing {}", svg.display()))?;
    }
    std::fs::write(&svg, text).with_context(|| format!("writing {}", svg.display()))?;
    Ok(vec![png_name, svg_name])
}

/// Plotters' errors carry the backend's error; keep its text.
fn de<E: std::fmt::Display>(e: E) -> anyhow::Error {
    anyhow!("{e}")
}

/// `raster`: the target is a bitmap, so draw data lines with our own anti-aliasing.
fn render<DB: DrawingBackend>(
    fig: &Figure,
    root: &DrawingArea<DB, Shift>,
    raster: bool,
) -> Result<()> {
    root.fill(&WHITE).map_err(de)?;
    let (title_area, body) = root.split_vertically(TITLE_HEIGHT);
    let (w, _) = title_area.dim_in_pixel();
    title_area
        .draw(&Text::new(
            fig.title.clone(),
            (w as i32 / 2, TITLE_HEIGHT as i32 / 2),
            (FONT, TITLE_SIZE)
                .into_font()
                .color(&BLACK)
                .pos(Pos::new(HPos::Center, VPos::Center)),
        ))
        .map_err(de)?;
    if !fig.name.is_empty() && fig.name != fig.title {
        title_area
            .draw(&Text::new(
                fig.name.clone(),
                (w as i32 - 12, TITLE_HEIGHT as i32 / 2),
                (FONT, TICK_SIZE)
                    .into_font()
                    .color(&RGBColor(110, 110, 110))
                    .pos(Pos::new(HPos::Right, VPos::Center)),
            ))
            .map_err(de)?;
    }

    let legend_width = fig.legend_width();
    let areas = body.split_evenly((fig.panels.len().max(1), 1));
    let last = fig.panels.len().saturating_sub(1);
    for (i, (panel, area)) in fig.panels.iter().zip(&areas).enumerate() {
        let (aw, _) = area.dim_in_pixel();
        let (plot_area, legend_area) = area.split_horizontally(aw.saturating_sub(legend_width));
        let x_label_area = if i == last {
            X_LABEL_AREA_BOTTOM
        } else {
            X_LABEL_AREA_INNER
        };
        match &panel.kind {
            PanelKind::Bars { bars } => draw_bars(&plot_area, panel, bars)?,
            _ => draw_panel(&plot_area, panel, i == last, x_label_area, raster)?,
        }
        draw_legend(&legend_area, panel)?;
    }
    Ok(())
}

fn chart_builder<'a, 'b, DB: DrawingBackend>(
    area: &'a DrawingArea<DB, Shift>,
    x_label_area: u32,
    y_label_area: u32,
) -> ChartBuilder<'a, 'b, DB> {
    let mut b = ChartBuilder::on(area);
    b.margin_top(10)
        .margin_left(8)
        .margin_right(14)
        .margin_bottom(4)
        .x_label_area_size(x_label_area)
        .y_label_area_size(y_label_area);
    b
}

fn draw_panel<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    panel: &Panel,
    bottom: bool,
    x_label_area: u32,
    raster: bool,
) -> Result<()> {
    let mut xb = Bounds::default();
    let mut yb = Bounds::default();
    for l in &panel.lines {
        for &(x, y) in &l.points {
            // A point counts only if both coordinates are usable: a NaN y at a finite t must not
            // stretch the time axis, nor an infinite x the y axis.
            if x.is_finite() && y.is_finite() {
                xb.add(x);
                yb.add(y);
            }
        }
    }
    for m in &panel.markers {
        if m.at.0.is_finite() && m.at.1.is_finite() {
            xb.add(m.at.0);
            yb.add(m.at.1);
        }
    }

    let (xr, yr) = match panel.kind {
        PanelKind::Plane => {
            let (xr, yr) = (xb.padded(0.06), yb.padded(0.06));
            // The plot's pixel size does not depend on the ranges: measure it with a throwaway
            // coordinate system, then widen one range so that a metre is as long on both axes.
            let probe = chart_builder(area, x_label_area, Y_LABEL_AREA)
                .build_cartesian_2d(0.0..1.0, 0.0..1.0)
                .map_err(de)?;
            let (pw, ph) = probe.plotting_area().dim_in_pixel();
            equal_aspect(xr, yr, pw.max(1), ph.max(1))
        }
        _ => (xb.padded(0.0), yb.padded(0.05)),
    };

    let mut chart = chart_builder(area, x_label_area, Y_LABEL_AREA)
        .build_cartesian_2d(xr.0..xr.1, yr.0..yr.1)
        .map_err(de)?;
    let (plot_w, _) = chart.plotting_area().dim_in_pixel();

    let x_fmt = TickFormat::new(xr, X_TICKS);
    let y_fmt = TickFormat::new(yr, Y_TICKS);
    let x_fmt_fn = |v: &f64| x_fmt.format(*v);
    let y_fmt_fn = |v: &f64| y_fmt.format(*v);
    let mut mesh = chart.configure_mesh();
    mesh.x_labels(X_TICKS)
        .y_labels(Y_TICKS)
        .x_label_formatter(&x_fmt_fn)
        .y_label_formatter(&y_fmt_fn)
        .label_style((FONT, TICK_SIZE))
        .axis_desc_style((FONT, DESC_SIZE))
        .y_desc(panel.y_label.as_str())
        .bold_line_style(BLACK.mix(0.12))
        // Sub-grid lines add little but cost an element each in the SVG.
        .max_light_lines(0)
        .axis_style(BLACK.mix(0.8));
    if bottom || matches!(panel.kind, PanelKind::Plane) {
        mesh.x_desc(panel.x_label.as_str());
    }
    mesh.draw().map_err(de)?;

    // Desired (dashed) lines go on top: where tracking is good the dashes still show.
    let order = panel
        .lines
        .iter()
        .filter(|l| l.stroke == Stroke::Solid)
        .chain(panel.lines.iter().filter(|l| l.stroke == Stroke::Dashed));
    let mut raster = raster.then(|| Raster::new(&chart, xr, yr));
    for line in order {
        for run in finite_runs(&line.points) {
            let thinned;
            let pts = if line.time_series {
                thinned = thin_per_column(run, xr, plot_w as usize);
                thinned.as_deref().unwrap_or(run)
            } else {
                run
            };
            if let Some(r) = raster.as_mut() {
                r.polyline(pts, line.stroke);
                continue;
            }
            // The ranges hold every finite point except beyond ±1e300 (see `Bounds::padded`);
            // clamping keeps plotters' pixel arithmetic from overflowing there.
            let pts = pts
                .iter()
                .map(|&(x, y)| (x.clamp(xr.0, xr.1), y.clamp(yr.0, yr.1)));
            let style = ShapeStyle {
                color: line.colour.to_rgba(),
                filled: false,
                stroke_width: LINE_WIDTH,
            };
            match line.stroke {
                Stroke::Solid => chart.draw_series(LineSeries::new(pts, style)),
                Stroke::Dashed => chart.draw_series(DashedLineSeries::new(pts, DASH, GAP, style)),
            }
            .map_err(de)?;
        }
        if let Some(r) = raster.as_mut() {
            r.blend(area, line.colour)?;
        }
    }
    for m in &panel.markers {
        if !(m.at.0.is_finite() && m.at.1.is_finite()) {
            continue;
        }
        let at = (m.at.0.clamp(xr.0, xr.1), m.at.1.clamp(yr.0, yr.1));
        if let Some(r) = raster.as_mut() {
            // A black rim, then the fill.
            r.disk(at, MARKER_RADIUS + 1.0);
            r.blend(area, BLACK)?;
            r.disk(at, MARKER_RADIUS);
            r.blend(area, m.colour)?;
        } else {
            let radius = MARKER_RADIUS as i32;
            chart
                .draw_series([
                    Circle::new(at, radius, m.colour.filled()),
                    Circle::new(at, radius, BLACK.stroke_width(1)),
                ])
                .map_err(de)?;
        }
    }
    Ok(())
}

/// Anti-aliased strokes for the bitmap. Plotters hands backends whole-pixel coordinates, so a
/// dense polyline becomes a staircase, and it fills lines wider than 1 px as polygons without
/// anti-aliasing. Here coverage comes from the exact sub-pixel positions: each pixel takes the
/// highest coverage of any segment of the line (so joints do not darken), and the line is then
/// blended once.
struct Raster {
    /// Data → backend pixel: origin and scale per axis (pixel centres at +0.5).
    map: [(f64, f64, f64); 2],
    clip: (i32, i32, i32, i32),
    width: usize,
    coverage: Vec<f32>,
    touched: Vec<u32>,
}

impl Raster {
    fn new<DB: DrawingBackend>(
        chart: &ChartContext<DB, Cartesian2d<RangedCoordf64, RangedCoordf64>>,
        xr: (f64, f64),
        yr: (f64, f64),
    ) -> Self {
        // Plotters maps the range ends exactly onto these pixels; interpolate linearly between.
        let lo = chart.backend_coord(&(xr.0, yr.0));
        let hi = chart.backend_coord(&(xr.1, yr.1));
        let axis = |p0: i32, p1: i32, (v0, v1): (f64, f64)| {
            (v0, p0 as f64 + 0.5, (p1 - p0) as f64 / (v1 - v0))
        };
        let (xs, ys) = chart.plotting_area().get_pixel_range();
        let width = (xs.end - xs.start).max(1) as usize;
        let height = (ys.end - ys.start).max(1) as usize;
        Raster {
            map: [axis(lo.0, hi.0, xr), axis(lo.1, hi.1, yr)],
            clip: (xs.start, ys.start, xs.end, ys.end),
            width,
            coverage: vec![0.0; width * height],
            touched: Vec::new(),
        }
    }

    fn to_px(&self, (x, y): (f64, f64)) -> (f64, f64) {
        let [(x0, px, sx), (y0, py, sy)] = self.map;
        (px + (x - x0) * sx, py + (y - y0) * sy)
    }

    fn polyline(&mut self, pts: &[(f64, f64)], stroke: Stroke) {
        let hw = LINE_WIDTH as f64 / 2.0;
        let mut prev = match pts.first() {
            Some(&p) => self.to_px(p),
            None => return,
        };
        if pts.len() == 1 {
            self.capsule(prev, prev, hw);
        }
        // Dash state carries over from segment to segment, as the pattern runs along the path.
        let (mut on, mut left) = (true, DASH as f64);
        for &p in &pts[1..] {
            let next = self.to_px(p);
            match stroke {
                Stroke::Solid => self.segment(prev, next, hw),
                Stroke::Dashed => {
                    let len = (next.0 - prev.0).hypot(next.1 - prev.1);
                    let mut at = 0.0;
                    while at < len {
                        let step = left.min(len - at);
                        if on {
                            let a = lerp(prev, next, at / len);
                            let b = lerp(prev, next, (at + step) / len);
                            self.segment(a, b, hw);
                        }
                        at += step;
                        left -= step;
                        if left <= 0.0 {
                            on = !on;
                            left = if on { DASH } else { GAP } as f64;
                        }
                    }
                }
            }
            prev = next;
        }
    }

    fn disk(&mut self, centre: (f64, f64), radius: f64) {
        let c = self.to_px(centre);
        self.capsule(c, c, radius);
    }

    /// Long segments are cut so that each scanned box stays close around the line.
    fn segment(&mut self, a: (f64, f64), b: (f64, f64), hw: f64) {
        let len = (b.0 - a.0).hypot(b.1 - a.1);
        let pieces = (len / 12.0).ceil().max(1.0);
        if !pieces.is_finite() || pieces > 1e5 {
            return;
        }
        let n = pieces as usize;
        for i in 0..n {
            let (t0, t1) = (i as f64 / pieces, (i + 1) as f64 / pieces);
            self.capsule(lerp(a, b, t0), lerp(a, b, t1), hw);
        }
    }

    /// Coverage of the set of points within `hw` of segment a–b, box-filtered over a pixel.
    fn capsule(&mut self, a: (f64, f64), b: (f64, f64), hw: f64) {
        let r = hw + 0.5;
        let (cx0, cy0, cx1, cy1) = self.clip;
        let span = |u: f64, v: f64, lo: i32, hi: i32| {
            let from = ((u.min(v) - r).floor() as i32).clamp(lo, hi);
            let to = ((u.max(v) + r).ceil() as i32).clamp(lo, hi);
            from..to
        };
        let (xs, ys) = (span(a.0, b.0, cx0, cx1), span(a.1, b.1, cy0, cy1));
        let (dx, dy) = (b.0 - a.0, b.1 - a.1);
        let l2 = dx * dx + dy * dy;
        let inv_l2 = if l2 > 0.0 { 1.0 / l2 } else { 0.0 };
        // Squared-distance bounds: outside r nothing, inside r − 1 full cover, no sqrt for either.
        let (outer, inner) = (r * r, (r - 1.0).max(0.0).powi(2));
        for py in ys {
            let cy = py as f64 + 0.5 - a.1;
            let row = (py - cy0) as usize * self.width;
            for px in xs.clone() {
                let cx = px as f64 + 0.5 - a.0;
                let t = ((cx * dx + cy * dy) * inv_l2).clamp(0.0, 1.0);
                let (ex, ey) = (cx - t * dx, cy - t * dy);
                let d2 = ex * ex + ey * ey;
                if d2 >= outer {
                    continue;
                }
                let c = if d2 <= inner {
                    1.0
                } else {
                    (r - d2.sqrt()).min(1.0) as f32
                };
                let i = row + (px - cx0) as usize;
                let old = self.coverage[i];
                if old == 0.0 {
                    self.touched.push(i as u32);
                }
                if c > old {
                    self.coverage[i] = c;
                }
            }
        }
    }

    /// Blends the pixels stroked since the last call in `colour` onto `area` (whose origin is
    /// subtracted from the backend coordinates) and clears the coverage.
    fn blend<DB: DrawingBackend>(
        &mut self,
        area: &DrawingArea<DB, Shift>,
        colour: RGBColor,
    ) -> Result<()> {
        let (x0, y0, ..) = self.clip;
        let (bx, by) = area.get_base_pixel();
        for i in self.touched.drain(..) {
            let i = i as usize;
            let c = std::mem::take(&mut self.coverage[i]);
            let (x, y) = (x0 + (i % self.width) as i32, y0 + (i / self.width) as i32);
            area.draw_pixel((x - bx, y - by), &colour.mix(f64::from(c)))
                .map_err(de)?;
        }
        Ok(())
    }
}

fn lerp(a: (f64, f64), b: (f64, f64), t: f64) -> (f64, f64) {
    (a.0 + (b.0 - a.0) * t, a.1 + (b.1 - a.1) * t)
}

fn draw_bars<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    panel: &Panel,
    bars: &[(String, f64)],
) -> Result<()> {
    let font = (FONT, TICK_SIZE).into_font();
    let label_area = bars
        .iter()
        .map(|(l, _)| font.box_size(l).map(|(w, _)| w).unwrap_or(100))
        .max()
        .unwrap_or(0)
        .saturating_add(20)
        .clamp(Y_LABEL_AREA, BAR_LABEL_AREA_MAX);
    let mut b = Bounds::default();
    b.add(0.0);
    for (_, v) in bars {
        if v.is_finite() {
            b.add(*v);
        }
    }
    // Room at the bar ends for the printed values; bars all of one sign start at the axis.
    let mut xr = b.padded(0.12);
    if b.lo >= 0.0 {
        xr.0 = 0.0;
    }
    if b.hi <= 0.0 {
        xr.1 = 0.0;
    }
    if xr.0 >= xr.1 {
        xr = (0.0, 1.0);
    }
    let n = bars.len();
    // Bar k sits at y = n − 1 − k (the first bar on top, as a table reads); the y range puts
    // plotters' unit ticks, and so the labels, at the bar centres.
    let yr = (-0.5, n as f64 - 0.5);
    let mut chart = chart_builder(area, X_LABEL_AREA_BOTTOM, label_area)
        .build_cartesian_2d(xr.0..xr.1, yr.0..yr.1)
        .map_err(de)?;
    let x_fmt = TickFormat::new(xr, X_TICKS);
    let x_fmt_fn = |v: &f64| x_fmt.format(*v);
    let y_fmt_fn = |v: &f64| {
        let row = v.round();
        if (v - row).abs() > 1e-6 || row < 0.0 || row >= n as f64 {
            return String::new();
        }
        bars[n - 1 - row as usize].0.clone()
    };
    chart
        .configure_mesh()
        .x_labels(X_TICKS)
        .y_labels(n)
        .x_label_formatter(&x_fmt_fn)
        .y_label_formatter(&y_fmt_fn)
        .label_style((FONT, TICK_SIZE))
        .axis_desc_style((FONT, DESC_SIZE))
        .x_desc(panel.x_label.as_str())
        .bold_line_style(BLACK.mix(0.12))
        .max_light_lines(0)
        .disable_y_mesh()
        .axis_style(BLACK.mix(0.8))
        .draw()
        .map_err(de)?;
    let colour = RUNS[0];
    for (k, &(_, v)) in bars.iter().enumerate() {
        let y = (n - 1 - k) as f64;
        let w = if v.is_finite() { v } else { 0.0 };
        chart
            .draw_series(std::iter::once(Rectangle::new(
                [(0.0, y - 0.32), (w, y + 0.32)],
                colour.mix(0.85).filled(),
            )))
            .map_err(de)?;
        let (pos, shift) = if w < 0.0 {
            (HPos::Right, -5)
        } else {
            (HPos::Left, 5)
        };
        chart
            .draw_series(std::iter::once(
                EmptyElement::at((w, y))
                    + Text::new(
                        significant(v, 3),
                        (shift, 0),
                        (FONT, TICK_SIZE)
                            .into_font()
                            .color(&BLACK)
                            .pos(Pos::new(pos, VPos::Center)),
                    ),
            ))
            .map_err(de)?;
    }
    Ok(())
}

/// `v` with `digits` significant digits, scientific outside [1e-3, 1e6).
fn significant(v: f64, digits: i32) -> String {
    if !v.is_finite() || v == 0.0 {
        return format!("{v}");
    }
    let exp = v.abs().log10().floor() as i32;
    if !(-3..6).contains(&exp) {
        return format!("{:.*e}", (digits - 1).max(0) as usize, v);
    }
    format!("{:.*}", (digits - 1 - exp).max(0) as usize, v)
}

fn draw_legend<DB: DrawingBackend>(area: &DrawingArea<DB, Shift>, panel: &Panel) -> Result<()> {
    const ROW: i32 = 22;
    const GLYPH: i32 = 30;
    let style = (FONT, LEGEND_SIZE)
        .into_font()
        .color(&BLACK)
        .pos(Pos::new(HPos::Left, VPos::Center));
    // Align the first entry with the top of the plot.
    let mut y = 10 + ROW / 2 + 4;
    for entry in panel.legend() {
        let x0 = 4;
        let stroke = ShapeStyle {
            color: entry.colour.to_rgba(),
            filled: false,
            stroke_width: LINE_WIDTH,
        };
        match entry.glyph {
            Glyph::Line(Stroke::Solid) => area
                .draw(&PathElement::new(vec![(x0, y), (x0 + GLYPH, y)], stroke))
                .map_err(de)?,
            Glyph::Line(Stroke::Dashed) => area
                .draw(&DashedPathElement::new(
                    [(x0, y), (x0 + GLYPH, y)],
                    DASH,
                    GAP,
                    stroke,
                ))
                .map_err(de)?,
            Glyph::Dot => {
                let c = (x0 + GLYPH / 2, y);
                area.draw(&Circle::new(c, 6, entry.colour.filled()))
                    .map_err(de)?;
                area.draw(&Circle::new(c, 6, BLACK.stroke_width(1)))
                    .map_err(de)?;
            }
        }
        area.draw(&Text::new(
            entry.label.to_string(),
            (x0 + GLYPH + 8, y),
            style.clone(),
        ))
        .map_err(de)?;
        y += ROW;
    }
    Ok(())
}

// ---------------------------------------------------------------------------------------------
// Ranges, ticks, thinning
// ---------------------------------------------------------------------------------------------

/// Running min/max of the finite values seen.
#[derive(Clone, Copy)]
struct Bounds {
    lo: f64,
    hi: f64,
}

impl Default for Bounds {
    fn default() -> Self {
        Bounds {
            lo: f64::INFINITY,
            hi: f64::NEG_INFINITY,
        }
    }
}

impl Bounds {
    fn add(&mut self, v: f64) {
        self.lo = self.lo.min(v);
        self.hi = self.hi.max(v);
    }

    /// A usable axis range: `frac` of the span added on each side; a constant signal gets a band
    /// around its value, and no data at all gets [-1, 1].
    fn padded(self, frac: f64) -> (f64, f64) {
        if self.lo > self.hi {
            return (-1.0, 1.0);
        }
        // Keep hi − lo finite however wild the data.
        let (lo, hi) = (self.lo.max(-1e300), self.hi.min(1e300));
        let mag = lo.abs().max(hi.abs());
        let span = hi - lo;
        if span <= 1e-9 * mag || span == 0.0 {
            let pad = if mag > 0.0 { 0.05 * mag } else { 1.0 };
            return (lo - pad, hi + pad);
        }
        (lo - frac * span, hi + frac * span)
    }
}

/// Widen one of the ranges so that a data unit has the same length in pixels on both axes of a
/// `pw`×`ph` plot.
fn equal_aspect(xr: (f64, f64), yr: (f64, f64), pw: u32, ph: u32) -> ((f64, f64), (f64, f64)) {
    let (dx, dy) = (xr.1 - xr.0, yr.1 - yr.0);
    let per_px = (dx / pw as f64).max(dy / ph as f64);
    let (cx, cy) = ((xr.0 + xr.1) / 2.0, (yr.0 + yr.1) / 2.0);
    let (hx, hy) = (per_px * pw as f64 / 2.0, per_px * ph as f64 / 2.0);
    ((cx - hx, cx + hx), (cy - hy, cy + hy))
}

/// Tick labels with as many decimals as the tick step needs (plotters' own labels print
/// floating-point noise such as 0.30000000000000004), scientific notation for tiny or huge
/// magnitudes.
struct TickFormat {
    decimals: usize,
    scientific: bool,
    /// Distance between ticks; values much closer to zero than this are zero.
    step: f64,
}

impl TickFormat {
    fn new(range: (f64, f64), max_ticks: usize) -> Self {
        // The same key points plotters will label.
        let keys = RangedCoordf64::from(range.0..range.1).key_points(max_ticks);
        let step = match keys.as_slice() {
            [a, b, ..] => (b - a).abs(),
            _ => (range.1 - range.0).abs(),
        };
        let mag = range.0.abs().max(range.1.abs());
        let mut f = TickFormat {
            decimals: 0,
            scientific: false,
            step,
        };
        if !(step > 0.0 && mag > 0.0 && step.is_finite() && mag.is_finite()) {
            return f;
        }
        let step_exp = step.log10();
        if !(1e-3..1e6).contains(&mag) {
            // Mantissa digits enough to tell neighbouring ticks apart.
            f.scientific = true;
            f.decimals =
                ((mag.log10() + 1e-9).floor() - (step_exp + 1e-9).floor()).clamp(0.0, 8.0) as usize;
        } else {
            f.decimals = (-step_exp - 1e-9).ceil().clamp(0.0, 10.0) as usize;
        }
        f
    }

    fn format(&self, v: f64) -> String {
        // Key points are sums of floats: the tick at zero may come out as ±1e-21.
        if v.abs() <= self.step * 1e-6 {
            return if self.scientific || self.decimals == 0 {
                "0".to_string()
            } else {
                format!("{:.*}", self.decimals, 0.0)
            };
        }
        let s = if self.scientific {
            format!("{:.*e}", self.decimals, v)
        } else {
            format!("{:.*}", self.decimals, v)
        };
        // A tick just below zero prints as "-0.00": drop the sign.
        match s.strip_prefix('-') {
            Some(m) if m.bytes().all(|b| b == b'0' || b == b'.') => m.to_string(),
            _ => s,
        }
    }
}

/// The maximal runs of points with both coordinates finite: a NaN or infinite sample breaks the
/// line instead of being drawn at some clamped pixel.
fn finite_runs(points: &[(f64, f64)]) -> impl Iterator<Item = &[(f64, f64)]> {
    points
        .split(|(x, y)| !(x.is_finite() && y.is_finite()))
        .filter(|run| !run.is_empty())
}

/// For a time series much denser than the plot is wide, keep per pixel column only the first,
/// lowest, highest and last samples, in time order: the drawn polyline covers exactly the same
/// pixels. Returns `None` when thinning would not pay or x is not monotonic.
fn thin_per_column(run: &[(f64, f64)], xr: (f64, f64), columns: usize) -> Option<Vec<(f64, f64)>> {
    let columns = columns.max(1);
    if run.len() <= 4 * columns || xr.1 <= xr.0 {
        return None;
    }
    let scale = columns as f64 / (xr.1 - xr.0);
    let column = |x: f64| ((x - xr.0) * scale).floor() as i64;
    let mut out = Vec::with_capacity(4 * columns + 4);
    let mut start = 0;
    while start < run.len() {
        let col = column(run[start].0);
        let mut end = start + 1;
        let (mut lo, mut hi) = (start, start);
        while end < run.len() && column(run[end].0) == col {
            if run[end].0 < run[end - 1].0 {
                return None;
            }
            if run[end].1 < run[lo].1 {
                lo = end;
            }
            if run[end].1 > run[hi].1 {
                hi = end;
            }
            end += 1;
        }
        if end < run.len() && run[end].0 < run[end - 1].0 {
            return None;
        }
        let mut keep = [start, lo, hi, end - 1];
        keep.sort_unstable();
        let mut last = usize::MAX;
        for k in keep {
            if k != last {
                out.push(run[k]);
                last = k;
            }
        }
        start = end;
    }
    Some(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A run resembling the paper's: the circle of eq. (9) tracked by a 2-link arm with unit
    /// links, the joints converging from a small error, torques and gains varying.
    fn circle_record(samples: usize, free: bool) -> Record {
        let mut r = Record::with_capacity(
            2,
            samples,
            free,
            spacearm_sim::controller::Signals {
                per_joint: spacearm_sim::controller::GAINS,
                scalar: &[],
            },
        );
        let dt = 10.0 / (samples.max(2) - 1) as f64;
        for k in 0..samples {
            let t = k as f64 * dt;
            let w = std::f64::consts::PI / 5.0;
            let (xd, yd) = (0.28 * (w * t).cos() + 0.85, 0.28 * (w * t).sin());
            let q2d = ((xd * xd + yd * yd - 2.0) / 2.0).clamp(-1.0, 1.0).acos();
            let q1d = yd.atan2(xd) - q2d.sin().atan2(1.0 + q2d.cos());
            let err = [0.05 * (-t).exp() * (3.0 * t).cos(), -0.03 * (-t).exp()];
            let q = [q1d - err[0], q2d - err[1]];
            r.t.push(t);
            for j in 0..2 {
                r.q_des[j].push([q1d, q2d][j]);
                r.q[j].push(q[j]);
                r.e[j].push(err[j]);
                r.tau[j].push([60.0, 15.0][j] * (1.0 + 0.3 * (w * t + j as f64).sin()));
                r.joint_signals[0].values[j].push(250.0 + 0.1 * 10.0 * err[j].abs() * 20.0);
                r.joint_signals[1].values[j].push(1.0 + 20.0 * err[j]);
                r.joint_signals[2].values[j].push(50.0 - 5.0 * err[j]);
            }
            r.x_des.push(xd);
            r.y_des.push(yd);
            r.x.push(q[0].cos() + (q[0] + q[1]).cos());
            r.y.push(q[0].sin() + (q[0] + q[1]).sin());
            if free {
                r.base_x.push(-0.01 * t);
                r.base_y.push(0.004 * (w * t).sin());
                r.base_angle.push(-0.02 * t);
            }
        }
        r
    }

    fn crc32(bytes: &[u8]) -> u32 {
        let mut crc = !0u32;
        for &b in bytes {
            crc ^= u32::from(b);
            for _ in 0..8 {
                crc = if crc & 1 != 0 {
                    (crc >> 1) ^ 0xEDB8_8320
                } else {
                    crc >> 1
                };
            }
        }
        !crc
    }

    /// Checks the PNG's signature and every chunk's length and CRC, that it starts with IHDR and
    /// ends with IEND and has image data; returns (width, height).
    fn png_size(path: &Path) -> (u32, u32) {
        let bytes = std::fs::read(path).unwrap();
        assert_eq!(&bytes[..8], b"\x89PNG\r\n\x1a\n", "{}", path.display());
        let be = |b: &[u8]| u32::from_be_bytes([b[0], b[1], b[2], b[3]]);
        let (mut at, mut kinds) = (8, Vec::new());
        while at < bytes.len() {
            let len = be(&bytes[at..]) as usize;
            let body = &bytes[at + 4..at + 8 + len];
            assert_eq!(
                crc32(body),
                be(&bytes[at + 8 + len..]),
                "{}",
                path.display()
            );
            kinds.push(String::from_utf8_lossy(&body[..4]).into_owned());
            at += 12 + len;
        }
        assert_eq!(at, bytes.len());
        assert_eq!(kinds.first().map(String::as_str), Some("IHDR"));
        assert_eq!(kinds.last().map(String::as_str), Some("IEND"));
        assert!(kinds.iter().any(|k| k == "IDAT"));
        (be(&bytes[16..]), be(&bytes[20..]))
    }

    fn svg_text(path: &Path) -> String {
        let s = std::fs::read_to_string(path).unwrap();
        assert!(s.starts_with("<svg"), "{}", path.display());
        assert!(s.trim_end().ends_with("</svg>"), "{}", path.display());
        s
    }

    /// Every name has both formats, valid, of the given height, and each SVG holds `texts`.
    fn check_outputs(dir: &Path, names: &[String], stems: &[(&str, u32)], texts: &[&str]) {
        let mut expected: Vec<String> = stems
            .iter()
            .flat_map(|(s, _)| [format!("{s}.png"), format!("{s}.svg")])
            .collect();
        let mut got = names.to_vec();
        expected.sort();
        got.sort();
        assert_eq!(got, expected);
        for (stem, height) in stems {
            assert_eq!(png_size(&dir.join(format!("{stem}.png"))), (WIDTH, *height));
            let svg = svg_text(&dir.join(format!("{stem}.svg")));
            for t in texts {
                assert!(svg.contains(t), "{stem}.svg lacks {t:?}");
            }
        }
    }

    const TWO: u32 = TITLE_HEIGHT + 2 * STACKED_PANEL_HEIGHT;
    const THREE: u32 = TITLE_HEIGHT + 3 * STACKED_PANEL_HEIGHT;

    #[test]
    fn fixed_base_case_writes_five_figures_without_base() {
        let dir = tempfile::tempdir().unwrap();
        let info = CaseInfo {
            name: "fig12-fuzzy-ground",
            title: "Fuzzy PID on the ground",
        };
        let names = case_charts(dir.path(), &info, &circle_record(1001, false)).unwrap();
        let stems = [
            ("joints", TWO),
            ("errors", SINGLE_HEIGHT),
            ("torques", TWO),
            ("gains", THREE),
            ("path", SINGLE_HEIGHT),
        ];
        check_outputs(
            dir.path(),
            &names,
            &stems,
            &["Fuzzy PID on the ground", "fig12-fuzzy-ground"],
        );
        let joints = svg_text(&dir.path().join("joints.svg"));
        for t in [
            "desired",
            "actual",
            "joint 1 angle (rad)",
            "joint 2 angle (rad)",
            "t (s)",
        ] {
            assert!(joints.contains(t), "joints.svg lacks {t:?}");
        }
        let gains = svg_text(&dir.path().join("gains.svg"));
        for t in [
            "kp (N·m/rad)",
            "ki (N·m/(rad·s))",
            "kd (N·m·s/rad)",
            "joint 1",
            "joint 2",
        ] {
            assert!(gains.contains(t), "gains.svg lacks {t:?}");
        }
        let path = svg_text(&dir.path().join("path.svg"));
        for t in ["desired", "actual", "start", "x (m)", "y (m)"] {
            assert!(path.contains(t), "path.svg lacks {t:?}");
        }
        assert!(!dir.path().join("base.png").exists());
    }

    #[test]
    fn free_base_case_adds_the_base_drift() {
        let dir = tempfile::tempdir().unwrap();
        let info = CaseInfo {
            name: "fig13-fuzzy-space",
            title: "Fuzzy PID in orbit",
        };
        let names = case_charts(dir.path(), &info, &circle_record(1001, true)).unwrap();
        assert_eq!(names.len(), 12);
        check_outputs(
            dir.path(),
            &names[10..],
            &[("base", TWO)],
            &[
                "Fuzzy PID in orbit: base drift",
                "base x",
                "base y",
                "base position (m)",
                "base attitude θ0 (rad)",
            ],
        );
    }

    #[test]
    fn compare_runs_draws_every_signal_with_run_labels() {
        let dir = tempfile::tempdir().unwrap();
        let (a, b) = (circle_record(1001, false), circle_record(1001, true));
        let mut c = circle_record(501, false);
        c.tau[0].iter_mut().for_each(|v| *v *= 0.5);
        let runs = [("g = 9.8", &a), ("orbit", &b), ("g = 4.9", &c)];
        for (signal, stem) in [
            (Signal::Tau, "tau"),
            (Signal::Error, "e"),
            (Signal::Kp, "kp"),
            (Signal::Ki, "ki"),
            (Signal::Kd, "kd"),
            (Signal::Q, "q"),
        ] {
            let names = compare_runs(dir.path(), stem, "Fuzzy PID torques", signal, &runs).unwrap();
            check_outputs(
                dir.path(),
                &names,
                &[(stem, TWO)],
                &["Fuzzy PID torques", "g = 9.8", "orbit", "g = 4.9"],
            );
            let svg = svg_text(&dir.path().join(format!("{stem}.svg")));
            assert!(svg.contains(&signal.axis_label(1)));
        }
        // Runs with different time grids share no desired angle.
        assert!(!svg_text(&dir.path().join("q.svg")).contains("desired"));
        let same = [("pid", &a), ("fuzzy", &a)];
        compare_runs(dir.path(), "q2", "q", Signal::Q, &same).unwrap();
        assert!(svg_text(&dir.path().join("q2.svg")).contains("desired"));
    }

    #[test]
    fn compare_paths_and_bars() {
        let dir = tempfile::tempdir().unwrap();
        let (a, b) = (circle_record(1001, false), circle_record(1001, true));
        let names = compare_paths(
            dir.path(),
            "paths",
            "End-effector paths",
            &[("ground", &a), ("orbit", &b)],
        )
        .unwrap();
        check_outputs(
            dir.path(),
            &names,
            &[("paths", SINGLE_HEIGHT)],
            &["End-effector paths", "ground", "orbit", "desired", "start"],
        );
        let names = bar_chart(
            dir.path(),
            "rms",
            "RMS joint error",
            "rms error (rad)",
            &[
                ("fig09-pid-ground", 0.012),
                ("fig10-pid-space", -0.3),
                ("nan", f64::NAN),
            ],
        )
        .unwrap();
        check_outputs(
            dir.path(),
            &names,
            &[("rms", SINGLE_HEIGHT)],
            &[
                "RMS joint error",
                "fig09-pid-ground",
                "fig10-pid-space",
                "rms error (rad)",
            ],
        );
        assert!(bar_chart(dir.path(), "none", "t", "v", &[]).is_err());
    }

    #[test]
    fn degenerate_signals_do_not_panic() {
        let dir = tempfile::tempdir().unwrap();
        let info = CaseInfo {
            name: "odd",
            title: "Odd data",
        };
        let mut r = circle_record(301, true);
        // Constant gains (a plain PID), an all-zero error, NaN and infinities inside, a signal
        // that is NaN throughout, a base that never moves.
        r.joint_signals[0].values[0]
            .iter_mut()
            .for_each(|v| *v = 250.0);
        r.joint_signals[1].values[1]
            .iter_mut()
            .for_each(|v| *v = 0.0);
        r.e[0].iter_mut().for_each(|v| *v = 0.0);
        r.tau[0][100] = f64::NAN;
        r.tau[1][7] = f64::INFINITY;
        r.q[1][200] = f64::NEG_INFINITY;
        r.x[50] = f64::NAN;
        r.joint_signals[2].values[1]
            .iter_mut()
            .for_each(|v| *v = f64::NAN);
        r.base_x.iter_mut().for_each(|v| *v = 0.0);
        r.base_y.iter_mut().for_each(|v| *v = 0.0);
        r.base_angle.iter_mut().for_each(|v| *v = 1e-12);
        r.t[3] = f64::NAN;
        let names = case_charts(dir.path(), &info, &r).unwrap();
        assert_eq!(names.len(), 12);
        for n in names.iter().filter(|n| n.ends_with(".png")) {
            png_size(&dir.path().join(n));
        }

        // One sample, huge and tiny magnitudes.
        let mut one = circle_record(1, false);
        one.tau[0][0] = 1e300;
        one.e[1][0] = -1e-300;
        case_charts(dir.path(), &info, &one).unwrap();
        let mut wild = circle_record(50, false);
        wild.tau[0][10] = -1e308;
        wild.tau[0][11] = 1e308;
        case_charts(dir.path(), &info, &wild).unwrap();
        compare_paths(dir.path(), "p", "p", &[("wild", &wild)]).unwrap();
    }

    #[test]
    fn empty_input_is_an_error() {
        let dir = tempfile::tempdir().unwrap();
        let info = CaseInfo {
            name: "empty",
            title: "Empty",
        };
        let err = case_charts(
            dir.path(),
            &info,
            &Record::with_capacity(
                2,
                0,
                true,
                spacearm_sim::controller::Signals {
                    per_joint: spacearm_sim::controller::GAINS,
                    scalar: &[],
                },
            ),
        )
        .unwrap_err();
        assert!(err.to_string().contains("no samples"), "{err}");
        assert!(compare_runs(dir.path(), "x", "x", Signal::Tau, &[]).is_err());
        let empty = Record::default();
        let full = circle_record(10, false);
        let err =
            compare_paths(dir.path(), "x", "x", &[("ok", &full), ("bad", &empty)]).unwrap_err();
        assert!(err.to_string().contains("\"bad\""), "{err}");
        assert_eq!(std::fs::read_dir(dir.path()).unwrap().count(), 0);
    }

    #[test]
    fn write_errors_name_the_file() {
        let dir = tempfile::tempdir().unwrap();
        let missing = dir.path().join("missing");
        let info = CaseInfo {
            name: "n",
            title: "t",
        };
        let err = case_charts(&missing, &info, &circle_record(10, false)).unwrap_err();
        assert!(format!("{err:#}").contains("joints.png"), "{err:#}");
    }

    #[test]
    fn ranges_are_never_empty() {
        assert_eq!(Bounds::default().padded(0.05), (-1.0, 1.0));
        let mut b = Bounds::default();
        b.add(0.0);
        assert_eq!(b.padded(0.05), (-1.0, 1.0));
        let mut b = Bounds::default();
        b.add(250.0);
        assert_eq!(b.padded(0.05), (237.5, 262.5));
        let mut b = Bounds::default();
        b.add(-2.0);
        b.add(2.0);
        assert_eq!(b.padded(0.25), (-3.0, 3.0));
        let mut b = Bounds::default();
        b.add(-f64::MAX);
        b.add(f64::MAX);
        let (lo, hi) = b.padded(0.05);
        assert!(lo < hi && (hi - lo).is_finite());
    }

    #[test]
    fn equal_aspect_gives_both_axes_the_same_scale() {
        let ((x0, x1), (y0, y1)) = equal_aspect((0.5, 1.2), (-0.3, 0.3), 800, 500);
        assert!(((x1 - x0) / 800.0 - (y1 - y0) / 500.0).abs() < 1e-12);
        // Both original ranges stay inside, centred.
        assert!(x0 <= 0.5 && x1 >= 1.2 && y0 <= -0.3 && y1 >= 0.3);
        assert!(((x0 + x1) / 2.0 - 0.85).abs() < 1e-12 && ((y0 + y1) / 2.0).abs() < 1e-12);
    }

    #[test]
    fn tick_labels_are_clean() {
        let f = TickFormat::new((-0.3, 0.3), Y_TICKS);
        assert_eq!(f.format(0.1 + 0.2), "0.3");
        assert_eq!(f.format(-1e-17), "0.0");
        assert_eq!(TickFormat::new((0.0, 10.0), X_TICKS).format(4.0), "4");
        assert_eq!(
            TickFormat::new((237.5, 262.5), Y_TICKS).format(245.0),
            "245"
        );
        let tiny = TickFormat::new((-2e-5, 3e-5), Y_TICKS);
        assert_eq!(tiny.format(1e-5), "1e-5");
        assert_eq!(tiny.format(-1e-22), "0");
        assert_eq!(f.format(3e-18), "0.0");
        let near = TickFormat::new((250.0, 250.001), Y_TICKS);
        assert_ne!(near.format(250.0002), near.format(250.0004));
    }

    #[test]
    fn thinning_keeps_every_column_extreme_in_order() {
        let run: Vec<(f64, f64)> = (0..10_000)
            .map(|k| {
                (
                    k as f64 * 1e-3,
                    (k as f64 * 0.37).sin() + if k == 4321 { 5.0 } else { 0.0 },
                )
            })
            .collect();
        let thin = thin_per_column(&run, (0.0, 10.0), 500).unwrap();
        assert!(thin.len() <= 4 * 500 + 4 && thin.len() > 500);
        assert_eq!(thin.first(), run.first());
        assert_eq!(thin.last(), run.last());
        assert!(thin.windows(2).all(|w| w[0].0 <= w[1].0));
        assert!(thin.iter().any(|p| p.1 > 4.0), "the spike survives");
        let col = |x: f64| (x * 50.0).floor() as i64;
        for c in 0..500 {
            let in_col = |p: &&(f64, f64)| col(p.0) == c;
            let max = |v: Vec<&(f64, f64)>| v.iter().map(|p| p.1).fold(f64::MIN, f64::max);
            assert_eq!(
                max(run.iter().filter(in_col).collect()),
                max(thin.iter().filter(in_col).collect())
            );
        }
        // Sparse or non-monotonic data is left alone.
        assert!(thin_per_column(&run[..1000], (0.0, 1.0), 500).is_none());
        let mut back = run.clone();
        back.swap(10, 5000);
        assert!(thin_per_column(&back, (0.0, 10.0), 500).is_none());
    }

    #[test]
    fn non_finite_points_break_lines() {
        let pts = [
            (0.0, 1.0),
            (1.0, f64::NAN),
            (2.0, 2.0),
            (3.0, 3.0),
            (f64::INFINITY, 0.0),
        ];
        let runs: Vec<_> = finite_runs(&pts).collect();
        assert_eq!(runs, vec![&pts[..1], &pts[2..4]]);
    }
}

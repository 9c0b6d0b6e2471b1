//! `spacearm fuzzy plot FILE.fis --out DIR`: one chart per variable with every term labelled,
//! and each output's control surface over the first two inputs as a heat map with a colour
//! bar (a curve for one-input systems). PNG and SVG of each. The charts are written into a
//! temporary sibling folder that replaces DIR only when everything has been drawn.

use std::path::{Path, PathBuf};

use anyhow::{Context, anyhow, bail};
use clap::Args;
use plotters::coord::Shift;
use plotters::coord::types::RangedCoordf64;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};
use spacearm_fuzzy::{
    Engine, EngineOptions, FuzzySystem, MembershipFunction, Resolution, SystemType,
};

use crate::plot::{FONT, ensure_font};

#[derive(Args)]
pub struct PlotArgs {
    /// The fuzzy system, a MATLAB .fis file.
    pub fis: PathBuf,
    /// Folder to write the charts into (default: out/fuzzy-plot/<file stem>). Replaced as a
    /// whole when drawing succeeds, and only if `spacearm fuzzy plot` wrote it.
    #[arg(long)]
    pub out: Option<PathBuf>,
    /// Cells per axis of the control-surface heat maps.
    #[arg(long, default_value_t = 100)]
    pub grid: usize,
    /// Defuzzification used for the control surfaces.
    #[arg(long, default_value = "exact")]
    pub resolution: Resolution,
}

const SIZE: (u32, u32) = (960, 600);

fn draw_err<E: std::fmt::Debug>(e: E) -> anyhow::Error {
    anyhow!("drawing failed: {e:?}")
}

/// Distinct, print-safe line colours.
const COLOURS: [RGBColor; 10] = [
    RGBColor(31, 119, 180),
    RGBColor(214, 39, 40),
    RGBColor(44, 160, 44),
    RGBColor(148, 103, 189),
    RGBColor(255, 127, 14),
    RGBColor(23, 190, 207),
    RGBColor(140, 86, 75),
    RGBColor(227, 119, 194),
    RGBColor(127, 127, 127),
    RGBColor(188, 189, 34),
];

/// Sequential colour scale for the heat maps: dark blue, teal, green-yellow, orange, dark red.
fn colour(t: f64) -> RGBColor {
    const STOPS: [(f64, [f64; 3]); 5] = [
        (0.0, [35.0, 55.0, 135.0]),
        (0.3, [35.0, 145.0, 160.0]),
        (0.55, [150.0, 205.0, 95.0]),
        (0.8, [245.0, 160.0, 45.0]),
        (1.0, [165.0, 25.0, 35.0]),
    ];
    let t = t.clamp(0.0, 1.0);
    let i = STOPS
        .iter()
        .rposition(|s| s.0 <= t)
        .unwrap_or(0)
        .min(STOPS.len() - 2);
    let (a, b) = (STOPS[i], STOPS[i + 1]);
    let u = (t - a.0) / (b.0 - a.0);
    let c = |k: usize| (a.1[k] + (b.1[k] - a.1[k]) * u).round() as u8;
    RGBColor(c(0), c(1), c(2))
}

/// Tick labels: rounded to 9 decimals and printed in shortest form, so "-0.19999999" is
/// "-0.2" and no "-0" appears.
fn tick(v: &f64) -> String {
    let r = (v * 1e9).round() / 1e9;
    if r == 0.0 { "0".into() } else { format!("{r}") }
}

/// Axes with spacearm's tick labels and fonts; `grid` draws light grid lines (not under a
/// heat map).
fn draw_axes<DB: DrawingBackend>(
    chart: &mut ChartContext<'_, DB, Cartesian2d<RangedCoordf64, RangedCoordf64>>,
    x_desc: &str,
    y_desc: &str,
    grid: bool,
) -> anyhow::Result<()> {
    let mut mesh = chart.configure_mesh();
    mesh.x_desc(x_desc)
        .y_desc(y_desc)
        .x_label_formatter(&tick)
        .y_label_formatter(&tick)
        .label_style((FONT, 17))
        .axis_desc_style((FONT, 19));
    if grid {
        mesh.light_line_style(RGBColor(235, 235, 235));
    } else {
        mesh.disable_mesh();
    }
    mesh.draw().map_err(draw_err)
}

/// A file-name-safe version of a variable name.
fn slug(name: &str) -> String {
    let s: String = name
        .chars()
        .map(|c| {
            if c.is_ascii_alphanumeric() || c == '-' || c == '_' {
                c
            } else {
                '_'
            }
        })
        .collect();
    if s.is_empty() { "var".into() } else { s }
}

struct MfChart {
    title: String,
    axis: String,
    range: [f64; 2],
    terms: Vec<(String, MembershipFunction)>,
}

fn mf_chart<DB: DrawingBackend>(
    root: DrawingArea<DB, Shift>,
    spec: &MfChart,
) -> anyhow::Result<()> {
    root.fill(&WHITE).map_err(draw_err)?;
    let [lo, hi] = spec.range;
    let mut chart = ChartBuilder::on(&root)
        .caption(&spec.title, (FONT, 26))
        .margin(18)
        .x_label_area_size(56)
        .y_label_area_size(70)
        .build_cartesian_2d(lo..hi, 0.0..1.15)
        .map_err(draw_err)?;
    draw_axes(&mut chart, &spec.axis, "membership", true)?;
    let mut placed: Vec<(f64, f64)> = Vec::new();
    for (i, (name, mf)) in spec.terms.iter().enumerate() {
        let c = COLOURS[i % COLOURS.len()];
        // Samples about two pixels apart plus the knots, so corners and steps are drawn where
        // they are (denser sampling makes the rasteriser draw staircases).
        // A piecewise-linear term needs its knots only: straight strokes rasterise cleanly.
        let samples = if mf.is_piecewise_linear() { 1 } else { 400 };
        let mut xs: Vec<f64> = (0..=samples)
            .map(|k| lo + (hi - lo) * k as f64 / samples as f64)
            .collect();
        let mut knots = Vec::new();
        mf.knots(&mut knots);
        for k in knots.into_iter().filter(|k| *k > lo && *k < hi) {
            let eps = (hi - lo) * 1e-9;
            xs.extend([k - eps, k, k + eps]);
        }
        xs.sort_by(f64::total_cmp);
        let pts: Vec<(f64, f64)> = xs.iter().map(|&x| (x, mf.eval(x))).collect();
        // Draw only where the term is non-zero (plus the zero next to it), so that the
        // terms do not paint over each other along the axis.
        let style = ShapeStyle {
            color: c.to_rgba(),
            filled: false,
            stroke_width: 3,
        };
        let mut run: Vec<(f64, f64)> = Vec::new();
        for (k, &p) in pts.iter().enumerate() {
            let near = |j: usize| pts.get(j).is_some_and(|q| q.1 > 0.0);
            if p.1 > 0.0 || near(k + 1) || (k > 0 && near(k - 1)) {
                run.push(p);
            } else if !run.is_empty() {
                chart
                    .draw_series(LineSeries::new(std::mem::take(&mut run), style))
                    .map_err(draw_err)?;
            }
        }
        if !run.is_empty() {
            chart
                .draw_series(LineSeries::new(run, style))
                .map_err(draw_err)?;
        }
        // Label at the peak (mean position of the top), nudged up when labels would collide.
        let top = pts.iter().map(|p| p.1).fold(0.0, f64::max);
        let at_top: Vec<f64> = pts
            .iter()
            .filter(|p| p.1 >= top - 1e-9)
            .map(|p| p.0)
            .collect();
        let x = if at_top.is_empty() {
            0.5 * (lo + hi)
        } else {
            0.5 * (at_top[0] + at_top[at_top.len() - 1])
        };
        let x = x.clamp(lo + 0.03 * (hi - lo), hi - 0.03 * (hi - lo));
        let mut y = top.min(1.0) + 0.02;
        while placed
            .iter()
            .any(|(px, py)| (px - x).abs() < 0.06 * (hi - lo) && (py - y).abs() < 0.05)
        {
            y += 0.05;
        }
        placed.push((x, y));
        let style = (FONT, 18)
            .into_font()
            .color(&c)
            .pos(Pos::new(HPos::Center, VPos::Bottom));
        chart
            .draw_series(std::iter::once(Text::new(name.clone(), (x, y), style)))
            .map_err(draw_err)?;
    }
    root.present().map_err(draw_err)?;
    Ok(())
}

struct Surface {
    title: String,
    x_name: String,
    y_name: String,
    value_name: String,
    x: [f64; 2],
    y: [f64; 2],
    n: usize,
    /// `values[j * n + i]`: cell i along x, j along y.
    values: Vec<f64>,
    range: (f64, f64),
}

fn surface_chart<DB: DrawingBackend>(
    root: DrawingArea<DB, Shift>,
    s: &Surface,
) -> anyhow::Result<()> {
    root.fill(&WHITE).map_err(draw_err)?;
    let (main, bar) = root.split_horizontally(SIZE.0 - 150);
    let (vmin, vmax) = s.range;
    let mut chart = ChartBuilder::on(&main)
        .caption(&s.title, (FONT, 24))
        .margin(18)
        .x_label_area_size(56)
        .y_label_area_size(70)
        .build_cartesian_2d(s.x[0]..s.x[1], s.y[0]..s.y[1])
        .map_err(draw_err)?;
    draw_axes(&mut chart, &s.x_name, &s.y_name, false)?;
    let (dx, dy) = (
        (s.x[1] - s.x[0]) / s.n as f64,
        (s.y[1] - s.y[0]) / s.n as f64,
    );
    let span = vmax - vmin;
    chart
        .draw_series((0..s.n * s.n).map(|c| {
            let (i, j) = (c % s.n, c / s.n);
            let (x0, y0) = (s.x[0] + i as f64 * dx, s.y[0] + j as f64 * dy);
            let t = (s.values[c] - vmin) / span;
            Rectangle::new([(x0, y0), (x0 + dx, y0 + dy)], colour(t).filled())
        }))
        .map_err(draw_err)?;
    // Colour bar.
    let mut cb = ChartBuilder::on(&bar)
        .caption(&s.value_name, (FONT, 19))
        .margin_top(60)
        .margin_bottom(74)
        .margin_right(12)
        .y_label_area_size(78)
        .build_cartesian_2d(0.0..1.0, vmin..vmax)
        .map_err(draw_err)?;
    cb.configure_mesh()
        .disable_mesh()
        .disable_x_axis()
        .y_label_formatter(&tick)
        .label_style((FONT, 16))
        .draw()
        .map_err(draw_err)?;
    let steps = 200;
    cb.draw_series((0..steps).map(|k| {
        let (a, b) = (
            vmin + span * k as f64 / steps as f64,
            vmin + span * (k + 1) as f64 / steps as f64,
        );
        Rectangle::new(
            [(0.0, a), (1.0, b)],
            colour((k as f64 + 0.5) / steps as f64).filled(),
        )
    }))
    .map_err(draw_err)?;
    root.present().map_err(draw_err)?;
    Ok(())
}

struct Curve {
    title: String,
    x_name: String,
    y_name: String,
    x: [f64; 2],
    y: [f64; 2],
    points: Vec<(f64, f64)>,
}

fn curve_chart<DB: DrawingBackend>(root: DrawingArea<DB, Shift>, c: &Curve) -> anyhow::Result<()> {
    root.fill(&WHITE).map_err(draw_err)?;
    let mut chart = ChartBuilder::on(&root)
        .caption(&c.title, (FONT, 24))
        .margin(18)
        .x_label_area_size(56)
        .y_label_area_size(80)
        .build_cartesian_2d(c.x[0]..c.x[1], c.y[0]..c.y[1])
        .map_err(draw_err)?;
    draw_axes(&mut chart, &c.x_name, &c.y_name, true)?;
    chart
        .draw_series(LineSeries::new(
            c.points.iter().copied(),
            ShapeStyle {
                color: COLOURS[0].to_rgba(),
                filled: false,
                stroke_width: 3,
            },
        ))
        .map_err(draw_err)?;
    root.present().map_err(draw_err)?;
    Ok(())
}

/// Draw one chart as `base.png` and `base.svg`.
macro_rules! both {
    ($dir:expr, $base:expr, $f:ident, $spec:expr) => {{
        let png = $dir.join(format!("{}.png", $base));
        $f(BitMapBackend::new(&png, SIZE).into_drawing_area(), $spec)
            .with_context(|| format!("writing {}", png.display()))?;
        let svg = $dir.join(format!("{}.svg", $base));
        $f(SVGBackend::new(&svg, SIZE).into_drawing_area(), $spec)
            .with_context(|| format!("writing {}", svg.display()))?;
    }};
}

fn draw_all(system: &FuzzySystem, engine: &Engine, dir: &Path, grid: usize) -> anyhow::Result<()> {
    ensure_font();
    let mf_terms = |var: &str,
                    terms: &[spacearm_fuzzy::Term]|
     -> anyhow::Result<Vec<(String, MembershipFunction)>> {
        terms
            .iter()
            .map(|t| {
                Ok((
                    t.name.clone(),
                    MembershipFunction::from_matlab(&t.mf_type, &t.params, var, &t.name)?,
                ))
            })
            .collect()
    };
    // Every input, and the outputs of a Mamdani system (Sugeno outputs are not fuzzy sets).
    let outputs: &[spacearm_fuzzy::OutputVariable] = match system.system_type {
        SystemType::Mamdani => &system.outputs,
        SystemType::Sugeno => &[],
    };
    let inputs = system.inputs.iter().map(|v| (&v.name, v.range, &v.terms));
    let outputs = outputs.iter().map(|v| (&v.name, v.range, &v.terms));
    let charts = (inputs.enumerate().map(|(k, v)| ("Input", "input", k, v)))
        .chain(outputs.enumerate().map(|(k, v)| ("Output", "output", k, v)));
    for (kind, prefix, k, (name, range, terms)) in charts {
        let spec = MfChart {
            title: format!("{kind} {}: {name}", k + 1),
            axis: name.clone(),
            range,
            terms: mf_terms(name, terms)?,
        };
        both!(
            dir,
            format!("{prefix}{}_{}", k + 1, slug(name)),
            mf_chart,
            &spec
        );
    }

    let mid: Vec<f64> = system
        .inputs
        .iter()
        .map(|v| 0.5 * (v.range[0] + v.range[1]))
        .collect();
    let mut ws = engine.workspace();
    let mut y = vec![0.0; engine.num_outputs()];
    let others = if system.inputs.len() > 2 {
        " (other inputs at mid-range)"
    } else {
        ""
    };
    if system.inputs.len() == 1 {
        let v = &system.inputs[0];
        let n = grid.max(2) * 4;
        let mut curves: Vec<Vec<(f64, f64)>> = vec![Vec::with_capacity(n + 1); y.len()];
        for s in 0..=n {
            let x = v.range[0] + (v.range[1] - v.range[0]) * s as f64 / n as f64;
            engine.evaluate(&[x], &mut y, &mut ws)?;
            for (k, c) in curves.iter_mut().enumerate() {
                c.push((x, y[k]));
            }
        }
        for (k, o) in system.outputs.iter().enumerate() {
            let (lo, hi) = padded(curves[k].iter().map(|p| p.1));
            let spec = Curve {
                title: format!("{} over {}", o.name, v.name),
                x_name: v.name.clone(),
                y_name: o.name.clone(),
                x: v.range,
                y: [lo, hi],
                points: curves[k].clone(),
            };
            both!(
                dir,
                format!("surface{}_{}", k + 1, slug(&o.name)),
                curve_chart,
                &spec
            );
        }
        return Ok(());
    }
    let (a, b) = (&system.inputs[0], &system.inputs[1]);
    let n = grid.max(2);
    let mut values: Vec<Vec<f64>> = vec![Vec::with_capacity(n * n); y.len()];
    let mut x = mid.clone();
    for j in 0..n {
        for i in 0..n {
            x[0] = a.range[0] + (a.range[1] - a.range[0]) * (i as f64 + 0.5) / n as f64;
            x[1] = b.range[0] + (b.range[1] - b.range[0]) * (j as f64 + 0.5) / n as f64;
            engine.evaluate(&x, &mut y, &mut ws)?;
            for (k, v) in values.iter_mut().enumerate() {
                v.push(y[k]);
            }
        }
    }
    for (k, o) in system.outputs.iter().enumerate() {
        let range = padded(values[k].iter().copied());
        let spec = Surface {
            title: format!("{} over {} and {}{others}", o.name, a.name, b.name),
            x_name: a.name.clone(),
            y_name: b.name.clone(),
            value_name: o.name.clone(),
            x: a.range,
            y: b.range,
            n,
            values: std::mem::take(&mut values[k]),
            range: (range.0, range.1),
        };
        both!(
            dir,
            format!("surface{}_{}", k + 1, slug(&o.name)),
            surface_chart,
            &spec
        );
    }
    Ok(())
}

/// Min and max of the values, widened when they coincide so an axis can be drawn.
fn padded(values: impl Iterator<Item = f64>) -> (f64, f64) {
    let (lo, hi) = values.fold((f64::INFINITY, f64::NEG_INFINITY), |(l, h), v| {
        (l.min(v), h.max(v))
    });
    if lo >= hi || lo.is_nan() || hi.is_nan() {
        let pad = if lo.is_finite() && lo != 0.0 {
            lo.abs() * 0.05
        } else {
            0.5
        };
        return (lo - pad, lo + pad);
    }
    (lo, hi)
}

pub fn run(args: PlotArgs) -> anyhow::Result<()> {
    let system = super::load_fis(&args.fis)?;
    let options = EngineOptions {
        resolution: args.resolution,
        ..Default::default()
    };
    let engine =
        Engine::new(&system, options).with_context(|| format!("{}", args.fis.display()))?;
    if args.grid == 0 || args.grid > 1000 {
        bail!("--grid must be between 1 and 1000, found {}", args.grid);
    }
    let dest = args.out.clone().unwrap_or_else(|| {
        let stem = args.fis.file_stem().unwrap_or_default().to_string_lossy();
        crate::out_dir::default_dest("fuzzy-plot", &spacearm_sim::scenario::name_from(&stem))
    });
    let out = crate::out_dir::OutputFolder::claim(&dest, "fuzzy-plot")?;
    out.commit(|tmp| draw_all(&system, &engine, tmp, args.grid))
}

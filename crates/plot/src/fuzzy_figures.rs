//! The figures of a fuzzy system: one chart per variable with every term drawn and labelled at
//! its peak, and each output's control surface over the first two inputs as a heat map with a
//! colour bar (a curve for one-input systems; further inputs held at mid-range).

use spacearm_fuzzy::{
    Engine, FuzzyError, FuzzySystem, MembershipFunction, OutputVariable, SystemType, Term,
};

use crate::figure::{Annotation, Figure, HeatMap, Panel, Range, Series, Stroke};
use crate::palette;
use crate::scale::{at_fraction, fraction};

/// Most terms drawn on one chart: each is a stroke and a label, and beyond this many on a
/// 1000-pixel axis (8 pixels a label) neither can be told apart; placing the labels clear of
/// each other is also quadratic in their number.
pub const MAX_TERMS_PER_CHART: usize = 100;

/// Most charts one system gets (one per variable, one surface per output): each is rasterised
/// and written twice (PNG and SVG), so this bounds the work and the files of one run.
pub const MAX_CHARTS: usize = 100;

/// Characters of a name shown in a label, axis or title (longer ones end in "…"): a label
/// longer than this runs into its neighbours, and the text of one without bound made the
/// layout and the rasteriser take minutes and gigabytes.
pub const MAX_NAME_CHARS: usize = 40;

/// Characters of a name kept in a file stem (file names are limited to 255 bytes).
pub const MAX_STEM_CHARS: usize = 40;

/// Most rule and term evaluations behind the control surfaces (points × (rules + terms)): the
/// paper's system, 85 per point, on the largest grid `fuzzy plot` takes (1000 × 1000 cells)
/// needs 8.5·10⁷.
pub const MAX_SURFACE_WORK: u64 = 100_000_000;

/// Narrowest range drawn, relative to its magnitude: the 400 samples of a curved term and the
/// tick labels (at most 15 significant digits) must be distinct numbers.
pub const MIN_RELATIVE_WIDTH: f64 = 1e-12;

/// Narrowest range drawn, absolute: tick steps are built from powers of ten, which stop at
/// 1e-308, and pixel positions divide by the width.
pub const MIN_WIDTH: f64 = 1e-300;

/// Why a fuzzy system's figures cannot be drawn.
#[derive(Debug, thiserror::Error)]
pub enum FuzzyFigureError {
    /// The engine failed to evaluate a point of a surface.
    #[error(transparent)]
    Fuzzy(#[from] FuzzyError),
    /// A variable has more than [`MAX_TERMS_PER_CHART`] terms.
    #[error("variable '{variable}' has {terms} terms; a chart shows at most {MAX_TERMS_PER_CHART}")]
    TooManyTerms {
        /// The variable (shortened to [`MAX_NAME_CHARS`]).
        variable: String,
        /// Its number of terms.
        terms: usize,
    },
    /// The system needs more than [`MAX_CHARTS`] charts.
    #[error(
        "the system needs {charts} charts (one per variable, one surface per output); at most {MAX_CHARTS} are drawn"
    )]
    TooManyCharts {
        /// Charts the system would need.
        charts: usize,
    },
    /// A variable's range is narrower than [`MIN_RELATIVE_WIDTH`] of its magnitude or than
    /// [`MIN_WIDTH`].
    #[error(
        "variable '{variable}': the range [{min:e} {max:e}] is too narrow to draw (its width must be at least {MIN_RELATIVE_WIDTH:e} of its magnitude and {MIN_WIDTH:e})"
    )]
    TooNarrow {
        /// The variable (shortened to [`MAX_NAME_CHARS`]).
        variable: String,
        /// Its lower end.
        min: f64,
        /// Its upper end.
        max: f64,
    },
    /// The surfaces need more than [`MAX_SURFACE_WORK`] rule and term evaluations.
    #[error(
        "the control surfaces need {work} rule and term evaluations ({points} points × {per_point}); at most {MAX_SURFACE_WORK}: use a coarser grid"
    )]
    TooMuchWork {
        /// `points × per_point`, saturated.
        work: u64,
        /// Grid points of a surface (n × n, or 4n + 1 for a one-input curve).
        points: u64,
        /// Evaluations per point: 1 + rules + every input and output term.
        per_point: u64,
    },
}

/// Every figure of `system` (evaluated by `engine`, built from it) with its file stem:
/// `input{k}_{name}`, for Mamdani systems `output{k}_{name}`, and `surface{k}_{name}` per
/// output. Heat maps have `grid` × `grid` cells (at least 2). The work is checked against the
/// bounds above before anything is drawn.
///
/// # Errors
///
/// [`FuzzyFigureError`]: too many charts or terms, a range too narrow, too much work for the
/// surfaces (all checked first), or an evaluation of the engine that fails.
pub fn fis_figures(
    system: &FuzzySystem,
    engine: &Engine,
    grid: usize,
) -> Result<Vec<(String, Figure)>, FuzzyFigureError> {
    // Every input, and the outputs of a Mamdani system but its Takagi-Sugeno ones (a hybrid
    // engine's): those are not fuzzy sets.
    let fuzzy = |v: &&OutputVariable| {
        system.system_type == SystemType::Mamdani
            && !v
                .terms
                .iter()
                .any(|t| matches!(t.mf_type.as_str(), "constant" | "linear" | "function"))
    };
    let inputs = system.inputs.iter().map(|v| (&v.name, v.range, &v.terms));
    let outputs = system.outputs.iter().enumerate().filter(|(_, v)| fuzzy(v));
    let vars: Vec<_> = (inputs.enumerate().map(|(k, v)| ("Input", "input", k, v)))
        .chain(outputs.map(|(k, v)| ("Output", "output", k, (&v.name, v.range, &v.terms))))
        .collect();
    check_work(system, &vars, grid)?;
    let mut out = Vec::new();
    for (kind, prefix, k, (name, range, terms)) in vars {
        let fig = membership_figure(
            &format!("{kind} {}: {}", k + 1, short(name)),
            name,
            range,
            terms,
        )?;
        out.push((format!("{prefix}{}_{}", k + 1, slug(name)), fig));
    }
    if system.inputs.len() == 1 {
        out.extend(curves(system, engine, grid)?);
    } else if system.inputs.len() >= 2 {
        out.extend(surfaces(system, engine, grid)?);
    }
    Ok(out)
}

type Variable<'a> = (
    &'a str,
    &'a str,
    usize,
    (&'a String, [f64; 2], &'a Vec<Term>),
);

/// The bounds of this module, checked before any work: charts, terms per chart, each drawn
/// range's width, the evaluations behind the surfaces.
fn check_work(
    system: &FuzzySystem,
    vars: &[Variable<'_>],
    grid: usize,
) -> Result<(), FuzzyFigureError> {
    let surfaces = if system.inputs.is_empty() {
        0
    } else {
        system.outputs.len()
    };
    let charts = vars.len() + surfaces;
    if charts > MAX_CHARTS {
        return Err(FuzzyFigureError::TooManyCharts { charts });
    }
    for (_, _, _, (name, range, terms)) in vars {
        if terms.len() > MAX_TERMS_PER_CHART {
            return Err(FuzzyFigureError::TooManyTerms {
                variable: short(name),
                terms: terms.len(),
            });
        }
        if !drawable(*range) {
            let [min, max] = *range;
            return Err(FuzzyFigureError::TooNarrow {
                variable: short(name),
                min,
                max,
            });
        }
    }
    let n = grid.max(2) as u64;
    let points = if system.inputs.len() == 1 {
        4 * n + 1
    } else {
        n * n
    };
    let terms = |ts: &[Term]| ts.len() as u64;
    let per_point = 1
        + system.rules.len() as u64
        + system.inputs.iter().map(|v| terms(&v.terms)).sum::<u64>()
        + system.outputs.iter().map(|v| terms(&v.terms)).sum::<u64>();
    let work = points.saturating_mul(per_point);
    if surfaces > 0 && work > MAX_SURFACE_WORK {
        return Err(FuzzyFigureError::TooMuchWork {
            work,
            points,
            per_point,
        });
    }
    Ok(())
}

/// Whether a range is wide enough to draw (see [`MIN_WIDTH`], [`MIN_RELATIVE_WIDTH`]); a
/// width that overflows f64 is drawn on the axis's halves.
fn drawable([lo, hi]: [f64; 2]) -> bool {
    let half = hi / 2.0 - lo / 2.0;
    let mag = lo.abs().max(hi.abs());
    lo.is_finite()
        && hi.is_finite()
        && half >= MIN_WIDTH / 2.0
        && half >= MIN_RELATIVE_WIDTH / 2.0 * mag
}

/// `name` cut to [`MAX_NAME_CHARS`] characters, "…" marking the cut.
pub fn short(name: &str) -> String {
    match name.char_indices().nth(MAX_NAME_CHARS) {
        Some((at, _)) => format!("{}…", &name[..at]),
        None => name.to_string(),
    }
}

/// A file-name-safe version of a variable name, at most [`MAX_STEM_CHARS`] characters.
pub fn slug(name: &str) -> String {
    let s: String = name
        .chars()
        .take(MAX_STEM_CHARS)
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

/// The terms of one variable over its range, each drawn only where it is non-zero (plus the
/// zero next to it) so that the terms do not paint over each other along the axis, and named
/// at its peak in its colour.
fn membership_figure(
    title: &str,
    var: &str,
    range: [f64; 2],
    terms: &[Term],
) -> Result<Figure, FuzzyError> {
    let [lo, hi] = range;
    let mut panel = Panel::fixed(short(var), "membership", (lo, hi), (0.0, 1.15));
    let mut placed: Vec<(f64, f64)> = Vec::new();
    for (i, term) in terms.iter().enumerate() {
        let mf = MembershipFunction::of_term(term, var, range)?;
        let colour = palette::run(i);
        let pts = samples(&mf, lo, hi);
        let mut line = Vec::with_capacity(pts.len());
        for (k, &p) in pts.iter().enumerate() {
            let near = |j: usize| pts.get(j).is_some_and(|q| q.1 > 0.0);
            if p.1 > 0.0 || near(k + 1) || (k > 0 && near(k - 1)) {
                line.push(p);
            } else if line.last().is_some_and(|q: &(f64, f64)| q.1.is_finite()) {
                line.push((f64::NAN, f64::NAN));
            }
        }
        panel
            .series
            .push(Series::points(line, colour, Stroke::Solid).width(3.0));
        let at = label_position(&pts, lo, hi, &mut placed);
        panel.annotations.push(Annotation {
            at,
            text: short(&term.name),
            colour,
        });
    }
    Ok(Figure::new(title, "", vec![panel]))
}

/// Samples of a term: its knots only when it is piecewise linear (straight strokes), else 400
/// steps plus the knots, so that corners and steps are drawn where they are.
fn samples(mf: &MembershipFunction, lo: f64, hi: f64) -> Vec<(f64, f64)> {
    let steps = if mf.is_piecewise_linear() { 1 } else { 400 };
    let mut xs: Vec<f64> = (0..=steps)
        .map(|k| at_fraction(lo, hi, k as f64, steps as f64))
        .collect();
    let mut knots = Vec::new();
    mf.knots(&mut knots);
    // 1e-9 of the width, taken on its half so that it cannot overflow.
    let eps = (hi / 2.0 - lo / 2.0) * 2e-9;
    for k in knots.into_iter().filter(|k| *k > lo && *k < hi) {
        xs.extend([k - eps, k, k + eps]);
    }
    xs.sort_by(f64::total_cmp);
    xs.iter().map(|&x| (x, mf.eval(x))).collect()
}

/// Where a term's name goes: above the middle of its top, nudged up while it would collide
/// with a name already placed (positions compared as fractions of the range, whose width
/// may overflow).
fn label_position(
    pts: &[(f64, f64)],
    lo: f64,
    hi: f64,
    placed: &mut Vec<(f64, f64)>,
) -> (f64, f64) {
    let top = pts.iter().map(|p| p.1).fold(0.0, f64::max);
    let at_top: Vec<f64> = pts
        .iter()
        .filter(|p| p.1 >= top - 1e-9)
        .map(|p| p.0)
        .collect();
    let x = match (at_top.first(), at_top.last()) {
        (Some(a), Some(b)) => 0.5 * (a + b),
        _ => 0.5 * (lo + hi),
    };
    // NaN (a term that is NaN everywhere) goes to the middle, as clamp would not take it.
    let x = if x.is_nan() { 0.5 * lo + 0.5 * hi } else { x };
    let x = x.clamp(
        at_fraction(lo, hi, 0.03, 1.0),
        at_fraction(lo, hi, 0.97, 1.0),
    );
    let mut y = top.min(1.0) + 0.02;
    let at = |v: f64| fraction(v, lo, hi);
    while placed
        .iter()
        .any(|(px, py)| (at(*px) - at(x)).abs() < 0.06 && (py - y).abs() < 0.05)
    {
        y += 0.05;
    }
    placed.push((x, y));
    (x, y)
}

/// One-input systems: each output as a curve over the input.
fn curves(
    system: &FuzzySystem,
    engine: &Engine,
    grid: usize,
) -> Result<Vec<(String, Figure)>, FuzzyError> {
    let v = &system.inputs[0];
    let n = grid.max(2) * 4;
    let mut ws = engine.workspace();
    let mut y = vec![0.0; engine.num_outputs()];
    let mut curves: Vec<Vec<(f64, f64)>> = vec![Vec::with_capacity(n + 1); y.len()];
    for s in 0..=n {
        let x = at_fraction(v.range[0], v.range[1], s as f64, n as f64);
        engine.evaluate(&[x], &mut y, &mut ws)?;
        for (k, c) in curves.iter_mut().enumerate() {
            c.push((x, y[k]));
        }
    }
    Ok(system
        .outputs
        .iter()
        .zip(curves)
        .enumerate()
        .map(|(k, (o, points))| {
            let mut p = Panel::fixed(
                short(&v.name),
                short(&o.name),
                (v.range[0], v.range[1]),
                (0.0, 1.0),
            );
            p.y_range = Range::Auto { pad: 0.05 };
            p.series
                .push(Series::points(points, palette::run(0), Stroke::Solid).width(3.0));
            let title = format!("{} over {}", short(&o.name), short(&v.name));
            let fig = Figure::new(title, "", vec![p]);
            (format!("surface{}_{}", k + 1, slug(&o.name)), fig)
        })
        .collect())
}

/// Two or more inputs: each output over the first two as a heat map, cells evaluated at their
/// centres.
fn surfaces(
    system: &FuzzySystem,
    engine: &Engine,
    grid: usize,
) -> Result<Vec<(String, Figure)>, FuzzyError> {
    let (a, b) = (&system.inputs[0], &system.inputs[1]);
    let n = grid.max(2);
    let mut ws = engine.workspace();
    let mut y = vec![0.0; engine.num_outputs()];
    let mut values: Vec<Vec<f64>> = vec![Vec::with_capacity(n * n); y.len()];
    let mut x: Vec<f64> = system
        .inputs
        .iter()
        .map(|v| 0.5 * v.range[0] + 0.5 * v.range[1])
        .collect();
    for j in 0..n {
        for i in 0..n {
            x[0] = at_fraction(a.range[0], a.range[1], i as f64 + 0.5, n as f64);
            x[1] = at_fraction(b.range[0], b.range[1], j as f64 + 0.5, n as f64);
            engine.evaluate(&x, &mut y, &mut ws)?;
            for (k, v) in values.iter_mut().enumerate() {
                v.push(y[k]);
            }
        }
    }
    let others = if system.inputs.len() > 2 {
        " (other inputs at mid-range)"
    } else {
        ""
    };
    Ok(system
        .outputs
        .iter()
        .zip(values)
        .enumerate()
        .map(|(k, (o, values))| {
            let map = HeatMap {
                x: (a.range[0], a.range[1]),
                y: (b.range[0], b.range[1]),
                columns: n,
                rows: n,
                range: value_range(&values),
                values,
                label: short(&o.name),
            };
            let (on, an, bn) = (short(&o.name), short(&a.name), short(&b.name));
            let title = format!("{on} over {an} and {bn}{others}");
            let fig = Figure::new(title, "", vec![Panel::heat_map(an, bn, map)]);
            (format!("surface{}_{}", k + 1, slug(&o.name)), fig)
        })
        .collect())
}

/// Min and max of the values, widened when they coincide so that a colour bar can be drawn.
fn value_range(values: &[f64]) -> (f64, f64) {
    let (lo, hi) = values
        .iter()
        .filter(|v| v.is_finite())
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(l, h), &v| {
            (l.min(v), h.max(v))
        });
    if lo < hi {
        return (lo, hi);
    }
    if !lo.is_finite() {
        return (-0.5, 0.5);
    }
    let pad = if lo != 0.0 { lo.abs() * 0.05 } else { 0.5 };
    (lo - pad, lo + pad)
}

#[cfg(test)]
mod tests {
    use super::*;
    use spacearm_fuzzy::{EngineOptions, parse_fis};

    const PAPER: &str = include_str!("../../../presets/fuzzy_pid.fis");

    fn engine(text: &str) -> (FuzzySystem, Engine) {
        let system = parse_fis(text).unwrap();
        let engine = Engine::new(&system, EngineOptions::default()).unwrap();
        (system, engine)
    }

    #[test]
    fn the_paper_system_gets_every_term_labelled_and_a_surface_per_output() {
        let (system, engine) = engine(PAPER);
        let figs = fis_figures(&system, &engine, 12).unwrap();
        let stems: Vec<&str> = figs.iter().map(|(s, _)| s.as_str()).collect();
        assert_eq!(
            stems,
            [
                "input1_e",
                "input2_ec",
                "output1_dKp",
                "output2_dKi",
                "output3_dKd",
                "surface1_dKp",
                "surface2_dKi",
                "surface3_dKd"
            ]
        );
        let svg = crate::svg::render_svg(&figs[0].1);
        for t in ["NB", "NM", "NS", "ZO", "PS", "PM", "PB"] {
            assert!(svg.contains(&format!(">{t}</text>")), "label {t}");
        }
        // Each label sits above its term's peak, none on another.
        let notes = &figs[0].1.panels[0].annotations;
        assert_eq!(notes.len(), 7);
        for w in notes.windows(2) {
            assert!(w[0].at.0 < w[1].at.0);
        }
        // The heat map: 12 × 12 cells inside its colour range, a colour bar with its caption.
        let map = figs[5].1.panels[0].heat_map.as_ref().unwrap();
        assert_eq!((map.columns, map.rows, map.values.len()), (12, 12, 144));
        assert!(
            map.values
                .iter()
                .all(|v| *v >= map.range.0 && *v <= map.range.1)
        );
        let svg = crate::svg::render_svg(&figs[5].1);
        assert!(svg.contains("<linearGradient") && svg.contains(">dKp</text>"));
        let png = crate::render(&figs[5].1).unwrap().png;
        assert_eq!(&png[..4], b"\x89PNG");
    }

    /// fuzzylite's hybrid and Tsukamoto engines: the hybrid's Takagi-Sugeno output has no
    /// fuzzy set to draw (but a surface), a Tsukamoto output's monotonic terms are drawn.
    #[test]
    fn hybrid_and_tsukamoto_outputs() {
        let data = concat!(
            env!("CARGO_MANIFEST_DIR"),
            "/../fuzzy/tests/data/fuzzylite/"
        );
        for (file, want) in [
            (
                "hybrid/tipper.fll",
                &[
                    "input1_service",
                    "input2_food",
                    "output1_mTip",
                    "surface1_mTip",
                    "surface2_tsTip",
                ][..],
            ),
            (
                "tsukamoto/tsukamoto.fll",
                &[
                    "input1_X",
                    "output1_Ramps",
                    "output2_Sigmoids",
                    "output3_ZSShapes",
                    "output4_Concaves",
                    "surface1_Ramps",
                    "surface2_Sigmoids",
                    "surface3_ZSShapes",
                    "surface4_Concaves",
                ][..],
            ),
        ] {
            let doc = spacearm_fuzzy::parse_fll(
                &std::fs::read_to_string(data.to_string() + file).unwrap(),
            )
            .unwrap();
            let engine = Engine::new(&doc.system, doc.options()).unwrap();
            let figs = fis_figures(&doc.system, &engine, 8).unwrap();
            let stems: Vec<&str> = figs.iter().map(|(s, _)| s.as_str()).collect();
            assert_eq!(stems, want, "{file}");
        }
    }

    #[test]
    fn a_one_input_system_gets_curves() {
        let fis = "[System]\nName='t'\nType='mamdani'\nNumInputs=1\nNumOutputs=1\nNumRules=2\n\
                   AndMethod='min'\nOrMethod='max'\nImpMethod='min'\nAggMethod='max'\nDefuzzMethod='centroid'\n\
                   [Input1]\nName='x'\nRange=[0 1]\nNumMFs=2\nMF1='lo':'trimf',[0 0 1]\nMF2='hi':'gaussmf',[0.2 1]\n\
                   [Output1]\nName='y out'\nRange=[0 1]\nNumMFs=2\nMF1='lo':'trimf',[0 0 1]\nMF2='hi':'trimf',[0 1 1]\n\
                   [Rules]\n1, 1 (1) : 1\n2, 2 (1) : 1\n";
        let (system, engine) = engine(fis);
        let figs = fis_figures(&system, &engine, 10).unwrap();
        let stems: Vec<&str> = figs.iter().map(|(s, _)| s.as_str()).collect();
        assert_eq!(stems, ["input1_x", "output1_y_out", "surface1_y_out"]);
        let curve = &figs[2].1.panels[0];
        assert_eq!(curve.series[0].points.len(), 41);
        assert!(curve.heat_map.is_none());
        // The Gaussian term is sampled densely, the triangle by its knots.
        let terms = &figs[0].1.panels[0].series;
        assert!(terms[1].points.len() > 100 && terms[0].points.len() < 10);
    }

    #[test]
    fn a_discrete_term_is_drawn_through_its_points() {
        let fll = "Engine: d\nInputVariable: x\n  range: 0 4\n  lock-range: false\n  \
                   term: d Discrete 0 0 1 1 2 0.5 4 0.5\nOutputVariable: y\n  range: 0 1\n  \
                   aggregation: Maximum\n  defuzzifier: Centroid 100\n  default: nan\n  \
                   term: t Triangle 0 0.5 1\nRuleBlock:\n  conjunction: Minimum\n  \
                   implication: Minimum\n  rule: if x is d then y is t\n";
        let doc = spacearm_fuzzy::parse_fll(fll).unwrap();
        let engine = Engine::new(&doc.system, doc.options()).unwrap();
        let figs = fis_figures(&doc.system, &engine, 10).unwrap();
        let points = &figs[0].1.panels[0].series[0].points;
        // Straight strokes between the points (and just beside them), every one on the line.
        assert!(points.len() < 20, "{}", points.len());
        for &(x, y) in points {
            let want = if x <= 1.0 {
                x
            } else if x <= 2.0 {
                1.0 - 0.5 * (x - 1.0)
            } else {
                0.5
            };
            assert!((y - want).abs() < 1e-6, "{x}: {y}");
        }
        assert!(points.iter().any(|p| p.0 == 1.0 && p.1 == 1.0));
    }

    fn one_input(range: [f64; 2], terms: &str) -> (FuzzySystem, Engine) {
        let fll = format!(
            "Engine: w\nInputVariable: x\n  range: {} {}\n  lock-range: false\n{terms}\n\
             OutputVariable: y\n  range: 0 1\n  aggregation: Maximum\n  defuzzifier: Centroid 100\n  \
             default: nan\n  term: t Triangle 0 0.5 1\nRuleBlock:\n  conjunction: Minimum\n  \
             implication: Minimum\n  rule: if x is a then y is t\n",
            range[0], range[1]
        );
        let doc = spacearm_fuzzy::parse_fll(&fll).unwrap();
        let engine = Engine::new(&doc.system, doc.options()).unwrap();
        (doc.system, engine)
    }

    /// A triangle over most of a range whose width overflows f64 is drawn across the axis
    /// (its samples were NaN, lo + inf · 0, and its label's clamp had min > max).
    #[test]
    fn a_range_wider_than_f64_is_drawn_across_its_axis() {
        let (system, engine) = one_input(
            [-1.7e308, 1.7e308],
            "  term: a Discrete -1e308 0 0 1 1e308 0",
        );
        let figs = fis_figures(&system, &engine, 4).unwrap();
        let panel = &figs[0].1.panels[0];
        let l = crate::layout::layout(&figs[0].1);
        let px: Vec<f64> = panel.series[0]
            .points
            .iter()
            .filter(|p| p.0.is_finite())
            .map(|p| l.panels[0].x.to_px(p.0))
            .collect();
        let (x0, x1) = l.panels[0].x.px;
        // -1e308 and 1e308 sit at 0.206 and 0.794 of the axis.
        let at = |f: f64| x0 + f * (x1 - x0);
        let (first, last) = (px[0], px[px.len() - 1]);
        assert!(
            (first - at(0.2059)).abs() < 1.0 && (last - at(0.7941)).abs() < 1.0,
            "{px:?}"
        );
        assert!(panel.annotations[0].at.0.abs() < 1e300);
        assert!(crate::svg::render_svg(&figs[0].1).contains(">a</text>"));
    }

    #[test]
    fn what_cannot_be_drawn_is_an_error_before_any_work() {
        let many: String = (0..=MAX_TERMS_PER_CHART)
            .map(|i| {
                format!(
                    "  term: {} Triangle {i} {i}.5 {}\n",
                    if i == 0 { "a".into() } else { format!("b{i}") },
                    i + 1
                )
            })
            .collect();
        let (system, engine) = one_input([0.0, 200.0], &many);
        let e = fis_figures(&system, &engine, 4).unwrap_err();
        assert_eq!(
            e.to_string(),
            "variable 'x' has 101 terms; a chart shows at most 100"
        );
        let (system, engine) = one_input(
            [1e-310, 1.00001e-310],
            "  term: a Triangle 1e-310 1e-310 1.00001e-310",
        );
        let e = fis_figures(&system, &engine, 4).unwrap_err();
        assert!(e.to_string().contains("too narrow to draw"), "{e}");
        // The paper's system (85 evaluations a point) on the largest grid is within the
        // bound; a grid beyond it is not.
        let (system, _) = super::tests::engine(PAPER);
        assert!(check_work(&system, &[], 1000).is_ok());
        let e = check_work(&system, &[], 1100).unwrap_err();
        assert!(e.to_string().contains("use a coarser grid"), "{e}");
    }

    #[test]
    fn long_names_are_cut() {
        let long = "é".repeat(10 * MAX_NAME_CHARS);
        let s = short(&long);
        assert_eq!(s.chars().count(), MAX_NAME_CHARS + 1);
        assert!(s.ends_with('…'));
        assert_eq!(short("dKp"), "dKp");
        assert_eq!(slug(&long).len(), MAX_STEM_CHARS);
    }

    #[test]
    fn names_become_safe_file_stems() {
        assert_eq!(slug("d Kp/2"), "d_Kp_2");
        assert_eq!(slug(""), "var");
        assert_eq!(value_range(&[2.0, 2.0]), (1.9, 2.1));
        assert_eq!(value_range(&[f64::NAN]), (-0.5, 0.5));
    }
}

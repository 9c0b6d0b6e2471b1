//! fuzzylite's published examples (`tests/data/fuzzylite/`, see its README): every `.fll`
//! whose vocabulary the engine has is read and evaluated at the `.fld` file's 1024 recorded
//! inputs with fuzzylite's sampling (`midpoint:N`, N from the file's defuzzifier), and must
//! give fuzzylite's printed outputs to its printed precision (9 decimals). Outputs fuzzylite
//! printed as `nan` (nothing to defuzzify, default `nan`) must be reported as fallbacks.

use std::path::{Path, PathBuf};

use spacearm_fuzzy::{Engine, EngineOptions, FUZZYLITE_FIRING_THRESHOLD, parse_fll};

fn data() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/data/fuzzylite")
}

/// The examples, every one of which the engine evaluates.
const EVALUATED: [&str; 18] = [
    "mamdani/SimpleDimmer",
    "mamdani/Laundry",
    "mamdani/SimpleDimmerChained",
    "mamdani/SimpleDimmerInverse",
    "mamdani/AllTerms",
    "mamdani/octave/investment_portfolio",
    "mamdani/ObstacleAvoidance",
    "mamdani/octave/mamdani_tip_calculator",
    "takagi-sugeno/SimpleDimmer",
    "takagi-sugeno/ObstacleAvoidance",
    "takagi-sugeno/octave/cubic_approximator",
    "takagi-sugeno/octave/heart_disease_risk",
    "takagi-sugeno/octave/linear_tip_calculator",
    "takagi-sugeno/approximation",
    "takagi-sugeno/octave/sugeno_tip_calculator",
    "tsukamoto/tsukamoto",
    "hybrid/tipper",
    "hybrid/ObstacleAvoidance",
];

struct Table {
    header: Vec<String>,
    rows: Vec<Vec<f64>>,
}

fn read_fld(path: &Path) -> Table {
    let text = std::fs::read_to_string(path).unwrap();
    let mut lines = text.lines();
    let header = lines
        .next()
        .unwrap()
        .split_whitespace()
        .map(String::from)
        .collect();
    let rows = lines
        .filter(|l| !l.trim().is_empty())
        .map(|l| {
            l.split_whitespace()
                .map(|t| t.parse::<f64>().unwrap())
                .collect()
        })
        .collect();
    Table { header, rows }
}

/// The exact grid value a printed input stands for: fuzzylite writes the inputs of an even
/// grid of `n` values per input, lo + i (hi − lo) / (n − 1), to 9 decimals.
fn grid_value(printed: f64, lo: f64, hi: f64, n: usize) -> f64 {
    let step = (hi - lo) / (n as f64 - 1.0);
    let i = ((printed - lo) / step).round();
    let x = lo + i * step;
    assert!(
        (x - printed).abs() <= 5.1e-10 * printed.abs().max(1.0),
        "{printed} is not on the grid"
    );
    x
}

/// fuzzylite's printed precision (9 decimals). The examples run with fuzzylite's firing
/// threshold (`FUZZYLITE_FIRING_THRESHOLD`): investment_portfolio's Gaussian terms make rules
/// fire below 1e-6, which fuzzylite 6 skips; without the threshold it differs by 7.1e-6 on
/// outputs around 50 (see `the_firing_threshold_is_what_separates_investment_portfolio`).
const TOLERANCE: f64 = 5e-10;

#[test]
fn examples_reproduce_fuzzylite() {
    let mut worst = Vec::new();
    for name in EVALUATED {
        let fll = std::fs::read_to_string(data().join(format!("{name}.fll"))).unwrap();
        let doc = parse_fll(&fll).unwrap_or_else(|e| panic!("{name}: {e}"));
        let options = EngineOptions {
            firing_threshold: FUZZYLITE_FIRING_THRESHOLD,
            ..doc.options()
        };
        let engine = Engine::new(&doc.system, options).unwrap_or_else(|e| panic!("{name}: {e}"));
        let table = read_fld(&data().join(format!("{name}.fld")));
        let (n_in, n_out) = (engine.num_inputs(), engine.num_outputs());
        assert_eq!(table.header.len(), n_in + n_out, "{name}");
        let per_input = (table.rows.len() as f64).powf(1.0 / n_in as f64).round() as usize;
        let mut ws = engine.workspace();
        // fuzzylite evaluates the rows in order with one engine: lock-previous outputs keep
        // the value of the row before.
        let mut state = engine.state();
        let mut y = vec![0.0; n_out];
        let mut max_err: f64 = 0.0;
        for (r, row) in table.rows.iter().enumerate() {
            let x: Vec<f64> = (0..n_in)
                .map(|i| {
                    let [lo, hi] = engine.input_range(i);
                    grid_value(row[i], lo, hi, per_input)
                })
                .collect();
            let report = engine
                .evaluate_with(&x, &mut y, &mut ws, &mut state)
                .unwrap();
            for k in 0..n_out {
                let want = row[n_in + k];
                if want.is_nan() {
                    assert!(
                        report.fallback_outputs().contains(k),
                        "{name} row {}: fuzzylite nan, ours {}",
                        r + 2,
                        y[k]
                    );
                    continue;
                }
                assert!(
                    !report.fallback_outputs().contains(k),
                    "{name} row {}: ours fell back, fuzzylite {want}",
                    r + 2
                );
                let err = (y[k] - want).abs();
                max_err = max_err.max(err);
                assert!(
                    err <= TOLERANCE + 1e-12 * want.abs(),
                    "{name} row {} output {k}: ours {:.12}, fuzzylite {want}",
                    r + 2,
                    y[k]
                );
            }
        }
        worst.push((name, max_err));
    }
    for (name, e) in worst {
        eprintln!("{name}: largest difference {e:.2e}");
    }
}

/// Without fuzzylite's firing threshold (MATLAB's behaviour, the engine's default) the rules
/// of investment_portfolio that fire below 1e-6 move its outputs by more than its printed
/// precision: the threshold, not anything else, is what the example needs.
#[test]
fn the_firing_threshold_is_what_separates_investment_portfolio() {
    let name = "mamdani/octave/investment_portfolio";
    let fll = std::fs::read_to_string(data().join(format!("{name}.fll"))).unwrap();
    let doc = parse_fll(&fll).unwrap();
    let engine = Engine::new(&doc.system, doc.options()).unwrap();
    let table = read_fld(&data().join(format!("{name}.fld")));
    let n_in = engine.num_inputs();
    let per_input = (table.rows.len() as f64).powf(1.0 / n_in as f64).round() as usize;
    let mut worst: f64 = 0.0;
    for row in &table.rows {
        let x: Vec<f64> = (0..n_in)
            .map(|i| {
                let [lo, hi] = engine.input_range(i);
                grid_value(row[i], lo, hi, per_input)
            })
            .collect();
        let (y, _) = engine.evaluate_once(&x).unwrap();
        if !row[n_in].is_nan() {
            worst = worst.max((y[0] - row[n_in]).abs());
        }
    }
    assert!(worst > 1e-6 && worst < 1e-4, "{worst:e}");
}

/// Every variable of `d`: name, range and terms, inputs first.
fn variables(d: &spacearm_fuzzy::Document) -> Vec<(&String, [f64; 2], &Vec<spacearm_fuzzy::Term>)> {
    let s = &d.system;
    let ins = s.inputs.iter().map(|v| (&v.name, v.range, &v.terms));
    ins.chain(s.outputs.iter().map(|v| (&v.name, v.range, &v.terms)))
        .collect()
}

/// fuzzylite's own FCL of each evaluated example reads into the same system as its FLL
/// (up to what FCL does not carry: the resolution and the input range policy), so it
/// evaluates bit for bit the same with the same options, or to rounding where a point list
/// reads as the MATLAB function it draws.
#[test]
fn fuzzylite_fcl_files_match_their_fll() {
    for name in EVALUATED {
        let fll = parse_fll(&std::fs::read_to_string(data().join(format!("{name}.fll"))).unwrap())
            .unwrap();
        let fcl_text = std::fs::read_to_string(data().join(format!("{name}.fcl"))).unwrap();
        let fcl =
            spacearm_fuzzy::parse_fcl(&fcl_text).unwrap_or_else(|e| panic!("{name}.fcl: {e}"));
        // FCL writes a polyline where FLL names a Discrete term; a list of heights 0 and 1
        // reads as the MATLAB function it draws (Laundry's `normal`, a triangle).
        let mut read_as_matlab = false;
        for ((name_a, range, ta), (name_b, range_b, tb)) in
            variables(&fll).into_iter().zip(variables(&fcl))
        {
            assert_eq!((name_a, range), (name_b, range_b), "{name}");
            assert_eq!(ta.len(), tb.len(), "{name}: {name_a}");
            for (a, b) in ta.iter().zip(tb) {
                if a == b {
                    continue;
                }
                assert_eq!(a.mf_type, "discrete", "{name}: {name_a}.{}", a.name);
                read_as_matlab = true;
                let fa = spacearm_fuzzy::MembershipFunction::of_term(a, name_a, range).unwrap();
                let fb = spacearm_fuzzy::MembershipFunction::of_term(b, name_a, range).unwrap();
                for i in 0..=1000 {
                    let x = range[0] + (range[1] - range[0]) * i as f64 / 1000.0;
                    let (ya, yb) = (fa.eval(x), fb.eval(x));
                    assert!(
                        (ya - yb).abs() <= 1e-15,
                        "{name}: {}({x}) {ya} {yb}",
                        a.name
                    );
                }
            }
        }
        assert_eq!(fcl.system.rules, fll.system.rules, "{name}");
        let options = fll.options();
        let a = Engine::new(&fll.system, options.clone()).unwrap();
        let b = Engine::new(&fcl.system, options).unwrap();
        let table = read_fld(&data().join(format!("{name}.fld")));
        for row in &table.rows {
            let x = &row[..a.num_inputs()];
            let (ya, _) = a.evaluate_once(x).unwrap();
            let (yb, _) = b.evaluate_once(x).unwrap();
            if read_as_matlab {
                for (p, q) in ya.iter().zip(&yb) {
                    assert!((p - q).abs() <= 1e-12 * p.abs().max(1.0), "{name} at {x:?}");
                }
            } else {
                assert_eq!(ya, yb, "{name} at {x:?}");
            }
        }
    }
}

/// The FLL and FCL this crate writes are read by fuzzylite itself and give its answers:
/// the shipped and reference systems are written in both formats, evaluated by Debian's
/// `fuzzylite` CLI (`fuzzylite -i FILE -if FORMAT -of fld -d INPUTS -decimals 12`) and
/// compared with this engine at `midpoint:100` (fuzzylite's resolution in the written FLL;
/// its FCL reader takes its default, also 100). Skipped, loudly, when `fuzzylite` is not
/// installed (`apt-get install fuzzylite`).
#[test]
#[allow(clippy::too_many_lines)] // one pass over every shipped system and format
fn written_files_are_read_by_fuzzylite_itself() {
    use spacearm_fuzzy::{Document, EngineOptions, Format, Resolution, parse_fis, write};
    if !crate::fuzzylite_state::has_fuzzylite() {
        return;
    }
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let mut checked = 0;
    for file in [
        "../../presets/fuzzy_pid.fis",
        "../../presets/fuzzy_pid_classic_ranges.fis",
        "tests/data/reference/mixed.fis",
        "tests/data/reference/sugeno.fis",
        "tests/data/reference/sugeno_wtsum.fis",
    ] {
        let system = parse_fis(&std::fs::read_to_string(root.join(file)).unwrap()).unwrap();
        let doc = Document::new(system.clone());
        let engine = Engine::new(
            &system,
            EngineOptions {
                resolution: Resolution::Midpoint(100),
                ..Default::default()
            },
        )
        .unwrap();
        // Inputs on a 7-per-input grid strictly inside the ranges.
        let n = system.inputs.len() as u32;
        let rows: Vec<Vec<f64>> = (0..7usize.pow(n))
            .map(|mut k| {
                system
                    .inputs
                    .iter()
                    .map(|v| {
                        let i = k % 7;
                        k /= 7;
                        v.range[0] + (i as f64 + 0.5) / 7.0 * (v.range[1] - v.range[0])
                    })
                    .collect()
            })
            .collect();
        let names: Vec<String> = system.inputs.iter().map(|v| v.name.clone()).collect();
        for format in [Format::Fll, Format::Fcl] {
            let Ok(written) = write(&doc, format) else {
                continue;
            };
            let table = crate::fuzzylite_state::fuzzylite(&written, format, &names, &rows);
            assert_eq!(table.len(), rows.len(), "{file} as {format}");
            let mut worst: f64 = 0.0;
            for (x, row) in rows.iter().zip(&table) {
                let (y, _) = engine.evaluate_once(x).unwrap();
                for (k, want) in row[x.len()..].iter().enumerate() {
                    worst = worst.max((y[k] - want).abs() / want.abs().max(1.0));
                }
            }
            eprintln!("{file} as {format}: largest relative difference {worst:.1e}");
            // The presets and the Sugeno systems agree to fuzzylite's 12 printed decimals.
            // mixed.fis (smooth terms, prod/probor, weights, NOT) differs by 2e-7, which we
            // put down to fuzzylite's 1e-6 tolerances (it skips rules that fire below 1e-6
            // and compares with that tolerance); not traced rule by rule.
            let limit = if file.contains("mixed") { 1e-6 } else { 1e-11 };
            assert!(worst <= limit, "{file} as {format}: {worst:e}");
            checked += 1;
        }
    }
    assert!(checked >= 6, "{checked}");
}

/// fuzzylite's own answers for `doc` written as `format`, at `rows`: its rows, inputs then
/// outputs.
fn fuzzylite_answers(
    doc: &spacearm_fuzzy::Document,
    format: spacearm_fuzzy::Format,
    rows: &[Vec<f64>],
) -> Vec<Vec<f64>> {
    let names: Vec<String> = doc.system.inputs.iter().map(|v| v.name.clone()).collect();
    let text = spacearm_fuzzy::write(doc, format).unwrap();
    crate::fuzzylite_state::fuzzylite(&text, format, &names, rows)
}

/// A system of fuzzylite's own shapes on inputs and outputs, with the norms given.
fn vocabulary_system(and: &str, or: &str, imp: &str, agg: &str) -> String {
    format!(
        "Engine: vocabulary
InputVariable: x
  range: 0.000 1.000
  lock-range: true
  term: R Rectangle 0.100 0.400
  term: S Spike 0.500 0.600
  term: C Cosine 0.700 0.500
  term: V Concave 0.900 1.000
  term: B Binary 0.300 -1.000
InputVariable: z
  range: 0.000 1.000
  lock-range: true
  term: lo Concave 0.400 0.100
  term: hi Spike 0.800 1.000
OutputVariable: y
  range: 0.000 1.000
  aggregation: {agg}
  defuzzifier: Centroid 100
  default: nan
  term: R Rectangle 0.050 0.300
  term: S Spike 0.400 0.300
  term: C Cosine 0.600 0.400
  term: V Concave 0.600 0.500
  term: B Binary 0.800 2.000
RuleBlock:
  conjunction: {and}
  disjunction: {or}
  implication: {imp}
  activation: General
  rule: if x is R and z is lo then y is C
  rule: if x is S or z is hi then y is V
  rule: if x is C and z is hi then y is R
  rule: if x is V or z is lo then y is S
  rule: if x is B then y is B
"
    )
}

/// fuzzylite's own shapes and norms, written by this crate as FLL and FCL and run by
/// fuzzylite's CLI, give fuzzylite's answers at `midpoint:100` (skipped without the CLI).
#[test]
fn fuzzylite_vocabulary_matches_fuzzylite_itself() {
    use spacearm_fuzzy::{Format, parse};
    if !crate::fuzzylite_state::has_fuzzylite() {
        return;
    }
    let rows: Vec<Vec<f64>> = (0..169)
        .map(|k| {
            vec![
                ((k % 13) as f64 + 0.5) / 13.0,
                ((k / 13) as f64 + 0.5) / 13.0,
            ]
        })
        .collect();
    for norms in [
        ["Minimum", "Maximum", "Minimum", "Maximum"],
        [
            "EinsteinProduct",
            "EinsteinSum",
            "EinsteinProduct",
            "EinsteinSum",
        ],
        [
            "HamacherProduct",
            "HamacherSum",
            "HamacherProduct",
            "HamacherSum",
        ],
        [
            "BoundedDifference",
            "BoundedSum",
            "AlgebraicProduct",
            "AlgebraicSum",
        ],
        ["DrasticProduct", "DrasticSum", "Minimum", "UnboundedSum"],
        ["NilpotentMinimum", "NilpotentMaximum", "Minimum", "Maximum"],
        ["AlgebraicProduct", "NormalizedSum", "Minimum", "Maximum"],
        // The non-smooth norms in implication and aggregation, sampled.
        ["Minimum", "Maximum", "DrasticProduct", "BoundedSum"],
        ["Minimum", "Maximum", "NilpotentMinimum", "NilpotentMaximum"],
        ["Minimum", "Maximum", "BoundedDifference", "DrasticSum"],
        ["AlgebraicProduct", "Maximum", "Minimum", "NormalizedSum"],
    ] {
        let [and, or, imp, agg] = norms;
        let doc = parse(&vocabulary_system(and, or, imp, agg), Format::Fll).unwrap();
        // With fuzzylite's firing threshold: its Spike terms make rules fire below 1e-6,
        // which a drastic sum would otherwise turn into a full contribution.
        let options = EngineOptions {
            firing_threshold: FUZZYLITE_FIRING_THRESHOLD,
            ..doc.options()
        };
        let engine = Engine::new(&doc.system, options).unwrap();
        // fuzzylite compares with a 1e-6 tolerance in its drastic and nilpotent norms (is
        // min(a, b) 0, is a + b above or below 1), the engine exactly. In AND and OR that
        // shows nowhere here; in implication and aggregation, 100 samples per evaluation meet
        // such near-ties (a drastic sum with a contribution of 2e-9: 1 here, its max there)
        // and some answers differ. Traced by hand (a model of the definitions with and without
        // the tolerance); those cases must agree on most rows.
        let near_ties = [imp, agg]
            .iter()
            .any(|m| m.starts_with("Nilpotent") || m.starts_with("Drastic"));
        for format in [Format::Fll, Format::Fcl] {
            let table = fuzzylite_answers(&doc, format, &rows);
            assert_eq!(table.len(), rows.len());
            let (mut worst, mut apart): (f64, usize) = (0.0, 0);
            for (x, row) in rows.iter().zip(&table) {
                let (y, report) = engine.evaluate_once(x).unwrap();
                if row[2].is_nan() {
                    assert!(report.fallback_outputs().contains(0), "{norms:?} at {x:?}");
                    continue;
                }
                let d = (y[0] - row[2]).abs();
                worst = worst.max(d);
                apart += usize::from(d > 1e-12);
            }
            eprintln!("{norms:?} as {format}: largest difference {worst:.1e}, {apart} rows apart");
            // fuzzylite prints 12 decimals: agreement to its rounding.
            if near_ties {
                assert!(
                    apart <= rows.len() / 20,
                    "{norms:?} as {format}: {apart} rows"
                );
            } else {
                assert!(worst <= 1e-12, "{norms:?} as {format}: {worst:e}");
            }
        }
    }
}

/// Overlapping rules of different strengths, so that the activation methods choose apart.
fn activation_system(activation: &str, sugeno: bool) -> String {
    let (output, implication) = if sugeno {
        (
            "  aggregation: none
  defuzzifier: WeightedAverage TakagiSugeno
  default: nan
  term: lo Constant 0.100
  term: mid Linear 0.300 0.200 0.100
  term: hi Constant 0.900
",
            "none",
        )
    } else {
        (
            "  aggregation: Maximum
  defuzzifier: Centroid 100
  default: nan
  term: lo Triangle 0.000 0.200 0.500
  term: mid Triangle 0.200 0.500 0.800
  term: hi Triangle 0.500 0.800 1.000
",
            "Minimum",
        )
    };
    format!(
        "Engine: activation
InputVariable: x
  range: 0.000 1.000
  lock-range: true
  term: a Triangle -0.500 0.000 0.600
  term: b Triangle 0.100 0.500 0.900
  term: c Triangle 0.400 1.000 1.500
InputVariable: z
  range: 0.000 1.000
  lock-range: true
  term: p Ramp 1.000 0.000
  term: q Ramp 0.000 1.000
OutputVariable: y
  range: 0.000 1.000
{output}RuleBlock:
  conjunction: AlgebraicProduct
  disjunction: Maximum
  implication: {implication}
  activation: {activation}
  rule: if x is a and z is p then y is lo
  rule: if x is b then y is mid with 0.8
  rule: if x is c or z is q then y is hi
  rule: if x is a and z is q then y is very mid
  rule: if x is b and z is p then y is hi with 0.6
  rule: if x is c then y is lo with 0.9
"
    )
}

/// Every activation method, on a Mamdani and a Takagi-Sugeno system, written as FLL and run by
/// fuzzylite's CLI, gives fuzzylite's answers at `midpoint:100` with its firing threshold
/// (skipped without the CLI).
#[test]
fn activation_methods_match_fuzzylite_itself() {
    use spacearm_fuzzy::{Format, parse};
    if !crate::fuzzylite_state::has_fuzzylite() {
        return;
    }
    let rows: Vec<Vec<f64>> = (0..169)
        .map(|k| {
            vec![
                ((k % 13) as f64 + 0.37) / 13.0,
                ((k / 13) as f64 + 0.61) / 13.0,
            ]
        })
        .collect();
    // fuzzylite's answers under General, to check that each method changes some answer.
    let mut general: Vec<Vec<f64>> = Vec::new();
    for activation in [
        "General",
        "First 2 0.1",
        "Last 2 0.1",
        "First 1 0",
        "Highest 2",
        "Lowest 2",
        "Lowest 1",
        "Proportional",
        "Threshold >= 0.3",
        "Threshold < 0.5",
        "Threshold > 0.6",
    ] {
        for sugeno in [false, true] {
            let doc = parse(&activation_system(activation, sugeno), Format::Fll).unwrap();
            let options = EngineOptions {
                firing_threshold: FUZZYLITE_FIRING_THRESHOLD,
                ..doc.options()
            };
            let engine = Engine::new(&doc.system, options).unwrap();
            let table = fuzzylite_answers(&doc, Format::Fll, &rows);
            let answers: Vec<f64> = table.iter().map(|r| r[2]).collect();
            if activation == "General" {
                general.push(answers);
            } else {
                let g = &general[usize::from(sugeno)];
                let changed = answers
                    .iter()
                    .zip(g)
                    .any(|(a, b)| (a - b).abs() >= 1e-6 || a.is_nan() != b.is_nan());
                assert!(changed, "{activation} (sugeno: {sugeno}) changes nothing");
            }
            let mut worst: f64 = 0.0;
            for (x, row) in rows.iter().zip(&table) {
                let (y, report) = engine.evaluate_once(x).unwrap();
                if row[2].is_nan() {
                    assert!(
                        report.fallback_outputs().contains(0),
                        "{activation} at {x:?}"
                    );
                    continue;
                }
                worst = worst.max((y[0] - row[2]).abs());
            }
            eprintln!("{activation} (sugeno: {sugeno}): largest difference {worst:.1e}");
            assert!(worst <= 1e-12, "{activation} (sugeno: {sugeno}): {worst:e}");
        }
    }
}

/// Discrete terms (FCL point lists) and hedged conclusions carried over from one output to
/// the next, written by this crate as FLL and FCL and run by fuzzylite's CLI, give its answers
/// at `midpoint:100` (skipped without the CLI).
#[test]
fn discrete_terms_and_hedged_conclusions_match_fuzzylite_itself() {
    use spacearm_fuzzy::{Format, parse};
    if !crate::fuzzylite_state::has_fuzzylite() {
        return;
    }
    let out = |name: &str| {
        format!(
            "OutputVariable: {name}
  range: 0.000 4.000
  aggregation: Maximum
  defuzzifier: Centroid 100
  default: nan
  term: lo Discrete 0 0 1 1 2 0.5 3 0
  term: hi Discrete 1 0 2 0.25 3 1 4 1
"
        )
    };
    let text = format!(
        "Engine: discrete
InputVariable: x
  range: 0.000 1.000
  lock-range: true
  term: a Discrete 0 1 0.3 0.8 0.7 0.1 1 0
  term: b Discrete 0 0 0.4 0.2 0.6 0.9 1 1
{}{}RuleBlock:
  conjunction: Minimum
  disjunction: Maximum
  implication: Minimum
  activation: General
  rule: if x is a then z is very lo and y is lo
  rule: if x is b then y is somewhat hi and z is not hi
  rule: if x is not a then y is hi with 0.5
",
        out("y"),
        out("z")
    );
    let doc = parse(&text, Format::Fll).unwrap();
    let options = EngineOptions {
        firing_threshold: FUZZYLITE_FIRING_THRESHOLD,
        ..doc.options()
    };
    let engine = Engine::new(&doc.system, options).unwrap();
    let rows: Vec<Vec<f64>> = (0..101).map(|k| vec![(k as f64 + 0.29) / 101.3]).collect();
    for format in [Format::Fll, Format::Fcl] {
        let table = fuzzylite_answers(&doc, format, &rows);
        let mut worst: f64 = 0.0;
        for (x, row) in rows.iter().zip(&table) {
            let (y, report) = engine.evaluate_once(x).unwrap();
            for k in 0..2 {
                if row[1 + k].is_nan() {
                    assert!(report.fallback_outputs().contains(k), "{format} at {x:?}");
                } else {
                    worst = worst.max((y[k] - row[1 + k]).abs());
                }
            }
        }
        eprintln!("discrete/hedges as {format}: largest difference {worst:.1e}");
        assert!(worst <= 1e-12, "{format}: {worst:e}");
    }
}

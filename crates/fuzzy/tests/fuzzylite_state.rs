//! fuzzylite's engines beyond MATLAB's: chained systems (outputs read by premises); the
//! Tsukamoto, hybrid and lock tests in `fuzzylite_engines.rs` use its fuzzylite helpers.
//! Hand-worked values, round trips through FLL and FCL, and fuzzylite's own CLI on the same
//! files (skipped, loudly, without it).

use spacearm_fuzzy::{
    Document, Engine, EngineOptions, Format, FuzzyError, Resolution, parse, parse_fll, write,
};

/// A chained system whose answers follow by hand. x ∈ [0, 1]; A = Ramp 0 1 (μ = x),
/// B = Ramp 1 0 (μ = 1 − x). Output p: lo on [0, ½], hi on [½, 1]; output q: a on [0, 1],
/// b on [1, 2] (triangles peaking in the middle, touching only at their ends).
const CHAINED: &str = "Engine: chained
InputVariable: x
  enabled: true
  range: 0.000 1.000
  lock-range: false
  term: A Ramp 0.000 1.000
  term: B Ramp 1.000 0.000
OutputVariable: p
  enabled: true
  range: 0.000 1.000
  lock-range: false
  aggregation: Maximum
  defuzzifier: Centroid 1000
  default: nan
  lock-previous: false
  term: lo Triangle 0.000 0.250 0.500
  term: hi Triangle 0.500 0.750 1.000
OutputVariable: q
  enabled: true
  range: 0.000 2.000
  lock-range: false
  aggregation: Maximum
  defuzzifier: Centroid 2000
  default: nan
  lock-previous: false
  term: a Triangle 0.000 0.500 1.000
  term: b Triangle 1.000 1.500 2.000
RuleBlock: first
  enabled: true
  conjunction: Minimum
  disjunction: Maximum
  implication: Minimum
  activation: General
  rule: if p is lo then q is a
  rule: if x is A then p is hi
  rule: if x is B then p is lo
  rule: if x is A then p is hi with 0.5
  rule: if p is hi then q is b
  rule: if p is very lo then q is a
RuleBlock: second
  enabled: true
  conjunction: Minimum
  disjunction: Maximum
  implication: Minimum
  activation: General
  rule: if x is B then p is hi with 0.25
";

/// Area of a triangle of base `w` and height 1 clipped at `h`.
fn clipped(w: f64, h: f64) -> f64 {
    w * h * (2.0 - h) / 2.0
}

/// Rule 1 reads p.lo before any rule concluded it: 0, so it never fires. Rules 2 and 4 give
/// p.hi max(x, x/2) = x, rule 3 p.lo 1 − x; rule 5 reads p.hi = x, rule 6 p.lo² = (1 − x)².
/// Rule 7, in the second block, raises p.hi to max(x, (1 − x)/4) after rule 5 read it, so q
/// does not see it. Each clipped triangle is symmetric about its peak: the centroid is the
/// area-weighted mean of the peaks.
#[test]
fn chained_premises_read_the_degrees_of_earlier_rules() {
    let doc = parse_fll(CHAINED).unwrap();
    let engine = Engine::new(
        &doc.system,
        EngineOptions {
            resolution: Resolution::Exact,
            ..Default::default()
        },
    )
    .unwrap();
    let mut ws = engine.workspace();
    let mut y = [0.0; 2];
    for i in 1..20 {
        let x = f64::from(i) / 20.0;
        let ev = engine.evaluate(&[x], &mut y, &mut ws).unwrap();
        assert!(ev.fallback_outputs().is_empty());
        let (lo, hi) = (1.0 - x, x.max(0.25 * (1.0 - x)));
        let (al, ah) = (clipped(0.5, lo), clipped(0.5, hi));
        let p = (al * 0.25 + ah * 0.75) / (al + ah);
        let (la, lb) = ((1.0 - x) * (1.0 - x), x);
        let (aa, ab) = (clipped(1.0, la), clipped(1.0, lb));
        let q = (aa * 0.5 + ab * 1.5) / (aa + ab);
        assert!((y[0] - p).abs() < 1e-14, "p at {x}: {} vs {p}", y[0]);
        assert!((y[1] - q).abs() < 1e-14, "q at {x}: {} vs {q}", y[1]);
    }
    // At x = 0 only p.lo (1) and q.a (1) are set: q is a's peak.
    engine.evaluate(&[0.0], &mut y, &mut ws).unwrap();
    assert!((y[1] - 0.5).abs() < 1e-15, "{}", y[1]);
}

/// The same rules in the opposite order: q's rules first read nothing.
#[test]
fn a_premise_before_any_conclusion_reads_zero() {
    let text = CHAINED.replace(
        "  rule: if p is lo then q is a\n",
        "  rule: if p is lo then q is a\n  rule: if p is hi then q is a\n",
    );
    let doc = parse_fll(&text).unwrap();
    let engine = Engine::new(&doc.system, EngineOptions::default()).unwrap();
    // x = 1: p.lo = 0, p.hi = 1 only after rule 3; rule 2 saw 0, so q.a stays 0 and q is b's.
    let (y, _) = engine.evaluate_once(&[1.0]).unwrap();
    assert!((y[1] - 1.5).abs() < 1e-15, "{}", y[1]);
}

#[test]
fn chained_rules_round_trip_and_fis_refuses_them() {
    let doc = parse_fll(CHAINED).unwrap();
    let n_in = doc.system.inputs.len();
    assert_eq!(doc.system.rules[0].antecedents, vec![0, 1, 0]);
    assert_eq!(doc.system.rules[1].antecedents, vec![1]);
    for format in [Format::Fll, Format::Fcl] {
        let text = write(&doc, format).unwrap();
        let back = parse(&text, format).unwrap();
        assert_eq!(back.system.rules, doc.system.rules, "{format}");
        assert_eq!(back.system.outputs, doc.system.outputs, "{format}");
    }
    let err = write(&doc, Format::Fis).unwrap_err();
    assert!(matches!(err, FuzzyError::Inexpressible { .. }), "{err}");
    assert!(err.to_string().contains("output 'p' in a premise"), "{err}");
    // A term index past an output's terms names the output.
    let mut bad = doc.system.clone();
    bad.rules[0].antecedents[n_in] = 3;
    let err = Engine::new(&bad, EngineOptions::default()).unwrap_err();
    assert!(err.to_string().contains("'p'"), "{err}");
}

/// fuzzylite's CLI on `text` (a system in `format`) at `rows` (one value per input, in the
/// order of `names`, written as an FLD input file): every row it prints, inputs then outputs
/// (NaN where it prints `nan`), to 12 decimals. Each call works in a folder of its own.
pub(crate) fn fuzzylite(
    text: &str,
    format: Format,
    names: &[String],
    rows: &[Vec<f64>],
) -> Vec<Vec<f64>> {
    static RUN: std::sync::atomic::AtomicUsize = std::sync::atomic::AtomicUsize::new(0);
    let tmp = std::env::temp_dir().join(format!(
        "spacearm-fuzzylite-{}-{}",
        std::process::id(),
        RUN.fetch_add(1, std::sync::atomic::Ordering::Relaxed)
    ));
    std::fs::create_dir_all(&tmp).unwrap();
    let mut fld = names.join(" ") + "\n";
    for r in rows {
        let cells: Vec<String> = r.iter().map(|x| format!("{x:?}")).collect();
        fld += &(cells.join(" ") + "\n");
    }
    let (inputs, system, out) = (
        tmp.join("in.fld"),
        tmp.join(format!("s.{format}")),
        tmp.join("out.fld"),
    );
    std::fs::write(&inputs, fld).unwrap();
    std::fs::write(&system, text).unwrap();
    let run = std::process::Command::new("fuzzylite")
        .args(["-i", system.to_str().unwrap(), "-if", format.as_str()])
        .args(["-of", "fld", "-d", inputs.to_str().unwrap()])
        .args(["-o", out.to_str().unwrap(), "-decimals", "12"])
        .output()
        .unwrap();
    assert!(
        run.status.success(),
        "{}",
        String::from_utf8_lossy(&run.stderr)
    );
    let table = std::fs::read_to_string(&out).unwrap();
    std::fs::remove_dir_all(&tmp).ok();
    table
        .lines()
        .skip(1)
        .filter(|l| !l.trim().is_empty())
        .map(|l| l.split_whitespace().map(|t| t.parse().unwrap()).collect())
        .collect()
}

/// Whether Debian's `fuzzylite` CLI runs here; without it the checks against fuzzylite skip,
/// loudly, unless `SPACEARM_REQUIRE_FUZZYLITE` is set (CI sets it), when they fail.
pub(crate) fn has_fuzzylite() -> bool {
    if std::process::Command::new("fuzzylite").output().is_err() {
        assert!(
            std::env::var_os("SPACEARM_REQUIRE_FUZZYLITE").is_none(),
            "SPACEARM_REQUIRE_FUZZYLITE is set but `fuzzylite` does not run (apt-get install fuzzylite)"
        );
        eprintln!("SKIPPED: `fuzzylite` is not installed (apt-get install fuzzylite)");
        return false;
    }
    true
}

/// fuzzylite's answers for `doc`, as given and as this crate writes it in FLL and FCL,
/// against the engine at the document's options, rows evaluated in order on one workspace.
pub(crate) fn check_against_fuzzylite(original: &str, rows: &[Vec<f64>], limit: f64) {
    if !has_fuzzylite() {
        return;
    }
    let doc: Document = parse_fll(original).unwrap();
    let names: Vec<String> = doc.system.inputs.iter().map(|v| v.name.clone()).collect();
    let n_in = names.len();
    let engine = Engine::new(&doc.system, doc.options()).unwrap();
    // FCL carries no resolution: fuzzylite's FCL reader takes its default, 100.
    let mut fcl_options = EngineOptions {
        resolution: Resolution::Midpoint(100),
        ..doc.options()
    };
    for o in &mut fcl_options.output_options {
        o.resolution = None;
    }
    let fcl_engine = Engine::new(&doc.system, fcl_options).unwrap();
    let mut texts = vec![
        (original.to_string(), Format::Fll),
        (write(&doc, Format::Fll).unwrap(), Format::Fll),
    ];
    // FCL has no lock-range for outputs: such systems are checked in FLL only.
    match write(&doc, Format::Fcl) {
        Ok(fcl) => texts.push((fcl, Format::Fcl)),
        Err(e) => assert!(e.to_string().contains("lock-range"), "{e}"),
    }
    for (text, format) in texts {
        let table = fuzzylite(&text, format, &names, rows);
        let engine = if format == Format::Fcl {
            &fcl_engine
        } else {
            &engine
        };
        assert_eq!(table.len(), rows.len());
        let mut ws = engine.workspace();
        // fuzzylite's CLI evaluates the rows in order on one engine, which remembers.
        let mut state = engine.state();
        let mut y = vec![0.0; engine.num_outputs()];
        let mut worst: f64 = 0.0;
        for (x, row) in rows.iter().zip(&table) {
            let ev = engine
                .evaluate_with(x, &mut y, &mut ws, &mut state)
                .unwrap();
            for (k, want) in row[n_in..].iter().enumerate() {
                if want.is_nan() {
                    assert!(ev.fallback_outputs().contains(k), "{format} at {x:?}");
                } else {
                    worst = worst.max((y[k] - want).abs());
                }
            }
        }
        eprintln!(
            "{} as {format}: largest difference {worst:.1e}",
            doc.system.name
        );
        assert!(worst <= limit, "{format}: {worst:e}");
    }
}

#[test]
fn chained_system_matches_fuzzylite_itself() {
    let rows: Vec<Vec<f64>> = (0..=40).map(|i| vec![f64::from(i) / 40.0]).collect();
    check_against_fuzzylite(CHAINED, &rows, 1e-12);
}

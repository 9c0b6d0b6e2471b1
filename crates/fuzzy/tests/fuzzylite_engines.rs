//! fuzzylite's Tsukamoto and hybrid engines and its lock-previous and lock-range outputs:
//! closed forms, round trips through FLL and FCL, .fis refusing them, and fuzzylite's own
//! CLI on the same files (skipped, loudly, without it).

use spacearm_fuzzy::{
    Document, Engine, EngineOptions, Format, FuzzyError, MembershipFunction, Resolution, parse,
    parse_fll, write,
};

use crate::fuzzylite_state::check_against_fuzzylite;

/// x ∈ [0, 1]; A = Ramp 0 1 (μ = x), B = Ramp 1 0 (μ = 1 − x). Five Tsukamoto outputs.
const TSUKAMOTO: &str = "Engine: tsukamoto_forms
InputVariable: x
  enabled: true
  range: 0.000 1.000
  lock-range: false
  term: A Ramp 0.000 1.000
  term: B Ramp 1.000 0.000
OutputVariable: r
  enabled: true
  range: 0.000 1.000
  lock-range: false
  aggregation: none
  defuzzifier: WeightedAverage Tsukamoto
  default: nan
  lock-previous: false
  term: up Ramp 0.200 0.900
  term: down Ramp 0.800 0.100
OutputVariable: s
  enabled: true
  range: -2.000 3.000
  lock-range: false
  aggregation: none
  defuzzifier: WeightedAverage Automatic
  default: nan
  lock-previous: false
  term: p Sigmoid 0.500 10.000
OutputVariable: ss
  enabled: true
  range: 0.000 1.000
  lock-range: false
  aggregation: none
  defuzzifier: WeightedAverage Tsukamoto
  default: nan
  lock-previous: false
  term: p SShape 0.200 0.800
OutputVariable: zs
  enabled: true
  range: 0.000 1.000
  lock-range: false
  aggregation: none
  defuzzifier: WeightedAverage Tsukamoto
  default: nan
  lock-previous: false
  term: p ZShape 0.200 0.800
OutputVariable: cc
  enabled: true
  range: 0.000 1.000
  lock-range: false
  aggregation: none
  defuzzifier: WeightedAverage Tsukamoto
  default: nan
  lock-previous: false
  term: p Concave 0.400 0.600
RuleBlock: rules
  enabled: true
  conjunction: none
  disjunction: none
  implication: none
  activation: General
  rule: if x is A then r is up and s is p and ss is p and zs is p and cc is p
  rule: if x is B then r is down
";

fn close(a: f64, b: f64, tol: f64, what: &str) {
    assert!((a - b).abs() <= tol, "{what}: {a} vs {b}");
}

/// Each Tsukamoto value is the x at which its term reaches the firing strength (a round
/// trip through the term itself), as far as fuzzylite 6 computes it so (see
/// `src/tsukamoto.rs`): r = x (0.2 + 0.7x) + (1 − x)(0.8 − 0.7(1 − x)) = 0.1 + 0.8x.
#[test]
fn tsukamoto_values_are_the_inverse_of_their_terms() {
    let doc = parse_fll(TSUKAMOTO).unwrap();
    let engine = Engine::new(&doc.system, doc.options()).unwrap();
    let sig = MembershipFunction::from_matlab("sigmf", &[10.0, 0.5], "s", "p").unwrap();
    let smf = MembershipFunction::from_matlab("smf", &[0.2, 0.8], "ss", "p").unwrap();
    let zmf = MembershipFunction::from_matlab("zmf", &[0.2, 0.8], "zs", "p").unwrap();
    for i in 1..40 {
        let x = f64::from(i) / 40.0;
        let (y, ev) = engine.evaluate_once(&[x]).unwrap();
        assert!(ev.fallback_outputs().is_empty());
        close(y[0], 0.1 + 0.8 * x, 1e-15, "Ramp");
        close(sig.eval(y[1]), x, 1e-14, "Sigmoid");
        close(y[1], 0.5 - (1.0 / x - 1.0).ln() / 10.0, 1e-15, "Sigmoid");
        if x <= 0.5 {
            close(smf.eval(y[2]), x, 1e-14, "SShape");
            close(y[2], 0.2 + 0.6 * (x / 2.0).sqrt(), 1e-15, "SShape");
        }
        if x >= 0.5 {
            close(zmf.eval(y[3]), x, 1e-14, "ZShape");
        }
        close(y[4], x.min(0.6), 1e-15, "Concave");
    }
    // At x = 1 the sigmoid's inverse is infinite: the end of the range it rises to.
    let (y, _) = engine.evaluate_once(&[1.0]).unwrap();
    assert_eq!(y[1], 3.0);
    // At x = 0 no rule concludes on s: it falls back, reported.
    let (_, ev) = engine.evaluate_once(&[0.0]).unwrap();
    assert!(ev.no_rule_fired.contains(1) && !ev.no_rule_fired.contains(0));
}

/// A Mamdani output m and a Takagi-Sugeno output t in one engine. t = 0.2 x + 0.9 (1 − x):
/// rule 3 concludes on m only and does not enter t's average (MATLAB's Sugeno would count
/// it). m: two clipped triangles symmetric about their peaks, centroid exact.
const HYBRID: &str = "Engine: hybrid
InputVariable: x
  enabled: true
  range: 0.000 1.000
  lock-range: false
  term: A Ramp 0.000 1.000
  term: B Ramp 1.000 0.000
OutputVariable: m
  enabled: true
  range: 0.000 1.000
  lock-range: false
  aggregation: Maximum
  defuzzifier: Centroid 1000
  default: nan
  lock-previous: false
  term: lo Triangle 0.000 0.250 0.500
  term: hi Triangle 0.500 0.750 1.000
OutputVariable: t
  enabled: true
  range: 0.000 1.000
  lock-range: false
  aggregation: none
  defuzzifier: WeightedAverage TakagiSugeno
  default: nan
  lock-previous: false
  term: c1 Constant 0.200
  term: c2 Constant 0.900
RuleBlock: mamdani
  enabled: true
  conjunction: none
  disjunction: none
  implication: Minimum
  activation: General
  rule: if x is A then m is lo
  rule: if x is B then m is hi
RuleBlock: takagiSugeno
  enabled: true
  conjunction: none
  disjunction: none
  implication: none
  activation: General
  rule: if x is A then t is c1
  rule: if x is B then t is c2
";

#[test]
fn hybrid_outputs_are_each_defuzzified_their_own_way() {
    let doc = parse_fll(HYBRID).unwrap();
    let options = EngineOptions {
        resolution: Resolution::Exact,
        ..doc.options()
    };
    let engine = Engine::new(&doc.system, options).unwrap();
    let clipped = |h: f64| 0.5 * h * (2.0 - h) / 2.0;
    for i in 1..20 {
        let x = f64::from(i) / 20.0;
        let (y, ev) = engine.evaluate_once(&[x]).unwrap();
        assert!(ev.fallback_outputs().is_empty());
        let (al, ah) = (clipped(x), clipped(1.0 - x));
        close(y[0], (al * 0.25 + ah * 0.75) / (al + ah), 1e-14, "m");
        close(y[1], 0.2 * x + 0.9 * (1.0 - x), 1e-15, "t");
    }
}

/// y = x (Linear 1 0), kept when nothing fires (A is 0 up to x = 0.5); z = 2x − 1 clamped
/// to [0, 0.5], default 2 (clamped too).
const LOCKS: &str = "Engine: locks
InputVariable: x
  enabled: true
  range: 0.000 1.000
  lock-range: false
  term: A Ramp 0.500 1.000
OutputVariable: y
  enabled: true
  range: 0.000 1.000
  lock-range: false
  aggregation: none
  defuzzifier: WeightedAverage TakagiSugeno
  default: nan
  lock-previous: true
  term: f Linear 1.000 0.000
OutputVariable: z
  enabled: true
  range: 0.000 0.500
  lock-range: true
  aggregation: none
  defuzzifier: WeightedAverage TakagiSugeno
  default: 2.000
  lock-previous: false
  term: g Linear 2.000 -1.000
RuleBlock: rules
  enabled: true
  conjunction: none
  disjunction: none
  implication: none
  activation: General
  rule: if x is A then y is f and z is g
";

#[test]
fn lock_previous_keeps_the_last_value_in_the_callers_state() {
    let doc = parse_fll(LOCKS).unwrap();
    let engine = Engine::new(&doc.system, doc.options()).unwrap();
    let mut ws = engine.workspace();
    let mut state = engine.state();
    let mut y = [0.0; 2];
    let mut step = |x: f64, state: &mut spacearm_fuzzy::State| {
        let ev = engine.evaluate_with(&[x], &mut y, &mut ws, state).unwrap();
        (y, ev)
    };
    // Nothing kept yet: y falls back to its default (the middle of the range for nan).
    let (v, ev) = step(0.2, &mut state);
    assert_eq!(v, [0.5, 0.5]);
    assert!(ev.fallback_outputs().contains(0) && ev.kept_previous.is_empty());
    let (v, ev) = step(0.7, &mut state);
    close(v[0], 0.7, 1e-15, "y");
    close(v[1], 0.4, 1e-15, "z");
    assert!(ev.fallback_outputs().is_empty());
    assert_eq!(state.previous(0), Some(v[0]));
    // Nothing fires: y keeps 0.7 (not a fallback: reported as kept), z its clamped default.
    let (w, ev) = step(0.3, &mut state);
    assert_eq!(w[0], v[0]);
    assert_eq!(w[1], 0.5);
    assert!(ev.kept_previous.contains(0) && ev.no_rule_fired.contains(0));
    assert!(!ev.fallback_outputs().contains(0) && ev.fallback_outputs().contains(1));
    // z = 2(0.9) − 1 = 0.8, clamped to 0.5; y follows x again.
    let (v, _) = step(0.9, &mut state);
    assert_eq!(v, [0.9, 0.5]);
    assert_eq!(step(0.1, &mut state).0[0], 0.9);
    // The engine itself keeps nothing: without a state, or after a reset, y falls back.
    let (v, ev) = engine.evaluate_once(&[0.1]).unwrap();
    assert!(v[0] == 0.5 && ev.fallback_outputs().contains(0));
    state.reset();
    assert_eq!(state.previous(0), None);
    assert_eq!(step(0.1, &mut state).0[0], 0.5);
    // A state is made for one engine (of as many outputs).
    let other = parse_fll(TSUKAMOTO).unwrap();
    let other = Engine::new(&other.system, other.options()).unwrap();
    let err = engine
        .evaluate_with(&[0.1], &mut y, &mut ws, &mut other.state())
        .unwrap_err();
    assert!(err.to_string().contains("state"), "{err}");
}

/// Each system reads back from the FLL and FCL this crate writes into the same document
/// (FCL: but for the resolution, which it does not carry, and lock-range, which it cannot
/// express), and .fis refuses what MATLAB has no word for.
#[test]
fn engines_round_trip_and_fis_refuses_them() {
    for (text, fis_words) in [
        (TSUKAMOTO, "a Tsukamoto output"),
        (HYBRID, "a hybrid engine"),
        (LOCKS, "lock-previous"),
    ] {
        let doc = parse_fll(text).unwrap();
        let back = parse(&write(&doc, Format::Fll).unwrap(), Format::Fll).unwrap();
        assert_eq!(back.system, doc.system);
        assert_eq!(
            back.output_options, doc.output_options,
            "{}",
            doc.system.name
        );
        // The writers give fuzzylite the engine's default (the middle of the range for nan).
        for k in 0..doc.system.outputs.len() {
            let effective = Engine::new(&back.system, back.options()).unwrap();
            let original = Engine::new(&doc.system, doc.options()).unwrap();
            assert_eq!(effective.output_default(k), original.output_default(k));
        }
        match write(&doc, Format::Fcl) {
            Ok(fcl) => {
                let back = parse(&fcl, Format::Fcl).unwrap();
                assert_eq!(back.system.outputs, doc.system.outputs);
                assert_eq!(back.system.rules, doc.system.rules);
                let strip = |d: &Document| {
                    let mut o = d.options().output_options;
                    o.iter_mut().for_each(|o| o.resolution = None);
                    o.retain(|o| *o != Default::default());
                    o
                };
                assert_eq!(strip(&back), strip(&doc), "{}", doc.system.name);
            }
            Err(e) => assert!(e.to_string().contains("lock-range on output 'z'"), "{e}"),
        }
        let err = write(&doc, Format::Fis).unwrap_err();
        assert!(matches!(err, FuzzyError::Inexpressible { .. }), "{err}");
        assert!(err.to_string().contains(fis_words), "{err}");
    }
    // lock-range alone is refused by .fis as well.
    let doc = parse_fll(&LOCKS.replace("lock-previous: true", "lock-previous: false")).unwrap();
    let err = write(&doc, Format::Fis).unwrap_err();
    assert!(err.to_string().contains("lock-range"), "{err}");
}

#[test]
fn a_tsukamoto_output_of_a_term_that_is_not_monotonic_is_refused_with_its_line() {
    let text = TSUKAMOTO.replace(
        "term: p Concave 0.400 0.600",
        "term: p Triangle 0.000 0.500 1.000",
    );
    let err = parse_fll(&text).unwrap_err();
    let line = text.lines().position(|l| l.contains("p Triangle")).unwrap() + 1;
    assert_eq!(err.line(), Some(line), "{err}");
    assert!(
        err.to_string().contains("Triangle in a Tsukamoto output"),
        "{err}"
    );
    // Built in code, the engine refuses it too.
    let mut doc = parse_fll(TSUKAMOTO).unwrap();
    doc.system.outputs[4].terms[0] = spacearm_fuzzy::Term::new("p", "trimf", vec![0.0, 0.5, 1.0]);
    let err = Engine::new(&doc.system, doc.options()).unwrap_err();
    assert!(err.to_string().contains("Tsukamoto"), "{err}");
}

/// fuzzylite's CLI on the same systems, as given and as written in FLL and FCL; its rows
/// are evaluated in order, so lock-previous is checked on a sequence that keeps values.
#[test]
fn engines_match_fuzzylite_itself() {
    let rows: Vec<Vec<f64>> = (0..=40).map(|i| vec![f64::from(i) / 40.0]).collect();
    check_against_fuzzylite(TSUKAMOTO, &rows, 1e-12);
    check_against_fuzzylite(HYBRID, &rows, 1e-12);
    let mut zigzag = rows.clone();
    zigzag.extend(rows.iter().rev().step_by(3).cloned());
    zigzag.extend((0..20).map(|i| vec![if i % 2 == 0 { 0.9 } else { 0.2 }]));
    check_against_fuzzylite(LOCKS, &zigzag, 1e-12);
    // Without lock-range, FCL carries it all (lock-previous as `DEFAULT := nan | NC`).
    let unranged = LOCKS.replace("lock-range: true", "lock-range: false");
    check_against_fuzzylite(&unranged, &zigzag, 1e-12);
}

/// A Takagi-Sugeno system whose rules each conclude on one output: fuzzylite averages each
/// output over its own rules (y = 0.8, z = 0.6 wherever their rule fires), MATLAB over every
/// rule (y = 0.8x). Read from FLL or FCL it evaluates fuzzylite's way; a .fis refuses it.
const PARTIAL: &str = "Engine: partial
InputVariable: x
  enabled: true
  range: 0.000 1.000
  lock-range: false
  term: A Ramp 0.000 1.000
  term: B Ramp 1.000 0.000
OutputVariable: y
  enabled: true
  range: 0.000 1.000
  lock-range: false
  aggregation: none
  defuzzifier: WeightedAverage TakagiSugeno
  default: nan
  lock-previous: false
  term: c Constant 0.800
OutputVariable: z
  enabled: true
  range: 0.000 1.000
  lock-range: false
  aggregation: none
  defuzzifier: WeightedAverage TakagiSugeno
  default: nan
  lock-previous: false
  term: c Constant 0.600
RuleBlock: rules
  enabled: true
  conjunction: none
  disjunction: none
  implication: none
  activation: General
  rule: if x is A then y is c
  rule: if x is B then z is c
";

#[test]
fn takagi_sugeno_outputs_average_over_their_own_rules() {
    let doc = parse_fll(PARTIAL).unwrap();
    for format in [Format::Fll, Format::Fcl] {
        let back = parse(&write(&doc, format).unwrap(), format).unwrap();
        assert_eq!(back.output_options, doc.output_options, "{format}");
        let engine = Engine::new(&back.system, back.options()).unwrap();
        for x in [0.25, 0.5, 0.9] {
            let (y, ev) = engine.evaluate_once(&[x]).unwrap();
            assert!(ev.fallback_outputs().is_empty());
            assert_eq!(y, vec![0.8, 0.6], "{format} at {x}");
        }
    }
    // MATLAB's reading of the same rules (as a .fis gives them) averages over both.
    let matlab = Engine::new(&doc.system, EngineOptions::default()).unwrap();
    let (y, _) = matlab.evaluate_once(&[0.25]).unwrap();
    close(y[0], 0.8 * 0.25, 1e-15, "MATLAB's y");
    let err = write(&doc, Format::Fis).unwrap_err();
    assert!(
        err.to_string()
            .contains("averaged over the rules that conclude on it"),
        "{err}"
    );
    let rows: Vec<Vec<f64>> = (0..=20).map(|i| vec![f64::from(i) / 20.0]).collect();
    check_against_fuzzylite(PARTIAL, &rows, 1e-12);
}

/// Two Mamdani outputs defuzzified apart (Centroid beside MeanOfMaximum, SmallestOfMaximum,
/// LargestOfMaximum): each has its own defuzzifier, as in fuzzylite. (Not Bisector: under
/// `midpoint:N` the engine's bisector is MATLAB's rule on fuzzylite's grid, which differs
/// from fuzzylite's own by up to 1.7e-3 here; see docs/fuzzy.md.)
#[test]
fn mamdani_outputs_may_each_have_their_own_defuzzifier() {
    for other in [
        "MeanOfMaximum 200",
        "SmallestOfMaximum 500",
        "LargestOfMaximum 100",
    ] {
        let text = HYBRID
            .replace(
                "term: c1 Constant 0.200\n  term: c2 Constant 0.900",
                "term: c1 Triangle 0.000 0.200 0.400\n  term: c2 Triangle 0.300 0.900 1.000",
            )
            .replace("aggregation: none", "aggregation: Maximum")
            .replace("WeightedAverage TakagiSugeno", other)
            .replace("implication: none", "implication: Minimum");
        let doc = parse_fll(&text).unwrap();
        assert_eq!(doc.system.defuzz_method, "centroid");
        assert!(doc.output_options[1].defuzzifier.is_some(), "{other}");
        let err = write(&doc, Format::Fis).unwrap_err();
        assert!(
            err.to_string().contains("output 't' defuzzified by"),
            "{err}"
        );
        // Off x = 1/2, where both terms are clipped at the same height (there fuzzylite's mean
        // of maxima is the middle of the first and last maximizing points, MATLAB's — this
        // engine's — the mean of all of them), and off the x that put a plateau's edge on a
        // sample point, where fuzzylite's 10⁻⁶ tolerance counts the sample in (golden-ratio
        // points).
        let rows: Vec<Vec<f64>> = (1..40)
            .map(|i| vec![(f64::from(i) * 0.618_033_988_749_895) % 1.0])
            .filter(|x| (x[0] - 0.5).abs() > 0.01)
            .collect();
        check_against_fuzzylite(&text, &rows, 1e-12);
    }
}

/// fuzzylite's Function terms on Takagi-Sugeno outputs: f a formula of the inputs, g one of
/// the output f before it and of x (the firing strength), h a constant concluded by a rule
/// of only `any` (it always fires).
const FUNCTIONS: &str = "Engine: functions
InputVariable: u
  enabled: true
  range: 0.000 2.000
  lock-range: false
  term: A Ramp 0.000 2.000
InputVariable: v
  enabled: true
  range: -1.000 1.000
  lock-range: false
  term: B Ramp -1.000 1.000
OutputVariable: f
  enabled: true
  range: -10.000 10.000
  lock-range: false
  aggregation: none
  defuzzifier: WeightedAverage TakagiSugeno
  default: nan
  lock-previous: false
  term: f1 Function u^2 - 3*u % 2 + max(u, 0.25) * fabs(v) / (1 + exp(0 - v))
OutputVariable: g
  enabled: true
  range: -10.000 10.000
  lock-range: false
  aggregation: none
  defuzzifier: WeightedAverage TakagiSugeno
  default: nan
  lock-previous: false
  term: g1 Function f * 2 + x
OutputVariable: h
  enabled: true
  range: 0.000 2.000
  lock-range: false
  aggregation: none
  defuzzifier: WeightedAverage TakagiSugeno
  default: nan
  lock-previous: false
  term: c Constant 1.500
RuleBlock: rules
  enabled: true
  conjunction: none
  disjunction: none
  implication: none
  activation: General
  rule: if u is A then f is f1 and g is g1
  rule: if u is any then h is c
";

#[test]
fn function_terms_evaluate_their_formulas() {
    let doc = parse_fll(FUNCTIONS).unwrap();
    let engine = Engine::new(&doc.system, doc.options()).unwrap();
    for i in 1..=8 {
        for j in 0..=4 {
            let (u, v) = (f64::from(i) / 4.0, f64::from(j) / 2.0 - 1.0);
            let (y, ev) = engine.evaluate_once(&[u, v]).unwrap();
            assert!(ev.fallback_outputs().is_empty(), "{u} {v}");
            let f = u * u - (3.0 * u) % 2.0 + u.max(0.25) * v.abs() / (1.0 + (-v).exp());
            close(y[0], f, 1e-14, "f");
            close(y[1], 2.0 * f + u / 2.0, 1e-14, "g");
            assert_eq!(y[2], 1.5);
        }
    }
    // u = 0: A does not fire, f and g fall back (g would read f's NaN); h's rule still fires.
    let (y, ev) = engine.evaluate_once(&[0.0, 0.5]).unwrap();
    assert!(ev.no_rule_fired.contains(0) && ev.no_rule_fired.contains(1));
    assert_eq!(y[2], 1.5);
    // Both formats carry them; a .fis cannot.
    for format in [Format::Fll, Format::Fcl] {
        let back = parse(&write(&doc, format).unwrap(), format).unwrap();
        assert_eq!(back.system.outputs, doc.system.outputs, "{format}");
        assert_eq!(back.system.rules, doc.system.rules, "{format}");
    }
    let err = write(&doc, Format::Fis).unwrap_err();
    assert!(matches!(err, FuzzyError::Inexpressible { .. }), "{err}");
    // With every rule concluding on every output, what .fis lacks is the Function itself.
    let mut all = doc.clone();
    all.output_options.clear();
    for r in &mut all.system.rules {
        r.consequents = vec![1, 1, 1];
    }
    let err = write(&all, Format::Fis).unwrap_err();
    assert!(err.to_string().contains("fuzzylite's function"), "{err}");
    let rows: Vec<Vec<f64>> = (0..=8)
        .flat_map(|i| (0..=4).map(move |j| vec![f64::from(i) / 4.0, f64::from(j) / 2.0 - 1.0]))
        .collect();
    check_against_fuzzylite(FUNCTIONS, &rows, 1e-11);
}

/// A formula's NaN (here 0/0 at u = 0 when A fires) is reported, the default held.
#[test]
fn a_formulas_nan_is_reported_as_undefined() {
    let text = FUNCTIONS
        .replace("term: A Ramp 0.000 2.000", "term: A Ramp 2.000 0.000")
        .replace(
            "u^2 - 3*u % 2 + max(u, 0.25) * fabs(v) / (1 + exp(0 - v))",
            "sin(u) / u",
        );
    let doc = parse_fll(&text).unwrap();
    let engine = Engine::new(&doc.system, doc.options()).unwrap();
    let (y, ev) = engine.evaluate_once(&[0.0, 0.0]).unwrap();
    assert!(ev.undefined.contains(0) && ev.fallback_outputs().contains(0));
    assert_eq!(y[0], 0.0, "the middle of f's range");
    // g reads f's NaN (as fuzzylite's f would be): undefined too.
    assert!(ev.undefined.contains(1));
    let (y, ev) = engine.evaluate_once(&[0.5, 0.0]).unwrap();
    assert!(ev.fallback_outputs().is_empty());
    close(y[0], 0.5f64.sin() / 0.5, 1e-15, "sin(u)/u");
}

#[test]
fn bad_formulas_are_refused_with_their_line() {
    let line = FUNCTIONS
        .lines()
        .position(|l| l.contains("term: g1"))
        .unwrap()
        + 1;
    for (formula, words) in [
        ("f * (2 + x", "at character 11: expected ')'"),
        ("f * 2 +", "at character 8: expected a number, a name"),
        (
            "h * 2",
            "it reads 'h': an output defuzzified at or after this one",
        ),
        (
            "q + 1",
            "it reads 'q': no input, output or constant of that name",
        ),
        ("sinh(f, 2)", "'sinh' takes one argument"),
        (
            "f $ 2",
            "at character 3: expected a number, a name, an operator",
        ),
    ] {
        let text = FUNCTIONS.replace("f * 2 + x", formula);
        let err = parse_fll(&text).unwrap_err();
        assert_eq!(err.line(), Some(line), "{formula}: {err}");
        assert!(err.to_string().contains(words), "{formula}: {err}");
    }
    // On an input, a Function is a membership function of x only.
    let text = FUNCTIONS.replace("term: A Ramp 0.000 2.000", "term: A Function u / 2");
    let doc = parse_fll(&text).unwrap();
    let err = Engine::new(&doc.system, doc.options()).unwrap_err();
    assert!(
        err.to_string()
            .contains("may read only its variable's value x"),
        "{err}"
    );
}

/// Per-output defuzzifiers that do not fit the output are refused by `Engine::new`.
#[test]
fn an_output_defuzzifier_must_fit_its_terms() {
    use spacearm_fuzzy::{Defuzzifier, OutputOptions, Term};
    let doc = parse_fll(HYBRID).unwrap();
    // A Takagi-Sugeno output with a fuzzy term among its constants.
    let mut mixed = doc.clone();
    mixed.system.outputs[1].terms[1] = Term::new("c2", "trimf", vec![0.0, 0.5, 1.0]);
    let err = Engine::new(&mixed.system, mixed.options()).unwrap_err();
    assert!(err.to_string().contains("a Takagi-Sugeno output"), "{err}");
    // Centroid on a Sugeno system's output.
    let partial = parse_fll(PARTIAL).unwrap();
    let mut options = partial.options();
    options.output_options = vec![
        OutputOptions {
            defuzzifier: Some(Defuzzifier::Centroid),
            ..Default::default()
        };
        2
    ];
    let err = Engine::new(&partial.system, options).unwrap_err();
    assert!(err.to_string().contains("for a Sugeno system"), "{err}");
}

/// An output whose rules fire but whose set has zero area is fuzzylite's NaN, not kept by
/// lock-previous (nor remembered): only an output no rule concluded on keeps its value.
#[test]
fn lock_previous_does_not_keep_over_an_empty_set() {
    let text = "Engine: empty
InputVariable: x
  enabled: true
  range: 0.000 1.000
  lock-range: false
  term: A Ramp 0.500 1.000
  term: B Ramp 0.500 0.000
OutputVariable: y
  enabled: true
  range: 0.000 1.000
  lock-range: false
  aggregation: Maximum
  defuzzifier: Centroid 100
  default: 0.300
  lock-previous: true
  term: n Triangle 0.200 0.500 0.800
  term: z Triangle 0.501 0.501 0.501
RuleBlock: rules
  enabled: true
  conjunction: none
  disjunction: none
  implication: Minimum
  activation: General
  rule: if x is A then y is n
  rule: if x is B then y is z
";
    let doc = parse_fll(text).unwrap();
    let engine = Engine::new(&doc.system, doc.options()).unwrap();
    let (mut ws, mut state, mut y) = (engine.workspace(), engine.state(), [0.0]);
    let mut step = |x: f64| {
        engine
            .evaluate_with(&[x], &mut y, &mut ws, &mut state)
            .map(|ev| (y[0], ev))
    };
    let (v, _) = step(0.7).unwrap();
    close(v, 0.5, 1e-12, "the symmetric triangle's centroid");
    let (v, ev) = step(0.2).unwrap();
    assert!(ev.empty_output_set.contains(0) && ev.kept_previous.is_empty());
    assert_eq!(v, 0.3, "the default");
    let (v, ev) = step(0.5).unwrap();
    assert!(ev.kept_previous.contains(0));
    close(v, 0.5, 1e-12, "kept from x = 0.7");
    let rows: Vec<Vec<f64>> = [0.7, 0.2, 0.5, 0.1, 0.9, 0.5]
        .iter()
        .map(|&x| vec![x])
        .collect();
    check_against_fuzzylite(text, &rows, 1e-12);
}

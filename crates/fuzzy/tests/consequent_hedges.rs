//! fuzzylite's hedges in consequents (`then y is very A`): they act on the rule's firing
//! strength for that output, and fuzzylite 6 hedges the strength in place, so a conclusion's
//! hedges carry over to the conclusions written after it. Checked against weighted averages
//! worked out by hand, through FLL and FCL and back, and refused by the .fis writer.

use spacearm_fuzzy::{Engine, Format, FuzzyError, Hedge, Resolution, Rule, parse, write};

/// x in [0, 1] with `lo` = 1 − x and `hi` = x; outputs y and z with constants 0 and 10.
fn sugeno(rules: &str) -> String {
    let out = |name: &str| {
        format!(
            "OutputVariable: {name}
  range: 0.000 10.000
  lock-range: false
  aggregation: none
  defuzzifier: WeightedAverage TakagiSugeno
  default: nan
  term: zero Constant 0.000
  term: ten Constant 10.000
"
        )
    };
    format!(
        "Engine: hedged
InputVariable: x
  range: 0.000 1.000
  lock-range: false
  term: lo Ramp 1 0
  term: hi Ramp 0 1
{}{}RuleBlock:
  conjunction: Minimum
  disjunction: Maximum
  implication: none
  activation: General
{rules}",
        out("y"),
        out("z")
    )
}

fn eval(text: &str, x: f64) -> Vec<f64> {
    let doc = parse(text, Format::Fll).unwrap();
    let e = Engine::new(&doc.system, doc.options()).unwrap();
    e.evaluate_once(&[x]).unwrap().0
}

/// The weighted average of 0 (weight a) and 10 (weight b).
fn avg(a: f64, b: f64) -> f64 {
    10.0 * b / (a + b)
}

#[test]
fn hedges_act_on_the_firing_strength_of_their_output() {
    let text = sugeno(
        "  rule: if x is lo then y is zero and z is zero
  rule: if x is hi then z is ten and y is very ten
",
    );
    for x in [0.2, 0.5, 0.7] {
        let y = eval(&text, x);
        assert!((y[0] - avg(1.0 - x, x * x)).abs() < 1e-14, "{x}: {y:?}");
        assert!((y[1] - avg(1.0 - x, x)).abs() < 1e-14, "{x}: {y:?}");
    }
}

#[test]
fn hedges_carry_over_to_the_conclusions_after_them() {
    // z is written first, so its `somewhat` also reaches y; `not` is 1 − strength.
    let text = sugeno(
        "  rule: if x is lo then y is zero and z is zero
  rule: if x is hi then z is somewhat ten and y is not ten
",
    );
    let doc = parse(&text, Format::Fll).unwrap();
    assert_eq!(
        doc.system.rules[1].consequent_hedges,
        vec![vec![Hedge::Somewhat, Hedge::Not], vec![Hedge::Somewhat]]
    );
    for x in [0.2, 0.5, 0.7] {
        let y = eval(&text, x);
        assert!(
            (y[0] - avg(1.0 - x, 1.0 - x.sqrt())).abs() < 1e-14,
            "{x}: {y:?}"
        );
        assert!((y[1] - avg(1.0 - x, x.sqrt())).abs() < 1e-14, "{x}: {y:?}");
    }
}

#[test]
fn mamdani_hedges_clip_at_the_hedged_strength() {
    // One rule, a triangle clipped at x² instead of x: the same as a rule firing at x².
    let sys = |rule: &str| {
        format!(
            "Engine: m
InputVariable: x
  range: 0.000 1.000
  lock-range: false
  term: hi Ramp 0 1
  term: sq Discrete 0 0 0.25 0.0625 0.5 0.25 0.75 0.5625 1 1
OutputVariable: y
  range: 0.000 1.000
  lock-range: false
  aggregation: Maximum
  defuzzifier: Centroid 100
  default: nan
  term: t Triangle 0 1 1
RuleBlock:
  conjunction: Minimum
  implication: Minimum
  activation: General
  rule: {rule}
"
        )
    };
    let hedged = sys("if x is hi then y is very t");
    let squared = sys("if x is sq then y is t");
    for x in [0.25, 0.5, 0.75] {
        for resolution in [Resolution::Exact, Resolution::Midpoint(100)] {
            let run = |text: &str| {
                let doc = parse(text, Format::Fll).unwrap();
                let o = spacearm_fuzzy::EngineOptions {
                    resolution,
                    ..doc.options()
                };
                Engine::new(&doc.system, o)
                    .unwrap()
                    .evaluate_once(&[x])
                    .unwrap()
                    .0
            };
            assert_eq!(run(&hedged), run(&squared), "{x} {resolution}");
        }
    }
}

#[test]
fn fll_and_fcl_round_trips_keep_the_hedges_and_the_answers() {
    let text = sugeno(
        "  rule: if x is lo then y is zero and z is very zero
  rule: if x is hi then z is somewhat ten and y is not extremely ten with 0.5
",
    );
    let doc = parse(&text, Format::Fll).unwrap();
    let fll = write(&doc, Format::Fll).unwrap();
    assert!(
        fll.contains("then z is somewhat ten and y is not extremely ten"),
        "{fll}"
    );
    let fcl = write(&doc, Format::Fcl).unwrap();
    let back = parse(
        &write(&parse(&fcl, Format::Fcl).unwrap(), Format::Fll).unwrap(),
        Format::Fll,
    )
    .unwrap();
    assert_eq!(back.system.rules, doc.system.rules);
    assert_eq!(
        parse(&fll, Format::Fll).unwrap().system.rules,
        doc.system.rules
    );
    for k in 0..=10 {
        let x = k as f64 / 10.0;
        assert_eq!(eval(&text, x), eval(&write(&back, Format::Fll).unwrap(), x));
    }
}

#[test]
fn what_fuzzylite_cannot_say_is_refused() {
    let text = sugeno("  rule: if x is hi then y is very ten and z is ten\n");
    let mut doc = parse(&text, Format::Fll).unwrap();
    let err = write(&doc, Format::Fis).unwrap_err();
    assert!(matches!(err, FuzzyError::Inexpressible { .. }), "{err}");
    // Lists that no written order produces: y very, z somewhat.
    doc.system.rules[0].consequent_hedges = vec![vec![Hedge::Very], vec![Hedge::Somewhat]];
    let err = write(&doc, Format::Fll).unwrap_err();
    assert!(err.to_string().contains("in place"), "{err}");
    // A list per output or none.
    doc.system.rules[0] = Rule {
        consequent_hedges: vec![vec![Hedge::Very]],
        ..doc.system.rules[0].clone()
    };
    let err = Engine::new(&doc.system, doc.options()).unwrap_err();
    assert!(err.to_string().contains("consequent hedge list"), "{err}");
    // `any` in a conclusion names its line.
    let text = sugeno("  rule: if x is hi then y is any ten\n");
    let err = parse(&text, Format::Fll).unwrap_err();
    assert!(err.to_string().contains("'any' in a consequent"), "{err}");
    assert_eq!(err.line(), Some(text.lines().count()), "{err}");
}

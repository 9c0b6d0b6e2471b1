//! fuzzylite's activation methods (`activation: First 2 0.3`, …) and the firing threshold,
//! against weighted averages worked out by hand; `tests/fuzzylite.rs` runs every method
//! through fuzzylite's CLI as well.

use spacearm_fuzzy::{
    Activation, Comparison, Engine, EngineOptions, FUZZYLITE_FIRING_THRESHOLD, Format, parse, write,
};

/// One input whose term `a` is x itself, one rule per weight, rule i concluding the constant i:
/// at x the strengths are w_i · x and the output the weighted average of 0, 1, 2, ….
fn system(activation: &str, weights: &[f64]) -> String {
    let terms: String = (0..weights.len())
        .map(|i| format!("  term: c{i} Constant {i}\n"))
        .collect();
    let rules: String = weights
        .iter()
        .enumerate()
        .map(|(i, w)| format!("  rule: if x is a then y is c{i} with {w}\n"))
        .collect();
    format!(
        "Engine: act
InputVariable: x
  range: 0.000 1.000
  lock-range: true
  term: a Ramp 0 1
OutputVariable: y
  range: 0.000 10.000
  aggregation: none
  defuzzifier: WeightedAverage TakagiSugeno
  default: nan
{terms}RuleBlock:
  conjunction: Minimum
  implication: none
  activation: {activation}
{rules}"
    )
}

fn run(text: &str, x: f64, firing_threshold: f64) -> f64 {
    let doc = parse(text, Format::Fll).unwrap();
    let options = EngineOptions {
        firing_threshold,
        ..doc.options()
    };
    let (y, _) = Engine::new(&doc.system, options)
        .unwrap()
        .evaluate_once(&[x])
        .unwrap();
    y[0]
}

#[test]
fn each_method_fires_the_rules_it_names() {
    // At x = 1/2 the strengths are 0.45, 0.25, 0.35, 0.15.
    let w = [0.9, 0.5, 0.7, 0.3];
    let general = (0.25 + 2.0 * 0.35 + 3.0 * 0.15) / 1.2;
    for (activation, want) in [
        ("General", general),
        ("Proportional", general),
        // Strengths >= 0.3: rules 1 and 3.
        ("First 2 0.3", 2.0 * 0.35 / 0.8),
        ("First 1 0", 0.0),
        // From the end, strengths >= 0.2: rules 3 and 2.
        ("Last 2 0.2", (2.0 * 0.35 + 0.25) / 0.6),
        ("Last 1 0", 3.0),
        ("Highest 2", 2.0 * 0.35 / 0.8),
        ("Highest 1", 0.0),
        ("Lowest 2", (0.25 + 3.0 * 0.15) / 0.4),
        ("Lowest 1", 3.0),
        ("Threshold < 0.3", (0.25 + 3.0 * 0.15) / 0.4),
        ("Threshold >= 0.35", 2.0 * 0.35 / 0.8),
        ("Threshold == 0.25", 1.0),
    ] {
        let y = run(&system(activation, &w), 0.5, 0.0);
        assert!((y - want).abs() < 1e-14, "{activation}: {y} vs {want}");
    }
}

#[test]
fn ties_go_to_the_earlier_rule() {
    for (activation, weights, want) in [
        ("Highest 1", [0.5, 0.5, 0.2], 0.0),
        ("Highest 2", [0.2, 0.5, 0.5], 1.5),
        ("Lowest 1", [0.5, 0.2, 0.2], 1.0),
    ] {
        let y = run(&system(activation, &weights), 0.5, 0.0);
        assert!((y - want).abs() < 1e-14, "{activation}: {y}");
    }
}

#[test]
fn the_firing_threshold_drops_weak_rules_and_proportional_applies_it_to_quotients() {
    // Strengths 2e-6 and 5e-7 at x = 1.
    let text = system("General", &[2e-6, 5e-7]);
    assert!((run(&text, 1.0, 0.0) - 0.2).abs() < 1e-12);
    assert_eq!(run(&text, 1.0, FUZZYLITE_FIRING_THRESHOLD), 0.0);
    // Proportional: quotients 0.8 and 0.2, both above the threshold.
    let text = system("Proportional", &[2e-6, 5e-7]);
    assert!((run(&text, 1.0, FUZZYLITE_FIRING_THRESHOLD) - 0.2).abs() < 1e-12);
    // A threshold outside [0, 1] is refused.
    let doc = parse(&text, Format::Fll).unwrap();
    for bad in [-0.1, 1.5, f64::NAN] {
        let o = EngineOptions {
            firing_threshold: bad,
            ..doc.options()
        };
        assert!(Engine::new(&doc.system, o).is_err(), "{bad}");
    }
}

#[test]
fn fll_carries_the_method_and_the_other_formats_refuse_it() {
    let text = system("Threshold != 0.25", &[0.9, 0.5]);
    let doc = parse(&text, Format::Fll).unwrap();
    assert_eq!(
        doc.system.activation,
        Activation::Threshold {
            comparison: Comparison::NotEqual,
            value: 0.25
        }
    );
    let back = parse(&write(&doc, Format::Fll).unwrap(), Format::Fll).unwrap();
    assert_eq!(back.system, doc.system);
    for format in [Format::Fis, Format::Fcl] {
        let err = write(&doc, format).unwrap_err().to_string();
        assert!(err.contains("activation Threshold != 0.25"), "{err}");
    }
    // A code-built system with a threshold that is not a number is refused by the engine.
    let mut s = doc.system.clone();
    s.activation = Activation::First {
        rules: 1,
        threshold: f64::NAN,
    };
    assert!(Engine::new(&s, doc.options()).is_err());
}

#[test]
fn a_malformed_activation_names_its_line() {
    for bad in [
        "Highest",
        "First 2",
        "Threshold ~ 1",
        "Most 1",
        "Highest -1",
    ] {
        let text = system(bad, &[0.9]);
        let err = parse(&text, Format::Fll).unwrap_err();
        let line = text
            .lines()
            .position(|l| l.contains("activation:"))
            .unwrap()
            + 1;
        assert_eq!(err.line(), Some(line), "{bad}: {err}");
        let msg = err.to_string();
        assert!(
            msg.contains("First [N T]") || msg.contains("not '"),
            "{bad}: {msg}"
        );
    }
}

#[test]
fn several_rule_blocks_are_merged_only_under_general() {
    let text = system("Highest 1", &[0.9, 0.5]);
    let two = format!(
        "{text}RuleBlock:\n  conjunction: Minimum\n  implication: none\n  activation: Highest 1\n  rule: if x is a then y is c1\n"
    );
    let err = parse(&two, Format::Fll).unwrap_err();
    assert!(err.to_string().contains("several rule blocks"), "{err}");
    assert!(err.line().is_some(), "{err}");
    let general = two.replace("Highest 1", "General");
    assert_eq!(parse(&general, Format::Fll).unwrap().system.rules.len(), 3);
}

/// What the engine does not reproduce is refused, not evaluated another way: an activation
/// method in a chained system (fuzzylite activates rule by rule while chained premises read
/// the degrees), and a hedged conclusion on a hybrid engine's Takagi-Sugeno output.
#[test]
fn activation_in_chained_systems_and_hedges_on_weighted_outputs_are_refused() {
    let data = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/data/fuzzylite");
    let read = |name: &str| std::fs::read_to_string(data.join(name)).unwrap();
    let build = |text: &str| {
        let doc = parse(text, Format::Fll).unwrap();
        Engine::new(&doc.system, doc.options()).map(|_| ())
    };
    let chained = read("mamdani/SimpleDimmerChained.fll");
    assert!(build(&chained).is_ok());
    let err = build(&chained.replace("activation: General", "activation: Highest 2"))
        .unwrap_err()
        .to_string();
    assert!(err.contains("chained system"), "{err}");
    let tipper = read("hybrid/tipper.fll");
    assert!(build(&tipper).is_ok());
    let hedged = tipper.replace("then tsTip is average", "then tsTip is very average");
    let err = build(&hedged).unwrap_err().to_string();
    assert!(
        err.contains("hedged conclusion") && err.contains("tsTip"),
        "{err}"
    );
}

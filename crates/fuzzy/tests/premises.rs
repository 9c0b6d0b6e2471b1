//! fuzzylite's general premises (`Rule::premise`: `and` and `or` mixed, a variable named
//! twice, `any` in an `or`) and its maxima (`Maxima::Fuzzylite`): closed forms of the
//! degrees and of the maximal sets, round trips through FLL and FCL, refusals, and
//! fuzzylite's own CLI on the same system.

use proptest::prelude::*;
use spacearm_fuzzy::{
    Document, Engine, EngineOptions, Format, FuzzyError, Maxima, PremiseStep, Resolution, parse,
    parse_fll, write,
};

use crate::fuzzylite_state::check_against_fuzzylite;

/// Three inputs whose terms are ramps (`hi` = x, `lo` = 1 − x on [0, 1]), so a premise's
/// degree is a polynomial of the inputs; product and algebraic sum tell every grouping apart.
/// Output `y` tests the precedence, `z` the maxima: its two rules always fire at 0.5, so its
/// set has two plateaus of equal height, the first over [0.05, 0.35] and the second over
/// [0.65, 0.95].
const PREMISES: &str = "Engine: premises
InputVariable: a
  enabled: true
  range: 0.000 1.000
  lock-range: false
  term: lo Ramp 1.000 0.000
  term: hi Ramp 0.000 1.000
InputVariable: b
  enabled: true
  range: 0.000 1.000
  lock-range: false
  term: lo Ramp 1.000 0.000
  term: hi Ramp 0.000 1.000
InputVariable: c
  enabled: true
  range: 0.000 1.000
  lock-range: false
  term: lo Ramp 1.000 0.000
  term: hi Ramp 0.000 1.000
OutputVariable: y
  enabled: true
  range: 0.000 1.000
  lock-range: false
  aggregation: Maximum
  defuzzifier: Centroid 100
  default: nan
  lock-previous: false
  term: low Triangle 0.000 0.250 0.500
  term: mid Triangle 0.250 0.500 0.750
  term: high Triangle 0.500 0.750 1.000
OutputVariable: z
  enabled: true
  range: 0.000 1.000
  lock-range: false
  aggregation: Maximum
  defuzzifier: MeanOfMaximum 100
  default: nan
  lock-previous: false
  term: left Trapezoid 0.000 0.100 0.300 0.400
  term: right Trapezoid 0.600 0.700 0.900 1.000
RuleBlock: 
  enabled: true
  conjunction: AlgebraicProduct
  disjunction: AlgebraicSum
  implication: Minimum
  activation: General
  rule: if a is hi or b is hi and c is lo then y is high
  rule: if (a is lo or b is lo) and c is hi then y is low
  rule: if a is hi or a is lo and b is very hi then y is mid
  rule: if c is any or b is hi then z is left with 0.5
  rule: if a is hi or c is any then z is right with 0.5
";

fn probor(p: f64, q: f64) -> f64 {
    p + q - p * q
}

fn doc() -> Document {
    parse_fll(PREMISES).unwrap()
}

fn strengths(engine: &Engine, x: &[f64]) -> Vec<f64> {
    let mut ws = engine.workspace();
    let mut y = vec![0.0; engine.num_outputs()];
    engine.evaluate(x, &mut y, &mut ws).unwrap();
    ws.firing_strengths().to_vec()
}

proptest! {
    /// `and` binds tighter than `or`, parentheses group, a variable may be named twice and
    /// `any` is 1: each rule's strength is its closed form.
    #[test]
    fn strengths_are_the_premises_closed_forms(a in 0.0..=1.0f64, b in 0.0..=1.0f64, c in 0.0..=1.0f64) {
        let d = doc();
        let engine = Engine::new(&d.system, d.options()).unwrap();
        let w = strengths(&engine, &[a, b, c]);
        let want = [
            probor(a, b * (1.0 - c)),
            probor(1.0 - a, 1.0 - b) * c,
            probor(a, (1.0 - a) * b * b),
            0.5,
            0.5,
        ];
        for (r, (got, want)) in w.iter().zip(want).enumerate() {
            prop_assert!((got - want).abs() <= 1e-15, "rule {}: {} against {}", r + 1, got, want);
        }
    }
}

#[test]
fn general_premises_are_kept_as_trees() {
    let d = doc();
    let [first, second, third] = [0, 1, 2].map(|r| &d.system.rules[r].premise);
    let is = |variable: usize, term: i32| PremiseStep::Is {
        variable,
        term,
        hedges: Vec::new(),
    };
    assert_eq!(
        first,
        &vec![
            is(0, 2),
            is(1, 2),
            is(2, 1),
            PremiseStep::And,
            PremiseStep::Or
        ]
    );
    assert_eq!(
        second,
        &vec![
            is(0, 1),
            is(1, 1),
            PremiseStep::Or,
            is(2, 2),
            PremiseStep::And
        ]
    );
    assert_eq!(third.iter().filter(|s| **s == PremiseStep::Or).count(), 1);
    // A flat premise stays in MATLAB's index form.
    let flat = parse_fll(&PREMISES.replace(
        "if a is hi or b is hi and c is lo",
        "if a is hi and b is hi and c is lo",
    ))
    .unwrap();
    assert!(flat.system.rules[0].premise.is_empty());
    assert_eq!(flat.system.rules[0].antecedents, vec![2, 2, 1]);
}

/// Written with the parentheses its shape needs, and none it does not: FLL → FCL → FLL
/// gives back the same trees, and the same strengths.
#[test]
fn trees_round_trip_through_fll_and_fcl() {
    let d = doc();
    let fll = write(&d, Format::Fll).unwrap();
    assert!(fll.contains("rule: if a is hi or b is hi and c is lo then y is high"));
    assert!(fll.contains("rule: if (a is lo or b is lo) and c is hi then y is low"));
    let fcl = parse(&fll, Format::Fll)
        .and_then(|d| write(&d, Format::Fcl))
        .unwrap();
    let back = parse(&fcl, Format::Fcl)
        .and_then(|d| write(&d, Format::Fll))
        .and_then(|t| parse(&t, Format::Fll))
        .unwrap();
    assert_eq!(back.system.rules, d.system.rules);
    // What groups against the precedence keeps its parentheses, nothing else does; a flat
    // AND or OR, however grouped, is MATLAB's index form.
    for (text, parens) in [
        ("if a is hi and (b is hi or c is lo)", true),
        ("if (a is hi or b is hi) and c is lo", true),
        ("if (a is hi and b is hi) or c is lo", false),
        ("if a is hi or (b is hi or c is hi and a is lo)", true),
        ("if a is hi or (b is hi or c is lo)", false),
    ] {
        let d = parse_fll(&PREMISES.replace("if a is hi or b is hi and c is lo", text)).unwrap();
        let written = write(&d, Format::Fll).unwrap();
        let rule = written
            .lines()
            .find(|l| l.contains("then y is high"))
            .unwrap();
        assert_eq!(rule.contains('('), parens, "{text}: {rule}");
        let again = parse(&written, Format::Fll).unwrap();
        assert_eq!(again.system.rules[0], d.system.rules[0], "{text}");
    }
}

/// The rules of `PREMISES` replaced by one flat rule, every output by `defuzz`.
fn flat(defuzz: &str) -> String {
    let text = PREMISES
        .replace("Centroid 100", &format!("{defuzz} 100"))
        .replace("MeanOfMaximum 100", &format!("{defuzz} 100"));
    let rules = text.find("  rule:").unwrap();
    text[..rules].to_string() + "  rule: if a is hi then y is high and z is left\n"
}

#[test]
fn a_fis_cannot_carry_a_general_premise_nor_fuzzylites_mom() {
    let err = write(&doc(), Format::Fis).unwrap_err();
    assert!(matches!(err, FuzzyError::Inexpressible { .. }), "{err}");
    assert!(
        err.to_string().contains("rule 1: a premise that mixes"),
        "{err}"
    );
    // Without the trees, a mom read from FLL is still fuzzylite 6's, which MATLAB's is not.
    let d = parse_fll(&flat("MeanOfMaximum")).unwrap();
    let err = write(&d, Format::Fis).unwrap_err();
    assert!(err.to_string().contains("mom on output 'y'"), "{err}");
    // som on outputs that do not reach below 0 means the same to both.
    let d = parse_fll(&flat("SmallestOfMaximum")).unwrap();
    let fis = write(&d, Format::Fis).unwrap();
    assert!(fis.contains("DefuzzMethod='som'"), "{fis}");
    let d = parse_fll(&flat("SmallestOfMaximum").replace(
        "range: 0.000 1.000\n  lock-range: false\n  aggregation",
        "range: -1.000 1.000\n  lock-range: false\n  aggregation",
    ))
    .unwrap();
    let err = write(&d, Format::Fis).unwrap_err();
    assert!(err.to_string().contains("by magnitude"), "{err}");
}

#[test]
fn malformed_trees_built_in_code_are_refused() {
    let d = doc();
    let is = PremiseStep::Is {
        variable: 0,
        term: 1,
        hedges: Vec::new(),
    };
    for (steps, words) in [
        (
            vec![is.clone(), PremiseStep::And],
            "an operator without two operands",
        ),
        (vec![is.clone(), is.clone()], "leaves 2 degrees"),
        (
            vec![PremiseStep::Is {
                variable: 9,
                term: 1,
                hedges: Vec::new(),
            }],
            "variable slot 9",
        ),
        (vec![is.clone(); 140], "more than 132 degrees"),
        (
            vec![PremiseStep::Is {
                variable: 0,
                term: 3,
                hedges: Vec::new(),
            }],
            "term",
        ),
    ] {
        let mut s = d.system.clone();
        s.rules[0].premise = steps;
        let err = Engine::new(&s, d.options()).unwrap_err();
        assert!(err.to_string().contains(words), "{words}: {err}");
        assert!(err.to_string().starts_with("rule 1"), "{err}");
    }
}

/// z's set: two plateaus at 0.5, over [0.05, 0.35] and [0.65, 0.95]. fuzzylite 6 takes the
/// first (mom its middle, 0.2; som 0.05; lom 0.95), MATLAB every one (mom 0.5).
#[test]
fn maxima_by_each_definition_closed_forms() {
    let d = doc();
    let x = [0.3, 0.6, 0.2];
    for (defuzz, fuzzylite, matlab) in [("mom", 0.2, 0.5), ("som", 0.05, 0.05), ("lom", 0.95, 0.95)]
    {
        let mut s = d.system.clone();
        s.defuzz_method = defuzz.into();
        for o in [0, 1] {
            s.outputs[o].range = [0.0, 1.0];
        }
        let mut options = d.options();
        for o in &mut options.output_options {
            o.defuzzifier = None;
            o.resolution = None;
        }
        for (maxima, want) in [(Maxima::Fuzzylite, fuzzylite), (Maxima::Matlab, matlab)] {
            for resolution in [
                Resolution::Exact,
                Resolution::Midpoint(1000),
                Resolution::Midpoint(100),
            ] {
                let o = EngineOptions {
                    maxima,
                    resolution,
                    ..options.clone()
                };
                let e = Engine::new(&s, o).unwrap();
                let z = e.evaluate_once(&x).unwrap().0[1];
                // Sampled, the edges are within half a cell (0.005 at N = 100).
                let tol = match resolution {
                    Resolution::Midpoint(n) => 0.5 / n as f64 + 1e-12,
                    _ => 1e-12,
                };
                assert!(
                    (z - want).abs() <= tol,
                    "{defuzz} {maxima} {resolution}: {z} against {want}"
                );
            }
        }
    }
}

/// som and lom on a range reaching below 0: fuzzylite 6 picks by position, MATLAB by
/// magnitude. The maximal set [-0.8, -0.2] gives som -0.8 and lom -0.2 by position, -0.2 and
/// -0.8 by magnitude.
#[test]
fn som_and_lom_by_position_or_by_magnitude() {
    let text = PREMISES
        .replace(
            "term: left Trapezoid 0.000 0.100 0.300 0.400",
            "term: left Trapezoid -1.000 -0.800 -0.200 0.000",
        )
        .replace(
            "term: right Trapezoid 0.600 0.700 0.900 1.000",
            "term: right Triangle 0.500 0.600 0.700",
        )
        .replace(
            "if a is hi or c is any then z is right with 0.5",
            "if a is hi and c is lo then z is right with 0.01",
        )
        .replace(
            "OutputVariable: z\n  enabled: true\n  range: 0.000 1.000",
            "OutputVariable: z\n  enabled: true\n  range: -1.000 1.000",
        )
        .replace(
            "rule: if c is any or b is hi then z is left with 0.5",
            "rule: if c is any or b is hi then z is left",
        );
    let d = parse_fll(&text).unwrap();
    let x = [0.0, 0.5, 0.5];
    for (defuzz, by_position, by_magnitude) in [
        ("SmallestOfMaximum", -0.8, -0.2),
        ("LargestOfMaximum", -0.2, -0.8),
    ] {
        let d = parse_fll(&text.replace("MeanOfMaximum 100", &format!("{defuzz} 100"))).unwrap();
        for (maxima, want) in [
            (Maxima::Fuzzylite, by_position),
            (Maxima::Matlab, by_magnitude),
        ] {
            let o = EngineOptions {
                maxima,
                resolution: Resolution::Exact,
                ..d.options()
            };
            let e = Engine::new(&d.system, o).unwrap();
            let z = e.evaluate_once(&x).unwrap().0[1];
            assert!((z - want).abs() <= 1e-12, "{defuzz} {maxima}: {z}");
        }
        // Read from FLL, it is fuzzylite's and goes back to FLL as it came.
        let back = parse_fll(&write(&d, Format::Fll).unwrap()).unwrap();
        assert_eq!(back.system, d.system);
    }
    assert!(d.options().maxima == Maxima::Fuzzylite);
}

/// fuzzylite itself reads the system, as given and as written in FLL and FCL, and gives
/// the engine's answers at the inputs of a 6 × 6 × 6 grid.
#[test]
fn general_premises_match_fuzzylite_itself() {
    let mut rows = Vec::new();
    for i in 0..6 {
        for j in 0..6 {
            for k in 0..6 {
                rows.push(vec![i as f64 / 5.0, j as f64 / 5.0, k as f64 / 5.0]);
            }
        }
    }
    check_against_fuzzylite(PREMISES, &rows, 1e-12);
}

/// A chained premise reads what earlier rules gave the output's term through their
/// conclusions' hedges: `then y is very high` gives `high` the degree a², not a.
const HEDGED_CHAIN: &str = "Engine: hedged_chain
InputVariable: a
  enabled: true
  range: 0.000 1.000
  lock-range: false
  term: hi Ramp 0.000 1.000
OutputVariable: y
  enabled: true
  range: 0.000 1.000
  lock-range: false
  aggregation: Maximum
  defuzzifier: Centroid 100
  default: nan
  lock-previous: false
  term: high Triangle 0.000 0.500 1.000
OutputVariable: z
  enabled: true
  range: 0.000 1.000
  lock-range: false
  aggregation: Maximum
  defuzzifier: Centroid 100
  default: nan
  lock-previous: false
  term: left Triangle 0.000 0.250 0.500
  term: right Triangle 0.500 0.750 1.000
RuleBlock: 
  enabled: true
  conjunction: Minimum
  disjunction: Maximum
  implication: Minimum
  activation: General
  rule: if a is hi then y is very high
  rule: if y is high then z is left
  rule: if y is not high then z is right with 0.9
";

#[test]
fn chained_premises_read_the_hedged_conclusions() {
    let d = parse_fll(HEDGED_CHAIN).unwrap();
    let engine = Engine::new(&d.system, d.options()).unwrap();
    for a in [0.1, 0.3, 0.5, 0.8, 1.0] {
        let w = strengths(&engine, &[a]);
        let want = [a, a * a, 0.9 * (1.0 - a * a)];
        for (got, want) in w.iter().zip(want) {
            assert!((got - want).abs() <= 1e-15, "a = {a}: {w:?}");
        }
    }
    let rows: Vec<Vec<f64>> = (0..=20).map(|i| vec![f64::from(i) / 20.0]).collect();
    check_against_fuzzylite(HEDGED_CHAIN, &rows, 1e-12);
}

/// The deepest premise the readers take (64 levels of parentheses, each holding an `or`
/// whose right side is an `and`) evaluates: with a = b = c = ½ under product and algebraic
/// sum, each level maps its inner degree d to a ⊕ (b · d).
#[test]
fn the_deepest_premise_the_readers_take_evaluates() {
    let mut premise = String::from("c is hi");
    for _ in 0..64 {
        premise = format!("a is hi or b is hi and ({premise})");
    }
    let text = PREMISES.replace(
        "if a is hi or b is hi and c is lo",
        &format!("if {premise}"),
    );
    let d = parse_fll(&text).unwrap();
    let engine = Engine::new(&d.system, d.options()).unwrap();
    let w = strengths(&engine, &[0.5, 0.5, 0.5]);
    let mut want = 0.5;
    for _ in 0..64 {
        want = probor(0.5, 0.5 * want);
    }
    assert!((w[0] - want).abs() <= 1e-15, "{} against {want}", w[0]);
    // One level more is refused by the reader, naming the limit.
    let deeper = PREMISES.replace(
        "if a is hi or b is hi and c is lo",
        &format!("if a is hi and ({premise})"),
    );
    let err = parse_fll(&deeper).unwrap_err();
    assert!(err.to_string().contains("64 nested parentheses"), "{err}");
}

/// fuzzylite compares degrees within 10⁻⁶ as equal, and so does `Maxima::Fuzzylite` when it
/// samples: z's second plateau 5·10⁻⁷ above the first is the same height to it, so mom stays
/// the first plateau's middle (0.2), while MATLAB's definition, and the exact maximal set,
/// take the higher one (0.8); 2·10⁻⁶ above, fuzzylite too takes the second.
#[test]
fn sampled_fuzzylite_maxima_compare_within_its_tolerance() {
    let mom = |above: f64, maxima: Maxima, resolution: Resolution| {
        let text = PREMISES.replace(
            "then z is right with 0.5",
            &format!("then z is right with {}", 0.5 + above),
        );
        let d = parse_fll(&text).unwrap();
        let mut o = EngineOptions {
            maxima,
            ..d.options()
        };
        o.output_options[1].resolution = Some(resolution);
        let e = Engine::new(&d.system, o).unwrap();
        e.evaluate_once(&[0.3, 0.6, 0.2]).unwrap().0[1]
    };
    let near = |y: f64, want: f64| (y - want).abs() < 1e-9;
    let sampled = Resolution::Midpoint(100);
    assert!(near(mom(5e-7, Maxima::Fuzzylite, sampled), 0.2));
    assert!(near(mom(5e-7, Maxima::Matlab, sampled), 0.8));
    assert!(near(mom(5e-7, Maxima::Fuzzylite, Resolution::Exact), 0.8));
    assert!(near(mom(2e-6, Maxima::Fuzzylite, sampled), 0.8));
    // And fuzzylite itself says so, on either side of its tolerance.
    for above in [5e-7, 2e-6] {
        let text = PREMISES.replace(
            "then z is right with 0.5",
            &format!("then z is right with {}", 0.5 + above),
        );
        check_against_fuzzylite(&text, &[vec![0.3, 0.6, 0.2], vec![0.9, 0.1, 0.5]], 1e-12);
    }
}

/// A rule that combines with `and` or `or` needs the rule block's norm for it: with the
/// conjunction or disjunction `none` (or missing), fuzzylite cannot evaluate it, and the
/// reader refuses it naming its line rather than supply MATLAB's min or max. A rule of one
/// proposition needs neither.
#[test]
fn a_rule_combining_without_its_norm_is_refused() {
    let and = "'and' in a rule block whose conjunction";
    let or = "'or' in a rule block whose disjunction";
    for (norm, instead, words) in [
        (
            "  conjunction: AlgebraicProduct\n",
            "  conjunction: none\n",
            and,
        ),
        ("  conjunction: AlgebraicProduct\n", "", and),
        ("  disjunction: AlgebraicSum\n", "  disjunction: none\n", or),
        ("  disjunction: AlgebraicSum\n", "", or),
    ] {
        let text = PREMISES.replace(norm, instead);
        let err = parse_fll(&text).unwrap_err();
        assert!(err.to_string().contains(words), "{err}");
        let first_rule = text.lines().position(|l| l.contains("rule:")).unwrap() + 1;
        assert_eq!(err.line(), Some(first_rule), "{err}");
    }
    let single = PREMISES
        .replace("  conjunction: AlgebraicProduct\n", "  conjunction: none\n")
        .replace("  disjunction: AlgebraicSum\n", "  disjunction: none\n");
    let rules = single.find("  rule:").unwrap();
    let single = single[..rules].to_string() + "  rule: if a is hi then y is high\n";
    assert!(parse_fll(&single).is_ok());
}

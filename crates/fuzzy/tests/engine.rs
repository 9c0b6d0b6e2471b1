//! Inference and defuzzification against hand-computed values, MATLAB's documented examples,
//! and a 10^6-cell quadrature of the aggregated set.

use crate::common;

use common::*;
use spacearm_fuzzy::{Engine, EngineOptions, FuzzyError, FuzzySystem, OutOfRange, Resolution};

fn engine(s: &FuzzySystem, resolution: Resolution) -> Engine {
    Engine::new(
        s,
        EngineOptions {
            resolution,
            ..Default::default()
        },
    )
    .unwrap_or_else(|e| panic!("{e}"))
}

fn eval1(e: &Engine, x: &[f64]) -> f64 {
    e.evaluate_once(x).unwrap().0[0]
}

fn with_defuzz(mut s: FuzzySystem, d: &str) -> FuzzySystem {
    s.defuzz_method = d.into();
    s
}

/// trimf [0 1 4] on [0, 4], clipped at 0.5 (the input is 0.5).
fn clipped_triangle() -> FuzzySystem {
    single_rule([0.0, 4.0], vec![term("t", "trimf", &[0.0, 1.0, 4.0])], 1)
}

#[test]
fn exact_clipped_triangle_by_hand() {
    // Pieces: y on [0, .5]; .5 on [.5, 2.5]; (4 - y)/3 on [2.5, 4]. Area 3/2, moment 8/3.
    let s = clipped_triangle();
    let e = engine(&s, Resolution::Exact);
    assert!((eval1(&e, &[0.5]) - 16.0 / 9.0).abs() < 1e-15);
    let b = engine(&with_defuzz(s.clone(), "bisector"), Resolution::Exact);
    assert!((eval1(&b, &[0.5]) - 1.75).abs() < 1e-15);
    for (d, want) in [("mom", 1.5), ("som", 0.5), ("lom", 2.5)] {
        let e = engine(&with_defuzz(s.clone(), d), Resolution::Exact);
        assert!((eval1(&e, &[0.5]) - want).abs() < 1e-15, "{d}");
    }
}

#[test]
fn matlab_grid_by_hand() {
    // matlab:5 on [0, 4]: x = 0 1 2 3 4, clipped values 0 .5 .5 1/3 0.
    let s = clipped_triangle();
    let e = engine(&s, Resolution::Matlab(5));
    assert!((eval1(&e, &[0.5]) - 1.875).abs() < 1e-15);
    for (d, want) in [("bisector", 2.0), ("mom", 1.5), ("som", 1.0), ("lom", 2.0)] {
        let e = engine(&with_defuzz(s.clone(), d), Resolution::Matlab(5));
        assert_eq!(eval1(&e, &[0.5]), want, "{d}");
    }
    // midpoint:4: cells centred at .5 1.5 2.5 3.5, values .5 .5 .5 1/6.
    let e = engine(&s, Resolution::Midpoint(4));
    assert!((eval1(&e, &[0.5]) - 1.7).abs() < 1e-15);
}

#[test]
fn matlab_documented_examples() {
    // defuzz(-10:0.1:10, trapmf(x,[-10 -8 -4 7]), "centroid") is documented as -3.2857.
    let s = single_rule(
        [-10.0, 10.0],
        vec![term("t", "trapmf", &[-10.0, -8.0, -4.0, 7.0])],
        1,
    );
    let y = eval1(&engine(&s, Resolution::Matlab(201)), &[1.0]);
    assert!((y - -3.2857).abs() < 5e-5, "{y}");
    // x = -1:0.5:1, mf = [.1 .8 .8 .8 .1]: MATLAB answers som 0, lom -0.5, mom 0 (by magnitude).
    let a = -1.0 - 0.05 / 0.9; // trapmf foot giving 0.1 at x = -1
    let s = single_rule(
        [-1.0, 1.0],
        vec![term("t", "trapmf", &[a, -0.5, 0.5, -a])],
        1,
    );
    for (d, want) in [("som", 0.0), ("lom", -0.5), ("mom", 0.0)] {
        let e = engine(&with_defuzz(s.clone(), d), Resolution::Matlab(5));
        assert_eq!(eval1(&e, &[0.8]), want, "{d}");
    }
}

#[test]
fn negated_consequent_uses_the_complement_over_the_range() {
    // NOT (1 - y) = y on [0, 1]: centroid 2/3, bisector 1/sqrt(2).
    let s = single_rule([0.0, 1.0], vec![term("t", "trimf", &[0.0, 0.0, 1.0])], -1);
    assert!((eval1(&engine(&s, Resolution::Exact), &[1.0]) - 2.0 / 3.0).abs() < 1e-15);
    let b = engine(&with_defuzz(s, "bisector"), Resolution::Exact);
    assert!((eval1(&b, &[1.0]) - 0.5f64.sqrt()).abs() < 1e-15);
}

fn two_rule_sugeno(weight2: f64) -> FuzzySystem {
    let mut s = FuzzySystem::sugeno("sug");
    s.inputs = vec![input(
        "x",
        [0.0, 10.0],
        vec![
            term("low", "trimf", &[0.0, 0.0, 10.0]),
            term("high", "trimf", &[0.0, 10.0, 10.0]),
        ],
    )];
    s.outputs = vec![output(
        "y",
        [0.0, 10.0],
        vec![
            term("c", "constant", &[2.0]),
            term("l", "linear", &[0.5, 1.0]),
        ],
    )];
    s.rules = vec![
        rule(&[1], &[1], 1.0, false),
        rule(&[2], &[2], weight2, false),
    ];
    s
}

#[test]
fn sugeno_weighted_average_and_sum() {
    // At x = 4: w = .6 and .4, z = 2 and 0.5 * 4 + 1 = 3.
    let e = engine(&two_rule_sugeno(1.0), Resolution::Exact);
    assert!((eval1(&e, &[4.0]) - 2.4).abs() < 1e-15);
    // A weight scales the firing strength: w2 = .2.
    let e = engine(&two_rule_sugeno(0.5), Resolution::Exact);
    assert!((eval1(&e, &[4.0]) - 1.8 / 0.8).abs() < 1e-15);
    let mut s = two_rule_sugeno(0.5);
    s.defuzz_method = "wtsum".into();
    assert!((eval1(&engine(&s, Resolution::Exact), &[4.0]) - 1.8).abs() < 1e-15);
}

#[test]
fn not_and_or_antecedents() {
    let mut s = FuzzySystem::sugeno("ops");
    s.inputs = vec![
        input("a", [0.0, 1.0], vec![term("up", "trimf", &[0.0, 1.0, 1.0])]),
        input("b", [0.0, 1.0], vec![term("up", "trimf", &[0.0, 1.0, 1.0])]),
    ];
    s.outputs = vec![output(
        "y",
        [0.0, 1.0],
        vec![term("one", "constant", &[1.0])],
    )];
    // wtsum of a constant 1 reads the firing strength back.
    s.defuzz_method = "wtsum".into();
    let case = |s: &FuzzySystem, r: spacearm_fuzzy::Rule, x: [f64; 2]| {
        let mut s = s.clone();
        s.rules = vec![r];
        eval1(&engine(&s, Resolution::Exact), &x)
    };
    let x = [0.25, 0.75];
    assert_eq!(case(&s, rule(&[1, 1], &[1], 1.0, false), x), 0.25 * 0.75); // prod
    assert_eq!(case(&s, rule(&[-1, 1], &[1], 1.0, false), x), 0.75 * 0.75); // NOT a
    assert_eq!(case(&s, rule(&[1, 0], &[1], 1.0, false), x), 0.25); // don't care
    assert_eq!(
        case(&s, rule(&[1, 1], &[1], 1.0, true), x),
        0.25 + 0.75 - 0.25 * 0.75
    ); // probor
    assert_eq!(case(&s, rule(&[0, -1], &[1], 1.0, true), x), 0.25); // OR with don't care
    s.and_method = "min".into();
    s.or_method = "max".into();
    assert_eq!(case(&s, rule(&[1, 1], &[1], 1.0, false), x), 0.25);
    assert_eq!(case(&s, rule(&[1, 1], &[1], 0.5, true), x), 0.375);
}

#[test]
fn no_rule_fired_takes_the_default_and_says_so() {
    let mut s = FuzzySystem::mamdani("gap");
    s.inputs = vec![input(
        "x",
        [0.0, 10.0],
        vec![term("low", "trimf", &[0.0, 1.0, 2.0])],
    )];
    s.outputs = vec![output(
        "y",
        [2.0, 6.0],
        vec![term("t", "trimf", &[2.0, 4.0, 6.0])],
    )];
    s.rules = vec![rule(&[1], &[1], 1.0, false)];
    for res in [
        Resolution::Exact,
        Resolution::Matlab(101),
        Resolution::Midpoint(50),
    ] {
        let e = engine(&s, res);
        let (y, ev) = e.evaluate_once(&[5.0]).unwrap();
        assert_eq!(y[0], 4.0, "middle of the range");
        assert!(ev.no_rule_fired.contains(0) && ev.fallback_outputs().len() == 1);
        let e = Engine::new(
            &s,
            EngineOptions {
                resolution: res,
                ..Default::default()
            }
            .with_output_default(0, 2.5),
        )
        .unwrap();
        assert_eq!(e.evaluate_once(&[5.0]).unwrap().0[0], 2.5);
    }
}

#[test]
fn empty_output_set_takes_the_default_and_says_so() {
    // A zero-width consequent has no area: rules fire but nothing can be defuzzified.
    let s = single_rule(
        [0.0, 1.0],
        vec![term("spike", "trimf", &[0.3, 0.3, 0.3])],
        1,
    );
    let (y, ev) = engine(&s, Resolution::Exact).evaluate_once(&[1.0]).unwrap();
    assert_eq!(y[0], 0.5);
    assert!(ev.empty_output_set.contains(0) && ev.no_rule_fired.is_empty());
}

#[test]
fn out_of_range_policies() {
    let s = clipped_triangle(); // input range [0, 1], trimf [0 1 2]
    let clamp = engine(&s, Resolution::Exact);
    let (y, ev) = clamp.evaluate_once(&[1.5]).unwrap();
    assert_eq!(y, clamp.evaluate_once(&[1.0]).unwrap().0);
    assert!(ev.out_of_range_inputs.contains(0));
    let err = Engine::new(
        &s,
        EngineOptions {
            out_of_range: OutOfRange::Error,
            ..Default::default()
        },
    )
    .unwrap();
    assert!(matches!(
        err.evaluate_once(&[1.5]),
        Err(FuzzyError::InputOutOfRange { index: 0, .. })
    ));
    // Unclamped evaluates the MF at 1.5: trimf [0 1 2] gives 0.5, the same as input 0.5.
    let raw = Engine::new(
        &s,
        EngineOptions {
            out_of_range: OutOfRange::Unclamped,
            ..Default::default()
        },
    )
    .unwrap();
    let (y, ev) = raw.evaluate_once(&[1.5]).unwrap();
    assert_eq!(y, raw.evaluate_once(&[0.5]).unwrap().0);
    assert!(ev.out_of_range_inputs.contains(0));
    assert!(matches!(
        clamp.evaluate_once(&[f64::NAN]),
        Err(FuzzyError::NonFiniteInput { index: 0, .. })
    ));
    assert!(matches!(
        clamp.evaluate_once(&[f64::INFINITY]),
        Err(FuzzyError::NonFiniteInput { .. })
    ));
}

#[test]
fn wrong_lengths_and_foreign_workspaces() {
    let e = engine(&clipped_triangle(), Resolution::Exact);
    let mut ws = e.workspace();
    let mut out = [0.0];
    assert!(matches!(
        e.evaluate(&[0.1, 0.2], &mut out, &mut ws),
        Err(FuzzyError::WrongLength { what: "inputs", .. })
    ));
    assert!(matches!(
        e.evaluate(&[0.1], &mut [0.0, 0.0], &mut ws),
        Err(FuzzyError::WrongLength {
            what: "outputs",
            ..
        })
    ));
    let other = engine(&two_rule_sugeno(1.0), Resolution::Exact);
    let mut foreign = other.workspace();
    assert_eq!(
        e.evaluate(&[0.1], &mut out, &mut foreign),
        Err(FuzzyError::WorkspaceMismatch)
    );
    // A clone shares the shape.
    let mut ws2 = e.clone().workspace();
    assert!(e.evaluate(&[0.1], &mut out, &mut ws2).is_ok());
}

#[test]
fn build_time_validation() {
    let base = clipped_triangle();
    let bad = |f: &dyn Fn(&mut FuzzySystem)| {
        let mut s = base.clone();
        f(&mut s);
        Engine::new(&s, EngineOptions::default()).unwrap_err()
    };
    assert!(matches!(
        bad(&|s| s.and_method = "myand".into()),
        FuzzyError::UnknownMethod { kind: "AND", .. }
    ));
    assert!(matches!(
        bad(&|s| s.defuzz_method = "wtaver".into()),
        FuzzyError::UnknownMethod { .. }
    ));
    assert!(matches!(
        bad(&|s| s.aggregation_method = "avg".into()),
        FuzzyError::UnknownMethod { .. }
    ));
    assert!(matches!(
        bad(&|s| s.inputs[0].range = [1.0, 1.0]),
        FuzzyError::InvalidRange { .. }
    ));
    assert!(matches!(
        bad(&|s| s.outputs[0].range = [0.0, f64::INFINITY]),
        FuzzyError::InvalidRange { .. }
    ));
    assert!(matches!(
        bad(&|s| s.rules[0].antecedents = vec![2]),
        FuzzyError::RuleTermIndex {
            rule: 1,
            index: 2,
            ..
        }
    ));
    assert!(matches!(
        bad(&|s| s.rules[0].consequents = vec![-3]),
        FuzzyError::RuleTermIndex { what: "output", .. }
    ));
    assert!(matches!(
        bad(&|s| s.rules[0].antecedents = vec![0]),
        FuzzyError::RuleWithoutPremise { rule: 1 }
    ));
    assert!(matches!(
        bad(&|s| s.rules[0].antecedents = vec![1, 1, 1]),
        FuzzyError::RuleArity { .. }
    ));
    assert!(matches!(
        bad(&|s| s.rules[0].weight = 1.5),
        FuzzyError::RuleWeight { .. }
    ));
    assert!(matches!(
        bad(&|s| s.outputs[0].terms[0].params = vec![0.0, 1.0]),
        FuzzyError::ParameterCount { .. }
    ));
    assert!(matches!(
        bad(&|s| s.outputs[0].terms[0].mf_type = "constant".into()),
        FuzzyError::UnknownMembershipFunction { .. }
    ));
    assert!(matches!(
        bad(&|s| s.inputs.clear()),
        FuzzyError::VariableCount { .. }
    ));
    assert!(matches!(
        bad(&|s| s.inputs[0].name = "a'b\"c".into()),
        FuzzyError::InvalidName { .. }
    ));
    let mut dup = base.clone();
    dup.outputs.push(dup.outputs[0].clone());
    for r in &mut dup.rules {
        r.consequents.push(0);
    }
    assert!(matches!(
        Engine::new(&dup, EngineOptions::default()),
        Err(FuzzyError::DuplicateName { .. })
    ));
    let mut sug = two_rule_sugeno(1.0);
    sug.rules[0].consequents = vec![-1];
    assert!(matches!(
        Engine::new(&sug, EngineOptions::default()),
        Err(FuzzyError::NegatedSugenoConsequent { .. })
    ));
    let opts = EngineOptions {
        resolution: Resolution::Matlab(1),
        ..Default::default()
    };
    assert!(matches!(
        Engine::new(&base, opts),
        Err(FuzzyError::InvalidOption { .. })
    ));
    let opts = EngineOptions::default().with_output_default(3, 0.0);
    assert!(matches!(
        Engine::new(&base, opts),
        Err(FuzzyError::InvalidOption { .. })
    ));
}

#[test]
fn resolution_and_policy_strings() {
    assert_eq!("exact".parse::<Resolution>().unwrap(), Resolution::Exact);
    assert_eq!(
        "matlab".parse::<Resolution>().unwrap(),
        Resolution::Matlab(101)
    );
    assert_eq!(
        "matlab:7".parse::<Resolution>().unwrap(),
        Resolution::Matlab(7)
    );
    assert_eq!(
        "midpoint:1".parse::<Resolution>().unwrap(),
        Resolution::Midpoint(1)
    );
    for bad in [
        "",
        "matlab:1",
        "midpoint:0",
        "midpoint",
        "matlab:x",
        "cubic:5",
    ] {
        assert!(bad.parse::<Resolution>().is_err(), "{bad}");
    }
    for r in [
        Resolution::Exact,
        Resolution::Matlab(33),
        Resolution::Midpoint(9),
    ] {
        assert_eq!(r.to_string().parse::<Resolution>().unwrap(), r);
    }
    assert_eq!(
        "unclamped".parse::<OutOfRange>().unwrap(),
        OutOfRange::Unclamped
    );
    assert!("saturate".parse::<OutOfRange>().is_err());
}

/// Systems whose aggregates exercise every exact path: piecewise-linear under max, sum and
/// probor with min and prod implication, negated consequents, and smooth shapes.
fn mixed_system(out_terms: Vec<spacearm_fuzzy::Term>) -> FuzzySystem {
    let mut s = FuzzySystem::mamdani("mixed");
    s.inputs = vec![
        input(
            "a",
            [0.0, 1.0],
            vec![
                term("lo", "trimf", &[0.0, 0.0, 1.0]),
                term("hi", "trimf", &[0.0, 1.0, 1.0]),
            ],
        ),
        input(
            "b",
            [-1.0, 1.0],
            vec![
                term("lo", "gaussmf", &[0.6, -1.0]),
                term("hi", "gaussmf", &[0.6, 1.0]),
            ],
        ),
    ];
    s.outputs = vec![output("y", [-2.0, 3.0], out_terms)];
    s.rules = vec![
        rule(&[1, 1], &[1], 1.0, false),
        rule(&[2, 0], &[2], 0.7, false),
        rule(&[1, 2], &[3], 1.0, true),
        rule(&[-2, 2], &[-1], 0.4, false),
        rule(&[2, 2], &[3], 0.9, false),
    ];
    s
}

#[test]
fn exact_matches_a_million_cell_quadrature() {
    let linear = vec![
        term("t1", "trimf", &[-2.0, -1.0, 0.5]),
        term("t2", "trapmf", &[-0.5, 0.0, 1.0, 2.5]),
        term("t3", "linsmf", &[1.0, 2.5]),
    ];
    let smooth = vec![
        term("t1", "gaussmf", &[0.7, -0.8]),
        term("t2", "gbellmf", &[0.8, 2.0, 0.6]),
        term("t3", "pimf", &[0.5, 1.5, 2.0, 2.9]),
    ];
    let cases = [("linear", linear), ("smooth", smooth)];
    // One input point per combination keeps the test quick in debug builds.
    let points = [[0.3, 0.2], [0.8, -0.6], [0.55, 0.9]];
    let mut n = 0;
    for (label, terms) in cases {
        for (imp, agg) in [
            ("min", "max"),
            ("prod", "max"),
            ("min", "sum"),
            ("prod", "sum"),
            ("min", "probor"),
            ("prod", "probor"),
        ] {
            n += 1;
            let mut s = mixed_system(terms.clone());
            s.implication_method = imp.into();
            s.aggregation_method = agg.into();
            let centroid = engine(&s, Resolution::Exact);
            let bisector = engine(&with_defuzz(s.clone(), "bisector"), Resolution::Exact);
            let x = points[n % 3];
            let mut ws = centroid.workspace();
            let mut y = [0.0];
            centroid.evaluate(&x, &mut y, &mut ws).unwrap();
            let (rc, rb) = reference_centroid_bisector(
                |v| centroid.aggregate_at(0, v, &ws),
                -2.0,
                3.0,
                1_000_000,
            );
            assert!(
                (y[0] - rc).abs() < 1e-9,
                "{label} {imp}/{agg} {x:?}: centroid {} vs {rc}",
                y[0]
            );
            let b = bisector.evaluate_once(&x).unwrap().0[0];
            assert!(
                (b - rb).abs() < 1e-8,
                "{label} {imp}/{agg} {x:?}: bisector {b} vs {rb}"
            );
        }
    }
}

#[test]
fn exact_maximum_sets() {
    // Two plateaus of equal height (both rules fire at .5): mom is the mean over both,
    // som the point nearest zero, lom the farthest, ties to the smaller x.
    let mut s = FuzzySystem::mamdani("plateaus");
    s.inputs = vec![input(
        "x",
        [0.0, 1.0],
        vec![term("one", "trimf", &[0.0, 1.0, 2.0])],
    )];
    s.outputs = vec![output(
        "y",
        [-4.0, 4.0],
        vec![
            term("l", "trimf", &[-4.0, -3.0, -2.0]),
            term("r", "trimf", &[2.0, 3.0, 4.0]),
        ],
    )];
    s.rules = vec![rule(&[1], &[1], 1.0, false), rule(&[1], &[2], 1.0, false)];
    for res in [Resolution::Exact, Resolution::Matlab(81)] {
        let at = |d: &str| eval1(&engine(&with_defuzz(s.clone(), d), res), &[0.5]);
        assert!(at("mom").abs() < 1e-12, "{res}");
        assert!((at("som") - -2.5).abs() < 1e-12, "{res}");
        assert!((at("lom") - -3.5).abs() < 1e-12, "{res}");
    }
    // A single peak (prod implication): every maximum-based method returns it.
    s.implication_method = "prod".into();
    s.rules.pop();
    for d in ["mom", "som", "lom"] {
        assert!(
            (eval1(
                &engine(&with_defuzz(s.clone(), d), Resolution::Exact),
                &[0.5]
            ) - -3.0)
                .abs()
                < 1e-12,
            "{d}"
        );
    }
    // Smooth shapes go through the numerical path: a clipped Gaussian's plateau is
    // [c - sigma sqrt(2 ln 2), c + sigma sqrt(2 ln 2)] when clipped at one half.
    let s = single_rule([0.0, 7.0], vec![term("g", "gaussmf", &[1.0, 3.0])], 1);
    let half = (2.0 * 2f64.ln()).sqrt();
    for (d, want) in [("mom", 3.0), ("som", 3.0 - half), ("lom", 3.0 + half)] {
        let y = eval1(
            &engine(&with_defuzz(s.clone(), d), Resolution::Exact),
            &[0.5],
        );
        assert!((y - want).abs() < 1e-9, "{d}: {y} vs {want}");
    }
    // When the plateau holds 0, som is 0 (smallest magnitude), as MATLAB defines it.
    let s = single_rule([-3.0, 5.0], vec![term("g", "gaussmf", &[1.0, 1.0])], 1);
    assert_eq!(
        eval1(&engine(&with_defuzz(s, "som"), Resolution::Exact), &[0.5]),
        0.0
    );
}

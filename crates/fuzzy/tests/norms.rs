//! fuzzylite's T-norms and S-norms: closed forms at known points, and the axioms (identity,
//! commutativity, associativity, monotonicity, boundary) on a grid; their use in rules,
//! implication and aggregation through FLL and FCL.

use spacearm_fuzzy::norm::{SNorm, TNorm};
use spacearm_fuzzy::{Engine, EngineOptions, Format, FuzzyError, Resolution, parse, write};

const T: [TNorm; 7] = [
    TNorm::Minimum,
    TNorm::AlgebraicProduct,
    TNorm::BoundedDifference,
    TNorm::DrasticProduct,
    TNorm::EinsteinProduct,
    TNorm::HamacherProduct,
    TNorm::NilpotentMinimum,
];
const S: [SNorm; 8] = [
    SNorm::Maximum,
    SNorm::AlgebraicSum,
    SNorm::BoundedSum,
    SNorm::DrasticSum,
    SNorm::EinsteinSum,
    SNorm::HamacherSum,
    SNorm::NilpotentMaximum,
    SNorm::NormalizedSum,
];

fn grid() -> Vec<f64> {
    (0..=16).map(|i| i as f64 / 16.0).collect()
}

fn close(a: f64, b: f64) -> bool {
    (a - b).abs() <= 1e-15
}

#[test]
fn closed_forms() {
    let (a, b) = (0.5, 0.75);
    let t = |n: TNorm| n.apply(a, b);
    assert_eq!(t(TNorm::BoundedDifference), 0.25);
    assert_eq!(t(TNorm::DrasticProduct), 0.0);
    assert_eq!(TNorm::DrasticProduct.apply(1.0, b), b);
    // ab / (2 − (a + b − ab)) = 0.375 / 1.125.
    assert!(close(t(TNorm::EinsteinProduct), 1.0 / 3.0));
    // ab / (a + b − ab) = 0.375 / 0.875.
    assert!(close(t(TNorm::HamacherProduct), 3.0 / 7.0));
    assert_eq!(TNorm::HamacherProduct.apply(0.0, 0.0), 0.0);
    assert_eq!(t(TNorm::NilpotentMinimum), 0.5);
    assert_eq!(TNorm::NilpotentMinimum.apply(0.5, 0.5), 0.0);
    let s = |n: SNorm| n.apply(a, b);
    assert_eq!(s(SNorm::BoundedSum), 1.0);
    assert_eq!(SNorm::BoundedSum.apply(0.25, 0.5), 0.75);
    assert_eq!(s(SNorm::DrasticSum), 1.0);
    assert_eq!(SNorm::DrasticSum.apply(0.0, b), b);
    // (a + b) / (1 + ab) = 1.25 / 1.375.
    assert!(close(s(SNorm::EinsteinSum), 10.0 / 11.0));
    // (a + b − 2ab) / (1 − ab) = 0.5 / 0.625.
    assert!(close(s(SNorm::HamacherSum), 0.8));
    assert_eq!(SNorm::HamacherSum.apply(1.0, 1.0), 1.0);
    assert_eq!(s(SNorm::NilpotentMaximum), 1.0);
    assert_eq!(SNorm::NilpotentMaximum.apply(0.25, 0.5), 0.5);
    assert_eq!(s(SNorm::NormalizedSum), 1.0);
    assert_eq!(SNorm::NormalizedSum.apply(0.25, 0.5), 0.75);
    assert_eq!(SNorm::UnboundedSum.apply(a, b), 1.25);
}

/// What T- and S-norms share, at (a, b) of the grid `g`: f(a, b) = f(b, a), f(f(a, b), c) =
/// f(a, f(b, c)) for every c of the grid, and f(a, b + 1/16) ≥ f(a, b).
fn commutative_associative_monotone(
    n: &str,
    f: impl Fn(f64, f64) -> f64,
    g: &[f64],
    a: f64,
    b: f64,
) {
    let v = f(a, b);
    assert!(close(v, f(b, a)), "{n}: not commutative at {a}, {b}");
    for &c in g {
        let (l, r) = (f(f(a, b), c), f(a, f(b, c)));
        assert!(
            (l - r).abs() <= 1e-14,
            "{n}: not associative at {a}, {b}, {c}"
        );
    }
    if b < 1.0 {
        let b2 = b + 1.0 / 16.0;
        assert!(f(a, b2) >= v - 1e-15, "{n}: not monotone at {a}, {b}");
    }
}

#[test]
fn t_norm_axioms() {
    let g = grid();
    for n in T {
        for &a in &g {
            assert!(close(n.apply(a, 1.0), a), "{n:?}: T({a}, 1)");
            assert_eq!(n.apply(a, 0.0), 0.0, "{n:?}: T({a}, 0)");
            for &b in &g {
                let v = n.apply(a, b);
                assert!((0.0..=1.0).contains(&v), "{n:?}: T({a}, {b}) = {v}");
                assert!(v <= a.min(b) + 1e-15, "{n:?}: T({a}, {b}) above min");
                commutative_associative_monotone(&format!("{n:?}"), |x, y| n.apply(x, y), &g, a, b);
            }
        }
    }
}

#[test]
fn s_norm_axioms() {
    let g = grid();
    for n in S {
        for &a in &g {
            assert!(close(n.apply(a, 0.0), a), "{n:?}: S({a}, 0)");
            assert!(close(n.apply(a, 1.0), 1.0), "{n:?}: S({a}, 1)");
            for &b in &g {
                let v = n.apply(a, b);
                assert!((0.0..=1.0).contains(&v), "{n:?}: S({a}, {b}) = {v}");
                assert!(v >= a.max(b) - 1e-15, "{n:?}: S({a}, {b}) below max");
                commutative_associative_monotone(&format!("{n:?}"), |x, y| n.apply(x, y), &g, a, b);
            }
        }
    }
    // On [0, 1], NormalizedSum (a + b) / max(1, a + b) is the bounded sum min(1, a + b).
    for &a in &g {
        for &b in &g {
            assert!(close(
                SNorm::NormalizedSum.apply(a, b),
                SNorm::BoundedSum.apply(a, b)
            ));
        }
    }
}

fn system(and: &str, or: &str, imp: &str, agg: &str) -> String {
    format!(
        "Engine: norms
InputVariable: x
  range: 0.000 1.000
  lock-range: true
  term: lo Triangle 0.000 0.000 1.000
  term: hi Triangle 0.000 1.000 1.000
InputVariable: z
  range: 0.000 1.000
  lock-range: true
  term: lo Gaussian 0.200 0.300
  term: hi Gaussian 0.800 0.300
OutputVariable: y
  range: 0.000 1.000
  aggregation: {agg}
  defuzzifier: Centroid 100
  default: nan
  term: a Triangle 0.000 0.250 0.500
  term: b Gaussian 0.700 0.150
RuleBlock:
  conjunction: {and}
  disjunction: {or}
  implication: {imp}
  activation: General
  rule: if x is lo and z is hi then y is a
  rule: if x is hi or z is lo then y is b
  rule: if x is hi and z is hi then y is a
"
    )
}

#[test]
fn norms_read_write_and_evaluate() {
    let cases = [
        (
            "EinsteinProduct",
            "EinsteinSum",
            "EinsteinProduct",
            "EinsteinSum",
        ),
        (
            "HamacherProduct",
            "HamacherSum",
            "HamacherProduct",
            "HamacherSum",
        ),
        ("BoundedDifference", "BoundedSum", "Minimum", "Maximum"),
        ("DrasticProduct", "DrasticSum", "Minimum", "Maximum"),
        (
            "NilpotentMinimum",
            "NilpotentMaximum",
            "AlgebraicProduct",
            "AlgebraicSum",
        ),
        ("Minimum", "NormalizedSum", "Minimum", "Maximum"),
    ];
    for (and, or, imp, agg) in cases {
        let doc =
            parse(&system(and, or, imp, agg), Format::Fll).unwrap_or_else(|e| panic!("{and}: {e}"));
        for f in [Format::Fll, Format::Fcl] {
            let text = write(&doc, f).unwrap();
            let back = parse(&text, f).unwrap_or_else(|e| panic!("{f}: {e}\n{text}"));
            assert_eq!(back.system, doc.system, "{and} through {f}");
        }
        match write(&doc, Format::Fis) {
            Err(e @ FuzzyError::Inexpressible { .. }) => {
                assert!(e.to_string().contains("fuzzylite's"), "{e}");
            }
            other => panic!("{and}: {other:?}"),
        }
        // exact against fine sampling (the smooth norms go through the adaptive quadrature).
        let opts = |r| EngineOptions {
            resolution: r,
            ..doc.options()
        };
        let exact = Engine::new(&doc.system, opts(Resolution::Exact)).unwrap();
        let fine = Engine::new(&doc.system, opts(Resolution::Midpoint(200_000))).unwrap();
        for i in 0..=10 {
            for j in 0..=10 {
                let x = [i as f64 / 10.0, j as f64 / 10.0];
                let (a, _) = exact.evaluate_once(&x).unwrap();
                let (b, _) = fine.evaluate_once(&x).unwrap();
                assert!(
                    (a[0] - b[0]).abs() < 1e-7,
                    "{and}/{imp} at {x:?}: {} vs {}",
                    a[0],
                    b[0]
                );
            }
        }
    }
    // The non-smooth norms in implication or aggregation are sampled only (fuzzylite's CLI
    // checks their answers in tests/fuzzylite.rs): exact integration refuses them, naming
    // the method and what to use instead.
    for (imp, agg) in [
        ("DrasticProduct", "Maximum"),
        ("BoundedDifference", "Maximum"),
        ("NilpotentMinimum", "Maximum"),
        ("Minimum", "BoundedSum"),
        ("Minimum", "DrasticSum"),
        ("Minimum", "NilpotentMaximum"),
        ("Minimum", "NormalizedSum"),
    ] {
        let doc = parse(&system("Minimum", "Maximum", imp, agg), Format::Fll).unwrap();
        assert_eq!(doc.options().resolution, Resolution::Midpoint(100));
        Engine::new(&doc.system, doc.options()).unwrap();
        let exact = EngineOptions {
            resolution: Resolution::Exact,
            ..doc.options()
        };
        let e = Engine::new(&doc.system, exact).unwrap_err().to_string();
        assert!(
            e.contains("exact integration: not supported") && e.contains("midpoint:N"),
            "{e}"
        );
    }
}

#[test]
fn hedges() {
    use spacearm_fuzzy::Hedge;
    let h = |h: Hedge, x: f64| h.apply(x);
    assert_eq!(h(Hedge::Very, 0.5), 0.25);
    assert_eq!(h(Hedge::Somewhat, 0.25), 0.5);
    assert_eq!(h(Hedge::Extremely, 0.25), 0.125);
    assert_eq!(h(Hedge::Extremely, 0.75), 0.875);
    assert_eq!(h(Hedge::Seldom, 0.125), 0.25);
    assert_eq!(h(Hedge::Seldom, 0.875), 0.75);
    assert_eq!(h(Hedge::Not, 0.25), 0.75);
    // Every hedge but NOT keeps 0 and 1, is monotone, and extremely/seldom are inverse.
    for hedge in [
        Hedge::Very,
        Hedge::Somewhat,
        Hedge::Extremely,
        Hedge::Seldom,
    ] {
        assert_eq!(hedge.apply(0.0), 0.0, "{hedge:?}");
        assert_eq!(hedge.apply(1.0), 1.0, "{hedge:?}");
        for i in 0..64 {
            let x = i as f64 / 64.0;
            assert!(
                hedge.apply(x + 1.0 / 64.0) >= hedge.apply(x),
                "{hedge:?} at {x}"
            );
        }
    }
    for i in 0..=64 {
        let x = i as f64 / 64.0;
        assert!((Hedge::Seldom.apply(Hedge::Extremely.apply(x)) - x).abs() < 1e-15);
    }
    // In rules: read, written back the same by FLL and FCL, refused by the .fis writer, and
    // applied from the term outward (`not very` = 1 − μ², `very not` = (1 − μ)²).
    let text = system("Minimum", "Maximum", "Minimum", "Maximum")
        .replace(
            "if x is lo and z is hi",
            "if x is not very lo and z is seldom hi",
        )
        .replace(
            "if x is hi or z is lo",
            "if x is very not hi or z is somewhat extremely lo",
        );
    let doc = parse(&text, Format::Fll).unwrap();
    assert_eq!(doc.system.rules[0].hedges[0], [Hedge::Very, Hedge::Not]);
    assert_eq!(doc.system.rules[1].hedges[0], [Hedge::Not, Hedge::Very]);
    assert_eq!(
        doc.system.rules[1].hedges[1],
        [Hedge::Extremely, Hedge::Somewhat]
    );
    assert!(doc.system.rules[2].hedges.is_empty());
    for f in [Format::Fll, Format::Fcl] {
        let back = parse(&write(&doc, f).unwrap(), f).unwrap();
        assert_eq!(back.system, doc.system, "{f}");
    }
    assert!(matches!(
        write(&doc, Format::Fis),
        Err(FuzzyError::Inexpressible { .. })
    ));
    // A rule with a hedged premise fires as the hedged degree says: with x = 0.5 both terms of
    // x are 0.5, so `not very lo` is 0.75 and `very not hi` 0.25.
    let one = |premise: &str| {
        let t = system("Minimum", "Maximum", "Minimum", "Maximum");
        let t = t
            .lines()
            .filter(|l| !l.trim_start().starts_with("rule:"))
            .collect::<Vec<_>>()
            .join("\n")
            + &format!("\n  rule: if {premise} then y is a\n");
        let doc = parse(&t, Format::Fll).unwrap();
        let engine = Engine::new(&doc.system, doc.options()).unwrap();
        let mut ws = engine.workspace();
        let mut y = [0.0];
        engine.evaluate(&[0.5, 0.5], &mut y, &mut ws).unwrap();
        engine.aggregate_at(0, 0.25, &ws)
    };
    assert_eq!(one("x is not very lo"), 0.75);
    assert_eq!(one("x is very not hi"), 0.25);
    assert_eq!(one("x is very lo"), 0.25);
}

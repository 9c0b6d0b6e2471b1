//! fuzzylite's `Function` term: its expression language against closed forms, its parse
//! errors, its writer, and Function terms in the engine against the shapes they spell out
//! and against fuzzylite's own CLI.

use spacearm_fuzzy::expr::{Slot, parse};
use spacearm_fuzzy::{Engine, EngineOptions, Format, FuzzyError, Resolution};

/// The value of `text` with `x` at index 0 (and pi, e as constants).
fn value(text: &str, x: f64) -> f64 {
    let e = parse(text).unwrap_or_else(|err| panic!("{text}: {err}"));
    let p = e
        .compile(&mut |n| match n {
            "x" => Ok(Slot::Var(0)),
            "pi" => Ok(Slot::Const(std::f64::consts::PI)),
            "e" => Ok(Slot::Const(std::f64::consts::E)),
            _ => Err(n.to_string()),
        })
        .unwrap();
    p.eval(&[x])
}

fn same(a: f64, b: f64) -> bool {
    a == b || (a.is_nan() && b.is_nan()) || (a - b).abs() <= 1e-15 * b.abs().max(1.0)
}

#[test]
fn precedence_and_associativity_are_fuzzylites() {
    let cases: &[(&str, f64)] = &[
        ("1 + 2 * 3", 7.0),
        ("(1 + 2) * 3", 9.0),
        ("2 ^ 3 ^ 2", 512.0),
        ("(2 ^ 3) ^ 2", 64.0),
        ("10 - 4 - 3", 3.0),
        ("8 / 4 / 2", 1.0),
        ("2 * 3 % 4", 2.0),
        ("7 % 4 * 2", 6.0),
        ("2 * 3 ^ 2", 18.0),
        // fuzzylite's ~ binds tighter than ^; prefix - as in mathematics.
        ("~2 ^ 2", 4.0),
        ("-2 ^ 2", -4.0),
        ("2 ^ -1", 0.5),
        ("2 ^ ~1", 0.5),
        ("3 - ~2", 5.0),
        ("3 - -2", 5.0),
        ("-3 * 2", -6.0),
        ("+3 - +2", 1.0),
        ("~~3", 3.0),
        ("1 or 0 and 0", 1.0),
        ("(1 or 0) and 0", 0.0),
        ("1 + 0 and 1", 1.0),
        ("!1", 0.0),
        ("!0", 1.0),
        ("!2 ^ 2", 1.0),
        ("1e-3 * 1e3", 1.0),
        (".5 + 5.", 5.5),
        ("1E2", 100.0),
        ("2.5e+1", 25.0),
        ("x*x - 2*x + 1", 4.0),
    ];
    for &(text, want) in cases {
        assert!(
            same(value(text, 3.0), want),
            "{text} = {}, expected {want}",
            value(text, 3.0)
        );
    }
}

#[test]
fn functions_at_known_points() {
    use std::f64::consts::{E, PI};
    let cases: &[(&str, f64)] = &[
        ("sin(pi / 2)", 1.0),
        ("cos(0)", 1.0),
        ("tan(pi / 4)", (PI / 4.0).tan()),
        ("asin(1)", PI / 2.0),
        ("acos(1)", 0.0),
        ("atan(1)", PI / 4.0),
        ("atan2(1, 1)", PI / 4.0),
        ("atan2(1, ~1)", 3.0 * PI / 4.0),
        ("sinh(1)", (E - 1.0 / E) / 2.0),
        ("cosh(1)", (E + 1.0 / E) / 2.0),
        ("tanh(0)", 0.0),
        ("log(e)", 1.0),
        ("log10(1000)", 3.0),
        ("log1p(0)", 0.0),
        ("exp(1)", E),
        ("sqrt(16)", 4.0),
        ("abs(~3) + fabs(~4)", 7.0),
        ("ceil(1.2) + floor(1.8)", 3.0),
        ("round(2.5)", 3.0),
        ("round(~2.5)", -3.0),
        // fuzzylite rounds through floor(x + 0.5).
        ("round(0.49999999999999994)", 1.0),
        ("pow(2, 10)", 1024.0),
        ("fmod(7, 3)", 1.0),
        ("fmod(~7, 3)", -1.0),
        ("7 % 3", 1.0),
        ("min(2, 3) + max(2, 3)", 5.0),
        ("min(nan, 1)", 1.0),
        ("max(1, nan)", 1.0),
        ("acosh(1) + asinh(0) + atanh(0)", 0.0),
        // Comparisons with fuzzylite's tolerance of 1e-6.
        ("eq(0.1 + 0.2, 0.3)", 1.0),
        ("eq(1, 1.0000011)", 0.0),
        ("eq(1, 1.0000009)", 1.0),
        ("neq(1, 2)", 1.0),
        ("lt(1, 1.0000001)", 0.0),
        ("lt(1, 2)", 1.0),
        ("le(1.0000001, 1)", 1.0),
        ("gt(2, 1)", 1.0),
        ("ge(1, 2)", 0.0),
        ("0.9999995 and 1", 1.0),
        ("!0.9999995", 0.0),
    ];
    for &(text, want) in cases {
        assert!(
            same(value(text, 0.0), want),
            "{text} = {}, expected {want}",
            value(text, 0.0)
        );
    }
}

#[test]
fn division_by_zero_and_domain_errors_follow_ieee_as_fuzzylite() {
    assert_eq!(value("1 / 0", 0.0), f64::INFINITY);
    assert_eq!(value("~1 / 0", 0.0), f64::NEG_INFINITY);
    assert!(value("0 / 0", 0.0).is_nan());
    assert!(value("sqrt(~1)", 0.0).is_nan());
    assert_eq!(value("log(0)", 0.0), f64::NEG_INFINITY);
    assert!(value("log(~1)", 0.0).is_nan());
    assert!(value("asin(2)", 0.0).is_nan());
    assert!(value("fmod(1, 0)", 0.0).is_nan());
    assert!(value("sin(x) / x", 0.0).is_nan());
    assert_eq!(value("inf - 1", 0.0), f64::INFINITY);
    assert!(value("nan", 0.0).is_nan());
}

#[test]
fn parse_errors_name_the_position_and_what_was_expected() {
    let cases: &[(&str, usize, &str)] = &[
        ("sin(x", 6, "')'"),
        ("2 +", 4, "a number, a name"),
        ("x * * 2", 5, "a number, a name"),
        ("foo(1)", 1, "a function"),
        ("sin x", 5, "'(' after the function 'sin'"),
        ("pow(1)", 6, "',' and the second argument of 'pow'"),
        ("sin(1, 2)", 6, "'sin' takes one argument"),
        ("1 2", 3, "an operator or the end"),
        ("x $ 1", 3, "a number, a name, an operator"),
        ("", 1, "an expression"),
        ("  ", 3, "an expression"),
        ("(x))", 4, "an operator or the end"),
        ("x and", 6, "a number"),
        ("and x", 1, "a number"),
    ];
    for &(text, position, expected) in cases {
        let err = parse(text).expect_err(text);
        assert_eq!(err.position, position, "{text}: {err}");
        assert!(err.expected.contains(expected), "{text}: {err}");
    }
    let long = "x+".repeat(5000) + "x";
    assert!(parse(&long).unwrap_err().expected.contains("8192 bytes"));
    let deep = "(".repeat(65) + "x" + &")".repeat(65);
    assert!(
        parse(&deep)
            .unwrap_err()
            .expected
            .contains("at most 64 nested")
    );
    let ok = "(".repeat(64) + "x" + &")".repeat(64);
    assert!(parse(&ok).is_ok());
    let powers = vec!["x"; 66].join("^");
    assert!(parse(&powers).unwrap_err().expected.contains("nested"));
    let many = vec!["1"; 2100].join("+");
    assert!(parse(&many).unwrap_err().expected.contains("2048"));
}

#[test]
fn written_text_reads_back_to_the_same_values_in_fuzzylites_syntax() {
    let cases: &[(&str, &str)] = &[
        ("sin(x)/x", "sin(x) / x"),
        ("-x^2", "~(x ^ 2)"),
        ("(-x)^2", "~x ^ 2"),
        ("2^3^x", "2 ^ 3 ^ x"),
        ("(2^3)^x", "(2 ^ 3) ^ x"),
        ("x-(1-x)", "x - (1 - x)"),
        ("(x-1)-x", "x - 1 - x"),
        ("1e-7*x", "0.0000001 * x"),
        ("pi*x", "3.141592653589793 * x"),
        (
            "max(0, min((x-1)/(2-1), (3-x)/(3-2)))",
            "max(0, min((x - 1) / (2 - 1), (3 - x) / (3 - 2)))",
        ),
        ("!(x or 1) and lt(x, 2)", "!(x or 1) and lt(x, 2)"),
        ("-(x*2)", "~(x * 2)"),
        ("x * -2", "x * ~2"),
        ("1e300 * x", "1e300 * x"),
    ];
    for &(text, written) in cases {
        let e = parse(text).unwrap();
        let w = e.to_fuzzylite(&|n| n == "x");
        assert_eq!(w, written, "{text}");
        let again = parse(&w).unwrap();
        assert_eq!(again.to_fuzzylite(&|n| n == "x"), w, "{text}: idempotent");
        for x in [-2.5, -1.0, 0.0, 0.3, 1.0, 1.7, 2.0, 2.9] {
            let (a, b) = (value(text, x), value(&w, x));
            assert!(
                a.to_bits() == b.to_bits() || (a.is_nan() && b.is_nan()),
                "{text} at {x}: {a} vs {b}"
            );
        }
    }
}

/// A one-input, one-output Mamdani FLL whose terms are `a`, `b`, `c` (FLL term lines).
fn mamdani_fll(terms_in: &str, terms_out: &str, resolution: usize) -> String {
    format!(
        "Engine: f
InputVariable: x
  enabled: true
  range: 0.000 4.000
  lock-range: true
{terms_in}OutputVariable: y
  enabled: true
  range: 0.000 4.000
  lock-range: false
  aggregation: Maximum
  defuzzifier: Centroid {resolution}
  default: nan
  lock-previous: false
{terms_out}RuleBlock: rules
  enabled: true
  conjunction: Minimum
  disjunction: Maximum
  implication: Minimum
  activation: General
  rule: if x is lo then y is lo
  rule: if x is mid then y is mid
  rule: if x is hi then y is hi
"
    )
}

const TRIANGLES: &str =
    "  term: lo Triangle 0 1 2\n  term: mid Triangle 1 2 3\n  term: hi Triangle 2 3 4\n";
const FUNCTIONS: &str = "  term: lo Function max(0, min((x-0)/(1-0), (2-x)/(2-1)))
  term: mid Function max(0, min((x-1)/(2-1), (3-x)/(3-2)))
  term: hi Function max(0, min((x-2)/(3-2), (4-x)/(4-3)))
";

/// The same system with triangles spelled out as Functions gives the same outputs, exactly
/// (adaptive quadrature between the kinks it finds) and sampled (the same samples).
#[test]
fn a_function_spelling_out_a_triangle_gives_the_triangles_outputs() {
    for (res, tol) in [
        (Resolution::Exact, 1e-12),
        (Resolution::Midpoint(100), 1e-12),
    ] {
        let tri =
            spacearm_fuzzy::parse(&mamdani_fll(TRIANGLES, TRIANGLES, 100), Format::Fll).unwrap();
        let fun =
            spacearm_fuzzy::parse(&mamdani_fll(FUNCTIONS, FUNCTIONS, 100), Format::Fll).unwrap();
        let opts = EngineOptions {
            resolution: res,
            ..tri.options()
        };
        let a = Engine::new(&tri.system, opts.clone()).unwrap();
        let b = Engine::new(&fun.system, opts).unwrap();
        let mut worst: f64 = 0.0;
        for i in 0..=400 {
            let x = 4.0 * f64::from(i) / 400.0;
            let (ya, _) = a.evaluate_once(&[x]).unwrap();
            let (yb, _) = b.evaluate_once(&[x]).unwrap();
            worst = worst.max((ya[0] - yb[0]).abs());
        }
        eprintln!("{res:?}: largest difference {worst:.1e}");
        assert!(worst <= tol, "{res:?}: {worst:e}");
    }
}

#[test]
fn function_terms_round_trip_through_fll_and_fcl() {
    let doc = spacearm_fuzzy::parse(&mamdani_fll(FUNCTIONS, TRIANGLES, 100), Format::Fll).unwrap();
    for format in [Format::Fll, Format::Fcl] {
        let text = spacearm_fuzzy::write(&doc, format).unwrap();
        assert!(
            text.contains("Function max(0, min((x-0)/(1-0), (2-x)/(2-1)))"),
            "{text}"
        );
        let back = spacearm_fuzzy::parse(&text, format).unwrap();
        let again = spacearm_fuzzy::write(&back, format).unwrap();
        assert_eq!(text, again);
    }
    let fcl = "FUNCTION_BLOCK f\nVAR_INPUT x : REAL; END_VAR\nVAR_OUTPUT y : REAL; END_VAR\n\
        FUZZIFY x\n  RANGE := (0 .. 4);\n  TERM t := Function sin(x)/x;\nEND_FUZZIFY\n\
        DEFUZZIFY y\n  RANGE := (0 .. 1);\n  TERM c := 0.5;\n  TERM f := Function x*(1-x)+1e-3;\n  METHOD : COGS;\nEND_DEFUZZIFY\n\
        RULEBLOCK r\n  RULE 1 : if x is t then y is f;\nEND_RULEBLOCK\nEND_FUNCTION_BLOCK\n";
    let doc = spacearm_fuzzy::parse(fcl, Format::Fcl).unwrap();
    assert_eq!(
        doc.system.inputs[0].terms[0].formula.as_deref(),
        Some("sin(x)/x")
    );
    let out = spacearm_fuzzy::write(&doc, Format::Fcl).unwrap();
    assert!(
        out.contains("TERM f := Function x * (1 - x) + 0.001;"),
        "{out}"
    );
}

#[test]
fn what_cannot_be_matched_is_refused_by_name() {
    // A .fis cannot carry a Function.
    let doc = spacearm_fuzzy::parse(&mamdani_fll(FUNCTIONS, TRIANGLES, 100), Format::Fll).unwrap();
    let err = spacearm_fuzzy::write(&doc, Format::Fis).unwrap_err();
    assert!(matches!(err, FuzzyError::Inexpressible { .. }), "{err}");
    assert!(err.to_string().contains("term 'lo'"), "{err}");
    // A membership function reading another variable.
    let fll = mamdani_fll(TRIANGLES, "  term: lo Function x * 0 + x\n  term: mid Function x/4\n  term: hi Function min(1, x + x)\n", 100)
        .replace("term: mid Function x/4", "term: mid Function y/4");
    // Refused when read (the formula names an output) or when the engine is built.
    let err = match spacearm_fuzzy::parse(&fll, Format::Fll) {
        Err(e) => e,
        Ok(doc) => Engine::new(&doc.system, doc.options()).unwrap_err(),
    };
    let msg = err.to_string();
    assert!(
        msg.contains("term 'mid'") && msg.contains("reads 'y'"),
        "{msg}"
    );
    assert!(
        matches!(err.unlocated(), FuzzyError::Unsupported { .. }),
        "{msg}"
    );
    // A parse error names the line and the character.
    let fll = mamdani_fll(
        "  term: lo Function max(0, x\n  term: mid Triangle 1 2 3\n  term: hi Triangle 2 3 4\n",
        TRIANGLES,
        100,
    );
    let err = spacearm_fuzzy::parse(&fll, Format::Fll).unwrap_err();
    assert!(err.to_string().contains("line 6"), "{err}");
    assert!(
        err.to_string().contains("at character 9: expected ')'"),
        "{err}"
    );
}

/// fuzzylite's answers (one row of output values per row of `rows`) for `doc` written as
/// `format`; `None` without the CLI.
fn fuzzylite_outputs(
    doc: &spacearm_fuzzy::Document,
    format: Format,
    rows: &[Vec<f64>],
) -> Option<Vec<Vec<f64>>> {
    if !crate::fuzzylite_state::has_fuzzylite() {
        return None;
    }
    let names: Vec<String> = doc.system.inputs.iter().map(|v| v.name.clone()).collect();
    let text = spacearm_fuzzy::write(doc, format).unwrap();
    let table = crate::fuzzylite_state::fuzzylite(&text, format, &names, rows);
    Some(
        table
            .into_iter()
            .map(|r| r[names.len()..].to_vec())
            .collect(),
    )
}

const MAMDANI_FUNCTIONS: &str = "Engine: fn_mamdani
InputVariable: a
  enabled: true
  range: 0.000 1.000
  lock-range: true
  term: low Function exp(-(x - 0.2)^2 / 0.2)
  term: high Function 1 / (1 + exp(-20 * (x - 0.6)))
InputVariable: b
  enabled: true
  range: -1.000 1.000
  lock-range: true
  term: neg Function max(0, min(1, -x))
  term: pos Function max(0, min(1, x + 0.2)) ^ 2
OutputVariable: y
  enabled: true
  range: 0.000 10.000
  lock-range: false
  aggregation: Maximum
  defuzzifier: Centroid 100
  default: nan
  lock-previous: false
  term: small Function max(0, 1 - fabs(x - 2) / 2)
  term: mid Function 0.5 * (1 + cos(pi * (x - 5) / 3)) * le(fabs(x - 5), 3)
  term: big Function min(1, max(0, (x - 6) / 3)) * (1 + 1e-3 * sin(x))
RuleBlock: rules
  enabled: true
  conjunction: Minimum
  disjunction: Maximum
  implication: Minimum
  activation: General
  rule: if a is low and b is neg then y is small
  rule: if a is high or b is pos then y is big
  rule: if a is not low and b is not neg then y is mid
";

const SUGENO_FUNCTIONS: &str = "Engine: fn_sugeno
InputVariable: a
  enabled: true
  range: 0.000 1.000
  lock-range: true
  term: lo Triangle -1 0 1
  term: hi Triangle 0 1 2
InputVariable: b
  enabled: true
  range: 0.000 2.000
  lock-range: true
  term: any_b Function 1
OutputVariable: y1
  enabled: true
  range: -5.000 5.000
  lock-range: false
  aggregation: none
  defuzzifier: WeightedAverage TakagiSugeno
  default: nan
  lock-previous: false
  term: c1 Constant 0.5
  term: f1 Function a * b + sin(b) / (1 + b)
OutputVariable: y2
  enabled: true
  range: -5.000 5.000
  lock-range: false
  aggregation: none
  defuzzifier: WeightedAverage TakagiSugeno
  default: nan
  lock-previous: false
  term: f2 Function y1 * 2 - a + x
  term: f3 Function pow(b, 2) - fmod(a * 7, 3) + atan2(y1, 1)
RuleBlock: rules
  enabled: true
  conjunction: AlgebraicProduct
  disjunction: Maximum
  implication: none
  activation: General
  rule: if a is lo and b is any_b then y1 is c1 and y2 is f2
  rule: if a is hi and b is any_b then y1 is f1 and y2 is f3
";

/// Function terms on inputs, Mamdani outputs (sampled as fuzzylite samples) and
/// Takagi-Sugeno outputs (reading inputs, an earlier output and the firing strength),
/// written by this crate as FLL and FCL, give fuzzylite's CLI answers (skipped without it).
#[test]
fn function_terms_match_fuzzylite_itself() {
    let rows: Vec<Vec<f64>> = (0..121)
        .map(|k| {
            vec![
                f64::from(k % 11) / 10.0,
                f64::from(k / 11) / 5.1 - 1.0 + 0.013,
            ]
        })
        .collect();
    for (text, shift) in [(MAMDANI_FUNCTIONS, 0.0), (SUGENO_FUNCTIONS, 1.0)] {
        let doc = spacearm_fuzzy::parse(text, Format::Fll).unwrap();
        let engine = Engine::new(&doc.system, doc.options()).unwrap();
        let rows: Vec<Vec<f64>> = rows.iter().map(|r| vec![r[0], r[1] + shift]).collect();
        for format in [Format::Fll, Format::Fcl] {
            let Some(table) = fuzzylite_outputs(&doc, format, &rows) else {
                eprintln!("SKIPPED: `fuzzylite` is not installed");
                return;
            };
            assert_eq!(table.len(), rows.len());
            let mut worst: f64 = 0.0;
            for (x, theirs) in rows.iter().zip(&table) {
                let (ours, report) = engine.evaluate_once(x).unwrap();
                for (k, (&o, &t)) in ours.iter().zip(theirs).enumerate() {
                    if t.is_nan() {
                        assert!(report.fallback_outputs().contains(k), "{x:?}");
                        continue;
                    }
                    worst = worst.max((o - t).abs());
                }
            }
            eprintln!(
                "{} as {format}: largest difference {worst:.1e}",
                doc.system.name
            );
            assert!(worst <= 1e-9, "{} as {format}: {worst:e}", doc.system.name);
        }
    }
}

/// fuzzylite's takagi-sugeno/approximation reads its Function terms: `sin(inputX)/inputX`
/// and `fabs(outputFx-trueFx)` (an output reading two earlier ones); its evaluation against
/// fuzzylite's recorded answers is in `tests/fuzzylite.rs`.
#[test]
fn the_approximation_example_reads_its_function_terms() {
    let dir =
        std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/data/fuzzylite/takagi-sugeno");
    let fll = std::fs::read_to_string(dir.join("approximation.fll")).unwrap();
    let doc = spacearm_fuzzy::parse(&fll, Format::Fll).unwrap();
    let formula = |k: usize| doc.system.outputs[k].terms[0].formula.as_deref();
    assert_eq!(formula(1), Some("sin(inputX)/inputX"));
    assert_eq!(formula(2), Some("fabs(outputFx-trueFx)"));
    let engine = Engine::new(&doc.system, doc.options()).unwrap();
    // Inside (0, 10), where some NEAR term fires (outputFx has a value).
    for i in 1..800 {
        let x = 10.0 * f64::from(i) / 800.0;
        let (y, _) = engine.evaluate_once(&[x]).unwrap();
        assert!((y[1] - x.sin() / x).abs() < 1e-15, "{x}: {y:?}");
        assert_eq!(y[2], (y[0] - y[1]).abs(), "{x}");
    }
}

proptest::proptest! {
    #![proptest_config(proptest::prelude::ProptestConfig::with_cases(3000))]

    /// Random token soup through the `expr` fuzz target's checks (parse errors in bounds;
    /// what parses compiles, evaluates and writes back to the same values).
    #[test]
    fn random_formulas_pass_the_fuzz_checks(toks in proptest::collection::vec(
        proptest::sample::select(vec![
            "x", "y", "1", "0", "2.5", "1e-3", "pi", "e", "nan", "inf", "+", "-", "*", "/",
            "%", "^", "~", "!", "(", ")", ",", " and ", " or ", "sin(", "max(", "pow(", "fmod(",
            "round(", "eq(", "abs(", "log(", "sqrt(", " ", "$", "é",
        ]), 0..40)) {
        crate::expr_check::check(toks.concat().as_bytes());
    }
}

/// Under `exact`, the knots found where a formula's branches switch put panel ends on its
/// jumps and kinks: a step spelled with `floor` integrates as fuzzylite's Binary does, `fabs`
/// as the triangle it is, and a rectangle of floors as the Rectangle, although comparisons
/// (multiplied by 0) switch 10⁻⁶ from its edges, in the same grid cell (every switch in a
/// cell is found: with only the first, the edge 10⁻⁶ away fell inside a panel whose
/// quadrature points never saw it, an error of 5·10⁻⁷).
#[test]
fn exact_integration_finds_the_jumps_and_kinks_of_a_formula() {
    let out = |terms: &str| {
        let text = mamdani_fll(TRIANGLES, terms, 100);
        let doc = spacearm_fuzzy::parse(&text, Format::Fll).unwrap();
        let opts = EngineOptions {
            resolution: Resolution::Exact,
            ..doc.options()
        };
        let engine = Engine::new(&doc.system, opts).unwrap();
        (0..=40)
            .map(|i| engine.evaluate_once(&[0.1 * f64::from(i)]).unwrap().0[0])
            .collect::<Vec<f64>>()
    };
    let shapes =
        "  term: lo Binary 2.3 3\n  term: mid Triangle 1.3 2 2.7\n  term: hi Rectangle 3.1 3.6\n";
    let formulas = "  term: lo Function min(1, floor(x / 2.3))
  term: mid Function max(0, 1 - fabs(x - 2) / 0.7)
  term: hi Function ge(x, 3.1) * le(x, 3.6) * 0 + min(1, floor(x / 3.1)) * min(1, floor(3.6 / x))
";
    let (a, b) = (out(shapes), out(formulas));
    let worst = a
        .iter()
        .zip(&b)
        .map(|(p, q)| (p - q).abs())
        .fold(0.0, f64::max);
    eprintln!("largest difference {worst:.1e}");
    assert!(worst < 1e-12, "{worst:e}");
}

/// The writer's `~(…)` for prefix minus nests no deeper than the `-` it was read from (a
/// finding of the `expr` fuzz target: it did, and the text no longer read back).
#[test]
fn prefix_minus_chains_are_written_within_the_bounds() {
    let text = "-x^".repeat(31) + "x";
    let e = parse(&text).unwrap();
    let written = e.to_fuzzylite(&|n| n == "x");
    assert!(written.starts_with("~(x ^ ~(x ^"), "{written}");
    let again = parse(&written).unwrap();
    assert_eq!(again.to_fuzzylite(&|n| n == "x"), written);
    for x in [0.5, 1.0, 1.5] {
        assert_eq!(value(&text, x).to_bits(), value(&written, x).to_bits());
    }
    let data = std::fs::read(
        std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
            .join("tests/data/fuzz-regressions/expr-prefix-minus-written-deeper-than-read.expr"),
    )
    .unwrap();
    let e = parse(std::str::from_utf8(&data).unwrap()).unwrap();
    parse(&e.to_fuzzylite(&|_| true)).unwrap();
}

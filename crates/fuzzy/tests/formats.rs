//! The three formats: every shipped system and random systems convert .fis → FLL → FCL →
//! .fis with their evaluation unchanged bit for bit; what a format cannot express, and what
//! the engine cannot evaluate, is an error naming it; malformed files name their line.

use crate::common;

use common::*;
use proptest::prelude::*;
use spacearm_fuzzy::{
    Document, Engine, EngineOptions, Format, FuzzyError, FuzzySystem, Resolution, Term, parse,
    parse_fis, write,
};

fn shipped() -> Vec<(String, FuzzySystem)> {
    let root = std::path::Path::new(env!("CARGO_MANIFEST_DIR"));
    let mut files = Vec::new();
    for dir in [
        root.join("../../presets"),
        root.join("tests/data/reference"),
    ] {
        for e in std::fs::read_dir(&dir).unwrap() {
            let p = e.unwrap().path();
            if p.extension().is_some_and(|x| x == "fis") {
                let s = parse_fis(&std::fs::read_to_string(&p).unwrap()).unwrap();
                files.push((p.display().to_string(), s));
            }
        }
    }
    files.sort_by(|a, b| a.0.cmp(&b.0));
    assert!(
        files.len() >= 6,
        "the presets and reference systems are there"
    );
    files
}

/// .fis → FLL → FCL → .fis, each step through its text.
fn chain(system: &FuzzySystem) -> Result<(Document, Document, FuzzySystem), FuzzyError> {
    let fll = parse(
        &write(&Document::new(system.clone()), Format::Fll)?,
        Format::Fll,
    )?;
    let fcl = parse(&write(&fll, Format::Fcl)?, Format::Fcl)?;
    let fis = parse_fis(&write(&fcl, Format::Fis)?)?;
    Ok((fll, fcl, fis))
}

fn outputs(s: &FuzzySystem, options: &EngineOptions, x: &[f64]) -> Vec<u64> {
    let e = Engine::new(s, options.clone()).unwrap();
    let (y, _) = e.evaluate_once(x).unwrap();
    y.iter().map(|v| v.to_bits()).collect()
}

fn at(s: &FuzzySystem, u: &[f64]) -> Vec<f64> {
    s.inputs
        .iter()
        .zip(u.iter().cycle())
        .map(|(v, u)| {
            v.range[0] - 0.1 * (v.range[1] - v.range[0]) + 1.2 * u * (v.range[1] - v.range[0])
        })
        .collect()
}

const RESOLUTIONS: [Resolution; 3] = [
    Resolution::Exact,
    Resolution::Matlab(101),
    Resolution::Midpoint(100),
];

proptest! {
    #![proptest_config(ProptestConfig { cases: 64, ..ProptestConfig::default() })]

    #[test]
    fn shipped_systems_keep_their_evaluation(u in prop::collection::vec(0.0..1.0f64, 3)) {
        for (name, s) in shipped() {
            let (fll, fcl, back) = chain(&s).unwrap_or_else(|e| panic!("{name}: {e}"));
            let x = at(&s, &u);
            for resolution in RESOLUTIONS {
                let o = EngineOptions { resolution, ..Default::default() };
                let want = outputs(&s, &o, &x);
                // Each document's own policies (FLL's lock-range, defaults) with the resolution.
                for (label, sys, doc_options) in [("FLL", &fll.system, fll.options()), ("FCL", &fcl.system, fcl.options())] {
                    let o2 = EngineOptions { resolution, ..doc_options };
                    prop_assert_eq!(&outputs(sys, &o2, &x), &want, "{} via {} at {:?}", name, label, x);
                }
                prop_assert_eq!(&outputs(&back, &o, &x), &want, "{} back to .fis at {:?}", name, x);
            }
        }
    }
}

/// Strictly increasing points in [lo, hi], so that every shape's constraints hold.
fn sorted(lo: f64, hi: f64, n: usize) -> impl Strategy<Value = Vec<f64>> {
    prop::collection::vec(0.05..1.0f64, n + 1).prop_map(move |steps| {
        let total: f64 = steps.iter().sum();
        let mut x = lo;
        steps[..n]
            .iter()
            .map(|s| {
                x += s / total * (hi - lo);
                x
            })
            .collect()
    })
}

fn fuzzy_term(lo: f64, hi: f64) -> BoxedStrategy<Term> {
    let w = hi - lo;
    prop_oneof![
        sorted(lo, hi, 3).prop_map(|p| term("t", "trimf", &p)),
        sorted(lo, hi, 4).prop_map(|p| term("t", "trapmf", &p)),
        sorted(lo, hi, 2).prop_map(|p| term("t", "linsmf", &p)),
        sorted(lo, hi, 2).prop_map(|p| term("t", "linzmf", &p)),
        sorted(lo, hi, 2).prop_map(|p| term("t", "smf", &p)),
        sorted(lo, hi, 2).prop_map(|p| term("t", "zmf", &p)),
        sorted(lo, hi, 4).prop_map(|p| term("t", "pimf", &p)),
        (0.05 * w..w, lo..hi).prop_map(|(s, c)| term("t", "gaussmf", &[s, c])),
        (0.05 * w..w, sorted(lo, hi, 2), 0.05 * w..w).prop_map(|(s, p, t)| term(
            "t",
            "gauss2mf",
            &[s, p[0], t, p[1]]
        )),
        (0.05 * w..w, 0.5..4.0, lo..hi).prop_map(|(a, b, c)| term("t", "gbellmf", &[a, b, c])),
        (-10.0 / w..10.0 / w, lo..hi).prop_map(|(a, c)| term("t", "sigmf", &[a, c])),
        (1.0 / w..10.0 / w, sorted(lo, hi, 2)).prop_map(|(a, p)| term(
            "t",
            "dsigmf",
            &[a, p[0], a, p[1]]
        )),
        (1.0 / w..10.0 / w, sorted(lo, hi, 2)).prop_map(|(a, p)| term(
            "t",
            "psigmf",
            &[a, p[0], -a, p[1]]
        )),
    ]
    .boxed()
}

fn named(mut ts: Vec<Term>) -> Vec<Term> {
    for (i, t) in ts.iter_mut().enumerate() {
        t.name = format!("T{i}");
    }
    ts
}

fn range() -> impl Strategy<Value = [f64; 2]> {
    (-10.0..10.0f64, 0.5..20.0f64).prop_map(|(lo, w)| [lo, lo + w])
}

/// A random Mamdani or Sugeno system that every format can express: positive consequents on
/// every output of Sugeno rules, som/lom only on outputs with non-negative ranges.
fn expressible() -> impl Strategy<Value = FuzzySystem> {
    let inputs = prop::collection::vec(
        range().prop_flat_map(|r| {
            (
                Just(r),
                prop::collection::vec(fuzzy_term(r[0], r[1]), 1..=4),
            )
        }),
        1..=3,
    );
    (inputs, any::<bool>(), 1..=2usize)
        .prop_flat_map(|(inputs, sugeno, n_out)| {
            let n_in = inputs.len();
            let out_term = move |r: [f64; 2]| -> BoxedStrategy<Term> {
                if sugeno {
                    prop_oneof![
                        (r[0]..r[1]).prop_map(|c| term("t", "constant", &[c])),
                        prop::collection::vec(-2.0..2.0f64, n_in + 1)
                            .prop_map(|p| term("t", "linear", &p)),
                    ]
                    .boxed()
                } else {
                    fuzzy_term(r[0], r[1])
                }
            };
            let outputs = prop::collection::vec(
                range()
                    .prop_flat_map(move |r| (Just(r), prop::collection::vec(out_term(r), 1..=4))),
                n_out,
            );
            let methods = (
                prop::sample::select(&["min", "prod"][..]),
                prop::sample::select(&["max", "probor"][..]),
                prop::sample::select(&["min", "prod"][..]),
                prop::sample::select(&["max", "sum", "probor"][..]),
                prop::sample::select(&["centroid", "bisector", "mom"][..]),
                prop::sample::select(&["wtaver", "wtsum"][..]),
            );
            (Just(inputs), outputs, methods, Just(sugeno))
        })
        .prop_flat_map(|(inputs, outputs, methods, sugeno)| {
            let a: Vec<_> = inputs
                .iter()
                .map(|(_, t)| -(t.len() as i32)..=t.len() as i32)
                .collect();
            let c: Vec<_> = outputs.iter().map(|(_, t)| 1..=t.len() as i32).collect();
            let rule = (
                a,
                c,
                prop::collection::vec(any::<bool>(), outputs.len()),
                prop_oneof![Just(1.0), 0.0..=1.0f64],
                any::<bool>(),
            )
                .prop_map(move |(mut a, mut c, keep, w, or)| {
                    if a.iter().all(|&x| x == 0) {
                        a[0] = 1;
                    }
                    if !sugeno {
                        // Mamdani rules may leave outputs out, but not all of them.
                        for (k, keep) in keep.iter().enumerate().skip(1) {
                            if !keep {
                                c[k] = 0;
                            }
                        }
                    }
                    rule(&a, &c, w, or)
                });
            (
                Just((inputs, outputs, methods, sugeno)),
                prop::collection::vec(rule, 1..=8),
            )
        })
        .prop_map(
            |((inputs, outputs, (and, or, imp, agg, defuzz, sdefuzz), sugeno), rules)| {
                let mut s = if sugeno {
                    FuzzySystem::sugeno("random")
                } else {
                    FuzzySystem::mamdani("random")
                };
                s.inputs = inputs
                    .into_iter()
                    .enumerate()
                    .map(|(i, (r, t))| input(&format!("in{i}"), r, named(t)))
                    .collect();
                s.outputs = outputs
                    .into_iter()
                    .enumerate()
                    .map(|(i, (r, t))| output(&format!("out{i}"), r, named(t)))
                    .collect();
                s.and_method = and.into();
                s.or_method = or.into();
                if !sugeno {
                    s.implication_method = imp.into();
                    s.aggregation_method = agg.into();
                    s.defuzz_method = defuzz.into();
                } else {
                    s.defuzz_method = sdefuzz.into();
                }
                s.rules = rules;
                s
            },
        )
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 96, ..ProptestConfig::default() })]

    /// Structure comes back exactly (numbers bit for bit), so evaluation does too; checked
    /// on the evaluation as well, at random points in every resolution.
    #[test]
    fn random_systems_round_trip(s in expressible(), u in prop::collection::vec(0.0..1.0f64, 6)) {
        let back = if s.defuzz_method == "mom" {
            // MATLAB's mom (every plateau) is not fuzzylite 6's (the first): refused, and
            // one declared fuzzylite's goes FLL → FCL → FLL.
            let err = write(&Document::new(s.clone()), Format::Fll).unwrap_err();
            prop_assert!(err.to_string().contains("mom on output 'out0'"), "{}", err);
            let doc = Document { maxima: Some(spacearm_fuzzy::Maxima::Fuzzylite), ..Document::new(s.clone()) };
            let fll = parse(&write(&doc, Format::Fll).unwrap(), Format::Fll).unwrap();
            let fcl = parse(&write(&fll, Format::Fcl).unwrap(), Format::Fcl).unwrap();
            let err = write(&fcl, Format::Fis).unwrap_err();
            prop_assert!(err.to_string().contains("fuzzylite 6's definition"), "{}", err);
            parse(&write(&fcl, Format::Fll).unwrap(), Format::Fll).unwrap().system
        } else {
            chain(&s).unwrap_or_else(|e| panic!("{e}\n{}", s.to_fis())).2
        };
        prop_assert_eq!(&back.inputs, &s.inputs);
        prop_assert_eq!(&back.outputs, &s.outputs);
        // A rule of one antecedent reads back as AND, which is the same rule.
        let norm = |s: &FuzzySystem| s.rules.iter().cloned().map(|mut r| {
            if r.antecedents.iter().filter(|&&a| a != 0).count() < 2 {
                r.connection = spacearm_fuzzy::Connection::And;
            }
            r
        }).collect::<Vec<_>>();
        prop_assert_eq!(norm(&back), norm(&s));
        let bits = |s: &FuzzySystem| s.inputs.iter().chain(s.outputs.iter().map(|_| &s.inputs[0]))
            .flat_map(|v| v.terms.iter().flat_map(|t| t.params.iter().map(|p| p.to_bits())))
            .collect::<Vec<_>>();
        prop_assert_eq!(bits(&back), bits(&s));
        for resolution in RESOLUTIONS {
            let o = EngineOptions { resolution, ..Default::default() };
            for x in u.chunks(3) {
                let x = at(&s, x);
                prop_assert_eq!(outputs(&back, &o, &x), outputs(&s, &o, &x));
            }
        }
    }
}

fn inexpressible(doc: &Document, format: Format, words: &str) {
    match write(doc, format) {
        Err(e @ FuzzyError::Inexpressible { .. }) => {
            assert!(e.to_string().contains(words), "{format}: {e}");
        }
        other => panic!("{format}: expected an Inexpressible error with '{words}', got {other:?}"),
    }
}

fn paper() -> FuzzySystem {
    parse_fis(include_str!("../../../presets/fuzzy_pid.fis")).unwrap()
}

#[test]
fn what_a_format_cannot_express_is_named() {
    // A negated consequent: fuzzylite's hedges act on the firing strength.
    let mut s = paper();
    s.rules[3].consequents[1] = -2;
    for f in [Format::Fll, Format::Fcl] {
        inexpressible(&Document::new(s.clone()), f, "rule 4: a negated consequent");
    }
    // trapmf with b > c lowers its top in MATLAB, not in fuzzylite.
    let mut s = paper();
    s.outputs[0].terms[2] = Term::new("NS", "trapmf", vec![-2.0, -0.5, -1.5, 0.0]);
    inexpressible(
        &Document::new(s),
        Format::Fll,
        "term 'NS': a trapmf with b > c",
    );
    // A Sugeno rule that leaves an output out.
    let mut s = FuzzySystem::sugeno("s");
    s.inputs.push(input(
        "x",
        [0.0, 1.0],
        vec![term("a", "trimf", &[0.0, 0.0, 1.0])],
    ));
    s.outputs
        .push(output("y", [0.0, 1.0], vec![term("c", "constant", &[1.0])]));
    s.outputs
        .push(output("z", [0.0, 1.0], vec![term("c", "constant", &[1.0])]));
    s.rules.push(rule(&[1], &[1, 0], 1.0, false));
    inexpressible(
        &Document::new(s),
        Format::Fcl,
        "rule 1: no consequent for output 2",
    );
    // MATLAB's som picks by magnitude; fuzzylite's by position.
    let mut s = paper();
    s.defuzz_method = "som".into();
    inexpressible(&Document::new(s), Format::Fll, "som on output 'dKp'");
    // A default a .fis cannot carry.
    let doc = Document {
        output_defaults: vec![Some(1.0), None, None],
        ..Document::new(paper())
    };
    inexpressible(&doc, Format::Fis, "output 'dKp': a default of 1");
}

fn parse_error(text: &str, format: Format) -> FuzzyError {
    parse(text, format)
        .err()
        .unwrap_or_else(|| panic!("accepted:\n{text}"))
}

#[test]
#[allow(clippy::too_many_lines)] // a table of malformed files and their messages
fn malformed_files_name_the_line_and_what_was_expected() {
    let fll = write(&Document::new(paper()), Format::Fll).unwrap();
    let fcl = write(&Document::new(paper()), Format::Fcl).unwrap();
    let replace_line = |text: &str, n: usize, with: &str| {
        let mut lines: Vec<&str> = text.lines().collect();
        lines[n - 1] = with;
        lines.join("\n")
    };
    let cases: Vec<(String, Format, usize, &str)> = vec![
        (
            replace_line(&fll, 4, "  range: -3 x"),
            Format::Fll,
            4,
            "expected a number, found \"x\"",
        ),
        (
            replace_line(&fll, 6, "  term: NB Triangle -3 -3"),
            Format::Fll,
            6,
            "Triangle takes 3 parameters, found 2",
        ),
        (
            replace_line(&fll, 6, "  term: NB Activated 1"),
            Format::Fll,
            6,
            "term class Activated has no counterpart",
        ),
        (
            replace_line(&fll, 3, "  colour: blue"),
            Format::Fll,
            3,
            "expected an input key",
        ),
        (
            replace_line(&fll, 3, "no colon here"),
            Format::Fll,
            3,
            "expected a 'key: value' line",
        ),
        (
            fll.replace(
                "rule: if e is NB and ec is NB",
                "rule: if e is NB or ec is NB and",
            ),
            Format::Fll,
            0,
            "expected the name of an input or output variable",
        ),
        (
            fll.replace(
                "rule: if e is NB and ec is NB",
                "rule: if e is very any and ec is NB",
            ),
            Format::Fll,
            0,
            "a hedge on 'any'",
        ),
        (
            fll.replace("conjunction: Minimum", "conjunction: TNormFunction"),
            Format::Fll,
            0,
            "conjunction 'TNormFunction'",
        ),
        (
            fll.replace("defuzzifier: Centroid 100", "defuzzifier: Centroid 0"),
            Format::Fll,
            0,
            "expected a resolution",
        ),
        (
            fll.replace("lock-previous: false", "lock-previous: maybe"),
            Format::Fll,
            0,
            "expected true or false, found \"maybe\"",
        ),
        (
            fcl.replace("DEFAULT := 0;", "DEFAULT := 0 | KEEP;"),
            Format::Fcl,
            0,
            "expected ';' or '| NC', found \"|\"",
        ),
        (
            fcl.replace("RANGE := (-3 .. 3);", "RANGE := (-3 , 3);"),
            Format::Fcl,
            0,
            "expected a range '(minimum .. maximum)'",
        ),
        (
            fcl.replace("METHOD : COG;", "METHOD : FOO;"),
            Format::Fcl,
            0,
            "METHOD 'FOO'",
        ),
        (
            fcl.replace(
                "TERM NM := (-3, 0) (-2, 1) (-1, 0);",
                "TERM NM := (-3, 0) (-2, 1.5) (-1, 0);",
            ),
            Format::Fcl,
            0,
            "a point list: discrete needs every degree in [0, 1]",
        ),
        (
            fcl.replace("END_FUNCTION_BLOCK", ""),
            Format::Fcl,
            0,
            "expected a section or END_FUNCTION_BLOCK",
        ),
        (
            fcl.replace("(* x", "")
                .replace("FUNCTION_BLOCK fuzzy_pid", "(* unclosed"),
            Format::Fcl,
            1,
            "'*)' closing the comment",
        ),
        (String::new(), Format::Fll, 0, "file is empty"),
        (
            "  \n# only a comment\n".into(),
            Format::Fll,
            0,
            "file is empty",
        ),
        ("(* nothing *)".into(), Format::Fcl, 0, "file is empty"),
    ];
    for (text, format, line, words) in cases {
        let e = parse_error(&text, format);
        let msg = e.to_string();
        assert!(msg.contains(words), "{format}: '{words}' not in: {msg}");
        if line > 0 {
            assert_eq!(e.line(), Some(line), "{format}: {msg}");
        } else if !words.contains("empty") {
            assert!(e.line().is_some(), "{format}: no line in {msg}");
        }
    }
}

#[test]
fn formats_by_extension() {
    assert_eq!(Format::from_extension("a/b.FLL"), Some(Format::Fll));
    assert_eq!(Format::from_extension("b.fcl"), Some(Format::Fcl));
    assert_eq!(Format::from_extension("b.fis"), Some(Format::Fis));
    assert_eq!(Format::from_extension("b.txt"), None);
    assert_eq!(Format::from_extension("fis"), None);
}

/// A system using every fuzzylite-only shape on inputs and outputs.
const FUZZYLITE_SHAPES: &str = "Engine: shapes
InputVariable: x
  range: 0.000 1.000
  lock-range: true
  term: R Rectangle 0.100 0.400
  term: S Spike 0.500 0.600
  term: C Cosine 0.700 0.500
  term: V Concave 0.900 1.000
  term: B Binary 0.300 -1.000
OutputVariable: y
  range: 0.000 1.000
  aggregation: Maximum
  defuzzifier: Centroid 200
  default: nan
  term: R Rectangle 0.050 0.300
  term: S Spike 0.400 0.300
  term: C Cosine 0.600 0.400
  term: V Concave 0.600 0.500
  term: B Binary 0.800 2.000
RuleBlock:
  conjunction: Minimum
  disjunction: Maximum
  implication: Minimum
  activation: General
  rule: if x is R then y is C
  rule: if x is S then y is V
  rule: if x is C then y is R
  rule: if x is V then y is S
  rule: if x is B then y is B
";

#[test]
fn fuzzylite_shapes_convert_and_evaluate() {
    let doc = parse(FUZZYLITE_SHAPES, Format::Fll).unwrap();
    let types: Vec<&str> = doc.system.outputs[0]
        .terms
        .iter()
        .map(|t| t.mf_type.as_str())
        .collect();
    assert_eq!(types, ["rectangle", "spike", "cosine", "concave", "binary"]);
    // FLL and FCL carry them and read back the same system.
    for f in [Format::Fll, Format::Fcl] {
        let text = write(&doc, f).unwrap();
        let back = parse(&text, f).unwrap_or_else(|e| panic!("{f}: {e}\n{text}"));
        assert_eq!(back.system.inputs, doc.system.inputs, "{f}");
        assert_eq!(back.system.outputs, doc.system.outputs, "{f}");
        assert_eq!(back.system.rules, doc.system.rules, "{f}");
    }
    // MATLAB has none of them.
    inexpressible(&doc, Format::Fis, "term 'R': fuzzylite's rectangle");
    // Exact (adaptive quadrature, panels at the jumps and kinks) agrees with fine sampling,
    // and midpoint:200 is fuzzylite's Σμx/Σμ.
    let opts = |r| EngineOptions {
        resolution: r,
        ..doc.options()
    };
    let exact = Engine::new(&doc.system, opts(Resolution::Exact)).unwrap();
    let fine = Engine::new(&doc.system, opts(Resolution::Midpoint(400_000))).unwrap();
    for i in 0..=40 {
        let x = [i as f64 / 40.0];
        let (a, ra) = exact.evaluate_once(&x).unwrap();
        let (b, rb) = fine.evaluate_once(&x).unwrap();
        assert_eq!(ra.fallback_outputs(), rb.fallback_outputs(), "x = {}", x[0]);
        if ra.fallback_outputs().is_empty() {
            assert!(
                (a[0] - b[0]).abs() < 2e-6,
                "x = {}: exact {} fine {}",
                x[0],
                a[0],
                b[0]
            );
        }
    }
}

//! fuzzylite's `Discrete` term: a polyline through its points, constant outside. Checked
//! against centroids worked out by hand, against fuzzylite's sampling, through FLL and FCL
//! and back, and refused by the .fis writer.

use spacearm_fuzzy::{
    Engine, EngineOptions, Format, FuzzyError, OutOfRange, Resolution, parse, write,
};

/// x: one Discrete term equal to x on [0, 1]; y: a Discrete rising to 1 at 1, falling to
/// 0.5 at 2, held at 0.5 to 4.
fn system(extra: &str) -> String {
    format!(
        "Engine: discrete
InputVariable: x
  range: 0.000 1.000
  lock-range: false
  term: a Discrete 0 0 1 1
OutputVariable: y
  range: 0.000 4.000
  aggregation: Maximum
  defuzzifier: Centroid 100
  default: nan
  term: d Discrete 0 0 1 1 2 0.5 4 0.5{extra}
RuleBlock:
  conjunction: Minimum
  disjunction: Maximum
  implication: Minimum
  activation: General
  rule: if x is a then y is d
"
    )
}

fn engine(text: &str, resolution: Resolution) -> Engine {
    let doc = parse(text, Format::Fll).unwrap();
    let options = EngineOptions {
        resolution,
        ..doc.options()
    };
    Engine::new(&doc.system, options).unwrap()
}

#[test]
fn exact_centroids_match_the_hand_worked_ones() {
    let e = engine(&system(""), Resolution::Exact);
    // Unclipped (x = 1): area 1/2 + 3/4 + 1 = 9/4, moment 1/3 + 13/12 + 3 = 53/12.
    let (y, _) = e.evaluate_once(&[1.0]).unwrap();
    assert!((y[0] - 53.0 / 27.0).abs() < 1e-14, "{}", y[0]);
    // Clipped at 1/2 (x = 1/2): area 1/8 + 7/4, moment 1/24 + 63/16, centroid 191/90.
    let (y, _) = e.evaluate_once(&[0.5]).unwrap();
    assert!((y[0] - 191.0 / 90.0).abs() < 1e-14, "{}", y[0]);
    // Clipped at 1/4: a ramp to 1/4 then flat; area 1/32 + 15/4 · 1/4, centroid by hand.
    let (y, _) = e.evaluate_once(&[0.25]).unwrap();
    let area = 0.25 * 0.25 / 2.0 + 0.25 * 3.75;
    let moment = 0.25f64.powi(3) / 3.0 + 0.25 * (16.0 - 0.0625) / 2.0;
    assert!((y[0] - moment / area).abs() < 1e-14, "{}", y[0]);
}

#[test]
fn sampling_converges_to_the_exact_centroid() {
    let exact = engine(&system(""), Resolution::Exact);
    let fine = engine(&system(""), Resolution::Midpoint(200_000));
    for x in [0.1, 0.3, 0.6, 0.9] {
        let (a, _) = exact.evaluate_once(&[x]).unwrap();
        let (b, _) = fine.evaluate_once(&[x]).unwrap();
        assert!((a[0] - b[0]).abs() < 1e-8, "{x}: {} vs {}", a[0], b[0]);
    }
}

#[test]
fn degrees_are_held_beyond_the_end_points() {
    // An input term whose ends are not 0: 0.25 before 0.2, 0.75 after 0.8, unclamped input.
    let text = system("").replace(
        "term: a Discrete 0 0 1 1",
        "term: a Discrete 0.2 0.25 0.8 0.75",
    );
    let doc = parse(&text, Format::Fll).unwrap();
    let options = EngineOptions {
        resolution: Resolution::Exact,
        out_of_range: OutOfRange::Unclamped,
        ..doc.options()
    };
    let e = Engine::new(&doc.system, options).unwrap();
    let held = engine(&system(""), Resolution::Exact);
    let (lo, _) = e.evaluate_once(&[-5.0]).unwrap();
    let (hi, _) = e.evaluate_once(&[7.0]).unwrap();
    let (mid, _) = e.evaluate_once(&[0.5]).unwrap();
    assert_eq!(lo, held.evaluate_once(&[0.25]).unwrap().0);
    assert_eq!(hi, held.evaluate_once(&[0.75]).unwrap().0);
    assert_eq!(mid, held.evaluate_once(&[0.5]).unwrap().0);
}

#[test]
fn a_jump_integrates_as_a_step() {
    // A Discrete with a vertical step at 2: 0 on [0, 2), 1 on (2, 4].
    let text = system("").replace(
        "term: d Discrete 0 0 1 1 2 0.5 4 0.5",
        "term: d Discrete 0 0 2 0 2 1 4 1",
    );
    let (y, _) = engine(&text, Resolution::Exact)
        .evaluate_once(&[1.0])
        .unwrap();
    assert!((y[0] - 3.0).abs() < 1e-14, "{}", y[0]);
}

#[test]
fn fll_and_fcl_round_trips_keep_every_bit() {
    // A general polyline goes to FCL as points; a triangle-shaped one as the class, so that
    // neither reads back as another function.
    let text = system("\n  term: t Discrete 1 0 2 1 3 0").replace(
        "rule: if x is a then y is d",
        "rule: if x is a then y is d\n  rule: if x is not a then y is t",
    );
    let doc = parse(&text, Format::Fll).unwrap();
    let fcl_text = write(&doc, Format::Fcl).unwrap();
    assert!(
        fcl_text.contains("(0, 0) (1, 1) (2, 0.5) (4, 0.5)"),
        "{fcl_text}"
    );
    assert!(fcl_text.contains("Discrete 1 0 2 1 3 0"), "{fcl_text}");
    let fcl = parse(&fcl_text, Format::Fcl).unwrap();
    let back = parse(&write(&fcl, Format::Fll).unwrap(), Format::Fll).unwrap();
    assert_eq!(fcl.system.outputs, doc.system.outputs);
    assert_eq!(back.system.inputs, doc.system.inputs);
    assert_eq!(back.system.outputs, doc.system.outputs);
    let options = EngineOptions {
        resolution: Resolution::Exact,
        ..doc.options()
    };
    let a = Engine::new(&doc.system, options.clone()).unwrap();
    let b = Engine::new(&back.system, options).unwrap();
    for k in 0..=20 {
        let x = [k as f64 / 20.0];
        assert_eq!(
            a.evaluate_once(&x).unwrap().0,
            b.evaluate_once(&x).unwrap().0
        );
    }
}

#[test]
fn fis_takes_the_shapes_matlab_has_and_refuses_the_others() {
    // `a` (0 0 1 1) is linsmf [0 1]; `d` is no MATLAB function.
    let doc = parse(&system(""), Format::Fll).unwrap();
    let err = write(&doc, Format::Fis).unwrap_err();
    let msg = err.to_string();
    assert!(matches!(err, FuzzyError::Inexpressible { .. }), "{msg}");
    assert!(
        msg.contains("term 'd'") && msg.contains("discrete") && msg.contains("triangle"),
        "{msg}"
    );
    // A triangle, a trapezoid and a ramp written as Discrete go as trimf, trapmf, linzmf and
    // evaluate the same: bit for bit exactly integrated, to rounding when sampled.
    let text = system("").replace(
        "term: d Discrete 0 0 1 1 2 0.5 4 0.5",
        "term: d Discrete 0 0 1 1 2 0\n  term: e Discrete 1 0 2 1 3 1 4 0\n  term: f Discrete 0 1 2 1 3 0",
    )
    .replace(
        "rule: if x is a then y is d",
        "rule: if x is a then y is d\n  rule: if x is not a then y is e\n  rule: if x is a then y is f with 0.5",
    );
    let doc = parse(&text, Format::Fll).unwrap();
    let fis = write(&doc, Format::Fis).unwrap();
    for shape in [
        "'linsmf',[0 1]",
        "'trimf',[0 1 2]",
        "'trapmf',[1 2 3 4]",
        "'linzmf',[2 3]",
    ] {
        assert!(fis.contains(shape), "{shape}: {fis}");
    }
    let back = parse(&fis, Format::Fis).unwrap();
    for resolution in [Resolution::Exact, Resolution::Midpoint(100)] {
        let options = EngineOptions {
            resolution,
            ..EngineOptions::default()
        };
        let a = Engine::new(&doc.system, options.clone()).unwrap();
        let b = Engine::new(&back.system, options).unwrap();
        for k in 0..=20 {
            let x = [k as f64 / 20.0];
            let (ya, yb) = (
                a.evaluate_once(&x).unwrap().0,
                b.evaluate_once(&x).unwrap().0,
            );
            if resolution == Resolution::Exact {
                assert_eq!(ya, yb, "{x:?}");
            } else {
                assert!((ya[0] - yb[0]).abs() < 1e-14, "{x:?}: {ya:?} {yb:?}");
            }
        }
    }
}

#[test]
fn bad_points_are_errors_naming_the_line() {
    for (term, why) in [
        ("Discrete 2 0.5 1 0.5", "sorted"),
        ("Discrete 0 0 1 1.5", "[0, 1]"),
        ("Discrete", "without points"),
        ("Discrete 0 0 1 1 0.5", "height"),
    ] {
        let text = system("").replace("Discrete 0 0 1 1\n", &format!("{term}\n"));
        let err = parse(&text, Format::Fll).unwrap_err();
        assert_eq!(err.line(), Some(5), "{term}: {err}");
        assert!(err.to_string().contains(why), "{term}: {err}");
    }
    // More points than the limit: refused before they are stored.
    let many: String = (0..2049).map(|i| format!(" {i} 0")).collect();
    let text = system("").replace("Discrete 0 0 1 1\n", &format!("Discrete{many}\n"));
    assert!(parse(&text, Format::Fll).is_err());
    // FCL point lists go through the same checks.
    let fcl = write(&parse(&system(""), Format::Fll).unwrap(), Format::Fcl)
        .unwrap()
        .replace("(2, 0.5) (4, 0.5)", "(2, 0.5) (1.5, 0.5)");
    let err = parse(&fcl, Format::Fcl).unwrap_err();
    assert!(
        err.line().is_some() && err.to_string().contains("sorted"),
        "{err}"
    );
}

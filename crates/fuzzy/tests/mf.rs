//! Every membership function against MATLAB's formula at known points, edges and degenerate
//! parameters. Expected values are worked out by hand from the formulas on the MathWorks
//! reference pages (and the toolbox's C evaluator for the degenerate cases).

use spacearm_fuzzy::{FuzzyError, MembershipFunction};

fn mf(t: &str, p: &[f64]) -> MembershipFunction {
    MembershipFunction::from_matlab(t, p, "v", "t").unwrap_or_else(|e| panic!("{t} {p:?}: {e}"))
}

fn check(t: &str, p: &[f64], cases: &[(f64, f64)]) {
    let m = mf(t, p);
    for &(x, want) in cases {
        let got = m.eval(x);
        assert!(
            (got - want).abs() <= 1e-15,
            "{t} {p:?} at {x}: got {got}, want {want}"
        );
    }
}

fn s(z: f64) -> f64 {
    1.0 / (1.0 + (-z).exp())
}

#[test]
fn trimf() {
    check(
        "trimf",
        &[1.0, 2.0, 4.0],
        &[
            (0.0, 0.0),
            (1.0, 0.0),
            (1.5, 0.5),
            (2.0, 1.0),
            (3.0, 0.5),
            (4.0, 0.0),
            (5.0, 0.0),
        ],
    );
    // a == b: a vertical left side, 1 at the peak itself.
    check(
        "trimf",
        &[1.0, 1.0, 3.0],
        &[(0.999, 0.0), (1.0, 1.0), (2.0, 0.5), (3.0, 0.0)],
    );
    // b == c.
    check(
        "trimf",
        &[1.0, 3.0, 3.0],
        &[(2.0, 0.5), (3.0, 1.0), (3.0001, 0.0)],
    );
    // a == b == c: 1 at that point only.
    check(
        "trimf",
        &[2.0, 2.0, 2.0],
        &[(2.0, 1.0), (2.1, 0.0), (1.9, 0.0)],
    );
}

#[test]
fn trapmf() {
    check(
        "trapmf",
        &[1.0, 2.0, 3.0, 5.0],
        &[
            (0.5, 0.0),
            (1.5, 0.5),
            (2.0, 1.0),
            (2.7, 1.0),
            (3.0, 1.0),
            (4.0, 0.5),
            (5.0, 0.0),
            (6.0, 0.0),
        ],
    );
    check(
        "trapmf",
        &[0.0, 0.0, 1.0, 2.0],
        &[(-0.1, 0.0), (0.0, 1.0), (1.5, 0.5)],
    );
    check(
        "trapmf",
        &[0.0, 1.0, 2.0, 2.0],
        &[(0.5, 0.5), (2.0, 1.0), (2.1, 0.0)],
    );
    // b > c: the ramps cross below 1 (MATLAB: "triangular with a maximum value less than 1").
    check(
        "trapmf",
        &[0.0, 2.0, 1.0, 3.0],
        &[(1.0, 0.5), (1.5, 0.75), (2.0, 0.5), (3.0, 0.0)],
    );
}

#[test]
fn gaussians() {
    check(
        "gaussmf",
        &[2.0, 5.0],
        &[(5.0, 1.0), (7.0, (-0.5f64).exp()), (1.0, (-2.0f64).exp())],
    );
    // The sign of sigma does not matter (it is squared).
    check("gaussmf", &[-2.0, 5.0], &[(7.0, (-0.5f64).exp())]);
    // Left shoulder below c1, flat between, right shoulder above c2.
    check(
        "gauss2mf",
        &[1.0, 0.0, 2.0, 3.0],
        &[
            (-1.0, (-0.5f64).exp()),
            (0.0, 1.0),
            (1.5, 1.0),
            (3.0, 1.0),
            (5.0, (-0.5f64).exp()),
        ],
    );
    // c1 > c2: both shoulders act in between, so the top is below 1.
    check("gauss2mf", &[1.0, 2.0, 1.0, 0.0], &[(1.0, (-1.0f64).exp())]);
}

#[test]
fn gbellmf() {
    check(
        "gbellmf",
        &[2.0, 4.0, 6.0],
        &[(6.0, 1.0), (8.0, 0.5), (4.0, 0.5), (10.0, 1.0 / 257.0)],
    );
    // b = 0: 1 / (1 + 1) everywhere, including the centre.
    check(
        "gbellmf",
        &[2.0, 0.0, 6.0],
        &[(6.0, 0.5), (8.0, 0.5), (100.0, 0.5)],
    );
    // b < 0: 0 at the centre, tends to 1 away from it.
    check(
        "gbellmf",
        &[2.0, -1.0, 6.0],
        &[(6.0, 0.0), (8.0, 0.5), (10.0, 0.8)],
    );
}

#[test]
fn sigmoids() {
    check(
        "sigmf",
        &[2.0, 4.0],
        &[(4.0, 0.5), (5.0, s(2.0)), (3.0, s(-2.0))],
    );
    check("sigmf", &[0.0, 4.0], &[(-10.0, 0.5), (10.0, 0.5)]);
    check(
        "dsigmf",
        &[5.0, 2.0, 5.0, 7.0],
        &[(4.5, s(12.5) - s(-12.5)), (2.0, 0.5 - s(-25.0))],
    );
    // dsigmf is the absolute difference: swapping the sigmoids gives the same values.
    check(
        "dsigmf",
        &[5.0, 7.0, 5.0, 2.0],
        &[(4.5, s(12.5) - s(-12.5))],
    );
    check(
        "psigmf",
        &[2.0, 3.0, -5.0, 8.0],
        &[(5.5, s(5.0) * s(12.5)), (3.0, 0.5 * s(25.0))],
    );
}

#[test]
fn spline_shapes() {
    // smf [1 8]: 2((x-a)/(b-a))^2 up to the midpoint, 1 - 2((x-b)/(b-a))^2 after.
    check(
        "smf",
        &[1.0, 8.0],
        &[
            (0.0, 0.0),
            (1.0, 0.0),
            (2.75, 0.125),
            (4.5, 0.5),
            (6.25, 0.875),
            (8.0, 1.0),
            (9.0, 1.0),
        ],
    );
    // a >= b: a step up at (a + b) / 2, the midpoint itself included.
    check("smf", &[3.0, 3.0], &[(2.999, 0.0), (3.0, 1.0)]);
    check("smf", &[4.0, 2.0], &[(2.9, 0.0), (3.0, 1.0), (3.5, 1.0)]);
    check(
        "zmf",
        &[3.0, 7.0],
        &[
            (2.0, 1.0),
            (3.0, 1.0),
            (4.0, 0.875),
            (5.0, 0.5),
            (6.0, 0.125),
            (7.0, 0.0),
            (8.0, 0.0),
        ],
    );
    check("zmf", &[3.0, 3.0], &[(3.0, 1.0), (3.001, 0.0)]);
    check("zmf", &[4.0, 2.0], &[(3.0, 1.0), (3.1, 0.0)]);
    // pimf = smf [a b] * zmf [c d].
    check(
        "pimf",
        &[1.0, 4.0, 5.0, 10.0],
        &[(0.0, 0.0), (2.5, 0.5), (4.5, 1.0), (7.5, 0.5), (10.0, 0.0)],
    );
}

#[test]
fn linear_saturations() {
    check(
        "linsmf",
        &[4.0, 6.0],
        &[(3.9, 0.0), (4.0, 0.0), (5.0, 0.5), (6.0, 1.0), (7.0, 1.0)],
    );
    check("linsmf", &[4.0, 4.0], &[(3.999, 0.0), (4.0, 1.0)]);
    check(
        "linzmf",
        &[4.0, 6.0],
        &[(3.9, 1.0), (4.0, 1.0), (5.0, 0.5), (6.0, 0.0), (7.0, 0.0)],
    );
    check("linzmf", &[4.0, 4.0], &[(3.999, 1.0), (4.0, 0.0)]);
}

#[test]
fn parameter_checks() {
    let e =
        |t: &str, p: &[f64]| MembershipFunction::from_matlab(t, p, "speed", "fast").unwrap_err();
    assert!(matches!(
        e("trimf", &[3.0, 2.0, 1.0]),
        FuzzyError::InvalidParameters { .. }
    ));
    assert!(matches!(
        e("trapmf", &[2.0, 1.0, 3.0, 4.0]),
        FuzzyError::InvalidParameters { .. }
    ));
    assert!(matches!(
        e("trapmf", &[0.0, 1.0, 4.0, 3.0]),
        FuzzyError::InvalidParameters { .. }
    ));
    assert!(matches!(
        e("gaussmf", &[0.0, 1.0]),
        FuzzyError::InvalidParameters { .. }
    ));
    assert!(matches!(
        e("gauss2mf", &[1.0, 0.0, 0.0, 1.0]),
        FuzzyError::InvalidParameters { .. }
    ));
    assert!(matches!(
        e("gbellmf", &[0.0, 1.0, 1.0]),
        FuzzyError::InvalidParameters { .. }
    ));
    assert!(matches!(
        e("linsmf", &[6.0, 4.0]),
        FuzzyError::InvalidParameters { .. }
    ));
    assert!(matches!(
        e("linzmf", &[6.0, 4.0]),
        FuzzyError::InvalidParameters { .. }
    ));
    assert!(matches!(
        e("trimf", &[0.0, f64::NAN, 1.0]),
        FuzzyError::InvalidParameters { .. }
    ));
    let count = e("trimf", &[0.0, 1.0]);
    assert_eq!(
        count,
        FuzzyError::ParameterCount {
            variable: "speed".into(),
            term: "fast".into(),
            mf_type: "trimf".into(),
            expected: 3,
            found: 2
        }
    );
    assert!(
        count
            .to_string()
            .contains("trimf takes 3 parameters, found 2")
    );
    assert!(matches!(
        e("blobmf", &[0.0]),
        FuzzyError::UnknownMembershipFunction { .. }
    ));
}

#[test]
fn names_and_params_round_trip() {
    for (t, p) in [
        ("trimf", vec![0.0, 1.0, 2.0]),
        ("trapmf", vec![0.0, 1.0, 2.0, 3.0]),
        ("gaussmf", vec![1.0, 0.0]),
        ("gauss2mf", vec![1.0, 0.0, 2.0, 1.0]),
        ("gbellmf", vec![1.0, 2.0, 3.0]),
        ("sigmf", vec![1.0, 2.0]),
        ("dsigmf", vec![1.0, 2.0, 3.0, 4.0]),
        ("psigmf", vec![1.0, 2.0, -3.0, 4.0]),
        ("zmf", vec![1.0, 2.0]),
        ("smf", vec![1.0, 2.0]),
        ("pimf", vec![1.0, 2.0, 3.0, 4.0]),
        ("linsmf", vec![1.0, 2.0]),
        ("linzmf", vec![1.0, 2.0]),
    ] {
        let m = mf(t, &p);
        assert_eq!(m.matlab_name(), t);
        assert_eq!(m.params(), p);
    }
}

/// fuzzylite's own shapes, from the formulas of its term classes.
#[test]
fn fuzzylite_shapes() {
    check(
        "rectangle",
        &[1.0, 2.0],
        &[(0.5, 0.0), (1.0, 1.0), (1.5, 1.0), (2.0, 1.0), (2.5, 0.0)],
    );
    // Spike: exp(-|10 (x - c) / w|).
    check(
        "spike",
        &[1.0, 2.0],
        &[
            (1.0, 1.0),
            (1.2, (-1.0f64).exp()),
            (0.8, (-1.0f64).exp()),
            (2.0, (-5.0f64).exp()),
        ],
    );
    // Cosine: (1 + cos(2π (x - c) / w)) / 2 on [c - w/2, c + w/2].
    check(
        "cosine",
        &[1.0, 2.0],
        &[
            (-0.5, 0.0),
            (0.0, 0.0),
            (0.5, 0.5),
            (1.0, 1.0),
            (1.5, 0.5),
            (2.0, 0.0),
            (2.5, 0.0),
        ],
    );
    // Concave increasing (i <= e): (e - i) / (2e - i - x) below e, 1 from e.
    check(
        "concave",
        &[1.0, 2.0],
        &[
            (2.0, 1.0),
            (3.0, 1.0),
            (1.0, 0.5),
            (0.0, 1.0 / 3.0),
            (-2.0, 0.2),
        ],
    );
    // Concave decreasing (i > e): (i - e) / (i - 2e + x) above e, 1 up to e.
    check(
        "concave",
        &[2.0, 1.0],
        &[
            (1.0, 1.0),
            (0.0, 1.0),
            (2.0, 0.5),
            (3.0, 1.0 / 3.0),
            (5.0, 0.2),
        ],
    );
    // i = e: a step up at e.
    check(
        "concave",
        &[1.0, 1.0],
        &[(0.5, 0.0), (1.0, 1.0), (2.0, 1.0)],
    );
    check("binary", &[1.0, 5.0], &[(0.5, 0.0), (1.0, 1.0), (9.0, 1.0)]);
    check(
        "binary",
        &[1.0, -5.0],
        &[(0.5, 1.0), (1.0, 1.0), (1.5, 0.0)],
    );
}

#[test]
fn fuzzylite_shapes_symmetry_and_checks() {
    // Spike and Cosine are symmetric about their centre; a negative Spike width is its mirror.
    let (sp, co, neg) = (
        mf("spike", &[0.3, 0.7]),
        mf("cosine", &[0.3, 0.7]),
        mf("spike", &[0.3, -0.7]),
    );
    for i in 0..50 {
        let d = i as f64 * 0.01;
        assert!(
            (sp.eval(0.3 + d) - sp.eval(0.3 - d)).abs() <= 1e-15,
            "spike at ±{d}"
        );
        assert_eq!(sp.eval(0.3 + d), neg.eval(0.3 + d));
        assert!(
            (co.eval(0.3 + d) - co.eval(0.3 - d)).abs() <= 1e-15,
            "cosine at ±{d}"
        );
    }
    // Concave mirrored: concave [i e] at x equals concave [-i -e] at -x.
    let (up, down) = (mf("concave", &[0.25, 0.85]), mf("concave", &[-0.25, -0.85]));
    for i in 0..40 {
        let x = -1.0 + i as f64 * 0.05;
        assert!(
            (up.eval(x) - down.eval(-x)).abs() <= 1e-15,
            "concave at {x}"
        );
    }
    assert_eq!(co.zero_outside(), Some((0.3 - 0.35, 0.3 + 0.35)));
    assert_eq!(
        mf("rectangle", &[1.0, 2.0]).zero_outside(),
        Some((1.0, 2.0))
    );
    let e = |t: &str, p: &[f64]| MembershipFunction::from_matlab(t, p, "v", "t").unwrap_err();
    for (t, p) in [
        ("rectangle", [2.0, 1.0]),
        ("spike", [0.0, 0.0]),
        ("cosine", [0.0, 0.0]),
        ("cosine", [0.0, -1.0]),
        ("binary", [1.0, 1.0]),
    ] {
        assert!(
            matches!(e(t, &p), FuzzyError::InvalidParameters { .. }),
            "{t} {p:?}"
        );
    }
    assert!(matches!(
        e("spike", &[0.0]),
        FuzzyError::ParameterCount { .. }
    ));
    for t in ["rectangle", "spike", "cosine", "concave", "binary"] {
        let m = mf(t, &[1.0, 2.0]);
        assert_eq!(m.matlab_name(), t);
        assert_eq!(m.params(), vec![1.0, 2.0]);
    }
}

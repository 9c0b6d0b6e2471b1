//! Ranges near the ends of what f64 carries give the right answers, never NaN, a wrong
//! number with success, or "no rule fired" where a rule fires (issue 7, item 11).

use crate::common;

use common::*;
use proptest::prelude::*;
use spacearm_fuzzy::{Engine, EngineOptions, FuzzyError, FuzzySystem, Resolution, Term};

const RESOLUTIONS: [Resolution; 3] = [
    Resolution::Exact,
    Resolution::Matlab(101),
    Resolution::Midpoint(100),
];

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

/// Output range [-r, r] with one triangle [0.2r 0.4r 0.6r]; the input's value is the firing
/// strength. Whatever the strength, the clipped triangle is symmetric about 0.4r, and so is
/// its sampled version on either grid: the centroid is 0.4r.
fn triangle_at(r: f64) -> FuzzySystem {
    single_rule(
        [-r, r],
        vec![term("t", "trimf", &[0.2 * r, 0.4 * r, 0.6 * r])],
        1,
    )
}

#[test]
fn huge_output_ranges_give_the_centroid() {
    // ±8.9e307 gave a wrong answer at matlab resolution, ±1e308 "no rule fired", anything
    // beyond ~1e160 NaN in exact mode.
    for r in [
        1e150,
        1e160,
        1e200,
        1e300,
        8.9e307,
        1e308,
        2f64.powi(1023),
        f64::MAX,
    ] {
        let s = triangle_at(r);
        for resolution in RESOLUTIONS {
            let e = engine(&s, resolution);
            for x in [1.0, 0.5, 0.01] {
                let (y, ev) = e.evaluate_once(&[x]).unwrap();
                assert!(
                    ev.fallback_outputs().is_empty(),
                    "±{r:e} {resolution} at {x}"
                );
                assert!(
                    (y[0] / r - 0.4).abs() < 1e-12,
                    "±{r:e} {resolution} at {x}: {:e}",
                    y[0]
                );
            }
        }
    }
}

#[test]
fn tiny_output_ranges_give_the_centroid() {
    // The moments of a range of 1e-200 are ~1e-400: they underflowed to 0 (centroid 0).
    for (r, tol) in [
        (1e-150, 1e-12),
        (1e-200, 1e-12),
        (1e-300, 1e-12),
        (1e-310, 1e-9),
    ] {
        let s = triangle_at(r);
        for resolution in RESOLUTIONS {
            let (y, ev) = engine(&s, resolution).evaluate_once(&[0.7]).unwrap();
            assert!(ev.fallback_outputs().is_empty(), "±{r:e} {resolution}");
            assert!(
                (y[0] / r - 0.4).abs() < tol,
                "±{r:e} {resolution}: {:e}",
                y[0]
            );
        }
    }
}

/// A Sugeno system whose only rule's firing strength is its input term's membership at x,
/// with output 1 and weighted sum: the output is that membership.
fn membership_probe(range: [f64; 2], t: Term) -> FuzzySystem {
    let mut s = FuzzySystem::sugeno("probe");
    s.defuzz_method = "wtsum".into();
    s.inputs = vec![input("x", range, vec![t])];
    s.outputs = vec![output(
        "y",
        [0.0, 1.0],
        vec![term("one", "constant", &[1.0])],
    )];
    s.rules = vec![rule(&[1], &[1], 1.0, false)];
    s
}

#[test]
fn huge_input_ranges_evaluate_their_terms() {
    let m = f64::MAX;
    // A Gaussian of width MAX centred at -MAX, at x = MAX: two widths away, exp(-2). The
    // difference x - c overflowed, and the rule did not fire.
    let s = membership_probe([-m, m], term("g", "gaussmf", &[m, -m]));
    let (y, ev) = Engine::new(&s, EngineOptions::default())
        .unwrap()
        .evaluate_once(&[m])
        .unwrap();
    assert!(ev.fallback_outputs().is_empty());
    assert_eq!(y[0], (-2.0f64).exp());
    // A ramp from -MAX up to MAX: 1/2 at 0, 3/4 at MAX/2 (b - a overflowed).
    let s = membership_probe([-m, m], term("t", "trimf", &[-m, m, m]));
    let e = Engine::new(&s, EngineOptions::default()).unwrap();
    assert_eq!(e.evaluate_once(&[0.0]).unwrap().0[0], 0.5);
    assert!((e.evaluate_once(&[m / 2.0]).unwrap().0[0] - 0.75).abs() < 1e-15);
}

/// Parameters so far apart that their difference overflows, on a range that does not allow
/// rescaling them: a clear error, not a ramp that evaluates to 0 or NaN.
#[test]
fn parameter_differences_that_overflow_are_an_error() {
    let s = membership_probe(
        [0.0, 1.0],
        term("t", "trimf", &[-1.7e308, 1.7e308, 1.7e308]),
    );
    let e = Engine::new(&s, EngineOptions::default()).unwrap_err();
    assert!(matches!(e, FuzzyError::OutOfScale { .. }), "{e:?}");
    let msg = e.to_string();
    assert!(
        msg.starts_with("variable 'x': term 't' with parameters [-1.7e308 1.7e308 1.7e308]")
            && msg.contains("on the range [0 1]")
            && msg.contains("difference overflows"),
        "{msg}"
    );
    // Far-apart parameters that are never subtracted are fine: a trapezoid's feet (only each
    // flank's width is divided by), a step (smf with a >= b).
    for (t, at, want) in [
        (
            term("wide", "trapmf", &[-1.7e308, -1.6e308, 1.6e308, 1.7e308]),
            0.5,
            1.0,
        ),
        (term("step", "smf", &[1.7e308, -1.7e308]), 0.5, 1.0),
        (term("step", "smf", &[1.7e308, -1.7e308]), 0.0, 1.0),
    ] {
        let e = Engine::new(&membership_probe([0.0, 1.0], t), EngineOptions::default()).unwrap();
        assert_eq!(e.evaluate_once(&[at]).unwrap().0[0], want);
    }
    // An output term whose parameters are 2^700 times its range: rescaling the range up
    // would make them infinite.
    let s = single_rule(
        [0.0, 1e-200],
        vec![term("far", "gaussmf", &[1e-201, 1e300])],
        1,
    );
    let msg = Engine::new(&s, EngineOptions::default())
        .unwrap_err()
        .to_string();
    assert!(
        msg.starts_with("variable 'y': term 'far'") && msg.contains("[0 1e-200]"),
        "{msg}"
    );
}

/// The middle of a range near MAX is finite: (lo + hi) / 2 overflowed, so a Sugeno output
/// whose rules did not fire was an error instead of its default.
#[test]
fn defaults_of_huge_ranges_are_finite() {
    let mut s = membership_probe([0.0, 1.0], term("t", "trimf", &[0.5, 0.6, 0.7]));
    s.outputs[0].range = [1e308, 1.7e308];
    let (y, ev) = Engine::new(&s, EngineOptions::default())
        .unwrap()
        .evaluate_once(&[0.0])
        .unwrap();
    assert!(ev.no_rule_fired.contains(0));
    assert_eq!(y[0], 1.35e308);
}

/// A term of kind `kind` on [lo, lo + w], from unit random numbers.
fn term_of(kind: usize, lo: f64, w: f64, u: &[f64]) -> Term {
    let mut p: Vec<f64> = u[..4].iter().map(|v| lo - 0.2 * w + 1.4 * w * v).collect();
    p.sort_by(f64::total_cmp);
    let width = 0.05 * w + 0.45 * w * u[4];
    let slope = (1.0 + 9.0 * u[5]) / w;
    let (name, params) = match kind {
        0 => ("trimf", p[..3].to_vec()),
        1 => ("trapmf", p),
        2 => ("linsmf", p[..2].to_vec()),
        3 => ("linzmf", p[..2].to_vec()),
        4 => ("gaussmf", vec![width, p[1]]),
        5 => ("gbellmf", vec![width, 0.5 + 3.0 * u[5], p[1]]),
        6 => ("sigmf", vec![-slope, p[2]]),
        7 => ("dsigmf", vec![slope, p[0], 2.0 * slope, p[3]]),
        8 => ("smf", p[1..3].to_vec()),
        9 => ("pimf", p),
        _ => ("gauss2mf", vec![width, p[1], width, p[2]]),
    };
    term("t", name, &params)
}

/// A random Mamdani system on ranges of size 1-20 near the origin.
fn system() -> impl Strategy<Value = FuzzySystem> {
    let var = (
        -10.0..10.0f64,
        1.0..20.0f64,
        prop::collection::vec((0..11usize, prop::collection::vec(0.0..1.0f64, 6)), 1..=3),
    );
    let methods = (
        prop::sample::select(&["min", "prod"][..]),
        prop::sample::select(&["min", "prod"][..]),
        prop::sample::select(&["max", "sum", "probor"][..]),
        prop::sample::select(&["centroid", "bisector", "mom", "som", "lom"][..]),
    );
    let rules = prop::collection::vec(
        (
            prop::collection::vec(-3..=3i32, 2),
            -4..=4i32,
            0.1..=1.0f64,
            any::<bool>(),
        ),
        1..=6,
    );
    (prop::collection::vec(var.clone(), 2), var, methods, rules).prop_map(
        |(ins, out, (and, imp, agg, defuzz), rules)| {
            let vars = |(lo, w, terms): (f64, f64, Vec<(usize, Vec<f64>)>)| {
                let t: Vec<Term> = terms.iter().map(|(k, u)| term_of(*k, lo, w, u)).collect();
                ([lo, lo + w], t)
            };
            let mut s = FuzzySystem::mamdani("random");
            for (i, v) in ins.into_iter().enumerate() {
                let (range, terms) = vars(v);
                s.inputs.push(input(&format!("in{i}"), range, terms));
            }
            let (range, terms) = vars(out);
            s.outputs.push(output("out", range, terms));
            (s.and_method, s.implication_method) = (and.into(), imp.into());
            (s.aggregation_method, s.defuzz_method) = (agg.into(), defuzz.into());
            let clamp = |i: i32, n: usize| i.clamp(-(n as i32), n as i32);
            for (a, c, w, or) in rules {
                let mut a: Vec<i32> = a
                    .iter()
                    .zip(&s.inputs)
                    .map(|(&i, v)| clamp(i, v.terms.len()))
                    .collect();
                if a.iter().all(|&i| i == 0) {
                    a[0] = 1;
                }
                let c = clamp(c, s.outputs[0].terms.len());
                s.rules.push(rule(&a, &[c], w, or));
            }
            s
        },
    )
}

/// The same system on axes stretched by `s` (a power of two): positions and widths times s,
/// sigmoid slopes divided by it.
fn stretched(sys: &FuzzySystem, s: f64) -> FuzzySystem {
    let stretch = |t: &Term| {
        let mut t = t.clone();
        for (i, p) in t.params.iter_mut().enumerate() {
            let slope = match t.mf_type.as_str() {
                "sigmf" | "dsigmf" | "psigmf" => i % 2 == 0,
                _ => false,
            };
            let exponent = t.mf_type == "gbellmf" && i == 1;
            if slope {
                *p /= s;
            } else if !exponent {
                *p *= s;
            }
        }
        t
    };
    let mut out = sys.clone();
    for v in &mut out.inputs {
        v.range = v.range.map(|x| x * s);
        v.terms = v.terms.iter().map(stretch).collect();
    }
    for v in &mut out.outputs {
        v.range = v.range.map(|x| x * s);
        v.terms = v.terms.iter().map(stretch).collect();
    }
    out
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 96, ..ProptestConfig::default() })]

    /// Fuzzy inference commutes with the units: the same system with every length times 2^k,
    /// evaluated at inputs times 2^k, gives the outputs times 2^k, bit for bit (multiplying
    /// by a power of two is exact), in every resolution and for k far beyond the range where
    /// squares and moments of the coordinates fit in f64.
    #[test]
    fn stretching_the_axes_by_a_power_of_two_stretches_the_outputs(
        sys in system(),
        k in prop_oneof![-950..-400i32, -400..400i32, 400..1010i32],
        raw in prop::collection::vec(0.0..1.0f64, 6),
    ) {
        let s = 2f64.powi(k);
        let big = stretched(&sys, s);
        for resolution in RESOLUTIONS {
            let (unit, scaled) = (engine(&sys, resolution), engine(&big, resolution));
            for u in raw.chunks(2) {
                let x: Vec<f64> = u.iter().zip(&sys.inputs)
                    .map(|(u, v)| v.range[0] + (1.4 * u - 0.2) * (v.range[1] - v.range[0]))
                    .collect();
                let xs: Vec<f64> = x.iter().map(|x| x * s).collect();
                let (y0, ev0) = unit.evaluate_once(&x).unwrap();
                let (y1, ev1) = scaled.evaluate_once(&xs).unwrap();
                prop_assert_eq!(ev0, ev1, "{} {:?}", resolution, x);
                prop_assert_eq!(
                    (y0[0] * s).to_bits(), y1[0].to_bits(),
                    "{} at {:?}: {:e} · 2^{} vs {:e}", resolution, x, y0[0], k, y1[0]
                );
            }
        }
    }
}

/// A sigmoid of slope 0 is 1/2 everywhere, also at an unclamped input so far away that
/// x − c overflows (0 · ∞ was NaN, and the rule did not fire).
#[test]
fn flat_sigmoids_stay_flat_far_away() {
    let s = membership_probe([0.0, 1.0], term("flat", "sigmf", &[0.0, -1e308]));
    let opts = EngineOptions {
        out_of_range: spacearm_fuzzy::OutOfRange::Unclamped,
        ..Default::default()
    };
    let e = Engine::new(&s, opts).unwrap();
    for x in [0.5, f64::MAX] {
        let (y, ev) = e.evaluate_once(&[x]).unwrap();
        assert!(ev.fallback_outputs().is_empty(), "{x:e}");
        assert_eq!(y[0], 0.5, "{x:e}");
    }
}

/// Issue 20, item 6: a term of ordinary size in an output range of ±1e300 gave the centroid 0
/// (exit 0) for 0.75: the axis was rescaled for the range, by 2^−596, and the term's first
/// moment underflowed. Its centroid is its own, whatever the range around it.
#[test]
fn ordinary_terms_in_huge_output_ranges_give_their_centroid() {
    for r in [1.0, 1e250, 1e300, 1e307, 1e308, f64::MAX] {
        let s = single_rule([-r, r], vec![term("b", "trimf", &[0.5, 0.75, 1.0])], 1);
        let e = engine(&s, Resolution::Exact);
        for x in [1.0, 0.5, 1e-3] {
            let (y, ev) = e.evaluate_once(&[x]).unwrap();
            assert!(ev.fallback_outputs().is_empty(), "±{r:e} at {x}");
            // Isosceles: every clipped version is symmetric about its peak.
            assert!((y[0] - 0.75).abs() < 1e-15, "±{r:e} at {x}: {:e}", y[0]);
        }
    }
}

/// The same for a Gaussian, which is nowhere 0 but negligible far from its centre: of width
/// 0.1 in a range of ±1e300 its centroid came out 0 for 0.75.
#[test]
fn gaussians_in_huge_output_ranges_give_their_centroid() {
    for r in [2.0, 1e250, 1e300, f64::MAX] {
        let s = single_rule([-r, r], vec![term("g", "gaussmf", &[0.1, 0.75])], 1);
        let e = engine(&s, Resolution::Exact);
        for x in [1.0, 0.5] {
            let (y, ev) = e.evaluate_once(&[x]).unwrap();
            assert!(ev.fallback_outputs().is_empty(), "±{r:e} at {x}");
            // Symmetric about its centre, clipped or not (its tails beyond ±2 are below 1e-100).
            assert!((y[0] - 0.75).abs() < 1e-12, "±{r:e} at {x}: {:e}", y[0]);
        }
    }
}

/// Terms on scales that no one power of two can carry together (a term over ±1e300 beside
/// one of width 0.5: 2^−484 and more would underflow the narrow one's moments, 2^−596 and
/// less overflow the wide one's): an error naming the narrow term, not a centroid of 0.
#[test]
fn terms_that_no_rescaling_carries_together_are_an_error() {
    let mut s = single_rule(
        [-1e300, 1e300],
        vec![
            term("wide", "trimf", &[-1e300, 0.0, 1e300]),
            term("narrow", "trimf", &[0.5, 0.75, 1.0]),
        ],
        2,
    );
    s.rules.push(rule(&[-1], &[1], 1.0, false));
    let e = Engine::new(&s, EngineOptions::default()).unwrap_err();
    assert!(matches!(e, FuzzyError::OutOfScale { .. }), "{e:?}");
    let msg = e.to_string();
    assert!(
        msg.starts_with("variable 'y': term 'narrow'") && msg.contains("midpoint:N"),
        "{msg}"
    );
    // Sampled, the grid is the range's: the same system is evaluated (a grid point may miss
    // the narrow term, which is reported as an empty output set).
    assert!(
        Engine::new(
            &s,
            EngineOptions {
                resolution: Resolution::Midpoint(100),
                ..Default::default()
            }
        )
        .is_ok()
    );
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 256, ..ProptestConfig::default() })]

    /// The exact centroid at every scale from 1e-300 to 1e300, and in output ranges up to 1e300
    /// times wider than the terms: an isosceles triangle clipped at any level has its peak as
    /// centroid, and any triangle fully fired has the mean of its corners.
    #[test]
    fn the_exact_centroid_scales_with_the_terms(
        scale_exp in -300i32..=300,
        scale_mantissa in 1.0f64..10.0,
        wider_exp in 0i32..=300,
        peak in -0.5f64..0.5,
        (left, right) in (0.01f64..0.5, 0.01f64..0.5),
        level in 0.001f64..1.0,
    ) {
        let s = scale_mantissa * 10f64.powi(scale_exp);
        // The range: the terms' scale times 10^wider_exp, within f64.
        let half = (s * 10f64.powi(wider_exp)).min(1e308).max(s);
        let fired = |a: f64, b: f64, c: f64, x: f64| {
            let sys = single_rule([-half, half], vec![term("t", "trimf", &[a, b, c])], 1);
            let (y, ev) = engine(&sys, Resolution::Exact).evaluate_once(&[x]).unwrap();
            assert!(ev.fallback_outputs().is_empty());
            y[0]
        };
        let (b, d) = (peak * s, left * s);
        let y = fired(b - d, b, b + d, level);
        prop_assert!((y - b).abs() <= 1e-12 * s, "{y:e} for {b:e} (±{half:e})");
        let (a, c) = (b - left * s, b + right * s);
        let y = fired(a, b, c, 1.0);
        let mean = a / 3.0 + b / 3.0 + c / 3.0;
        prop_assert!((y - mean).abs() <= 1e-12 * s, "{y:e} for {mean:e} (±{half:e})");
    }
}

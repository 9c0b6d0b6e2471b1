//! Properties over random systems: outputs stay in range and are never NaN, files round-trip
//! bit for bit, rule order does not matter, exact integration agrees with fine sampling, and
//! antisymmetric rule tables give odd outputs.

use crate::common;

use common::*;
use proptest::prelude::*;
use spacearm_fuzzy::{Engine, EngineOptions, FuzzySystem, Resolution, Rule, Term, parse_fis};

const PL_TYPES: [&str; 4] = ["trimf", "trapmf", "linsmf", "linzmf"];
const SMOOTH_TYPES: [&str; 9] = [
    "gaussmf", "gauss2mf", "gbellmf", "sigmf", "dsigmf", "psigmf", "zmf", "smf", "pimf",
];

/// Sorted distinct-ish points spread over (and a little beyond) [lo, hi].
fn sorted_points(lo: f64, hi: f64, n: usize) -> impl Strategy<Value = Vec<f64>> {
    let w = hi - lo;
    prop::collection::vec(lo - 0.2 * w..hi + 0.2 * w, n).prop_map(|mut v| {
        v.sort_by(f64::total_cmp);
        v
    })
}

fn term_of(kind: &'static str, lo: f64, hi: f64) -> BoxedStrategy<Term> {
    let w = hi - lo;
    let c = lo..hi;
    let width = 0.05 * w..0.5 * w;
    let slope = 1.0 / w..10.0 / w;
    match kind {
        "trimf" => sorted_points(lo, hi, 3)
            .prop_map(|p| term("t", "trimf", &p))
            .boxed(),
        "trapmf" => sorted_points(lo, hi, 4)
            .prop_map(|p| term("t", "trapmf", &p))
            .boxed(),
        "linsmf" | "linzmf" | "zmf" | "smf" => sorted_points(lo, hi, 2)
            .prop_map(move |p| term("t", kind, &p))
            .boxed(),
        "pimf" => sorted_points(lo, hi, 4)
            .prop_map(|p| term("t", "pimf", &p))
            .boxed(),
        "gaussmf" => (width, c)
            .prop_map(|(s, c)| term("t", "gaussmf", &[s, c]))
            .boxed(),
        "gauss2mf" => (width.clone(), sorted_points(lo, hi, 2), width)
            .prop_map(|(s1, p, s2)| term("t", "gauss2mf", &[s1, p[0], s2, p[1]]))
            .boxed(),
        "gbellmf" => (width, 0.5..4.0, c)
            .prop_map(|(a, b, c)| term("t", "gbellmf", &[a, b, c]))
            .boxed(),
        "sigmf" => (slope, any::<bool>(), c)
            .prop_map(|(a, neg, c)| term("t", "sigmf", &[if neg { -a } else { a }, c]))
            .boxed(),
        "dsigmf" | "psigmf" => (slope.clone(), sorted_points(lo, hi, 2), slope)
            .prop_map(move |(a1, p, a2)| {
                let a2 = if kind == "psigmf" { -a2 } else { a2 };
                term("t", kind, &[a1, p[0], a2, p[1]])
            })
            .boxed(),
        _ => unreachable!(),
    }
}

fn terms(
    lo: f64,
    hi: f64,
    kinds: &'static [&'static str],
    n: std::ops::RangeInclusive<usize>,
) -> BoxedStrategy<Vec<Term>> {
    prop::collection::vec(
        prop::sample::select(kinds).prop_flat_map(move |k| term_of(k, lo, hi)),
        n,
    )
    .prop_map(|mut ts| {
        for (i, t) in ts.iter_mut().enumerate() {
            t.name = format!("T{i}");
        }
        ts
    })
    .boxed()
}

fn range() -> impl Strategy<Value = [f64; 2]> {
    (-10.0..10.0f64, 0.5..20.0f64).prop_map(|(lo, w)| [lo, lo + w])
}

/// A random Mamdani system whose output terms are drawn from `out_kinds`.
fn mamdani(out_kinds: &'static [&'static str]) -> impl Strategy<Value = FuzzySystem> {
    let all: &'static [&'static str] = &[
        "trimf", "trapmf", "linsmf", "linzmf", "gaussmf", "gauss2mf", "gbellmf", "sigmf", "dsigmf",
        "psigmf", "zmf", "smf", "pimf",
    ];
    let inputs = prop::collection::vec(
        range().prop_flat_map(move |r| (Just(r), terms(r[0], r[1], all, 1..=4))),
        1..=3,
    );
    let outputs = prop::collection::vec(
        range().prop_flat_map(move |r| (Just(r), terms(r[0], r[1], out_kinds, 1..=4))),
        1..=2,
    );
    let methods = (
        prop::sample::select(&["min", "prod"][..]),
        prop::sample::select(&["max", "probor"][..]),
        prop::sample::select(&["min", "prod"][..]),
        prop::sample::select(&["max", "sum", "probor"][..]),
        prop::sample::select(&["centroid", "bisector", "mom", "som", "lom"][..]),
    );
    (inputs, outputs, methods)
        .prop_flat_map(|(inputs, outputs, methods)| {
            let in_terms: Vec<i32> = inputs.iter().map(|(_, t)| t.len() as i32).collect();
            let out_terms: Vec<i32> = outputs.iter().map(|(_, t)| t.len() as i32).collect();
            let rule = (
                in_terms.iter().map(|&n| -n..=n).collect::<Vec<_>>(),
                out_terms.iter().map(|&n| -n..=n).collect::<Vec<_>>(),
                prop_oneof![Just(1.0), Just(0.5), 0.0..=1.0f64],
                any::<bool>(),
            )
                .prop_map(|(mut a, c, w, or)| {
                    if a.iter().all(|&x| x == 0) {
                        a[0] = 1;
                    }
                    rule(&a, &c, w, or)
                });
            let rules = prop::collection::vec(rule, 1..=8);
            (Just((inputs, outputs, methods)), rules)
        })
        .prop_map(|((inputs, outputs, (and, or, imp, agg, defuzz)), rules)| {
            let mut s = FuzzySystem::mamdani("random");
            s.inputs = inputs
                .into_iter()
                .enumerate()
                .map(|(i, (r, t))| input(&format!("in{i}"), r, t))
                .collect();
            s.outputs = outputs
                .into_iter()
                .enumerate()
                .map(|(i, (r, t))| output(&format!("out{i}"), r, t))
                .collect();
            (
                s.and_method,
                s.or_method,
                s.implication_method,
                s.aggregation_method,
                s.defuzz_method,
            ) = (and.into(), or.into(), imp.into(), agg.into(), defuzz.into());
            s.rules = rules;
            s
        })
}

/// Points to evaluate at: inside each input's range, some a little outside.
fn points(s: &FuzzySystem, raw: &[f64]) -> Vec<Vec<f64>> {
    raw.chunks(s.inputs.len())
        .filter(|c| c.len() == s.inputs.len())
        .map(|c| {
            c.iter()
                .zip(&s.inputs)
                .map(|(u, v)| v.range[0] + u * (v.range[1] - v.range[0]))
                .collect()
        })
        .collect()
}

fn engine(s: &FuzzySystem, resolution: Resolution) -> Engine {
    Engine::new(
        s,
        EngineOptions {
            resolution,
            ..Default::default()
        },
    )
    .unwrap_or_else(|e| panic!("{e}\n{}", s.to_fis()))
}

fn same_bits(a: &FuzzySystem, b: &FuzzySystem) -> bool {
    let bits = |v: &[f64]| v.iter().map(|x| x.to_bits()).collect::<Vec<_>>();
    a == b
        && a.inputs.iter().zip(&b.inputs).all(|(x, y)| {
            bits(&x.range) == bits(&y.range)
                && x.terms
                    .iter()
                    .zip(&y.terms)
                    .all(|(s, t)| bits(&s.params) == bits(&t.params))
        })
        && a.outputs.iter().zip(&b.outputs).all(|(x, y)| {
            bits(&x.range) == bits(&y.range)
                && x.terms
                    .iter()
                    .zip(&y.terms)
                    .all(|(s, t)| bits(&s.params) == bits(&t.params))
        })
        && a.rules
            .iter()
            .zip(&b.rules)
            .all(|(x, y)| x.weight.to_bits() == y.weight.to_bits())
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 48, ..ProptestConfig::default() })]

    #[test]
    fn outputs_are_finite_and_in_range(s in mamdani(&["trimf", "trapmf", "linsmf", "linzmf", "gaussmf", "gauss2mf", "gbellmf", "sigmf", "dsigmf", "psigmf", "zmf", "smf", "pimf"]),
                                       raw in prop::collection::vec(-0.1..1.1f64, 12)) {
        for res in [Resolution::Exact, Resolution::Matlab(101), Resolution::Midpoint(64)] {
            let e = engine(&s, res);
            for x in points(&s, &raw) {
                let (y, ev) = e.evaluate_once(&x).unwrap();
                for (k, v) in y.iter().enumerate() {
                    let [lo, hi] = s.outputs[k].range;
                    prop_assert!(v.is_finite() && *v >= lo && *v <= hi, "{res} {x:?}: output {k} = {v} outside [{lo}, {hi}]");
                    if ev.fallback_outputs().contains(k) {
                        prop_assert_eq!(*v, (lo + hi) / 2.0);
                    }
                }
            }
        }
    }

    #[test]
    fn fis_text_round_trips_bit_for_bit(s in mamdani(&["trimf", "gaussmf", "gbellmf", "sigmf", "pimf"]), scale in prop_oneof![Just(1.0), 1e-9..1e-3f64, 1e3..1e12f64]) {
        let mut s = s;
        // Exercise awkward magnitudes too.
        for v in &mut s.inputs {
            v.range = [v.range[0] * scale, v.range[1] * scale];
            for t in &mut v.terms {
                for p in &mut t.params {
                    *p *= scale;
                }
            }
        }
        let back = parse_fis(&s.to_fis()).unwrap();
        prop_assert!(same_bits(&s, &back), "{}", s.to_fis());
    }

    #[test]
    fn rule_order_does_not_matter(s in mamdani(&["trimf", "trapmf", "gaussmf", "smf"]), raw in prop::collection::vec(0.0..1.0f64, 9), seed in any::<u64>()) {
        let mut shuffled = s.clone();
        // A deterministic permutation from the seed.
        let n = shuffled.rules.len();
        let mut state = seed | 1;
        for i in (1..n).rev() {
            state ^= state << 13; state ^= state >> 7; state ^= state << 17;
            shuffled.rules.swap(i, (state % (i as u64 + 1)) as usize);
        }
        for res in [Resolution::Exact, Resolution::Matlab(101)] {
            let (a, b) = (engine(&s, res), engine(&shuffled, res));
            for x in points(&s, &raw) {
                let (ya, _) = a.evaluate_once(&x).unwrap();
                let (yb, _) = b.evaluate_once(&x).unwrap();
                for k in 0..ya.len() {
                    let w = s.outputs[k].range[1] - s.outputs[k].range[0];
                    // mom/som/lom compare maxima exactly, so rounding of sum/probor can move
                    // them across near-ties; only the integral methods are held to 1e-9. The
                    // sampled bisector is the first sample past half the area: the same
                    // rounding can move it by one sample.
                    let d = &s.defuzz_method;
                    let exact_order = s.aggregation_method == "max";
                    let tol = match res {
                        Resolution::Matlab(n) if d == "bisector" && !exact_order => w / (n - 1) as f64,
                        _ => 0.0,
                    } + 1e-9 * w;
                    if d == "centroid" || d == "bisector" || exact_order {
                        prop_assert!((ya[k] - yb[k]).abs() <= tol, "{res} {x:?}: {} vs {}", ya[k], yb[k]);
                    }
                }
            }
        }
    }

    #[test]
    fn exact_agrees_with_fine_sampling(pl in mamdani(&PL_TYPES), smooth in mamdani(&SMOOTH_TYPES), raw in prop::collection::vec(0.0..1.0f64, 6)) {
        for s in [pl, smooth] {
            for d in ["centroid", "bisector"] {
                let mut s = s.clone();
                s.defuzz_method = d.into();
                let exact = engine(&s, Resolution::Exact);
                let fine = engine(&s, Resolution::Midpoint(20_000));
                let finer = engine(&s, Resolution::Midpoint(40_000));
                for x in points(&s, &raw) {
                    let (ye, ev) = exact.evaluate_once(&x).unwrap();
                    let (yf, evf) = fine.evaluate_once(&x).unwrap();
                    let (yff, _) = finer.evaluate_once(&x).unwrap();
                    for k in 0..ye.len() {
                        if ev.fallback_outputs().contains(k) || evf.fallback_outputs().contains(k) {
                            continue;
                        }
                        let w = s.outputs[k].range[1] - s.outputs[k].range[0];
                        // Centroids: O(h^2) sampling error; bisectors: O(h) (cell resolution).
                        let tol = if d == "centroid" { 1e-5 * w } else { 2e-4 * w };
                        // Features narrower than a cell make sampling, not the exact path, wrong:
                        // only compare where doubling the samples changes little.
                        if (yf[k] - yff[k]).abs() > tol / 4.0 {
                            continue;
                        }
                        prop_assert!((ye[k] - yf[k]).abs() <= tol, "{d} {x:?} output {k}: exact {} vs sampled {}\n{}", ye[k], yf[k], s.to_fis());
                    }
                }
            }
        }
    }

    #[test]
    fn antisymmetric_tables_give_odd_outputs(
        table in prop::collection::vec(0..7i32, 24),
        and in prop::sample::select(&["min", "prod"][..]),
        imp in prop::sample::select(&["min", "prod"][..]),
        agg in prop::sample::select(&["max", "sum", "probor"][..]),
        defuzz in prop::sample::select(&["centroid", "mom"][..]),
        x in prop::collection::vec(-3.0..3.0f64, 2),
    ) {
        // c(6 - i, 6 - j) = 6 - c(i, j): the 24 cells before the centre fix the rest.
        let mut c = [[3i32; 7]; 7];
        for (n, &v) in table.iter().enumerate() {
            let (i, j) = (n / 7, n % 7);
            c[i][j] = v;
            c[6 - i][6 - j] = 6 - v;
        }
        let s = grid_system(&c, and, imp, agg, defuzz);
        // MATLAB's sampled mom compares samples for equality, so rounding decides it there.
        let modes: &[Resolution] = if defuzz == "mom" { &[Resolution::Exact] } else { &[Resolution::Exact, Resolution::Matlab(101)] };
        for &res in modes {
            let e = engine(&s, res);
            let (p, _) = e.evaluate_once(&[x[0], x[1]]).unwrap();
            let (m, _) = e.evaluate_once(&[-x[0], -x[1]]).unwrap();
            prop_assert!((p[0] + m[0]).abs() <= 1e-9, "{res}: f(x) = {}, f(-x) = {}", p[0], m[0]);
        }
    }
}

/// Seven triangles on [-3, 3] for two inputs and one output, rules from a 7x7 table (0-based).
fn grid_system(c: &[[i32; 7]; 7], and: &str, imp: &str, agg: &str, defuzz: &str) -> FuzzySystem {
    let mut s = FuzzySystem::mamdani("grid");
    s.inputs = vec![
        input("e", [-3.0, 3.0], seven(3.0)),
        input("ec", [-3.0, 3.0], seven(3.0)),
    ];
    s.outputs = vec![output("u", [-2.0, 2.0], seven(2.0))];
    (
        s.and_method,
        s.implication_method,
        s.aggregation_method,
        s.defuzz_method,
    ) = (and.into(), imp.into(), agg.into(), defuzz.into());
    s.rules = (0..49)
        .map(|n| Rule {
            ..rule(
                &[n / 7 + 1, n % 7 + 1],
                &[c[n as usize / 7][n as usize % 7] + 1],
                1.0,
                false,
            )
        })
        .collect();
    s
}

#[test]
fn pi_like_table_is_odd_for_every_defuzzifier_but_the_tie_breaking_ones() {
    // u = clamp(i + j - 3): a monotone, gap-free table, so even the bisector is unique.
    let mut c = [[0i32; 7]; 7];
    for (i, row) in c.iter_mut().enumerate() {
        for (j, v) in row.iter_mut().enumerate() {
            *v = (i as i32 + j as i32 - 3).clamp(0, 6);
        }
    }
    for d in ["centroid", "bisector", "mom"] {
        let e = engine(&grid_system(&c, "min", "min", "max", d), Resolution::Exact);
        for k in 0..200 {
            let x = [
                -3.0 + 6.0 * ((k as f64 * 0.618_034) % 1.0),
                -3.0 + 6.0 * ((k as f64 * 0.414_214) % 1.0),
            ];
            let p = e.evaluate_once(&x).unwrap().0[0];
            let m = e.evaluate_once(&[-x[0], -x[1]]).unwrap().0[0];
            assert!((p + m).abs() < 1e-12, "{d} {x:?}: {p} vs {m}");
        }
        assert!(e.evaluate_once(&[0.0, 0.0]).unwrap().0[0].abs() < 1e-15);
    }
}

#[test]
fn sugeno_weighted_average_stays_within_its_constants() {
    let mut s = FuzzySystem::sugeno("s");
    s.inputs = vec![
        input("e", [-3.0, 3.0], seven(3.0)),
        input("ec", [-3.0, 3.0], seven(3.0)),
    ];
    let consts: Vec<f64> = (0..7).map(|i| (i as f64 - 3.0) * 0.7).collect();
    s.outputs = vec![output(
        "u",
        [-3.0, 3.0],
        consts
            .iter()
            .enumerate()
            .map(|(i, c)| term(&format!("c{i}"), "constant", &[*c]))
            .collect(),
    )];
    s.rules = (0..49)
        .map(|n| rule(&[n / 7 + 1, n % 7 + 1], &[(n * 5 % 7) + 1], 1.0, false))
        .collect();
    let e = engine(&s, Resolution::Exact);
    for k in 0..500 {
        let x = [
            -3.0 + 6.0 * ((k as f64 * 0.618_034) % 1.0),
            -3.0 + 6.0 * ((k as f64 * 0.414_214) % 1.0),
        ];
        let y = e.evaluate_once(&x).unwrap().0[0];
        assert!((-2.1..=2.1).contains(&y), "{x:?}: {y}");
    }
}

//! The engine's fast paths (two-input grid firing, closed-form chain centroid) give the same
//! answers as its general path. One extra rule with weight 0 and negated consequents changes no
//! output — it never contributes — but disqualifies the system from both fast paths, so the
//! two engines differ only in the code that evaluates them.

use crate::common;

use common::*;
use proptest::prelude::*;
use spacearm_fuzzy::{Engine, EngineOptions, FuzzySystem};

/// A grid system: two inputs with `n` terms each (a chain of triangles with random peaks and
/// shoulders), two outputs likewise, and one rule per (term, term) pair with random consequents.
fn grid() -> impl Strategy<Value = FuzzySystem> {
    (3usize..8).prop_flat_map(|n| {
        (
            prop::collection::vec(prop::collection::vec(0.2..1.0f64, n - 1), 4),
            prop::collection::vec((1..=n as i32, 0..=n as i32), n * n),
            prop::collection::vec(prop_oneof![Just(1.0), 0.1..1.0f64], n * n),
        )
            .prop_map(move |(gaps, cons, weights)| {
                let chain = |gaps: &[f64]| {
                    let mut peaks = vec![0.0];
                    for g in gaps {
                        peaks.push(peaks.last().unwrap() + g);
                    }
                    let last = *peaks.last().unwrap();
                    let terms: Vec<_> = (0..peaks.len())
                        .map(|i| {
                            let a = peaks[i.saturating_sub(1)];
                            let c = peaks[(i + 1).min(peaks.len() - 1)];
                            term(&format!("T{i}"), "trimf", &[a, peaks[i], c])
                        })
                        .collect();
                    (terms, [0.0, last])
                };
                let mut s = FuzzySystem::mamdani("grid");
                for (k, g) in gaps.iter().enumerate() {
                    let (terms, range) = chain(g);
                    if k < 2 {
                        s.inputs.push(input(&format!("in{k}"), range, terms));
                    } else {
                        s.outputs.push(output(&format!("out{k}"), range, terms));
                    }
                }
                for t in 0..n {
                    for u in 0..n {
                        let (c0, c1) = cons[t * n + u];
                        s.rules.push(rule(
                            &[t as i32 + 1, u as i32 + 1],
                            &[c0, c1],
                            weights[t * n + u],
                            false,
                        ));
                    }
                }
                s
            })
    })
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(48))]

    #[test]
    fn fast_and_general_paths_agree(system in grid(), xs in prop::collection::vec((-0.2..1.2f64, -0.2..1.2f64), 16)) {
        let fast = Engine::new(&system, EngineOptions::default()).unwrap();
        let mut general = system.clone();
        general.rules.push(rule(&[1, 1], &[-1, -1], 0.0, false));
        let general = Engine::new(&general, EngineOptions::default()).unwrap();
        let (mut wf, mut wg) = (fast.workspace(), general.workspace());
        let (mut yf, mut yg) = ([0.0; 2], [0.0; 2]);
        let span = |i: usize| fast.input_range(i);
        for (a, b) in xs {
            let x = [span(0)[0] + a * (span(0)[1] - span(0)[0]), span(1)[0] + b * (span(1)[1] - span(1)[0])];
            let ef = fast.evaluate(&x, &mut yf, &mut wf).unwrap();
            let eg = general.evaluate(&x, &mut yg, &mut wg).unwrap();
            prop_assert_eq!(ef.fallback_outputs(), eg.fallback_outputs());
            for k in 0..2 {
                let scale = fast.output_range(k)[1] - fast.output_range(k)[0];
                prop_assert!((yf[k] - yg[k]).abs() <= 1e-12 * scale, "output {}: {} vs {} at {:?}", k, yf[k], yg[k], x);
            }
        }
    }
}

/// A Mamdani system with one input (`n` evenly spaced triangles) and one output of random,
/// freely overlapping triangles and trapezoids (some with vertical sides, which make the
/// aggregate jump), one rule per (input term, output term) pair that the random table picks.
fn overlapping() -> impl Strategy<Value = FuzzySystem> {
    (
        prop::collection::vec(
            (
                0.0..10.0f64,
                0.0..4.0f64,
                0.0..3.0f64,
                0.0..4.0f64,
                any::<bool>(),
                any::<bool>(),
            ),
            1..6,
        ),
        prop::collection::vec(0..=5i32, 5),
        prop::collection::vec(0.2..1.0f64, 5),
        0..4usize,
    )
        .prop_map(|(shapes, cons, weights, methods)| {
            let mut s = FuzzySystem::mamdani("overlap");
            let (imp, agg) = match methods {
                0 => ("min", "max"),
                1 => ("prod", "max"),
                2 => ("min", "sum"),
                _ => ("prod", "sum"),
            };
            (s.implication_method, s.aggregation_method) = (imp.into(), agg.into());
            let inputs: Vec<_> = (0..5)
                .map(|i| {
                    let c = i as f64 * 0.25;
                    term(&format!("I{i}"), "trimf", &[c - 0.25, c, c + 0.25])
                })
                .collect();
            s.inputs.push(input("x", [0.0, 1.0], inputs));
            let terms: Vec<_> = shapes
                .iter()
                .enumerate()
                .map(|(i, &(a, rise, top, fall, jump_up, jump_down))| {
                    let b = if jump_up { a } else { a + rise };
                    let c = b + top;
                    let d = if jump_down { c } else { c + fall };
                    term(&format!("O{i}"), "trapmf", &[a, b, c, d])
                })
                .collect();
            let n = terms.len() as i32;
            s.outputs.push(output("y", [-1.0, 15.0], terms));
            for (i, (&c, &w)) in cons.iter().zip(&weights).enumerate() {
                s.rules.push(rule(&[i as i32 + 1], &[c.min(n)], w, false));
            }
            s
        })
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(64))]

    /// fuzzylite's sampled centroid `midpoint:N` is Σ x_i μ(x_i) / Σ μ(x_i) over the cell
    /// midpoints x_i. The engine sums continuous piecewise-linear aggregates piece by piece in
    /// closed form instead of sampling; here the sums are taken point by point from the
    /// aggregate itself (`aggregate_at`, which no defuzzifier uses), for every method pair the
    /// closed form knows, with and without jumps, at resolutions from 1 to 700 cells.
    #[test]
    fn midpoint_centroid_is_the_sum_over_the_cell_midpoints(
        system in overlapping(), n in 1usize..700, xs in prop::collection::vec(0.0..1.0f64, 8),
    ) {
        let options = EngineOptions {
            resolution: spacearm_fuzzy::Resolution::Midpoint(n),
            ..Default::default()
        };
        let engine = Engine::new(&system, options).unwrap();
        let mut ws = engine.workspace();
        let [lo, hi] = engine.output_range(0);
        let step = (hi - lo) / n as f64;
        for x in xs {
            let mut y = [0.0];
            let report = engine.evaluate(&[x], &mut y, &mut ws).unwrap();
            let (mut total, mut moment) = (0.0, 0.0);
            for i in 0..n {
                let xi = lo + step * (i as f64 + 0.5);
                let m = engine.aggregate_at(0, xi, &ws);
                total += m;
                moment += xi * m;
            }
            if total > 1e-9 {
                prop_assert!(report.fallback_outputs().is_empty());
                let want = moment / total;
                prop_assert!((y[0] - want).abs() <= 1e-9 * (hi - lo), "x {x}, n {n}: {} vs {want}", y[0]);
            } else if total == 0.0 {
                prop_assert!(report.fallback_outputs().contains(0), "x {x}, n {n}: {}", y[0]);
            }
        }
    }
}

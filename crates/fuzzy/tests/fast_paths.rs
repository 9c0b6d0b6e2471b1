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

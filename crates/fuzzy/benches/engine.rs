//! The paper's fuzzy-PID system (2 inputs, 49 rules, 3 outputs): one evaluation computes all
//! three outputs. Inputs cycle through a fixed, varied set covering the whole input square.
//!
//! Large generated rule bases (`tests/common/large.rs`: 3 inputs of Gaussian terms, every rule
//! a candidate on every evaluation, rules listed in the order furthest from the engine's index)
//! with 10⁴ and 10⁵ rules, Sugeno and Mamdani with sum aggregation: the time per evaluation
//! must grow linearly with the rule count.

use std::hint::black_box;
use std::time::Duration;

use criterion::{Criterion, Throughput, criterion_group, criterion_main};
use spacearm_fuzzy::{Engine, EngineOptions, Resolution, parse_fis};

#[path = "../tests/common/large.rs"]
mod large;

const PRESET: &str = include_str!("../../../presets/fuzzy_pid.fis");

fn inputs() -> Vec<[f64; 2]> {
    // A fixed low-discrepancy set (golden-ratio sequence) over [-3, 3]^2.
    let g1 = 0.754_877_666_246_692_7;
    let g2 = 0.569_840_290_998_053_2;
    (0..4096)
        .map(|i| {
            let i = i as f64;
            [
                -3.0 + 6.0 * ((0.5 + g1 * i) % 1.0),
                -3.0 + 6.0 * ((0.5 + g2 * i) % 1.0),
            ]
        })
        .collect()
}

fn bench(c: &mut Criterion) {
    let system = parse_fis(PRESET).expect("preset parses");
    let xs = inputs();
    let mut group = c.benchmark_group("fuzzy_pid");
    group.throughput(Throughput::Elements(1));
    for (label, resolution) in [
        ("exact", Resolution::Exact),
        ("matlab_101", Resolution::Matlab(101)),
        ("midpoint_100", Resolution::Midpoint(100)),
    ] {
        let engine = Engine::new(
            &system,
            EngineOptions {
                resolution,
                ..Default::default()
            },
        )
        .expect("engine builds");
        let mut ws = engine.workspace();
        let mut out = [0.0; 3];
        let mut i = 0;
        group.bench_function(label, |b| {
            b.iter(|| {
                let x = &xs[i & 4095];
                i += 1;
                engine
                    .evaluate(black_box(x), &mut out, &mut ws)
                    .expect("evaluates");
                black_box(out)
            });
        });
    }
    group.finish();
}

fn bench_large(c: &mut Criterion) {
    let mut group = c.benchmark_group("large_rule_base");
    group.throughput(Throughput::Elements(1));
    group.sample_size(20);
    group.measurement_time(Duration::from_secs(4));
    // 10 x 10 x 100 and 10 x 10 x 1000 term triples, one rule each.
    for (label, n) in [("1e4", [10, 10, 100]), ("1e5", [10, 10, 1000])] {
        for (kind, system) in [
            ("sugeno", large::large_sugeno(n)),
            ("mamdani_sum_exact", large::large_mamdani_sum(n)),
        ] {
            let engine = Engine::new(&system, EngineOptions::default()).expect("engine builds");
            let mut ws = engine.workspace();
            let mut out = [0.0];
            let xs: Vec<[f64; 3]> = (0..64)
                .map(|i| {
                    let t = i as f64 / 64.0;
                    [2.0 * t - 1.0, 0.9 - 1.7 * t, (7.0 * t) % 2.0 - 1.0]
                })
                .collect();
            let mut i = 0;
            group.bench_function(format!("{kind}_{label}"), |b| {
                b.iter(|| {
                    let x = &xs[i & 63];
                    i += 1;
                    engine
                        .evaluate(black_box(x), &mut out, &mut ws)
                        .expect("evaluates");
                    black_box(out)
                });
            });
        }
    }
    group.finish();
}

criterion_group!(benches, bench, bench_large);
criterion_main!(benches);

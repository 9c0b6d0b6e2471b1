//! The paper's fuzzy-PID system (2 inputs, 49 rules, 3 outputs): one evaluation computes all
//! three outputs. Inputs cycle through a fixed, varied set covering the whole input square.

use std::hint::black_box;

use criterion::{Criterion, Throughput, criterion_group, criterion_main};
use spacearm_fuzzy::{Engine, EngineOptions, Resolution, parse_fis};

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
            })
        });
    }
    group.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);

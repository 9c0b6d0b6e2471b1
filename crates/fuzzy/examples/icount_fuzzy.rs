//! Evaluate the paper's fuzzy-PID system many times, for instruction counting when timers
//! are too noisy (a shared machine): `valgrind --tool=callgrind target/release/examples/icount_fuzzy
//! exact 100000` and divide the total by the count. Arguments: resolution, evaluations.

use spacearm_fuzzy::{Engine, EngineOptions, Resolution, parse_fis};

fn main() {
    let system = parse_fis(include_str!("../../../presets/fuzzy_pid.fis")).expect("preset parses");
    let mut args = std::env::args().skip(1);
    let resolution: Resolution = args
        .next()
        .unwrap_or_else(|| "exact".into())
        .parse()
        .expect("a resolution");
    let n: usize = args
        .next()
        .map_or(1_000_000, |s| s.parse().expect("a count"));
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
    // The same golden-ratio input set as the criterion benchmark.
    let (g1, g2) = (0.754_877_666_246_692_7f64, 0.569_840_290_998_053_2f64);
    let inputs: Vec<[f64; 2]> = (0..4096)
        .map(|i| {
            [
                -3.0 + 6.0 * ((0.5 + g1 * i as f64) % 1.0),
                -3.0 + 6.0 * ((0.5 + g2 * i as f64) % 1.0),
            ]
        })
        .collect();
    let mut acc = 0.0;
    for i in 0..n {
        engine
            .evaluate(std::hint::black_box(&inputs[i % 4096]), &mut out, &mut ws)
            .expect("evaluates");
        acc += out[0] + out[1] + out[2];
    }
    println!("{acc}");
}

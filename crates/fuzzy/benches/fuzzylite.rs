//! fuzzylite's examples (`tests/data/fuzzylite/`, all of which the engine evaluates), each with the
//! options its FLL file asks for (fuzzylite's `midpoint:N` sampling for Mamdani outputs),
//! and fuzzylite's firing threshold, over the 1024 inputs of its `.fld` file, one evaluation
//! per iteration; and the paper's
//! system read from FLL, exact and at fuzzylite's default resolution (`midpoint:100`). The
//! same systems and inputs time fuzzylite itself with `fuzzylite benchmark FILE.fll FILE.fld
//! RUNS` (see `docs/fuzzy.md`, "Speed against fuzzylite").

use std::hint::black_box;
use std::path::Path;

use criterion::{Criterion, criterion_group, criterion_main};
use spacearm_fuzzy::{
    Document, Engine, EngineOptions, FUZZYLITE_FIRING_THRESHOLD, Format, Resolution, parse,
    parse_fll, write,
};

const EXAMPLES: [&str; 18] = [
    "mamdani/SimpleDimmer",
    "mamdani/Laundry",
    "mamdani/SimpleDimmerChained",
    "mamdani/SimpleDimmerInverse",
    "mamdani/AllTerms",
    "mamdani/ObstacleAvoidance",
    "mamdani/octave/investment_portfolio",
    "mamdani/octave/mamdani_tip_calculator",
    "takagi-sugeno/SimpleDimmer",
    "takagi-sugeno/ObstacleAvoidance",
    "takagi-sugeno/approximation",
    "takagi-sugeno/octave/cubic_approximator",
    "takagi-sugeno/octave/heart_disease_risk",
    "takagi-sugeno/octave/linear_tip_calculator",
    "takagi-sugeno/octave/sugeno_tip_calculator",
    "tsukamoto/tsukamoto",
    "hybrid/tipper",
    "hybrid/ObstacleAvoidance",
];

fn inputs(fld: &str, n_in: usize) -> Vec<Vec<f64>> {
    fld.lines()
        .skip(1)
        .map(|l| {
            l.split_whitespace()
                .take(n_in)
                .map(|t| t.parse().unwrap())
                .collect()
        })
        .collect()
}

fn run(c: &mut Criterion, label: &str, engine: &Engine, xs: &[Vec<f64>]) {
    let mut ws = engine.workspace();
    // One sequence, as fuzzylite's benchmark runs its rows (lock-previous outputs remember).
    let mut state = engine.state();
    let mut out = vec![0.0; engine.num_outputs()];
    let mut i = 0;
    c.bench_function(label, |b| {
        b.iter(|| {
            let x = &xs[i % xs.len()];
            i += 1;
            let _ = engine.evaluate_with(black_box(x), &mut out, &mut ws, &mut state);
            black_box(&out);
        });
    });
}

fn bench(c: &mut Criterion) {
    let data = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/data/fuzzylite");
    for name in EXAMPLES {
        let doc =
            parse_fll(&std::fs::read_to_string(data.join(format!("{name}.fll"))).unwrap()).unwrap();
        // With fuzzylite's firing threshold, as the answers are checked in tests/fuzzylite.rs.
        let options = EngineOptions {
            firing_threshold: FUZZYLITE_FIRING_THRESHOLD,
            ..doc.options()
        };
        let engine = Engine::new(&doc.system, options).unwrap();
        let fld = std::fs::read_to_string(data.join(format!("{name}.fld"))).unwrap();
        let xs = inputs(&fld, engine.num_inputs());
        run(c, &format!("fuzzylite_example/{name}"), &engine, &xs);
    }
    // The paper's system as FLL, on the criterion benchmark's input set.
    let fis = include_str!("../../../presets/fuzzy_pid.fis");
    let fll = write(
        &Document::new(spacearm_fuzzy::parse_fis(fis).unwrap()),
        Format::Fll,
    )
    .unwrap();
    let doc = parse(&fll, Format::Fll).unwrap();
    let (g1, g2) = (0.754_877_666_246_692_7f64, 0.569_840_290_998_053_2f64);
    let xs: Vec<Vec<f64>> = (0..4096)
        .map(|i| {
            vec![
                -3.0 + 6.0 * ((0.5 + g1 * i as f64) % 1.0),
                -3.0 + 6.0 * ((0.5 + g2 * i as f64) % 1.0),
            ]
        })
        .collect();
    for (label, resolution) in [
        ("exact", Resolution::Exact),
        ("midpoint_100", Resolution::Midpoint(100)),
    ] {
        let engine = Engine::new(
            &doc.system,
            EngineOptions {
                resolution,
                ..doc.options()
            },
        )
        .unwrap();
        run(
            c,
            &format!("fuzzylite_example/paper_fll_{label}"),
            &engine,
            &xs,
        );
    }
}

criterion_group!(benches, bench);
criterion_main!(benches);

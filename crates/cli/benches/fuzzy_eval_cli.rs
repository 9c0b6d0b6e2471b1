//! `spacearm fuzzy eval` end to end on 200 000 input rows of the paper's fuzzy-PID system:
//! process start, reading the .fis and the rows, 200 000 exact evaluations of all three
//! outputs, CSV out. Cargo builds the binary with the bench profile and passes its path in
//! CARGO_BIN_EXE_spacearm.

use std::path::Path;
use std::process::{Command, Stdio};
use std::time::Duration;

use criterion::{Criterion, criterion_group, criterion_main};

const ROWS: usize = 200_000;

fn bench(c: &mut Criterion) {
    let bin = env!("CARGO_BIN_EXE_spacearm");
    let fis = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../presets/fuzzy_pid.fis");
    let dir = tempfile::tempdir().expect("temporary folder");
    let rows = dir.path().join("rows.csv");
    // A fixed, varied set of inputs over the whole square (golden-ratio sequence).
    let mut text = String::from("e,ec\n");
    for i in 0..ROWS {
        let i = i as f64;
        let e = -3.0 + 6.0 * ((0.5 + 0.754_877_666_246_692_7 * i) % 1.0);
        let ec = -3.0 + 6.0 * ((0.5 + 0.569_840_290_998_053_2 * i) % 1.0);
        text.push_str(&format!("{e},{ec}\n"));
    }
    std::fs::write(&rows, text).expect("write rows");
    let mut group = c.benchmark_group("fuzzy_eval_cli");
    group
        .sample_size(10)
        .measurement_time(Duration::from_secs(10));
    for resolution in ["exact", "matlab:101"] {
        group.bench_function(format!("{ROWS}_rows_{resolution}"), |b| {
            b.iter(|| {
                let out = Command::new(bin)
                    .args([
                        "fuzzy",
                        "eval",
                        fis.to_str().unwrap(),
                        "--inputs",
                        rows.to_str().unwrap(),
                        "--resolution",
                        resolution,
                    ])
                    .stdout(Stdio::piped())
                    .stderr(Stdio::piped())
                    .output()
                    .expect("run spacearm");
                assert!(
                    out.status.success(),
                    "{}",
                    String::from_utf8_lossy(&out.stderr)
                );
                assert_eq!(out.stdout.iter().filter(|&&b| b == b'\n').count(), ROWS + 1);
            });
        });
    }
    group.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);

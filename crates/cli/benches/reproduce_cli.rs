//! `spacearm reproduce` end to end, as a user runs it: process start, the six cases, the twelve
//! ablation variants (24 more runs), every figure in PNG and SVG, summary.json and report.md.
//! Target: under 3 s. Cargo builds the binary with the bench profile and passes its path in
//! CARGO_BIN_EXE_spacearm.

use std::process::{Command, Stdio};
use std::time::Duration;

use criterion::{Criterion, criterion_group, criterion_main};

fn bench(c: &mut Criterion) {
    let bin = env!("CARGO_BIN_EXE_spacearm");
    let dir = tempfile::tempdir().expect("temporary folder");
    let out = dir.path().join("out");
    let mut group = c.benchmark_group("reproduce_cli");
    group
        .sample_size(10)
        .measurement_time(Duration::from_secs(10));
    for (name, extra) in [("with_plots", None), ("no_plots", Some("--no-plots"))] {
        group.bench_function(name, |b| {
            b.iter(|| {
                let mut cmd = Command::new(bin);
                cmd.args(["reproduce", "--out", out.to_str().unwrap()]);
                if let Some(flag) = extra {
                    cmd.arg(flag);
                }
                let run = cmd
                    .stdout(Stdio::null())
                    .stderr(Stdio::piped())
                    .output()
                    .expect("run spacearm");
                assert!(
                    run.status.success(),
                    "{}",
                    String::from_utf8_lossy(&run.stderr)
                );
            });
        });
    }
    group.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);

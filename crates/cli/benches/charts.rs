//! Chart rendering for one case: `case_charts` on a 1001-sample free-base record (10 s at
//! dt = 0.01 s, the paper's run length) writes 6 figures as PNG and SVG. `reproduce` draws about
//! six of these plus comparisons inside its 3 s budget; target well under 150 ms per case.
//!
//! The binary crate cannot be linked from a bench, so the chart module is compiled in here.

use std::hint::black_box;

use criterion::{Criterion, criterion_group, criterion_main};
use spacearm_sim::Record;

#[allow(dead_code)]
#[path = "../src/plot.rs"]
mod plot;

#[allow(dead_code)]
#[path = "../src/charts.rs"]
mod charts;

/// A circle-tracking run like the paper's: eq. (9) with a 2-link arm of unit links, joints
/// converging from an initial error, varying torques and gains, a drifting base.
fn circle_record(samples: usize, free: bool) -> Record {
    let mut r = Record::with_capacity(
        2,
        samples,
        free,
        spacearm_sim::controller::Signals {
            per_joint: spacearm_sim::controller::GAINS,
            scalar: &[],
        },
    );
    let dt = 10.0 / (samples - 1) as f64;
    let w = std::f64::consts::PI / 5.0;
    for k in 0..samples {
        let t = k as f64 * dt;
        let (xd, yd) = (0.28 * (w * t).cos() + 0.85, 0.28 * (w * t).sin());
        let q2d = ((xd * xd + yd * yd - 2.0) / 2.0).clamp(-1.0, 1.0).acos();
        let q1d = yd.atan2(xd) - q2d.sin().atan2(1.0 + q2d.cos());
        let err = [0.05 * (-t).exp() * (3.0 * t).cos(), -0.03 * (-t).exp()];
        let q = [q1d - err[0], q2d - err[1]];
        r.t.push(t);
        for j in 0..2 {
            r.q_des[j].push([q1d, q2d][j]);
            r.q[j].push(q[j]);
            r.e[j].push(err[j]);
            r.tau[j].push([60.0, 15.0][j] * (1.0 + 0.3 * (w * t + j as f64).sin()));
            r.joint_signals[0].values[j].push(250.0 + 20.0 * err[j].abs());
            r.joint_signals[1].values[j].push(1.0 + 20.0 * err[j]);
            r.joint_signals[2].values[j].push(50.0 - 5.0 * err[j]);
        }
        r.x_des.push(xd);
        r.y_des.push(yd);
        r.x.push(q[0].cos() + (q[0] + q[1]).cos());
        r.y.push(q[0].sin() + (q[0] + q[1]).sin());
        if free {
            r.base_x.push(-0.01 * t);
            r.base_y.push(0.004 * (w * t).sin());
            r.base_angle.push(-0.02 * t);
        }
    }
    r
}

fn charts(c: &mut Criterion) {
    let dir = tempfile::tempdir().unwrap();
    let free = circle_record(1001, true);
    let info = charts::CaseInfo {
        name: "fig13-fuzzy-space",
        title: "Fuzzy PID, free base",
    };
    let mut group = c.benchmark_group("charts");
    group.sample_size(20);
    group.bench_function("case_charts/free_1001_samples_12_files", |b| {
        b.iter(|| charts::case_charts(dir.path(), &info, black_box(&free)).unwrap())
    });

    let ground = circle_record(1001, false);
    let runs = [
        ("g = 9.8", &ground),
        ("g = 4.9", &ground),
        ("g = 1.0", &ground),
        ("orbit", &free),
    ];
    group.bench_function("compare_runs/tau_4_runs_2_files", |b| {
        b.iter(|| {
            charts::compare_runs(dir.path(), "tau", "torques", charts::Signal::Tau, &runs).unwrap()
        })
    });
    // A long run (dt = 1 ms): per-column thinning keeps this close to the 1001-sample cost.
    let long = circle_record(10_001, true);
    group.bench_function("case_charts/free_10001_samples_12_files", |b| {
        b.iter(|| charts::case_charts(dir.path(), &info, black_box(&long)).unwrap())
    });
    group.finish();
}

criterion_group!(benches, charts);
criterion_main!(benches);

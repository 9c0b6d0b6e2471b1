//! Figure rendering for one case: `case_figures` on a 1001-sample free-base record (10 s at
//! dt = 0.01 s, the paper's run length) gives 6 figures, each rendered as SVG and as PNG.
//! `reproduce` draws six such sets plus comparisons inside its 3 s budget.
//!
//! Besides the whole pipeline, the stages are timed apart: the figure model alone, the SVG text,
//! and the rasterisation of that SVG (parse, draw, PNG encoding).

use std::hint::black_box;

use criterion::{Criterion, criterion_group, criterion_main};
use spacearm_plot::record_figures::{CaseInfo, Signal, case_figures, compare_runs};
use spacearm_plot::{raster, render, svg};
use spacearm_sim::Record;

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

const INFO: CaseInfo = CaseInfo {
    name: "fig13-fuzzy-space",
    title: "Fuzzy PID, free base",
    release_at: None,
};

/// Every figure of the case, SVG and PNG: the bytes of 12 files.
fn all_files(record: &Record) -> usize {
    case_figures(&INFO, record)
        .unwrap()
        .iter()
        .map(|(_, fig)| {
            let out = render(fig).unwrap();
            out.svg.len() + out.png.len()
        })
        .sum()
}

fn charts(c: &mut Criterion) {
    let free = circle_record(1001, true);
    let mut group = c.benchmark_group("charts");
    group.sample_size(20);
    group.bench_function("case_charts/free_1001_samples_12_files", |b| {
        b.iter(|| all_files(black_box(&free)));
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
            let fig = compare_runs("torques", Signal::Tau, black_box(&runs), None).unwrap();
            render(&fig).unwrap().png.len()
        });
    });
    // A long run (dt = 1 ms): per-column thinning keeps this close to the 1001-sample cost.
    let long = circle_record(10_001, true);
    group.bench_function("case_charts/free_10001_samples_12_files", |b| {
        b.iter(|| all_files(black_box(&long)));
    });

    // The stages of the 1001-sample case apart.
    group.bench_function("stages/figures_only", |b| {
        b.iter(|| case_figures(&INFO, black_box(&free)).unwrap().len());
    });
    let figs = case_figures(&INFO, &free).unwrap();
    group.bench_function("stages/svg_text", |b| {
        b.iter(|| {
            figs.iter()
                .map(|(_, f)| svg::render_svg(f).len())
                .sum::<usize>()
        });
    });
    let svgs: Vec<String> = figs.iter().map(|(_, f)| svg::render_svg(f)).collect();
    group.bench_function("stages/rasterise", |b| {
        b.iter(|| {
            svgs.iter()
                .map(|s| raster::rasterise(s).unwrap().width())
                .sum::<u32>()
        });
    });
    let pixmaps: Vec<_> = svgs.iter().map(|s| raster::rasterise(s).unwrap()).collect();
    group.bench_function("stages/png_encode", |b| {
        b.iter(|| {
            pixmaps
                .iter()
                .map(|p| raster::encode_png(p).unwrap().len())
                .sum::<usize>()
        });
    });
    group.finish();
}

criterion_group!(benches, charts);
criterion_main!(benches);

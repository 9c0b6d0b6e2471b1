use super::*;
use crate::figure::{SINGLE_HEIGHT, STACKED_PANEL_HEIGHT, TITLE_HEIGHT, WIDTH};
use crate::layout::layout;
use crate::render;

/// A run resembling the paper's: the circle of eq. (9) (period 10 s) tracked for `duration`
/// seconds by a 2-link arm with unit links, the joints converging from a small error, torques
/// and gains varying.
fn circle_run(samples: usize, free: bool, duration: f64) -> Record {
    let mut r = Record::with_capacity(
        2,
        samples,
        free,
        spacearm_sim::controller::Signals {
            per_joint: spacearm_sim::controller::GAINS,
            scalar: &[],
        },
    );
    let dt = duration / (samples.max(2) - 1) as f64;
    for k in 0..samples {
        let t = k as f64 * dt;
        let w = std::f64::consts::PI / 5.0;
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
            r.joint_signals[0].values[j].push(250.0 + 0.1 * 10.0 * err[j].abs() * 20.0);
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

fn circle_record(samples: usize, free: bool) -> Record {
    circle_run(samples, free, 10.0)
}

/// Width and height of a PNG, decoded.
fn png_size(bytes: &[u8]) -> (u32, u32) {
    let decoder = png::Decoder::new(std::io::Cursor::new(bytes));
    let mut reader = decoder.read_info().expect("a PNG");
    let mut buf = vec![0; reader.output_buffer_size().expect("a size")];
    let info = reader.next_frame(&mut buf).expect("its pixels");
    (info.width, info.height)
}

/// Renders every figure and checks that each SVG holds `texts` and each PNG decodes at the
/// expected height. Returns the SVGs by stem.
fn check(figures: &[(&str, Figure)], heights: &[(&str, u32)], texts: &[&str]) -> Vec<String> {
    let stems: Vec<&str> = figures.iter().map(|(s, _)| *s).collect();
    let expected: Vec<&str> = heights.iter().map(|(s, _)| *s).collect();
    assert_eq!(stems, expected);
    figures
        .iter()
        .zip(heights)
        .map(|((stem, fig), (_, height))| {
            let out = render(fig).unwrap();
            assert_eq!(png_size(&out.png), (WIDTH, *height), "{stem}");
            assert!(out.svg.starts_with("<svg") && out.svg.trim_end().ends_with("</svg>"));
            for t in texts {
                assert!(out.svg.contains(t), "{stem}.svg lacks {t:?}");
            }
            out.svg
        })
        .collect()
}

const TWO: u32 = TITLE_HEIGHT + 2 * STACKED_PANEL_HEIGHT;
const THREE: u32 = TITLE_HEIGHT + 3 * STACKED_PANEL_HEIGHT;

fn info<'a>(name: &'a str, title: &'a str) -> CaseInfo<'a> {
    CaseInfo {
        name,
        title,
        release_at: None,
    }
}

#[test]
fn fixed_base_case_makes_five_figures_without_base() {
    let figs = case_figures(
        &info("fig12-fuzzy-ground", "Fuzzy PID on the ground"),
        &circle_record(1001, false),
    )
    .unwrap();
    let svgs = check(
        &figs,
        &[
            ("joints", TWO),
            ("errors", SINGLE_HEIGHT),
            ("torques", TWO),
            ("gains", THREE),
            ("path", SINGLE_HEIGHT),
        ],
        &["Fuzzy PID on the ground", "fig12-fuzzy-ground"],
    );
    for t in [
        "desired",
        "actual",
        "joint 1 angle (rad)",
        "joint 2 angle (rad)",
        "t (s)",
    ] {
        assert!(svgs[0].contains(t), "joints.svg lacks {t:?}");
    }
    for t in [
        "kp (N·m/rad)",
        "ki (N·m/(rad·s))",
        "kd (N·m·s/rad)",
        "joint 1",
        "joint 2",
    ] {
        assert!(svgs[3].contains(t), "gains.svg lacks {t:?}");
    }
    for t in ["desired", "actual", "start", "x (m)", "y (m)"] {
        assert!(svgs[4].contains(t), "path.svg lacks {t:?}");
    }
    // Without a release, nothing is marked.
    assert!(svgs.iter().all(|s| !s.contains(RELEASE)));
}

#[test]
fn free_base_case_adds_the_base_drift() {
    let figs = case_figures(
        &info("fig13-fuzzy-space", "Fuzzy PID in orbit"),
        &circle_record(1001, true),
    )
    .unwrap();
    assert_eq!(figs.len(), 6);
    check(
        &figs[5..],
        &[("base", TWO)],
        &[
            "Fuzzy PID in orbit: base drift",
            "base x",
            "base y",
            "base position (m)",
            "base attitude θ0 (rad)",
        ],
    );
}

#[test]
fn compare_runs_draws_every_signal_with_run_labels() {
    let (a, b) = (circle_record(1001, false), circle_record(1001, true));
    let mut c = circle_record(501, false);
    c.tau[0].iter_mut().for_each(|v| *v *= 0.5);
    let runs = [("g = 9.8", &a), ("orbit", &b), ("g = 4.9", &c)];
    for (signal, stem) in [
        (Signal::Tau, "tau"),
        (Signal::Error, "e"),
        (Signal::Kp, "kp"),
        (Signal::Ki, "ki"),
        (Signal::Kd, "kd"),
        (Signal::Q, "q"),
    ] {
        let fig = compare_runs("Fuzzy PID torques", signal, &runs, None).unwrap();
        let svgs = check(
            &[(stem, fig)],
            &[(stem, TWO)],
            &["Fuzzy PID torques", "g = 9.8", "orbit", "g = 4.9"],
        );
        assert!(svgs[0].contains(&signal.axis_label(1)));
        // Runs with different time grids share no desired angle.
        assert!(!svgs[0].contains("desired"));
    }
    let same = [("pid", &a), ("fuzzy", &a)];
    let q = crate::svg::render_svg(&compare_runs("q", Signal::Q, &same, None).unwrap());
    assert!(q.contains("desired"));
}

#[test]
fn compare_paths_and_bars() {
    let (a, b) = (circle_record(1001, false), circle_record(1001, true));
    let fig = compare_paths("End-effector paths", &[("ground", &a), ("orbit", &b)]).unwrap();
    check(
        &[("paths", fig)],
        &[("paths", SINGLE_HEIGHT)],
        &["End-effector paths", "ground", "orbit", "desired", "start"],
    );
    let fig = bar_chart(
        "RMS joint error",
        "rms error (rad)",
        &[
            ("fig09-pid-ground", 0.012),
            ("fig10-pid-space", -0.3),
            ("nan", f64::NAN),
        ],
    )
    .unwrap();
    check(
        &[("rms", fig)],
        &[("rms", SINGLE_HEIGHT)],
        &[
            "RMS joint error",
            "fig09-pid-ground",
            "fig10-pid-space",
            "rms error (rad)",
            "-0.300",
        ],
    );
    assert_eq!(bar_chart("t", "v", &[]), Err(FigureError::NoBars));
}

#[test]
fn series_chart_draws_one_panel_per_entry() {
    let x: Vec<f64> = (0..50).map(f64::from).collect();
    let panels = [
        SeriesPanel {
            y_label: "cost".into(),
            lines: vec![(
                "best so far".into(),
                x.iter().map(|i| 1.0 / (1.0 + i)).collect(),
            )],
        },
        SeriesPanel {
            y_label: "controller.kp".into(),
            lines: vec![("best vertex".into(), x.iter().map(|i| 250.0 + i).collect())],
        },
    ];
    let fig = series_chart("Tuning: rms", "iteration", &x, &panels).unwrap();
    check(
        &[("convergence", fig)],
        &[("convergence", TWO)],
        &[
            "Tuning: rms",
            "iteration",
            "cost",
            "controller.kp",
            "best vertex",
        ],
    );
    assert_eq!(
        series_chart("t", "x", &[], &panels),
        Err(FigureError::Nothing)
    );
}

#[test]
fn degenerate_signals_do_not_panic() {
    let odd = info("odd", "Odd data");
    let mut r = circle_record(301, true);
    // Constant gains (a plain PID), an all-zero error, NaN and infinities inside, a signal
    // that is NaN throughout, a base that never moves.
    r.joint_signals[0].values[0]
        .iter_mut()
        .for_each(|v| *v = 250.0);
    r.joint_signals[1].values[1]
        .iter_mut()
        .for_each(|v| *v = 0.0);
    r.e[0].iter_mut().for_each(|v| *v = 0.0);
    r.tau[0][100] = f64::NAN;
    r.tau[1][7] = f64::INFINITY;
    r.q[1][200] = f64::NEG_INFINITY;
    r.x[50] = f64::NAN;
    r.joint_signals[2].values[1]
        .iter_mut()
        .for_each(|v| *v = f64::NAN);
    r.base_x.iter_mut().for_each(|v| *v = 0.0);
    r.base_y.iter_mut().for_each(|v| *v = 0.0);
    r.base_angle.iter_mut().for_each(|v| *v = 1e-12);
    r.t[3] = f64::NAN;
    let figs = case_figures(&odd, &r).unwrap();
    assert_eq!(figs.len(), 6);
    for (_, f) in &figs {
        png_size(&render(f).unwrap().png);
    }
    // One sample, huge and tiny magnitudes.
    let mut one = circle_record(1, false);
    one.tau[0][0] = 1e300;
    one.e[1][0] = -1e-300;
    let mut wild = circle_record(50, false);
    wild.tau[0][10] = -1e308;
    wild.tau[0][11] = 1e308;
    let mut figs = case_figures(&odd, &one).unwrap();
    figs.extend(case_figures(&odd, &wild).unwrap());
    figs.push(("p", compare_paths("p", &[("wild", &wild)]).unwrap()));
    for (_, f) in &figs {
        png_size(&render(f).unwrap().png);
    }
}

#[test]
fn empty_input_is_an_error() {
    let e = case_figures(
        &info("empty", "Empty"),
        &Record::with_capacity(
            2,
            0,
            true,
            spacearm_sim::controller::Signals {
                per_joint: spacearm_sim::controller::GAINS,
                scalar: &[],
            },
        ),
    )
    .unwrap_err();
    assert!(e.to_string().contains("no samples"), "{e}");
    assert_eq!(
        compare_runs("x", Signal::Tau, &[], None).unwrap_err(),
        FigureError::NoRuns
    );
    let empty = Record::default();
    let full = circle_record(10, false);
    let e = compare_paths("x", &[("ok", &full), ("bad", &empty)]).unwrap_err();
    assert!(e.to_string().contains("\"bad\""), "{e}");
}

/// The `d` of the one series path labelled `label`; panics unless there is exactly one.
fn series_path<'s>(svg: &'s str, label: &str) -> &'s str {
    let title = format!("<title>{label}</title>");
    let paths: Vec<&str> = svg
        .lines()
        .filter(|l| l.starts_with("<path class=\"series\"") && l.contains(&title))
        .collect();
    assert_eq!(paths.len(), 1, "{label}: {paths:?}");
    let d = paths[0].split(" d=\"").nth(1).unwrap();
    &d[..d.find('"').unwrap()]
}

/// Length of the polyline `d` (`M x y L x y x y ...`, subpaths joined), px.
fn path_length(d: &str) -> f64 {
    let v: Vec<f64> = d
        .replace(['M', 'L'], " ")
        .split_whitespace()
        .map(|t| t.parse().unwrap())
        .collect();
    v.chunks_exact(2)
        .collect::<Vec<_>>()
        .windows(2)
        .map(|w| (w[1][0] - w[0][0]).hypot(w[1][1] - w[0][1]))
        .sum()
}

/// The release runs track a two-lap circle: its dashes were drawn over themselves.
#[test]
fn a_two_lap_desired_path_is_drawn_once() {
    let two = circle_run(2001, true, 20.0);
    let figs = case_figures(&info("beyond-release-pid", "Release"), &two).unwrap();
    let (stem, fig) = &figs[4];
    assert_eq!(*stem, "path");
    // In the figure: one lap of 1000 steps, closed; the actual path left whole.
    let series = &fig.panels[0].series;
    assert_eq!(series[0].label.as_deref(), Some("desired"));
    assert_eq!(series[0].points.len(), 1001);
    assert_eq!(series[1].points.len(), 2001);
    // In the SVG: one desired element, as long as one lap of the circle (radius 0.28 m).
    let svg = crate::svg::render_svg(fig);
    let l = layout(fig);
    let px_per_m = (l.panels[0].x.to_px(1.0) - l.panels[0].x.to_px(0.0)).abs();
    let lap = std::f64::consts::TAU * 0.28 * px_per_m;
    let drawn = path_length(series_path(&svg, "desired"));
    assert!(
        (drawn - lap).abs() < 0.01 * lap,
        "drawn {drawn} px, one lap {lap} px"
    );
    // The same in a comparison of paths; and a one-lap run is drawn whole.
    let fig = compare_paths("paths", &[("two laps", &two)]).unwrap();
    assert_eq!(fig.panels[0].series[0].points.len(), 1001);
    series_path(&crate::svg::render_svg(&fig), "desired");
    let one = case_figures(&info("a", "b"), &circle_record(1001, false)).unwrap();
    assert_eq!(one[4].1.panels[0].series[0].points.len(), 1001);
}

#[test]
fn one_lap_finds_the_period_only_when_the_path_repeats() {
    let circle = |n: usize, laps: f64| -> (Vec<f64>, Vec<f64>) {
        (0..n)
            .map(|k| {
                let a = std::f64::consts::TAU * laps * k as f64 / (n - 1) as f64;
                (a.cos(), a.sin())
            })
            .unzip()
    };
    let (x, y) = circle(2001, 2.0);
    assert_eq!(one_lap(&x, &y), 1001);
    let (x, y) = circle(3001, 3.0);
    assert_eq!(one_lap(&x, &y), 1001);
    // A lap and a half: the second part still repeats the first.
    let (x, y) = circle(1501, 1.5);
    assert_eq!(one_lap(&x, &y), 1001);
    // Less than a lap, and a spiral that comes back near its start but does not repeat.
    let (x, y) = circle(900, 0.9);
    assert_eq!(one_lap(&x, &y), 900);
    let (mut x, y) = circle(2001, 2.0);
    for (k, v) in x.iter_mut().enumerate() {
        *v *= 1.0 + 1e-3 * k as f64 / 2000.0;
    }
    assert_eq!(one_lap(&x, &y), 2001);
    // A point that stays put, and degenerate input.
    assert_eq!(one_lap(&[1.0; 5], &[2.0; 5]), 5);
    assert_eq!(one_lap(&[], &[]), 0);
}

#[test]
fn the_release_is_marked_on_time_plots_and_on_the_path() {
    let two = circle_run(2001, true, 20.0);
    let released = CaseInfo {
        name: "beyond-release-pid",
        title: "Release",
        release_at: Some(10.0),
    };
    let figs = case_figures(&released, &two).unwrap();
    for (stem, fig) in &figs {
        let time = fig.panels.iter().all(|p| p.shared_x);
        for p in &fig.panels {
            let lines: Vec<f64> = p.vlines.iter().map(|v| v.x).collect();
            assert_eq!(lines, if time { vec![10.0] } else { vec![] }, "{stem}");
        }
        let svg = crate::svg::render_svg(fig);
        assert!(svg.contains(&format!(">{RELEASE}</text>")), "{stem}");
    }
    // On the path, a marker where the arm was at the release.
    let path = &figs[4].1.panels[0];
    let m = path
        .markers
        .iter()
        .find(|m| m.label.as_deref() == Some(RELEASE))
        .unwrap();
    assert_eq!(m.at, (two.x[1000], two.y[1000]));
    // The line sits at 10 s on the time axis: half-way along a 0–20 s plot.
    let l = layout(&figs[1].1);
    let p = &l.panels[0];
    assert!((p.x.to_px(10.0) - (p.plot.x + p.plot.w / 2.0)).abs() < 1e-9);
    // Comparisons mark it too, on every panel.
    let fig = compare_runs("e", Signal::Error, &[("pid", &two)], Some(10.0)).unwrap();
    assert!(fig.panels.iter().all(|p| p.vlines.len() == 1));
}

/// The colour of the PNG's pixel nearest (x, y), px.
fn pixel_at(p: &resvg::tiny_skia::Pixmap, (x, y): (f64, f64)) -> (u8, u8, u8) {
    let c = p.pixel(x.round() as u32, y.round() as u32).unwrap();
    (c.red(), c.green(), c.blue())
}

/// A release after whole laps puts the arm back where it started: the release diamond was
/// drawn under the start circle and hidden. Read back from the pixels: the release colour at
/// the spot, the start's black rim still around it, in the planar path and in each of the
/// three views of a spatial one (whose desired path is drawn one lap long, as the planar one).
#[test]
fn a_release_where_the_run_started_shows_over_the_start_marker() {
    let mut two = circle_run(2001, true, 20.0);
    two.x[1000] = two.x[0];
    two.y[1000] = two.y[0];
    let released = CaseInfo {
        name: "beyond-release-pid",
        title: "Release",
        release_at: Some(10.0),
    };
    let mut spatial = two.clone();
    spatial.z = vec![0.3; spatial.len()];
    spatial.z_des = vec![0.3; spatial.len()];
    for (rec, panels) in [(&two, 1), (&spatial, 3)] {
        let figs = case_figures(&released, rec).unwrap();
        let (stem, fig) = &figs[4];
        assert_eq!(*stem, "path");
        let svg = crate::svg::render_svg(fig);
        let pixels = crate::raster::rasterise(&svg).unwrap();
        let l = layout(fig);
        assert_eq!(l.panels.len(), panels);
        for (panel, pl) in fig.panels.iter().zip(&l.panels) {
            // One lap of the two-lap desired path, in the spatial views too.
            assert_eq!(panel.series[0].label.as_deref(), Some("desired"));
            assert_eq!(panel.series[0].points.len(), 1001);
            let m = |label: &str| {
                let m = panel.markers.iter();
                m.clone()
                    .find(|m| m.label.as_deref() == Some(label))
                    .unwrap()
                    .at
            };
            let (start, release) = (m("start"), m(RELEASE));
            assert_eq!(start, release);
            let at = (pl.x.to_px(release.0), pl.y.to_px(release.1));
            let c = palette::run(1);
            assert_eq!(pixel_at(&pixels, at), (c.r, c.g, c.b), "release hidden");
            // The start's rim (radius 7.8 px) shows beside the diamond's tips (6.5 px).
            let rim = (0..=20)
                .map(|i| pixel_at(&pixels, (at.0 + 7.0 + 0.1 * f64::from(i), at.1)))
                .any(|(r, g, b)| r < 90 && g < 90 && b < 90);
            assert!(rim, "start hidden");
        }
    }
}

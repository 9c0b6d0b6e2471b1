//! The animated `report.html` in a real browser: headless Chromium loads the page written by
//! `reproduce` (and by `simulate`) from disk, and its test hook (`#test&t=…&click=…&play=…`)
//! sets the time, presses a plot and plays; the hook writes what it did into the DOM, which
//! `--dump-dom` prints. Checked here: the end effector is drawn where the CSV puts it (to a
//! pixel), pressing a plot moves the arm to that time, play advances time, the page logs no
//! error, and it is ready in under a second. Screenshots go to `target/browser-artefacts/`.
//!
//! Without Chromium the test is skipped with a message, unless `SPACEARM_REQUIRE_BROWSER=1`
//! (set by `.ci/run`), which makes a missing browser a failure.

use crate::common;

use std::path::{Path, PathBuf};
use std::process::Command;

use common::{repo, spacearm};
use serde_json::Value;

/// The browser to drive: `SPACEARM_CHROMIUM`, else the first of the usual names found.
fn chromium() -> Option<PathBuf> {
    if let Some(p) = std::env::var_os("SPACEARM_CHROMIUM") {
        return Some(PathBuf::from(p)).filter(|p| p.is_file());
    }
    let path = std::env::var_os("PATH").unwrap_or_default();
    [
        "chromium",
        "chromium-browser",
        "google-chrome",
        "google-chrome-stable",
    ]
    .iter()
    .flat_map(|name| std::env::split_paths(&path).map(move |d| d.join(name)))
    .find(|p| p.is_file())
}

/// The browser, or `None` (after saying why) when the test may be skipped.
fn browser_or_skip() -> Option<PathBuf> {
    let found = chromium();
    if found.is_none() {
        let required = std::env::var("SPACEARM_REQUIRE_BROWSER").is_ok_and(|v| v == "1");
        assert!(
            !required,
            "SPACEARM_REQUIRE_BROWSER=1 but no chromium found (install the Debian package \
             `chromium` or set SPACEARM_CHROMIUM)"
        );
        // Straight to stderr, past the test harness's capture, so that the skip is seen.
        use std::io::Write as _;
        let _ = writeln!(
            std::io::stderr(),
            "SKIPPED: no chromium on PATH (install the Debian package `chromium`); the animated \
             report was not checked in a browser"
        );
    }
    found
}

/// Where screenshots are kept: `target/browser-artefacts/`.
fn artefacts() -> PathBuf {
    let target =
        std::env::var_os("CARGO_TARGET_DIR").map_or_else(|| repo().join("target"), PathBuf::from);
    let dir = target.join("browser-artefacts");
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

/// Headless Chromium on `page#hash` with its own profile in `profile`: the DOM after the
/// virtual-time budget (when given) and stderr.
fn run_browser(
    exe: &Path,
    profile: &Path,
    page: &Path,
    hash: &str,
    extra: &[&str],
) -> (String, String) {
    let url = format!("file://{}#{hash}", page.display());
    let out = Command::new(exe)
        .args([
            "--headless",
            "--no-sandbox",
            "--disable-gpu",
            "--no-first-run",
            "--hide-scrollbars",
            "--window-size=1200,1000",
            "--enable-logging=stderr",
        ])
        .arg(format!("--user-data-dir={}", profile.display()))
        .args(extra)
        .arg(&url)
        .output()
        .expect("run chromium");
    let stderr = String::from_utf8_lossy(&out.stderr).into_owned();
    assert!(out.status.success(), "chromium failed on {url}: {stderr}");
    (String::from_utf8_lossy(&out.stdout).into_owned(), stderr)
}

/// `spacearm simulate examples/EXAMPLE --out DIR/sim` with `extra` arguments, which must
/// succeed; the output folder.
fn simulate_into(dir: &Path, example: &str, extra: &[&str]) -> PathBuf {
    let out_dir = dir.join("sim");
    let scenario = repo().join("examples").join(example);
    let mut args = vec![
        "simulate",
        scenario.to_str().unwrap(),
        "--out",
        out_dir.to_str().unwrap(),
    ];
    args.extend_from_slice(extra);
    let (code, _, err) = spacearm(&args);
    assert_eq!(code, 0, "{err}");
    out_dir
}

/// The JSON the page's test hook wrote into `<pre id="sa-test">`.
fn hook_output(dom: &str) -> Value {
    let start = dom.rfind("<pre id=\"sa-test\">").unwrap_or_else(|| {
        panic!(
            "the page wrote no test output: {}",
            &dom[..dom.len().min(2000)]
        )
    });
    let text = &dom[start + "<pre id=\"sa-test\">".len()..];
    let text = &text[..text.find("</pre>").expect("closed pre")];
    let text = text
        .replace("&lt;", "<")
        .replace("&gt;", ">")
        .replace("&quot;", "\"")
        .replace("&amp;", "&");
    serde_json::from_str(&text).unwrap_or_else(|e| panic!("{e}: {text}"))
}

/// Console messages Chromium logged as errors (`--enable-logging=stderr`).
fn console_errors(stderr: &str) -> Vec<&str> {
    stderr
        .lines()
        .filter(|l| l.contains("CONSOLE") && (l.contains("Uncaught") || l.contains("ERROR")))
        .collect()
}

/// A CSV as a header and rows of numbers.
fn read_csv(path: &Path) -> (Vec<String>, Vec<Vec<f64>>) {
    let text = std::fs::read_to_string(path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    let mut lines = text.lines();
    let header = lines.next().unwrap().split(',').map(String::from).collect();
    let rows = lines
        .map(|l| l.split(',').map(|v| v.parse().unwrap()).collect())
        .collect();
    (header, rows)
}

/// Where one view drew the end effector (client px) and where the CSV has it along the view's
/// axes (m), with the view's pixels per metre read from its scale bar.
struct Drawn {
    px: [f64; 2],
    world: [f64; 2],
    px_per_m: f64,
}

/// One probe of one column: the end effector drawn where the CSV has it, to a pixel; the
/// sample shown is the last at or before the time asked for; each view drawn as
/// [`check_view`] wants. Returns what each view drew.
fn check_probe(csv_of: &dyn Fn(&str) -> PathBuf, p: &Value, asked: f64) -> Vec<Drawn> {
    let run = p["run"].as_str().unwrap();
    let (header, rows) = read_csv(&csv_of(run));
    let col = |name: &str| header.iter().position(|h| h == name).unwrap();
    let row = &rows[p["row"].as_u64().unwrap() as usize];
    let t = row[col("t")];
    assert!((t - p["t"].as_f64().unwrap()).abs() < 1e-9, "{run}: {p}");
    let last = rows.last().unwrap()[col("t")];
    assert!(
        t <= asked.min(last) + 1e-9 && asked.min(last) - t < 0.05,
        "{run} at {asked}: {t}"
    );
    // Every view: a planar arm's one (x–y), a spatial arm's three (x–z, y–z, x–y).
    let views = p["views"].as_array().unwrap();
    let mut drawn_all = Vec::new();
    for view in views {
        let axis = |k: &str| ["x", "y", "z"][view[k].as_u64().unwrap() as usize];
        let (h, v) = (row[col(axis("h"))], row[col(axis("v"))]);
        let m = &view["map"];
        let f = |k: &str| m[k].as_f64().unwrap();
        let want = [
            f("left") + (f("ox") + (h - f("hmin")) * f("s")) * f("ratio"),
            f("top") + (f("oy") + (f("vmax") - v) * f("s")) * f("ratio"),
        ];
        let drawn = [
            view["ee"][0].as_f64().unwrap(),
            view["ee"][1].as_f64().unwrap(),
        ];
        let off = ((drawn[0] - want[0]).powi(2) + (drawn[1] - want[1]).powi(2)).sqrt();
        assert!(
            off <= 1.0,
            "{run} at t = {t}, view {}–{}: drawn {drawn:?}, CSV says {want:?} ({off:.2} px)",
            axis("h"),
            axis("v")
        );
        let px_per_m = check_view(run, view);
        drawn_all.push(Drawn {
            px: drawn,
            world: [h, v],
            px_per_m,
        });
    }
    check_one_scale(run, views);
    for plot in p["plots"].as_array().unwrap() {
        check_plot(run, plot);
    }
    drawn_all
}

fn num(v: &Value) -> f64 {
    v.as_f64().unwrap_or_else(|| panic!("not a number: {v}"))
}

/// A box `[left, top, right, bottom]` as drawn.
fn rect(v: &Value) -> [f64; 4] {
    [num(&v[0]), num(&v[1]), num(&v[2]), num(&v[3])]
}

fn overlap(a: [f64; 4], b: [f64; 4]) -> bool {
    a[0] < b[2] && b[0] < a[2] && a[1] < b[3] && b[1] < a[3]
}

fn inside(a: [f64; 4], outer: [f64; 4]) -> bool {
    a[0] >= outer[0] - 0.5
        && a[1] >= outer[1] - 0.5
        && a[2] <= outer[2] + 0.5
        && a[3] <= outer[3] + 0.5
}

/// One arm view as drawn: bodies and ground marks under the paths and the end effector (which
/// is what the browser finds on top at its centre); ground marks inside the view and off the
/// scale bar, and none in a top view (x–y of a spatial arm). Returns the scale bar's px/m.
fn check_view(run: &str, view: &Value) -> f64 {
    let classes: Vec<&str> = view["order"]
        .as_array()
        .unwrap()
        .iter()
        .map(|c| c.as_str().unwrap())
        .collect();
    let first = |c: &str| classes.iter().position(|k| *k == c);
    let last_under = classes
        .iter()
        .rposition(|k| *k == "sa-body" || *k == "sa-ground");
    for over in ["sa-desired", "sa-trace", "sa-ee"] {
        let at = first(over).unwrap_or_else(|| panic!("{run}: no {over}"));
        assert!(
            last_under.is_none_or(|u| u < at),
            "{run}: {over} drawn under a body: {classes:?}"
        );
    }
    assert_eq!(view["on_top"], "sa-ee", "{run}: the end effector is hidden");
    let svg = rect(&view["svg"]);
    let scale = &view["scale"];
    let bar: Vec<[f64; 4]> = scale["box"].as_array().unwrap().iter().map(rect).collect();
    let ground = view["ground"].as_array().unwrap();
    if view["name"].as_str().unwrap().starts_with("top") {
        assert!(ground.is_empty(), "{run}: a ground mark in the top view");
    }
    for g in ground.iter().map(rect) {
        assert!(
            inside(g, svg),
            "{run}: ground mark {g:?} leaves the view {svg:?}"
        );
        for b in &bar {
            assert!(
                !overlap(g, *b),
                "{run}: ground mark {g:?} on the scale bar {b:?}"
            );
        }
    }
    let (m, px) = (num(&scale["m"]), num(&scale["px"]));
    assert!(m > 0.0 && px > 10.0, "{run}: scale bar {scale}");
    px / m
}

/// The views of one run share one scale: the same metres and pixels on every scale bar.
fn check_one_scale(run: &str, views: &[Value]) {
    let s0 = &views[0]["scale"];
    for v in views {
        assert_eq!(v["scale"]["m"], s0["m"], "{run}: scale bars differ");
        assert!(
            (num(&v["scale"]["px"]) - num(&s0["px"])).abs() < 1e-6,
            "{run}"
        );
        assert_eq!(v["map"]["s"], views[0]["map"]["s"], "{run}: scales differ");
    }
}

/// One time plot as drawn: at least four distinct y tick labels, none cut at the edge, and four
/// on the time axis, the time axis labelled, every legend key inside the plot, clear of the
/// title and of the other keys and in its line's colour, and as many line colours as lines (up
/// to ten).
fn check_plot(run: &str, plot: &Value) {
    let id = plot["id"].as_str().unwrap();
    let labels = |k: &str| -> Vec<String> {
        plot[k]
            .as_array()
            .unwrap()
            .iter()
            .map(|t| t.as_str().unwrap().to_string())
            .collect()
    };
    for axis in ["yticks", "tticks"] {
        let mut l = labels(axis);
        assert!(l.len() >= 4, "{run} plot {id}: {axis} {l:?}");
        l.dedup();
        assert_eq!(
            l.len(),
            labels(axis).len(),
            "{run} plot {id}: repeated {axis}"
        );
    }
    assert_eq!(labels("taxis"), ["t (s)"], "{run} plot {id}");
    let area = [
        num(&plot["left"]),
        f64::NEG_INFINITY,
        num(&plot["right"]),
        f64::INFINITY,
    ];
    let title = rect(&plot["title"]);
    assert!(
        inside(title, area),
        "{run} plot {id}: title {title:?} past the plot {area:?}"
    );
    let mut taken = vec![title];
    for key in plot["keys"].as_array().unwrap() {
        let b = rect(&key["box"]);
        assert!(
            inside(b, area),
            "{run} plot {id}: key {key} past the plot {area:?}"
        );
        assert!(
            taken.iter().all(|t| !overlap(*t, b)),
            "{run} plot {id}: key {key} overlaps"
        );
        taken.push(b);
    }
    for b in plot["ytick_boxes"].as_array().unwrap().iter().map(rect) {
        assert!(
            inside(b, area),
            "{run} plot {id}: a tick label {b:?} cut at the edge"
        );
    }
    let strokes = plot["strokes"].as_array().unwrap();
    let keys = plot["keys"].as_array().unwrap();
    if strokes.len() > 1 {
        let fills: Vec<&Value> = keys.iter().map(|k| &k["fill"]).collect();
        assert_eq!(
            fills,
            strokes.iter().collect::<Vec<_>>(),
            "{run} plot {id}: keys not in their line's colour"
        );
    }
    let mut distinct: Vec<&Value> = strokes.iter().collect();
    distinct.sort_by_key(|v| v.to_string());
    distinct.dedup();
    assert_eq!(
        distinct.len(),
        strokes.len().min(10),
        "{run} plot {id}: colours {strokes:?}"
    );
}

/// The hook's probes: every column at every time asked checked against its CSV; the end
/// effector moves between the first two times, and in every view by the CSV's distance times
/// the scale bar's pixels per metre (the drawing is to the scale it states); runs compared
/// side by side share one scale and line up.
fn check_probes(out: &Value, csv_of: &dyn Fn(&str) -> PathBuf, times: &[f64]) -> usize {
    let probes = out["probes"].as_array().unwrap();
    assert_eq!(probes.len(), times.len());
    let mut checked = 0;
    let mut first: Vec<Vec<Drawn>> = Vec::new();
    for (i, probe) in probes.iter().enumerate() {
        let mut j = 0;
        for (g, group) in probe["groups"].as_array().unwrap().iter().enumerate() {
            let cols = group.as_array().unwrap();
            let scale = cols[0]["map"]["s"].as_f64().unwrap();
            for c in cols {
                assert_eq!(
                    c["map"]["s"].as_f64().unwrap(),
                    scale,
                    "group {g}: one scale"
                );
                let drawn = check_probe(csv_of, c, times[i]);
                if i == 0 {
                    first.push(drawn);
                } else if i == 1 {
                    for (a, b) in first[j].iter().zip(&drawn) {
                        check_to_scale(&c["run"], a, b);
                    }
                }
                j += 1;
                checked += 1;
            }
            check_aligned(g, cols);
        }
    }
    checked
}

/// The end effector's drawn move between two instants is the CSV's move times the scale bar's
/// pixels per metre, to a pixel.
fn check_to_scale(run: &Value, a: &Drawn, b: &Drawn) {
    let drawn = (b.px[0] - a.px[0]).hypot(b.px[1] - a.px[1]);
    let metres = (b.world[0] - a.world[0]).hypot(b.world[1] - a.world[1]);
    let want = metres * a.px_per_m;
    assert!(
        (drawn - want).abs() <= 1.0 + 0.002 * want,
        "{run}: drawn {drawn:.2} px, the CSV's {metres:.4} m at the scale bar's {:.2} px/m is {want:.2} px",
        a.px_per_m
    );
}

/// Columns side by side line up: their first views at one height, and the areas of their
/// i-th plots at one height with the cursor at the same place across them.
fn check_aligned(g: usize, cols: &[Value]) {
    let tops: Vec<f64> = cols.iter().map(|c| num(&c["views"][0]["svg"][1])).collect();
    assert!(
        tops.iter().all(|t| (t - tops[0]).abs() < 0.5),
        "group {g}: arm views at {tops:?}"
    );
    let rows = cols
        .iter()
        .map(|c| c["plots"].as_array().unwrap().len())
        .min()
        .unwrap_or(0);
    for i in 0..rows {
        let row: Vec<&Value> = cols.iter().map(|c| &c["plots"][i]).collect();
        for p in &row {
            assert!(
                (num(&p["area_top"]) - num(&row[0]["area_top"])).abs() < 0.5,
                "group {g}, plot {i}: areas at different heights"
            );
            assert!(
                (num(&p["cursor"]) - num(&row[0]["cursor"])).abs() < 0.01,
                "group {g}, plot {i}: cursors differ"
            );
        }
    }
}

/// The desired path is drawn once: its drawn length in each view is one lap of the CSV's
/// desired path (the `period` s from the start) at the scale bar's pixels per metre. The
/// release runs track two laps of the circle; drawn whole, the second lap's dashes filled the
/// first's gaps.
fn check_desired_once(out: &Value, csv_of: &dyn Fn(&str) -> PathBuf, period: f64) -> usize {
    let mut checked = 0;
    for group in out["probes"][0]["groups"].as_array().unwrap() {
        for c in group.as_array().unwrap() {
            let run = c["run"].as_str().unwrap();
            let (header, rows) = read_csv(&csv_of(run));
            let col = |name: &str| header.iter().position(|h| h == name).unwrap();
            let lap: Vec<&Vec<f64>> = rows
                .iter()
                .filter(|r| r[col("t")] <= period + 1e-9)
                .collect();
            for view in c["views"].as_array().unwrap() {
                let axis =
                    |k: &str| ["x_des", "y_des", "z_des"][view[k].as_u64().unwrap() as usize];
                let (h, v) = (col(axis("h")), col(axis("v")));
                let metres: f64 = lap
                    .windows(2)
                    .map(|w| (w[1][h] - w[0][h]).hypot(w[1][v] - w[0][v]))
                    .sum();
                let want = metres * num(&view["scale"]["px"]) / num(&view["scale"]["m"]);
                let drawn = num(&view["desired_px"]);
                assert!(
                    (drawn - want).abs() <= 0.01 * want + 1.0,
                    "{run}: the desired path is drawn {drawn:.1} px long, one lap is {want:.1} px"
                );
            }
            checked += 1;
        }
    }
    checked
}

/// Pressing the first plot at 40 % of its width moves the clock there and the arm with it;
/// dragging the slider to 25 % does the same; at speed 2×, playing for 1.5 s of (virtual) time
/// advances the clock by about 3 s, no more.
fn check_click_slider_and_play(out: &Value, csv_of: &dyn Fn(&str) -> PathBuf) {
    let mut at = 0.0;
    for (what, fraction, tolerance) in [("click", 0.4, 0.03), ("slider", 0.25, 0.001)] {
        let o = &out[what];
        let span = [num(&o["span"][0]), num(&o["span"][1])];
        let want = span[0] + fraction * (span[1] - span[0]);
        let got = num(&o["time"]);
        assert!(
            (got - want).abs() < tolerance * (span[1] - span[0]),
            "{what} at {fraction}: time {got}, want {want}"
        );
        for c in o["probe"].as_array().unwrap() {
            check_probe(csv_of, c, got);
        }
        at = got;
    }
    let play = &out["play"];
    let (before, after) = (num(&play["before"]), num(&play["after"]));
    assert!((before - at).abs() < 1e-9, "{play}");
    assert_eq!(num(&play["speed"]), 2.0, "{play}");
    assert!(
        after > before + 1.5 + 0.3 && after <= before + 3.0 + 0.2,
        "1.5 s of play at 2× moved the clock from {before} to {after}"
    );
}

fn check_no_errors(out: &Value, stderr: &str) {
    assert_eq!(
        out["errors"],
        Value::Array(vec![]),
        "the page logged errors"
    );
    let logged = console_errors(stderr);
    assert!(logged.is_empty(), "console errors: {logged:#?}");
}

#[test]
fn the_reproduce_report_draws_the_arm_where_the_csv_has_it_and_plays() {
    let Some(exe) = browser_or_skip() else {
        return;
    };
    let dir = tempfile::tempdir().unwrap();
    let out_dir = dir.path().join("rp");
    let (code, _, err) = spacearm(&[
        "reproduce",
        "--out",
        out_dir.to_str().unwrap(),
        "--quiet",
        "--no-plots",
    ]);
    assert_eq!(code, 0, "{err}");
    let page = out_dir.join("report.html");
    let size = std::fs::metadata(&page).unwrap().len();
    assert!(size < 600_000, "report.html is {size} bytes");
    let csv_of = |run: &str| out_dir.join(run).join(format!("{run}.csv"));
    let profile = dir.path().join("profile");
    let times = [0.0, 2.5, 7.33, 10.0, 10.06, 19.99];
    let list: Vec<String> = times.iter().map(|t| t.to_string()).collect();
    let hash = format!(
        "test&t={}&click=0.4&slider=0.25&speed=2&play=1500",
        list.join(",")
    );
    let (dom, stderr) = run_browser(
        &exe,
        &profile,
        &page,
        &hash,
        &["--virtual-time-budget=6000", "--dump-dom"],
    );
    let out = hook_output(&dom);
    // Fig. 9 | 10, Fig. 12 | 13, the three releases, any one case.
    assert_eq!(out["groups"], 4, "{out}");
    let checked = check_probes(&out, &csv_of, &times);
    assert_eq!(checked, times.len() * (2 + 2 + 3 + 1));
    // Every run here tracks the paper's circle, one lap in 10 s (the releases two).
    assert_eq!(check_desired_once(&out, &csv_of, 10.0), 2 + 2 + 3 + 1);
    check_click_slider_and_play(&out, &csv_of);
    check_no_errors(&out, &stderr);
    // Ready in under a second of real time (no virtual time here): the best of three loads,
    // since other builds may share the machine.
    let mut ready = Vec::new();
    for _ in 0..3 {
        let (dom, stderr) = run_browser(&exe, &profile, &page, "test", &["--dump-dom"]);
        let out = hook_output(&dom);
        check_no_errors(&out, &stderr);
        ready.push(out["ready_ms"].as_f64().unwrap());
    }
    let best = ready.iter().copied().fold(f64::INFINITY, f64::min);
    assert!(best < 1000.0, "ready after {ready:?} ms");
    eprintln!("report.html: {size} bytes, ready after {ready:?} ms");
    // The error checks would see one: the same page with a faulty script fails them.
    let bad = dir.path().join("bad.html");
    let html = std::fs::read_to_string(&page).unwrap();
    let faulty = "</style><script>console.error('boom'); undefined_fn();</script>";
    std::fs::write(&bad, html.replacen("</style>", faulty, 1)).unwrap();
    let (dom, stderr) = run_browser(&exe, &profile, &bad, "test", &["--dump-dom"]);
    let errors = hook_output(&dom)["errors"].clone();
    assert_eq!(errors.as_array().map(Vec::len), Some(2), "{errors}");
    assert_eq!(console_errors(&stderr).len(), 1, "{stderr}");
    for (group, name) in [(0, "reproduce-fig09-fig10"), (2, "reproduce-releases")] {
        let shot = artefacts().join(format!("{name}.png"));
        let arg = format!("--screenshot={}", shot.display());
        let hash = format!("test&focus={group}&t=12");
        run_browser(
            &exe,
            &profile,
            &page,
            &hash,
            &["--virtual-time-budget=2000", &arg],
        );
        assert!(
            std::fs::metadata(&shot).unwrap().len() > 10_000,
            "{}",
            shot.display()
        );
    }
}

#[test]
fn the_simulate_report_of_one_case_plays_it() {
    let Some(exe) = browser_or_skip() else {
        return;
    };
    let dir = tempfile::tempdir().unwrap();
    let out_dir = simulate_into(dir.path(), "ground-to-orbit-pid.toml", &[]);
    let page = out_dir.join("report.html");
    let csv = std::fs::read_dir(&out_dir)
        .unwrap()
        .flatten()
        .map(|e| e.path())
        .find(|p| p.extension().is_some_and(|e| e == "csv"))
        .expect("a CSV");
    let csv_of = |_: &str| csv.clone();
    let times = [0.0, 3.0, 12.5];
    let profile = dir.path().join("profile");
    let hash = "test&t=0,3,12.5&click=0.4&slider=0.25&speed=2&play=1500";
    let (dom, stderr) = run_browser(
        &exe,
        &profile,
        &page,
        hash,
        &["--virtual-time-budget=6000", "--dump-dom"],
    );
    let out = hook_output(&dom);
    assert_eq!(out["groups"], 1, "{out}");
    assert_eq!(check_probes(&out, &csv_of, &times), times.len());
    // 20 s on the 10-s circle: one lap drawn.
    assert_eq!(check_desired_once(&out, &csv_of, 10.0), 1);
    check_click_slider_and_play(&out, &csv_of);
    check_no_errors(&out, &stderr);
    // Its figures are shown from the folder.
    let html = std::fs::read_to_string(&page).unwrap();
    assert!(html.contains("<img src=\"errors.png\""), "figures missing");
    let shot = artefacts().join("simulate-ground-to-orbit-pid.png");
    let arg = format!("--screenshot={}", shot.display());
    run_browser(
        &exe,
        &profile,
        &page,
        "test&t=8",
        &["--virtual-time-budget=2000", &arg],
    );
    assert!(std::fs::metadata(&shot).unwrap().len() > 10_000);
}

/// A URDF run (the 7-joint arm on its free-flying spacecraft) drawn in three orthographic
/// views: in each the end effector is where the CSV's x, y, z put it, to a pixel; the base body
/// is drawn as a box (six faces); play and a plot click work as for the planar arm.
#[test]
fn the_simulate_report_of_a_urdf_arm_draws_it_in_three_views() {
    let Some(exe) = browser_or_skip() else {
        return;
    };
    let dir = tempfile::tempdir().unwrap();
    let out_dir = simulate_into(dir.path(), "spacecraft7-orbit.toml", &[]);
    let page = out_dir.join("report.html");
    let csv = out_dir.join("spacecraft7-orbit.csv");
    let csv_of = |_: &str| csv.clone();
    let times = [0.5, 6.0];
    let profile = dir.path().join("profile");
    let (dom, stderr) = run_browser(
        &exe,
        &profile,
        &page,
        "test&t=0.5,6&click=0.4&slider=0.25&speed=2&play=1500",
        &["--virtual-time-budget=6000", "--dump-dom"],
    );
    let out = hook_output(&dom);
    assert_eq!(check_probes(&out, &csv_of, &times), times.len());
    let views = &out["probes"][0]["groups"][0][0]["views"];
    assert_eq!(views.as_array().unwrap().len(), 3, "{views}");
    check_click_slider_and_play(&out, &csv_of);
    check_no_errors(&out, &stderr);
    assert_eq!(
        dom.matches("class=\"sa-body\"").count(),
        6 * 3,
        "a box in each view"
    );
    let shot = artefacts().join("simulate-spacecraft7-orbit.png");
    let arg = format!("--screenshot={}", shot.display());
    run_browser(
        &exe,
        &profile,
        &page,
        "test&t=6",
        &["--virtual-time-budget=2000", &arg],
    );
    assert!(std::fs::metadata(&shot).unwrap().len() > 10_000);
}

/// A fixed-base URDF arm (the 6-joint industrial arm): its ground mark under joint 1 in the
/// front and side views, inside them and off their scale bars, and none in the top view (see
/// [`check_view`]); its 6 joints in 6 colours; the three views at one scale.
#[test]
fn the_simulate_report_of_a_fixed_urdf_arm_marks_the_ground_where_it_means_something() {
    let Some(exe) = browser_or_skip() else {
        return;
    };
    let dir = tempfile::tempdir().unwrap();
    let out_dir = simulate_into(dir.path(), "industrial6-ground.toml", &["--no-plots"]);
    let page = out_dir.join("report.html");
    let csv = out_dir.join("industrial6-ground.csv");
    let csv_of = |_: &str| csv.clone();
    let times = [0.0, 3.0];
    let profile = dir.path().join("profile");
    let (dom, stderr) = run_browser(
        &exe,
        &profile,
        &page,
        "test&t=0,3",
        &["--virtual-time-budget=4000", "--dump-dom"],
    );
    let out = hook_output(&dom);
    assert_eq!(check_probes(&out, &csv_of, &times), times.len());
    check_no_errors(&out, &stderr);
    let col = &out["probes"][1]["groups"][0][0];
    let marks: Vec<(String, usize)> = col["views"]
        .as_array()
        .unwrap()
        .iter()
        .map(|v| {
            (
                v["name"].as_str().unwrap().to_string(),
                v["ground"].as_array().unwrap().len(),
            )
        })
        .collect();
    let count = |prefix: &str| marks.iter().find(|(n, _)| n.starts_with(prefix)).unwrap().1;
    assert_eq!(
        (count("front"), count("side"), count("top")),
        (1, 1, 0),
        "{marks:?}"
    );
    let tau = col["plots"]
        .as_array()
        .unwrap()
        .iter()
        .find(|p| p["id"] == "tau")
        .unwrap();
    assert_eq!(tau["strokes"].as_array().unwrap().len(), 6);
    let shot = artefacts().join("simulate-industrial6-ground.png");
    let arg = format!("--screenshot={}", shot.display());
    run_browser(
        &exe,
        &profile,
        &page,
        "test&t=3",
        &["--virtual-time-budget=2000", &arg],
    );
    assert!(std::fs::metadata(&shot).unwrap().len() > 10_000);
}

/// A series of the page's data, decoded as the page does: `{c}` constant, or 16-bit steps `s`
/// above `o` in base64.
fn decode(ch: &Value, n: usize) -> Vec<f64> {
    if let Some(c) = ch["c"].as_f64() {
        return vec![c; n];
    }
    let abc = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
    let sextets: Vec<u32> = ch["b"]
        .as_str()
        .unwrap()
        .chars()
        .filter(|&c| c != '=')
        .map(|c| abc.find(c).unwrap() as u32)
        .collect();
    let mut bytes = Vec::new();
    for q in sextets.chunks(4) {
        let v = q
            .iter()
            .enumerate()
            .fold(0, |v, (i, &x)| v | (x << (18 - 6 * i)));
        bytes.extend([(v >> 16) as u8, (v >> 8) as u8, v as u8]);
    }
    let (o, s) = (ch["o"].as_f64().unwrap(), ch["s"].as_f64().unwrap());
    (0..n)
        .map(|k| o + s * f64::from(u16::from_le_bytes([bytes[2 * k], bytes[2 * k + 1]])))
        .collect()
}

/// Without a browser too: the page embeds its data (nothing fetched), and the end effector it
/// would draw at every kept sample is the CSV's to 0.1 mm, the base's joint 1 where the base's
/// size puts it.
#[test]
fn the_simulate_report_embeds_the_run_to_a_tenth_of_a_millimetre() {
    let dir = tempfile::tempdir().unwrap();
    let out_dir = simulate_into(dir.path(), "fuzzy-space.toml", &["--no-plots"]);
    let html = std::fs::read_to_string(out_dir.join("report.html")).unwrap();
    for (i, _) in html.match_indices("http") {
        assert!(
            html[i..].starts_with("http://www.w3.org/2000/svg"),
            "{}",
            &html[i..i + 60]
        );
    }
    let start = html.find("id=\"spacearm-data\">").unwrap() + "id=\"spacearm-data\">".len();
    let json = &html[start..start + html[start..].find("</script>").unwrap()];
    let data: Value = serde_json::from_str(json).unwrap();
    let run = &data["runs"][0];
    let (n, stride) = (
        run["n"].as_u64().unwrap() as usize,
        run["stride"].as_u64().unwrap() as usize,
    );
    let (header, rows) = read_csv(&out_dir.join("fuzzy-space.csv"));
    assert_eq!((rows.len() - 1) / stride + 1, n);
    let col = |name: &str| header.iter().position(|h| h == name).unwrap();
    let ee = &run["points"][run["skeleton"]["ee"].as_u64().unwrap() as usize];
    let (x, y) = (decode(&ee[0], n), decode(&ee[1], n));
    for k in 0..n {
        let row = &rows[k * stride];
        assert!(
            (x[k] - row[col("x")]).abs() < 1e-4,
            "x at row {}",
            k * stride
        );
        assert!(
            (y[k] - row[col("y")]).abs() < 1e-4,
            "y at row {}",
            k * stride
        );
    }
    // The free base: a body of four corners; joint 1 is 0.5 m from the centroid (Table 4).
    assert_eq!(run["skeleton"]["bodies"][0].as_array().unwrap().len(), 4);
    let j1 = &run["points"][run["skeleton"]["joints"][0].as_u64().unwrap() as usize];
    let (bx, by) = (
        decode(&run["points"][0][0], n),
        decode(&run["points"][0][1], n),
    );
    let (jx, jy) = (decode(&j1[0], n), decode(&j1[1], n));
    for k in 0..n {
        let d = ((jx[k] - bx[k]).powi(2) + (jy[k] - by[k]).powi(2)).sqrt();
        assert!((d - 0.5).abs() < 1e-4, "{d}");
        assert!((bx[k] - rows[k * stride][col("base_x")]).abs() < 1e-4);
    }
}

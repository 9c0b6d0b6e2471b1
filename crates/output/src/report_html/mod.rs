//! The animated `report.html` of `reproduce` and `simulate`: the arm in motion, played from the
//! recorded time series, with play/pause, speed, a time slider and time plots whose cursor
//! follows the time (pressing a plot moves the arm there). One file: the data (see [`data`]),
//! the script and the style are inside it, nothing is fetched.

pub mod data;
mod paper;
mod single;

pub use paper::reproduce_section;
pub use single::simulate_page;

pub use data::{Group, Run};

use std::fmt::Write as _;

use spacearm_plot::animation::{Motion, stride_for};
use spacearm_sim::Record;
use spacearm_sim::scenario::Case;

use crate::error::OutputError;

/// Samples kept per run at most: 50 per second over the paper's 10-s runs.
pub const MAX_SAMPLES: usize = 501;

const SCRIPT: &str = include_str!("viewer.js");
const STYLE: &str = include_str!("viewer.css");

/// Collects what the page logs as errors (uncaught exceptions, `console.error`) before any other
/// script runs; the browser test reads them back.
const ERROR_TRAP: &str = "window.__saErrors = [];\
window.addEventListener('error', function (e) { window.__saErrors.push(String(e.message)); });\
window.addEventListener('unhandledrejection', function (e) { window.__saErrors.push(String(e.reason)); });\
(function () { var o = console.error; console.error = function () { window.__saErrors.push(Array.prototype.join.call(arguments, ' ')); o.apply(console, arguments); }; })();";

/// The motion of one case's run: on a release, the base body is the orbiting model's.
pub fn motion(case: &Case, rec: &Record) -> Result<Motion, OutputError> {
    // A release is drawn with the orbiting plant: the record holds its base still until then.
    let plant = case
        .release
        .as_ref()
        .map_or(&case.plant, |(_, orbit)| orbit);
    let stride = stride_for(rec.len(), MAX_SAMPLES);
    Motion::of(plant.as_ref(), rec, stride).map_err(|source| OutputError::Motion {
        case: case.name.clone(),
        source,
    })
}

/// The case's title for the page: its description, else its name.
pub fn title(case: &Case) -> String {
    case.resolved
        .description
        .clone()
        .unwrap_or_else(|| case.name.clone())
}

/// The HTML of the animated section: a placeholder per group, the data and the script.
pub fn section(heading: &str, intro: &str, runs: &[Run], groups: &[Group]) -> String {
    let mut s = String::new();
    let _ = writeln!(
        s,
        "<section id=\"motion\">\n<h2>{}</h2>\n<p>{}</p>",
        escape(heading),
        escape(intro)
    );
    for i in 0..groups.len() {
        let _ = writeln!(s, "<div class=\"sa-group\" data-group=\"{i}\"></div>");
    }
    let _ = writeln!(
        s,
        "<noscript><p>The animation needs JavaScript.</p></noscript>\n\
         <script type=\"application/json\" id=\"spacearm-data\">{}</script>\n\
         <script>\n{SCRIPT}</script>\n</section>",
        data::page_json(runs, groups)
    );
    s
}

/// A whole page: `body` (HTML) under `title`, with the report's style and the viewer's.
pub fn page(title: &str, page_style: &str, body: &str) -> String {
    format!(
        "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n\
         <meta name=\"viewport\" content=\"width=device-width, initial-scale=1\">\n\
         <title>{}</title>\n<script>{ERROR_TRAP}</script>\n<style>\n{page_style}{STYLE}</style>\n\
         </head>\n<body>\n<main>\n{body}</main>\n</body>\n</html>\n",
        escape(title)
    )
}

/// Text as HTML.
pub fn escape(s: &str) -> String {
    s.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
        .replace('"', "&quot;")
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_page_holds_its_script_style_and_error_trap_and_fetches_nothing() {
        let p = page("a <b>", "", &section("Motion", "intro", &[], &[]));
        assert!(p.contains("<title>a &lt;b&gt;</title>"));
        assert!(p.find("__saErrors").unwrap() < p.find("spacearm-data").unwrap());
        assert!(p.contains(".sa-link"));
        for remote in ["http://", "https://", "src=\"//", "@import"] {
            let hits: Vec<&str> = p
                .match_indices(remote)
                .map(|(i, _)| &p[i..(i + 40).min(p.len())])
                .collect();
            // The SVG namespace is a name, not a fetch.
            assert!(
                hits.iter()
                    .all(|h| h.starts_with("http://www.w3.org/2000/svg")),
                "{hits:?}"
            );
        }
    }
}

/// The viewer on a spatial arm, in headless Chromium when there is one: three orthographic
/// views, each drawing the end effector where its projection puts it.
#[cfg(test)]
mod spatial_tests {
    use super::*;
    use spacearm_plot::animation::Skeleton;

    /// A 2-link spatial chain whose tip runs on a helix.
    fn helix(n: usize) -> Motion {
        let t: Vec<f64> = (0..n).map(|k| k as f64 * 0.02).collect();
        let points = t
            .iter()
            .map(|&t| {
                let tip = [t.cos(), t.sin(), 1.0 + 0.1 * t];
                vec![[0.0, 0.0, 0.0], [0.0, 0.0, 1.0], tip]
            })
            .collect();
        Motion {
            rows: (0..n).collect(),
            desired: t.iter().map(|&t| [t.cos(), t.sin(), 1.0]).collect(),
            t,
            points,
            skeleton: Skeleton {
                names: ["joint 1", "joint 2", "end effector"]
                    .map(String::from)
                    .into(),
                links: vec![[0, 1], [1, 2]],
                mounts: vec![],
                joints: vec![0, 1],
                anchors: vec![0],
                bodies: vec![],
                end_effector: 2,
            },
            dims: 3,
        }
    }

    fn chromium() -> Option<std::path::PathBuf> {
        let path = std::env::var_os("PATH").unwrap_or_default();
        std::env::split_paths(&path)
            .map(|d| d.join("chromium"))
            .find(|p| p.is_file())
    }

    #[test]
    fn a_spatial_arm_is_drawn_in_three_orthographic_views() {
        let Some(exe) = chromium() else {
            let required = std::env::var("SPACEARM_REQUIRE_BROWSER").is_ok_and(|v| v == "1");
            assert!(
                !required,
                "SPACEARM_REQUIRE_BROWSER=1 but no chromium on PATH"
            );
            use std::io::Write as _;
            let _ = writeln!(std::io::stderr(), "SKIPPED: no chromium on PATH");
            return;
        };
        let m = helix(301);
        let rec = Record::default();
        let runs = [Run {
            name: "helix",
            title: "a spatial arm",
            motion: &m,
            record: &rec,
            release_at: None,
        }];
        let groups = [Group {
            title: "3D".into(),
            note: String::new(),
            runs: vec![0],
            pick: false,
        }];
        let dir = tempfile::tempdir().unwrap();
        let file = dir.path().join("helix.html");
        let html = page("helix", "", &section("Motion", "", &runs, &groups));
        std::fs::write(&file, html).unwrap();
        let out = std::process::Command::new(exe)
            .args(["--headless", "--no-sandbox", "--disable-gpu", "--dump-dom"])
            .arg(format!(
                "--user-data-dir={}",
                dir.path().join("p").display()
            ))
            .arg(format!("file://{}#test&t=2.5", file.display()))
            .output()
            .unwrap();
        let dom = String::from_utf8_lossy(&out.stdout);
        let start = dom.rfind("<pre id=\"sa-test\">").expect("test output") + 18;
        let json = &dom[start..start + dom[start..].find("</pre>").unwrap()];
        let v: serde_json::Value = serde_json::from_str(&json.replace("&amp;", "&")).unwrap();
        assert_eq!(v["errors"], serde_json::json!([]));
        let probe = &v["probes"][0]["groups"][0][0];
        let k = probe["k"].as_u64().unwrap() as usize;
        assert_eq!(k, 125);
        let views = probe["views"].as_array().unwrap();
        assert_eq!(views.len(), 3);
        let tip = m.end_effector(k);
        for view in views {
            let (h, w) = (view["h"].as_u64().unwrap(), view["v"].as_u64().unwrap());
            let f = |key: &str| view["map"][key].as_f64().unwrap();
            let want = [
                f("left") + (f("ox") + (tip[h as usize] - f("hmin")) * f("s")) * f("ratio"),
                f("top") + (f("oy") + (f("vmax") - tip[w as usize]) * f("s")) * f("ratio"),
            ];
            let drawn = [
                view["ee"][0].as_f64().unwrap(),
                view["ee"][1].as_f64().unwrap(),
            ];
            let off = (drawn[0] - want[0]).hypot(drawn[1] - want[1]);
            assert!(off <= 1.0, "view {h}-{w}: drawn {drawn:?}, want {want:?}");
        }
    }
}

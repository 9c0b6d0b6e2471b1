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

use anyhow::Context;
use spacearm_plot::animation::{Motion, stride_for};
use spacearm_sim::Record;
use spacearm_sim::scenario::Case;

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
pub fn motion(case: &Case, rec: &Record) -> anyhow::Result<Motion> {
    let model = case
        .release
        .as_ref()
        .map_or(&case.plant, |(_, orbit)| orbit);
    Motion::of(model, rec, stride_for(rec.len(), MAX_SAMPLES))
        .with_context(|| format!("case {}", case.name))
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

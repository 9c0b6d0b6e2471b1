//! The `report.html` of `spacearm simulate`: one case, its key numbers, the arm in motion and
//! its figures.

use std::fmt::Write as _;

use spacearm_sim::metrics::worst;
use spacearm_sim::scenario::Case;
use spacearm_sim::{Metrics, Record};

use super::{Group, Run, escape, motion, page, section, title};
use crate::error::OutputError;

/// The whole page of one case; `figures` are the PNG files beside it.
pub fn simulate_page(
    case: &Case,
    rec: &Record,
    metrics: &Metrics,
    figures: &[String],
) -> Result<String, OutputError> {
    let m = motion(case, rec)?;
    let title = title(case);
    let runs = [Run {
        name: &case.name,
        title: &title,
        motion: &m,
        record: rec,
        release_at: case.resolved.release.map(|r| r.at),
    }];
    let groups = [Group {
        title: case.name.clone(),
        note: String::new(),
        runs: vec![0],
        pick: false,
    }];
    let mut body = format!("<h1>{}</h1>\n<table>\n", escape(&title));
    let rows = [
        (
            "RMS joint error (worst joint)",
            worst(&metrics.rms_joint_error),
            "rad",
        ),
        (
            "final joint error (worst joint)",
            worst(&metrics.final_joint_error),
            "rad",
        ),
        ("RMS task error", metrics.rms_task_error, "m"),
        (
            "peak torque (worst joint)",
            worst(&metrics.max_abs_torque),
            "N·m",
        ),
    ];
    for (what, v, unit) in rows {
        let _ = writeln!(body, "<tr><th>{what}</th><td>{v:.4} {unit}</td></tr>");
    }
    body.push_str("</table>\n");
    body.push_str(&section(
        "The arm in motion",
        "The run replayed from its recorded time series, drawn to scale. Press a plot to move \
         the arm to that instant.",
        &runs,
        &groups,
    ));
    if !figures.is_empty() {
        body.push_str("<h2>Figures</h2>\n");
        for f in figures.iter().filter(|f| f.ends_with(".png")) {
            let f = escape(f);
            let _ = writeln!(body, "<p><img src=\"{f}\" alt=\"{f}\"></p>");
        }
    }
    Ok(page(
        &format!("spacearm simulate: {}", case.name),
        crate::report::STYLE,
        &body,
    ))
}

//! The files of the controller study: its tables, figure and report section, and its numbers
//! for a `summary.json` (written by `spacearm study` and inside `spacearm reproduce`).

use std::path::Path;

use spacearm_sim::study::{self, Evaluation, Presets};

use crate::charts;
use crate::error::OutputError;
use crate::files::{write_table, write_text};

/// Write the study's tables, figure and report section (`study.md`) into `dir`.
pub fn write_study(
    dir: &Path,
    ev: &Evaluation,
    presets: &Presets,
    plots: bool,
) -> Result<(), OutputError> {
    write_table(
        &dir.join("table.csv"),
        &study::report::table_columns(),
        study::report::table_rows(ev),
    )?;
    write_table(
        &dir.join("robustness.csv"),
        &study::report::robustness_columns(),
        study::report::robustness_rows(ev),
    )?;
    let figure = if plots && !ev.releases.is_empty() {
        let runs: Vec<(&str, &spacearm_sim::Record)> = ev
            .releases
            .iter()
            .map(|(c, r)| (c.description(), r))
            .collect();
        charts::compare_runs(
            dir,
            "errors-through-release",
            "Joint errors through the ground-to-orbit release, tuned controllers",
            spacearm_plot::record_figures::Signal::Error,
            &runs,
            Some(spacearm_sim::paper::RELEASE_AT),
        )?;
        Some("errors-through-release.png")
    } else {
        None
    };
    let md = study::report::markdown(ev, presets, figure);
    write_text(&dir.join("study.md"), md)
}

/// The study's numbers for a summary.json: how it was tuned, the verdicts, every run.
pub fn summary(ev: &Evaluation, presets: &Presets) -> serde_json::Value {
    let rows: Vec<serde_json::Value> = ev
        .rows
        .iter()
        .map(|r| {
            let mut v = serde_json::json!({
                "controller": r.contender,
                "environment": r.environment,
                "variant": r.variant,
            });
            let o = v.as_object_mut().expect("object");
            match &r.score {
                Ok(s) => {
                    o.insert("score".into(), serde_json::json!(s));
                    o.insert("tracks_well".into(), serde_json::json!(s.tracks_well()));
                }
                Err(e) => {
                    o.insert("error".into(), serde_json::json!(e));
                }
            }
            v
        })
        .collect();
    serde_json::json!({
        "command": presets.command,
        "budget": presets.budget,
        "answer": study::report::answer(&ev.verdicts()),
        "verdicts": ev.verdicts(),
        "payload_holding_torque": ev.payload_holding_torque,
        "runs": rows,
    })
}

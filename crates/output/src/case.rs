//! The files of one case: its time series, its resolved scenario and its figures, and the
//! whole folder of `spacearm simulate`.

use std::path::Path;

use serde_json::json;
use spacearm_sim::scenario::Case;
use spacearm_sim::{Metrics, Record};

use crate::charts::{self, CaseInfo};
use crate::error::OutputError;
use crate::files::{case_summary, write_csv, write_json, write_scenario, write_text};

/// Write one case's files into `dir`: `<name>.csv`, `scenario.toml` and, unless `plots` is
/// false, its figures. Returns the figure file names.
pub fn write_case(
    dir: &Path,
    case: &Case,
    rec: &Record,
    plots: bool,
) -> Result<Vec<String>, OutputError> {
    write_csv(&dir.join(format!("{}.csv", case.name)), rec)?;
    write_scenario(&dir.join("scenario.toml"), &case.resolved)?;
    if !plots {
        return Ok(Vec::new());
    }
    let title = case
        .resolved
        .description
        .clone()
        .unwrap_or_else(|| case.name.clone());
    charts::case_charts(
        dir,
        &CaseInfo {
            name: &case.name,
            title: &title,
            release_at: case.resolved.release.map(|r| r.at),
        },
        rec,
    )
}

/// Everything `spacearm simulate` writes into `dir`: the case's files, `report.html` and
/// `summary.json`.
pub fn write_simulation(
    dir: &Path,
    case: &Case,
    rec: &Record,
    metrics: &Metrics,
    plots: bool,
) -> Result<(), OutputError> {
    let figures = write_case(dir, case, rec, plots)?;
    let page = crate::report_html::simulate_page(case, rec, metrics, &figures)?;
    write_text(&dir.join("report.html"), page)?;
    let summary = json!({
        "cases": [case_summary(case, metrics, &format!("{}.csv", case.name))],
        "claims": [],
    });
    write_json(&dir.join("summary.json"), &summary)
}

//! Writing results: CSV time series, resolved scenarios, summary entries.

use std::fmt::Write as _;
use std::io::Write;
use std::path::Path;

use anyhow::Context;
use serde_json::{Value, json};
use spacearm_sim::scenario::{Case, Scenario};
use spacearm_sim::{Metrics, Record};

/// The time series as CSV: a header of [`Record::columns`], one row per sample, numbers in the
/// shortest form that reads back to the same f64.
pub fn write_csv(path: &Path, rec: &Record) -> anyhow::Result<()> {
    let file =
        std::fs::File::create(path).with_context(|| format!("cannot create {}", path.display()))?;
    let mut w = std::io::BufWriter::new(file);
    let mut line = rec.columns().join(",");
    line.push('\n');
    let mut row = Vec::new();
    for k in 0..rec.len() {
        rec.row(k, &mut row);
        for (i, v) in row.iter().enumerate() {
            if i > 0 {
                line.push(',');
            }
            let _ = write!(line, "{v:?}");
        }
        line.push('\n');
        if line.len() > 1 << 16 {
            w.write_all(line.as_bytes())?;
            line.clear();
        }
    }
    w.write_all(line.as_bytes())?;
    w.flush()
        .with_context(|| format!("cannot write {}", path.display()))?;
    Ok(())
}

/// The resolved scenario as TOML.
pub fn write_scenario(path: &Path, scenario: &Scenario) -> anyhow::Result<()> {
    let text = toml::to_string(scenario).context("cannot serialise the resolved scenario")?;
    let header = "# Fully resolved scenario: every default filled in. `spacearm simulate` on this file\n\
                  # reproduces the results beside it.\n";
    std::fs::write(path, format!("{header}{text}"))
        .with_context(|| format!("cannot write {}", path.display()))
}

/// One entry of `summary.json` `cases`.
pub fn case_summary(case: &Case, metrics: &Metrics, csv: &str) -> Value {
    let r = &case.resolved;
    let c = &r.controller;
    json!({
        "name": case.name,
        "description": r.description,
        "base": if case.plant.mount().is_free() { "free" } else { "fixed" },
        "g": case.plant.gravity(),
        "controller": c.kind.name(),
        "gravity_model_g": c.gravity_model_g,
        "elbow": match r.ik.elbow {
            spacearm_sim::scenario::ElbowSpec::Positive => "positive",
            spacearm_sim::scenario::ElbowSpec::Negative => "negative",
        },
        "ik": match r.ik.mode {
            spacearm_sim::scenario::IkModeSpec::BaseFrame => "base-frame",
            spacearm_sim::scenario::IkModeSpec::GeneralizedJacobian => "generalized-jacobian",
        },
        "release_at": r.release.map(|rel| rel.at),
        "metrics": metrics,
        "csv": csv,
    })
}

/// Write pretty JSON with a trailing newline.
pub fn write_json(path: &Path, v: &Value) -> anyhow::Result<()> {
    let mut text = serde_json::to_string_pretty(v)?;
    text.push('\n');
    std::fs::write(path, text).with_context(|| format!("cannot write {}", path.display()))
}

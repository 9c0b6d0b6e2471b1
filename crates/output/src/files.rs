//! Writing results: CSV time series, resolved scenarios, summary entries.

use std::fmt::Write as _;
use std::path::Path;

use crate::error::{IoContext, OutputError};
use serde_json::{Value, json};
use spacearm_sim::scenario::{Case, Scenario};
use spacearm_sim::{Metrics, Record};

/// A CSV file: the csv crate quotes a field that needs it (a key holding a comma, an error
/// message) and nothing else.
pub fn csv_file(path: &Path) -> Result<csv::Writer<std::fs::File>, OutputError> {
    csv::Writer::from_path(path).map_err(|source| OutputError::Table {
        what: format!("cannot create {}", path.display()),
        source,
    })
}

/// A field that the csv crate could not write into `path`.
fn table_error(path: &Path) -> impl Fn(csv::Error) -> OutputError + '_ {
    move |source| OutputError::Table {
        what: format!("cannot write {}", path.display()),
        source,
    }
}

/// Numbers in the shortest form that reads back to the same f64 (`{:?}`: 0.1, 1e-7, 250.0).
pub fn number(v: f64) -> String {
    format!("{v:?}")
}

/// Write `rows` (each already in fields) under `header` into `path`.
pub fn write_table<R, F>(path: &Path, header: &[String], rows: R) -> Result<(), OutputError>
where
    R: IntoIterator<Item = Vec<F>>,
    F: AsRef<[u8]>,
{
    let mut w = csv_file(path)?;
    let fail = table_error(path);
    w.write_record(header).map_err(&fail)?;
    for row in rows {
        w.write_record(&row).map_err(&fail)?;
    }
    w.flush()
        .or_io(|| format!("cannot write {}", path.display()))
}

/// The time series as CSV: a header of [`Record::columns`], one row per sample.
pub fn write_csv(path: &Path, rec: &Record) -> Result<(), OutputError> {
    let mut w = csv_file(path)?;
    let fail = table_error(path);
    w.write_record(rec.columns()).map_err(&fail)?;
    let (mut row, mut field) = (Vec::new(), String::new());
    for k in 0..rec.len() {
        rec.row(k, &mut row);
        for v in &row {
            field.clear();
            let _ = write!(field, "{v:?}");
            w.write_field(&field).map_err(&fail)?;
        }
        w.write_record(None::<&[u8]>).map_err(&fail)?;
    }
    w.flush()
        .or_io(|| format!("cannot write {}", path.display()))
}

/// The resolved scenario as TOML.
pub fn write_scenario(path: &Path, scenario: &Scenario) -> Result<(), OutputError> {
    let text = toml::to_string(scenario).map_err(OutputError::Scenario)?;
    let header = "# Fully resolved scenario: every default filled in. `spacearm simulate` on this file\n\
                  # reproduces the results beside it.\n";
    std::fs::write(path, format!("{header}{text}"))
        .or_io(|| format!("cannot write {}", path.display()))
}

/// One entry of `summary.json` `cases`.
pub fn case_summary(case: &Case, metrics: &Metrics, csv: &str) -> Value {
    let r = &case.resolved;
    let c = &r.controller;
    json!({
        "name": case.name,
        "description": r.description,
        "base": if case.plant.is_free() { "free" } else { "fixed" },
        "g": case.plant.gravity(),
        "controller": c.kind.name(),
        "gravity_model_g": c.gravity_model_g,
        "elbow": r.ik.elbow.name(),
        "ik": r.ik.mode.name(),
        "release_at": r.release.map(|rel| rel.at),
        "metrics": metrics,
        "csv": csv,
    })
}

/// Write pretty JSON with a trailing newline.
pub fn write_json(path: &Path, v: &Value) -> Result<(), OutputError> {
    let mut text = serde_json::to_string_pretty(v)?;
    text.push('\n');
    write_text(path, text)
}

/// Create the folder `path` (its parent exists).
pub fn create_dir(path: &Path) -> Result<(), OutputError> {
    std::fs::create_dir(path).or_io(|| format!("cannot create {}", path.display()))
}

/// Write `text` (or bytes) into a new file at `path`.
pub fn write_text(path: &Path, text: impl AsRef<[u8]>) -> Result<(), OutputError> {
    std::fs::write(path, text).or_io(|| format!("cannot write {}", path.display()))
}

/// Write `bytes` to `path` whole or not at all: into a hidden file beside it, then renamed over
/// it, so that a failed or killed run leaves the earlier file as it was.
pub fn replace_file(path: &Path, bytes: &[u8]) -> Result<(), OutputError> {
    let name = path
        .file_name()
        .ok_or_else(|| OutputError::Refused(format!("{}: not a file name", path.display())))?;
    let tmp = path.with_file_name(format!(
        ".{}.partial-{}",
        name.to_string_lossy(),
        std::process::id()
    ));
    let written = std::fs::write(&tmp, bytes).and_then(|()| std::fs::rename(&tmp, path));
    if let Err(e) = written {
        let _ = std::fs::remove_file(&tmp);
        return Err(e).or_io(|| format!("writing {}", path.display()));
    }
    Ok(())
}

#[cfg(test)]
mod tests {

    #[test]
    fn a_file_is_replaced_whole_or_left_as_it_was() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("pid.fll");
        std::fs::write(&path, "before").unwrap();
        replace_file(&path, b"after").unwrap();
        assert_eq!(std::fs::read_to_string(&path).unwrap(), "after");
        // A rename that cannot happen (a folder in the way) leaves no partial file behind.
        let blocked = dir.path().join("taken");
        std::fs::create_dir(&blocked).unwrap();
        std::fs::write(blocked.join("inside"), "kept").unwrap();
        assert!(replace_file(&blocked, b"x").is_err());
        assert_eq!(
            std::fs::read_to_string(blocked.join("inside")).unwrap(),
            "kept"
        );
        let mut names: Vec<String> = std::fs::read_dir(dir.path())
            .unwrap()
            .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
            .collect();
        names.sort();
        assert_eq!(names, ["pid.fll", "taken"]);
    }

    use super::*;

    #[test]
    fn tables_quote_what_needs_quoting_and_read_back_unchanged() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("t.csv");
        let header: Vec<String> = ["controller.kp", "error"].map(String::from).into();
        let rows = vec![
            vec![
                "[250, 200]".to_string(),
                "case x: said \"no\", twice\nthen stopped".into(),
            ],
            vec!["250.0".to_string(), String::new()],
        ];
        write_table(&path, &header, rows.clone()).unwrap();
        let text = std::fs::read_to_string(&path).unwrap();
        assert!(
            text.starts_with(
                "controller.kp,error\n\"[250, 200]\",\"case x: said \"\"no\"\", twice"
            ),
            "{text}"
        );
        assert!(text.ends_with("\n250.0,\n"), "{text}");
        let mut r = csv::Reader::from_path(&path).unwrap();
        assert_eq!(r.headers().unwrap(), &csv::StringRecord::from(header));
        let back: Vec<Vec<String>> = r
            .records()
            .map(|r| r.unwrap().iter().map(String::from).collect())
            .collect();
        assert_eq!(back, rows);
    }

    #[test]
    fn numbers_read_back_to_the_same_bits() {
        for v in [0.1, 1e-7, 250.0, -0.0, 1e300, f64::MIN_POSITIVE, 1.0 / 3.0] {
            assert_eq!(number(v).parse::<f64>().unwrap().to_bits(), v.to_bits());
        }
    }
}

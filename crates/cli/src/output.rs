//! Writing results: atomically replaced output folders, CSV time series, summary entries.

use std::fmt::Write as _;
use std::io::Write;
use std::path::{Path, PathBuf};

use anyhow::{Context, bail};
use serde_json::{Value, json};
use spacearm_sim::scenario::{Case, Scenario};
use spacearm_sim::{Metrics, Record};

/// Marker file in every folder spacearm writes. A non-empty folder without it is never
/// replaced, so a mistyped `--out` cannot wipe someone's files.
pub const MARKER: &str = ".spacearm-output";

/// Build a result folder in a temporary sibling, then rename it into place, so that a failed or
/// interrupted run never leaves a half-written folder and never clobbers an earlier result.
pub fn write_folder_atomically(
    dest: &Path,
    fill: impl FnOnce(&Path) -> anyhow::Result<()>,
) -> anyhow::Result<()> {
    let name = dest
        .file_name()
        .with_context(|| format!("output folder {} has no name", dest.display()))?
        .to_string_lossy()
        .into_owned();
    let parent = match dest.parent() {
        Some(p) if !p.as_os_str().is_empty() => p.to_path_buf(),
        _ => PathBuf::from("."),
    };
    if dest.exists() && !dest.is_dir() {
        bail!("output {} exists and is not a folder", dest.display());
    }
    if dest.is_dir() && !dest.join(MARKER).exists() {
        let empty = std::fs::read_dir(dest)
            .with_context(|| format!("cannot read {}", dest.display()))?
            .next()
            .is_none();
        if !empty {
            bail!(
                "refusing to replace {}: it is not empty and was not written by spacearm (no {MARKER} in it); choose another output folder",
                dest.display()
            );
        }
    }
    std::fs::create_dir_all(&parent)
        .with_context(|| format!("cannot create {}", parent.display()))?;
    let pid = std::process::id();
    let tmp = parent.join(format!(".{name}.partial-{pid}"));
    let old = parent.join(format!(".{name}.previous-{pid}"));
    let _ = std::fs::remove_dir_all(&tmp);
    std::fs::create_dir(&tmp).with_context(|| format!("cannot create {}", tmp.display()))?;
    let filled = fill(&tmp).and_then(|()| {
        std::fs::write(
            tmp.join(MARKER),
            "Written by spacearm; replaced whole by the next run into this folder.\n",
        )
        .context("cannot write the output marker")
    });
    if let Err(e) = filled {
        let _ = std::fs::remove_dir_all(&tmp);
        return Err(e);
    }
    if dest.exists() {
        std::fs::rename(dest, &old)
            .with_context(|| format!("cannot move the previous {} aside", dest.display()))?;
    }
    if let Err(e) = std::fs::rename(&tmp, dest) {
        // Put the previous result back before reporting.
        let _ = std::fs::rename(&old, dest);
        let _ = std::fs::remove_dir_all(&tmp);
        return Err(e)
            .with_context(|| format!("cannot move the new results into {}", dest.display()));
    }
    let _ = std::fs::remove_dir_all(&old);
    Ok(())
}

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

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_failing_fill_keeps_the_previous_folder_and_leaves_nothing_behind() {
        let root = tempfile::tempdir().unwrap();
        let dest = root.path().join("results");
        write_folder_atomically(&dest, |d| Ok(std::fs::write(d.join("a.txt"), "first")?)).unwrap();
        let err = write_folder_atomically(&dest, |d| {
            std::fs::write(d.join("a.txt"), "second")?;
            anyhow::bail!("the run failed half-way")
        })
        .unwrap_err();
        assert!(err.to_string().contains("half-way"));
        assert_eq!(
            std::fs::read_to_string(dest.join("a.txt")).unwrap(),
            "first"
        );
        let names: Vec<_> = std::fs::read_dir(root.path())
            .unwrap()
            .map(|e| e.unwrap().file_name())
            .collect();
        assert_eq!(names, vec![std::ffi::OsString::from("results")]);
        // A successful run replaces the folder as a whole: files of the old run do not linger.
        std::fs::write(dest.join("stale.txt"), "old").unwrap();
        write_folder_atomically(&dest, |d| Ok(std::fs::write(d.join("a.txt"), "third")?)).unwrap();
        assert_eq!(
            std::fs::read_to_string(dest.join("a.txt")).unwrap(),
            "third"
        );
        assert!(!dest.join("stale.txt").exists());
    }

    #[test]
    fn a_folder_spacearm_did_not_write_is_never_replaced() {
        let root = tempfile::tempdir().unwrap();
        let dest = root.path().join("thesis");
        std::fs::create_dir(&dest).unwrap();
        std::fs::write(dest.join("chapter1.tex"), "precious").unwrap();
        let err = write_folder_atomically(&dest, |_| Ok(())).unwrap_err();
        assert!(err.to_string().contains("refusing to replace"), "{err}");
        assert_eq!(
            std::fs::read_to_string(dest.join("chapter1.tex")).unwrap(),
            "precious"
        );
        // An empty folder is fine to fill.
        let empty = root.path().join("empty");
        std::fs::create_dir(&empty).unwrap();
        write_folder_atomically(&empty, |d| Ok(std::fs::write(d.join("a.txt"), "x")?)).unwrap();
        assert!(empty.join(MARKER).exists());
    }

    #[test]
    fn a_file_in_the_way_is_an_error() {
        let root = tempfile::tempdir().unwrap();
        let dest = root.path().join("file");
        std::fs::write(&dest, "not a folder").unwrap();
        let err = write_folder_atomically(&dest, |_| Ok(())).unwrap_err();
        assert!(err.to_string().contains("not a folder"), "{err}");
    }
}

//! The table of a sweep — one row per run: the varied values, the headline metrics, the error
//! of a failed run — and the folder of `spacearm sweep`. The Python package builds its table
//! from the same columns and numbers.

use std::path::Path;

use serde_json::{Value, json};
use spacearm_sim::Metrics;
use spacearm_sim::metrics::worst;
use spacearm_sim::sweep::{Axis, RunOutcome, show_value};

use crate::charts;
use crate::error::{IoContext, OutputError};
use crate::files::{number, write_table};

/// Joints of a sweep's table: those of its first completed run (0 when none completed).
pub fn table_joints<'a>(outcomes: impl IntoIterator<Item = &'a RunOutcome>) -> usize {
    outcomes
        .into_iter()
        .find_map(|r| r.as_ref().ok().map(|m| m.rms_torque.len()))
        .unwrap_or(0)
}

/// The columns of a sweep's table: the varied keys, the headline metrics (worst joint), per joint
/// the RMS and peak torques, the final gravity estimate, and the error of a failed run.
pub fn table_columns(axes: &[Axis], joints: usize) -> Vec<String> {
    let mut c: Vec<String> = axes.iter().map(|a| a.key.clone()).collect();
    c.extend(
        [
            "worst_rms_joint_error",
            "worst_final_joint_error",
            "rms_task_error",
        ]
        .map(String::from),
    );
    c.extend((1..=joints).map(|j| format!("rms_torque{j}")));
    c.extend((1..=joints).map(|j| format!("max_abs_torque{j}")));
    c.extend(["final_gravity_estimate", "error"].map(String::from));
    c
}

/// The numbers of a completed run in the table's order after the keys: the worst joint's RMS
/// and final errors, the RMS task error, per joint the RMS then the peak torque, and the final
/// gravity estimate (NaN for a controller without one: an empty cell in `sweep.csv`).
pub fn headline_numbers(m: &Metrics) -> Vec<f64> {
    let mut v = vec![
        worst(&m.rms_joint_error),
        worst(&m.final_joint_error),
        m.rms_task_error,
    ];
    v.extend(m.rms_torque.iter().chain(&m.max_abs_torque));
    v.push(m.final_gravity_estimate.unwrap_or(f64::NAN));
    v
}

/// One row of the table for a run whose varied values read `labels`: numbers as
/// [`number`] writes them, a failed run's cells empty but its error.
pub fn table_row(labels: &[String], outcome: &RunOutcome, joints: usize) -> Vec<String> {
    let mut row = labels.to_vec();
    match outcome {
        Ok(m) => {
            let numbers = headline_numbers(m);
            let (_, measured) = numbers.split_last().expect("the gravity estimate's cell");
            row.extend(measured.iter().map(|v| number(*v)));
            row.push(m.final_gravity_estimate.map_or(String::new(), number));
            row.push(String::new());
        }
        Err(e) => {
            row.extend(std::iter::repeat_n(String::new(), 3 + 2 * joints + 1));
            row.push(e.clone());
        }
    }
    row
}

/// Everything `spacearm sweep` writes into `dir`: `sweep.csv`, `summary.json` (naming the
/// scenario file `path`) and, with `charts`, the bar charts of the completed runs.
pub fn write_sweep(
    dir: &Path,
    path: &Path,
    axes: &[Axis],
    results: &[(Vec<String>, RunOutcome)],
    charts: bool,
) -> Result<(), OutputError> {
    let joints = table_joints(results.iter().map(|(_, r)| r));
    let rows = results.iter().map(|(l, r)| table_row(l, r, joints));
    write_table(&dir.join("sweep.csv"), &table_columns(axes, joints), rows)?;
    write_summary(&dir.join("summary.json"), path, axes, results)?;
    if charts {
        sweep_charts(dir, axes, results)?;
    }
    Ok(())
}

/// `summary.json` (the scenario, the grid, one entry per run), written as it is serialized:
/// one run's JSON tree at a time, not the whole document's (a 10⁵-run sweep's tree took about
/// 1 GB).
fn write_summary(
    file: &Path,
    path: &Path,
    axes: &[Axis],
    results: &[(Vec<String>, RunOutcome)],
) -> Result<(), OutputError> {
    struct Runs<'a>(&'a [Axis], &'a [(Vec<String>, RunOutcome)]);
    impl serde::Serialize for Runs<'_> {
        fn serialize<S: serde::Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
            s.collect_seq(self.1.iter().map(|(labels, r)| {
                let values: serde_json::Map<String, Value> = self
                    .0
                    .iter()
                    .zip(labels)
                    .map(|(a, l)| (a.key.clone(), json!(l)))
                    .collect();
                match r {
                    Ok(m) => json!({"values": values, "metrics": m}),
                    Err(e) => json!({"values": values, "error": e}),
                }
            }))
        }
    }
    // The keys in the order a JSON object of them is written (sorted).
    #[derive(serde::Serialize)]
    struct Summary<'a> {
        runs: Runs<'a>,
        scenario: String,
        vary: Vec<Value>,
    }
    let summary = Summary {
        runs: Runs(axes, results),
        scenario: path.display().to_string(),
        vary: axes
            .iter()
            .map(|a| json!({"key": a.key, "values": a.values.iter().map(show_value).collect::<Vec<_>>()}))
            .collect(),
    };
    let what = || format!("cannot write {}", file.display());
    let out = std::fs::File::create(file).or_io(what)?;
    let mut w = std::io::BufWriter::new(out);
    serde_json::to_writer_pretty(&mut w, &summary)
        .map_err(std::io::Error::from)
        .or_io(what)?;
    std::io::Write::write_all(&mut w, b"\n").or_io(what)?;
    std::io::Write::flush(&mut w).or_io(what)
}

/// Bar charts of the headline metrics, one bar per completed run.
fn sweep_charts(
    dir: &Path,
    axes: &[Axis],
    results: &[(Vec<String>, RunOutcome)],
) -> Result<(), OutputError> {
    let label = |labels: &[String]| {
        axes.iter()
            .zip(labels)
            .map(|(a, l)| format!("{} = {l}", a.key))
            .collect::<Vec<_>>()
            .join(", ")
    };
    let ok: Vec<(String, &Metrics)> = results
        .iter()
        .filter_map(|(l, r)| r.as_ref().ok().map(|m| (label(l), m)))
        .collect();
    let bars = |f: &dyn Fn(&Metrics) -> f64| {
        ok.iter()
            .map(|(l, m)| (l.as_str(), f(m)))
            .collect::<Vec<_>>()
    };
    charts::bar_chart(
        dir,
        "rms-joint-error",
        "Sweep: worst-joint RMS tracking error",
        "RMS joint error (rad)",
        &bars(&|m| worst(&m.rms_joint_error)),
    )?;
    charts::bar_chart(
        dir,
        "final-joint-error",
        "Sweep: worst-joint error over the last second",
        "mean |e| (rad)",
        &bars(&|m| worst(&m.final_joint_error)),
    )?;
    charts::bar_chart(
        dir,
        "rms-torque",
        "Sweep: worst-joint RMS torque",
        "RMS torque (N·m)",
        &bars(&|m| worst(&m.rms_torque)),
    )?;
    Ok(())
}

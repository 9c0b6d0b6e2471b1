//! `spacearm.simulate` and `spacearm.reproduce`: scenarios from a path, TOML text or a dict,
//! built and run by `spacearm_sim` exactly as the CLI does (same messages, same numbers), the
//! reproduction's folder written by `spacearm_output` as the CLI writes it.

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use std::sync::{Arc, Mutex};

use numpy::PyArray1;
use numpy::PyArrayMethods;
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyTuple};
use spacearm_output::OutputFolder;
use spacearm_output::error::chain_text;
use spacearm_output::reproduce::write_reproduction;
use spacearm_sim::load::{Files, Template, read_text, run_case};
use spacearm_sim::{Metrics, Record};

use crate::convert::{dict_to_table, table_to_py};
use crate::interrupt::in_background;
use crate::{chain, error};

/// The files a scenario named, read once and kept, so that the scenario pickles with them and
/// runs where they do not exist (a remote Dask worker). Files not kept are read from disk.
#[derive(Default)]
pub struct Kept {
    files: Mutex<BTreeMap<PathBuf, String>>,
}

impl Files for Kept {
    fn read(&self, path: &Path) -> anyhow::Result<String> {
        let mut files = self.files.lock().unwrap_or_else(|e| e.into_inner());
        if let Some(text) = files.get(path) {
            return Ok(text.clone());
        }
        let text = read_text(path)?;
        files.insert(path.to_path_buf(), text.clone());
        Ok(text)
    }
}

/// A scenario, checked: from a TOML file (`Scenario.from_path`), TOML text (`from_text`) or a
/// dict with the same keys (`from_dict`). Pickles as its text and the files it names.
#[pyclass(module = "spacearm._native", frozen)]
pub struct Scenario {
    /// Shared with the runs of a sweep, which may outlive an interrupted call.
    pub(crate) template: Arc<Template>,
    kept: Arc<Kept>,
}

impl Scenario {
    fn new(py: Python<'_>, path: &str, text: String, kept: Arc<Kept>) -> PyResult<Self> {
        let template = Template::from_text(Path::new(path), text, kept.clone()).map_err(chain)?;
        let template = Arc::new(template);
        // Built once now: the scenario's own mistakes are errors here, and the files it names
        // are read (and kept) while the caller's working directory is the one it meant. A
        // long path's references take a while to build: Ctrl-C must reach the caller.
        let check = template.clone();
        in_background(py, move |_| check.case("", []).map(drop))?.map_err(chain)?;
        Ok(Scenario { template, kept })
    }
}

/// A record as (column names, samples × columns array).
pub fn record_arrays<'py>(
    py: Python<'py>,
    rec: &Record,
) -> PyResult<(Vec<String>, Bound<'py, PyAny>)> {
    let columns = rec.columns();
    let (n, c) = (rec.len(), columns.len());
    let flat = py.detach(|| {
        let (mut all, mut row) = (Vec::with_capacity(n * c), Vec::with_capacity(c));
        for k in 0..n {
            rec.row(k, &mut row);
            all.extend_from_slice(&row);
        }
        all
    });
    let a = PyArray1::from_vec(py, flat).reshape([n, c])?;
    Ok((columns, a.into_any()))
}

/// The metrics as a dict (the keys of `summary.json`).
pub fn metrics_dict<'py>(py: Python<'py>, m: &Metrics) -> PyResult<Bound<'py, PyAny>> {
    let json = serde_json::to_string(m).map_err(error)?;
    py.import("json")?.call_method1("loads", (json,))
}

#[pymethods]
impl Scenario {
    /// A scenario file; the files it names are relative to it.
    #[staticmethod]
    fn from_path(py: Python<'_>, path: &str) -> PyResult<Self> {
        let text = read_text(Path::new(path)).map_err(chain)?;
        Self::new(py, path, text, Arc::default())
    }

    /// Scenario TOML text; `path` names it in errors and the files it names are relative to
    /// it (default: the working directory).
    #[staticmethod]
    #[pyo3(signature = (text, path="<string>"))]
    fn from_text(py: Python<'_>, text: String, path: &str) -> PyResult<Self> {
        Self::new(py, path, text, Arc::default())
    }

    /// A dict with the keys of a scenario file (nested dicts for tables).
    #[staticmethod]
    #[pyo3(signature = (scenario, path="<dict>"))]
    fn from_dict(scenario: &Bound<'_, PyDict>, path: &str) -> PyResult<Self> {
        let py = scenario.py();
        let table = dict_to_table(scenario, "")?;
        let text = toml::to_string(&table).map_err(|e| error(format!("{path}: {e}")))?;
        Self::new(py, path, text, Arc::default())
    }

    #[staticmethod]
    fn _restore(
        py: Python<'_>,
        path: &str,
        text: String,
        files: BTreeMap<PathBuf, String>,
    ) -> PyResult<Self> {
        let kept = Arc::new(Kept {
            files: Mutex::new(files),
        });
        Self::new(py, path, text, kept)
    }

    fn __reduce__<'py>(slf: &Bound<'py, Self>) -> PyResult<Bound<'py, PyTuple>> {
        let py = slf.py();
        let s = slf.get();
        let files = s
            .kept
            .files
            .lock()
            .unwrap_or_else(|e| e.into_inner())
            .clone();
        let restore = py.get_type::<Scenario>().getattr("_restore")?;
        let path = s.template.path.display().to_string();
        let args = (path, s.template.text().to_string(), files).into_pyobject(py)?;
        PyTuple::new(py, [restore, args.into_any()])
    }

    fn __repr__(&self) -> String {
        format!(
            "Scenario({:?}, name={:?})",
            self.template.path.display(),
            self.template.name
        )
    }

    /// The scenario's name (its `name` key, else its file's stem).
    #[getter]
    fn name(&self) -> &str {
        &self.template.name
    }

    /// Where it came from: a path, `<string>` or `<dict>`.
    #[getter]
    fn path(&self) -> String {
        self.template.path.display().to_string()
    }

    /// Its TOML text as given.
    #[getter]
    fn text(&self) -> &str {
        self.template.text()
    }

    /// Run it (GIL released): a dict with `name`, `columns`, `data` (samples × columns, the
    /// CSV of `spacearm simulate`), `metrics` (as in summary.json), `resolved` (every default
    /// filled in, as a dict) and `resolved_toml`.
    fn simulate<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        // On a thread of its own, so that Ctrl-C returns at once; a run cannot be stopped
        // midway, so an interrupted one ends in the background and is dropped.
        let template = self.template.clone();
        let (case, rec) = in_background(py, move |_| -> anyhow::Result<_> {
            let case = template.case("", [])?;
            let rec = run_case(&case)?;
            Ok((case, rec))
        })?
        .map_err(chain)?;
        let metrics = Metrics::of(&rec);
        let (columns, data) = record_arrays(py, &rec)?;
        let out = PyDict::new(py);
        out.set_item("name", &case.name)?;
        out.set_item("columns", columns)?;
        out.set_item("data", data)?;
        out.set_item("metrics", metrics_dict(py, &metrics)?)?;
        let resolved = toml::Value::try_from(&case.resolved).map_err(error)?;
        let resolved = resolved.as_table().cloned().unwrap_or_default();
        out.set_item("resolved", table_to_py(py, &resolved)?)?;
        out.set_item(
            "resolved_toml",
            toml::to_string(&case.resolved).map_err(error)?,
        )?;
        Ok(out)
    }
}

/// Run the paper's section 4 (GIL released): a dict of `claims` (id, statement, verdict, ...)
/// and `cases` (name -> columns, data, metrics, resolved scenario). With `out`, the folder is
/// claimed first (checked and locked, as `spacearm reproduce --out` does, before any work) and
/// then written by `spacearm_output::reproduce`, figures included unless `plots` is false: the
/// same files, bytes and marker as the CLI's.
#[pyfunction]
#[pyo3(signature = (out=None, plots=true))]
pub fn reproduce(py: Python<'_>, out: Option<PathBuf>, plots: bool) -> PyResult<Bound<'_, PyDict>> {
    let claim = out
        .map(|dest| OutputFolder::claim(&dest, "reproduce"))
        .transpose()
        .map_err(output_error)?;
    let rep = py
        .detach(|| spacearm_sim::paper::reproduce(&|_| {}))
        .map_err(error)?;
    if let Some(claim) = claim {
        py.detach(|| claim.commit(|dir| write_reproduction(dir, &rep, plots, &|| {})))
            .map_err(output_error)?;
    }
    reproduction_dict(py, &rep)
}

/// An error of the output library with its causes, as the CLI prints it.
fn output_error(e: spacearm_output::OutputError) -> PyErr {
    error(chain_text(&e))
}

fn reproduction_dict<'py>(
    py: Python<'py>,
    rep: &spacearm_sim::paper::Reproduction,
) -> PyResult<Bound<'py, PyDict>> {
    let out = PyDict::new(py);
    let claims = serde_json::to_string(&rep.claims).map_err(error)?;
    let json = py.import("json")?;
    out.set_item("claims", json.call_method1("loads", (claims,))?)?;
    let cases = PyDict::new(py);
    for run in rep.runs.iter().chain(&rep.beyond) {
        let case = PyDict::new(py);
        let (columns, data) = record_arrays(py, &run.record)?;
        case.set_item("columns", columns)?;
        case.set_item("data", data)?;
        case.set_item("metrics", metrics_dict(py, &run.metrics)?)?;
        case.set_item(
            "resolved_toml",
            toml::to_string(&run.case.resolved).map_err(error)?,
        )?;
        cases.set_item(&run.case.name, case)?;
    }
    out.set_item("cases", cases)?;
    out.set_item("gravity_load", rep.gravity_load.clone())?;
    Ok(out)
}

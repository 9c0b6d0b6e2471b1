//! `spacearm._native.Sweep`: the runs of a sweep (a grid of key values, or rows of samples)
//! computed by `spacearm_sim::sweep` in batches, with the GIL released, so that a batch can be
//! a Dask task. Each run's row is the one `spacearm sweep` writes to `sweep.csv`.

use std::sync::Arc;
use std::sync::atomic::{AtomicBool, Ordering};

use pyo3::prelude::*;
use pyo3::types::{PyList, PyTuple};
use spacearm_output::sweep::{headline_numbers, table_columns};
use spacearm_sim::load::Template;
use spacearm_sim::sweep::{
    Axis, MAX_RUNS, RunOutcome, SweepGrid, check_grid, check_keys, run_combination, run_values,
};

use crate::convert::{to_py, to_toml};
use crate::interrupt::in_background;
use crate::scenario::Scenario;
use crate::{chain, error};

/// The flag named in errors: the CLI's, so that failed runs read the same.
const FLAG: &str = "--vary";

/// Most threads `run` starts: more than any machine's cores, so only a mistaken count (which
/// would start threads until the system refuses) is refused.
const MAX_THREADS: usize = 1024;

/// Most joints `columns` names: a URDF tree has at most 1000 (`spacearm_spatial::limits`), a
/// planar arm is no longer in practice; a larger count is a mistake, whose list of names would
/// not fit in memory.
const MAX_TABLE_JOINTS: usize = 1_000_000;

enum Plan {
    Grid(SweepGrid),
    /// One row of values (one per key) per run.
    Samples(Vec<String>, Vec<Vec<toml::Value>>),
}

/// The runs of a sweep over a scenario: `Sweep.grid(scenario, keys, values)` (every
/// combination, first key slowest, as `spacearm sweep --vary`) or `Sweep.samples(scenario, keys,
/// rows)` (one run per row). `run(indices)` computes some of them; pickles as its scenario and
/// values.
#[pyclass(module = "spacearm._native", frozen)]
pub struct Sweep {
    scenario: Py<Scenario>,
    /// Shared with the runs, which may outlive an interrupted call.
    plan: Arc<Plan>,
}

fn values_of(v: &Bound<'_, PyAny>, key: &str) -> PyResult<Vec<toml::Value>> {
    v.try_iter()
        .map_err(|_| error(format!("{key}: expected a list of values")))?
        .enumerate()
        .map(|(i, x)| to_toml(&x?, &format!("{key}[{i}]")))
        .collect()
}

impl Sweep {
    fn keys(&self) -> Vec<String> {
        match self.plan.as_ref() {
            Plan::Grid(g) => g.axes().iter().map(|a| a.key.clone()).collect(),
            Plan::Samples(keys, _) => keys.clone(),
        }
    }

    fn runs(&self) -> usize {
        match self.plan.as_ref() {
            Plan::Grid(g) => g.runs(),
            Plan::Samples(_, rows) => rows.len(),
        }
    }

    fn new(scenario: Py<Scenario>, plan: Plan) -> Self {
        Sweep {
            scenario,
            plan: Arc::new(plan),
        }
    }
}

/// Run `k` of `plan` over `template`: its labels and outcome.
fn run_one(template: &Template, plan: &Plan, k: usize) -> (Vec<String>, RunOutcome) {
    match plan {
        Plan::Grid(g) => run_combination(template, FLAG, g, k),
        Plan::Samples(keys, rows) => {
            let values = keys.iter().map(String::as_str).zip(rows[k].iter().cloned());
            run_values(template, FLAG, values)
        }
    }
}

/// Runs `indices` of `plan` on `threads` threads (one: in order), each started only while `stop`
/// is not raised; `None` for a run not started.
fn run_all(
    template: &Template,
    plan: &Plan,
    indices: &[usize],
    threads: usize,
    stop: &AtomicBool,
) -> Vec<Option<(Vec<String>, RunOutcome)>> {
    let one = |k: usize| (!stop.load(Ordering::Relaxed)).then(|| run_one(template, plan, k));
    if threads <= 1 {
        return indices.iter().map(|&k| one(k)).collect();
    }
    use rayon::prelude::*;
    let pool = rayon::ThreadPoolBuilder::new().num_threads(threads).build();
    match pool {
        Ok(pool) => pool.install(|| indices.par_iter().map(|&k| one(k)).collect()),
        Err(_) => indices.iter().map(|&k| one(k)).collect(),
    }
}

#[pymethods]
impl Sweep {
    /// Every combination of `values[i]` at `keys[i]` (dotted scenario keys), checked as
    /// `spacearm sweep` checks its `--vary` options, before any run (a case built per value,
    /// with the GIL released).
    #[staticmethod]
    fn grid(
        py: Python<'_>,
        scenario: Py<Scenario>,
        keys: Vec<String>,
        values: Vec<Bound<'_, PyAny>>,
    ) -> PyResult<Self> {
        if keys.len() != values.len() {
            return Err(error("vary: one list of values per key"));
        }
        let axes = keys
            .into_iter()
            .zip(&values)
            .map(|(key, v)| {
                let values = values_of(v, &key)?;
                Ok(Axis { key, values })
            })
            .collect::<PyResult<Vec<_>>>()?;
        // A case is built per value: on a thread of its own, so that Ctrl-C returns at once
        // (the checks then end in the background).
        let template = scenario.get().template.clone();
        let grid = in_background(py, move |_| check_grid(&template, FLAG, axes))?.map_err(chain)?;
        Ok(Sweep::new(scenario, Plan::Grid(grid)))
    }

    /// [`Sweep::grid`] without the per-value checks, for a grid already checked (unpickling
    /// on a worker: the checks build a case per value).
    #[staticmethod]
    fn _restore_grid(
        scenario: Py<Scenario>,
        keys: Vec<String>,
        values: Vec<Bound<'_, PyAny>>,
    ) -> PyResult<Self> {
        let axes = keys
            .into_iter()
            .zip(&values)
            .map(|(key, v)| {
                let values = values_of(v, &key)?;
                Ok(Axis { key, values })
            })
            .collect::<PyResult<Vec<_>>>()?;
        let grid = SweepGrid::new(axes).map_err(error)?;
        Ok(Sweep::new(scenario, Plan::Grid(grid)))
    }

    /// One run per row of `rows` (one value per key), at most `MAX_RUNS` rows, counted before
    /// any is read. Reading the rows needs the GIL (they are Python objects); checking their
    /// widths does not and runs with it released.
    #[staticmethod]
    fn samples(
        py: Python<'_>,
        scenario: Py<Scenario>,
        keys: Vec<String>,
        rows: Vec<Bound<'_, PyAny>>,
    ) -> PyResult<Self> {
        if rows.len() > MAX_RUNS {
            return Err(error(format!(
                "samples: {} runs, at most {MAX_RUNS} allowed in one sweep",
                rows.len()
            )));
        }
        // Keys as the grid takes them: one spelling each, none twice, none inside another.
        let keys = check_keys(keys.iter().map(String::as_str))
            .map_err(|e| error(format!("samples {e}")))?;
        let rows = rows
            .iter()
            .enumerate()
            .map(|(i, r)| values_of(r, &format!("samples[{i}]")))
            .collect::<PyResult<Vec<_>>>()?;
        let width = keys.len();
        let wrong = py.detach(|| rows.iter().position(|r| r.len() != width));
        if let Some(i) = wrong {
            return Err(error(format!(
                "samples[{i}]: {} values for {width} keys",
                rows[i].len()
            )));
        }
        Ok(Sweep::new(scenario, Plan::Samples(keys, rows)))
    }

    fn __reduce__<'py>(slf: &Bound<'py, Self>) -> PyResult<Bound<'py, PyTuple>> {
        let py = slf.py();
        let s = slf.get();
        let ty = py.get_type::<Sweep>();
        let (ctor, values) = match s.plan.as_ref() {
            Plan::Grid(g) => {
                let v: Vec<Vec<toml::Value>> = g.axes().iter().map(|a| a.values.clone()).collect();
                (ty.getattr("_restore_grid")?, v)
            }
            Plan::Samples(_, rows) => (ty.getattr("samples")?, rows.clone()),
        };
        let values = values
            .iter()
            .map(|row| {
                let items = row
                    .iter()
                    .map(|v| to_py(py, v))
                    .collect::<PyResult<Vec<_>>>()?;
                PyList::new(py, items)
            })
            .collect::<PyResult<Vec<_>>>()?;
        let args = (s.scenario.clone_ref(py), s.keys(), values).into_pyobject(py)?;
        PyTuple::new(py, [ctor, args.into_any()])
    }

    /// The scenario swept.
    #[getter]
    fn scenario(&self, py: Python<'_>) -> Py<Scenario> {
        self.scenario.clone_ref(py)
    }

    /// The varied keys, in column order.
    #[getter(keys)]
    fn py_keys(&self) -> Vec<String> {
        self.keys()
    }

    /// Number of runs.
    #[getter(runs)]
    fn py_runs(&self) -> usize {
        self.runs()
    }

    fn __len__(&self) -> usize {
        self.runs()
    }

    /// The columns of `sweep.csv` for a sweep of arms with `joints` joints.
    fn columns(&self, joints: usize) -> PyResult<Vec<String>> {
        if joints > MAX_TABLE_JOINTS {
            return Err(error(format!(
                "joints {joints}: expected at most {MAX_TABLE_JOINTS} (the joints of the swept arm)"
            )));
        }
        let axes: Vec<Axis> = self
            .keys()
            .into_iter()
            .map(|key| Axis {
                key,
                values: Vec::new(),
            })
            .collect();
        Ok(table_columns(&axes, joints))
    }

    /// The runs `indices` of this sweep as a sweep of their own (one sample per run, in the
    /// order given; run i of it is run `indices[i]` of this one, with the same labels and
    /// numbers): what one Dask task needs, without the other runs' values.
    fn subset(&self, py: Python<'_>, indices: Vec<usize>) -> PyResult<Self> {
        if indices.len() > MAX_RUNS {
            return Err(error(format!(
                "subset: {} runs, at most {MAX_RUNS} allowed in one sweep",
                indices.len()
            )));
        }
        let runs = self.runs();
        if let Some(k) = indices.iter().find(|&&k| k >= runs) {
            return Err(error(format!("run {k}: the sweep has {runs} runs")));
        }
        let rows = indices
            .iter()
            .map(|&k| match self.plan.as_ref() {
                Plan::Grid(g) => g
                    .combination(k)
                    .into_iter()
                    .map(|(_, v)| v.clone())
                    .collect(),
                Plan::Samples(_, rows) => rows[k].clone(),
            })
            .collect();
        Ok(Sweep::new(
            self.scenario.clone_ref(py),
            Plan::Samples(self.keys(), rows),
        ))
    }

    /// The values of run `k`, one per key (as Python values).
    fn values<'py>(&self, py: Python<'py>, k: usize) -> PyResult<Vec<Bound<'py, PyAny>>> {
        if k >= self.runs() {
            return Err(error(format!(
                "run {k}: the sweep has {} runs",
                self.runs()
            )));
        }
        match self.plan.as_ref() {
            Plan::Grid(g) => g.combination(k).iter().map(|(_, v)| to_py(py, v)).collect(),
            Plan::Samples(_, rows) => rows[k].iter().map(|v| to_py(py, v)).collect(),
        }
    }

    /// Run `indices` one after the other, with the GIL released (threads > 1: on that many
    /// threads, in parallel). One tuple per run: (index, labels as in sweep.csv, headline
    /// numbers or None, error message or ""), in the order given.
    #[pyo3(signature = (indices, threads=1))]
    fn run<'py>(
        &self,
        py: Python<'py>,
        indices: Vec<usize>,
        threads: usize,
    ) -> PyResult<Vec<Bound<'py, PyTuple>>> {
        let runs = self.runs();
        if let Some(k) = indices.iter().find(|&&k| k >= runs) {
            return Err(error(format!("run {k}: the sweep has {runs} runs")));
        }
        if threads > MAX_THREADS {
            return Err(error(format!(
                "threads {threads}: expected at most {MAX_THREADS}"
            )));
        }
        // On a thread of its own, so that Ctrl-C here stops the sweep at once: the runs then
        // in progress end in the background, and no other starts.
        let (template, plan) = (self.scenario.get().template.clone(), self.plan.clone());
        let todo = indices.clone();
        let results = in_background(py, move |stop| {
            run_all(&template, &plan, &todo, threads, stop)
        })?;
        let results = results
            .into_iter()
            .map(|r| r.expect("every run started: nothing raised the stop"));
        indices
            .iter()
            .zip(results)
            .map(|(k, (labels, outcome))| {
                let (nums, err) = match outcome {
                    Ok(m) => (Some(headline_numbers(&m)), String::new()),
                    Err(e) => (None, e),
                };
                PyTuple::new(
                    py,
                    [
                        k.into_pyobject(py)?.into_any(),
                        labels.into_pyobject(py)?.into_any(),
                        nums.into_pyobject(py)?.into_any(),
                        err.into_pyobject(py)?.into_any(),
                    ],
                )
            })
            .collect()
    }
}

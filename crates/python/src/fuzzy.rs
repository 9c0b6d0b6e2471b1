//! `spacearm.fuzzy.Engine`: a MATLAB .fis system evaluated over rows of inputs.

use std::sync::Mutex;

use numpy::{AllowTypeChange, PyArrayLikeDyn};
use pyo3::prelude::*;
use pyo3::types::PyTuple;
use spacearm_fuzzy::{EngineOptions, FuzzySystem, OutOfRange, Resolution};

use crate::arrays::{output, rows};
use crate::error;

/// A fuzzy inference system (Mamdani or Sugeno) read from MATLAB .fis text.
///
/// `eval(x)` evaluates every row of `x` (n × inputs, or one row 1-D) and returns n × outputs
/// (or one row), with the GIL released. Inputs outside their range are clamped, as
/// `spacearm fuzzy eval` does by default. Pickles as its .fis text.
#[pyclass(module = "spacearm._native", frozen)]
pub struct Engine {
    system: FuzzySystem,
    fis: String,
    /// Engines built so far, one per (resolution, out-of-range policy).
    engines: Mutex<Vec<(EngineOptions, spacearm_fuzzy::Engine)>>,
}

fn resolution(text: &str) -> PyResult<Resolution> {
    text.parse().map_err(error)
}

fn out_of_range(text: &str) -> PyResult<OutOfRange> {
    text.parse().map_err(error)
}

impl Engine {
    fn engine(&self, options: EngineOptions) -> PyResult<spacearm_fuzzy::Engine> {
        let mut cache = self.engines.lock().unwrap_or_else(|e| e.into_inner());
        if let Some((_, e)) = cache.iter().find(|(o, _)| *o == options) {
            return Ok(e.clone());
        }
        let e = spacearm_fuzzy::Engine::new(&self.system, options.clone()).map_err(error)?;
        cache.push((options, e.clone()));
        Ok(e)
    }

    fn names(&self, outputs: bool) -> Vec<String> {
        if outputs {
            self.system.outputs.iter().map(|v| v.name.clone()).collect()
        } else {
            self.system.inputs.iter().map(|v| v.name.clone()).collect()
        }
    }
}

#[pymethods]
impl Engine {
    /// Read a MATLAB .fis file.
    #[staticmethod]
    fn from_fis(path: &str) -> PyResult<Self> {
        let text =
            spacearm_sim::load::read_text(std::path::Path::new(path)).map_err(crate::chain)?;
        Self::from_string(&text).map_err(|e| error(format!("{path}: {e}")))
    }

    /// Parse MATLAB .fis text.
    #[staticmethod]
    fn from_string(text: &str) -> PyResult<Self> {
        let system = spacearm_fuzzy::parse_fis(text).map_err(error)?;
        let engine = Engine {
            system,
            fis: text.to_string(),
            engines: Mutex::new(Vec::new()),
        };
        // Validated now, so that a bad system fails here, not at the first evaluation.
        engine.engine(EngineOptions::default())?;
        Ok(engine)
    }

    /// The system as MATLAB .fis text.
    fn to_fis(&self) -> String {
        self.system.to_fis()
    }

    fn __reduce__<'py>(slf: &Bound<'py, Self>) -> PyResult<Bound<'py, PyTuple>> {
        let py = slf.py();
        let restore = py.get_type::<Engine>().getattr("from_string")?;
        let args = (slf.get().fis.clone(),).into_pyobject(py)?;
        PyTuple::new(py, [restore, args.into_any()])
    }

    fn __repr__(&self) -> String {
        format!(
            "Engine({:?}, inputs={:?}, outputs={:?})",
            self.system.name,
            self.names(false),
            self.names(true)
        )
    }

    /// The system's name.
    #[getter]
    fn name(&self) -> &str {
        &self.system.name
    }

    /// Input variable names, in column order of `eval`'s `x`.
    #[getter]
    fn input_names(&self) -> Vec<String> {
        self.names(false)
    }

    /// Output variable names, in column order of `eval`'s result.
    #[getter]
    fn output_names(&self) -> Vec<String> {
        self.names(true)
    }

    /// Input ranges, one (min, max) per input.
    #[getter]
    fn input_ranges(&self) -> Vec<(f64, f64)> {
        self.system
            .inputs
            .iter()
            .map(|v| (v.range[0], v.range[1]))
            .collect()
    }

    /// Output ranges, one (min, max) per output.
    #[getter]
    fn output_ranges(&self) -> Vec<(f64, f64)> {
        self.system
            .outputs
            .iter()
            .map(|v| (v.range[0], v.range[1]))
            .collect()
    }

    /// Evaluate every row of `x` (n × inputs, or one row 1-D). `resolution` is "exact"
    /// (centroids integrated exactly), "matlab:N" (N samples as MATLAB's evalfis, N = 101
    /// there) or "midpoint:N" (fuzzylite's sampling); `out_of_range` is "clamp", "error" or
    /// "unclamped" (as MATLAB).
    #[pyo3(signature = (x, resolution="exact", out_of_range="clamp"))]
    fn eval<'py>(
        &self,
        py: Python<'py>,
        x: PyArrayLikeDyn<'py, f64, AllowTypeChange>,
        resolution: &str,
        out_of_range: &str,
    ) -> PyResult<Bound<'py, PyAny>> {
        let options = EngineOptions {
            resolution: self::resolution(resolution)?,
            out_of_range: self::out_of_range(out_of_range)?,
            ..EngineOptions::default()
        };
        let engine = self.engine(options)?;
        let (ni, no) = (engine.num_inputs(), engine.num_outputs());
        let layout = self.names(false).join(", ");
        let x = rows(&x, "x", ni, &layout)?;
        let out = py.detach(|| -> Result<Vec<f64>, String> {
            let mut ws = engine.workspace();
            let mut out = vec![0.0; x.n * no];
            let inputs = x.all();
            for (k, o) in out.chunks_exact_mut(no.max(1)).enumerate().take(x.n) {
                let row = &inputs[k * ni..(k + 1) * ni];
                engine.evaluate(row, o, &mut ws).map_err(|e| {
                    if x.batched {
                        format!("row {k}: {e}")
                    } else {
                        e.to_string()
                    }
                })?;
            }
            Ok(out)
        });
        output(py, out.map_err(error)?, x.n, x.batched, &[no])
    }
}

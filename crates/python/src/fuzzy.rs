//! `spacearm.fuzzy.Engine`: a fuzzy system (MATLAB .fis, fuzzylite FLL or IEC 61131-7 FCL)
//! evaluated over rows of inputs.

use std::sync::Mutex;

use numpy::{AllowTypeChange, PyArrayLikeDyn};
use pyo3::prelude::*;
use pyo3::types::PyTuple;
use spacearm_fuzzy::{Document, EngineOptions, Format, FuzzySystem, OutOfRange, Resolution};

use crate::arrays::{output, rows, zeros};
use crate::error;
use crate::interrupt::each_row;

/// A fuzzy inference system read from MATLAB .fis, fuzzylite FLL or IEC 61131-7 FCL text.
///
/// `eval(x)` evaluates every row of `x` (n × inputs, or one row 1-D), in order as one
/// sequence (fuzzylite's lock-previous outputs keep the row before's value), and returns n ×
/// outputs (or one row), with the GIL released. Options default to what the file says, as
/// `spacearm fuzzy eval` takes them. Pickles as its text and format.
#[pyclass(module = "spacearm._native", frozen)]
pub struct Engine {
    system: FuzzySystem,
    /// The file's options (resolution, input policy, per-output settings).
    file: EngineOptions,
    text: String,
    format: Format,
    /// Engines built so far, one per set of options.
    engines: Mutex<Vec<(EngineOptions, spacearm_fuzzy::Engine)>>,
}

fn resolution(text: &str) -> PyResult<Resolution> {
    text.parse().map_err(error)
}

fn out_of_range(text: &str) -> PyResult<OutOfRange> {
    text.parse().map_err(error)
}

/// `firing_threshold`: "fuzzylite" or a number in [0, 1].
fn firing_threshold(v: &Bound<'_, PyAny>) -> PyResult<f64> {
    if v.extract::<String>().is_ok_and(|s| s == "fuzzylite") {
        return Ok(spacearm_fuzzy::FUZZYLITE_FIRING_THRESHOLD);
    }
    match v.extract::<f64>() {
        Ok(t) if (0.0..=1.0).contains(&t) => Ok(t),
        _ => Err(error(format!(
            "firing_threshold: expected a number in [0, 1] or \"fuzzylite\", got {v}"
        ))),
    }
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
        Self::from_file(path, Some("fis"))
    }

    /// Read a .fis, .fll or .fcl file, the format told by its extension unless `format`
    /// ("fis", "fll", "fcl") says.
    #[staticmethod]
    #[pyo3(signature = (path, format=None))]
    fn from_file(path: &str, format: Option<&str>) -> PyResult<Self> {
        let format = match format {
            Some(f) => f.parse::<Format>().map_err(error)?,
            None => Format::from_extension(path).ok_or_else(|| {
                error(format!(
                    "{path}: the extension says no format (.fis, .fll, .fcl); pass format="
                ))
            })?,
        };
        let text =
            spacearm_sim::load::read_text(std::path::Path::new(path)).map_err(crate::chain)?;
        Self::from_string(&text, format.as_str()).map_err(|e| error(format!("{path}: {e}")))
    }

    /// Parse .fis (the default), FLL or FCL text.
    #[staticmethod]
    #[pyo3(signature = (text, format="fis"))]
    fn from_string(text: &str, format: &str) -> PyResult<Self> {
        let format: Format = format.parse().map_err(error)?;
        let doc: Document = spacearm_fuzzy::parse(text, format).map_err(error)?;
        let engine = Engine {
            file: doc.options(),
            system: doc.system,
            text: text.to_string(),
            format,
            engines: Mutex::new(Vec::new()),
        };
        // Validated now, so that a bad system fails here, not at the first evaluation.
        engine.engine(engine.file.clone())?;
        Ok(engine)
    }

    /// The system as MATLAB .fis text (an error naming what a .fis cannot carry).
    fn to_fis(&self) -> PyResult<String> {
        self.to_string("fis")
    }

    /// The system written as "fis", "fll" or "fcl" text (an error naming what the format
    /// cannot carry).
    fn to_string(&self, format: &str) -> PyResult<String> {
        let format: Format = format.parse().map_err(error)?;
        let doc = Document {
            system: self.system.clone(),
            ..spacearm_fuzzy::parse(&self.text, self.format).map_err(error)?
        };
        spacearm_fuzzy::write(&doc, format).map_err(error)
    }

    /// The file's format: "fis", "fll" or "fcl".
    #[getter]
    fn format(&self) -> &'static str {
        self.format.as_str()
    }

    fn __reduce__<'py>(slf: &Bound<'py, Self>) -> PyResult<Bound<'py, PyTuple>> {
        let py = slf.py();
        let restore = py.get_type::<Engine>().getattr("from_string")?;
        let me = slf.get();
        let args = (me.text.clone(), me.format.as_str()).into_pyobject(py)?;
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

    /// Evaluate every row of `x` (n × inputs, or one row 1-D), in order as one sequence.
    /// `resolution` is "exact" (centroids integrated exactly), "matlab:N" (N samples as
    /// MATLAB's evalfis, N = 101 there) or "midpoint:N" (fuzzylite's sampling);
    /// `out_of_range` is "clamp", "error" or "unclamped" (as MATLAB); `firing_threshold` the
    /// least strength at which a rule fires (a number in [0, 1], or "fuzzylite" for its
    /// 1e-6); `maxima` whose mom, som and lom ("matlab": every maximal x, by magnitude;
    /// "fuzzylite": version 6's first plateau, by position). Each defaults to what the file
    /// says, else exact, clamp, 0 and matlab (fuzzylite for FLL and FCL files).
    #[pyo3(signature = (x, resolution=None, out_of_range=None, firing_threshold=None, maxima=None))]
    fn eval<'py>(
        &self,
        py: Python<'py>,
        x: PyArrayLikeDyn<'py, f64, AllowTypeChange>,
        resolution: Option<&str>,
        out_of_range: Option<&str>,
        firing_threshold: Option<&Bound<'py, PyAny>>,
        maxima: Option<&str>,
    ) -> PyResult<Bound<'py, PyAny>> {
        let file = &self.file;
        let options = EngineOptions {
            resolution: resolution.map_or(Ok(file.resolution), self::resolution)?,
            out_of_range: out_of_range.map_or(Ok(file.out_of_range), self::out_of_range)?,
            firing_threshold: firing_threshold
                .map_or(Ok(file.firing_threshold), self::firing_threshold)?,
            maxima: maxima.map_or(Ok(file.maxima), |m| {
                m.parse::<spacearm_fuzzy::Maxima>()
                    .map_err(|e| error(format!("maxima: {e}")))
            })?,
            ..file.clone()
        };
        let engine = self.engine(options)?;
        let (ni, no) = (engine.num_inputs(), engine.num_outputs());
        let layout = self.names(false).join(", ");
        let x = rows(&x, "x", ni, &layout)?;
        let mut out = zeros("eval", x.n, no)?;
        let mut ws = engine.workspace();
        let mut state = engine.state();
        let inputs = x.all();
        // One sequence, so rows go in order; signals are checked between slices of rows.
        each_row(py, x.n, |k| {
            let row = &inputs[k * ni..(k + 1) * ni];
            let o = &mut out[k * no..(k + 1) * no];
            engine
                .evaluate_with(row, o, &mut ws, &mut state)
                .map(|_| ())
                .map_err(|e| {
                    if x.batched {
                        format!("row {k}: {e}")
                    } else {
                        e.to_string()
                    }
                })
        })?;
        output(py, out, x.n, x.batched, &[no])
    }
}

//! numpy arrays in and out: one state (1-D) or a batch of states (2-D, one per row), read as
//! contiguous rows of f64, and results written into one buffer handed to numpy without a copy.

use ndarray::{ArrayD, CowArray, IxDyn};
use numpy::{AllowTypeChange, PyArray1, PyArrayLikeDyn, PyArrayMethods, PyUntypedArrayMethods};
use pyo3::exceptions::PyMemoryError;
use pyo3::prelude::*;

use crate::error;

/// Rows of an input array: `n` rows of `width` values, contiguous.
pub struct Rows<'a> {
    data: CowArray<'a, f64, IxDyn>,
    pub n: usize,
    pub width: usize,
    /// Whether the input was 2-D (then so is the output).
    pub batched: bool,
}

impl Rows<'_> {
    /// Every row, one after the other.
    pub fn all(&self) -> &[f64] {
        self.data.as_slice().expect("standard layout")
    }
}

/// Borrow `a` (named `name` in errors) as rows of `width` values.
pub fn rows<'a>(
    a: &'a PyArrayLikeDyn<'_, f64, AllowTypeChange>,
    name: &str,
    width: usize,
    layout: &str,
) -> PyResult<Rows<'a>> {
    let shape = a.shape().to_vec();
    let (n, w, batched) = match shape[..] {
        [w] => (1, w, false),
        [n, w] => (n, w, true),
        _ => {
            return Err(error(format!(
                "{name}: expected a 1-D array (one state) or a 2-D array (one state per row), got {} dimensions",
                shape.len()
            )));
        }
    };
    if w != width {
        return Err(error(format!(
            "{name}: expected {width} values per row ({layout}), got {w}"
        )));
    }
    let view = a.as_array();
    let data = if view.is_standard_layout() {
        CowArray::from(view)
    } else {
        // A strided or broadcast view is copied into rows: a zero-stride view of 10¹¹ rows
        // takes no memory, its copy 1.6 TB, refused as numpy refuses it.
        let mut copy = buffer(name, n, width)?;
        copy.extend(view.iter().copied());
        let copy = ArrayD::from_shape_vec(view.raw_dim(), copy).expect("the view's shape");
        CowArray::from(copy)
    };
    Ok(Rows {
        data,
        n,
        width,
        batched,
    })
}

/// The common row count of several inputs (all 1-D, or all 2-D with the same rows).
pub fn common(inputs: &[(&str, &Rows<'_>)]) -> PyResult<(usize, bool)> {
    let (first_name, first) = inputs[0];
    for (name, r) in &inputs[1..] {
        if r.batched != first.batched || r.n != first.n {
            return Err(error(format!(
                "{name}: {} rows, but {first_name} has {} (give every input as one state, or all with the same rows)",
                if r.batched {
                    r.n.to_string()
                } else {
                    "one state, not".into()
                },
                if first.batched {
                    first.n.to_string()
                } else {
                    "one state, not rows".into()
                },
            )));
        }
    }
    Ok((first.n, first.batched))
}

/// An empty buffer with room for `n` rows of `width` values, or a `MemoryError` (named `name`)
/// when there is not: sizes come from the caller's arrays, and a failed allocation must be an
/// exception, not the abort of the interpreter.
pub fn buffer(name: &str, n: usize, width: usize) -> PyResult<Vec<f64>> {
    let too_large = || {
        PyMemoryError::new_err(format!(
            "{name}: cannot allocate {n} rows of {width} values ({} bytes)",
            n as u128 * width as u128 * 8
        ))
    };
    let len = n.checked_mul(width).ok_or_else(too_large)?;
    let mut v = Vec::new();
    v.try_reserve_exact(len).map_err(|_| too_large())?;
    Ok(v)
}

/// `n` rows of `width` zeros, or a `MemoryError` (see [`buffer`]).
pub fn zeros(name: &str, n: usize, width: usize) -> PyResult<Vec<f64>> {
    let mut v = buffer(name, n, width)?;
    v.resize(n * width, 0.0);
    Ok(v)
}

/// Hand `out` (n results of `shape` each, row-major) to numpy: shape `[n, shape..]` for a batch,
/// `shape` for one state.
pub fn output<'py>(
    py: Python<'py>,
    out: Vec<f64>,
    n: usize,
    batched: bool,
    shape: &[usize],
) -> PyResult<Bound<'py, PyAny>> {
    let mut full = Vec::with_capacity(shape.len() + 1);
    if batched {
        full.push(n);
    }
    full.extend_from_slice(shape);
    let flat = PyArray1::from_vec(py, out);
    Ok(flat.reshape(full)?.into_any())
}

/// A column-major nalgebra matrix into `out`, row-major.
pub fn put_matrix(m: &nalgebra::DMatrix<f64>, out: &mut [f64]) {
    let c = m.ncols();
    for i in 0..m.nrows() {
        for j in 0..c {
            out[i * c + j] = m[(i, j)];
        }
    }
}

//! The `spacearm` Python package's native module, `spacearm._native`: a thin binding over the
//! library crates. Every call that loops over rows or runs releases the GIL and still answers
//! Ctrl-C (`interrupt.rs`); arrays go in and out as numpy arrays, never as per-row Python
//! objects. Errors are `spacearm.SpacearmError`, a `ValueError` subclass, carrying the CLI's
//! message; an allocation sized by the caller's arrays that fails is a `MemoryError`, never an
//! abort of the interpreter.

use pyo3::prelude::*;

mod arrays;
mod convert;
mod fuzzy;
mod interrupt;
mod models;
mod scenario;
mod sweep;

pyo3::create_exception!(
    spacearm,
    SpacearmError,
    pyo3::exceptions::PyValueError,
    "Bad input to spacearm: the message is the one the `spacearm` CLI prints, with the file, \
     line and key path when there is one."
);

/// The Python exception for any error of the library.
pub(crate) fn error(message: impl std::fmt::Display) -> PyErr {
    SpacearmError::new_err(message.to_string())
}

/// An anyhow chain as the CLI prints it (`context: cause`).
pub(crate) fn chain(e: anyhow::Error) -> PyErr {
    error(format!("{e:#}"))
}

#[pymodule]
fn _native(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add("SpacearmError", m.py().get_type::<SpacearmError>())?;
    m.add_class::<fuzzy::Engine>()?;
    m.add_class::<models::Model>()?;
    m.add_class::<scenario::Scenario>()?;
    m.add_class::<sweep::Sweep>()?;
    m.add_function(wrap_pyfunction!(scenario::reproduce, m)?)?;
    m.add("__version__", env!("CARGO_PKG_VERSION"))?;
    Ok(())
}

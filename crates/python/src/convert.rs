//! Python values to TOML values and back (scenario dicts, swept values, resolved scenarios).

use pyo3::prelude::*;
use pyo3::types::{PyBool, PyDict, PyFloat, PyInt, PyList, PyString, PyTuple};

use crate::error;

/// Deepest nesting of lists and dicts taken in a scenario value. A scenario nests a few levels
/// (a table of tables holding a list of lists: `[trajectory] waypoints = [[…]]`); the bound
/// keeps the conversion's recursion far from the end of the native stack, which a 10⁴-deep
/// list would otherwise reach (a crash of the interpreter, not an exception).
pub const MAX_NESTING: usize = 32;

/// The lists and dicts being converted, outermost first: a value met again among them
/// contains itself and would never end.
#[derive(Default)]
struct Nesting {
    open: Vec<usize>,
}

impl Nesting {
    /// Enter container `v` at `key`, or the error saying why not.
    fn enter(&mut self, v: &Bound<'_, PyAny>, key: &str) -> PyResult<()> {
        let id = v.as_ptr() as usize;
        if self.open.contains(&id) {
            return Err(error(format!(
                "{}: the {} contains itself (a cycle); expected plain values",
                shown(key),
                v.get_type().name()?
            )));
        }
        if self.open.len() >= MAX_NESTING {
            return Err(error(format!(
                "{}: nested more than {MAX_NESTING} levels deep; a scenario value nests a few",
                shown(key)
            )));
        }
        self.open.push(id);
        Ok(())
    }

    fn leave(&mut self) {
        self.open.pop();
    }
}

fn shown(key: &str) -> &str {
    if key.is_empty() { "value" } else { key }
}

/// A Python value as TOML: bool, int, float, str, list/tuple, dict with string keys; numpy
/// scalars through their `item()`. `key` names the value in errors.
pub fn to_toml(v: &Bound<'_, PyAny>, key: &str) -> PyResult<toml::Value> {
    value(v, key, &mut Nesting::default())
}

fn value(v: &Bound<'_, PyAny>, key: &str, nesting: &mut Nesting) -> PyResult<toml::Value> {
    if v.is_instance_of::<PyBool>() {
        return Ok(toml::Value::Boolean(v.extract()?));
    }
    if v.is_instance_of::<PyInt>() {
        return v
            .extract::<i64>()
            .map(toml::Value::Integer)
            .map_err(|_| error(format!("{key}: integer {v} does not fit in 64 bits")));
    }
    if v.is_instance_of::<PyFloat>() {
        return Ok(toml::Value::Float(v.extract()?));
    }
    if v.is_instance_of::<PyString>() {
        return Ok(toml::Value::String(v.extract()?));
    }
    if v.is_instance_of::<PyList>() || v.is_instance_of::<PyTuple>() {
        nesting.enter(v, key)?;
        let items = v
            .try_iter()?
            .enumerate()
            .map(|(i, x)| value(&x?, &format!("{key}[{i}]"), nesting))
            .collect::<PyResult<Vec<_>>>()?;
        nesting.leave();
        return Ok(toml::Value::Array(items));
    }
    if let Ok(d) = v.cast::<PyDict>() {
        return table(d, key, nesting).map(toml::Value::Table);
    }
    // numpy scalars and arrays (an array's `tolist` is a list, nested as deep as its axes).
    if v.hasattr("item")?
        && v.hasattr("dtype")?
        && let Ok(x) = v.call_method0("tolist")
        && !x.is(v)
    {
        nesting.enter(v, key)?;
        let x = value(&x, key, nesting)?;
        nesting.leave();
        return Ok(x);
    }
    Err(error(format!(
        "{}: {} cannot be a scenario value (expected a number, string, bool, list or dict)",
        shown(key),
        v.get_type().name()?
    )))
}

/// A dict with string keys as a TOML table; `prefix` is its key path.
pub fn dict_to_table(d: &Bound<'_, PyDict>, prefix: &str) -> PyResult<toml::Table> {
    table(d, prefix, &mut Nesting::default())
}

fn table(d: &Bound<'_, PyDict>, prefix: &str, nesting: &mut Nesting) -> PyResult<toml::Table> {
    nesting.enter(d.as_any(), prefix)?;
    let mut t = toml::Table::new();
    for (k, v) in d.iter() {
        let Ok(k) = k.extract::<String>() else {
            return Err(error(format!(
                "{}: keys must be strings, got {}",
                if prefix.is_empty() {
                    "scenario"
                } else {
                    prefix
                },
                k.repr()?
            )));
        };
        let key = if prefix.is_empty() {
            k.clone()
        } else {
            format!("{prefix}.{k}")
        };
        t.insert(k, value(&v, &key, nesting)?);
    }
    nesting.leave();
    Ok(t)
}

/// A TOML value as a Python value (tables as dicts, datetimes as their text).
pub fn to_py<'py>(py: Python<'py>, v: &toml::Value) -> PyResult<Bound<'py, PyAny>> {
    Ok(match v {
        toml::Value::String(s) => s.into_pyobject(py)?.into_any(),
        toml::Value::Integer(i) => i.into_pyobject(py)?.into_any(),
        toml::Value::Float(f) => f.into_pyobject(py)?.into_any(),
        toml::Value::Boolean(b) => b.into_pyobject(py)?.to_owned().into_any(),
        toml::Value::Datetime(d) => d.to_string().into_pyobject(py)?.into_any(),
        toml::Value::Array(a) => {
            let items = a
                .iter()
                .map(|x| to_py(py, x))
                .collect::<PyResult<Vec<_>>>()?;
            PyList::new(py, items)?.into_any()
        }
        toml::Value::Table(t) => table_to_py(py, t)?.into_any(),
    })
}

pub fn table_to_py<'py>(py: Python<'py>, t: &toml::Table) -> PyResult<Bound<'py, PyDict>> {
    let d = PyDict::new(py);
    for (k, v) in t {
        d.set_item(k, to_py(py, v)?)?;
    }
    Ok(d)
}

//! Python values to TOML (a scenario or robot built as a dict) and JSON values to Python (the
//! CLI's `--json` objects as dicts).

use crate::errors::Parts;
use pyo3::prelude::*;
use pyo3::types::{PyBool, PyDict, PyFloat, PyInt, PyList, PyString, PyTuple};

/// Deepest nesting of tables and lists taken from a dict (a scenario has three levels).
const MAX_DEPTH: usize = 16;

/// A dict as a TOML table; an error names the dotted key of the value that has no TOML form.
pub fn table(d: &Bound<'_, PyDict>) -> PyResult<toml::Table> {
    match value(d.as_any(), "", 0)? {
        toml::Value::Table(t) => Ok(t),
        _ => unreachable!("a dict converts to a table"),
    }
}

fn join(prefix: &str, key: &str) -> String {
    if prefix.is_empty() {
        key.to_string()
    } else {
        format!("{prefix}.{key}")
    }
}

fn value(v: &Bound<'_, PyAny>, key: &str, depth: usize) -> PyResult<toml::Value> {
    let bad = |reason: String| {
        let shown: String = v
            .repr()
            .map(|r| r.to_string())
            .unwrap_or_default()
            .chars()
            .take(60)
            .collect();
        Parts::key(if key.is_empty() { "(top level)" } else { key }, shown, reason).raise()
    };
    if depth > MAX_DEPTH {
        return Err(bad(format!("nested more than {MAX_DEPTH} levels deep")));
    }
    if v.is_instance_of::<PyBool>() {
        return Ok(toml::Value::Boolean(v.extract()?));
    }
    if v.is_instance_of::<PyInt>() {
        return v
            .extract::<i64>()
            .map(toml::Value::Integer)
            .map_err(|_| bad("a whole number outside the 64-bit range".into()));
    }
    if v.is_instance_of::<PyFloat>() {
        return Ok(toml::Value::Float(v.extract()?));
    }
    if let Ok(s) = v.cast::<PyString>() {
        return Ok(toml::Value::String(s.to_str()?.to_string()));
    }
    if let Ok(d) = v.cast::<PyDict>() {
        let mut t = toml::Table::new();
        for (k, x) in d.iter() {
            let Ok(k) = k.extract::<String>() else {
                return Err(bad("table keys must be strings".into()));
            };
            let sub = join(key, &k);
            t.insert(k, value(&x, &sub, depth + 1)?);
        }
        return Ok(toml::Value::Table(t));
    }
    if v.is_instance_of::<PyList>() || v.is_instance_of::<PyTuple>() {
        let mut a = Vec::new();
        for (i, x) in v.try_iter()?.enumerate() {
            a.push(value(&x?, &format!("{key}[{i}]"), depth + 1)?);
        }
        return Ok(toml::Value::Array(a));
    }
    // numpy arrays and scalars: their Python form
    if v.hasattr("tolist")? {
        let plain = v.call_method0("tolist")?;
        if !plain.is(v) {
            return value(&plain, key, depth + 1);
        }
    }
    Err(bad(format!(
        "a value of type {} has no TOML form: use a number, a string, a bool, a list or a dict",
        v.get_type().name().map(|n| n.to_string()).unwrap_or_default()
    )))
}

/// A JSON value as Python objects (dicts, lists, floats, ints, strings, None).
pub fn json<'py>(py: Python<'py>, v: &serde_json::Value) -> PyResult<Bound<'py, PyAny>> {
    use serde_json::Value as J;
    Ok(match v {
        J::Null => py.None().into_bound(py),
        J::Bool(b) => PyBool::new(py, *b).to_owned().into_any(),
        J::Number(n) => match (n.as_i64(), n.as_u64()) {
            (Some(i), _) => i.into_pyobject(py)?.into_any(),
            (None, Some(u)) => u.into_pyobject(py)?.into_any(),
            _ => n.as_f64().unwrap_or(f64::NAN).into_pyobject(py)?.into_any(),
        },
        J::String(s) => PyString::new(py, s).into_any(),
        J::Array(a) => {
            let l = PyList::empty(py);
            for x in a {
                l.append(json(py, x)?)?;
            }
            l.into_any()
        }
        J::Object(o) => {
            let d = PyDict::new(py);
            for (k, x) in o {
                d.set_item(k, json(py, x)?)?;
            }
            d.into_any()
        }
    })
}

/// Anything serializable as its JSON form in Python objects.
pub fn to_py<'py, T: serde::Serialize>(py: Python<'py>, v: &T) -> PyResult<Bound<'py, PyAny>> {
    let j = serde_json::to_value(v).map_err(|e| crate::errors::argument(e.to_string()))?;
    json(py, &j)
}

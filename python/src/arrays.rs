//! numpy arrays from columns gathered in Rust.

use numpy::{PyArray1, PyArray2, PyArrayMethods};
use pyo3::prelude::*;

/// A 1-D float array.
pub fn vector(py: Python<'_>, v: Vec<f64>) -> Py<PyAny> {
    PyArray1::from_vec(py, v).into_any().unbind()
}

/// A 1-D bool array.
pub fn flags(py: Python<'_>, v: Vec<bool>) -> Py<PyAny> {
    PyArray1::from_vec(py, v).into_any().unbind()
}

/// A 1-D int array.
pub fn ints(py: Python<'_>, v: Vec<i64>) -> Py<PyAny> {
    PyArray1::from_vec(py, v).into_any().unbind()
}

/// An `rows x cols` array from its rows laid end to end.
pub fn matrix<T: numpy::Element>(py: Python<'_>, flat: Vec<T>, cols: usize) -> PyResult<Py<PyAny>> {
    let rows = flat.len().checked_div(cols).unwrap_or(0);
    let a: Bound<'_, PyArray2<T>> = PyArray1::from_vec(py, flat).reshape([rows, cols])?;
    Ok(a.into_any().unbind())
}

/// Columns of `width` values per row, gathered row by row.
#[derive(Debug, Default, Clone)]
pub struct Columns {
    pub width: usize,
    pub flat: Vec<f64>,
}

impl Columns {
    pub fn new(width: usize) -> Self {
        Columns {
            width,
            flat: Vec::new(),
        }
    }

    pub fn push(&mut self, row: &[f64]) {
        self.flat.extend_from_slice(row);
    }

    pub fn array(self, py: Python<'_>) -> PyResult<Py<PyAny>> {
        matrix(py, self.flat, self.width)
    }
}

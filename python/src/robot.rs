//! `taut.Robot`: a robot file loaded and checked as the CLI checks it.

use crate::errors::{self, Parts};
use pyo3::prelude::*;
use pyo3::types::PyDict;
use std::path::PathBuf;

/// A planar cable robot: base polygon, cables, payload, an optional passive arm, tension limits.
///
/// Build one with `Robot.load(path)`, `Robot.from_toml(text)` or `Robot.from_dict(d)` (the robot
/// file's structure); errors raise `ScenarioError` with the robot-file key named.
#[pyclass(module = "taut", frozen)]
#[derive(Clone)]
pub struct Robot {
    pub robot: taut_robot::Robot,
}

#[pymethods]
impl Robot {
    /// Load the robot file at `path`.
    #[staticmethod]
    fn load(path: PathBuf) -> PyResult<Robot> {
        let text = taut::input::read_text(&path, taut::input::MAX_TEXT_BYTES)
            .map_err(|e| Parts::message(format!("{}: cannot read: {e}", path.display())).raise())?;
        Self::parse(&text, &path.display().to_string())
    }

    /// A robot from its TOML text.
    #[staticmethod]
    fn from_toml(text: &str) -> PyResult<Robot> {
        Self::parse(text, "<toml>")
    }

    /// A robot from a dict of its tables (`{"name": ..., "base": {...}, "cables": [...], ...}`).
    #[staticmethod]
    fn from_dict(d: &Bound<'_, PyDict>) -> PyResult<Robot> {
        let table = crate::values::table(d)?;
        let text = toml::to_string(&table).map_err(|e| Parts::message(e.to_string()).raise())?;
        Self::parse(&text, "<dict>")
    }

    /// The robot as robot-file TOML (every key written out; `Robot.from_toml` reads it back).
    fn to_toml(&self) -> PyResult<String> {
        toml::to_string(&self.robot.params).map_err(|e| errors::argument(e.to_string()))
    }

    /// The robot file's tables as a dict.
    fn to_dict<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        crate::values::to_py(py, &self.robot.params)
    }

    /// The robot's `name`.
    #[getter]
    fn name(&self) -> String {
        self.robot.params.name.clone()
    }

    /// The number of cables.
    #[getter]
    fn cable_count(&self) -> usize {
        self.robot.cable_count()
    }

    /// Whether the payload hangs on a passive two-link arm.
    #[getter]
    fn has_arm(&self) -> bool {
        self.robot.arm().is_some()
    }

    /// The tension bounds `[min, max]`, N.
    #[getter]
    fn tension_bounds_n(&self) -> (f64, f64) {
        let b = self.robot.params.limits;
        (b.min_n(), b.max_n())
    }

    fn __repr__(&self) -> String {
        format!(
            "taut.Robot({:?}, cables={}, arm={})",
            self.name(),
            self.cable_count(),
            self.has_arm()
        )
    }
}

impl Robot {
    fn parse(text: &str, file: &str) -> PyResult<Robot> {
        taut_robot::Robot::from_toml_str(text, file)
            .map(|robot| Robot { robot })
            .map_err(|e| errors::robot(&e))
    }
}

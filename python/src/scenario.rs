//! `taut.Scenario`: a scenario file (or its text, or a dict) loaded and checked as the CLI loads
//! it, with keys set as `--set` sets them.

use crate::errors::{self, Parts};
use pyo3::prelude::*;
use pyo3::types::PyDict;
use std::path::{Path, PathBuf};
use taut::edit::{check_key, Assignment, Editable};
use taut::scenario::ScenarioFile;

/// The example key of the messages.
const EXAMPLE_KEY: &str = "plant.payload_mass_kg";

/// A loaded, checked scenario: its robot, path, limits, plant, planner, simulation and checks.
///
/// Build one with `Scenario.load(path)`, `Scenario.from_toml(text, base_dir=".")` or
/// `Scenario.from_dict(d, base_dir=".")`; change numeric keys with `set`, exactly as
/// `taut run --set KEY=V` does. Robot paths are relative to the scenario file (or `base_dir`).
#[pyclass(module = "taut")]
#[derive(Clone)]
pub struct Scenario {
    pub edit: Editable,
}

impl Scenario {
    /// The loaded scenario.
    pub fn base(&self) -> &taut::Scenario {
        &self.edit.base
    }

    fn from_text(text: &str, path: &Path, what: &str) -> PyResult<Scenario> {
        match Editable::from_text(text, path) {
            Ok(edit) => Ok(Scenario { edit }),
            // a syntax error of text made from a dict: serde's message without positions in it
            Err(taut::ScenarioError::Syntax { file, .. }) if what == "dict" => {
                let reason = toml::from_str::<ScenarioFile>(text)
                    .err()
                    .map(|e| e.message().trim_end().to_string())
                    .unwrap_or_default();
                let mut p = Parts::message(format!("{file}: {reason}"));
                p.file = Some(file);
                p.reason = reason;
                Err(p.raise())
            }
            Err(e) => Err(errors::scenario(&e)),
        }
    }
}

/// Where a scenario given as text or a dict stands: robot paths resolve from `base_dir`.
fn virtual_path(base_dir: Option<PathBuf>, what: &str) -> PathBuf {
    base_dir
        .unwrap_or_else(|| PathBuf::from("."))
        .join(format!("<{what}>"))
}

#[pymethods]
impl Scenario {
    /// Load the scenario file at `path` and the robot files it names.
    #[staticmethod]
    fn load(path: PathBuf) -> PyResult<Scenario> {
        taut::input::preflight_scenario(&path).map_err(|m| Parts::message(m).raise())?;
        Editable::load(&path)
            .map(|edit| Scenario { edit })
            .map_err(|e| errors::scenario(&e))
    }

    /// A scenario from its TOML text; robot paths are relative to `base_dir` (default: the
    /// current directory).
    #[staticmethod]
    #[pyo3(signature = (text, base_dir=None))]
    fn from_toml(text: &str, base_dir: Option<PathBuf>) -> PyResult<Scenario> {
        if text.len() as u64 > taut::input::MAX_TEXT_BYTES {
            return Err(Parts::message(format!(
                "the scenario text has {} bytes, more than {}",
                text.len(),
                taut::input::MAX_TEXT_BYTES
            ))
            .raise());
        }
        Self::from_text(text, &virtual_path(base_dir, "toml"), "toml")
    }

    /// A scenario from a dict of its tables (the TOML file's structure: `{"name": ..., "robot":
    /// "robots/r.toml", "path": {...}, "limits": {...}, ...}`); robot paths are relative to
    /// `base_dir` (default: the current directory).
    #[staticmethod]
    #[pyo3(signature = (d, base_dir=None))]
    fn from_dict(d: &Bound<'_, PyDict>, base_dir: Option<PathBuf>) -> PyResult<Scenario> {
        let table = crate::values::table(d)?;
        for key in ["robot", "plant_robot"] {
            if let Some(v) = table.get(key).filter(|v| !v.is_str()) {
                return Err(Parts::key(
                    key,
                    v.to_string(),
                    "must be the path of a robot file (relative to base_dir); check a robot built as a \
                     dict with taut.Robot.from_dict(d) and write its to_toml() to that file",
                )
                .raise());
            }
        }
        let text = toml::to_string(&table).map_err(|e| Parts::message(e.to_string()).raise())?;
        Self::from_text(&text, &virtual_path(base_dir, "dict"), "dict")
    }

    /// Set a numeric key, as `taut run --set KEY=VALUE` does (`plant.payload_mass_kg`,
    /// `controller.pulley_kp_nm_per_rad`, `cables.2.diameter_m`, ...); whole numbers are written as integers.
    /// The scenario with the key set is checked at once: a key that is not a scenario key, or a
    /// value out of range, raises `ScenarioError` with the key named and the scenario unchanged.
    fn set(&mut self, key: &str, value: f64) -> PyResult<()> {
        check_key("set", key, EXAMPLE_KEY).map_err(|reason| Parts::key(key, value, reason).raise())?;
        if !value.is_finite() {
            return Err(Parts::key(key, value, "the value is not a finite number").raise());
        }
        let a = Assignment {
            key: key.to_string(),
            value,
            origin: format!("set({key:?}, {value:?})"),
        };
        let fail = |e: taut::ScenarioError| {
            let mut p = errors::scenario_parts(&e);
            if p.key.is_none() {
                (p.key, p.value) = (Some(key.to_string()), Some(format!("{value:?}")));
            }
            p.raise()
        };
        self.edit.scenario(std::slice::from_ref(&a)).map_err(fail)?;
        let text = self.edit.text_with(std::slice::from_ref(&a)).map_err(fail)?;
        self.edit = Editable::from_text(&text, &self.edit.path).map_err(fail)?;
        Ok(())
    }

    /// The value written for a dotted key (`"plant.payload_mass_kg"`), or None when the scenario
    /// does not set it (and its default applies).
    fn get<'py>(&self, py: Python<'py>, key: &str) -> PyResult<Bound<'py, PyAny>> {
        let mut v: Option<&toml::Value> = None;
        let mut t = Some(self.edit.document());
        for part in key.split('.') {
            v = t.and_then(|t| t.get(part));
            t = v.and_then(|v| v.as_table());
        }
        match v {
            Some(v) => crate::values::to_py(py, v),
            None => Ok(py.None().into_bound(py)),
        }
    }

    /// The scenario's tables as a dict (what the file says, with the keys set).
    fn to_dict<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        crate::values::to_py(py, self.edit.document())
    }

    /// The scenario as TOML text (what the file says, with the keys set).
    fn to_toml(&self) -> PyResult<String> {
        toml::to_string(self.edit.document()).map_err(|e| errors::argument(e.to_string()))
    }

    /// An independent copy.
    fn copy(&self) -> Scenario {
        self.clone()
    }

    fn __copy__(&self) -> Scenario {
        self.clone()
    }

    fn __deepcopy__(&self, _memo: &Bound<'_, PyAny>) -> Scenario {
        self.clone()
    }

    /// The scenario's `name`.
    #[getter]
    fn name(&self) -> String {
        self.base().spec.name.clone()
    }

    /// Where the scenario came from: its file, or `<toml>` / `<dict>` in `base_dir`.
    #[getter]
    fn file(&self) -> String {
        self.base().file.clone()
    }

    /// The number of cables of its robot.
    #[getter]
    fn cable_count(&self) -> usize {
        self.base().robot.cable_count()
    }

    /// The timing method of `[planner]` (`quintic`, `time-optimal`, `smooth`, `rate-limited`).
    #[getter]
    fn timing(&self) -> String {
        self.base().request.settings.timing.to_string()
    }

    /// The planner's and controller's robot (the robot file with `[overrides]` and the scenario's
    /// tension bounds).
    #[getter]
    fn robot(&self) -> crate::robot::Robot {
        crate::robot::Robot {
            robot: self.base().robot.clone(),
        }
    }

    /// The simulated machine (`plant_robot` or `robot`, with `[overrides]` and `[plant]`).
    #[getter]
    fn plant(&self) -> crate::robot::Robot {
        crate::robot::Robot {
            robot: self.base().plant.clone(),
        }
    }

    fn __repr__(&self) -> String {
        format!(
            "taut.Scenario({:?}, file={:?}, cables={}, timing={:?})",
            self.name(),
            self.file(),
            self.cable_count(),
            self.timing()
        )
    }
}

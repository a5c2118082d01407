//! `taut.identify`: fit a robot's payload (a point's mass, a rigid body's mass, centre of mass
//! and inertia) and drive parameters to a rig log (the CLI's
//! `taut identify`; the algorithm is `taut_sim::identify`, the fitted file its `fitted` writer).

use crate::errors::{self, Parts};
use pyo3::prelude::*;
use pyo3::types::PyDict;
use std::path::{Path, PathBuf};
use taut_sim::identify::{
    fitted::fitted_robot_toml, identify as fit_log, Fit, IdentifyError, LogError, Options, RigLog,
};

/// The result of an identification: every parameter's estimate with its standard error, the
/// force-balance residual, the controller's friction feed-forward and the fitted robot file.
#[pyclass(module = "taut", frozen)]
pub struct Identification {
    fit: Fit,
    robot_text: String,
    robot_file: PathBuf,
    log_file: PathBuf,
    /// The object of `taut identify --json` (estimates, rows, samples, rank, condition, ...).
    #[pyo3(get)]
    summary: Py<PyAny>,
}

#[pymethods]
impl Identification {
    /// `{key: {"value", "standard_error", "given", "identified", "why"}}` in the fit's order
    /// (NaN where there is no value).
    #[getter]
    fn estimates<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let d = PyDict::new(py);
        for e in &self.fit.estimates {
            let x = PyDict::new(py);
            x.set_item("value", e.value)?;
            x.set_item("standard_error", e.standard_error)?;
            x.set_item("given", e.given)?;
            x.set_item("identified", e.identified)?;
            x.set_item("why", &e.why)?;
            d.set_item(&e.key, x)?;
        }
        Ok(d)
    }

    /// The payload's robot-file values: `{"mass_kg": M}` for a point, with `"com_body_m": [x, y]`
    /// and `"inertia_kgm2": I_G` (about the centre of mass) for a rigid body; `None` where the
    /// log does not determine the value.
    #[getter]
    fn payload<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let d = PyDict::new(py);
        let v = |key: &str| self.fit.get(key).filter(|e| e.identified).map(|e| e.value);
        d.set_item("mass_kg", v("payload.mass_kg"))?;
        if self.fit.get("payload.inertia_kgm2").is_some() {
            d.set_item(
                "com_body_m",
                [v("payload.com_body_m[0]"), v("payload.com_body_m[1]")],
            )?;
            d.set_item("inertia_kgm2", v("payload.inertia_kgm2"))?;
        }
        Ok(d)
    }

    /// The estimate of `key` (NaN when the log does not determine it).
    fn value(&self, key: &str) -> PyResult<f64> {
        self.get(key).map(|e| e.value)
    }

    /// The standard error of `key`'s estimate (NaN when there is none).
    fn standard_error(&self, key: &str) -> PyResult<f64> {
        self.get(key).map(|e| e.standard_error)
    }

    /// Whether the log determined `key`.
    fn identified(&self, key: &str) -> PyResult<bool> {
        self.get(key).map(|e| e.identified)
    }

    /// The parameters never in the regressor: `{key: why}`.
    #[getter]
    fn not_in_model(&self) -> Vec<(String, String)> {
        self.fit.not_in_model.clone()
    }

    /// Root mean square of the force-balance residual, N.
    #[getter]
    fn residual_rms_n(&self) -> f64 {
        self.fit.residual_rms_n
    }

    /// `controller.friction_compensation_nm` for the controller: the smallest identified Coulomb
    /// level, N m (None when no drive's is identified).
    #[getter]
    fn friction_feedforward_nm(&self) -> Option<f64> {
        self.fit.friction_feedforward_nm()
    }

    /// Samples used in the fit.
    #[getter]
    fn samples_used(&self) -> usize {
        self.fit.samples_used
    }

    /// The text report of `taut identify`.
    fn report(&self) -> String {
        taut::commands::identify::text(&self.fit)
    }

    /// The robot file with the identified values replaced (what `taut identify --out` writes);
    /// it is checked to read back as a robot.
    fn to_toml(&self) -> PyResult<String> {
        let text = fitted_robot_toml(&self.robot_text, &self.fit, &self.log_file.display().to_string())
            .map_err(|e| Parts::message(format!("{}: {e}", self.robot_file.display())).raise())?;
        taut_robot::Robot::from_toml_str(&text, "<fitted robot>")
            .map_err(|e| Parts::message(format!("the fitted robot file would not read back: {e}")).raise())?;
        Ok(text)
    }

    /// Write `to_toml()` to `path` (a temporary renamed over it; neither the log nor the robot
    /// file it came from may be overwritten).
    fn save(&self, path: PathBuf) -> PyResult<()> {
        let text = self.to_toml()?;
        let fail = |e: String| errors::argument(e);
        let mut out = taut::output::Outputs::new();
        out.input(format!("the rig log {}", self.log_file.display()), &self.log_file);
        out.input(
            format!("the robot file {}", self.robot_file.display()),
            &self.robot_file,
        );
        let id = out.file("save", &path).map_err(|e| fail(format!("{e:#}")))?;
        out.write(id, text.as_bytes())
            .map_err(|e| fail(format!("{e:#}")))?;
        out.commit().map_err(|e| fail(format!("{e:#}")))?;
        Ok(())
    }

    fn __repr__(&self) -> String {
        format!(
            "taut.Identification(samples_used={}, residual_rms_n={:.3e})",
            self.fit.samples_used, self.fit.residual_rms_n
        )
    }
}

impl Identification {
    fn get(&self, key: &str) -> PyResult<&taut_sim::identify::Estimate> {
        self.fit.get(key).ok_or_else(|| {
            let keys: Vec<&str> = self.fit.estimates.iter().map(|e| e.key.as_str()).collect();
            pyo3::exceptions::PyKeyError::new_err(format!(
                "{key}: not a fitted parameter (one of {})",
                keys.join(", ")
            ))
        })
    }
}

/// A rig log's error in parts: the column or header key at fault, and its value.
fn log_parts(log: &Path, e: &LogError) -> Parts {
    let mut p = Parts::message(format!("{}: {e}", log.display()));
    p.file = Some(log.display().to_string());
    p.reason = e.to_string();
    match e {
        LogError::MissingColumn(column, _) => p.key = Some(column.clone()),
        LogError::BadKey { key, value, .. } => {
            p.key = Some(key.clone());
            p.value = Some(value.clone());
        }
        LogError::BadRow { why, .. } => {
            // "COLUMN = `FIELD` is not a finite number"
            if let Some((column, rest)) = why.split_once(" = `") {
                if let Some((field, _)) = rest.split_once('`') {
                    p.key = Some(column.to_string());
                    p.value = Some(field.to_string());
                }
            }
        }
        LogError::MissingKey(key, _) => p.key = Some((*key).to_string()),
        LogError::NonMonotonicTime { time_s, .. } => {
            p.key = Some("time_s".into());
            p.value = Some(time_s.to_string());
        }
        LogError::NoHeader => {}
    }
    p
}

/// Fit `robot`'s payload mass and drive parameters to the rig log at `log_path` (`taut identify
/// LOG --robot ROBOT`, `half_window_s` its `--half-window-s`). The GIL is released while fitting.
#[pyfunction]
#[pyo3(signature = (log_path, robot, half_window_s=None))]
pub fn identify(
    py: Python<'_>,
    log_path: PathBuf,
    robot: PathBuf,
    half_window_s: Option<f64>,
) -> PyResult<Identification> {
    let mut opts = Options::default();
    if let Some(h) = half_window_s {
        if !(h > 0.0 && h <= 1.0) {
            return Err(errors::argument(format!(
                "half_window_s = {h}: must be a duration in seconds, > 0 and <= 1"
            )));
        }
        opts.half_window_s = h;
    }
    let read = |p: &Path, max: u64| {
        taut::input::read_text(p, max).map_err(|e| {
            let mut parts = Parts::message(format!("{}: cannot read: {e}", p.display()));
            parts.file = Some(p.display().to_string());
            parts.reason = format!("cannot read: {e}");
            parts.raise()
        })
    };
    let robot_text = read(&robot, taut::input::MAX_TEXT_BYTES)?;
    let model = taut_robot::Robot::from_toml_str(&robot_text, &robot.display().to_string())
        .map_err(|e| errors::robot(&e))?;
    let log_text = read(&log_path, taut::commands::identify::MAX_LOG_BYTES)?;
    let fitted = py.detach(|| {
        let log = RigLog::parse(&log_text, model.cable_count(), model.arm().is_some())?;
        fit_log(&model, &log, &opts)
    });
    let fit = fitted.map_err(|e| match &e {
        IdentifyError::Log(l) => log_parts(&log_path, l).raise(),
        IdentifyError::Body
        | IdentifyError::BodyGuide(_)
        | IdentifyError::PointPayload
        | IdentifyError::Chain
        | IdentifyError::NoChain
        | IdentifyError::ChainModel(_)
        | IdentifyError::ChainPivotBody
        | IdentifyError::ChainNoEncoder(_)
        | IdentifyError::ChainGuide(_) => {
            let mut p = Parts::message(format!("{}: {e}", robot.display()));
            p.file = Some(robot.display().to_string());
            p.reason = e.to_string();
            p.raise()
        }
        _ => {
            let mut p = Parts::message(format!("{}: {e}", log_path.display()));
            p.file = Some(log_path.display().to_string());
            p.reason = e.to_string();
            p.raise()
        }
    })?;
    let summary = crate::values::to_py(py, &fit)?.unbind();
    Ok(Identification {
        fit,
        robot_text,
        robot_file: robot,
        log_file: log_path,
        summary,
    })
}

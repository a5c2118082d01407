//! `taut.ScenarioError`: what cannot be used in a scenario, a robot or a study, with the key, the
//! value and the reason of the CLI's message as attributes.

use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;
use taut::ScenarioError as Error;
use taut_robot::{FieldError, RobotError};

pyo3::create_exception!(
    taut,
    ScenarioError,
    PyValueError,
    "A scenario, robot or study that cannot be used. `str(e)` is the CLI's message; `e.file` the \
     scenario or robot it came from, `e.key` the dotted key at fault (None when no one key is), \
     `e.value` its value as written (a str, or None) and `e.reason` what is wrong and what would be \
     valid."
);

/// What an error says, in parts.
pub struct Parts {
    pub message: String,
    pub file: Option<String>,
    pub key: Option<String>,
    pub value: Option<String>,
    pub reason: String,
}

impl Parts {
    /// An error about `key` (set to `value`), for `reason`.
    pub fn key(key: &str, value: impl std::fmt::Display, reason: impl Into<String>) -> Parts {
        let reason = reason.into();
        Parts {
            message: format!("{key} = {value}: {reason}"),
            file: None,
            key: Some(key.to_string()),
            value: Some(value.to_string()),
            reason,
        }
    }

    /// An error of no one key.
    pub fn message(message: impl Into<String>) -> Parts {
        let message = message.into();
        Parts {
            reason: message.clone(),
            message,
            file: None,
            key: None,
            value: None,
        }
    }

    /// The Python exception.
    pub fn raise(self) -> PyErr {
        let e = ScenarioError::new_err(self.message);
        Python::attach(|py| {
            let v = e.value(py);
            let set = || -> PyResult<()> {
                v.setattr("file", self.file)?;
                v.setattr("key", self.key)?;
                v.setattr("value", self.value)?;
                v.setattr("reason", self.reason)
            };
            set().map(|_| e.clone_ref(py))
        })
        .unwrap_or_else(|err| err)
    }
}

fn field_parts(message: String, file: Option<String>, f: &FieldError) -> Parts {
    Parts {
        message,
        file,
        key: Some(f.key.clone()),
        value: Some(f.value.clone()),
        reason: f.reason.clone(),
    }
}

/// `e` in parts: a field error keeps its key, value and reason.
pub fn scenario_parts(e: &Error) -> Parts {
    let message = e.to_string();
    let (file, reason) = match e {
        Error::Io { file, .. }
        | Error::Syntax { file, .. }
        | Error::Robot { file, .. }
        | Error::Sim { file, .. }
        | Error::PlantSim { file, .. }
        | Error::Plan { file, .. }
        | Error::Field { file, .. } => (
            file.clone(),
            message
                .strip_prefix(&format!("{file}: "))
                .unwrap_or(&message)
                .to_string(),
        ),
    };
    match e {
        Error::Field { field, .. } => field_parts(message, Some(file), field),
        Error::Robot {
            source: RobotError::Param { field, .. },
            ..
        } => field_parts(message, Some(file), field),
        _ => Parts {
            message,
            file: Some(file),
            key: None,
            value: None,
            reason,
        },
    }
}

/// The Python exception of a scenario error.
pub fn scenario(e: &Error) -> PyErr {
    scenario_parts(e).raise()
}

/// The Python exception of a robot file's error.
pub fn robot(e: &RobotError) -> PyErr {
    let message = e.to_string();
    match e {
        RobotError::Param { file, field } => field_parts(message, Some(file.clone()), field).raise(),
        RobotError::Io { file, .. } | RobotError::Syntax { file, .. } => {
            let reason = message
                .strip_prefix(&format!("{file}: "))
                .unwrap_or(&message)
                .to_string();
            Parts {
                message: message.clone(),
                file: Some(file.clone()),
                key: None,
                value: None,
                reason,
            }
            .raise()
        }
        _ => Parts::message(message).raise(),
    }
}

/// A `ValueError` for an argument of a function (not part of a scenario).
pub fn argument(message: impl Into<String>) -> PyErr {
    PyValueError::new_err(message.into())
}

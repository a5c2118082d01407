//! Errors of the robot model: bad parameters and impossible kinematics.

use crate::field::FieldError;
use nalgebra::Vector2;
use thiserror::Error;

/// A robot file that cannot be used, or a pose the model cannot handle.
#[derive(Debug, Error, Clone, PartialEq)]
pub enum RobotError {
    /// The robot file could not be read.
    #[error("{file}: cannot read the robot file: {reason}")]
    Io { file: String, reason: String },
    /// The TOML is malformed or a key has the wrong type (the message carries line and column).
    #[error("{file}: {message}")]
    Syntax { file: String, message: String },
    /// A value that is physically impossible, or a key missing, mistyped or unknown.
    #[error("{file}: {field}")]
    Param {
        file: String,
        #[source]
        field: FieldError,
    },
    /// Several such mistakes in one file, in the order of the file: each on its own line.
    #[error("{file}: {} mistakes:{}", fields.len(), fields.iter().map(|f| format!("\n  {f}")).collect::<String>())]
    Fields { file: String, fields: Vec<FieldError> },
    /// A point the arm cannot reach.
    #[error("point ({x:.4}, {y:.4}) m is out of the arm's reach: distance from the base joint {distance_m:.4} m, reachable annulus [{min_m:.4}, {max_m:.4}] m", x = point.x, y = point.y)]
    Unreachable {
        point: Vector2<f64>,
        distance_m: f64,
        min_m: f64,
        max_m: f64,
    },
    /// A point where the arm is (nearly) stretched or folded, so its Jacobian is singular.
    #[error("point ({x:.4}, {y:.4}) m is singular for the arm: |sin(phi2r)| = {sin_phi2r:.2e} (arm stretched or folded)", x = point.x, y = point.y)]
    Singular { point: Vector2<f64>, sin_phi2r: f64 },
    /// A point where the two cables are parallel, so the structure matrix `S` is singular.
    #[error("point ({x:.4}, {y:.4}) m makes both cables parallel: det(S) = {det:.2e}", x = point.x, y = point.y)]
    CablesParallel { point: Vector2<f64>, det: f64 },
}

impl RobotError {
    /// A bad value in `file`.
    pub fn param(file: &str, field: FieldError) -> Self {
        RobotError::Param {
            file: file.to_string(),
            field,
        }
    }

    /// The mistakes of `file` (at least one): [`RobotError::Param`] for one, else
    /// [`RobotError::Fields`].
    pub fn params(file: &str, mut fields: Vec<FieldError>) -> Self {
        if fields.len() == 1 {
            Self::param(file, fields.remove(0))
        } else {
            RobotError::Fields {
                file: file.to_string(),
                fields,
            }
        }
    }

    /// The keys the error is about (empty for a syntax or read error, or a pose).
    pub fn keys(&self) -> Vec<&str> {
        match self {
            RobotError::Param { field, .. } => vec![field.key.as_str()],
            RobotError::Fields { fields, .. } => fields.iter().map(|f| f.key.as_str()).collect(),
            _ => Vec::new(),
        }
    }
}

/// Shorthand for results of this crate.
pub type Result<T> = std::result::Result<T, RobotError>;

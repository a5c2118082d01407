//! # taut-robot
//!
//! The model of a planar cable-driven robot (docs/model.md sections 1-3): a point payload on `m`
//! cables, free or carried by a passive two-link arm (the paper's machine), or a free rigid body
//! on its cables ([`body`]), and passive serial chains of 1 to 3 links carrying a point or a body
//! ([`chain`]). Parameters from a
//! robot TOML file ([`params`]), kinematics of the arm, cable geometry, inverse dynamics
//! (eq. 2-4, [`model`]), tension distribution ([`distribution`]), the wrench-feasible set and its
//! rows along a path ([`wrench`]) and the static equilibrium workspace ([`sew`]). No physics
//! engine lives here.
//!
//! ```
//! use taut_robot::prelude::*;
//! let robot = Robot::load(std::path::Path::new("../assets/robots/padova_2cable.toml")).unwrap();
//! let d = robot.static_tensions(Vector2::new(0.0, -0.554)).unwrap();
//! assert!(d[0] > 0.0 && d[1] > 0.0);
//! ```

pub mod body;
pub mod bounds;
pub mod chain;
pub mod distribution;
pub mod elbow;
pub mod error;
pub mod field;
pub mod model;
pub mod params;
pub mod plane;
pub mod reference;
pub mod scalar;
pub mod sew;
pub mod wrench;

pub use body::{Body, BodyError};
pub use bounds::TensionBounds;
pub use chain::{Chain, ChainError, ChainParams};
pub use distribution::DistributionError;
pub use error::{Result, RobotError};
pub use field::FieldError;
pub use model::{Arm, CableGeometry, DynamicTerms, PathCoefficients, PathWrench, Robot};
pub use params::RobotParams;
pub use reference::{Hold, Reference, ReferenceSample};
pub use wrench::WrenchRow;

impl Robot {
    /// Read, validate and wrap a robot file.
    pub fn load(path: &std::path::Path) -> Result<Robot> {
        Ok(Robot::new(RobotParams::load(path)?))
    }
    /// Parse and validate a robot file's text (`file` names it in errors).
    pub fn from_toml_str(text: &str, file: &str) -> Result<Robot> {
        Ok(Robot::new(RobotParams::from_toml_str(text, file)?))
    }

    /// The same robot with other tension bounds (a scenario's `[limits]`): every consumer of
    /// `robot.params.limits` (planner, static equilibrium workspace, figures, telemetry) sees them.
    pub fn with_bounds(&self, bounds: TensionBounds) -> Robot {
        let mut params = self.params.clone();
        params.limits = bounds;
        Robot::new(params)
    }

    /// The same robot with one scalar key set and validated ([`RobotParams::with_scalar`]); an
    /// error about it is reported under `user_key`.
    pub fn with_scalar(
        &self,
        key: &str,
        value: f64,
        user_key: &str,
    ) -> std::result::Result<Robot, FieldError> {
        Ok(Robot::new(self.params.with_scalar(key, value, user_key)?))
    }
}

/// The usual imports.
pub mod prelude {
    pub use crate::body::{Body, BodyError};
    pub use crate::bounds::TensionBounds;
    pub use crate::distribution::DistributionError;
    pub use crate::error::{Result as RobotResult, RobotError};
    pub use crate::field::FieldError;
    pub use crate::model::{perp, Arm, CableGeometry, DynamicTerms, PathCoefficients, PathWrench, Robot};
    pub use crate::params::{CableParams, ElbowBranch, Gravity, PayloadKind, RobotParams};
    pub use crate::reference::{Hold, Reference, ReferenceSample};
    pub use crate::sew::{sew_map, SewClass, SewMap};
    pub use crate::wrench::WrenchRow;
    pub use nalgebra::{DVector, Matrix2, Vector2};
}

//! Errors of the simulator: bad configuration, an unusable model or reference, a diverging run.

use taut_robot::{FieldError, RobotError};
use thiserror::Error;

/// Everything that can stop a simulation.
#[derive(Debug, Error, Clone, PartialEq)]
pub enum SimError {
    /// A configuration value outside its valid range; the message names key, value and range,
    /// e.g. `sim.dt_s = -1: must be in (0, 0.01]`.
    #[error("{} = {}: {}", .0.key, .0.value, .0.reason)]
    Config(#[from] FieldError),
    /// The robot model failed (unreachable or singular pose, parallel cables).
    #[error("robot model: {0}")]
    Robot(#[from] RobotError),
    /// The reference trajectory cannot be run.
    #[error("reference: {0}")]
    Reference(String),
    /// The physics engine refused the world (should not happen with a validated robot).
    #[error("world construction: {0}")]
    World(String),
    /// The state became non-finite.
    #[error("the simulation diverged at t = {time_s:.6} s: {what}")]
    Diverged { time_s: f64, what: String },
    /// The recorder asked the run to stop ([`crate::Recorder::stop_requested`]).
    #[error("interrupted at t = {time_s:.4} s of the run")]
    Interrupted { time_s: f64 },
}

impl SimError {
    /// A [`SimError::Config`] for `key` with `value` and what would be valid.
    pub fn config(key: &str, value: impl std::fmt::Display, reason: impl Into<String>) -> SimError {
        SimError::Config(FieldError::new(key, value, reason))
    }
}

//! Planner errors: each says where on the path, which cable and what would work.

use nalgebra::Vector2;
use taut_robot::RobotError;
use thiserror::Error;

/// Why no plan was returned.
#[derive(Debug, Error, Clone, PartialEq)]
pub enum PlanError {
    /// A setting that makes no sense.
    #[error("`{key}` = {value}: {reason}")]
    Setting {
        key: String,
        value: String,
        reason: String,
    },
    /// The robot model is undefined at a path point (unreachable, singular, parallel cables).
    #[error("path point at l = {l:.4} {unit}, ({x:.4}, {y:.4}) m: {source}", x = point.x, y = point.y)]
    Model {
        l: f64,
        unit: &'static str,
        point: Vector2<f64>,
        source: RobotError,
    },
    /// A path point where gravity alone cannot keep a cable within its tension bounds.
    #[error("path point at l = {l:.4} {unit}, ({x:.4}, {y:.4}) m is outside the static equilibrium workspace: static tension of cable {cable} is {tension_n:.3} N, outside [{min_n}, {max_n}] N", x = point.x, y = point.y)]
    OutsideSew {
        l: f64,
        unit: &'static str,
        point: Vector2<f64>,
        cable: usize,
        tension_n: f64,
        min_n: f64,
        max_n: f64,
    },
    /// The path speed limit is so high that `u_i < 0` or `s_i > 0` fails somewhere.
    #[error("speed limit ld_lim = {ld_lim} {unit}/s is too high: at l = {l:.4} {unit}, ({x:.4}, {y:.4}) m, cable {cable} {what}; the largest limit that works on this path is below {largest:.4} {unit}/s", x = point.x, y = point.y)]
    SpeedLimit {
        ld_lim: f64,
        unit: &'static str,
        l: f64,
        point: Vector2<f64>,
        cable: usize,
        what: &'static str,
        largest: f64,
    },
    /// The dense verification found tensions outside the bounds.
    #[error("the timed plan breaks the tension bounds [{min_n}, {max_n}] N: cable {cable} reaches {tension_n:.3} N at t = {time_s:.4} s (l = {l:.4}); {hint}")]
    Violation {
        cable: usize,
        tension_n: f64,
        time_s: f64,
        l: f64,
        min_n: f64,
        max_n: f64,
        hint: String,
    },
    /// No timing exists (time-optimal reachability analysis found an empty set).
    #[error("no feasible timing: {reason}")]
    Infeasible { reason: String },
}

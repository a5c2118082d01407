//! Why no planar plan was returned ([`PlanarPlanError`]).

use nalgebra::Vector2;
use thiserror::Error;

/// Why no planar plan was returned.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum PlanarPlanError {
    /// A setting outside its range.
    #[error("`{key}` = {value}: {reason}")]
    Setting {
        key: &'static str,
        value: String,
        reason: &'static str,
    },
    /// The cables do not span the plane at a path point (payload on an exit, or all cables
    /// parallel).
    #[error("path point at s = {s:.4}, ({x:.4}, {y:.4}) m: the cables do not span the plane there", x = point.x, y = point.y)]
    Degenerate { s: f64, point: Vector2<f64> },
    /// At rest at a path point no tensions in the bounds hold the payload.
    #[error("path point at s = {s:.4}, ({x:.4}, {y:.4}) m is outside the wrench-feasible static workspace: at rest the weight leaves the facet of cable {cable} by {excess_n:.4} N (no tensions in [{min_n}, {max_n}] N hold it)", x = point.x, y = point.y, cable = cable + 1)]
    OutsideWorkspace {
        s: f64,
        point: Vector2<f64>,
        cable: usize,
        excess_n: f64,
        min_n: f64,
        max_n: f64,
    },
    /// The quintic's single polynomial cannot pass a corner (tangent jump) of the path.
    #[error(
        "path has a corner at s = {s:.4}: a single quintic cannot stop there; use the time-optimal timing"
    )]
    Corner { s: f64 },
    /// The reachability analysis found no timing (`what` from [`crate::toppra::Infeasibility`]).
    #[error("no time-optimal timing: {what}")]
    Toppra { what: String },
    /// The dense verification still fails after slowing the plan down.
    #[error("dense verification fails at t = {time_s:.4} s, s = {s:.4}: facet of cable {cable} exceeded by {excess_n:.3e} N", cable = cable + 1)]
    Verification {
        time_s: f64,
        s: f64,
        cable: usize,
        excess_n: f64,
    },
}

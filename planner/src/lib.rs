//! # taut-planner
//!
//! Turns a path and limits into a timed trajectory whose cable tensions provably stay in
//! `[tension_min, tension_max]` (MODEL.md sections 3-4): paths with a path coordinate, the tension
//! constraints of eq. 6-8 on a grid, the paper's quintic minimum-time timing (eq. 9-10), and a dense
//! verification that recomputes the tensions from the inverse dynamics. A plan that breaks the bounds
//! is reported, never returned silently. This crate never depends on the simulator.

// Errors carry where, which cable and what would work (strings, points): large by design, and
// returned only on cold paths.
#![allow(clippy::result_large_err)]

pub mod actuation;
pub mod compare;
pub mod constraints;
pub mod error;
pub mod fastmodel;
pub mod optimal;
pub mod path;
pub mod plan;
pub mod profile;
pub mod quintic;
pub mod smooth;
pub mod toppra;
pub mod verify;
pub mod waypoints;

pub use compare::{plan_all, Comparison};
pub use error::PlanError;
pub use plan::{plan, Plan, PlanRequest, PlannerSettings, SpeedLimit, TimingMethod};

/// The usual imports.
pub mod prelude {
    pub use crate::compare::{plan_all, Comparison};
    pub use crate::constraints::{CriticalAcceleration, Envelope, EnvelopePoint, GridPoint, TensionBounds};
    pub use crate::error::PlanError;
    pub use crate::optimal::{ActiveLimit, Limit};
    pub use crate::path::{Arc, Line, Path, PathPoint, PathSpec, Spline, Waypoints};
    pub use crate::plan::{plan, Plan, PlanRequest, PlannerSettings, SpeedLimit, TimingMethod};
    pub use crate::profile::{Profile, SegmentedProfile, TableProfile};
    pub use crate::quintic::{Binding, Quintic};
    pub use crate::smooth::SmoothProfile;
    pub use crate::verify::{sample, verify, TrajectoryPoint, Verification};
}

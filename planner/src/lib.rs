//! # taut-planner
//!
//! Turns a path and limits into a timed trajectory whose cable tensions provably stay in
//! `[tension_min, tension_max]` (docs/model.md sections 3-4) and whose motor torques stay within
//! `motor_torque_max_nm`. A plan that breaks a bound is reported, never returned silently. This
//! crate never depends on the simulator.
//!
//! * [`path`], [`waypoints`], [`path_spec`]: lines, arcs, polylines with rest at each waypoint,
//!   C2 splines, with exact `x(s)`, `x'(s)`, `x''(s)`; a scenario's choice of path and its validation.
//! * [`pose_path`]: a path with an orientation profile for a rigid-body payload, `q(s)`, `q'(s)`,
//!   `q''(s)` in the pose coordinate `ds^2 = dx^2 + (rho dphi)^2`.
//! * [`settings`]: the request (path, speed limit, tension bounds, `[planner]` settings) and its
//!   validation.
//! * [`constraints`]: the model on a grid, `tau = a sdd + b sd^2 + d`, and the envelopes of eq. 7-8.
//! * Timings ([`TimingMethod`]): [`quintic`] (the paper's eq. 9-10, and the speed limit that
//!   minimises its time; [`quintic_rule`]: eq. 10, or the quintic checked against the envelope
//!   at every station, or against the dense verification); time-optimal by reachability analysis ([`toppra`]: generic linear
//!   constraints in `(sdd, sd^2)`, exact 2-D projections; [`optimal`]: the robot's tension,
//!   motor-torque, speed and acceleration rows, active limits, infeasibility diagnostics);
//!   [`smooth`]: the time-optimal profile averaged over a window (continuous acceleration, bounded
//!   jerk; by default the cables' natural period); [`rate_limited`]: minimum time with every
//!   cable's tension rate bounded, `|dT_i/dt| <= R` (third-order TOPP3-LP of the `copp` crate,
//!   exact closed-form motion in [`jerk_profile`], dense finite-difference check of the rate).
//!   The profiles themselves are in [`profile`].
//! * [`verify`]: dense verification (>= 10x the grid in time samples) by an independent evaluation
//!   of eq. 3-4 and of the pulley model ([`fastmodel`]), with the closed-form time scale that would
//!   make it pass; [`repair`] slows a failing timing down by it, [`violation`] describes what still
//!   fails.
//! * [`plan()`] ([`pipeline`]): all of it for one request, returning only verified [`Plan`]s
//!   (which the simulator tracks through `taut_robot::Reference`); [`waypoint_plan`] for polylines.
//! * [`body_plan`]: a rigid-body payload along a [`pose_path`]: the wrench zonotope's facets as
//!   TOPP-RA rows (time-optimal), the shortest quintic on them or the time-optimal profile
//!   smoothed over the body's natural period ([`body_smooth`]), verified densely by the exact
//!   tension distribution ([`body_verify`]); the drives' torque limits as rows and checks
//!   ([`body_drives`]); the tension-rate-limited timing on the third-order solver ([`body_rate`]).
//! * [`chain_plan`]: a payload on a passive chain along a [`pose_path`], the same timings on the
//!   chain's tension rows. What a body's and a chain's plans share is written once, generic over
//!   the payload: [`pose_plan`] (pieces, slowing down, refusals; [`pose_limits`]), `row_timing`
//!   (TOPP-RA and the quintic on a grid of rows), [`pose_verification`] (the dense sample loop),
//!   [`tension_rate`] (the rate-limited rows and check), [`drive_rows`] (the drives' torque rows).
//! * [`compare::plan_all`]: one request with all three timings.
//! * [`paper`]: the paper's reference requests T1 and T2 (docs/model.md section 6).

// Errors carry where, which cable and what would work (strings, points): large by design, and
// returned only on cold paths.
#![allow(clippy::result_large_err)]

pub mod actuation;
pub mod body_drives;
pub mod body_plan;
pub mod body_rate;
pub mod body_smooth;
mod body_timing;
pub mod body_verify;
pub mod chain_drives;
pub mod chain_plan;
pub mod chain_rate;
pub mod chain_rows;
pub mod chain_smooth;
mod chain_state;
pub mod chain_verify;
pub mod compare;
pub mod constraints;
mod cubic;
mod curvature;
pub mod drive_rows;
pub mod error;
pub mod fastmodel;
mod halfplanes;
pub mod jerk_profile;
pub mod optimal;
pub mod paper;
pub mod path;
pub mod path_spec;
pub mod pipeline;
pub mod plan;
pub mod pose_limits;
pub mod pose_path;
pub mod pose_plan;
mod pose_reference;
pub mod pose_verification;
pub mod profile;
pub mod quintic;
pub mod quintic_rows;
pub mod quintic_rule;
pub mod rate_limited;
mod rate_rows;
mod reference;
pub mod repair;
mod row_timing;
pub mod settings;
pub mod smooth;
pub mod tension_rate;
pub mod topp3;
pub mod toppra;
pub mod verify;
pub mod violation;
pub mod waypoint_plan;
pub mod waypoints;
pub mod widening;

pub use compare::{plan_all, Comparison};
pub use error::PlanError;
pub use pipeline::plan;
pub use plan::Plan;
pub use settings::{PlanRequest, PlannerSettings, SpeedLimit, TimingMethod};

/// The usual imports.
pub mod prelude {
    pub use crate::compare::{plan_all, Comparison};
    pub use crate::constraints::{CriticalAcceleration, Envelope, EnvelopePoint, GridPoint};
    pub use crate::error::PlanError;
    pub use crate::optimal::{ActiveLimit, Limit};
    pub use crate::paper::{t1_request, t2_request};
    pub use crate::path::{Arc, Line, Path, PathPoint};
    pub use crate::path_spec::PathSpec;
    pub use crate::pipeline::plan;
    pub use crate::plan::Plan;
    pub use crate::profile::{Profile, SegmentedProfile, SmoothProfile, TableProfile};
    pub use crate::quintic::{Binding, Quintic};
    pub use crate::quintic_rule::{QuinticRule, RuleBinding, Touched};
    pub use crate::settings::{PlanRequest, PlannerSettings, SpeedLimit, TimingMethod};
    pub use crate::verify::{sample, verify, TrajectoryPoint, Verification};
    pub use crate::waypoints::{Spline, Waypoints};
    pub use taut_robot::{FieldError, TensionBounds};
}

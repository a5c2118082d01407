//! Planner errors: each says where on the path, which cable and what would work.

use nalgebra::Vector2;
use taut_robot::{FieldError, RobotError};
use thiserror::Error;

/// Why no plan was returned.
#[derive(Debug, Error, Clone, PartialEq)]
pub enum PlanError {
    /// A setting or path value outside its valid range: `` `key` = value: reason ``.
    #[error(transparent)]
    Field(#[from] FieldError),
    /// A rigid body's plan ([`crate::body_plan`]).
    #[error(transparent)]
    Body(Box<BodyPlanError>),
    /// A plan of a payload on a passive chain ([`crate::chain_plan`]).
    #[error(transparent)]
    Chain(Box<ChainPlanError>),
    /// The robot model is undefined at a path point (unreachable, singular, parallel cables).
    #[error("path point at l = {l:.4} {unit}, ({x:.4}, {y:.4}) m: {source}", x = point.x, y = point.y)]
    Model {
        l: f64,
        unit: &'static str,
        point: Vector2<f64>,
        source: RobotError,
    },
    /// A path point where gravity alone cannot keep a cable within its tension bounds: a point
    /// where the payload rests (the path's ends), or any point for the quintic rule of eq. 9-10.
    #[error("path point at l = {l:.4} {unit}, ({x:.4}, {y:.4}) m is outside the static equilibrium workspace: {what}; {hint}{why}", x = point.x, y = point.y,
        what = sew_what(*cable, *tension_n, *min_n, *max_n, *facet),
        hint = sew_hint(*cable, *tension_n, *min_n, *max_n, *facet),
        why = if *interior { "; the quintic rule (eq. 9-10) needs every point of the path inside it, while timing = \"time-optimal\" can pass points outside it" } else { "" })]
    OutsideSew {
        l: f64,
        unit: &'static str,
        point: Vector2<f64>,
        cable: usize,
        /// The static tension of the cable (a facet row: the weight's component along the facet
        /// normal), N.
        tension_n: f64,
        /// Whether the row is a facet of the wrench zonotope (more cables than degrees of freedom).
        facet: bool,
        /// Whether the point lies inside the path (not where the payload rests).
        interior: bool,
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
    /// No timing exists, and where and why: the point, the cable or motor and bound, a way out.
    #[error("no feasible timing at l = {l:.4} {unit}, ({x:.4}, {y:.4}) m: {what}; {suggestion}", x = point.x, y = point.y)]
    NoTiming {
        l: f64,
        unit: &'static str,
        point: Vector2<f64>,
        what: String,
        suggestion: String,
    },
    /// The dense check found a tension rate beyond `tension_rate_max_n_per_s`.
    #[error("the timed plan breaks the tension rate bound: cable {cable} changes at {rate_n_per_s:.1} N/s at t = {time_s:.4} s (l = {l:.4}), limit {limit_n_per_s:.1} N/s (limits.tension_rate_max_n_per_s); {hint}")]
    RateViolation {
        cable: usize,
        rate_n_per_s: f64,
        limit_n_per_s: f64,
        time_s: f64,
        l: f64,
        hint: String,
    },
    /// The dense verification found the path speed beyond the speed limit.
    #[error("the timed plan breaks the speed limit: ld reaches {speed:.5} {unit}/s at t = {time_s:.4} s (l = {l:.4} {unit}), limit ld_lim = {limit} {unit}/s (speed_limit); {hint}")]
    SpeedViolation {
        speed: f64,
        limit: f64,
        unit: &'static str,
        time_s: f64,
        l: f64,
        hint: String,
    },
    /// The dense verification found motor torques beyond their limit.
    #[error("the timed plan breaks the motor torque limit: motor {motor} reaches {torque_nm:.4} N m at t = {time_s:.4} s (l = {l:.4}), limit +-{limit_nm} N m; {hint}")]
    TorqueViolation {
        motor: usize,
        torque_nm: f64,
        limit_nm: f64,
        time_s: f64,
        l: f64,
        hint: String,
    },
}

/// Why a body cannot be planned ([`crate::body_plan::plan_body`]).
#[derive(Debug, Clone, PartialEq, Error)]
pub enum BodyPlanError {
    #[error("the robot carries no rigid body (payload kind \"point\"): plan it with taut_planner::plan")]
    NotABody,
    /// [`crate::plan`] was given a robot whose payload is a rigid body.
    #[error("the robot carries a rigid body ([payload] kind = \"body\"), which has an orientation the point planner does not time: plan its pose path with taut_planner::body_plan::plan_body")]
    NotAPoint,
    #[error("grid_points = {0}: needs at least 3")]
    Grid(usize),
    #[error("{drives} drive(s) for {cables} cables: give one drive per cable, in cable order")]
    Drives { drives: usize, cables: usize },
    /// The rate-limited timing was asked for without a bound.
    #[error("the rate-limited timing of a body needs its tension rate bound: plan it with body_plan::plan_body_rate_limited")]
    RateNeeded,
    #[error("tension rate bound {rate_n_per_s} N/s on {grid_points} third-order grid points: needs a finite bound > 0 and at least 3 points")]
    RateSetting { rate_n_per_s: f64, grid_points: usize },
    /// The dense check found a tension rate beyond the bound after slowing down.
    #[error("the timed plan breaks the tension rate bound: a cable changes at {rate_n_per_s:.1} N/s near t = {time_s:.4} s, limit {limit_n_per_s:.1} N/s (limits.tension_rate_max_n_per_s); refine planner.rate_grid_points")]
    RateVerification {
        rate_n_per_s: f64,
        limit_n_per_s: f64,
        time_s: f64,
    },
    /// The dense verification found a motor torque beyond its limit.
    #[error("the dense verification fails{}: motor {motor} reaches {torque_nm:.4} N m at t = {time_s:.4} s (s = {s_m:.4} m), limit +-{limit_nm} N m (motor_torque_max_nm); refine planner.grid_points", if *.scaled { " after slowing down" } else { "" })]
    TorqueVerification {
        motor: usize,
        torque_nm: f64,
        limit_nm: f64,
        time_s: f64,
        s_m: f64,
        scaled: bool,
    },
    #[error("s = {s_m:.4} m: {what}")]
    NoTiming { s_m: f64, what: String },
    #[error("the dense verification fails{}: worst violation {worst_n:.3e} N at t = {time_s:.4} s (s = {s_m:.4} m){}", if *.scaled { " after slowing down" } else { "" }, model.as_ref().map(|m| format!("; {m}")).unwrap_or_default())]
    Verification {
        worst_n: f64,
        time_s: f64,
        s_m: f64,
        scaled: bool,
        model: Option<String>,
    },
}

/// Why a chain cannot be planned.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum ChainPlanError {
    #[error("{0}")]
    NotAChain(String),
    #[error("grid_points = {0}: needs at least 3")]
    Grid(usize),
    #[error("s = {s_m:.4} m, the payload at ({x_m:.4}, {y_m:.4}) m: {reason}")]
    Pose {
        s_m: f64,
        x_m: f64,
        y_m: f64,
        reason: String,
    },
    #[error("s = {s_m:.4} m: {what}")]
    NoTiming { s_m: f64, what: String },
    #[error("the dense verification fails{}: worst violation {worst_n:.3e} N at t = {time_s:.4} s (s = {s_m:.4} m){}", if *.scaled { " after slowing down" } else { "" }, model.as_ref().map(|m| format!("; {m}")).unwrap_or_default())]
    Verification {
        worst_n: f64,
        time_s: f64,
        s_m: f64,
        scaled: bool,
        model: Option<String>,
    },
    #[error("drives: {drives} given for {cables} cables (one per cable, in cable order)")]
    Drives { drives: usize, cables: usize },
    #[error("the dense verification fails{}: motor {motor} needs {torque_nm:.4} N m, beyond its limit motor_torque_max_nm = {limit_nm} N m, at t = {time_s:.4} s (s = {s_m:.4} m)", if *.scaled { " after slowing down" } else { "" })]
    TorqueVerification {
        motor: usize,
        torque_nm: f64,
        limit_nm: f64,
        time_s: f64,
        s_m: f64,
        scaled: bool,
    },
    #[error("the rate-limited timing needs a tension rate bound > 0 N/s (limits.tension_rate_max_n_per_s, got {rate_n_per_s}) and at least 3 third-order grid points (planner.rate_grid_points, got {grid_points})")]
    RateSetting { rate_n_per_s: f64, grid_points: usize },
    #[error("the rate-limited timing needs its tension rate bound: plan it with plan_chain_rate_limited")]
    RateNeeded,
    #[error("the dense check of the tension rates fails: {rate_n_per_s:.4} N/s against the bound {limit_n_per_s} N/s at t = {time_s:.4} s")]
    RateVerification {
        rate_n_per_s: f64,
        limit_n_per_s: f64,
        time_s: f64,
    },
}

/// Why a pose path's plan (a rigid body's, a chain's) was refused where every payload refuses
/// it alike: each payload's error says it in its own words (`From`).
#[derive(Debug, Clone, PartialEq)]
pub(crate) enum PoseFailure {
    Grid(usize),
    Drives {
        drives: usize,
        cables: usize,
    },
    RateNeeded,
    RateSetting {
        rate_n_per_s: f64,
        grid_points: usize,
    },
    TorqueVerification {
        motor: usize,
        torque_nm: f64,
        limit_nm: f64,
        time_s: f64,
        s_m: f64,
        scaled: bool,
    },
    Verification {
        worst_n: f64,
        time_s: f64,
        s_m: f64,
        scaled: bool,
        model: Option<String>,
    },
    RateVerification {
        rate_n_per_s: f64,
        limit_n_per_s: f64,
        time_s: f64,
    },
}

/// The payload's error of a [`PoseFailure`]: the variant of the same name and fields.
macro_rules! from_pose_failure {
    ($error:ident) => {
        impl From<PoseFailure> for $error {
            fn from(f: PoseFailure) -> Self {
                match f {
                    PoseFailure::Grid(n) => $error::Grid(n),
                    PoseFailure::Drives { drives, cables } => $error::Drives { drives, cables },
                    PoseFailure::RateNeeded => $error::RateNeeded,
                    PoseFailure::RateSetting {
                        rate_n_per_s,
                        grid_points,
                    } => $error::RateSetting {
                        rate_n_per_s,
                        grid_points,
                    },
                    PoseFailure::TorqueVerification {
                        motor,
                        torque_nm,
                        limit_nm,
                        time_s,
                        s_m,
                        scaled,
                    } => $error::TorqueVerification {
                        motor,
                        torque_nm,
                        limit_nm,
                        time_s,
                        s_m,
                        scaled,
                    },
                    PoseFailure::Verification {
                        worst_n,
                        time_s,
                        s_m,
                        scaled,
                        model,
                    } => $error::Verification {
                        worst_n,
                        time_s,
                        s_m,
                        scaled,
                        model,
                    },
                    PoseFailure::RateVerification {
                        rate_n_per_s,
                        limit_n_per_s,
                        time_s,
                    } => $error::RateVerification {
                        rate_n_per_s,
                        limit_n_per_s,
                        time_s,
                    },
                }
            }
        }
    };
}

from_pose_failure!(BodyPlanError);
from_pose_failure!(ChainPlanError);

/// What fails at a point outside the static equilibrium workspace.
fn sew_what(cable: usize, d: f64, min_n: f64, max_n: f64, facet: bool) -> String {
    if facet {
        format!(
            "at rest the weight leaves the wrench facet of cable {cable} ({d:.3} N outside [{min_n:.3}, {max_n:.3}] N): \
             no tensions within the bounds hold it"
        )
    } else {
        format!("static tension of cable {cable} is {d:.3} N, outside [{min_n}, {max_n}] N")
    }
}

/// The nearest change that would put a point with static tension `d` back inside the bounds.
fn sew_hint(cable: usize, d: f64, min_n: f64, max_n: f64, facet: bool) -> String {
    if facet {
        "move the path into the static equilibrium workspace (see `taut sew`), or widen the tension bounds"
            .to_string()
    } else if !d.is_finite() {
        "the model is undefined there; move the path".to_string()
    } else if d >= max_n {
        format!("raise tension_max_n above {d:.3} N or move the path where cable {cable} carries less")
    } else if min_n > 0.0 && d > 0.0 {
        format!("lower tension_min_n below {d:.3} N or move the path into the static equilibrium workspace")
    } else {
        format!(
            "gravity alone cannot keep cable {cable} taut there; move the path into the static equilibrium \
             workspace (see `taut sew`)"
        )
    }
}

impl PlanError {
    /// The same error with every path coordinate moved by `dl` (a piece of a longer path).
    pub fn shifted(mut self, dl: f64) -> PlanError {
        match &mut self {
            PlanError::Model { l, .. }
            | PlanError::OutsideSew { l, .. }
            | PlanError::SpeedLimit { l, .. }
            | PlanError::Violation { l, .. }
            | PlanError::TorqueViolation { l, .. }
            | PlanError::RateViolation { l, .. }
            | PlanError::SpeedViolation { l, .. }
            | PlanError::NoTiming { l, .. } => *l += dl,
            PlanError::Field(_) | PlanError::Infeasible { .. } | PlanError::Body(_) | PlanError::Chain(_) => {
            }
        }
        self
    }
}

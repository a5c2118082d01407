//! Robots whose payload rides on a passive `[chain]`: the scenario's pose path and limits for the
//! chain planner ([`taut_planner::chain_plan`]; the plans: [`crate::chain_planning`]), and the
//! refusal of a chain by the point payload's and the free body's planners.

use crate::scenario_body::{check_planner, pose_request, BodyRequest};
use crate::scenario_file::ScenarioFile;
use taut_planner::chain_plan::ChainTiming;
use taut_planner::path_spec::PathSpec;
use taut_planner::pose_path::Orientation;
use taut_planner::prelude::*;
use taut_robot::chain::ChainPayload;
use taut_robot::field::FieldError;
use taut_robot::Robot;

/// Why the point payload's and the free body's planners refuse a robot on a passive chain (after
/// the robot's name and chain).
pub const CHAIN_OWN_PLANNER: &str =
    "the point payload's and the free body's planners do not take it: every command plans a chain with \
    the chain's own planner (taut_planner::chain_plan)";

/// Refuse a robot on a passive chain, on `key` with `value` (a flag, a file).
pub fn refuse_chain(robot: &Robot, key: &str, value: &str) -> Result<(), FieldError> {
    match &robot.params.chain {
        None => Ok(()),
        Some(c) => Err(FieldError::new(
            key,
            value,
            format!(
                "its payload rides on a passive [chain] ({} links, {}): {CHAIN_OWN_PLANNER}",
                c.link_count(),
                taut_robot::params::joint_word(c)
            ),
        )),
    }
}

/// The timing of a chain's plan: quintic, time-optimal, smooth or rate-limited.
pub fn chain_timing(t: TimingMethod) -> ChainTiming {
    match t {
        TimingMethod::Quintic => ChainTiming::Quintic,
        TimingMethod::TimeOptimal => ChainTiming::TimeOptimal,
        TimingMethod::Smooth => ChainTiming::Smooth,
        TimingMethod::RateLimited => ChainTiming::RateLimited,
    }
}

/// The chain's pose path (the payload's: `(x, y)` of a point, with the orientation of a body) and
/// its request, checked; the position path for [`PlanRequest`].
pub fn chain_request(spec: &ScenarioFile, robot: &Robot) -> Result<(PathSpec, BodyRequest), FieldError> {
    let chain = robot
        .params
        .chain
        .as_ref()
        .ok_or_else(|| FieldError::new("robot", "(no chain)", "has no passive [chain]"))?;
    // a point at the chain's end has no orientation to give a path; a body's radius of gyration
    // weighs its rotation in the path coordinate
    // a body welded to one or two links takes the orientation its joints give it: no key sets it
    let fixed = match robot.chain() {
        Some(Ok(c)) => c.no_orientation_reason().filter(|_| c.task_dim() == 2),
        _ => None,
    };
    let rho = match &chain.payload {
        ChainPayload::PivotPoint { .. } => {
            crate::scenario_body::check_point(&spec.path)?;
            1.0
        }
        ChainPayload::Welded { .. } if fixed.is_some() => {
            if let (Some(k), Some(why)) = (crate::scenario_body::orientation_keys(&spec.path).first(), &fixed)
            {
                return Err(FieldError::new(
                    format!("path.{k}"),
                    "(set)",
                    format!("{why}; remove the key"),
                ));
            }
            1.0
        }
        ChainPayload::PivotBody(b) | ChainPayload::Welded { body: b, .. } => {
            (b.inertia_kgm2 / b.mass_kg).sqrt()
        }
    };
    check_planner(&spec.planner, &spec.limits, "a chain")?;
    let (path, mut req) = pose_request(spec, rho)?;
    if matches!(chain.payload, ChainPayload::PivotPoint { .. }) || fixed.is_some() {
        // a placeholder the planner does not read: the chain's task has no orientation
        req.orientation = Orientation::Constant { phi_rad: 0.0 };
    }
    Ok((path, req))
}

//! Robots whose payload rides on a passive `[chain]`: the scenario's pose path and limits for the
//! chain planner ([`taut_planner::chain_plan`]), its plan, and the command that does not take a
//! chain yet (identify).

use crate::scenario::{Scenario, ScenarioError, ScenarioFile};
use crate::scenario_body::{check_planner, pose_request, BodyRequest};
use taut_planner::chain_plan::{plan_chain, ChainPlan, ChainTiming};
use taut_planner::path_spec::PathSpec;
use taut_planner::pose_path::Orientation;
use taut_planner::prelude::*;
use taut_robot::chain::ChainPayload;
use taut_robot::field::FieldError;
use taut_robot::Robot;

/// Why a command refuses a robot on a passive chain (after the robot's name and chain).
pub const CHAIN_NOT_YET: &str =
    "`taut plan`, `taut run`, `taut check`, `taut compare`, `taut sweep`, `taut robust`, `taut sew` and \
    `taut init scenario` take it; identify does not take a chain yet";

/// Refuse a robot on a passive chain, on `key` with `value` (a flag, a file).
pub fn refuse_chain(robot: &Robot, key: &str, value: &str) -> Result<(), FieldError> {
    match &robot.params.chain {
        None => Ok(()),
        Some(c) => Err(FieldError::new(
            key,
            value,
            format!(
                "its payload rides on a passive [chain] ({} links, {}): {CHAIN_NOT_YET}",
                c.link_count(),
                taut_robot::params::joint_word(c)
            ),
        )),
    }
}

impl Scenario {
    /// Refuse a scenario whose robot rides on a passive chain (the commands that do not take one).
    pub fn refuse_chain(&self) -> Result<(), ScenarioError> {
        refuse_chain(&self.robot, "robot", &format!("\"{}\"", self.spec.robot)).map_err(|field| {
            ScenarioError::Field {
                file: self.file.clone(),
                field,
            }
        })
    }

    /// Plan the chain's pose path with the scenario's timing and verify it
    /// ([`taut_planner::chain_plan::plan_chain`]).
    pub fn plan_chain(&self) -> Result<ChainPlan, ScenarioError> {
        let field = |field: FieldError| ScenarioError::Field {
            file: self.file.clone(),
            field,
        };
        let c = self.chain.as_ref().ok_or_else(|| {
            field(FieldError::new(
                "robot",
                format!("\"{}\"", self.spec.robot),
                "has no passive [chain]",
            ))
        })?;
        let timing = chain_timing(self.request.settings.timing).map_err(field)?;
        plan_chain(&self.robot, &c.path, timing, &c.limits, c.dense_factor).map_err(|e| ScenarioError::Plan {
            file: self.file.clone(),
            source: Box::new(PlanError::Chain(Box::new(e))),
        })
    }
}

/// The timing of a chain's plan: quintic, time-optimal or smooth.
pub fn chain_timing(t: TimingMethod) -> Result<ChainTiming, FieldError> {
    match t {
        TimingMethod::Quintic => Ok(ChainTiming::Quintic),
        TimingMethod::TimeOptimal => Ok(ChainTiming::TimeOptimal),
        TimingMethod::Smooth => Ok(ChainTiming::Smooth),
        other => Err(FieldError::new(
            "planner.timing",
            format!("\"{other}\""),
            "a chain is timed \"quintic\", \"time-optimal\" or \"smooth\" (on its tension rows); the \
             rate-limited timing is built for a point payload and a rigid body, not computed for a chain",
        )),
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
    let rho = match &chain.payload {
        ChainPayload::PivotPoint { .. } => {
            crate::scenario_body::check_point(&spec.path)?;
            1.0
        }
        ChainPayload::PivotBody(b) | ChainPayload::Welded { body: b, .. } => {
            (b.inertia_kgm2 / b.mass_kg).sqrt()
        }
    };
    check_planner(&spec.planner, &spec.limits, "a chain")?;
    chain_timing(spec.planner.timing)?;
    let (path, mut req) = pose_request(spec, rho)?;
    if matches!(chain.payload, ChainPayload::PivotPoint { .. }) {
        req.orientation = Orientation::Constant { phi_rad: 0.0 };
    }
    Ok((path, req))
}

//! Robots whose payload rides on a passive `[chain]`: the scenario's pose path and limits for the
//! chain planner ([`taut_planner::chain_plan`]), its plan, and the refusal of a chain by the point
//! payload's and the free body's planners.

use crate::scenario::{Scenario, ScenarioError, ScenarioFile};
use crate::scenario_body::{check_planner, pose_request, BodyRequest};
use taut_planner::actuation::Drive;
use taut_planner::body_plan::BodyRate;
use taut_planner::chain_plan::{plan_chain_rate_limited, plan_chain_with, ChainPlan, ChainTiming};
use taut_planner::path_spec::PathSpec;
use taut_planner::pose_path::Orientation;
use taut_planner::prelude::*;
use taut_planner::settings::TensionRateLimit;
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

    /// Plan the chain's pose path with the scenario's timing and verify it, the drives' torque
    /// limits included unless `planner.motor_torque_limits = false`
    /// ([`taut_planner::chain_plan::plan_chain_with`], the rate-limited timing
    /// [`taut_planner::chain_plan::plan_chain_rate_limited`] with the scenario's
    /// `limits.tension_rate_max_n_per_s`).
    pub fn plan_chain(&self) -> Result<ChainPlan, ScenarioError> {
        self.plan_chain_timing(chain_timing(self.request.settings.timing))
    }

    /// [`Scenario::plan_chain`] with `timing` in place of the scenario's.
    pub fn plan_chain_timing(&self, timing: ChainTiming) -> Result<ChainPlan, ScenarioError> {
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
        let drives = c.motor_torque_limits.then(|| Drive::of(&self.robot));
        let planned = if timing == ChainTiming::RateLimited {
            let rate = self.chain_rate(c).map_err(field)?;
            plan_chain_rate_limited(
                &self.robot,
                &c.path,
                &c.limits,
                c.dense_factor,
                drives.as_deref(),
                &rate,
            )
        } else {
            plan_chain_with(
                &self.robot,
                &c.path,
                timing,
                &c.limits,
                c.dense_factor,
                drives.as_deref(),
            )
        };
        planned.map_err(|e| ScenarioError::Plan {
            file: self.file.clone(),
            source: Box::new(PlanError::Chain(Box::new(e))),
        })
    }

    /// The tension rate bound of a chain's rate-limited timing: `limits.tension_rate_max_n_per_s`
    /// (`"auto"` or unset: the tension span per longest natural period of the chain on its
    /// cables), on `planner.rate_grid_points` (default `min(grid_points, 200)`).
    fn chain_rate(&self, c: &BodyRequest) -> Result<BodyRate, FieldError> {
        let s = &self.request.settings;
        let bounds = (self.robot.params.limits.min_n(), self.robot.params.limits.max_n());
        let rate = match s.tension_rate_max_n_per_s {
            Some(TensionRateLimit::Value(v)) => Some(v),
            _ => taut_planner::chain_plan::chain_of(&self.robot)
                .ok()
                .and_then(|chain| {
                    taut_planner::chain_rate::chain_auto_rate(
                        &chain,
                        &self.robot.params.cables,
                        &c.path,
                        bounds,
                    )
                }),
        };
        let rate_n_per_s = rate.ok_or_else(|| {
            FieldError::new(
                "limits.tension_rate_max_n_per_s",
                "\"auto\"",
                "the chain's natural period on its cables is undefined on this path; give a number of N/s",
            )
        })?;
        Ok(BodyRate {
            rate_n_per_s,
            grid_points: s.rate_grid_points.unwrap_or(
                s.grid_points
                    .min(taut_planner::rate_limited::DEFAULT_RATE_GRID_POINTS),
            ),
        })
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
    let (path, mut req) = pose_request(spec, rho)?;
    if matches!(chain.payload, ChainPayload::PivotPoint { .. }) {
        req.orientation = Orientation::Constant { phi_rad: 0.0 };
    }
    Ok((path, req))
}

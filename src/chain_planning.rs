//! The plans of a scenario whose robot rides on a passive `[chain]`: its pose path and limits
//! ([`crate::scenario_chain`]) timed by the chain planner ([`taut_planner::chain_plan`]).

use crate::scenario::{Scenario, ScenarioError};
use crate::scenario_body::BodyRequest;
use crate::scenario_chain::chain_timing;
use taut_planner::actuation::Drive;
use taut_planner::body_plan::BodyRate;
use taut_planner::chain_plan::{plan_chain_rate_limited, plan_chain_with, ChainPlan, ChainTiming};
use taut_planner::prelude::*;
use taut_planner::settings::TensionRateLimit;
use taut_robot::field::FieldError;

impl Scenario {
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

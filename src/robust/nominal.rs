//! The nominal plan of a study: a point payload's ([`Plan`]) or a rigid body's ([`BodyPlan`]),
//! planned once on the nominal model and simulated on every sampled plant.

use crate::scenario::{Scenario, ScenarioError};
use crate::summary::RunSummary;
use taut_planner::body_plan::BodyPlan;
use taut_planner::Plan;
use taut_sim::Recorder;
use taut_telemetry::{RerunRecorder, Sink, TelemetryError};

/// The plan every sample of a study follows.
#[derive(Debug, Clone)]
pub enum Nominal {
    Point(Box<Plan>),
    Body(Box<BodyPlan>),
}

impl Nominal {
    /// The plan of `sc` (its payload's planner and timing).
    pub fn of(sc: &Scenario) -> Result<Nominal, ScenarioError> {
        Ok(match sc.body {
            None => Nominal::Point(Box::new(sc.plan()?)),
            Some(_) => Nominal::Body(Box::new(sc.plan_body()?)),
        })
    }

    /// The plan's duration, s.
    pub fn tf_s(&self) -> f64 {
        match self {
            Nominal::Point(p) => p.tf_s,
            Nominal::Body(p) => p.duration_s,
        }
    }

    /// Simulate the plan on the plant of `sc` (world and encoders from `sc.plant`), controlled
    /// with its nominal model `sc.robot`, and judge it by the scenario's checks.
    pub fn simulate(&self, sc: &Scenario, recorder: &mut dyn Recorder) -> Result<RunSummary, ScenarioError> {
        match self {
            Nominal::Point(plan) => {
                let result = taut_sim::simulate_plant(&sc.plant, &sc.robot, plan.as_ref(), &sc.run, recorder)
                    .map_err(|e| sc.sim_error(e))?;
                Ok(RunSummary::new(plan, &result, sc.run.sim().dt_s, &sc.spec.checks))
            }
            Nominal::Body(plan) => crate::run_body::simulate_body(sc, plan, recorder),
        }
    }

    /// A Rerun recorder of a run of this plan on the plant of `sc`.
    pub fn recorder(&self, sink: Sink, sc: &Scenario) -> Result<RerunRecorder, TelemetryError> {
        match self {
            Nominal::Point(p) => RerunRecorder::new(sink, &sc.spec.name, &sc.plant, p),
            Nominal::Body(p) => RerunRecorder::new_body(sink, &sc.spec.name, &sc.plant, p),
        }
    }
}

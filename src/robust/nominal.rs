//! The nominal plan of a study: a point payload's ([`Plan`]), a rigid body's ([`BodyPlan`]) or a
//! chain's ([`ChainPlan`]), planned once on the nominal model and simulated on every sampled plant.

use crate::scenario::{Scenario, ScenarioError};
use crate::summary::RunSummary;
use taut_planner::body_plan::BodyPlan;
use taut_planner::chain_plan::ChainPlan;
use taut_planner::Plan;
use taut_sim::Recorder;
use taut_telemetry::{RerunRecorder, Sink, TelemetryError};

/// The plan every sample of a study follows.
#[derive(Debug, Clone)]
pub enum Nominal {
    Point(Box<Plan>),
    Body(Box<BodyPlan>),
    Chain(Box<ChainPlan>),
}

impl Nominal {
    /// The plan of `sc` (its payload's planner and timing).
    pub fn of(sc: &Scenario) -> Result<Nominal, ScenarioError> {
        Ok(match (&sc.chain, &sc.body) {
            (Some(_), _) => Nominal::Chain(Box::new(sc.plan_chain()?)),
            (None, None) => Nominal::Point(Box::new(sc.plan()?)),
            (None, Some(_)) => Nominal::Body(Box::new(sc.plan_body()?)),
        })
    }

    /// A Rerun recorder of a run of this plan on the plant of `sc`.
    pub fn recorder(&self, sink: Sink, sc: &Scenario) -> anyhow::Result<RerunRecorder> {
        let r: Result<RerunRecorder, TelemetryError> = match self {
            Nominal::Point(p) => RerunRecorder::new(sink, &sc.spec.name, &sc.plant, p),
            Nominal::Body(p) => RerunRecorder::new_body(sink, &sc.spec.name, &sc.plant, p),
            Nominal::Chain(p) => RerunRecorder::new_chain(sink, &sc.spec.name, &sc.plant, p),
        };
        Ok(r?)
    }
}

/// What a study simulates on every sampled plant: a point payload's [`Plan`] or a [`Nominal`].
pub trait NominalPlan: Sync {
    /// The plan's duration, s.
    fn tf_s(&self) -> f64;

    /// Simulate the plan on the plant of `sc` (world and encoders from `sc.plant`), controlled
    /// with its nominal model `sc.robot`, and judge it by the scenario's checks.
    fn simulate(&self, sc: &Scenario, recorder: &mut dyn Recorder) -> Result<RunSummary, ScenarioError>;
}

impl NominalPlan for Plan {
    fn tf_s(&self) -> f64 {
        self.tf_s
    }

    fn simulate(&self, sc: &Scenario, recorder: &mut dyn Recorder) -> Result<RunSummary, ScenarioError> {
        let result = taut_sim::simulate_plant(&sc.plant, &sc.robot, self, &sc.run, recorder)
            .map_err(|e| sc.sim_error(e))?;
        Ok(RunSummary::new(self, &result, sc.run.sim().dt_s, &sc.spec.checks))
    }
}

impl NominalPlan for Nominal {
    fn tf_s(&self) -> f64 {
        match self {
            Nominal::Point(p) => p.tf_s,
            Nominal::Body(p) => p.duration_s,
            Nominal::Chain(p) => p.duration_s,
        }
    }

    fn simulate(&self, sc: &Scenario, recorder: &mut dyn Recorder) -> Result<RunSummary, ScenarioError> {
        match self {
            Nominal::Point(plan) => plan.as_ref().simulate(sc, recorder),
            Nominal::Body(plan) => crate::run_body::simulate_body(sc, plan, recorder),
            Nominal::Chain(plan) => crate::run_chain::simulate_chain(sc, plan, recorder),
        }
    }
}

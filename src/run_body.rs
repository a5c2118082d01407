//! `taut run` of a rigid body: the body's plan ([`crate::Scenario::plan_body`]) simulated with the
//! pose-space controller, judged by the scenario's checks like a point's run.

use crate::report_body::{even_times, samples, BodyPlanSummary};
use crate::scenario::{Scenario, ScenarioError};
use crate::summary::{PlanFacts, RunJson, RunSummary};
use taut_planner::body_plan::BodyPlan;
use taut_sim::{simulate_plant, Recorder};

/// A rigid body's plan and what its simulated run gave.
#[derive(Debug, Clone)]
pub struct BodyOutcome {
    pub plan: BodyPlan,
    pub summary: RunSummary,
}

/// Plan and simulate the rigid body of `sc`, reporting every tick to `recorder`.
pub fn run_body(sc: &Scenario, recorder: &mut dyn Recorder) -> Result<BodyOutcome, ScenarioError> {
    let plan = sc.plan_body()?;
    run_body_plan(sc, plan, recorder)
}

/// Simulate an existing body plan of `sc` (the world from the scenario's plant, the controller
/// from its robot) and judge it by the scenario's checks.
pub fn run_body_plan(
    sc: &Scenario,
    plan: BodyPlan,
    recorder: &mut dyn Recorder,
) -> Result<BodyOutcome, ScenarioError> {
    let summary = simulate_body(sc, &plan, recorder)?;
    Ok(BodyOutcome { plan, summary })
}

/// Simulate the body plan `plan` on the scenario's plant (world and encoders from `sc.plant`),
/// controlled with its model `sc.robot`, and judge it by the scenario's checks.
pub fn simulate_body(
    sc: &Scenario,
    plan: &BodyPlan,
    recorder: &mut dyn Recorder,
) -> Result<RunSummary, ScenarioError> {
    let result =
        simulate_plant(&sc.plant, &sc.robot, plan, &sc.run, recorder).map_err(|e| sc.sim_error(e))?;
    let facts = plan_facts(sc, plan)?;
    Ok(RunSummary::of(facts, &result, sc.run.sim().dt_s, &sc.spec.checks))
}

/// Plan and simulate `sc`, whichever its payload (a point's plan, a rigid body's or a chain's),
/// reporting every tick to `recorder`: the run's summary.
pub fn run_any(sc: &Scenario, recorder: &mut dyn Recorder) -> Result<RunSummary, ScenarioError> {
    match (&sc.chain, &sc.body) {
        (Some(_), _) => crate::run_chain::run_chain(sc, recorder).map(|o| o.summary),
        (None, None) => crate::run::run_scenario(sc, recorder).map(|o| o.summary),
        (None, Some(_)) => run_body(sc, recorder).map(|o| o.summary),
    }
}

/// The timing, binding limit and planned tensions of a body plan, as the run summary names them.
fn plan_facts(sc: &Scenario, plan: &BodyPlan) -> Result<PlanFacts, ScenarioError> {
    let Some(b) = &sc.body else {
        return Err(not_a_body(sc));
    };
    let ends = samples(&sc.robot, b, plan, even_times(plan, 2));
    let s = BodyPlanSummary::new(&sc.spec.name, b, sc.request.path.kind(), plan, &ends);
    Ok(PlanFacts {
        tf_s: plan.duration_s,
        timing: s.timing,
        binding: s.binding.to_string(),
        tension_min_n: plan.verification.tension_min_n.clone(),
        tension_max_n: plan.verification.tension_max_n.clone(),
    })
}

fn not_a_body(sc: &Scenario) -> ScenarioError {
    ScenarioError::Field {
        file: sc.file.clone(),
        field: taut_robot::FieldError::new(
            "robot",
            format!("\"{}\"", sc.spec.robot),
            "its payload is a point: run it with the point planner",
        ),
    }
}

impl BodyOutcome {
    /// The `taut run --json` object (the keys of a point's run; the orientation errors filled).
    pub fn json<'a>(&'a self, sc: &'a Scenario) -> RunJson<'a> {
        RunJson {
            scenario: &sc.spec.name,
            run: &self.summary,
        }
    }

    /// The readable report of `taut run`.
    pub fn text(&self, sc: &Scenario) -> String {
        crate::run::run_text(sc, &self.summary, self.plan.verification.ok)
    }
}

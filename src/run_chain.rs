//! `taut run` of a payload on a passive chain: the chain's plan ([`crate::Scenario::plan_chain`])
//! simulated with the joint-space controller (the plan is its reference: the planned payload
//! pose), judged by the scenario's checks like a point's run.

use crate::scenario::{Scenario, ScenarioError};
use crate::summary::{PlanFacts, RunJson, RunSummary};
use taut_planner::chain_plan::{ChainPlan, ChainTiming};
use taut_sim::{simulate_plant, Recorder};

/// A chain's plan and what its simulated run gave.
#[derive(Debug, Clone)]
pub struct ChainOutcome {
    pub plan: ChainPlan,
    pub summary: RunSummary,
}

/// Plan and simulate the chain of `sc`, reporting every tick to `recorder`.
pub fn run_chain(sc: &Scenario, recorder: &mut dyn Recorder) -> Result<ChainOutcome, ScenarioError> {
    let plan = sc.plan_chain()?;
    run_chain_plan(sc, plan, recorder)
}

/// Simulate an existing chain plan of `sc` (the world from the scenario's plant, the controller
/// from its robot) and judge it by the scenario's checks.
pub fn run_chain_plan(
    sc: &Scenario,
    plan: ChainPlan,
    recorder: &mut dyn Recorder,
) -> Result<ChainOutcome, ScenarioError> {
    let summary = simulate_chain(sc, &plan, recorder)?;
    Ok(ChainOutcome { plan, summary })
}

/// Simulate the chain plan `plan` on the scenario's plant (world and encoders from `sc.plant`),
/// controlled with its model `sc.robot`, and judge it by the scenario's checks.
pub fn simulate_chain(
    sc: &Scenario,
    plan: &ChainPlan,
    recorder: &mut dyn Recorder,
) -> Result<RunSummary, ScenarioError> {
    let result =
        simulate_plant(&sc.plant, &sc.robot, plan, &sc.run, recorder).map_err(|e| sc.sim_error(e))?;
    let v = &plan.verification;
    let facts = PlanFacts {
        tf_s: plan.duration_s,
        timing: timing_word(plan.timing).to_string(),
        binding: binding_text(plan),
        tension_min_n: v.tension_min_n.clone(),
        tension_max_n: v.tension_max_n.clone(),
    };
    Ok(RunSummary::of(facts, &result, sc.run.sim().dt_s, &sc.spec.checks))
}

/// A chain timing's name, as `planner.timing` spells it.
pub fn timing_word(t: ChainTiming) -> &'static str {
    match t {
        ChainTiming::TimeOptimal => "time-optimal",
        ChainTiming::Quintic => "quintic",
        ChainTiming::Smooth => "smooth",
        ChainTiming::RateLimited => "rate-limited",
    }
}

/// The limits that bind the plan, in order (1-based cables).
pub fn binding_text(plan: &ChainPlan) -> String {
    use taut_planner::chain_plan::ChainLimit;
    let mut out: Vec<String> = Vec::new();
    for b in &plan.binding {
        let side = |upper: bool| if upper { "max" } else { "min" };
        let name = match &b.limit {
            ChainLimit::Cable { cable, upper } => format!("tension{} {}", cable + 1, side(*upper)),
            ChainLimit::Facet { cables, upper } => format!(
                "facet ({}) {}",
                cables
                    .iter()
                    .map(|c| (c + 1).to_string())
                    .collect::<Vec<_>>()
                    .join(", "),
                side(*upper)
            ),
            ChainLimit::Speed => "speed".to_string(),
            ChainLimit::Acceleration => "acceleration".to_string(),
            ChainLimit::Torque { motor, upper } => format!("torque{} {}", motor + 1, side(*upper)),
            ChainLimit::TensionRate => "tension rate".to_string(),
        };
        if out.last() != Some(&name) {
            out.push(name);
        }
    }
    if out.is_empty() {
        "none".to_string()
    } else {
        out.join(", ")
    }
}

impl ChainOutcome {
    /// The `taut run --json` object (the keys of a point's run; the joint error, and a body's
    /// orientation errors, filled).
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

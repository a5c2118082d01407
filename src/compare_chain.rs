//! `taut compare` of a payload on a passive chain: the chain planner's timings (quintic,
//! time-optimal, smooth) planned on the chain's tension rows (and its drives' torque rows, unless
//! `planner.motor_torque_limits = false`) with the scenario's limits, each simulated with the
//! joint-space controller and judged by the scenario's checks, side by side. As for a rigid body
//! the rate-limited timing (which needs the scenario's tension rate bound, `taut plan` with
//! `planner.timing = "rate-limited"`) is not compared: a column without a plan, its reason in the
//! column's `error`.

use crate::compare_table::{
    angle_error_line, cells, orientation_error_line, render, sim_lines, tension_lines, timing_lines,
    verified_line, PlanColumn, TimingRow,
};
use crate::report_chain::{even_times, samples, ChainPlanSummary};
use crate::run_chain::run_chain_plan;
use crate::scenario::{Scenario, ScenarioError};
use crate::scenario_chain::chain_timing;
use rayon::prelude::*;
use taut_planner::chain_plan::ChainTiming;
use taut_planner::TimingMethod;

/// Every timing, in the order of the columns (those a chain lacks are listed with the reason).
const TIMINGS: [TimingMethod; 4] = [
    TimingMethod::Quintic,
    TimingMethod::TimeOptimal,
    TimingMethod::Smooth,
    TimingMethod::RateLimited,
];

/// Why the rate-limited column has no plan.
const RATE_NOT_COMPARED: &str = "compare plans a chain's quintic, time-optimal and smooth timings, as a rigid \
    body's; the rate-limited timing needs the scenario's tension rate bound: `taut plan` with planner.timing = \
    \"rate-limited\" (limits.tension_rate_max_n_per_s, a number of N/s or \"auto\")";

/// Dense samples of a plan for its peaks (the verification's count, at most this).
const PEAK_SAMPLES: usize = 20_000;

/// Plan the chain of `sc` with each of its timings and simulate each plan; a timing the chain
/// planner lacks is a row with its reason (no rows without a chain).
pub fn compare(sc: &Scenario) -> Vec<TimingRow> {
    let Some(c) = &sc.chain else {
        return Vec::new();
    };
    let chain = match taut_planner::chain_plan::chain_of(&sc.robot) {
        Ok(chain) => chain,
        Err(e) => {
            let e = e.to_string();
            return TIMINGS
                .iter()
                .map(|t| TimingRow {
                    timing: t.to_string(),
                    quintic_rule: None,
                    plan: None,
                    run: None,
                    error: Some(e.clone()),
                })
                .collect();
        }
    };
    let (lo, hi) = (sc.robot.params.limits.min_n(), sc.robot.params.limits.max_n());
    TIMINGS
        .par_iter()
        .map(|&t| {
            let row = |plan, run, error| TimingRow {
                timing: t.to_string(),
                quintic_rule: None,
                plan,
                run,
                error,
            };
            let timing = chain_timing(t);
            if timing == ChainTiming::RateLimited {
                return row(None, None, Some(format!("not planned: {RATE_NOT_COMPARED}")));
            }
            let plan = match sc.plan_chain_timing(timing) {
                Ok(p) => p,
                Err(ScenarioError::Plan { source, .. }) => return row(None, None, Some(source.to_string())),
                Err(e) => return row(None, None, Some(e.to_string())),
            };
            let n = plan.verification.samples.clamp(2, PEAK_SAMPLES);
            let column = match samples(&chain, &plan, even_times(&plan, n), lo, hi) {
                Ok(dense) => {
                    let summary = ChainPlanSummary::new(
                        &sc.spec.name,
                        &chain,
                        c,
                        sc.request.path.kind(),
                        &plan,
                        &dense,
                    );
                    Some(PlanColumn::Chain(Box::new(summary)))
                }
                Err(e) => return row(None, None, Some(e)),
            };
            match run_chain_plan(sc, plan, &mut taut_sim::NullRecorder) {
                Ok(o) => row(column, Some(o.summary), None),
                Err(e) => row(column, None, Some(e.to_string())),
            }
        })
        .collect()
}

/// The chain's plan of a column, if it has one.
fn chain(r: &TimingRow) -> Option<&ChainPlanSummary> {
    match &r.plan {
        Some(PlanColumn::Chain(p)) => Some(p),
        _ => None,
    }
}

/// The side-by-side table of a chain's timings.
pub fn table(sc: &Scenario, rows: &[TimingRow]) -> String {
    let mut s = format!("scenario {} (payload on a passive chain)\n", sc.spec.name);
    let plan = |f: &dyn Fn(&ChainPlanSummary) -> String| cells(rows, &|r| chain(r).map(f));
    let mut lines = timing_lines(rows, "path speed", "path accel", "m");
    lines.extend([
        verified_line(rows),
        (
            "peak tension rate [N/s]".into(),
            plan(&|p| {
                let r = p
                    .chain
                    .peak_tension_rate_n_per_s
                    .iter()
                    .fold(0.0f64, |a, b| a.max(*b));
                format!("{r:.1}")
            }),
        ),
        (
            "peak motor torque [% of limit]".into(),
            plan(&|p| {
                let c = &p.chain;
                if c.torque_limit_nm.is_empty() {
                    "not checked".to_string()
                } else {
                    let r = c
                        .torque_abs_max_nm
                        .iter()
                        .zip(&c.torque_limit_nm)
                        .map(|(u, l)| u / l)
                        .fold(0.0, f64::max);
                    format!("{:.1}", 100.0 * r)
                }
            }),
        ),
    ]);
    let f = sc.robot.params.chain.as_ref().map_or(0, |c| c.freedom());
    for k in 0..f {
        lines.push((
            format!("peak q{} rate [rad/s]", k + 1),
            plan(&|p| format!("{:.4}", p.chain.peak_joint_rate_radps[k])),
        ));
    }
    lines.extend(tension_lines(rows, sc.robot.cable_count()));
    let mut sim = sim_lines(rows);
    sim.insert(
        2,
        angle_error_line(rows, "sim max joint error [mrad]", |o| o.joint_error_max_rad),
    );
    if sc.robot.params.payload.body.is_some() {
        sim.insert(3, orientation_error_line(rows));
    }
    lines.extend(sim);
    render(&mut s, &lines, rows);
    s
}

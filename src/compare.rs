//! `taut compare`: the three timings of one scenario side by side, planned and simulated.

use crate::compare_table::{cells, render, sim_lines, tension_lines, timing_lines};
use crate::report::PlanSummary;
use crate::run::run_plan;
use crate::scenario::Scenario;
use rayon::prelude::*;
use taut_planner::prelude::{QuinticRule, RuleBinding, Touched};
use taut_planner::TimingMethod;

pub use crate::compare_table::{PlanColumn, TimingRow};

/// The point payload's plan summary of a column, if it has one.
fn point(r: &TimingRow) -> Option<&PlanSummary> {
    match &r.plan {
        Some(PlanColumn::Point(p)) => Some(p),
        _ => None,
    }
}

/// Plan `sc` with every timing and simulate each plan (a rigid body's: its three timings,
/// [`crate::compare_body`]; a chain's: its two, [`crate::compare_chain`]).
pub fn compare(sc: &Scenario) -> Vec<TimingRow> {
    if sc.chain.is_some() {
        return crate::compare_chain::compare(sc);
    }
    if sc.body.is_some() {
        return crate::compare_body::compare(sc);
    }
    let cmp = taut_planner::plan_all(&sc.robot, &sc.request);
    let rate = cmp
        .rate_limited
        .as_ref()
        .map(|r| (TimingMethod::RateLimited, None, r));
    let quintics = cmp
        .quintic_rules()
        .map(|(rule, r)| (TimingMethod::Quintic, Some(rule), r));
    let others = cmp
        .iter()
        .filter(|(t, _)| *t != TimingMethod::Quintic)
        .map(|(t, r)| (t, None, r));
    type Row = (
        TimingMethod,
        Option<QuinticRule>,
        Result<taut_planner::Plan, String>,
    );
    let rows: Vec<Row> = quintics
        .chain(others)
        .chain(rate)
        .map(|(t, rule, r)| (t, rule, r.clone().map_err(|e| e.to_string())))
        .collect();
    rows.into_par_iter()
        .map(|(timing, quintic_rule, plan)| {
            let timing = timing.to_string();
            match plan {
                Err(e) => TimingRow {
                    timing,
                    quintic_rule,
                    plan: None,
                    run: None,
                    error: Some(e),
                },
                Ok(plan) => {
                    let summary = Some(PlanColumn::Point(Box::new(PlanSummary::new(
                        &sc.spec.name,
                        &plan,
                    ))));
                    let (run, error) = match run_plan(sc, plan, &mut taut_sim::NullRecorder) {
                        Ok(o) => (Some(o.summary), None),
                        Err(e) => (None, Some(e.to_string())),
                    };
                    TimingRow {
                        timing,
                        quintic_rule,
                        plan: summary,
                        run,
                        error,
                    }
                }
            }
        })
        .collect()
}

/// The side-by-side table.
pub fn table(sc: &Scenario, rows: &[TimingRow]) -> String {
    if sc.chain.is_some() {
        return crate::compare_chain::table(sc, rows);
    }
    if sc.body.is_some() {
        return crate::compare_body::table(sc, rows);
    }
    let u = rows
        .iter()
        .find_map(|r| point(r).map(|p| p.path_unit.clone()))
        .unwrap_or_default();
    let mut s = format!("scenario {}\n", sc.spec.name);
    let rule = |f: &dyn Fn(&RuleBinding) -> String| {
        cells(rows, &|r| point(r).and_then(|p| p.quintic_rule.as_ref()).map(f))
    };
    let mut lines = timing_lines(rows, "speed", "accel", &u);
    lines.splice(
        3..3,
        [
            ("quintic binds".into(), rule(&bound_cell)),
            (
                format!("quintic binds at l [{u}]"),
                rule(&|b| format!("{:.4}", b.l)),
            ),
        ],
    );
    lines.extend(tension_lines(rows, sc.robot.cable_count()));
    lines.extend(sim_lines(rows));
    render(&mut s, &lines, rows);
    s
}

/// The bound a quintic rule touches, short: `ldd_inf -4.260 (c2)`.
fn bound_cell(b: &RuleBinding) -> String {
    let name = match b.touched {
        Touched::LddInf => "ldd_inf",
        Touched::LddSup => "ldd_sup",
        Touched::AccelerationLimit => "accel limit",
        Touched::SpeedLimit => "speed limit",
        Touched::TensionMin => "tension_min",
        Touched::TensionMax => "tension_max",
        Touched::TorqueMax => "torque_max",
    };
    let cable = b.cable.map(|c| format!(" (c{c})")).unwrap_or_default();
    format!("{name} {:.3}{cable}", b.bound)
}

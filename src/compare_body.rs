//! `taut compare` of a rigid body: its three timings (quintic, time-optimal, smooth) planned on
//! the facets of its wrench zonotope with the scenario's limits, each simulated and judged by the
//! scenario's checks, side by side. The rate-limited timing and the quintic rules are a point
//! payload's (no column for them).

use crate::compare_table::{
    cells, orientation_error_line, render, sim_lines, tension_lines, timing_lines, verified_line, PlanColumn,
    TimingRow,
};
use crate::report_body::{even_times, samples, BodyPlanSummary};
use crate::run_body::run_body_plan;
use crate::scenario::Scenario;
use rayon::prelude::*;
use taut_planner::body_plan::{plan_body, BodyTiming};

/// The body's timings, in the order of the columns.
const TIMINGS: [(BodyTiming, &str); 3] = [
    (BodyTiming::Quintic, "quintic"),
    (BodyTiming::TimeOptimal, "time-optimal"),
    (BodyTiming::Smooth, "smooth"),
];

/// Dense samples of a plan for its peaks (the verification's count, at most this).
const PEAK_SAMPLES: usize = 20_000;

/// Plan the rigid body of `sc` with each of its timings and simulate each plan (no rows for a
/// point payload's scenario).
pub fn compare(sc: &Scenario) -> Vec<TimingRow> {
    let Some(b) = &sc.body else {
        return Vec::new();
    };
    TIMINGS
        .par_iter()
        .map(|&(timing, name)| {
            let row = |plan, run, error| TimingRow {
                timing: name.to_string(),
                quintic_rule: None,
                plan,
                run,
                error,
            };
            let plan = match plan_body(&sc.robot, &b.path, timing, &b.limits, b.dense_factor) {
                Ok(p) => p,
                Err(e) => return row(None, None, Some(e.to_string())),
            };
            let n = plan.verification.samples.clamp(2, PEAK_SAMPLES);
            let dense = samples(&sc.robot, b, &plan, even_times(&plan, n));
            let summary = BodyPlanSummary::new(&sc.spec.name, b, sc.request.path.kind(), &plan, &dense);
            let column = Some(PlanColumn::Body(Box::new(summary)));
            match run_body_plan(sc, plan, &mut taut_sim::NullRecorder) {
                Ok(o) => row(column, Some(o.summary), None),
                Err(e) => row(column, None, Some(e.to_string())),
            }
        })
        .collect()
}

/// The body's plan of a column, if it has one.
fn body(r: &TimingRow) -> Option<&BodyPlanSummary> {
    match &r.plan {
        Some(PlanColumn::Body(p)) => Some(p),
        _ => None,
    }
}

/// The side-by-side table of a rigid body's timings.
pub fn table(sc: &Scenario, rows: &[TimingRow]) -> String {
    let mut s = format!("scenario {} (rigid body)\n", sc.spec.name);
    let plan = |f: &dyn Fn(&BodyPlanSummary) -> String| cells(rows, &|r| body(r).map(f));
    let mut lines = timing_lines(rows, "speed", "accel", "m");
    lines.extend([
        (
            "peak rotation rate [rad/s]".into(),
            plan(&|p| format!("{:.4}", p.body.peak_orientation_rate_radps)),
        ),
        verified_line(rows),
    ]);
    lines.extend(tension_lines(rows, sc.robot.cable_count()));
    let mut sim = sim_lines(rows);
    sim.insert(2, orientation_error_line(rows));
    lines.extend(sim);
    render(&mut s, &lines, rows);
    s
}

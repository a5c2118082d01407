//! `taut compare`: the three timings of one scenario side by side, planned and simulated.

use crate::report::PlanSummary;
use crate::run::run_plan;
use crate::scenario::Scenario;
use crate::summary::RunSummary;
use rayon::prelude::*;
use serde::Serialize;
use taut_planner::prelude::{QuinticRule, RuleBinding, Touched};
use taut_planner::TimingMethod;

/// One column of the comparison.
#[derive(Debug, Clone, Serialize)]
pub struct TimingRow {
    pub timing: String,
    /// The quintic's `planner.quintic_rule` (`null` for the other timings).
    pub quintic_rule: Option<QuinticRule>,
    pub plan: Option<PlanColumn>,
    /// The simulated run of the plan (serialised as a few of its columns).
    #[serde(flatten, serialize_with = "sim_columns")]
    pub run: Option<RunSummary>,
    pub error: Option<String>,
}

/// A column's plan: a point payload's summary, a rigid body's or a chain's (the same keys, `body`
/// or `chain` filled).
#[derive(Debug, Clone, Serialize)]
#[serde(untagged)]
pub enum PlanColumn {
    Point(Box<PlanSummary>),
    Body(Box<crate::report_body::BodyPlanSummary>),
    Chain(Box<crate::report_chain::ChainPlanSummary>),
}

impl TimingRow {
    /// The point payload's plan summary, if this column has one.
    fn point(&self) -> Option<&PlanSummary> {
        match &self.plan {
            Some(PlanColumn::Point(p)) => Some(p),
            _ => None,
        }
    }
}

/// The columns of the simulated run in `taut compare --json` (each `null` without a run).
fn sim_columns<S: serde::Serializer>(run: &Option<RunSummary>, s: S) -> Result<S::Ok, S::Error> {
    #[derive(Serialize)]
    struct Columns {
        tracking_error_max_m: Option<f64>,
        /// A rigid body's (`null` for a point payload or without a run).
        orientation_error_max_rad: Option<f64>,
        tension_min_sim_n: Option<Vec<f64>>,
        slack_events: Option<usize>,
        passed: Option<bool>,
    }
    let r = run.as_ref();
    Columns {
        tracking_error_max_m: r.map(|r| r.tracking_error_max_m),
        orientation_error_max_rad: r.and_then(|r| r.orientation_error_max_rad),
        tension_min_sim_n: r.map(|r| r.tension_min_n.clone()),
        slack_events: r.map(|r| r.slack_events.len()),
        passed: r.map(|r| r.passed),
    }
    .serialize(s)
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
        .find_map(|r| r.point().map(|p| p.path_unit.clone()))
        .unwrap_or_default();
    let mut s = format!("scenario {}\n", sc.spec.name);
    let cell = |f: &dyn Fn(&TimingRow) -> Option<String>| -> Vec<String> {
        rows.iter().map(|r| f(r).unwrap_or_else(|| "-".into())).collect()
    };
    let m = sc.robot.cable_count();
    let mut lines: Vec<Line> = vec![
        ("".into(), rows.iter().map(label).collect()),
        (
            "tf [s]".into(),
            cell(&|r| r.point().map(|p| format!("{:.4}", p.tf_s))),
        ),
        (
            "limited by".into(),
            cell(&|r| r.point().map(|p| p.binding.to_string())),
        ),
        (
            "quintic binds".into(),
            cell(&|r| r.point().and_then(|p| p.quintic_rule.as_ref()).map(bound_cell)),
        ),
        (
            format!("quintic binds at l [{u}]"),
            cell(&|r| {
                r.point()
                    .and_then(|p| p.quintic_rule.as_ref())
                    .map(|b| format!("{:.4}", b.l))
            }),
        ),
        (
            format!("peak speed [{u}/s]"),
            cell(&|r| r.point().map(|p| format!("{:.4}", p.peak_ld))),
        ),
        (
            format!("peak accel [{u}/s^2]"),
            cell(&|r| r.point().map(|p| format!("{:.3}", p.peak_ldd))),
        ),
    ];
    for i in 0..m {
        lines.push((
            format!("planned tension {} [N]", i + 1),
            cell(&|r| {
                r.point()
                    .map(|p| format!("{:.2}..{:.2}", p.tension_min_n[i], p.tension_max_n[i]))
            }),
        ));
    }
    lines.extend(sim_lines(rows));
    render(&mut s, &lines, rows);
    s
}

/// A row of the table: its heading and one cell per column.
pub(crate) type Line = (String, Vec<String>);

/// The simulated runs' rows of the table (every payload's).
pub(crate) fn sim_lines(rows: &[TimingRow]) -> Vec<Line> {
    let cell = |f: &dyn Fn(&TimingRow) -> Option<String>| -> Vec<String> {
        rows.iter().map(|r| f(r).unwrap_or_else(|| "-".into())).collect()
    };
    vec![
        (
            "sim min tension [N]".into(),
            cell(&|r| {
                r.run.as_ref().map(|o| {
                    o.tension_min_n
                        .iter()
                        .map(|t| format!("{t:.2}"))
                        .collect::<Vec<_>>()
                        .join(" / ")
                })
            }),
        ),
        (
            "sim max error [mm]".into(),
            cell(&|r| {
                r.run
                    .as_ref()
                    .map(|o| format!("{:.4}", o.tracking_error_max_m * 1e3))
            }),
        ),
        (
            "slack events".into(),
            cell(&|r| r.run.as_ref().map(|o| o.slack_events.len().to_string())),
        ),
        (
            "checks".into(),
            cell(&|r| {
                r.run
                    .as_ref()
                    .map(|o| if o.passed { "pass" } else { "FAIL" }.to_string())
            }),
        ),
    ]
}

/// Append the table of `lines` (headings left, cells right-aligned) and the columns' errors.
pub(crate) fn render(s: &mut String, lines: &[Line], rows: &[TimingRow]) {
    let w0 = lines.iter().map(|(h, _)| h.len()).max().unwrap_or(0);
    let w = lines
        .iter()
        .flat_map(|(_, c)| c.iter().map(|x| x.len()))
        .max()
        .unwrap_or(8)
        .max(12);
    for (h, cells) in lines {
        *s += &format!("{h:<w0$}");
        for c in cells {
            *s += &format!("  {c:>w$}");
        }
        *s += "\n";
    }
    for r in rows {
        if let Some(e) = &r.error {
            *s += &format!("{}: {e}\n", label(r));
        }
    }
}

/// A column's heading: the timing, and the quintic's rule.
pub(crate) fn label(r: &TimingRow) -> String {
    match r.quintic_rule {
        Some(rule) => format!("{} {rule}", r.timing),
        None => r.timing.clone(),
    }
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

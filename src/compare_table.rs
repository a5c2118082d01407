//! The columns of `taut compare` (one per timing: its plan's summary, its simulated run, its
//! error) and the side-by-side table they make, the same for every payload: the rows every plan
//! summary has (duration, limit, peaks, planned tensions), the simulated runs' rows, the layout.

use crate::report::PlanSummary;
use crate::report_body::BodyPlanSummary;
use crate::report_chain::ChainPlanSummary;
use crate::summary::RunSummary;
use serde::Serialize;
use taut_planner::prelude::QuinticRule;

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
    Body(Box<BodyPlanSummary>),
    Chain(Box<ChainPlanSummary>),
}

impl PlanColumn {
    /// The keys every payload's summary has: `(tf_s, binding, peak_ld, peak_ldd)`.
    fn timing(&self) -> (f64, String, f64, f64) {
        match self {
            PlanColumn::Point(p) => (p.tf_s, p.binding.to_string(), p.peak_ld, p.peak_ldd),
            PlanColumn::Body(p) => (p.tf_s, p.binding.to_string(), p.peak_ld, p.peak_ldd),
            PlanColumn::Chain(p) => (p.tf_s, p.binding.to_string(), p.peak_ld, p.peak_ldd),
        }
    }

    /// Did the plan pass its verification?
    fn verified(&self) -> bool {
        match self {
            PlanColumn::Point(p) => p.verified,
            PlanColumn::Body(p) => p.verified,
            PlanColumn::Chain(p) => p.verified,
        }
    }

    /// Cable `i`'s planned tension range, N.
    fn tension_range_n(&self, i: usize) -> (f64, f64) {
        let (lo, hi) = match self {
            PlanColumn::Point(p) => (&p.tension_min_n, &p.tension_max_n),
            PlanColumn::Body(p) => (&p.tension_min_n, &p.tension_max_n),
            PlanColumn::Chain(p) => (&p.tension_min_n, &p.tension_max_n),
        };
        (lo[i], hi[i])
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

/// A row of the table: its heading and one cell per column.
pub(crate) type Line = (String, Vec<String>);

/// One cell per column: what `f` says of it, `-` where it says nothing.
pub(crate) fn cells(rows: &[TimingRow], f: &dyn Fn(&TimingRow) -> Option<String>) -> Vec<String> {
    rows.iter().map(|r| f(r).unwrap_or_else(|| "-".into())).collect()
}

/// The first rows of the table: the columns' headings, the duration, the limit that decides it
/// and the peak speed and acceleration of the path coordinate (`speed` and `accel` name them, in
/// `unit`).
pub(crate) fn timing_lines(rows: &[TimingRow], speed: &str, accel: &str, unit: &str) -> Vec<Line> {
    let timing = |f: &dyn Fn((f64, String, f64, f64)) -> String| {
        cells(rows, &|r| r.plan.as_ref().map(|p| f(p.timing())))
    };
    vec![
        ("".into(), rows.iter().map(label).collect()),
        ("tf [s]".into(), timing(&|t| format!("{:.4}", t.0))),
        ("limited by".into(), timing(&|t| t.1)),
        (
            format!("peak {speed} [{unit}/s]"),
            timing(&|t| format!("{:.4}", t.2)),
        ),
        (
            format!("peak {accel} [{unit}/s^2]"),
            timing(&|t| format!("{:.3}", t.3)),
        ),
    ]
}

/// Whether each plan passed its verification.
pub(crate) fn verified_line(rows: &[TimingRow]) -> Line {
    let verified = cells(rows, &|r| {
        r.plan
            .as_ref()
            .map(|p| if p.verified() { "yes" } else { "NO" }.to_string())
    });
    ("verified".into(), verified)
}

/// The planned tension range of each of `m` cables, a row each.
pub(crate) fn tension_lines(rows: &[TimingRow], m: usize) -> Vec<Line> {
    (0..m)
        .map(|i| {
            let range = cells(rows, &|r| {
                r.plan.as_ref().map(|p| {
                    let (lo, hi) = p.tension_range_n(i);
                    format!("{lo:.2}..{hi:.2}")
                })
            });
            (format!("planned tension {} [N]", i + 1), range)
        })
        .collect()
}

/// The simulated runs' rows of the table (every payload's).
pub(crate) fn sim_lines(rows: &[TimingRow]) -> Vec<Line> {
    let cell = |f: &dyn Fn(&RunSummary) -> String| cells(rows, &|r| r.run.as_ref().map(f));
    vec![
        (
            "sim min tension [N]".into(),
            cell(&|o| {
                o.tension_min_n
                    .iter()
                    .map(|t| format!("{t:.2}"))
                    .collect::<Vec<_>>()
                    .join(" / ")
            }),
        ),
        (
            "sim max error [mm]".into(),
            cell(&|o| format!("{:.4}", o.tracking_error_max_m * 1e3)),
        ),
        ("slack events".into(), cell(&|o| o.slack_events.len().to_string())),
        (
            "checks".into(),
            cell(&|o| if o.passed { "pass" } else { "FAIL" }.to_string()),
        ),
    ]
}

/// The simulated runs' largest angle error `error` (rad; none where the run has no such angle),
/// shown in mrad under `heading`.
pub(crate) fn angle_error_line(
    rows: &[TimingRow],
    heading: &str,
    error: fn(&RunSummary) -> Option<f64>,
) -> Line {
    let mrad = cells(rows, &|r| {
        r.run.as_ref().and_then(error).map(|e| format!("{:.4}", e * 1e3))
    });
    (heading.into(), mrad)
}

/// The simulated runs' largest orientation error of a rigid body, mrad (a body's, free or on a
/// chain).
pub(crate) fn orientation_error_line(rows: &[TimingRow]) -> Line {
    angle_error_line(rows, "sim max orientation error [mrad]", |o| {
        o.orientation_error_max_rad
    })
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

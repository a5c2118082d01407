//! The one summary of a simulated run: the plan's timing and tensions, the run's statistics and
//! the verdict of the scenario's checks. `taut run --json` prints it whole; `compare`, `check` and
//! `sweep` print columns of it.

use crate::checks::{CheckOutcome, ChecksSpec};
use serde::Serialize;
use taut_planner::Plan;
use taut_sim::{RunResult, SlackEvent};

/// One run of one plan, judged (SI units). Field order is the order of `taut run --json`.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct RunSummary {
    /// Every configured check passed.
    pub passed: bool,
    pub tf_s: f64,
    pub timing: String,
    pub binding: String,
    pub tracking_error_max_m: f64,
    pub tracking_error_rms_m: f64,
    pub encoder_tracking_error_max_m: f64,
    pub encoder_tracking_error_rms_m: f64,
    /// Extremes of the simulated tensions, N.
    pub tension_min_n: Vec<f64>,
    pub tension_max_n: Vec<f64>,
    /// Extremes of the model's tensions along the plan (dense verification), N.
    pub planned_tension_min_n: Vec<f64>,
    pub planned_tension_max_n: Vec<f64>,
    /// The drives' tension estimates (what a rig would log): minimum, N, and the largest
    /// `|estimate - true tension|` at the control ticks, N.
    pub estimated_tension_min_n: Vec<f64>,
    pub estimated_tension_error_max_n: Vec<f64>,
    pub slack_events: Vec<SlackEvent>,
    pub torque_max_nm: Vec<f64>,
    /// A rigid body's largest and rms `|planned - true|` orientation, rad (`null` for a point).
    pub orientation_error_max_rad: Option<f64>,
    pub orientation_error_rms_rad: Option<f64>,
    /// A passive chain's largest `|planned - true|` joint angle, rad (`null` without a chain).
    pub joint_error_max_rad: Option<f64>,
    pub steps: u64,
    pub sim_time_s: f64,
    /// Physics step, s.
    pub dt_s: f64,
    pub wall_s: f64,
    pub real_time_factor: f64,
    pub us_per_step: f64,
    pub checks: Vec<CheckOutcome>,
}

impl RunSummary {
    /// The summary of `result`, a run of `plan` with physics step `dt_s`, judged by `checks`.
    pub fn new(plan: &Plan, result: &RunResult, dt_s: f64, checks: &ChecksSpec) -> Self {
        let v = &plan.verification;
        let facts = PlanFacts {
            tf_s: plan.tf_s,
            timing: plan.request.settings.timing.to_string(),
            binding: plan.binding.to_string(),
            tension_min_n: v.tension_min_n.clone(),
            tension_max_n: v.tension_max_n.clone(),
        };
        Self::of(facts, result, dt_s, checks)
    }

    /// The summary of `result`, a run of a plan described by `plan` (any payload's).
    pub fn of(plan: PlanFacts, result: &RunResult, dt_s: f64, checks: &ChecksSpec) -> Self {
        let checks = checks.evaluate(result);
        RunSummary {
            passed: checks.iter().all(|c| c.passed),
            tf_s: plan.tf_s,
            timing: plan.timing,
            binding: plan.binding,
            tracking_error_max_m: result.tracking_error_max_m,
            tracking_error_rms_m: result.tracking_error_rms_m,
            encoder_tracking_error_max_m: result.encoder_tracking_error_max_m,
            encoder_tracking_error_rms_m: result.encoder_tracking_error_rms_m,
            tension_min_n: result.tension_min_n.clone(),
            tension_max_n: result.tension_max_n.clone(),
            planned_tension_min_n: plan.tension_min_n,
            planned_tension_max_n: plan.tension_max_n,
            estimated_tension_min_n: result.estimated_tension_min_n.clone(),
            estimated_tension_error_max_n: result.estimated_tension_error_max_n.clone(),
            slack_events: result.slack_events.clone(),
            torque_max_nm: result.torque_max_nm.clone(),
            orientation_error_max_rad: result.orientation_error_max_rad,
            orientation_error_rms_rad: result.orientation_error_rms_rad,
            joint_error_max_rad: result.joint_error_max_rad,
            steps: result.steps,
            sim_time_s: result.sim_time_s,
            dt_s,
            wall_s: result.wall_s,
            real_time_factor: result.real_time_factor,
            us_per_step: result.us_per_step,
            checks,
        }
    }

    /// The lowest of the cables' minimum tensions, N, and its cable (1-based; the first of equals).
    pub fn lowest_tension(&self) -> (f64, usize) {
        self.tension_min_n
            .iter()
            .enumerate()
            .fold(
                (f64::INFINITY, 1),
                |(lo, c), (i, &t)| if t < lo { (t, i + 1) } else { (lo, c) },
            )
    }

    /// The checks that failed, one line each: `name: value V limit L`.
    pub fn failed_checks(&self) -> Vec<String> {
        crate::checks::failed_lines(&self.checks)
    }
}

/// What a run's summary takes from its plan (a point's [`Plan`] or a rigid body's).
#[derive(Debug, Clone, PartialEq)]
pub struct PlanFacts {
    pub tf_s: f64,
    pub timing: String,
    pub binding: String,
    /// Extremes of the model's tensions along the plan (dense verification), N.
    pub tension_min_n: Vec<f64>,
    pub tension_max_n: Vec<f64>,
}

/// The `taut run --json` object: the scenario's name, then the summary.
#[derive(Debug, Clone, Serialize)]
pub struct RunJson<'a> {
    pub scenario: &'a str,
    #[serde(flatten)]
    pub run: &'a RunSummary,
}

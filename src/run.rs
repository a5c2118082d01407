//! `taut run`: plan a scenario, simulate it, evaluate its checks.

use crate::checks::{CheckOutcome, Metrics, Slack};
use crate::report::PlanSummary;
use crate::scenario::{Scenario, ScenarioError};
use serde::Serialize;
use taut_planner::Plan;
use taut_sim::{simulate, Recorder, RunResult, SimEvent, TickSample};

/// Everything a run produced.
#[derive(Debug, Clone)]
pub struct RunOutcome {
    pub plan: Plan,
    pub summary: PlanSummary,
    pub result: RunResult,
    pub checks: Vec<CheckOutcome>,
    pub passed: bool,
}

impl From<&RunResult> for Metrics {
    fn from(r: &RunResult) -> Self {
        Metrics {
            tracking_error_max_m: r.tracking_error_max_m,
            encoder_tracking_error_max_m: r.encoder_tracking_error_max_m,
            tension_min_n: r.tension_min_n,
            tension_max_n: r.tension_max_n,
            slack_events: r
                .slack_events
                .iter()
                .map(|e| Slack {
                    cable: e.cable as u8,
                    start_s: e.start_s,
                    duration_s: e.duration_s,
                })
                .collect(),
            torque_max_nm: r.torque_max_nm,
            real_time_factor: r.real_time_factor,
        }
    }
}

/// Plan and simulate `sc`, reporting every tick to `recorder`.
pub fn run_scenario(sc: &Scenario, recorder: &mut dyn Recorder) -> Result<RunOutcome, ScenarioError> {
    let plan = sc.plan()?;
    run_plan(sc, plan, recorder)
}

/// Simulate an existing plan of `sc`.
pub fn run_plan(sc: &Scenario, plan: Plan, recorder: &mut dyn Recorder) -> Result<RunOutcome, ScenarioError> {
    let result = simulate(&sc.robot, &plan, &sc.run, recorder).map_err(|source| ScenarioError::Sim {
        file: sc.file.clone(),
        source,
    })?;
    let checks = sc.spec.checks.evaluate(&Metrics::from(&result));
    let passed = checks.iter().all(|c| c.passed);
    let summary = PlanSummary::new(&sc.spec.name, &plan);
    Ok(RunOutcome {
        plan,
        summary,
        result,
        checks,
        passed,
    })
}

/// The `taut run --json` object (SI units).
#[derive(Debug, Clone, Serialize)]
pub struct RunJson<'a> {
    pub scenario: &'a str,
    pub passed: bool,
    pub tf_s: f64,
    pub timing: String,
    pub binding: String,
    pub tracking_error_max_m: f64,
    pub tracking_error_rms_m: f64,
    pub encoder_tracking_error_max_m: f64,
    pub encoder_tracking_error_rms_m: f64,
    pub tension_min_n: [f64; 2],
    pub tension_max_n: [f64; 2],
    pub planned_tension_min_n: [f64; 2],
    pub planned_tension_max_n: [f64; 2],
    pub slack_events: &'a [taut_sim::SlackEvent],
    pub torque_max_nm: [f64; 2],
    pub steps: u64,
    pub sim_time_s: f64,
    pub dt_s: f64,
    pub wall_s: f64,
    pub real_time_factor: f64,
    pub us_per_step: f64,
    pub checks: &'a [CheckOutcome],
}

impl RunOutcome {
    pub fn json<'a>(&'a self, sc: &'a Scenario) -> RunJson<'a> {
        let r = &self.result;
        RunJson {
            scenario: &sc.spec.name,
            passed: self.passed,
            tf_s: self.plan.tf_s,
            timing: self.summary.timing.clone(),
            binding: self.summary.binding.to_string(),
            tracking_error_max_m: r.tracking_error_max_m,
            tracking_error_rms_m: r.tracking_error_rms_m,
            encoder_tracking_error_max_m: r.encoder_tracking_error_max_m,
            encoder_tracking_error_rms_m: r.encoder_tracking_error_rms_m,
            tension_min_n: r.tension_min_n,
            tension_max_n: r.tension_max_n,
            planned_tension_min_n: self.plan.verification.tension_min_n,
            planned_tension_max_n: self.plan.verification.tension_max_n,
            slack_events: &r.slack_events,
            torque_max_nm: r.torque_max_nm,
            steps: r.steps,
            sim_time_s: r.sim_time_s,
            dt_s: sc.run.sim.dt_s,
            wall_s: r.wall_s,
            real_time_factor: r.real_time_factor,
            us_per_step: r.us_per_step,
            checks: &self.checks,
        }
    }

    /// The readable report of `taut run`.
    pub fn text(&self, sc: &Scenario) -> String {
        let r = &self.result;
        let p = &self.summary;
        let mm = 1e3;
        let mut s = String::new();
        s += &format!("scenario     {}\n", sc.spec.name);
        if !sc.spec.description.is_empty() {
            s += &format!("             {}\n", sc.spec.description);
        }
        s += &format!(
            "plan         {} timing, tf {:.4} s ({} bound){}\n",
            p.timing,
            p.tf_s,
            p.binding,
            if p.verified {
                ""
            } else {
                ", DOES NOT pass the dense tension verification"
            }
        );
        s += &format!(
            "simulated    {:.4} s (motion + {} s settle): {} steps of {} ms, wall {:.3} s, {:.1}x real time ({:.2} us/step)\n",
            r.sim_time_s,
            sc.run.sim.settle_s,
            r.steps,
            sc.run.sim.dt_s * 1e3,
            r.wall_s,
            r.real_time_factor,
            r.us_per_step
        );
        s += &format!(
            "tracking     max {:.4} mm, rms {:.4} mm (true TCP); max {:.4} mm, rms {:.4} mm (from encoders)\n",
            r.tracking_error_max_m * mm,
            r.tracking_error_rms_m * mm,
            r.encoder_tracking_error_max_m * mm,
            r.encoder_tracking_error_rms_m * mm
        );
        for i in 0..2 {
            s += &format!(
                "cable {}      tension {:8.3} .. {:8.3} N (planned {:8.3} .. {:8.3} N), motor torque max {:.3} N m\n",
                i + 1,
                r.tension_min_n[i],
                r.tension_max_n[i],
                self.plan.verification.tension_min_n[i],
                self.plan.verification.tension_max_n[i],
                r.torque_max_nm[i]
            );
        }
        if r.slack_events.is_empty() {
            s += "slack        none\n";
        } else {
            for e in &r.slack_events {
                s += &format!(
                    "slack        cable {} at t = {:.4} s for {:.2} ms\n",
                    e.cable,
                    e.start_s,
                    e.duration_s * 1e3
                );
            }
        }
        if self.checks.is_empty() {
            s += "checks       none configured\n";
        } else {
            s += "checks\n";
            for c in &self.checks {
                s += &format!(
                    "  {}  {:<30} value {}  limit {}\n",
                    if c.passed { "pass" } else { "FAIL" },
                    c.name,
                    c.value,
                    c.limit
                );
            }
        }
        let failed = self.checks.iter().filter(|c| !c.passed).count();
        s += &format!(
            "result       {} ({} of {} checks passed)\n",
            if self.passed { "PASS" } else { "FAIL" },
            self.checks.len() - failed,
            self.checks.len()
        );
        s
    }
}

/// Sends every call to each of its recorders.
#[derive(Default)]
pub struct Tee<'a> {
    pub recorders: Vec<&'a mut dyn Recorder>,
}

impl Recorder for Tee<'_> {
    fn tick(&mut self, sample: &TickSample) {
        for r in self.recorders.iter_mut() {
            r.tick(sample);
        }
    }
    fn event(&mut self, event: &SimEvent) {
        for r in self.recorders.iter_mut() {
            r.event(event);
        }
    }
    fn finish(&mut self, result: &RunResult) {
        for r in self.recorders.iter_mut() {
            r.finish(result);
        }
    }
}

//! Plan and simulate a planar scenario, judge it by its checks, and report it.

use super::scenario::PlanarScenario;
use crate::checks::{CheckInputs, CheckOutcome};
use crate::scenario::ScenarioError;
use serde::Serialize;
use taut_planner::planar::{plan_planar, PlanarPlan, PlanarSettings, PlanarTiming};
use taut_planner::prelude::*;
use taut_sim::planar::{simulate_planar_plant, PlanarRunResult};

/// The scenario's path as an owned [`Path`] (the planar planner keeps its path).
#[derive(Debug, Clone, PartialEq)]
pub struct SpecPath(pub PathSpec);

impl Path for SpecPath {
    fn length(&self) -> f64 {
        self.0.as_path().length()
    }
    fn at(&self, s: f64) -> taut_planner::path::PathPoint {
        self.0.as_path().at(s)
    }
    fn unit(&self) -> &'static str {
        self.0.as_path().unit()
    }
    fn arc_length_m(&self) -> f64 {
        self.0.as_path().arc_length_m()
    }
    fn at_piece(&self, piece: usize, local_s: f64, s: f64) -> taut_planner::path::PathPoint {
        self.0.as_path().at_piece(piece, local_s, s)
    }
    fn breakpoints(&self) -> Vec<f64> {
        self.0.as_path().breakpoints()
    }
}

/// A planar plan of a scenario.
pub type ScenarioPlan = PlanarPlan<SpecPath>;

/// Plan the scenario's path with its timing, grid and speed limit.
pub fn plan(sc: &PlanarScenario) -> Result<ScenarioPlan, ScenarioError> {
    let field = |key: &str, value: String, reason: String| ScenarioError::Field {
        file: sc.file.clone(),
        field: FieldError::new(key, value, reason),
    };
    let speed_limit = match sc.speed_limit {
        SpeedLimit::Value(v) => Some(v),
        SpeedLimit::Auto => {
            let key = match sc.path {
                PathSpec::Arc(_) => "limits.angular_speed_limit_radps",
                _ => "limits.speed_limit_mps",
            };
            return Err(field(
                key,
                "\"auto\"".into(),
                "is not supported for a `kind = \"point_mass\"` robot file (no motor speed model): give a number > 0".into(),
            ));
        }
    };
    let settings = PlanarSettings {
        grid_points: sc.spec.planner.grid_points,
        speed_limit,
        dense_samples: sc.spec.planner.grid_points * sc.spec.planner.dense_factor,
        ..PlanarSettings::default()
    };
    let timing = match sc.spec.planner.timing {
        TimingMethod::TimeOptimal => PlanarTiming::TimeOptimal,
        _ => PlanarTiming::Quintic,
    };
    plan_planar(&sc.robot, &SpecPath(sc.path.clone()), timing, &settings).map_err(|source| {
        ScenarioError::PlanarPlan {
            file: sc.file.clone(),
            source,
        }
    })
}

/// What `taut plan` reports of a planar plan.
#[derive(Debug, Clone, Serialize)]
pub struct PlanarPlanSummary {
    pub scenario: String,
    pub robot_kind: &'static str,
    pub cables: usize,
    pub path_kind: String,
    pub path_length: f64,
    pub path_unit: String,
    pub timing: String,
    pub tf_s: f64,
    pub time_scale: f64,
    pub tension_min_n: Vec<f64>,
    pub tension_max_n: Vec<f64>,
    pub tension_bounds_n: [f64; 2],
    pub verified: bool,
    pub verification_samples: usize,
    /// Least distance of the required wrench to the feasible set's boundary, N.
    pub verification_min_margin_n: f64,
    pub grid_points: usize,
}

impl PlanarPlanSummary {
    pub fn new(sc: &PlanarScenario, plan: &ScenarioPlan) -> Self {
        let m = sc.robot.cable_count();
        let (mut lo, mut hi) = (vec![f64::INFINITY; m], vec![f64::NEG_INFINITY; m]);
        let n = 2000;
        for k in 0..=n {
            if let Ok(t) = plan.tensions_at(plan.tf_s * k as f64 / n as f64) {
                for i in 0..m {
                    lo[i] = lo[i].min(t[i]);
                    hi[i] = hi[i].max(t[i]);
                }
            }
        }
        PlanarPlanSummary {
            scenario: sc.spec.name.clone(),
            robot_kind: "point_mass",
            cables: m,
            path_kind: sc.path.kind().to_string(),
            path_length: plan.path.length(),
            path_unit: plan.path.unit().to_string(),
            timing: match plan.timing {
                PlanarTiming::Quintic => "quintic",
                PlanarTiming::TimeOptimal => "time-optimal",
            }
            .into(),
            tf_s: plan.tf_s,
            time_scale: plan.time_scale,
            tension_min_n: lo,
            tension_max_n: hi,
            tension_bounds_n: [sc.bounds.min_n(), sc.bounds.max_n()],
            verified: plan.verification.passed(),
            verification_samples: plan.verification.samples,
            verification_min_margin_n: plan.verification.min_margin_n,
            grid_points: plan.grid.len(),
        }
    }

    pub fn text(&self) -> String {
        let mut s = format!(
            "scenario     {}\nrobot        point mass on {} cables\npath         {} of {:.4} {}, {} grid points\ntiming       {}\ntf           {:.4} s\n",
            self.scenario, self.cables, self.path_kind, self.path_length, self.path_unit, self.grid_points, self.timing, self.tf_s
        );
        for i in 0..self.cables {
            s += &format!(
                "cable {:<6} tension {:8.3} .. {:8.3} N\n",
                i + 1,
                self.tension_min_n[i],
                self.tension_max_n[i]
            );
        }
        s += &format!(
            "verified     {} ({} samples, bounds [{}, {}] N, least margin {:.3} N)\n",
            if self.verified { "yes" } else { "no" },
            self.verification_samples,
            self.tension_bounds_n[0],
            self.tension_bounds_n[1],
            self.verification_min_margin_n
        );
        s
    }
}

/// A planar run judged by the scenario's checks.
#[derive(Debug, Clone, Serialize)]
pub struct PlanarRunSummary {
    pub scenario: String,
    pub cables: usize,
    pub timing: String,
    pub tf_s: f64,
    pub steps: u64,
    pub sim_time_s: f64,
    pub us_per_step: f64,
    pub tracking_error_max_m: f64,
    pub tracking_error_rms_m: f64,
    /// From the position the controller estimates from its motor encoders.
    pub encoder_tracking_error_max_m: f64,
    pub tension_min_n: Vec<f64>,
    pub tension_max_n: Vec<f64>,
    pub planned_tension_min_n: Vec<f64>,
    pub planned_tension_max_n: Vec<f64>,
    pub slack_events: Vec<taut_sim::SlackEvent>,
    pub torque_max_nm: Vec<f64>,
    /// Control ticks where no tensions in the bounds balanced the commanded wrench.
    pub distribution_failed_ticks: u64,
    pub checks: Vec<CheckOutcome>,
    pub passed: bool,
}

/// Plan, simulate and check a planar scenario.
pub fn run(sc: &PlanarScenario) -> Result<(ScenarioPlan, PlanarRunResult, PlanarRunSummary), ScenarioError> {
    let plan = plan(sc)?;
    let result =
        simulate_planar_plant(&sc.plant, &sc.robot, &plan, &sc.run).map_err(|source| ScenarioError::Sim {
            file: sc.file.clone(),
            source,
        })?;
    let planned = PlanarPlanSummary::new(sc, &plan);
    let encoder_max = result
        .samples
        .iter()
        .map(|s| (s.planned_x_m - s.estimated_x_m).norm())
        .fold(0.0, f64::max);
    let fold = |v: &[f64], f: fn(f64, f64) -> f64, init: f64| v.iter().copied().fold(init, f);
    let inputs = CheckInputs {
        tracking_error_max_m: result.tracking_error_max_m,
        encoder_tracking_error_max_m: encoder_max,
        tension_min_n: fold(&result.tension_min_n, f64::min, f64::INFINITY),
        tension_max_n: fold(&result.tension_max_n, f64::max, f64::NEG_INFINITY),
        slack_events: &result.slack_events,
        torque_max_nm: fold(&result.torque_max_nm, f64::max, 0.0),
        real_time_factor: if result.wall_s > 0.0 {
            result.sim_time_s / result.wall_s
        } else {
            f64::INFINITY
        },
    };
    let checks = sc.spec.checks.evaluate_inputs(&inputs);
    let summary = PlanarRunSummary {
        scenario: sc.spec.name.clone(),
        cables: sc.robot.cable_count(),
        timing: planned.timing.clone(),
        tf_s: plan.tf_s,
        steps: result.steps,
        sim_time_s: result.sim_time_s,
        us_per_step: result.us_per_step,
        tracking_error_max_m: result.tracking_error_max_m,
        tracking_error_rms_m: result.tracking_error_rms_m,
        encoder_tracking_error_max_m: encoder_max,
        tension_min_n: result.tension_min_n.clone(),
        tension_max_n: result.tension_max_n.clone(),
        planned_tension_min_n: planned.tension_min_n,
        planned_tension_max_n: planned.tension_max_n,
        slack_events: result.slack_events.clone(),
        torque_max_nm: result.torque_max_nm.clone(),
        distribution_failed_ticks: result.distribution_failed_ticks,
        passed: checks.iter().all(|c| c.passed),
        checks,
    };
    Ok((plan, result, summary))
}

impl PlanarRunSummary {
    pub fn text(&self) -> String {
        let mut s = format!(
            "scenario     {}\nrobot        point mass on {} cables\nplan         {} timing, tf {:.4} s\nsimulated    {:.4} s: {} steps, {:.2} us/step\ntracking     max {:.4} mm, rms {:.4} mm (true payload); max {:.4} mm (from motor encoders)\n",
            self.scenario,
            self.cables,
            self.timing,
            self.tf_s,
            self.sim_time_s,
            self.steps,
            self.us_per_step,
            self.tracking_error_max_m * 1e3,
            self.tracking_error_rms_m * 1e3,
            self.encoder_tracking_error_max_m * 1e3
        );
        for i in 0..self.cables {
            s += &format!(
                "cable {:<6} tension {:8.3} .. {:8.3} N (planned {:8.3} .. {:8.3} N), motor torque max {:.3} N m\n",
                i + 1,
                self.tension_min_n[i],
                self.tension_max_n[i],
                self.planned_tension_min_n[i],
                self.planned_tension_max_n[i],
                self.torque_max_nm[i]
            );
        }
        if self.slack_events.is_empty() {
            s += "slack        none\n";
        } else {
            for e in &self.slack_events {
                s += &format!(
                    "slack        cable {} from {:.4} s for {:.4} s\n",
                    e.cable, e.start_s, e.duration_s
                );
            }
        }
        s += &crate::checks::checks_text(&self.checks, self.passed);
        s
    }
}

/// The timed plan sampled at `rate_hz`: time, path coordinate, payload position, velocity and
/// acceleration, and the planned tensions of every cable.
pub fn timed_csv(plan: &ScenarioPlan, rate_hz: f64) -> String {
    let m = plan.robot.cable_count();
    let mut s = String::from("time_s,x_m,y_m,xd_mps,yd_mps,xdd_mps2,ydd_mps2");
    for i in 1..=m {
        s += &format!(",tension{i}_n");
    }
    s.push('\n');
    let n = (plan.tf_s * rate_hz).ceil().max(1.0) as usize;
    for k in 0..=n {
        let t = (k as f64 / rate_hz).min(plan.tf_s);
        let p = plan.sample(t);
        s += &format!(
            "{t},{},{},{},{},{},{}",
            p.x.x, p.x.y, p.xd.x, p.xd.y, p.xdd.x, p.xdd.y
        );
        match plan.tensions_at(t) {
            Ok(tn) => tn.iter().for_each(|v| s += &format!(",{v}")),
            Err(_) => (0..m).for_each(|_| s += ",NaN"),
        }
        s.push('\n');
    }
    s
}

/// One row per control tick: time, planned and true payload, and per cable the true, commanded
/// and planned tension, the motor torque and the slack flag.
pub fn ticks_csv(result: &PlanarRunResult) -> String {
    let m = result.tension_min_n.len();
    let mut s = String::from("time_s,planned_x_m,planned_y_m,true_x_m,true_y_m,estimated_x_m,estimated_y_m");
    for i in 1..=m {
        s +=
            &format!(",tension{i}_n,commanded_tension{i}_n,planned_tension{i}_n,motor_torque{i}_nm,slack{i}");
    }
    s.push('\n');
    for t in &result.samples {
        s += &format!(
            "{},{},{},{},{},{},{}",
            t.time_s,
            t.planned_x_m.x,
            t.planned_x_m.y,
            t.true_x_m.x,
            t.true_x_m.y,
            t.estimated_x_m.x,
            t.estimated_x_m.y
        );
        for i in 0..m {
            s += &format!(
                ",{},{},{},{},{}",
                t.tension_n[i],
                t.commanded_tension_n[i],
                t.planned_tension_n[i],
                t.motor_torque_nm[i],
                u8::from(t.slack[i])
            );
        }
        s.push('\n');
    }
    s
}

//! Summaries of plans for people (text) and machines (JSON, CSV).

use crate::output::Csv;
use serde::Serialize;
use taut_planner::prelude::*;
use taut_robot::Robot;

/// The `taut plan --json` object (SI units).
#[derive(Debug, Clone, Serialize)]
pub struct PlanSummary {
    pub scenario: String,
    pub path_kind: String,
    /// Path length in the path coordinate (m on a line, rad on an arc).
    pub path_length: f64,
    pub path_length_m: f64,
    pub path_unit: String,
    pub timing: String,
    pub tf_s: f64,
    pub tf_min_s: f64,
    pub time_scale: f64,
    pub binding: Binding,
    pub ld_lim: f64,
    pub ldd_max: f64,
    pub critical_l: f64,
    pub critical_ldd: f64,
    pub tension_min_n: Vec<f64>,
    pub tension_max_n: Vec<f64>,
    pub tension_bounds_n: [f64; 2],
    pub verified: bool,
    pub verification_samples: usize,
    pub grid_points: usize,
    pub peak_ld: f64,
    pub peak_ldd: f64,
    /// The quintic timing's rule and where its time is decided (`null` for the other timings).
    pub quintic_rule: Option<RuleBinding>,
    /// What a rigid body's plan adds (`null` for a point payload: [`crate::report_body`]).
    pub body: Option<crate::report_body::BodyExtra>,
    /// What a passive chain's plan adds (`null` without a chain: [`crate::report_chain`]).
    pub chain: Option<crate::report_chain::ChainExtra>,
}

impl PlanSummary {
    pub fn new(name: &str, plan: &Plan) -> Self {
        let (mut peak_ld, mut peak_ldd) = (0.0f64, 0.0f64);
        let n = plan.verification.samples.max(2);
        for k in 0..n {
            let (_, ld, ldd) = plan.profile.eval(plan.tf_s * k as f64 / (n - 1) as f64);
            peak_ld = peak_ld.max(ld.abs());
            peak_ldd = peak_ldd.max(ldd.abs());
        }
        PlanSummary {
            scenario: name.to_string(),
            path_kind: plan.request.path.kind().to_string(),
            path_length: plan.length,
            path_length_m: plan.length_m,
            path_unit: plan.request.path.unit().to_string(),
            timing: plan.request.settings.timing.to_string(),
            tf_s: plan.tf_s,
            tf_min_s: plan.tf_min_s,
            time_scale: plan.request.settings.time_scale,
            binding: plan.binding,
            ld_lim: plan.ld_lim,
            ldd_max: plan.critical.ldd_max,
            critical_l: plan.critical.l,
            critical_ldd: plan.critical.ldd,
            tension_min_n: plan.verification.tension_min_n.clone(),
            tension_max_n: plan.verification.tension_max_n.clone(),
            tension_bounds_n: [plan.verification.bound_min_n, plan.verification.bound_max_n],
            verified: plan.verification.ok,
            verification_samples: plan.verification.samples,
            grid_points: plan.grid.len(),
            peak_ld,
            peak_ldd,
            quintic_rule: plan.quintic_rule,
            body: None,
            chain: None,
        }
    }

    /// The readable summary of `taut plan`; cables are named by `cable(i)` (from 0).
    pub fn text(&self, cable: impl Fn(usize) -> String) -> String {
        let u = &self.path_unit;
        let mut s = String::new();
        s += &format!("scenario     {}\n", self.scenario);
        // the length along the path in its own unit, and in metres when that unit is not metres
        let metres = if u == "m" {
            String::new()
        } else {
            format!(" ({:.4} m)", self.path_length_m)
        };
        s += &format!(
            "path         {} of {:.4} {u}{metres}, {} grid points\n",
            self.path_kind, self.path_length, self.grid_points
        );
        s += &format!("timing       {}", self.timing);
        if let Some(r) = self.quintic_rule.filter(|r| r.rule != QuinticRule::Eq10) {
            s += &format!(", rule {}", r.rule);
        }
        if self.time_scale != 1.0 {
            s += &format!(" scaled by {} (tf_min {:.4} s)", self.time_scale, self.tf_min_s);
        }
        s += "\n";
        s += &format!(
            "tf           {:.4} s, decided by the {} bound\n",
            self.tf_s, self.binding
        );
        s += &format!(
            "speed limit  ld_lim = {:.4} {u}/s (peak planned {:.4} {u}/s)\n",
            self.ld_lim, self.peak_ld
        );
        s += &format!(
            "accel bound  ldd_max = {:.4} {u}/s^2, binding at l = {:.4} {u} ({} = {:.4} {u}/s^2){}\n",
            self.ldd_max,
            self.critical_l,
            if self.critical_ldd < 0.0 {
                "ldd_inf"
            } else {
                "ldd_sup"
            },
            self.critical_ldd,
            match self.quintic_rule {
                Some(r) if r.rule != QuinticRule::Eq10 => " by eq. 10",
                _ => "",
            }
        );
        if let Some(r) = &self.quintic_rule {
            s += &format!("quintic rule {}\n", r.describe(u));
        }
        for i in 0..self.tension_min_n.len() {
            s += &format!(
                "{:<12} tension {:8.3} .. {:8.3} N\n",
                cable(i),
                self.tension_min_n[i],
                self.tension_max_n[i]
            );
        }
        s += &format!(
            "verified     {} ({}, bounds [{}, {}] N)\n",
            if self.verified {
                "yes"
            } else {
                "NO: the plan breaks the tension bounds"
            },
            crate::message::count(self.verification_samples as u64, "sample"),
            self.tension_bounds_n[0],
            self.tension_bounds_n[1]
        );
        s
    }
}

/// Constraint envelopes along the path: `l, ld_lim, ldd_inf, ldd_sup`, plus `u_i`, `s_i` of
/// every tension row (one per cable, or per wrench facet of a redundant robot).
pub fn envelope_csv(plan: &Plan) -> Csv {
    let rows = plan.envelope.points.first().map_or(0, |e| e.u.len());
    let mut header: Vec<String> = ["l", "ld_lim", "ldd_inf", "ldd_sup"].map(String::from).to_vec();
    header.extend((1..=rows).map(|i| format!("u{i}_n")));
    header.extend((1..=rows).map(|i| format!("s{i}_n")));
    let mut csv = Csv::new(&header.iter().map(String::as_str).collect::<Vec<_>>());
    let mut row = Vec::with_capacity(4 + 2 * rows);
    for e in &plan.envelope.points {
        row.clear();
        row.extend([e.l, plan.envelope.ld_lim, e.ldd_inf, e.ldd_sup]);
        row.extend(&e.u);
        row.extend(&e.s);
        csv.row(&row);
    }
    csv
}

/// The actuator-space setpoints: `time_s`, then per quantity one column per cable
/// (`free_length{i}_m`, `pulley_angle{i}_rad`, `pulley_speed{i}_radps`, `pulley_accel{i}_radps2`,
/// `motor_torque{i}_nm`, `tension{i}_n`; `docs/outputs.md`).
pub fn actuator_csv(s: &taut_sim::prelude::ActuatorSetpoints) -> Csv {
    let m = s.cables;
    let fields: [(&str, &str, &[f64]); 6] = [
        ("free_length", "m", &s.free_length_m),
        ("pulley_angle", "rad", &s.pulley_angle_rad),
        ("pulley_speed", "radps", &s.pulley_speed_radps),
        ("pulley_accel", "radps2", &s.pulley_accel_radps2),
        ("motor_torque", "nm", &s.motor_torque_nm),
        ("tension", "n", &s.tension_n),
    ];
    let mut header = vec!["time_s".to_string()];
    for (name, unit, _) in &fields {
        header.extend((1..=m).map(|i| format!("{name}{i}_{unit}")));
    }
    let mut csv = Csv::new(&header.iter().map(String::as_str).collect::<Vec<_>>());
    let mut row = Vec::with_capacity(1 + 6 * m);
    for (k, t) in s.time_s.iter().enumerate() {
        row.clear();
        row.push(*t);
        for (_, _, v) in &fields {
            row.extend(&v[k * m..(k + 1) * m]);
        }
        csv.row(&row);
    }
    csv
}

/// The timed plan sampled at `rate_hz`, with the model's tensions (the exact distribution within
/// the plan's bounds for a redundant robot; NaN where the model gives none).
pub fn timed_csv(robot: &Robot, plan: &Plan, rate_hz: f64) -> Csv {
    let m = robot.cable_count();
    let mut header: Vec<String> = [
        "time_s", "l", "ld", "ldd", "x_m", "y_m", "xd_mps", "yd_mps", "xdd_mps2", "ydd_mps2",
    ]
    .map(String::from)
    .to_vec();
    header.extend((1..=m).map(|i| format!("tension{i}_n")));
    let mut csv = Csv::new(&header.iter().map(String::as_str).collect::<Vec<_>>());
    let mut row = Vec::with_capacity(10 + m);
    for p in plan.sample_at_rate(rate_hz) {
        row.clear();
        row.extend([
            p.time_s, p.l, p.ld, p.ldd, p.x.x, p.x.y, p.xd.x, p.xd.y, p.xdd.x, p.xdd.y,
        ]);
        row.extend(model_tensions(robot, plan, &p));
        csv.row(&row);
    }
    csv
}

/// The model's tensions at a point of the timed plan, N: the exact distribution within the plan's
/// bounds for a redundant robot, NaN for every cable where the model gives none.
pub fn model_tensions(robot: &Robot, plan: &Plan, p: &TrajectoryPoint) -> Vec<f64> {
    match robot.motion_tensions(p.x, p.xd, p.xdd, plan.request.bounds) {
        Ok(Some(t)) => t.iter().copied().collect(),
        _ => vec![f64::NAN; robot.cable_count()],
    }
}

//! `taut plan` of a rigid body: its samples (pose, rates, model tensions), the summary for
//! people (text) and machines (JSON with the point payload's keys, docs/outputs.md), and the CSV
//! files.

use crate::output::Csv;
use crate::scenario_body::BodyRequest;
use nalgebra::Vector3;
use serde::Serialize;
use taut_planner::body_plan::{BodyLimit, BodyPlan, BodyTiming};
use taut_planner::pose_path::Orientation;
use taut_planner::profile::Cursor;
use taut_robot::Robot;

/// `v` with four decimals, without a minus sign on a value that rounds to zero.
fn f4(v: f64) -> String {
    let s = format!("{v:.4}");
    if s == "-0.0000" {
        "0.0000".into()
    } else {
        s
    }
}

/// One instant of a body's timed plan.
#[derive(Debug, Clone, PartialEq)]
pub struct BodySample {
    pub time_s: f64,
    /// The pose coordinate `s` (m) and its rates.
    pub s: f64,
    pub sd: f64,
    pub sdd: f64,
    /// `(x, y, phi)` and its first and second time derivatives (m, rad).
    pub q: Vector3<f64>,
    pub qd: Vector3<f64>,
    pub qdd: Vector3<f64>,
    /// The model's tensions, N: unique for three cables, else the exact distribution within the
    /// bounds; NaN where the model gives none.
    pub tension_n: Vec<f64>,
}

pub use crate::plan_times::MAX_SAMPLES;

/// The plan at the times `times` (increasing).
pub fn samples(
    robot: &Robot,
    req: &BodyRequest,
    plan: &BodyPlan,
    times: impl Iterator<Item = f64>,
) -> Vec<BodySample> {
    let Some(body) = robot.body() else {
        return Vec::new();
    };
    let mut cursor = Cursor::default();
    times
        .map(|t| {
            let e = plan.profile.eval_piece_with(t, &mut cursor);
            let p = req.path.at_piece(e.piece, e.local_l, e.l);
            let qd = p.dq * e.ld;
            let qdd = p.dq * e.ldd + p.ddq * (e.ld * e.ld);
            let tension_n = match body.motion_tensions(p.q, qd, qdd) {
                Ok(t) => t.iter().copied().collect(),
                Err(_) => vec![f64::NAN; body.cable_count()],
            };
            BodySample {
                time_s: t,
                s: e.l,
                sd: e.ld,
                sdd: e.ldd,
                q: p.q,
                qd,
                qdd,
                tension_n,
            }
        })
        .collect()
}

/// `n >= 2` evenly spaced times over the plan, both ends included.
pub fn even_times(plan: &BodyPlan, n: usize) -> impl Iterator<Item = f64> {
    crate::plan_times::even_times(plan.duration_s, n)
}

/// The times `k / rate_hz` over the plan, and its end (at most [`MAX_SAMPLES`]).
pub fn rate_times(plan: &BodyPlan, rate_hz: f64) -> Vec<f64> {
    crate::plan_times::rate_times(plan.duration_s, rate_hz)
}

/// A limit of a body's timing, as the JSON names it.
#[derive(Debug, Clone, Serialize)]
pub struct BindingRun {
    /// `"tension"` (a facet of the wrench zonotope), `"velocity"` or `"acceleration"`.
    pub limit: &'static str,
    /// The two cables (from 1) whose generators the facet is parallel to; `null` otherwise.
    pub cables: Option<[usize; 2]>,
    /// The facet's unit normal (force x, force y, moment); `null` otherwise.
    pub normal: Option<[f64; 3]>,
    pub upper: Option<bool>,
    pub s_from_m: f64,
    pub s_to_m: f64,
}

/// What a rigid body's plan adds (`body` of the JSON; `null` for a point payload).
#[derive(Debug, Clone, Serialize)]
pub struct BodyExtra {
    /// `"constant"`, `"linear"` or `"waypoints"`.
    pub orientation_profile: &'static str,
    /// No orientation key was given (constant 0 rad).
    pub orientation_default: bool,
    pub orientation_start_rad: f64,
    pub orientation_end_rad: f64,
    pub orientation_min_rad: f64,
    pub orientation_max_rad: f64,
    pub peak_orientation_rate_radps: f64,
    pub peak_orientation_accel_radps2: f64,
    /// `rho` of the pose coordinate, m, and whether it is the radius of gyration.
    pub rotation_length_m: f64,
    pub rotation_length_default: bool,
    /// The speed limit on the pose coordinate (m/s; `null`: `"auto"`, none) and the acceleration
    /// limit (m/s^2), if any.
    pub speed_limit_mps: Option<f64>,
    pub acceleration_limit: Option<f64>,
    /// The time scale the planner applied after its first verification (1: none).
    pub verification_time_scale: f64,
    pub binding_runs: Vec<BindingRun>,
}

/// The `taut plan --json` object of a rigid body: the keys of [`crate::report::PlanSummary`],
/// `null` where they mean nothing for a body's plan, and `body`.
#[derive(Debug, Clone, Serialize)]
pub struct BodyPlanSummary {
    pub scenario: String,
    pub path_kind: String,
    /// The pose coordinate's length (m, `ds^2 = dx^2 + dy^2 + (rho dphi)^2`).
    pub path_length: f64,
    /// The position's path length, m.
    pub path_length_m: f64,
    pub path_unit: String,
    pub timing: String,
    pub tf_s: f64,
    pub tf_min_s: f64,
    pub time_scale: f64,
    pub binding: &'static str,
    pub ld_lim: f64,
    pub ldd_max: Option<f64>,
    pub critical_l: Option<f64>,
    pub critical_ldd: Option<f64>,
    pub tension_min_n: Vec<f64>,
    pub tension_max_n: Vec<f64>,
    pub tension_bounds_n: [f64; 2],
    pub verified: bool,
    pub verification_samples: usize,
    /// The largest `|u_i| / motor_torque_max_nm` of the verification, if the drives were checked.
    #[serde(skip)]
    pub torque_ratio: Option<f64>,
    pub grid_points: usize,
    pub peak_ld: f64,
    pub peak_ldd: f64,
    pub quintic_rule: Option<()>,
    pub body: BodyExtra,
    /// `null`: a free body rides on no chain.
    pub chain: Option<()>,
}

fn run_of(b: &taut_planner::body_plan::BodyBinding) -> BindingRun {
    let (limit, cables, normal, upper) = match b.limit {
        BodyLimit::Facet {
            cables,
            normal,
            upper,
        } => (
            "tension",
            Some([cables[0] + 1, cables[1] + 1]),
            Some(normal),
            Some(upper),
        ),
        BodyLimit::Speed => ("velocity", None, None, None),
        BodyLimit::Acceleration => ("acceleration", None, None, None),
        BodyLimit::Torque { upper, .. } => ("torque", None, None, Some(upper)),
        BodyLimit::TensionRate => ("tension_rate", None, None, None),
    };
    BindingRun {
        limit,
        cables,
        normal,
        upper,
        s_from_m: b.s_from,
        s_to_m: b.s_to,
    }
}

impl BodyPlanSummary {
    pub fn new(name: &str, req: &BodyRequest, kind: &str, plan: &BodyPlan, samples: &[BodySample]) -> Self {
        let peak = |f: &dyn Fn(&BodySample) -> f64| samples.iter().map(|p| f(p).abs()).fold(0.0, f64::max);
        let mut length_m = 0.0;
        for w in samples.windows(2) {
            length_m += (w[1].q.xy() - w[0].q.xy()).norm();
        }
        let phis = samples.iter().map(|p| p.q.z);
        let (lo, hi) = phis.fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), v| {
            (a.min(v), b.max(v))
        });
        let runs: Vec<BindingRun> = plan.binding.iter().map(run_of).collect();
        // what decides the duration: any tension facet, else the speed, else the acceleration
        let binding = ["tension", "velocity", "acceleration"]
            .into_iter()
            .find(|k| runs.iter().any(|r| r.limit == *k))
            .unwrap_or("tension");
        let v = &plan.verification;
        let peak_ld = peak(&|p| p.sd);
        BodyPlanSummary {
            scenario: name.to_string(),
            path_kind: kind.to_string(),
            path_length: req.path.length(),
            path_length_m: length_m,
            path_unit: "m".into(),
            timing: match plan.timing {
                BodyTiming::Quintic => "quintic",
                BodyTiming::TimeOptimal => "time-optimal",
                BodyTiming::Smooth => "smooth",
                BodyTiming::RateLimited => "rate-limited",
            }
            .into(),
            tf_s: plan.duration_s,
            tf_min_s: plan.duration_s,
            time_scale: 1.0,
            binding,
            ld_lim: req.limits.speed_limit.unwrap_or(peak_ld),
            ldd_max: None,
            critical_l: None,
            critical_ldd: None,
            tension_min_n: v.tension_min_n.clone(),
            tension_max_n: v.tension_max_n.clone(),
            tension_bounds_n: [v.bound_min_n, v.bound_max_n],
            verified: v.ok,
            verification_samples: v.samples,
            torque_ratio: (!v.torque_limit_nm.is_empty()).then(|| {
                v.torque_abs_max_nm
                    .iter()
                    .zip(&v.torque_limit_nm)
                    .map(|(u, l)| u / l)
                    .fold(0.0, f64::max)
            }),
            grid_points: req.limits.grid_points * req.path.pieces().len(),
            peak_ld,
            peak_ldd: peak(&|p| p.sdd),
            quintic_rule: None,
            body: BodyExtra {
                orientation_profile: match req.orientation {
                    Orientation::Constant { .. } => "constant",
                    Orientation::Linear { .. } => "linear",
                    Orientation::Waypoints { .. } => "waypoints",
                },
                orientation_default: req.orientation_default,
                orientation_start_rad: samples.first().map_or(0.0, |p| p.q.z),
                orientation_end_rad: samples.last().map_or(0.0, |p| p.q.z),
                orientation_min_rad: lo,
                orientation_max_rad: hi,
                peak_orientation_rate_radps: peak(&|p| p.qd.z),
                peak_orientation_accel_radps2: peak(&|p| p.qdd.z),
                rotation_length_m: req.rho_m,
                rotation_length_default: req.rho_default,
                speed_limit_mps: req.limits.speed_limit,
                acceleration_limit: req.limits.acceleration_limit,
                verification_time_scale: plan.time_scale,
                binding_runs: runs,
            },
            chain: None,
        }
    }

    /// The readable summary; cables are named by `cable(i)` (from 0).
    pub fn text(&self, cable: impl Fn(usize) -> String) -> String {
        let b = &self.body;
        let mut s = format!("scenario     {}\n", self.scenario);
        s += &format!(
            "path         {} of {:.4} m in the pose coordinate (position {:.4} m; rotation length {:.4} m{}), {} grid points\n",
            self.path_kind,
            self.path_length,
            self.path_length_m,
            b.rotation_length_m,
            if b.rotation_length_default { ", the radius of gyration" } else { "" },
            self.grid_points
        );
        s += &match b.orientation_profile {
            "constant" => format!(
                "orientation  constant {} rad{}\n",
                f4(b.orientation_start_rad),
                if b.orientation_default {
                    " (no orientation key: the default)"
                } else {
                    ""
                }
            ),
            kind => format!(
                "orientation  {kind}: {} rad to {} rad (range {} .. {} rad)\n",
                f4(b.orientation_start_rad),
                f4(b.orientation_end_rad),
                f4(b.orientation_min_rad),
                f4(b.orientation_max_rad)
            ),
        };
        s += &format!("timing       {}\n", self.timing);
        let facet = b
            .binding_runs
            .iter()
            .find(|r| r.limit == "tension")
            .and_then(|r| r.cables)
            .map(|c| format!(" (a wrench facet of cables {} and {})", c[0], c[1]))
            .unwrap_or_default();
        s += &format!(
            "tf           {:.4} s, decided by the {} bound{facet}{}\n",
            self.tf_s,
            self.binding,
            if b.verification_time_scale != 1.0 {
                format!(
                    ", slowed by {:.6} after the first verification",
                    b.verification_time_scale
                )
            } else {
                String::new()
            }
        );
        s += &format!(
            "speed        peak {:.4} m/s of the pose coordinate ({}); peak acceleration {:.4} m/s^2\n",
            self.peak_ld,
            match b.speed_limit_mps {
                None => "no speed limit: \"auto\"".to_string(),
                Some(v) => format!("limit {v:.4} m/s"),
            },
            self.peak_ldd
        );
        s += &format!(
            "rotation     peak rate {:.4} rad/s, peak acceleration {:.4} rad/s^2\n",
            b.peak_orientation_rate_radps, b.peak_orientation_accel_radps2
        );
        for i in 0..self.tension_min_n.len() {
            s += &format!(
                "{:<12} tension {:8.3} .. {:8.3} N\n",
                cable(i),
                self.tension_min_n[i],
                self.tension_max_n[i]
            );
        }
        let drives = match self.torque_ratio {
            Some(r) => format!("motor torques up to {:.1} % of their limits", 100.0 * r),
            None => "motor torques not checked (planner.motor_torque_limits = false)".into(),
        };
        s += &format!(
            "verified     {} ({}, bounds [{}, {}] N; {drives})\n",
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

/// The timed plan: `time_s, l, ld, ldd, x_m, y_m, xd_mps, yd_mps, xdd_mps2, ydd_mps2` as a
/// point payload's, then `orientation_rad, orientation_rate_radps, orientation_accel_radps2` and
/// `tension{i}_n`.
pub fn timed_csv(m: usize, samples: &[BodySample]) -> Csv {
    let mut header: Vec<String> = [
        "time_s",
        "l",
        "ld",
        "ldd",
        "x_m",
        "y_m",
        "xd_mps",
        "yd_mps",
        "xdd_mps2",
        "ydd_mps2",
        "orientation_rad",
        "orientation_rate_radps",
        "orientation_accel_radps2",
    ]
    .map(String::from)
    .to_vec();
    header.extend((1..=m).map(|i| format!("tension{i}_n")));
    let mut csv = Csv::new(&header.iter().map(String::as_str).collect::<Vec<_>>());
    let mut row = Vec::with_capacity(13 + m);
    for p in samples {
        row.clear();
        row.extend([
            p.time_s, p.s, p.sd, p.sdd, p.q.x, p.q.y, p.qd.x, p.qd.y, p.qdd.x, p.qdd.y, p.q.z, p.qd.z,
            p.qdd.z,
        ]);
        row.extend(&p.tension_n);
        csv.row(&row);
    }
    csv
}

/// The path at `n` evenly spaced pose coordinates: `l, ld_lim, x_m, y_m, orientation_rad` and
/// the static tensions there (`static_tension{i}_n`: the unique ones for three cables, the exact
/// distribution within the bounds for more, NaN where it does not exist).
pub fn path_csv(robot: &Robot, req: &BodyRequest, n: usize) -> Csv {
    let m = robot.cable_count();
    let mut header: Vec<String> = ["l", "ld_lim", "x_m", "y_m", "orientation_rad"]
        .map(String::from)
        .to_vec();
    header.extend((1..=m).map(|i| format!("static_tension{i}_n")));
    let mut csv = Csv::new(&header.iter().map(String::as_str).collect::<Vec<_>>());
    let Some(body) = robot.body() else {
        return csv;
    };
    let (len, n) = (req.path.length(), n.max(2));
    let ld_lim = req.limits.speed_limit.unwrap_or(f64::NAN);
    for k in 0..n {
        let s = len * k as f64 / (n - 1) as f64;
        let q = req.path.at(s).q;
        let mut row = vec![s, ld_lim, q.x, q.y, q.z];
        row.extend(body.classify_at_rest(q).1);
        csv.row(&row);
    }
    csv
}

//! What `taut plan` reports of a payload on a passive chain: the motion and tensions at sample
//! times, the timed CSV (one column per joint angle) and the summary (text and JSON: the keys of
//! a point's plan, `null` where they mean nothing for a chain, and `chain`).

use crate::output::Csv;
use nalgebra::{DVector, Vector2};
use serde::Serialize;
use taut_planner::chain_plan::{ChainLimit, ChainPlan};
use taut_planner::chain_verify::tensions_and_violation;
use taut_planner::profile::Cursor;
use taut_robot::chain::{Chain, ChainPayload};

pub use crate::plan_times::MAX_SAMPLES;

/// The planned motion at one time.
#[derive(Debug, Clone, PartialEq)]
pub struct ChainSample {
    pub time_s: f64,
    pub s: f64,
    pub sd: f64,
    pub sdd: f64,
    /// The chain's end and the body's orientation (none for a point).
    pub end: Vector2<f64>,
    pub phi: Option<f64>,
    pub q: DVector<f64>,
    pub qd: DVector<f64>,
    pub qdd: DVector<f64>,
    /// The tensions from the chain's inverse dynamics, N.
    pub tension_n: Vec<f64>,
    /// The joints from the base to the end, and each cable's attachment, m.
    pub joints: Vec<Vector2<f64>>,
    pub attachments: Vec<Vector2<f64>>,
}

/// The plan at `times` (increasing), each joint angle continuous from one sample to the next.
pub fn samples(
    chain: &Chain,
    plan: &ChainPlan,
    times: impl Iterator<Item = f64>,
    lo: f64,
    hi: f64,
) -> Result<Vec<ChainSample>, String> {
    let mut out: Vec<ChainSample> = Vec::new();
    let mut cursor = Cursor::default();
    for t in times.take(MAX_SAMPLES) {
        let st = plan.state_at(chain, t, &mut cursor, out.last().map(|s| &s.q))?;
        let force = chain.generalised_force(&st.q, &st.qd, &st.qdd);
        let (tn, _) = tensions_and_violation(chain, &st.q, &force, lo, hi).map_err(|e| e.to_string())?;
        let pose = chain.fk(&st.q);
        out.push(ChainSample {
            time_s: t,
            s: st.s_m,
            sd: st.sd,
            sdd: st.sdd,
            end: pose.end,
            phi: pose.phi,
            tension_n: tn.iter().copied().collect(),
            joints: pose.joints,
            attachments: pose.attachments,
            q: st.q,
            qd: st.qd,
            qdd: st.qdd,
        });
    }
    Ok(out)
}

/// `n >= 2` evenly spaced times over the plan, both ends included.
pub fn even_times(plan: &ChainPlan, n: usize) -> impl Iterator<Item = f64> {
    crate::plan_times::even_times(plan.duration_s, n)
}

/// The times `k / rate_hz` over the plan, and its end (at most [`MAX_SAMPLES`]).
pub fn rate_times(plan: &ChainPlan, rate_hz: f64) -> Vec<f64> {
    crate::plan_times::rate_times(plan.duration_s, rate_hz)
}

/// The timed plan: time, path coordinate and rates, the payload's pose, every coordinate
/// `q1_rad ...` with its rate and acceleration, every cable's tension.
pub fn timed_csv(chain: &Chain, samples: &[ChainSample]) -> Csv {
    let (f, m) = (chain.freedom(), chain.cable_count());
    let body = chain.params.payload.body().is_some();
    let mut header: Vec<String> = ["time_s", "l", "ld", "ldd", "x_m", "y_m"]
        .map(String::from)
        .to_vec();
    if body {
        header.push("orientation_rad".into());
    }
    header.extend((1..=f).map(|k| format!("q{k}_rad")));
    header.extend((1..=f).map(|k| format!("qd{k}_radps")));
    header.extend((1..=f).map(|k| format!("qdd{k}_radps2")));
    header.extend((1..=m).map(|i| format!("tension{i}_n")));
    let mut csv = Csv::new(&header.iter().map(String::as_str).collect::<Vec<_>>());
    let mut row = Vec::with_capacity(header.len());
    for p in samples {
        row.clear();
        row.extend([p.time_s, p.s, p.sd, p.sdd, p.end.x, p.end.y]);
        if body {
            row.push(p.phi.unwrap_or(f64::NAN));
        }
        row.extend(p.q.iter().chain(p.qd.iter()).chain(p.qdd.iter()));
        row.extend(&p.tension_n);
        csv.row(&row);
    }
    csv
}

/// What a chain's plan adds to the summary.
#[derive(Debug, Clone, Serialize)]
pub struct ChainExtra {
    pub links: usize,
    /// `"pivot"` or `"welded"`.
    pub payload_joint: &'static str,
    /// `"point"` or `"body"`.
    pub payload: &'static str,
    pub freedom: usize,
    pub cables: usize,
    pub redundant: bool,
    /// Each coordinate's extremes over the plan, rad.
    pub joint_min_rad: Vec<f64>,
    pub joint_max_rad: Vec<f64>,
    pub peak_joint_rate_radps: Vec<f64>,
    pub speed_limit_mps: Option<f64>,
    pub acceleration_limit: Option<f64>,
    pub verification_time_scale: f64,
    pub binding_runs: Vec<ChainRun>,
    /// Each cable's largest `|dT_i/dt|` over the summary's evenly spaced samples (their
    /// differences over the spacing), N/s.
    pub peak_tension_rate_n_per_s: Vec<f64>,
    /// The rate-limited timing's bound `R`, N/s (`null` for the other timings).
    pub tension_rate_bound_n_per_s: Option<f64>,
    /// Each drive's largest `|u_i|` of the verification, N m, and its limit (both empty when the
    /// drives are not checked: `planner.motor_torque_limits = false`).
    pub torque_abs_max_nm: Vec<f64>,
    pub torque_limit_nm: Vec<f64>,
}

/// A limit of a chain's timing, as the JSON names it.
#[derive(Debug, Clone, Serialize)]
pub struct ChainRun {
    /// `"tension"` (a cable's bound, or a facet of the wrench zonotope), `"velocity"`,
    /// `"acceleration"`, `"torque"` (a drive's torque limit) or `"tension_rate"` (the
    /// rate-limited timing's bound).
    pub limit: &'static str,
    /// The cables (from 1): the one at its bound, those the facet is parallel to, or the one
    /// whose drive is at its torque limit; `null` otherwise.
    pub cables: Option<Vec<usize>>,
    pub upper: Option<bool>,
    pub s_from_m: f64,
    pub s_to_m: f64,
}

fn run_of(b: &taut_planner::chain_plan::ChainBinding) -> ChainRun {
    let (cables, upper) = match &b.limit {
        ChainLimit::Cable { cable, upper } => (Some(vec![cable + 1]), Some(*upper)),
        ChainLimit::Facet { cables, upper } => (Some(cables.iter().map(|i| i + 1).collect()), Some(*upper)),
        ChainLimit::Torque { motor, upper } => (Some(vec![motor + 1]), Some(*upper)),
        _ => (None, None),
    };
    ChainRun {
        limit: limit_word(&b.limit),
        cables,
        upper,
        s_from_m: b.s_from,
        s_to_m: b.s_to,
    }
}

/// The `taut plan --json` object of a chain: the keys of [`crate::report::PlanSummary`], `null`
/// where they mean nothing for a chain's plan, and `chain`.
#[derive(Debug, Clone, Serialize)]
pub struct ChainPlanSummary {
    pub scenario: String,
    pub path_kind: String,
    pub path_length: f64,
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
    pub grid_points: usize,
    pub peak_ld: f64,
    pub peak_ldd: f64,
    pub quintic_rule: Option<()>,
    pub body: Option<()>,
    pub chain: ChainExtra,
}

fn limit_word(l: &ChainLimit) -> &'static str {
    match l {
        ChainLimit::Cable { .. } | ChainLimit::Facet { .. } => "tension",
        ChainLimit::Speed => "velocity",
        ChainLimit::Acceleration => "acceleration",
        ChainLimit::Torque { .. } => "torque",
        ChainLimit::TensionRate => "tension_rate",
    }
}

/// Each cable's largest `|dT_i/dt|` over evenly spaced samples, N/s.
fn peak_tension_rates(samples: &[ChainSample], m: usize) -> Vec<f64> {
    let mut out = vec![0.0f64; m];
    for w in samples.windows(2) {
        let dt = w[1].time_s - w[0].time_s;
        if dt > 0.0 {
            for (i, o) in out.iter_mut().enumerate() {
                *o = o.max(((w[1].tension_n[i] - w[0].tension_n[i]) / dt).abs());
            }
        }
    }
    out
}

impl ChainPlanSummary {
    pub fn new(
        name: &str,
        chain: &Chain,
        req: &crate::scenario_body::BodyRequest,
        path_kind: &str,
        plan: &ChainPlan,
        samples: &[ChainSample],
    ) -> Self {
        let f = chain.freedom();
        let peak = |g: &dyn Fn(&ChainSample) -> f64| samples.iter().map(|p| g(p).abs()).fold(0.0, f64::max);
        let fold =
            |k: usize, init: f64, pick: fn(f64, f64) -> f64| samples.iter().map(|p| p.q[k]).fold(init, pick);
        let v = &plan.verification;
        let peak_ld = peak(&|p| p.sd);
        ChainPlanSummary {
            scenario: name.to_string(),
            path_kind: path_kind.to_string(),
            path_length: plan.path.length(),
            path_length_m: samples.windows(2).map(|w| (w[1].end - w[0].end).norm()).sum(),
            path_unit: "m".into(),
            timing: crate::run_chain::timing_word(plan.timing).into(),
            tf_s: plan.duration_s,
            tf_min_s: plan.duration_s / plan.time_scale,
            time_scale: 1.0,
            binding: plan.binding.first().map_or("velocity", |b| limit_word(&b.limit)),
            ld_lim: req.limits.speed_limit.unwrap_or(peak_ld),
            ldd_max: None,
            critical_l: None,
            critical_ldd: None,
            tension_min_n: v.tension_min_n.clone(),
            tension_max_n: v.tension_max_n.clone(),
            tension_bounds_n: [v.bound_min_n, v.bound_max_n],
            verified: v.ok,
            verification_samples: v.samples,
            grid_points: req.limits.grid_points * req.path.pieces().len(),
            peak_ld,
            peak_ldd: peak(&|p| p.sdd),
            quintic_rule: None,
            body: None,
            chain: ChainExtra {
                links: chain.link_count(),
                payload_joint: match chain.params.payload {
                    ChainPayload::Welded { .. } => "welded",
                    _ => "pivot",
                },
                payload: if chain.params.payload.body().is_some() {
                    "body"
                } else {
                    "point"
                },
                freedom: f,
                cables: chain.cable_count(),
                redundant: chain.cable_count() > f,
                joint_min_rad: (0..f).map(|k| fold(k, f64::INFINITY, f64::min)).collect(),
                joint_max_rad: (0..f).map(|k| fold(k, f64::NEG_INFINITY, f64::max)).collect(),
                peak_joint_rate_radps: (0..f).map(|k| peak(&|p: &ChainSample| p.qd[k])).collect(),
                speed_limit_mps: req.limits.speed_limit,
                acceleration_limit: req.limits.acceleration_limit,
                verification_time_scale: plan.time_scale,
                binding_runs: plan.binding.iter().map(run_of).collect(),
                peak_tension_rate_n_per_s: peak_tension_rates(samples, chain.cable_count()),
                tension_rate_bound_n_per_s: plan.rate_check.as_ref().map(|c| c.rate_max_n_per_s),
                torque_abs_max_nm: v.torque_abs_max_nm.clone(),
                torque_limit_nm: v.torque_limit_nm.clone(),
            },
        }
    }

    /// The text summary.
    pub fn text(&self, cable: impl Fn(usize) -> String) -> String {
        let c = &self.chain;
        let mut s = format!("scenario     {}\n", self.scenario);
        s += &format!(
            "chain        {} links, {} {} payload, {} degrees of freedom on {} cables{}\n",
            c.links,
            if c.payload_joint == "welded" {
                "welded"
            } else {
                "pivoted"
            },
            c.payload,
            c.freedom,
            c.cables,
            if c.redundant {
                " (redundant: the wrench zonotope's facets)"
            } else {
                ""
            }
        );
        s += &format!(
            "path         {} of {:.4} m in the pose coordinate (position {:.4} m), {} grid points\n",
            self.path_kind, self.path_length, self.path_length_m, self.grid_points
        );
        s += &format!("timing       {}\n", self.timing);
        s += &format!(
            "tf           {:.4} s, decided by the {} bound",
            self.tf_s, self.binding
        );
        if let Some(b) = c.binding_runs.first() {
            match (&b.cables, b.upper) {
                (Some(one), Some(upper)) if b.limit == "torque" => {
                    s += &format!(
                        " (the drive of {} at {}motor_torque_max_nm)",
                        cable(one[0] - 1),
                        if upper { "+" } else { "-" }
                    )
                }
                (Some(one), Some(upper)) if one.len() == 1 && !c.redundant => {
                    s += &format!(
                        " ({} at its {})",
                        cable(one[0] - 1),
                        if upper { "maximum" } else { "minimum" }
                    )
                }
                (Some(many), _) => {
                    let names: Vec<String> = many.iter().map(|&i| cable(i - 1)).collect();
                    s += &format!(" (a wrench facet of {})", names.join(", "));
                }
                _ => {}
            }
        }
        if c.verification_time_scale != 1.0 {
            s += &format!(
                ", slowed by {:.6} after its verification",
                c.verification_time_scale
            );
        }
        s += "\n";
        for k in 0..c.freedom {
            s += &format!(
                "q{}           {:.4} .. {:.4} rad, peak rate {:.4} rad/s\n",
                k + 1,
                c.joint_min_rad[k],
                c.joint_max_rad[k],
                c.peak_joint_rate_radps[k]
            );
        }
        for i in 0..self.tension_min_n.len() {
            s += &format!(
                "tension      {}: {:.3} .. {:.3} N (bounds [{}, {}] N)\n",
                cable(i),
                self.tension_min_n[i],
                self.tension_max_n[i],
                self.tension_bounds_n[0],
                self.tension_bounds_n[1]
            );
        }
        let peak_rate = c.peak_tension_rate_n_per_s.iter().fold(0.0f64, |a, b| a.max(*b));
        s += &format!(
            "tension rate peak {peak_rate:.1} N/s{}\n",
            match c.tension_rate_bound_n_per_s {
                Some(r) => format!(" (bound {r:.1} N/s)"),
                None => String::new(),
            }
        );
        let drives = if c.torque_limit_nm.is_empty() {
            "motor torques not checked (planner.motor_torque_limits = false)".to_string()
        } else {
            let r = c
                .torque_abs_max_nm
                .iter()
                .zip(&c.torque_limit_nm)
                .map(|(u, l)| u / l)
                .fold(0.0, f64::max);
            format!("motor torques up to {:.1} % of their limits", 100.0 * r)
        };
        s += &format!(
            "verified     {} ({} samples, the chain's inverse dynamics; {drives})\n",
            if self.verified { "yes" } else { "NO" },
            self.verification_samples
        );
        s
    }
}

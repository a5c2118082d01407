//! `--tune-margin`: the smallest planner lower tension bound `limits.tension_min_n` whose slack
//! probability (the upper end of its 95 % Wilson interval) is at most a target, by bisection on
//! the same samples at every step (common random numbers: the estimate then changes with the
//! margin only, not with the draw).

use super::{stats, Study};
use serde::Serialize;

/// One evaluated margin.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct MarginStep {
    pub tension_min_n: f64,
    /// Plan duration at this margin, s (none if the planner found no plan).
    pub tf_s: Option<f64>,
    pub slack_samples: usize,
    pub slack_probability_ci95_hi: Option<f64>,
}

/// The result of `--tune-margin`.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct MarginReport {
    pub target_slack_probability: f64,
    pub samples: usize,
    pub seed: u64,
    /// The nominal lower bound (robot file or scenario), N, and the plan's duration with it, s.
    pub nominal_tension_min_n: f64,
    pub nominal_tf_s: f64,
    /// The margin found, N, and the plan's duration with it, s.
    pub tension_min_n: f64,
    pub tf_s: f64,
    /// `tf_s - nominal_tf_s`: the price of the margin, s.
    pub extra_time_s: f64,
    /// Its slack probability interval on the samples.
    pub slack_probability: f64,
    pub slack_probability_ci95: [f64; 2],
    /// Every margin evaluated, in order.
    pub steps: Vec<MarginStep>,
    /// Sample simulations run in all.
    pub simulations: usize,
}

/// Bisection stops when the bracket is narrower than this, N.
pub const TOLERANCE_N: f64 = 0.01;

/// Find the margin; `progress` is told after every simulation.
pub fn tune(
    study: &Study,
    samples: usize,
    seed: u64,
    target: f64,
    progress: &(dyn Fn() + Sync),
) -> Result<MarginReport, String> {
    let floor = stats::wilson_interval(0, samples, stats::Z95)[1];
    if !(target.is_finite() && target > floor && target < 1.0) {
        return Err(format!(
            "--target-slack-probability {target}: with {samples} samples the upper end of the 95 % interval \
             is at least {floor:.4} (no slack at all); give a target in ({floor:.4}, 1) or more samples"
        ));
    }
    let mut steps = Vec::new();
    let mut simulations = 0usize;
    // (tf, slack count, upper end) at margin m
    let mut eval = |m: f64, steps: &mut Vec<MarginStep>| -> Option<(f64, usize, [f64; 2])> {
        let plan = study.nominal(Some(m)).and_then(|sc| super::Nominal::of(&sc)).ok();
        let Some(plan) = plan else {
            steps.push(MarginStep {
                tension_min_n: m,
                tf_s: None,
                slack_samples: 0,
                slack_probability_ci95_hi: None,
            });
            return None;
        };
        let recs = study.run(&plan, seed, 0..samples, Some(m), None, progress);
        simulations += samples;
        // a sample that cannot run counts as slack (conservative)
        let k = recs
            .iter()
            .filter(|(r, _)| r.error.is_some() || r.slack.iter().any(|&s| s))
            .count();
        let ci = stats::wilson_interval(k, samples, stats::Z95);
        steps.push(MarginStep {
            tension_min_n: m,
            tf_s: Some(plan.tf_s()),
            slack_samples: k,
            slack_probability_ci95_hi: Some(ci[1]),
        });
        Some((plan.tf_s(), k, ci))
    };
    let nominal_min = study.base().request.bounds.min_n();
    let nominal_tf = super::Nominal::of(study.base())
        .map_err(|e| e.to_string())?
        .tf_s();
    let (tf0, k0, ci0) = eval(nominal_min, &mut steps).ok_or("the nominal scenario does not plan")?;
    let (mut lo, mut hi, mut best) = (nominal_min, nominal_min, (tf0, k0, ci0));
    if ci0[1] > target {
        // bracket: double the step until the target is met
        let mut step = 1.0;
        loop {
            let m = nominal_min + step;
            match eval(m, &mut steps) {
                Some(r) if r.2[1] <= target => {
                    hi = m;
                    best = r;
                    break;
                }
                Some(_) => {
                    lo = m;
                    step *= 2.0;
                }
                None => {
                    return Err(format!(
                        "no margin up to limits.tension_min_n = {m} N meets the target: the planner finds no \
                         plan there (steps: {})",
                        describe(&steps)
                    ))
                }
            }
            if step > 1e4 {
                return Err(format!(
                    "no margin up to {m} N meets the target ({})",
                    describe(&steps)
                ));
            }
        }
        while hi - lo > TOLERANCE_N {
            let m = 0.5 * (lo + hi);
            match eval(m, &mut steps) {
                Some(r) if r.2[1] <= target => {
                    hi = m;
                    best = r;
                }
                // a margin that does not plan lies above every one that does: treat as too high
                None => hi = m,
                Some(_) => lo = m,
            }
        }
    }
    Ok(MarginReport {
        target_slack_probability: target,
        samples,
        seed,
        nominal_tension_min_n: nominal_min,
        nominal_tf_s: nominal_tf,
        tension_min_n: hi,
        tf_s: best.0,
        extra_time_s: best.0 - nominal_tf,
        slack_probability: best.1 as f64 / samples as f64,
        slack_probability_ci95: best.2,
        steps,
        simulations,
    })
}

fn describe(steps: &[MarginStep]) -> String {
    steps
        .iter()
        .map(|s| match s.slack_probability_ci95_hi {
            Some(h) => format!("{} N -> {h:.4}", s.tension_min_n),
            None => format!("{} N -> no plan", s.tension_min_n),
        })
        .collect::<Vec<_>>()
        .join(", ")
}

impl MarginReport {
    /// The readable report.
    pub fn text(&self) -> String {
        let mut s = format!(
            "margin       limits.tension_min_n = {:.3} N (nominal {:.3} N) for P(slack) 95 % upper end <= {} \
             on {} (seed {})\n",
            self.tension_min_n,
            self.nominal_tension_min_n,
            self.target_slack_probability,
            crate::message::count(self.samples as u64, "sample"),
            self.seed
        );
        s += &format!(
            "duration     {:.4} s with it, {:.4} s without: +{:.4} s\n",
            self.tf_s, self.nominal_tf_s, self.extra_time_s
        );
        s += &format!(
            "slack        P = {:.4} (95 % CI [{:.4}, {:.4}]) at the margin; {}, {}\n",
            self.slack_probability,
            self.slack_probability_ci95[0],
            self.slack_probability_ci95[1],
            crate::message::count(self.steps.len() as u64, "step"),
            crate::message::count(self.simulations as u64, "simulation")
        );
        s
    }
}

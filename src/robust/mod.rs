//! `taut robust`: Monte Carlo over plant uncertainty. Each sample is the scenario with every
//! `[uncertainty]` key drawn and written into its `[plant]` table; the nominal plan (the planner
//! and the controller keep the nominal model) is simulated on each sampled plant, and the study
//! reports the probability that a cable goes slack (Wilson 95 % interval), quantiles of the
//! minimum tensions and of the tracking error (a rigid body's orientation error too), and the worst sample with the command that
//! replays it.

pub mod command;
pub mod dist;
pub mod margin;
pub mod nominal;
pub mod part;
pub mod plots;
pub mod spec;
pub mod stats;
pub mod summary;

use crate::edit::{Assignment, Editable};
use crate::scenario::{Scenario, ScenarioError};
use crate::summary::RunSummary;
use dist::Distribution;
pub use nominal::{Nominal, NominalPlan};
pub use part::{merge, Meta, Partial, Record};
use rayon::prelude::*;
use serde::Serialize;
use spec::{UncertaintyError, PLANT_TABLE};
use std::collections::BTreeMap;
use std::path::Path;
pub use summary::{replay_command, summarize, CableStats, CheckStats, Summary, Worst, Q3};
use taut_sim::rng::{splitmix64, Rng};
use taut_sim::{Recorder, TickSample};
use thiserror::Error;

/// Most samples of a study: its records (about 150 bytes each) and a shard's JSON (about 250
/// bytes each) stay within a few hundred megabytes.
pub const MAX_SAMPLES: usize = 1_000_000;

/// Most samples of a study with `--plots` (which keeps every sample's error series, at most
/// [`SERIES_POINTS`] values each, for the quantiles over time: 100 000 x 600 x 8 bytes = 480 MB).
pub const MAX_PLOT_SAMPLES: usize = 100_000;

/// Most points kept of a sample's tracking-error series for the quantile figure.
pub const SERIES_POINTS: usize = 600;

/// A study that cannot start.
#[derive(Debug, Error)]
pub enum RobustError {
    #[error(transparent)]
    Scenario(Box<ScenarioError>),
    #[error("{0}")]
    Uncertainty(#[from] UncertaintyError),
    #[error("{file}: the scenario has no [uncertainty] table: nothing to sample")]
    Empty { file: String },
    #[error("--samples {0}: must be between 1 and {MAX_SAMPLES}")]
    Samples(usize),
}

impl From<ScenarioError> for RobustError {
    fn from(e: ScenarioError) -> Self {
        RobustError::Scenario(Box::new(e))
    }
}

/// The uniform number of key `j` (in sorted key order) of sample `k` of a study seeded `seed`:
/// a SplitMix64 generator seeded by `splitmix64(seed ^ splitmix64(k))`, its `j`-th output mapped
/// to (0, 1). Depends only on `(seed, k, j)`: a shard draws the same samples as the whole study.
pub fn uniform_draw(seed: u64, k: usize, j: usize) -> f64 {
    let mut rng = Rng::new(splitmix64(seed ^ splitmix64(k as u64)));
    let mut u = 0.0;
    for _ in 0..=j {
        u = rng.uniform_open();
    }
    u
}

/// A scenario file with its `[uncertainty]` table checked.
#[derive(Debug, Clone)]
pub struct Study {
    /// The file (samples load as copies of it with their `[plant]` keys set).
    pub edit: Editable,
    /// The distributions, in sorted key order.
    pub keys: Vec<(String, Distribution)>,
}

impl Study {
    /// Load the scenario and check its `[uncertainty]` table: every key must be a `[plant]` key
    /// and the scenario must load with the key at both ends of its distribution's support
    /// (infinite ends as `-+f64::MAX`), so no sample can be an invalid plant.
    pub fn load(path: &Path) -> Result<Study, RobustError> {
        Self::from_editable(Editable::load(path)?)
    }

    /// [`Study::load`] of a scenario already loaded (from text, say).
    pub fn from_editable(edit: Editable) -> Result<Study, RobustError> {
        let keys: Vec<(String, Distribution)> =
            spec::parse(&edit.base.spec.uncertainty)?.into_iter().collect();
        if keys.is_empty() {
            return Err(RobustError::Empty {
                file: edit.base.file.clone(),
            });
        }
        let study = Study { edit, keys };
        let nominal: Vec<Option<f64>> = vec![None; study.keys.len()];
        for (j, (key, d)) in study.keys.iter().enumerate() {
            for end in d.support() {
                let v = end.clamp(-f64::MAX, f64::MAX);
                let mut values = nominal.clone();
                values[j] = Some(v);
                if let Err(e) = study.scenario_opt(&values, None) {
                    let valid = crate::plant::plant_key(key).map(|k| k.valid).unwrap_or("?");
                    let reason = format!(
                        "the distribution reaches {v:e}, where the plant is invalid ({}); add within = [lo, hi] \
                         inside the valid range ({valid})",
                        cause(&e)
                    );
                    return Err(UncertaintyError {
                        key: format!("uncertainty.{key}"),
                        reason,
                    }
                    .into());
                }
            }
        }
        Ok(study)
    }

    /// The nominal scenario.
    pub fn base(&self) -> &Scenario {
        &self.edit.base
    }

    /// The stride of the error series kept for `plan`'s quantile figure: at most
    /// [`SERIES_POINTS`] of its control ticks.
    pub fn series_stride(&self, plan: &dyn NominalPlan) -> usize {
        let sim = self.edit.base.run.sim();
        let ticks = ((plan.tf_s() + sim.settle_s) * sim.control_rate_hz).ceil() + 1.0;
        ((ticks / SERIES_POINTS as f64).ceil() as usize).max(1)
    }

    /// The key names, sorted.
    pub fn key_names(&self) -> Vec<String> {
        self.keys.iter().map(|(k, _)| k.clone()).collect()
    }

    /// The parameter values of sample `k`: each key's distribution at its uniform draw
    /// ([`uniform_draw`]), by the inverse CDF.
    pub fn params(&self, seed: u64, k: usize) -> Vec<f64> {
        self.keys
            .iter()
            .enumerate()
            .map(|(j, (_, d))| d.sample(uniform_draw(seed, k, j)))
            .collect()
    }

    fn scenario_opt(
        &self,
        values: &[Option<f64>],
        tension_min_n: Option<f64>,
    ) -> Result<Scenario, ScenarioError> {
        let mut sets: Vec<Assignment> = self
            .keys
            .iter()
            .zip(values)
            .filter_map(|((key, _), v)| {
                v.map(|value| Assignment {
                    key: format!("{PLANT_TABLE}.{key}"),
                    value,
                    origin: format!("uncertainty.{key}"),
                })
            })
            .collect();
        if let Some(t) = tension_min_n {
            sets.push(Assignment {
                key: "limits.tension_min_n".into(),
                value: t,
                origin: "the margin search's limits.tension_min_n".into(),
            });
        }
        self.edit.scenario(&sets)
    }

    /// The scenario of one sample (`values` in key order), with the planner's lower tension bound
    /// replaced when `tension_min_n` is given.
    pub fn scenario(&self, values: &[f64], tension_min_n: Option<f64>) -> Result<Scenario, ScenarioError> {
        let v: Vec<Option<f64>> = values.iter().map(|&x| Some(x)).collect();
        self.scenario_opt(&v, tension_min_n)
    }

    /// The nominal scenario with the planner's lower tension bound replaced.
    pub fn nominal(&self, tension_min_n: Option<f64>) -> Result<Scenario, ScenarioError> {
        match tension_min_n {
            None => Ok(self.edit.base.clone()),
            Some(_) => self.scenario_opt(&vec![None; self.keys.len()], tension_min_n),
        }
    }

    /// Simulate `plan` (the nominal plan) on the plant of each sample in `indices`, in parallel;
    /// `progress` is told after each. With `series = Some(stride)`, the tracking error at every
    /// `stride`-th control tick is kept too (for the quantiles over time; [`Study::series_stride`]).
    pub fn run<P: NominalPlan>(
        &self,
        plan: &P,
        seed: u64,
        indices: std::ops::Range<usize>,
        tension_min_n: Option<f64>,
        series: Option<usize>,
        progress: &(dyn Fn() + Sync),
    ) -> Vec<(Record, Vec<f64>)> {
        indices
            .into_par_iter()
            .map(|k| {
                let values = self.params(seed, k);
                let mut rec = ErrorSeries {
                    stride: series.unwrap_or(1).max(1),
                    ..ErrorSeries::default()
                };
                let outcome = self.scenario(&values, tension_min_n).and_then(|sc| {
                    if series.is_some() {
                        simulate_sample(&sc, plan, &mut rec)
                    } else {
                        simulate_sample(&sc, plan, &mut taut_sim::NullRecorder)
                    }
                });
                progress();
                let record = match outcome {
                    Ok(s) => Record {
                        index: k,
                        params: values,
                        slack: (1..=s.tension_min_n.len())
                            .map(|c| s.slack_events.iter().any(|e| e.cable == c))
                            .collect(),
                        tension_min_n: Some(s.tension_min_n),
                        tracking_error_max_m: Some(s.tracking_error_max_m),
                        orientation_error_max_rad: s.orientation_error_max_rad,
                        error: None,
                        checks: s.checks.iter().map(|c| (c.name.clone(), c.passed)).collect(),
                    },
                    Err(e) => Record {
                        index: k,
                        params: values,
                        tension_min_n: None,
                        slack: vec![false; self.base().robot.cable_count()],
                        tracking_error_max_m: None,
                        orientation_error_max_rad: None,
                        error: Some(part::short_error(cause(&e))),
                        checks: BTreeMap::new(),
                    },
                };
                (record, rec.error_m)
            })
            .collect()
    }
}

/// Simulate `plan` on the scenario's plant (world and encoders from `sc.plant`), controlled with
/// its nominal model `sc.robot`, and judge it by the scenario's checks.
pub fn simulate_sample(
    sc: &Scenario,
    plan: &dyn NominalPlan,
    recorder: &mut dyn Recorder,
) -> Result<RunSummary, ScenarioError> {
    plan.simulate(sc, recorder)
}

/// The message of a scenario error without the file name (every sample has the same file).
fn cause(e: &ScenarioError) -> String {
    let s = e.to_string();
    s.split_once(": ").map(|(_, r)| r.to_string()).unwrap_or(s)
}

/// The true tracking error `|x_planned - x_true|` at every `stride`-th control tick, m.
#[derive(Default)]
struct ErrorSeries {
    stride: usize,
    ticks: usize,
    error_m: Vec<f64>,
}

impl Recorder for ErrorSeries {
    fn tick(&mut self, s: &TickSample) {
        if self.ticks % self.stride == 0 {
            self.error_m.push((s.planned_x_m - s.true_x_m).norm());
        }
        self.ticks += 1;
    }
}

/// Samples of the `checks.slack_probability_max` study when `checks.robust_samples` is unset.
pub const CHECK_SAMPLES: usize = 32;

/// `checks.slack_probability_max` of the scenario at `path` (loaded as `sc`): a study of
/// `checks.robust_samples` samples (seed 1) passes when the upper end of its 95 % Wilson interval
/// is at most the limit. `None` when the check is not configured.
pub fn check(path: &Path, sc: &Scenario) -> Result<Option<crate::checks::CheckOutcome>, String> {
    let Some(limit) = sc.spec.checks.slack_probability_max else {
        return Ok(None);
    };
    let n = sc.spec.checks.robust_samples.unwrap_or(CHECK_SAMPLES);
    let study = Study::load(path).map_err(|e| format!("checks.slack_probability_max: {e}"))?;
    let plan = Nominal::of(study.base()).map_err(|e| e.to_string())?;
    let recs: Vec<Record> = study
        .run(&plan, 1, 0..n, None, None, &|| {})
        .into_iter()
        .map(|r| r.0)
        .collect();
    Ok(Some(slack_check(&recs, limit)))
}

/// The outcome of `checks.slack_probability_max` on `records`: the value is the upper end of the
/// 95 % Wilson interval of P(slack) (a sample that could not run counts as slack).
pub fn slack_check(records: &[Record], limit: f64) -> crate::checks::CheckOutcome {
    let k = records
        .iter()
        .filter(|r| r.error.is_some() || r.slack.iter().any(|&s| s))
        .count();
    let hi = stats::wilson_interval(k, records.len(), stats::Z95)[1];
    crate::checks::CheckOutcome {
        name: "slack_probability_max".into(),
        passed: hi <= limit,
        value: serde_json::json!(hi),
        limit: serde_json::json!(limit),
    }
}

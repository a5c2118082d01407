//! `taut robust`: Monte Carlo over plant uncertainty. Each sample is the scenario with every
//! `[uncertainty]` key drawn and written into its `[plant]` table; the nominal plan (the planner
//! and the controller keep the nominal model) is simulated on each sampled plant, and the study
//! reports the probability that a cable goes slack (Wilson 95 % interval), quantiles of the
//! minimum tensions and of the tracking error, and the worst sample with the command that
//! replays it.

pub mod command;
pub mod dist;
pub mod margin;
pub mod plots;
pub mod spec;
pub mod stats;
pub mod summary;

use crate::scenario::{Scenario, ScenarioError};
use crate::summary::RunSummary;
use crate::sweep::set_key;
use dist::Distribution;
use rayon::prelude::*;
use serde::{Deserialize, Serialize};
use spec::{UncertaintyError, PLANT_TABLE};
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
pub use summary::{replay_command, summarize, CableStats, Summary, Worst, Q3};
use taut_planner::Plan;
use taut_sim::rng::{splitmix64, Rng};
use taut_sim::{Recorder, TickSample};
use thiserror::Error;

/// Most samples of a study.
pub const MAX_SAMPLES: usize = 10_000_000;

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
    doc: toml::Table,
    /// The file as given on the command line (samples load as if they were this file).
    pub path: PathBuf,
    /// The nominal scenario.
    pub base: Scenario,
    /// The distributions, in sorted key order.
    pub keys: Vec<(String, Distribution)>,
}

impl Study {
    /// Load the scenario and check its `[uncertainty]` table: every key must be a `[plant]` key
    /// and the scenario must load with the key at both ends of its distribution's support
    /// (infinite ends as `-+f64::MAX`), so no sample can be an invalid plant.
    pub fn load(path: &Path) -> Result<Study, RobustError> {
        let file = path.display().to_string();
        let text = std::fs::read_to_string(path).map_err(|e| ScenarioError::Io {
            file: file.clone(),
            reason: e.to_string(),
        })?;
        let base = Scenario::load_text(&text, path)?;
        let doc: toml::Table = toml::from_str(&text).map_err(|e: toml::de::Error| ScenarioError::Syntax {
            file: file.clone(),
            message: e.to_string(),
        })?;
        let keys: Vec<(String, Distribution)> = spec::parse(&base.spec.uncertainty)?.into_iter().collect();
        if keys.is_empty() {
            return Err(RobustError::Empty { file });
        }
        let study = Study {
            doc,
            path: path.to_path_buf(),
            base,
            keys,
        };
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
        let mut doc = self.doc.clone();
        let bad = |reason: String| ScenarioError::Syntax {
            file: self.path.display().to_string(),
            message: reason,
        };
        for ((key, _), v) in self.keys.iter().zip(values) {
            if let Some(v) = v {
                set_key(&mut doc, &format!("{PLANT_TABLE}.{key}"), *v).map_err(bad)?;
            }
        }
        if let Some(t) = tension_min_n {
            set_key(&mut doc, "limits.tension_min_n", t).map_err(bad)?;
        }
        let text = toml::to_string(&doc).map_err(|e| bad(e.to_string()))?;
        Scenario::load_text(&text, &self.path)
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
            None => Ok(self.base.clone()),
            Some(_) => self.scenario_opt(&vec![None; self.keys.len()], tension_min_n),
        }
    }

    /// Simulate `plan` (the nominal plan) on the plant of each sample in `indices`, in parallel;
    /// `progress` is told after each. With `series`, the tracking error at every control tick is
    /// kept too (for the quantiles over time).
    pub fn run(
        &self,
        plan: &Plan,
        seed: u64,
        indices: std::ops::Range<usize>,
        tension_min_n: Option<f64>,
        series: bool,
        progress: &(dyn Fn() + Sync),
    ) -> Vec<(Record, Vec<f64>)> {
        indices
            .into_par_iter()
            .map(|k| {
                let values = self.params(seed, k);
                let mut rec = ErrorSeries::default();
                let outcome = self.scenario(&values, tension_min_n).and_then(|sc| {
                    if series {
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
                        error: None,
                    },
                    Err(e) => Record {
                        index: k,
                        params: values,
                        tension_min_n: None,
                        slack: vec![false; self.base.robot.cable_count()],
                        tracking_error_max_m: None,
                        error: Some(cause(&e)),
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
    plan: &Plan,
    recorder: &mut dyn Recorder,
) -> Result<RunSummary, ScenarioError> {
    let result =
        taut_sim::simulate_plant(&sc.plant, &sc.robot, plan, &sc.run, recorder).map_err(|source| {
            ScenarioError::Sim {
                file: sc.file.clone(),
                source,
            }
        })?;
    Ok(RunSummary::new(plan, &result, sc.run.sim().dt_s, &sc.spec.checks))
}

/// The message of a scenario error without the file name (every sample has the same file).
fn cause(e: &ScenarioError) -> String {
    let s = e.to_string();
    s.split_once(": ").map(|(_, r)| r.to_string()).unwrap_or(s)
}

/// The true tracking error `|x_planned - x_true|` at every control tick, m.
#[derive(Default)]
struct ErrorSeries {
    time_s: Vec<f64>,
    error_m: Vec<f64>,
}

impl Recorder for ErrorSeries {
    fn tick(&mut self, s: &TickSample) {
        self.time_s.push(s.time_s);
        self.error_m.push((s.planned_x_m - s.true_x_m).norm());
    }
}

/// Numbers of a partial result as strings in Rust's shortest round-trip form, read back with
/// `str::parse` (exact): a JSON number read by serde_json can be one ulp off, and a merged
/// study must give the unsharded summary bit for bit.
mod exact {
    use serde::{Deserialize, Deserializer, Serialize, Serializer};

    fn text(x: f64) -> String {
        format!("{x:?}")
    }
    fn num<E: serde::de::Error>(s: &str) -> Result<f64, E> {
        s.parse().map_err(|_| E::custom(format!("{s:?} is not a number")))
    }
    pub mod vec {
        use super::*;
        pub fn serialize<S: Serializer>(v: &[f64], s: S) -> Result<S::Ok, S::Error> {
            v.iter().map(|&x| text(x)).collect::<Vec<_>>().serialize(s)
        }
        pub fn deserialize<'de, D: Deserializer<'de>>(d: D) -> Result<Vec<f64>, D::Error> {
            Vec::<String>::deserialize(d)?.iter().map(|x| num(x)).collect()
        }
    }
    pub mod opt {
        use super::*;
        pub fn serialize<S: Serializer>(v: &Option<f64>, s: S) -> Result<S::Ok, S::Error> {
            v.map(text).serialize(s)
        }
        pub fn deserialize<'de, D: Deserializer<'de>>(d: D) -> Result<Option<f64>, D::Error> {
            Option::<String>::deserialize(d)?.map(|x| num(&x)).transpose()
        }
    }
    pub mod opt_vec {
        use super::*;
        pub fn serialize<S: Serializer>(v: &Option<Vec<f64>>, s: S) -> Result<S::Ok, S::Error> {
            v.as_ref()
                .map(|p| p.iter().map(|x| text(*x)).collect::<Vec<_>>())
                .serialize(s)
        }
        pub fn deserialize<'de, D: Deserializer<'de>>(d: D) -> Result<Option<Vec<f64>>, D::Error> {
            match Option::<Vec<String>>::deserialize(d)? {
                None => Ok(None),
                Some(v) => v
                    .iter()
                    .map(|x| num(x))
                    .collect::<Result<Vec<f64>, _>>()
                    .map(Some),
            }
        }
    }
}

/// What one sample gave: the raw record that shards write and `merge` reads.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Record {
    /// The sample's index k in `0..samples`.
    pub index: usize,
    /// Its parameter values, in sorted key order.
    #[serde(with = "exact::vec")]
    pub params: Vec<f64>,
    /// Minimum simulated tension of each cable, N (none if the sample could not run).
    #[serde(with = "exact::opt_vec")]
    pub tension_min_n: Option<Vec<f64>>,
    /// Whether each cable went slack.
    pub slack: Vec<bool>,
    #[serde(with = "exact::opt")]
    pub tracking_error_max_m: Option<f64>,
    /// Why the sample could not run.
    pub error: Option<String>,
}

/// What identifies a study: a shard's records merge only with the same study's.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Meta {
    /// Scenario name.
    pub scenario: String,
    /// The scenario file as given on the command line.
    pub file: String,
    pub seed: u64,
    pub samples: usize,
    /// The uncertain `[plant]` keys, sorted.
    pub keys: Vec<String>,
}

/// A shard's output: the study's identity, its slice and its raw records.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Partial {
    pub taut_robust_partial: u32,
    pub meta: Meta,
    /// `[K, N]`.
    pub shard: [usize; 2],
    pub records: Vec<Record>,
}

/// Merge shards of one study: same identity, and together every sample exactly once.
pub fn merge(parts: &[(String, Partial)]) -> Result<(Meta, Vec<Record>), String> {
    let (first_name, first) = parts.first().ok_or("no partial results given")?;
    let meta = first.meta.clone();
    let mut seen = vec![false; meta.samples];
    let mut records = Vec::with_capacity(meta.samples);
    for (name, p) in parts {
        if p.meta != meta {
            return Err(format!(
                "{name}: a shard of another study than {first_name} (scenario, file, seed, samples or keys differ)"
            ));
        }
        for r in &p.records {
            if r.index >= meta.samples || seen[r.index] {
                return Err(format!(
                    "{name}: sample {} is out of range or given twice",
                    r.index
                ));
            }
            seen[r.index] = true;
            records.push(r.clone());
        }
    }
    if let Some(k) = seen.iter().position(|s| !s) {
        let missing = seen.iter().filter(|s| !**s).count();
        return Err(format!(
            "{missing} of {} samples are missing (the first is {k}): give every shard",
            meta.samples
        ));
    }
    Ok((meta, records))
}

/// `KEY=V` of `taut run --set`.
fn parse_set(s: &str) -> Result<(String, f64), String> {
    let (k, v) = s
        .split_once('=')
        .ok_or_else(|| format!("--set {s:?}: expected KEY=V, e.g. plant.payload_mass_kg=2.1"))?;
    let v: f64 = v
        .trim()
        .parse()
        .ok()
        .filter(|x: &f64| x.is_finite())
        .ok_or_else(|| format!("--set {s:?}: the value {v:?} is not a finite number"))?;
    let k = k.trim();
    if k.is_empty() || k.split('.').any(|p| p.is_empty()) {
        return Err(format!(
            "--set {s:?}: the key must be a dotted scenario key such as plant.payload_mass_kg"
        ));
    }
    Ok((k.to_string(), v))
}

/// The scenario at `path` with each `KEY=V` of `sets` written into it first (`taut run --set`,
/// the replay of a `taut robust` sample): loaded exactly like a sample of a study.
pub fn load_with_sets(path: &Path, sets: &[String]) -> anyhow::Result<Scenario> {
    let file = path.display().to_string();
    let text = std::fs::read_to_string(path).map_err(|e| ScenarioError::Io {
        file: file.clone(),
        reason: e.to_string(),
    })?;
    let mut doc: toml::Table = toml::from_str(&text).map_err(|e: toml::de::Error| ScenarioError::Syntax {
        file: file.clone(),
        message: e.to_string(),
    })?;
    for s in sets {
        let (k, v) = parse_set(s).map_err(anyhow::Error::msg)?;
        set_key(&mut doc, &k, v).map_err(|e| anyhow::anyhow!("--set {s:?}: {e}"))?;
    }
    let text = toml::to_string(&doc)?;
    Ok(Scenario::load_text(&text, path)?)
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
    let plan = study.base.plan().map_err(|e| e.to_string())?;
    let recs: Vec<Record> = study
        .run(&plan, 1, 0..n, None, false, &|| {})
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

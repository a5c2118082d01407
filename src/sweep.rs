//! `taut sweep`: grid or Monte Carlo runs over numeric scenario keys, in parallel, sharded.

use crate::output::Csv;
use crate::run::run_scenario;
use crate::scenario::{Scenario, ScenarioError};
use crate::summary::RunSummary;
use rayon::prelude::*;
use std::path::{Path, PathBuf};
use taut_sim::rng::splitmix64 as splitmix;
use thiserror::Error;

/// Most runs of a grid.
pub const MAX_GRID_RUNS: usize = 1_000_000;
/// Most Monte Carlo samples.
pub const MAX_SAMPLES: usize = 10_000_000;

/// A sweep that cannot start.
#[derive(Debug, Error)]
pub enum SweepError {
    #[error("--samples {0}: must be between 1 and {MAX_SAMPLES}")]
    Samples(usize),
    #[error(
        "--vary: the scenario with {keys} is not valid (positions refer to the modified copy): {reason}"
    )]
    Corner { keys: String, reason: String },
    #[error(
        "--vary: the grid has {runs} runs (the product of the n's); at most {MAX_GRID_RUNS}: use fewer points, \
         or --samples N for Monte Carlo"
    )]
    Grid { runs: String },
    #[error(transparent)]
    Scenario(Box<ScenarioError>),
}

impl From<ScenarioError> for SweepError {
    fn from(e: ScenarioError) -> Self {
        SweepError::Scenario(Box::new(e))
    }
}

/// One `--vary key=a..b:n`.
#[derive(Debug, Clone, PartialEq)]
pub struct Vary {
    /// Dotted key in the scenario file, e.g. `overrides.payload_mass_kg`.
    pub key: String,
    pub from: f64,
    pub to: f64,
    /// Grid points (ignored in Monte Carlo mode).
    pub n: usize,
}

impl std::str::FromStr for Vary {
    type Err = String;
    /// `key=a..b:n` (grid of n points from a to b; n = 1 means a) or `key=a..b` (n = 2: a and b).
    /// Monte Carlo ignores n and samples uniformly in [a, b].
    fn from_str(s: &str) -> Result<Self, String> {
        let usage = "expected key=a..b:n, e.g. overrides.payload_mass_kg=1.5..2.5:5";
        let (key, range) = s
            .split_once('=')
            .ok_or_else(|| format!("--vary {s:?}: {usage}"))?;
        let (range, n) = match range.split_once(':') {
            Some((r, n)) => (
                r,
                n.trim()
                    .parse::<usize>()
                    .map_err(|_| format!("--vary {s:?}: n = {n:?} is not a whole number; {usage}"))?,
            ),
            None => (range, 2),
        };
        let (a, b) = range
            .split_once("..")
            .ok_or_else(|| format!("--vary {s:?}: {usage}"))?;
        let num = |x: &str| x.trim().parse::<f64>().ok().filter(|v| v.is_finite());
        let (from, to) = match (num(a), num(b)) {
            (Some(a), Some(b)) => (a, b),
            _ => return Err(format!("--vary {s:?}: a and b must be finite numbers; {usage}")),
        };
        let key = key.trim().to_string();
        if key.is_empty() || key.split('.').any(|p| p.is_empty()) {
            return Err(format!(
                "--vary {s:?}: the key must be a dotted scenario key such as controller.kp_per_s2"
            ));
        }
        if n == 0 || n > 100_000 {
            return Err(format!("--vary {s:?}: n = {n} must be between 1 and 100000"));
        }
        Ok(Vary { key, from, to, n })
    }
}

/// `K/N`: run only the K-th (1-based) of N contiguous slices.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Shard {
    pub k: usize,
    pub n: usize,
}

impl std::str::FromStr for Shard {
    type Err = String;
    fn from_str(s: &str) -> Result<Self, String> {
        let err = || format!("--shard {s:?}: expected K/N with 1 <= K <= N, e.g. 2/8");
        let (k, n) = s.split_once('/').ok_or_else(err)?;
        let (k, n) = (
            k.trim().parse::<usize>().map_err(|_| err())?,
            n.trim().parse::<usize>().map_err(|_| err())?,
        );
        if k == 0 || n == 0 || k > n {
            return Err(err());
        }
        Ok(Shard { k, n })
    }
}

impl Shard {
    /// The index range of this slice of `total` runs.
    pub fn range(&self, total: usize) -> std::ops::Range<usize> {
        (self.k - 1) * total / self.n..self.k * total / self.n
    }
}

/// The parameter values of every run: a grid (row-major, last key fastest) or `samples` uniform
/// draws.
pub fn design(vary: &[Vary], samples: Option<usize>, seed: u64) -> Vec<Vec<f64>> {
    match samples {
        Some(n) => (0..n)
            .map(|i| {
                vary.iter()
                    .enumerate()
                    .map(|(j, v)| {
                        let r = splitmix(seed ^ splitmix((i as u64) << 8 | j as u64));
                        let u = (r >> 11) as f64 / (1u64 << 53) as f64;
                        v.from + u * (v.to - v.from)
                    })
                    .collect()
            })
            .collect(),
        None => {
            let mut runs = vec![Vec::new()];
            for v in vary {
                let vals: Vec<f64> = (0..v.n)
                    .map(|k| {
                        if v.n == 1 {
                            v.from
                        } else {
                            v.from + (v.to - v.from) * k as f64 / (v.n - 1) as f64
                        }
                    })
                    .collect();
                runs = runs
                    .into_iter()
                    .flat_map(|r| {
                        vals.iter().map(move |&x| {
                            let mut r2 = r.clone();
                            r2.push(x);
                            r2
                        })
                    })
                    .collect();
            }
            runs
        }
    }
}

/// Set a dotted key in a TOML document, creating tables as needed.
pub fn set_key(doc: &mut toml::Table, key: &str, value: f64) -> Result<(), String> {
    let parts: Vec<&str> = key.split('.').collect();
    let mut t = doc;
    for p in &parts[..parts.len() - 1] {
        let entry = t
            .entry(p.to_string())
            .or_insert_with(|| toml::Value::Table(toml::Table::new()));
        t = entry
            .as_table_mut()
            .ok_or_else(|| format!("`{key}`: `{p}` is not a table in the scenario"))?;
    }
    let last = parts[parts.len() - 1];
    // whole numbers go in as integers, which integer keys (grid_points, seed) need and float keys
    // accept
    let v = if value.fract() == 0.0 && value.abs() < 9.0e15 {
        toml::Value::Integer(value as i64)
    } else {
        toml::Value::Float(value)
    };
    t.insert(last.to_string(), v);
    Ok(())
}

/// One run's row: its index in the design, its values and what it gave.
#[derive(Debug, Clone)]
pub struct SweepRow {
    pub index: usize,
    pub values: Vec<f64>,
    pub outcome: Result<RunSummary, String>,
}

/// A scenario file and the keys to vary in it, checked: the file loads, and so do the copies at
/// both corners of the ranges (all `from`, all `to`).
#[derive(Debug, Clone)]
pub struct Sweep {
    base: toml::Table,
    path: PathBuf,
    /// The number of cables of the scenario's robot (the CSV's per-cable columns).
    cables: usize,
    pub vary: Vec<Vary>,
}

impl Sweep {
    /// Check the file, both corners and the size of the design (`samples` draws, or the grid).
    pub fn new(path: &Path, vary: Vec<Vary>, samples: Option<usize>) -> Result<Sweep, SweepError> {
        if let Some(n) = samples {
            if !(1..=MAX_SAMPLES).contains(&n) {
                return Err(SweepError::Samples(n));
            }
        }
        let file = path.display().to_string();
        let text = std::fs::read_to_string(path).map_err(|e| ScenarioError::Io {
            file: file.clone(),
            reason: e.to_string(),
        })?;
        let cables = Scenario::load_text(&text, path)?.robot.cable_count();
        let base = toml::from_str(&text).map_err(|e: toml::de::Error| ScenarioError::Syntax {
            file,
            message: e.to_string(),
        })?;
        let sweep = Sweep {
            base,
            path: path.to_path_buf(),
            cables,
            vary,
        };
        let corners = [
            sweep.vary.iter().map(|v| v.from).collect::<Vec<_>>(),
            sweep.vary.iter().map(|v| v.to).collect(),
        ];
        for c in &corners {
            sweep.scenario(c).map_err(|reason| SweepError::Corner {
                keys: sweep.assignments(c),
                reason,
            })?;
        }
        if samples.is_none() {
            let total = sweep.vary.iter().try_fold(1usize, |acc, v| acc.checked_mul(v.n));
            if total.is_none_or(|t| t > MAX_GRID_RUNS) {
                return Err(SweepError::Grid {
                    runs: total
                        .map(|t| t.to_string())
                        .unwrap_or_else(|| "more than 2^64".into()),
                });
            }
        }
        Ok(sweep)
    }

    /// `key = value, ...` of one run.
    fn assignments(&self, values: &[f64]) -> String {
        self.vary
            .iter()
            .zip(values)
            .map(|(v, x)| format!("{} = {x}", v.key))
            .collect::<Vec<_>>()
            .join(", ")
    }

    /// The scenario of one run: the file with the varied keys set to `values`.
    pub fn scenario(&self, values: &[f64]) -> Result<Scenario, String> {
        let mut doc = self.base.clone();
        for (v, &x) in self.vary.iter().zip(values) {
            set_key(&mut doc, &v.key, x)?;
        }
        let text = toml::to_string(&doc).map_err(|e| e.to_string())?;
        Scenario::load_text(&text, &self.path).map_err(|e| e.to_string())
    }

    /// Run the selected runs `(index, values)` in parallel; `progress` is told after each.
    pub fn run(&self, runs: &[(usize, Vec<f64>)], progress: &(dyn Fn() + Sync)) -> Vec<SweepRow> {
        runs.par_iter()
            .map(|(index, values)| {
                let outcome = self.scenario(values).and_then(|sc| {
                    run_scenario(&sc, &mut taut_sim::NullRecorder)
                        .map(|o| o.summary)
                        .map_err(|e| e.to_string())
                });
                progress();
                SweepRow {
                    index: *index,
                    values: values.clone(),
                    outcome,
                }
            })
            .collect()
    }

    /// One CSV row per run (header when `header`).
    pub fn csv(&self, rows: &[SweepRow], header: bool) -> Csv {
        let mut cols = vec!["run".to_string()];
        cols.extend(self.vary.iter().map(|v| v.key.clone()));
        let m = self.cables;
        cols.extend(["passed", "tf_s", "tracking_error_max_m", "tracking_error_rms_m"].map(String::from));
        cols.extend((1..=m).map(|i| format!("tension_min{i}_n")));
        cols.extend((1..=m).map(|i| format!("tension_max{i}_n")));
        cols.push("slack_events".into());
        cols.extend((1..=m).map(|i| format!("torque_max{i}_nm")));
        cols.push("error".into());
        let mut c = if header {
            Csv::new(&cols.iter().map(|s| s.as_str()).collect::<Vec<_>>())
        } else {
            Csv::default()
        };
        for r in rows {
            let mut line = r.index.to_string();
            for v in &r.values {
                line += &format!(",{v}");
            }
            match &r.outcome {
                Ok(o) => {
                    line += &format!(
                        ",{},{},{},{}",
                        o.passed, o.tf_s, o.tracking_error_max_m, o.tracking_error_rms_m
                    );
                    for v in o.tension_min_n.iter().chain(&o.tension_max_n) {
                        line += &format!(",{v}");
                    }
                    line += &format!(",{}", o.slack_events.len());
                    for v in &o.torque_max_nm {
                        line += &format!(",{v}");
                    }
                    line.push(',');
                }
                Err(e) => {
                    line += ",false";
                    line += &",".repeat(3 + 3 * m + 2);
                    line += &format!("\"{}\"", e.replace('"', "'").replace('\n', " "));
                }
            }
            c.raw(&line);
        }
        c
    }

    /// The worst cases of a sweep.
    pub fn summary(&self, rows: &[SweepRow]) -> String {
        let ok: Vec<(&SweepRow, &RunSummary)> = rows
            .iter()
            .filter_map(|r| r.outcome.as_ref().ok().map(|o| (r, o)))
            .collect();
        let errors = rows.len() - ok.len();
        let failed = ok.iter().filter(|(_, o)| !o.passed).count();
        let fmt_vals = |r: &SweepRow| {
            self.vary
                .iter()
                .zip(&r.values)
                .map(|(v, x)| format!("{} = {x:.6}", v.key))
                .collect::<Vec<_>>()
                .join(", ")
        };
        let mut s = format!(
            "{} runs: {} passed, {failed} failed their checks, {errors} could not run\n",
            rows.len(),
            ok.len() - failed
        );
        if let Some((r, o)) = ok
            .iter()
            .min_by(|a, b| a.1.lowest_tension().0.total_cmp(&b.1.lowest_tension().0))
        {
            let (t, cable) = o.lowest_tension();
            s += &format!(
                "worst min tension     {t:.3} N (cable {cable}) at run {} ({})\n",
                r.index,
                fmt_vals(r)
            );
        }
        if let Some((r, o)) = ok
            .iter()
            .max_by(|a, b| a.1.tracking_error_max_m.total_cmp(&b.1.tracking_error_max_m))
        {
            s += &format!(
                "worst tracking error  {:.4} mm at run {} ({})\n",
                o.tracking_error_max_m * 1e3,
                r.index,
                fmt_vals(r)
            );
        }
        for r in rows.iter().filter(|r| r.outcome.is_err()).take(3) {
            s += &format!(
                "could not run {} ({}): {}\n",
                r.index,
                fmt_vals(r),
                r.outcome.as_ref().err().map(|e| e.as_str()).unwrap_or("")
            );
        }
        s
    }
}

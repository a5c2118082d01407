//! `taut sweep`: grid or Monte Carlo runs over numeric scenario keys, in parallel, sharded.
//! The design is computed run by run from its index (nothing is sized by the number of runs), and
//! runs go in chunks whose rows are written as they finish, so memory does not grow with a sweep.

pub use crate::design::{Design, Shard, Vary};
use crate::edit::{Assignment, Editable};
use crate::message::count;
use crate::output::Csv;
use crate::run_body::run_any;
use crate::scenario::{Scenario, ScenarioError};
use crate::summary::RunSummary;
use rayon::prelude::*;
use std::path::Path;
use thiserror::Error;

pub use crate::design::{MAX_GRID_RUNS, MAX_SAMPLES};
/// Runs simulated together before their rows are written.
pub const CHUNK: usize = 1024;

/// A sweep that cannot start.
#[derive(Debug, Error)]
pub enum SweepError {
    #[error("--samples {0}: must be between 1 and {MAX_SAMPLES}")]
    Samples(usize),
    #[error("--vary: the scenario with {keys} is not valid: {reason}")]
    Corner { keys: String, reason: String },
    #[error(
        "--vary: the grid has {runs} runs (the product of the n's); at most {MAX_GRID_RUNS}: use fewer points, \
         or --samples N for Monte Carlo"
    )]
    Grid { runs: String },
    #[error("--vary {key}: the key is varied twice (each key once, with one range)")]
    Twice { key: String },
    #[error(transparent)]
    Scenario(Box<ScenarioError>),
}

impl From<ScenarioError> for SweepError {
    fn from(e: ScenarioError) -> Self {
        SweepError::Scenario(Box::new(e))
    }
}

/// A numeric output of a sweep's run: its CSV column (`{stem}{suffix}`, or `{stem}{i}{suffix}`
/// for each cable `i` from 1), what the figures call it, its unit there and the factor from the
/// CSV's SI value to that unit. The CSV and the figures of `taut sweep` read this one list.
#[derive(Debug, Clone, Copy)]
pub struct Output {
    pub stem: &'static str,
    pub suffix: &'static str,
    pub label: &'static str,
    pub unit: &'static str,
    pub scale: f64,
    pub per_cable: bool,
    /// The payloads that have the output (its column).
    pub only: Only,
    /// The value, or every cable's value.
    pub values: fn(&RunSummary) -> Vec<f64>,
}

impl Output {
    /// The CSV columns: one, or one per cable of `m`.
    pub fn columns(&self, m: usize) -> Vec<String> {
        if self.per_cable {
            (1..=m)
                .map(|i| format!("{}{i}{}", self.stem, self.suffix))
                .collect()
        } else {
            vec![format!("{}{}", self.stem, self.suffix)]
        }
    }
}

/// Which robots' runs have an output.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Only {
    /// Every robot's.
    Every,
    /// A rigid body's, free or on a passive chain (an orientation).
    Body,
    /// A payload's on a passive chain (joint angles).
    Chain,
}

/// The numeric outputs of a run of `robot`'s payload, in the CSV's order.
pub fn outputs(robot: &taut_robot::Robot) -> impl Iterator<Item = &'static Output> {
    let chain = robot.params.chain.is_some();
    let body = robot.params.payload.body.is_some();
    OUTPUTS.iter().filter(move |o| match o.only {
        Only::Every => true,
        Only::Body => body,
        Only::Chain => chain,
    })
}

/// Every numeric output of a run, in the CSV's order ([`outputs`] selects a payload's).
pub const OUTPUTS: [Output; 10] = [
    Output {
        stem: "tf",
        suffix: "_s",
        label: "plan duration tf",
        unit: "s",
        scale: 1.0,
        per_cable: false,
        only: Only::Every,
        values: |o| vec![o.tf_s],
    },
    Output {
        stem: "tracking_error_max",
        suffix: "_m",
        label: "max tracking error",
        unit: "mm",
        scale: 1e3,
        per_cable: false,
        only: Only::Every,
        values: |o| vec![o.tracking_error_max_m],
    },
    Output {
        stem: "tracking_error_rms",
        suffix: "_m",
        label: "rms tracking error",
        unit: "mm",
        scale: 1e3,
        per_cable: false,
        only: Only::Every,
        values: |o| vec![o.tracking_error_rms_m],
    },
    Output {
        stem: "orientation_error_max",
        suffix: "_rad",
        label: "max orientation error",
        unit: "mrad",
        scale: 1e3,
        per_cable: false,
        only: Only::Body,
        values: |o| vec![o.orientation_error_max_rad.unwrap_or(f64::NAN)],
    },
    Output {
        stem: "joint_error_max",
        suffix: "_rad",
        label: "max joint error",
        unit: "mrad",
        scale: 1e3,
        per_cable: false,
        only: Only::Chain,
        values: |o| vec![o.joint_error_max_rad.unwrap_or(f64::NAN)],
    },
    Output {
        stem: "tension_min",
        suffix: "_n",
        label: "min tension",
        unit: "N",
        scale: 1.0,
        per_cable: true,
        only: Only::Every,
        values: |o| o.tension_min_n.clone(),
    },
    Output {
        stem: "tension_max",
        suffix: "_n",
        label: "max tension",
        unit: "N",
        scale: 1.0,
        per_cable: true,
        only: Only::Every,
        values: |o| o.tension_max_n.clone(),
    },
    Output {
        stem: "slack_events",
        suffix: "",
        label: "slack events",
        unit: "count",
        scale: 1.0,
        per_cable: false,
        only: Only::Every,
        values: |o| vec![o.slack_events.len() as f64],
    },
    Output {
        stem: "torque_max",
        suffix: "_nm",
        label: "max motor torque",
        unit: "N m",
        scale: 1.0,
        per_cable: true,
        only: Only::Every,
        values: |o| o.torque_max_nm.clone(),
    },
    Output {
        stem: "estimated_tension_min",
        suffix: "_n",
        label: "min tension, drives' estimate",
        unit: "N",
        scale: 1.0,
        per_cable: true,
        only: Only::Every,
        values: |o| o.estimated_tension_min_n.clone(),
    },
];

/// One run's row: its index in the design, its values and what it gave.
#[derive(Debug, Clone)]
pub struct SweepRow {
    pub index: usize,
    pub values: Vec<f64>,
    pub outcome: Result<RunSummary, String>,
}

/// A scenario file and the keys to vary in it, checked: the file loads, each key is varied once,
/// and the copies at both corners of the ranges (all `from`, all `to`) load.
#[derive(Debug, Clone)]
pub struct Sweep {
    edit: Editable,
    pub vary: Vec<Vary>,
}

impl Sweep {
    /// Check the file, the keys, both corners and the size of the design (`samples` draws, or the
    /// grid).
    pub fn new(path: &Path, vary: Vec<Vary>, samples: Option<usize>) -> Result<Sweep, SweepError> {
        Self::from_editable(Editable::load(path)?, vary, samples)
    }

    /// [`Sweep::new`] of a scenario already loaded (from text, say).
    pub fn from_editable(
        edit: Editable,
        vary: Vec<Vary>,
        samples: Option<usize>,
    ) -> Result<Sweep, SweepError> {
        Self::check_design(&vary, samples)?;
        Self::checked(edit, vary)
    }

    fn check_design(vary: &[Vary], samples: Option<usize>) -> Result<(), SweepError> {
        if let Some(n) = samples {
            if !(1..=MAX_SAMPLES).contains(&n) {
                return Err(SweepError::Samples(n));
            }
        }
        for (i, v) in vary.iter().enumerate() {
            if vary[..i].iter().any(|w| w.key == v.key) {
                return Err(SweepError::Twice { key: v.key.clone() });
            }
        }
        if samples.is_none() {
            let total = vary.iter().try_fold(1usize, |acc, v| acc.checked_mul(v.n));
            if total.is_none_or(|t| t > MAX_GRID_RUNS) {
                return Err(SweepError::Grid {
                    runs: total
                        .map(|t| t.to_string())
                        .unwrap_or_else(|| "more than 2^64".into()),
                });
            }
        }
        Ok(())
    }

    /// The sweep of `edit`, its corners loaded.
    fn checked(edit: Editable, vary: Vec<Vary>) -> Result<Sweep, SweepError> {
        let sweep = Sweep { edit, vary };
        let corners = [
            sweep.vary.iter().map(|v| v.from).collect::<Vec<_>>(),
            sweep.vary.iter().map(|v| v.to).collect(),
        ];
        for c in &corners {
            sweep.scenario(c).map_err(|e| SweepError::Corner {
                keys: sweep.assignments(c),
                reason: e.to_string(),
            })?;
        }
        Ok(sweep)
    }

    /// The scenario as the file says.
    pub fn base(&self) -> &Scenario {
        &self.edit.base
    }

    /// The numeric outputs of the scenario's runs.
    fn outputs(&self) -> impl Iterator<Item = &'static Output> {
        outputs(&self.edit.base.robot)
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
    pub fn scenario(&self, values: &[f64]) -> Result<Scenario, ScenarioError> {
        let sets: Vec<Assignment> = self
            .vary
            .iter()
            .zip(values)
            .map(|(v, &x)| Assignment {
                key: v.key.clone(),
                value: x,
                origin: format!("--vary {} (at {x})", v.key),
            })
            .collect();
        self.edit.scenario(&sets)
    }

    /// Run the selected runs `(index, values)` in parallel; `progress` is told after each.
    pub fn run(&self, runs: &[(usize, Vec<f64>)], progress: &(dyn Fn() + Sync)) -> Vec<SweepRow> {
        runs.par_iter()
            .map(|(index, values)| {
                let outcome = self
                    .scenario(values)
                    .map_err(|e| e.to_string())
                    .and_then(|sc| run_any(&sc, &mut taut_sim::NullRecorder).map_err(|e| e.to_string()));
                progress();
                SweepRow {
                    index: *index,
                    values: values.clone(),
                    outcome,
                }
            })
            .collect()
    }

    /// Run `range` of `design` in chunks of [`CHUNK`], handing each chunk's rows (in index order)
    /// to `rows` as soon as it is done, and folding them into the returned tally.
    pub fn run_streamed(
        &self,
        design: &Design,
        range: std::ops::Range<usize>,
        progress: &(dyn Fn() + Sync),
        rows: &mut dyn FnMut(&[SweepRow]) -> std::io::Result<()>,
    ) -> std::io::Result<Tally> {
        let mut tally = Tally::default();
        let mut start = range.start;
        while start < range.end {
            let end = (start + CHUNK).min(range.end);
            let runs: Vec<(usize, Vec<f64>)> = (start..end).map(|i| (i, design.values(i))).collect();
            let chunk = self.run(&runs, progress);
            rows(&chunk)?;
            for r in &chunk {
                tally.add(r);
            }
            start = end;
        }
        Ok(tally)
    }

    /// The CSV header row.
    pub fn csv_header(&self) -> Csv {
        let mut cols = vec!["run".to_string()];
        cols.extend(self.vary.iter().map(|v| v.key.clone()));
        let m = self.edit.base.robot.cable_count();
        cols.extend(["passed", "failed_checks"].map(String::from));
        cols.extend(self.outputs().flat_map(|o| o.columns(m)));
        cols.push("error".into());
        Csv::new(&cols.iter().map(|s| s.as_str()).collect::<Vec<_>>())
    }

    /// One CSV row per run (header when `header`).
    pub fn csv(&self, rows: &[SweepRow], header: bool) -> Csv {
        let mut c = if header { self.csv_header() } else { Csv::default() };
        let m = self.edit.base.robot.cable_count();
        for r in rows {
            let mut line = r.index.to_string();
            for v in &r.values {
                line += &format!(",{v}");
            }
            match &r.outcome {
                Ok(o) => {
                    line += &format!(",{},{}", o.passed, failed_names(o).join(";"));
                    for v in self.outputs().flat_map(|out| (out.values)(o)) {
                        line += &format!(",{v}");
                    }
                    line.push(',');
                }
                Err(e) => {
                    line += ",false";
                    let columns: usize = self.outputs().map(|o| o.columns(m).len()).sum();
                    line += &",".repeat(1 + columns + 1);
                    line += &format!("\"{}\"", e.replace('"', "'").replace('\n', " "));
                }
            }
            c.raw(&line);
        }
        c
    }

    /// The worst cases of a sweep.
    pub fn summary(&self, tally: &Tally) -> String {
        let fmt_vals = |values: &[f64]| {
            self.vary
                .iter()
                .zip(values)
                .map(|(v, x)| format!("{} = {x:.6}", v.key))
                .collect::<Vec<_>>()
                .join(", ")
        };
        let mut s = format!(
            "{}: {} passed, {} failed their checks, {} could not run\n",
            count(tally.runs as u64, "run"),
            tally.passed,
            tally.failed,
            tally.errors
        );
        if let Some((i, values, t, cable)) = &tally.worst_tension {
            s += &format!(
                "worst min tension     {t:.3} N (cable {cable}) at run {i} ({})\n",
                fmt_vals(values)
            );
        }
        if let Some((i, values, e)) = &tally.worst_tracking {
            s += &format!(
                "worst tracking error  {:.4} mm at run {i} ({})\n",
                e * 1e3,
                fmt_vals(values)
            );
        }
        if let Some((i, values, e)) = &tally.worst_orientation {
            s += &format!(
                "worst orientation err {:.4} mrad at run {i} ({})\n",
                e * 1e3,
                fmt_vals(values)
            );
        }
        if !tally.failed_checks.is_empty() {
            let list: Vec<String> = tally
                .failed_checks
                .iter()
                .map(|(name, k)| format!("{name} ({k} of {})", count(tally.runs as u64, "run")))
                .collect();
            s += &format!("failed checks         {}\n", list.join(", "));
        }
        for (i, values, e) in &tally.first_errors {
            s += &format!("could not run {i} ({}): {e}\n", fmt_vals(values));
        }
        s
    }
}

/// What the summary of a sweep needs, folded run by run.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Tally {
    pub runs: usize,
    pub passed: usize,
    pub failed: usize,
    pub errors: usize,
    /// `(run, values, tension N, cable)` of the lowest minimum tension (the first among equals).
    pub worst_tension: Option<(usize, Vec<f64>, f64, usize)>,
    /// `(run, values, error m)` of the largest tracking error (the last among equals).
    pub worst_tracking: Option<(usize, Vec<f64>, f64)>,
    /// `(run, values, error rad)` of a rigid body's largest orientation error (the last among equals).
    pub worst_orientation: Option<(usize, Vec<f64>, f64)>,
    /// The first three runs that could not run, with their messages.
    pub first_errors: Vec<(usize, Vec<f64>, String)>,
    /// How many runs failed each check, by the check's name.
    pub failed_checks: std::collections::BTreeMap<String, usize>,
}

/// The names of the checks a run failed, in the order of its checks (the `failed_checks` column,
/// `;`-separated).
fn failed_names(o: &RunSummary) -> Vec<&str> {
    o.checks
        .iter()
        .filter(|c| !c.passed)
        .map(|c| c.name.as_str())
        .collect()
}

impl Tally {
    /// Fold one row in (rows come in index order).
    pub fn add(&mut self, r: &SweepRow) {
        self.runs += 1;
        match &r.outcome {
            Ok(o) => {
                if o.passed {
                    self.passed += 1;
                } else {
                    self.failed += 1;
                }
                for name in failed_names(o) {
                    *self.failed_checks.entry(name.to_string()).or_default() += 1;
                }
                let (t, cable) = o.lowest_tension();
                if self
                    .worst_tension
                    .as_ref()
                    .is_none_or(|w| t.total_cmp(&w.2).is_lt())
                {
                    self.worst_tension = Some((r.index, r.values.clone(), t, cable));
                }
                let e = o.tracking_error_max_m;
                if self
                    .worst_tracking
                    .as_ref()
                    .is_none_or(|w| e.total_cmp(&w.2).is_ge())
                {
                    self.worst_tracking = Some((r.index, r.values.clone(), e));
                }
                if let Some(e) = o.orientation_error_max_rad {
                    if self
                        .worst_orientation
                        .as_ref()
                        .is_none_or(|w| e.total_cmp(&w.2).is_ge())
                    {
                        self.worst_orientation = Some((r.index, r.values.clone(), e));
                    }
                }
            }
            Err(e) => {
                self.errors += 1;
                if self.first_errors.len() < 3 {
                    self.first_errors.push((r.index, r.values.clone(), e.clone()));
                }
            }
        }
    }

    /// Whether every run passed its checks.
    pub fn all_passed(&self) -> bool {
        self.passed == self.runs
    }
}

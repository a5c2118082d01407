//! The summary of a study: the slack probability with its Wilson interval, per-cable quantiles of
//! the minimum tension, quantiles of the tracking error, and the worst sample with the command that
//! replays it. A pure function of the records, so a sharded study merged back summarises the same.

use super::*;
use crate::message::count;

/// Three quantiles.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Q3 {
    #[serde(flatten)]
    pub values: BTreeMap<String, f64>,
}

fn q(values: &[f64], qs: &[(&str, f64)]) -> Option<Q3> {
    if values.is_empty() {
        return None;
    }
    let v = stats::quantiles(values, &qs.iter().map(|p| p.1).collect::<Vec<_>>());
    Some(Q3 {
        values: qs.iter().zip(v).map(|(p, x)| (p.0.to_string(), x)).collect(),
    })
}

/// One cable's statistics.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct CableStats {
    pub cable: usize,
    pub slack_probability: f64,
    pub slack_probability_ci95: [f64; 2],
    /// Quantiles p01, p05, p50 of the sample's minimum tension, N.
    pub min_tension_n: Option<Q3>,
}

/// One of the scenario's checks over the samples that ran: how often it failed.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct CheckStats {
    pub name: String,
    /// Samples (of those that ran) in which the check failed.
    pub failures: usize,
    pub failure_probability: f64,
    /// The Wilson 95 % interval of the failure probability.
    pub failure_probability_ci95: [f64; 2],
}

/// The sample with the lowest minimum tension.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Worst {
    pub index: usize,
    pub parameters: BTreeMap<String, f64>,
    pub min_tension_n: f64,
    pub cable: usize,
    /// A `taut run` that simulates exactly this sample.
    pub replay: String,
}

/// The summary of a study (`taut robust --json`, and `taut robust merge`).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Summary {
    pub scenario: String,
    pub file: String,
    pub seed: u64,
    pub samples: usize,
    /// Samples that could not run (left out of every statistic below).
    pub errors: usize,
    /// Fraction of the samples that ran in which some cable went slack.
    pub slack_probability: f64,
    pub slack_probability_ci95: [f64; 2],
    pub per_cable: Vec<CableStats>,
    /// Each of the scenario's checks (`[checks]`): its failure probability over the samples.
    pub per_check: Vec<CheckStats>,
    /// Quantiles p50, p95, p99 of the sample's maximum tracking error, m.
    pub tracking_error_max_m: Option<Q3>,
    /// A rigid body's: quantiles p50, p95, p99 of the sample's maximum orientation error, rad
    /// (`null` for a point payload).
    pub orientation_error_max_rad: Option<Q3>,
    pub worst: Option<Worst>,
    /// The first errors (at most 3), `index: message`.
    pub error_messages: Vec<String>,
    /// `checks.slack_probability_max` of the scenario over these samples, if it has one.
    pub check: Option<crate::checks::CheckOutcome>,
    /// Whether the samples that could not run were allowed (`--allow-sample-errors`).
    pub allow_sample_errors: bool,
    /// The verdict (exit code 0): some sample ran, no sample failed to run (unless allowed), and
    /// the check (if any) passed.
    pub passed: bool,
}

/// `taut run FILE --set plant.KEY=V ...`: the run of one sample. Values print in Rust's shortest
/// round-trip form, so the replay is bit-exact.
pub fn replay_command(meta: &Meta, params: &[f64]) -> String {
    let mut s = format!("taut run {}", shell_word(&meta.file));
    for (k, v) in meta.keys.iter().zip(params) {
        s += &format!(" --set {PLANT_TABLE}.{k}={v:?}");
    }
    s
}

fn shell_word(s: &str) -> String {
    if !s.is_empty()
        && s.chars()
            .all(|c| c.is_ascii_alphanumeric() || "/._-+=:,".contains(c))
    {
        s.to_string()
    } else {
        format!("'{}'", s.replace('\'', "'\\''"))
    }
}

/// The summary of `records` (any order; must be the samples `0..meta.samples`): a pure function
/// of the records, so merged shards give the unsharded study's summary exactly.
pub fn summarize(meta: &Meta, records: &[Record]) -> Summary {
    let mut recs: Vec<&Record> = records.iter().collect();
    recs.sort_by_key(|r| r.index);
    let ok: Vec<&Record> = recs.iter().copied().filter(|r| r.error.is_none()).collect();
    let n = ok.len();
    let any = ok.iter().filter(|r| r.slack.iter().any(|&s| s)).count();
    let frac = |k: usize| if n == 0 { 0.0 } else { k as f64 / n as f64 };
    let cables = recs.iter().map(|r| r.slack.len()).max().unwrap_or(0);
    let per_cable = (0..cables)
        .map(|i| {
            let k = ok.iter().filter(|r| r.slack.get(i) == Some(&true)).count();
            let mins: Vec<f64> = ok
                .iter()
                .filter_map(|r| r.tension_min_n.as_ref().and_then(|t| t.get(i).copied()))
                .collect();
            CableStats {
                cable: i + 1,
                slack_probability: frac(k),
                slack_probability_ci95: stats::wilson_interval(k, n, stats::Z95),
                min_tension_n: q(&mins, &[("p01", 0.01), ("p05", 0.05), ("p50", 0.5)]),
            }
        })
        .collect();
    let names: std::collections::BTreeSet<&String> = ok.iter().flat_map(|r| r.checks.keys()).collect();
    let per_check = names
        .into_iter()
        .map(|name| {
            let k = ok.iter().filter(|r| r.checks.get(name) == Some(&false)).count();
            CheckStats {
                name: name.clone(),
                failures: k,
                failure_probability: frac(k),
                failure_probability_ci95: stats::wilson_interval(k, n, stats::Z95),
            }
        })
        .collect();
    let errs: Vec<f64> = ok.iter().filter_map(|r| r.tracking_error_max_m).collect();
    let orientation: Vec<f64> = ok.iter().filter_map(|r| r.orientation_error_max_rad).collect();
    let worst = ok
        .iter()
        .filter_map(|r| r.tension_min_n.as_ref().map(|t| (r, t)))
        .map(|(r, t)| {
            // the lowest cable; the first among equals
            let (m, c) =
                t.iter().enumerate().fold(
                    (f64::INFINITY, 1),
                    |(lo, c), (i, &v)| if v < lo { (v, i + 1) } else { (lo, c) },
                );
            (r, m, c)
        })
        // lowest tension; the first index among equals
        .min_by(|a, b| a.1.total_cmp(&b.1).then(a.0.index.cmp(&b.0.index)))
        .map(|(r, m, c)| Worst {
            index: r.index,
            parameters: meta.keys.iter().cloned().zip(r.params.iter().copied()).collect(),
            min_tension_n: m,
            cable: c,
            replay: replay_command(meta, &r.params),
        });
    let check = meta
        .slack_probability_max
        .map(|limit| super::slack_check(records, limit));
    let errors = recs.len() - n;
    let passed =
        n > 0 && (errors == 0 || meta.allow_sample_errors) && check.as_ref().is_none_or(|c| c.passed);
    Summary {
        scenario: meta.scenario.clone(),
        file: meta.file.clone(),
        seed: meta.seed,
        samples: recs.len(),
        errors,
        slack_probability: frac(any),
        slack_probability_ci95: stats::wilson_interval(any, n, stats::Z95),
        per_cable,
        per_check,
        tracking_error_max_m: q(&errs, &[("p50", 0.5), ("p95", 0.95), ("p99", 0.99)]),
        orientation_error_max_rad: q(&orientation, &[("p50", 0.5), ("p95", 0.95), ("p99", 0.99)]),
        worst,
        error_messages: recs
            .iter()
            .filter_map(|r| r.error.as_ref().map(|e| format!("{}: {e}", r.index)))
            .take(3)
            .collect(),
        check,
        allow_sample_errors: meta.allow_sample_errors,
        passed,
    }
}

impl Summary {
    /// The readable report.
    pub fn text(&self) -> String {
        let mut s = format!(
            "robust       {} ({}), {}, seed {}\n",
            self.scenario,
            self.file,
            count(self.samples as u64, "sample"),
            self.seed,
        );
        if self.errors > 0 {
            let ran = self.samples - self.errors;
            let verdict = if ran == 0 {
                "no sample ran: the study has no result".to_string()
            } else {
                format!(
                    "the statistics below are over the {ran} that ran; {}",
                    if self.allow_sample_errors {
                        "allowed by --allow-sample-errors"
                    } else {
                        "the study fails (--allow-sample-errors accepts them)"
                    }
                )
            };
            s += &format!(
                "errors       {} of {} could not run: {verdict}\n",
                self.errors,
                count(self.samples as u64, "sample")
            );
            for e in &self.error_messages {
                s += &format!("error        sample {e}\n");
            }
        }
        s += &format!(
            "slack        P = {:.4} (95 % CI [{:.4}, {:.4}]) any cable\n",
            self.slack_probability, self.slack_probability_ci95[0], self.slack_probability_ci95[1]
        );
        for c in &self.per_cable {
            let qs = c
                .min_tension_n
                .as_ref()
                .map(|q| {
                    q.values
                        .iter()
                        .map(|(k, v)| format!("{k} {v:.3}"))
                        .collect::<Vec<_>>()
                        .join(", ")
                })
                .unwrap_or_default();
            s += &format!(
                "cable {}      P(slack) = {:.4} [{:.4}, {:.4}]; min tension N: {qs}\n",
                c.cable, c.slack_probability, c.slack_probability_ci95[0], c.slack_probability_ci95[1]
            );
        }
        let n = self.samples - self.errors;
        for c in &self.per_check {
            s += &format!(
                "check        {:<28} P(fail) = {:.4} (95 % CI [{:.4}, {:.4}]), {} of {}\n",
                c.name,
                c.failure_probability,
                c.failure_probability_ci95[0],
                c.failure_probability_ci95[1],
                c.failures,
                count(n as u64, "sample")
            );
        }
        if let Some(q) = &self.tracking_error_max_m {
            s += &format!(
                "tracking     max error mm: {}\n",
                q.values
                    .iter()
                    .map(|(k, v)| format!("{k} {:.4}", v * 1e3))
                    .collect::<Vec<_>>()
                    .join(", ")
            );
        }
        if let Some(q) = &self.orientation_error_max_rad {
            let values: Vec<String> = q
                .values
                .iter()
                .map(|(k, v)| format!("{k} {:.4}", v * 1e3))
                .collect();
            s += &format!("orientation  max error mrad: {}\n", values.join(", "));
        }
        if let Some(w) = &self.worst {
            s += &format!(
                "worst        sample {}: {:.3} N on cable {}; replay: {}\n",
                w.index, w.min_tension_n, w.cable, w.replay
            );
        }
        if let Some(c) = &self.check {
            s += &format!(
                "check        {}  slack_probability_max: 95 % upper end {} limit {}\n",
                if c.passed { "pass" } else { "FAIL" },
                c.value,
                c.limit
            );
        }
        s += &format!("result       {}\n", if self.passed { "PASS" } else { "FAIL" });
        s
    }
}

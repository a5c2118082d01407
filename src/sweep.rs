//! `taut sweep`: grid or Monte Carlo runs over numeric scenario keys, in parallel, sharded.

use crate::output::Csv;
use crate::run::run_scenario;
use crate::scenario::Scenario;
use rayon::prelude::*;
use std::path::Path;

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

/// SplitMix64: a tiny, well-mixed generator; sample `i` of seed `s` is reproducible on any shard.
fn splitmix(mut z: u64) -> u64 {
    z = z.wrapping_add(0x9E37_79B9_7F4A_7C15);
    z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
    z ^ (z >> 31)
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

/// One run's row.
#[derive(Debug, Clone)]
pub struct SweepRow {
    pub index: usize,
    pub values: Vec<f64>,
    pub outcome: Result<RowOutcome, String>,
}

#[derive(Debug, Clone)]
pub struct RowOutcome {
    pub passed: bool,
    pub tf_s: f64,
    pub tracking_error_max_m: f64,
    pub tracking_error_rms_m: f64,
    pub tension_min_n: [f64; 2],
    pub tension_max_n: [f64; 2],
    pub slack_events: usize,
    pub torque_max_nm: [f64; 2],
}

/// Build the scenario of one run.
pub fn scenario_for(
    base: &toml::Table,
    path: &Path,
    vary: &[Vary],
    values: &[f64],
) -> Result<Scenario, String> {
    let mut doc = base.clone();
    for (v, &x) in vary.iter().zip(values) {
        set_key(&mut doc, &v.key, x)?;
    }
    let text = toml::to_string(&doc).map_err(|e| e.to_string())?;
    Scenario::load_text(&text, path).map_err(|e| e.to_string())
}

/// Run the selected runs in parallel.
pub fn run(
    base: &toml::Table,
    path: &Path,
    vary: &[Vary],
    runs: &[(usize, Vec<f64>)],
    progress: &(dyn Fn() + Sync),
) -> Vec<SweepRow> {
    runs.par_iter()
        .map(|(index, values)| {
            let outcome = scenario_for(base, path, vary, values).and_then(|sc| {
                run_scenario(&sc, &mut taut_sim::NullRecorder)
                    .map_err(|e| e.to_string())
                    .map(|o| RowOutcome {
                        passed: o.passed,
                        tf_s: o.plan.tf_s,
                        tracking_error_max_m: o.result.tracking_error_max_m,
                        tracking_error_rms_m: o.result.tracking_error_rms_m,
                        tension_min_n: o.result.tension_min_n,
                        tension_max_n: o.result.tension_max_n,
                        slack_events: o.result.slack_events.len(),
                        torque_max_nm: o.result.torque_max_nm,
                    })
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
pub fn csv(vary: &[Vary], rows: &[SweepRow], header: bool) -> Csv {
    let mut cols = vec!["run".to_string()];
    cols.extend(vary.iter().map(|v| v.key.clone()));
    cols.extend(
        [
            "passed",
            "tf_s",
            "tracking_error_max_m",
            "tracking_error_rms_m",
            "tension_min1_n",
            "tension_min2_n",
            "tension_max1_n",
            "tension_max2_n",
            "slack_events",
            "torque_max1_nm",
            "torque_max2_nm",
            "error",
        ]
        .map(String::from),
    );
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
                    ",{},{},{},{},{},{},{},{},{},{},{},",
                    o.passed,
                    o.tf_s,
                    o.tracking_error_max_m,
                    o.tracking_error_rms_m,
                    o.tension_min_n[0],
                    o.tension_min_n[1],
                    o.tension_max_n[0],
                    o.tension_max_n[1],
                    o.slack_events,
                    o.torque_max_nm[0],
                    o.torque_max_nm[1]
                );
            }
            Err(e) => {
                line += ",false,,,,,,,,,,,";
                line += &format!("\"{}\"", e.replace('"', "'").replace('\n', " "));
            }
        }
        c.raw(&line);
    }
    c
}

/// The worst cases of a sweep.
pub fn summary(vary: &[Vary], rows: &[SweepRow]) -> String {
    let ok: Vec<(&SweepRow, &RowOutcome)> = rows
        .iter()
        .filter_map(|r| r.outcome.as_ref().ok().map(|o| (r, o)))
        .collect();
    let errors = rows.len() - ok.len();
    let failed = ok.iter().filter(|(_, o)| !o.passed).count();
    let fmt_vals = |r: &SweepRow| {
        vary.iter()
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
    if let Some((r, o)) = ok.iter().min_by(|a, b| {
        a.1.tension_min_n[0]
            .min(a.1.tension_min_n[1])
            .total_cmp(&b.1.tension_min_n[0].min(b.1.tension_min_n[1]))
    }) {
        s += &format!(
            "worst min tension     {:.3} N (cable {}) at run {} ({})\n",
            o.tension_min_n[0].min(o.tension_min_n[1]),
            if o.tension_min_n[0] <= o.tension_min_n[1] {
                1
            } else {
                2
            },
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

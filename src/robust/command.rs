//! The `taut robust` command line: a study, a shard of one, a margin search, or a merge.

use super::{margin, merge, summarize, Meta, Partial, Record, Study, MAX_SAMPLES};
use crate::output::{write_atomic, Csv};
use crate::sweep::Shard;
use anyhow::{bail, Context, Result};
use std::path::PathBuf;
use std::process::ExitCode;
use taut_telemetry::{RerunRecorder, Sink};

#[derive(clap::Args)]
#[command(args_conflicts_with_subcommands = true, subcommand_negates_reqs = true)]
pub struct Args {
    #[command(subcommand)]
    merge: Option<Sub>,
    /// Scenario TOML file with an [uncertainty] table.
    #[arg(required = true)]
    scenario: Option<PathBuf>,
    /// Number of samples.
    #[arg(long, value_name = "N", default_value_t = 100)]
    samples: usize,
    /// Seed: sample k's parameters depend only on (seed, k).
    #[arg(long, default_value_t = 1)]
    seed: u64,
    /// Print the summary as one JSON object.
    #[arg(long)]
    json: bool,
    /// Write one row per sample (parameters, minimum tensions, slack, tracking error) to FILE.
    #[arg(long, value_name = "FILE")]
    csv: Option<PathBuf>,
    /// Write the histograms of the minimum tensions and the tracking-error quantiles over time (SVG) into DIR.
    #[arg(long, value_name = "DIR")]
    plots: Option<PathBuf>,
    /// Write the worst sample (lowest minimum tension) as a Rerun recording to FILE.
    #[arg(long, value_name = "FILE")]
    rrd_worst: Option<PathBuf>,
    /// Run only the K-th of N slices of the samples (1-based) and write their raw records (JSON)
    /// to --out (default stdout); `taut robust merge` makes the summary.
    #[arg(long, value_name = "K/N", conflicts_with_all = ["plots", "rrd_worst", "csv", "tune_margin"])]
    shard: Option<Shard>,
    /// With --shard: the partial result's file.
    #[arg(long, value_name = "FILE", requires = "shard")]
    out: Option<PathBuf>,
    /// Find the smallest planner limits.tension_min_n whose slack probability (95 % upper end) is at most
    /// --target-slack-probability, by bisection on the same samples.
    #[arg(long, requires = "target_slack_probability")]
    tune_margin: bool,
    /// With --tune-margin: the largest acceptable slack probability (upper end of its 95 % interval).
    #[arg(long, value_name = "P", requires = "tune_margin")]
    target_slack_probability: Option<f64>,
}

#[derive(clap::Subcommand)]
enum Sub {
    /// Merge the partial results of `taut robust --shard K/N` into the summary of the whole study.
    Merge {
        /// Partial result files (JSON), in any order.
        #[arg(required = true)]
        parts: Vec<PathBuf>,
        /// Print the summary as one JSON object.
        #[arg(long)]
        json: bool,
    },
}

fn print_summary(meta: &Meta, records: &[Record], json: bool) -> Result<()> {
    let s = summarize(meta, records);
    if json {
        println!("{}", serde_json::to_string_pretty(&s)?);
    } else {
        print!("{}", s.text());
    }
    Ok(())
}

/// One CSV row per sample: its parameters, each cable's minimum tension, each cable's slack
/// flag, the tracking error, and why the sample could not run (if it could not).
fn csv(keys: &[String], records: &[Record]) -> Csv {
    let m = records.iter().map(|r| r.slack.len()).max().unwrap_or(0);
    let mut cols = vec!["sample".to_string()];
    cols.extend(keys.iter().cloned());
    cols.extend((1..=m).map(|i| format!("tension_min{i}_n")));
    cols.extend((1..=m).map(|i| format!("slack{i}")));
    cols.extend(["tracking_error_max_m", "error"].map(String::from));
    let mut c = Csv::new(&cols.iter().map(|s| s.as_str()).collect::<Vec<_>>());
    for r in records {
        let mut line = r.index.to_string();
        for v in &r.params {
            line += &format!(",{v:?}");
        }
        match (&r.tension_min_n, r.tracking_error_max_m) {
            (Some(t), Some(e)) => {
                for v in t {
                    line += &format!(",{v:?}");
                }
                for s in &r.slack {
                    line += &format!(",{s}");
                }
                line += &format!(",{e:?},");
            }
            _ => {
                line += &",".repeat(2 * m + 1);
                line += &format!(
                    ",\"{}\"",
                    r.error
                        .as_deref()
                        .unwrap_or("")
                        .replace('"', "'")
                        .replace('\n', " ")
                );
            }
        }
        c.raw(&line);
    }
    c
}

/// Run the study (or its shard, or the margin search) or merge shards; exit 1 when the scenario's
/// `checks.slack_probability_max` is exceeded.
pub fn run(a: Args) -> Result<ExitCode> {
    if let Some(Sub::Merge { parts, json }) = a.merge {
        let mut read = Vec::new();
        for p in &parts {
            let text = std::fs::read_to_string(p).with_context(|| format!("reading {}", p.display()))?;
            let part: Partial = serde_json::from_str(&text)
                .with_context(|| format!("{}: not a partial result of `taut robust --shard`", p.display()))?;
            read.push((p.display().to_string(), part));
        }
        let (meta, records) = merge(&read).map_err(anyhow::Error::msg)?;
        print_summary(&meta, &records, json)?;
        return Ok(ExitCode::SUCCESS);
    }
    let Some(path) = a.scenario else {
        bail!("give a scenario file (or `taut robust merge PARTS...`)");
    };
    if !(1..=MAX_SAMPLES).contains(&a.samples) {
        bail!("--samples {}: must be between 1 and {MAX_SAMPLES}", a.samples);
    }
    let study = Study::load(&path)?;
    let meta = Meta {
        scenario: study.base.spec.name.clone(),
        file: path.display().to_string(),
        seed: a.seed,
        samples: a.samples,
        keys: study.key_names(),
    };
    if a.tune_margin {
        let target = a.target_slack_probability.unwrap_or(0.0);
        let bar = crate::progress::bar(0, "simulations");
        let report =
            margin::tune(&study, a.samples, a.seed, target, &|| bar.inc(1)).map_err(anyhow::Error::msg)?;
        bar.finish_and_clear();
        if a.json {
            println!("{}", serde_json::to_string_pretty(&report)?);
        } else {
            print!("{}", report.text());
        }
        return Ok(ExitCode::SUCCESS);
    }
    let shard = a.shard.unwrap_or(Shard { k: 1, n: 1 });
    let range = shard.range(a.samples);
    let plan = study.base.plan()?;
    let bar = crate::progress::bar(range.len(), "samples");
    let started = std::time::Instant::now();
    let out = study.run(&plan, a.seed, range.clone(), None, a.plots.is_some(), &|| {
        bar.inc(1)
    });
    bar.finish_and_clear();
    eprintln!(
        "robust: {} samples ({}..{}) in {:.2} s",
        range.len(),
        range.start,
        range.end,
        started.elapsed().as_secs_f64()
    );
    let (records, series): (Vec<Record>, Vec<Vec<f64>>) = out.into_iter().unzip();
    if a.shard.is_some() {
        let part = Partial {
            taut_robust_partial: 1,
            meta,
            shard: [shard.k, shard.n],
            records,
        };
        let text = serde_json::to_string(&part)? + "\n";
        match &a.out {
            Some(f) => {
                write_atomic(f, text.as_bytes()).with_context(|| format!("writing {}", f.display()))?
            }
            None => print!("{text}"),
        }
        return Ok(ExitCode::SUCCESS);
    }
    if let Some(f) = &a.csv {
        write_atomic(f, csv(&meta.keys, &records).as_bytes())
            .with_context(|| format!("writing {}", f.display()))?;
    }
    if let Some(dir) = &a.plots {
        let dt = 1.0 / study.base.run.sim().control_rate_hz;
        let figs =
            super::plots::figures(&meta.scenario, &records, &series, dt).map_err(anyhow::Error::msg)?;
        crate::plots::write_figures(dir, &figs)
            .with_context(|| format!("writing figures into {}", dir.display()))?;
    }
    let summary = summarize(&meta, &records);
    if let (Some(f), Some(w)) = (&a.rrd_worst, &summary.worst) {
        let values: Vec<f64> = meta.keys.iter().map(|k| w.parameters[k]).collect();
        let sc = study.scenario(&values, None)?;
        let mut rec = RerunRecorder::new(Sink::File(f.clone()), &sc.spec.name, &sc.plant, &plan)?;
        super::simulate_sample(&sc, &plan, &mut rec)?;
        rec.finish_recording()?;
    }
    let check = study
        .base
        .spec
        .checks
        .slack_probability_max
        .map(|limit| super::slack_check(&records, limit));
    if a.json {
        println!("{}", serde_json::to_string_pretty(&summary)?);
    } else {
        print!("{}", summary.text());
        if let Some(c) = &check {
            println!(
                "check        {}  slack_probability_max: 95 % upper end {} limit {}",
                if c.passed { "pass" } else { "FAIL" },
                c.value,
                c.limit
            );
        }
    }
    Ok(if check.is_none_or(|c| c.passed) {
        ExitCode::SUCCESS
    } else {
        ExitCode::from(1)
    })
}

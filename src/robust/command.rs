//! The `taut robust` command line: a study, a shard of one, a margin search, or a merge.

use super::{margin, merge, part, summarize, Meta, Partial, Record, Study, MAX_PLOT_SAMPLES, MAX_SAMPLES};
use crate::output::{Csv, Outputs};
use crate::sweep::Shard;
use anyhow::{bail, Result};
use std::path::PathBuf;
use std::process::ExitCode;
use taut_telemetry::Sink;

#[derive(clap::Args)]
#[command(
    args_conflicts_with_subcommands = true,
    subcommand_negates_reqs = true,
    allow_negative_numbers = true
)]
pub struct Args {
    #[command(subcommand)]
    merge: Option<Sub>,
    /// Scenario TOML file with an [uncertainty] table.
    #[arg(required = true)]
    scenario: Option<PathBuf>,
    /// Number of samples.
    #[arg(long, value_name = "N", default_value_t = 100, value_parser = crate::commands::count)]
    samples: usize,
    /// Seed: sample k's parameters depend only on (seed, k).
    #[arg(long, default_value_t = 1, value_parser = crate::commands::seed)]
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
    #[arg(long, value_name = "K/N", allow_hyphen_values = true, conflicts_with_all = ["plots", "rrd_worst", "csv", "tune_margin"])]
    shard: Option<Shard>,
    /// With --shard: the partial result's file.
    #[arg(long, value_name = "FILE", requires = "shard")]
    out: Option<PathBuf>,
    /// Find the smallest planner limits.tension_min_n whose slack probability (95 % upper end) is at most
    /// --target-slack-probability, by bisection on the same samples.
    #[arg(long, requires = "target_slack_probability", conflicts_with_all = ["plots", "rrd_worst", "csv"])]
    tune_margin: bool,
    /// With --tune-margin: the largest acceptable slack probability (upper end of its 95 % interval).
    #[arg(long, value_name = "P", requires = "tune_margin", value_parser = crate::commands::probability)]
    target_slack_probability: Option<f64>,
    /// Samples that could not run (the simulation failed on that plant) do not fail the study;
    /// without it they do (exit 1). A study in which no sample ran fails either way.
    #[arg(long)]
    allow_sample_errors: bool,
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

/// Print the summary (text or JSON, the same for a study and its merged shards); its exit code.
fn report(meta: &Meta, records: &[Record], json: bool) -> Result<ExitCode> {
    let s = summarize(meta, records);
    if json {
        println!("{}", serde_json::to_string_pretty(&s)?);
    } else {
        print!("{}", s.text());
    }
    Ok(if s.passed {
        ExitCode::SUCCESS
    } else {
        ExitCode::from(1)
    })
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

/// Run the study (or its shard, or the margin search) or merge shards; exit 1 when the study
/// fails: the scenario's `checks.slack_probability_max` is exceeded, or samples could not run
/// (without `--allow-sample-errors`).
pub fn run(a: Args) -> Result<ExitCode> {
    if let Some(Sub::Merge { parts, json }) = a.merge {
        let mut read = Vec::new();
        for p in &parts {
            read.push((
                p.display().to_string(),
                part::read(p).map_err(anyhow::Error::msg)?,
            ));
        }
        let (meta, records) = merge(&read).map_err(anyhow::Error::msg)?;
        return report(&meta, &records, json);
    }
    let Some(path) = a.scenario else {
        bail!("give a scenario file (or `taut robust merge PARTS...`)");
    };
    if !(1..=MAX_SAMPLES).contains(&a.samples) {
        bail!("--samples {}: must be between 1 and {MAX_SAMPLES}", a.samples);
    }
    if a.plots.is_some() && a.samples > MAX_PLOT_SAMPLES {
        bail!(
            "--samples {} with --plots: at most {MAX_PLOT_SAMPLES} (the figures keep every sample's error series); \
             run the figures on fewer samples, or drop --plots",
            a.samples
        );
    }
    if let Some(s) = a.shard.filter(|s| s.n > a.samples) {
        bail!(
            "--shard {}/{}: more slices than the {} samples (N <= --samples)",
            s.k,
            s.n,
            a.samples
        );
    }
    crate::input::preflight_scenario(&path).map_err(anyhow::Error::msg)?;
    let study = Study::load(&path)?;
    let mut out = Outputs::new();
    out.scenario(&path);
    let part_file = a.out.as_deref().map(|f| out.file("--out", f)).transpose()?;
    let csv_file = a.csv.as_deref().map(|f| out.file("--csv", f)).transpose()?;
    let rrd_file = a
        .rrd_worst
        .as_deref()
        .map(|f| out.file("--rrd-worst", f))
        .transpose()?;
    if let Some(id) = rrd_file {
        let tmp = out.tmp(id).to_path_buf();
        let name = tmp.file_name().unwrap_or_default().to_string_lossy().to_string();
        out.also_remove(
            id,
            tmp.with_file_name(format!(".{name}.{}.partial", std::process::id())),
        );
    }
    let plots_dir = a.plots.as_deref().map(|d| out.dir("--plots", d)).transpose()?;
    let meta = Meta {
        scenario: study.base().spec.name.clone(),
        file: path.display().to_string(),
        digest: part::digest(&path).map_err(anyhow::Error::msg)?,
        seed: a.seed,
        samples: a.samples,
        keys: study.key_names(),
        slack_probability_max: study.base().spec.checks.slack_probability_max,
        allow_sample_errors: a.allow_sample_errors,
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
    let plan = super::Nominal::of(study.base())?;
    let stride = study.series_stride(&plan);
    let bar = crate::progress::bar(range.len(), "samples");
    let started = std::time::Instant::now();
    let series = a.plots.is_some().then_some(stride);
    let results = study.run(&plan, a.seed, range.clone(), None, series, &|| bar.inc(1));
    bar.finish_and_clear();
    eprintln!(
        "robust: {} ({}..{}) in {:.2} s",
        crate::message::count(range.len() as u64, "sample"),
        range.start,
        range.end,
        started.elapsed().as_secs_f64()
    );
    let (records, series): (Vec<Record>, Vec<Vec<f64>>) = results.into_iter().unzip();
    if a.shard.is_some() {
        let part = Partial {
            taut_robust_partial: part::PART_FORMAT,
            meta,
            shard: [shard.k, shard.n],
            records,
        };
        let text = serde_json::to_string(&part)? + "\n";
        match part_file {
            Some(id) => out.write(id, text.as_bytes())?,
            None => print!("{text}"),
        }
        out.commit()?;
        return Ok(ExitCode::SUCCESS);
    }
    if let Some(id) = csv_file {
        out.write(id, csv(&meta.keys, &records).as_bytes())?;
    }
    if let Some(dir) = plots_dir {
        let dt = stride as f64 / study.base().run.sim().control_rate_hz;
        let figs =
            super::plots::figures(&meta.scenario, &records, &series, dt).map_err(anyhow::Error::msg)?;
        out.figures(dir, figs);
    }
    let summary = summarize(&meta, &records);
    if let Some(id) = rrd_file {
        match &summary.worst {
            Some(w) => {
                let values: Vec<f64> = meta.keys.iter().map(|k| w.parameters[k]).collect();
                let sc = study.scenario(&values, None)?;
                let sink = Sink::File(out.tmp(id).to_path_buf());
                let mut rec = plan.recorder(sink, &sc)?;
                super::simulate_sample(&sc, &plan, &mut rec)?;
                rec.finish_recording()?;
            }
            None => {
                eprintln!(
                    "--rrd-worst {}: not written: no sample ran, so there is no worst sample",
                    out.shown(id).display()
                );
                out.discard(id);
            }
        }
    }
    out.commit()?;
    report(&meta, &records, a.json)
}

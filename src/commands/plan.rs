//! `taut plan`: plan a scenario's path, verify it densely, report it.

use super::timing::{load, Timing};
use crate::output::{sibling, write_atomic};
use crate::report::{envelope_csv, timed_csv, PlanSummary};
use anyhow::{Context, Result};
use std::path::PathBuf;
use std::process::ExitCode;

#[derive(clap::Args)]
pub struct Args {
    /// Scenario TOML file.
    scenario: PathBuf,
    /// Print one JSON object instead of the text summary.
    #[arg(long)]
    json: bool,
    /// Write the constraint envelopes to FILE and the timed plan to FILE's `.timed.csv` sibling.
    #[arg(long, value_name = "FILE")]
    csv: Option<PathBuf>,
    /// Sample rate of the timed plan in the CSV, Hz.
    #[arg(long, default_value_t = 1000.0)]
    rate_hz: f64,
    /// Write SVG figures (envelopes with the planned profiles, SEW map with the path) into DIR.
    #[arg(long, value_name = "DIR")]
    plots: Option<PathBuf>,
    /// Override the scenario's timing method.
    #[arg(long, value_enum)]
    timing: Option<Timing>,
}

/// Plan, write the requested files, print the summary.
pub fn run(a: Args) -> Result<ExitCode> {
    let sc = load(Some(&a.scenario), a.timing)?;
    let rate_hz = a.rate_hz;
    anyhow::ensure!(
        rate_hz.is_finite() && rate_hz > 0.0 && rate_hz <= 1e6,
        "--rate-hz {rate_hz}: must be a number in (0, 1e6]"
    );
    let plan = sc.plan()?;
    let summary = PlanSummary::new(&sc.spec.name, &plan);
    if let Some(file) = &a.csv {
        let timed = sibling(file, "timed");
        write_atomic(file, envelope_csv(&plan).as_bytes())
            .with_context(|| format!("writing {}", file.display()))?;
        write_atomic(&timed, timed_csv(&sc.robot, &plan, rate_hz).as_bytes())
            .with_context(|| format!("writing {}", timed.display()))?;
    }
    if let Some(dir) = &a.plots {
        let figs = crate::plots::plan_figures(&sc.spec.name, &sc.robot, &plan).map_err(anyhow::Error::msg)?;
        crate::plots::write_figures(dir, &figs)
            .with_context(|| format!("writing figures into {}", dir.display()))?;
    }
    if a.json {
        println!("{}", serde_json::to_string_pretty(&summary)?);
    } else {
        print!("{}", summary.text());
    }
    Ok(ExitCode::SUCCESS)
}

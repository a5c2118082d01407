//! `taut plan`: plan a scenario's path, verify it densely, report it.

use super::timing::{load, Timing};
use crate::output::{sibling, DirId, FileId, Outputs};
use crate::report::{envelope_csv, timed_csv, PlanSummary};
use anyhow::Result;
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

impl Args {
    fn rate_hz(&self) -> Result<f64> {
        let rate_hz = self.rate_hz;
        anyhow::ensure!(
            rate_hz.is_finite() && rate_hz > 0.0 && rate_hz <= 1e6,
            "--rate-hz {rate_hz}: must be a number in (0, 1e6]"
        );
        Ok(rate_hz)
    }

    /// Check every output path (`--csv` FILE and its `.timed.csv` sibling, `--plots`) before any
    /// work.
    fn outputs(&self) -> Result<Staged> {
        let mut out = Outputs::new();
        out.scenario(&self.scenario);
        let csv = match &self.csv {
            Some(f) => Some((
                out.file("--csv", f)?,
                out.file("--csv (timed sibling)", &sibling(f, "timed"))?,
            )),
            None => None,
        };
        let plots = self.plots.as_deref().map(|p| out.dir("--plots", p)).transpose()?;
        Ok(Staged { out, csv, plots })
    }
}

/// The staged outputs of `taut plan`: the envelopes and timed-plan files, the figures' folder.
struct Staged {
    out: Outputs,
    csv: Option<(FileId, FileId)>,
    plots: Option<DirId>,
}

/// Plan, write the requested files, print the summary.
pub fn run(a: Args) -> Result<ExitCode> {
    crate::input::preflight_scenario(&a.scenario).map_err(anyhow::Error::msg)?;
    let sc = load(Some(&a.scenario), a.timing)?;
    let rate_hz = a.rate_hz()?;
    let Staged { mut out, csv, plots } = a.outputs()?;
    let plan = sc.plan()?;
    let summary = PlanSummary::new(&sc.spec.name, &plan);
    if let Some((envelopes, timed)) = csv {
        out.write(envelopes, envelope_csv(&plan).as_bytes())?;
        out.write(timed, timed_csv(&sc.robot, &plan, rate_hz).as_bytes())?;
    }
    if let Some(dir) = plots {
        let figs = crate::plots::plan_figures(&sc.spec.name, &sc.robot, &plan).map_err(anyhow::Error::msg)?;
        out.figures(dir, figs);
    }
    out.commit()?;
    if a.json {
        println!("{}", serde_json::to_string_pretty(&summary)?);
    } else {
        print!("{}", summary.text());
    }
    Ok(ExitCode::SUCCESS)
}

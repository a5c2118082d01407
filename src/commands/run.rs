//! `taut run`: plan a scenario, simulate it, check it; optionally record it to Rerun.

use super::timing::{load, Timing};
use crate::output::write_atomic;
use crate::run::{run_plan, Tee};
use crate::scenario::ScenarioError;
use anyhow::{Context, Result};
use std::path::PathBuf;
use std::process::ExitCode;
use taut_sim::{MemoryRecorder, Recorder};
use taut_telemetry::{RerunRecorder, Sink};

#[derive(clap::Args)]
pub struct Args {
    /// Scenario TOML file (default: the embedded paper T1).
    scenario: Option<PathBuf>,
    /// Print one JSON object instead of the text report.
    #[arg(long)]
    json: bool,
    /// Write one row per control tick to FILE.
    #[arg(long, value_name = "FILE")]
    csv: Option<PathBuf>,
    /// Write SVG figures (envelopes, displacements, velocities, errors, tensions, torques, SEW) into DIR.
    #[arg(long, value_name = "DIR")]
    plots: Option<PathBuf>,
    /// Override the scenario's timing method.
    #[arg(long, value_enum)]
    timing: Option<Timing>,
    /// Write a Rerun recording to FILE (open it with `rerun FILE`, viewer 0.36.x).
    #[arg(long, value_name = "FILE", conflicts_with_all = ["spawn", "connect"])]
    rrd: Option<PathBuf>,
    /// Stream to a new Rerun viewer (needs `rerun` 0.36.x on the PATH: pip install rerun-sdk==0.36.3).
    #[arg(long, conflicts_with = "connect")]
    spawn: bool,
    /// Stream to a running Rerun viewer at ADDR (host:port or rerun+http://host:port/proxy).
    #[arg(long, value_name = "ADDR")]
    connect: Option<String>,
    /// Set a numeric scenario key first, e.g. plant.payload_mass_kg=2.1 (repeatable; replays a
    /// `taut robust` sample).
    #[arg(long = "set", value_name = "KEY=V", requires = "scenario")]
    set: Vec<String>,
    /// Run even beyond the cap of 1e9 physics steps (about 50 minutes).
    #[arg(long)]
    allow_long_run: bool,
}

impl Args {
    /// Where the Rerun recording goes, if anywhere.
    fn sink(&self) -> Option<Sink> {
        match (&self.rrd, self.spawn, &self.connect) {
            (Some(f), _, _) => Some(Sink::File(f.clone())),
            (None, true, _) => Some(Sink::Spawn),
            (None, false, Some(a)) => Some(Sink::Connect(a.clone())),
            _ => None,
        }
    }
}

/// Plan, simulate (recording what was asked for), write the files, print the report; exit 1
/// if a check failed.
pub fn run(a: Args) -> Result<ExitCode> {
    let sc = match (&a.scenario, a.set.is_empty()) {
        (Some(p), false) => {
            let mut sc = crate::robust::load_with_sets(p, &a.set)?;
            if let Some(t) = a.timing {
                (sc.request.settings.timing, sc.spec.planner.timing) = (t.into(), t.into());
            }
            sc
        }
        _ => load(a.scenario.as_deref(), a.timing)?,
    };
    let plan = sc.plan()?;
    let (dt_s, simulated_s) = (sc.run.sim().dt_s, plan.tf_s + sc.run.sim().settle_s);
    let steps = crate::long_run::steps(simulated_s, dt_s);
    if !a.allow_long_run {
        crate::long_run::check_steps(steps, simulated_s, dt_s)
            .map_err(|m| anyhow::anyhow!("{}: {m}", sc.file))?;
    }
    let mut progress = crate::long_run::ProgressRecorder::new(steps, simulated_s);
    let mut memory = MemoryRecorder::new();
    let mut rerun = match a.sink() {
        Some(s) => Some(RerunRecorder::new(s, &sc.spec.name, &sc.plant, &plan)?),
        None => None,
    };
    let mut tee = Tee::default();
    if a.csv.is_some() || a.plots.is_some() {
        tee.recorders.push(&mut memory);
    }
    if let Some(r) = rerun.as_mut() {
        tee.recorders.push(r as &mut dyn Recorder);
    }
    if let Some(p) = progress.as_mut() {
        tee.recorders.push(p);
    }
    crate::interrupt::install();
    let outcome = match run_plan(&sc, plan, &mut tee) {
        Ok(o) => o,
        Err(e) => {
            let time_s = match e {
                ScenarioError::Sim {
                    source: taut_sim::SimError::Interrupted { time_s },
                    ..
                } => time_s,
                e => return Err(e.into()),
            };
            // the recorders go first: a Rerun file's temporary is removed, nothing is written
            drop(tee);
            drop(rerun);
            eprintln!(
                "{}: interrupted (Ctrl-C) at t = {time_s:.4} s of {simulated_s:.4} s simulated; nothing written",
                sc.file
            );
            return Ok(ExitCode::from(crate::interrupt::EXIT_CODE));
        }
    };
    drop(tee);
    if let Some(r) = rerun {
        r.finish_recording()?;
    }
    if let Some(file) = &a.csv {
        let mut bytes = Vec::new();
        memory.write_csv(&mut bytes)?;
        write_atomic(file, &bytes).with_context(|| format!("writing {}", file.display()))?;
    }
    if let Some(dir) = &a.plots {
        let name = &sc.spec.name;
        let mut figs =
            crate::plots::plan_figures(name, &sc.robot, &outcome.plan).map_err(anyhow::Error::msg)?;
        figs.extend(crate::plots::run_figures(name, &sc.plant, &memory.samples).map_err(anyhow::Error::msg)?);
        crate::plots::write_figures(dir, &figs)
            .with_context(|| format!("writing figures into {}", dir.display()))?;
    }
    if a.json {
        println!("{}", serde_json::to_string_pretty(&outcome.json(&sc))?);
    } else {
        print!("{}", outcome.text(&sc));
    }
    Ok(if outcome.summary.passed {
        ExitCode::SUCCESS
    } else {
        ExitCode::from(1)
    })
}

//! `taut run`: plan a scenario, simulate it, check it; optionally record it to Rerun.

use super::timing::Edits;
use crate::output::{DirId, FileId, Outputs};
use crate::run::{run_plan, CsvRecorder, RunOutcome, Tee};
use crate::run_body::{run_body_plan, BodyOutcome};
use crate::run_chain::{run_chain_plan, ChainOutcome};
use crate::scenario::ScenarioError;
use anyhow::{Context, Result};
use std::path::{Path, PathBuf};
use std::process::ExitCode;
use taut_sim::identify::RigLogWriter;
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
    /// Write the rig log to FILE: what a real machine records (time, applied motor torques,
    /// encoder counts; no true tensions or positions), the input of `taut identify`.
    #[arg(long, value_name = "FILE")]
    rig_log: Option<PathBuf>,
    /// Write SVG figures (envelopes, displacements, velocities, errors, tensions, torques, SEW) into DIR.
    #[arg(long, value_name = "DIR")]
    plots: Option<PathBuf>,
    #[command(flatten)]
    edits: Edits,
    /// Write a Rerun recording to FILE (open it with `rerun FILE`, viewer 0.36.x).
    #[arg(long, value_name = "FILE", conflicts_with_all = ["spawn", "connect"])]
    rrd: Option<PathBuf>,
    /// Stream to a new Rerun viewer (needs `rerun` 0.36.x on the PATH: pip install rerun-sdk==0.36.3).
    #[arg(long, conflicts_with = "connect")]
    spawn: bool,
    /// Stream to a running Rerun viewer at ADDR (host:port or rerun+http://host:port/proxy).
    #[arg(long, value_name = "ADDR")]
    connect: Option<String>,
    /// Run even beyond the cap of 1e9 physics steps (about 50 minutes).
    #[arg(long)]
    allow_long_run: bool,
}

impl Args {
    /// Where the Rerun recording goes, if anywhere: a file's recording goes to its staged
    /// temporary `rrd_tmp` (renamed at the commit).
    fn sink(&self, rrd_tmp: Option<&Path>) -> Option<Sink> {
        match (rrd_tmp, self.spawn, &self.connect) {
            (Some(f), _, _) => Some(Sink::File(f.to_path_buf())),
            (None, true, _) => Some(Sink::Spawn),
            (None, false, Some(a)) => Some(Sink::Connect(a.clone())),
            _ => None,
        }
    }

    /// Check every output path and stage its temporary, before any work.
    fn outputs(&self) -> Result<Staged> {
        let mut out = Outputs::new();
        if let Some(p) = &self.scenario {
            out.scenario(p);
        }
        let csv = self.csv.as_deref().map(|p| out.file("--csv", p)).transpose()?;
        let rig_log = self
            .rig_log
            .as_deref()
            .map(|p| out.file("--rig-log", p))
            .transpose()?;
        let rrd = self.rrd.as_deref().map(|p| out.file("--rrd", p)).transpose()?;
        if let Some(id) = rrd {
            // the recorder writes `.NAME.PID.partial` beside the path it is given, then renames
            let tmp = out.tmp(id).to_path_buf();
            let name = tmp.file_name().unwrap_or_default().to_string_lossy().to_string();
            out.also_remove(
                id,
                tmp.with_file_name(format!(".{name}.{}.partial", std::process::id())),
            );
        }
        let plots = self.plots.as_deref().map(|p| out.dir("--plots", p)).transpose()?;
        Ok(Staged {
            out,
            csv,
            rig_log,
            rrd,
            plots,
        })
    }
}

/// The staged outputs of a run.
struct Staged {
    out: Outputs,
    csv: Option<FileId>,
    rig_log: Option<FileId>,
    rrd: Option<FileId>,
    plots: Option<DirId>,
}

impl Staged {
    fn rrd_tmp(&self) -> Option<PathBuf> {
        self.rrd.map(|id| self.out.tmp(id).to_path_buf())
    }
}

/// Plan, simulate (recording what was asked for), write the files, print the report; exit 1
/// if a check failed.
pub fn run(a: Args) -> Result<ExitCode> {
    if let Some(p) = &a.scenario {
        crate::input::preflight_scenario(p).map_err(anyhow::Error::msg)?;
    }
    let sc = a.edits.load(a.scenario.as_deref())?;
    let mut staged = a.outputs()?;
    let plan = Planned::of(&sc)?;
    let (dt_s, simulated_s) = (sc.run.sim().dt_s, plan.duration_s() + sc.run.sim().settle_s);
    let steps = crate::long_run::steps(simulated_s, dt_s);
    if !a.allow_long_run {
        crate::long_run::check_steps(steps, simulated_s, dt_s)
            .map_err(|m| anyhow::anyhow!("{}: {m}", sc.file))?;
    }
    let mut progress = crate::long_run::ProgressRecorder::new(steps, simulated_s);
    let mut memory = MemoryRecorder::new();
    let mut csv = match staged.csv {
        Some(id) => Some(
            CsvRecorder::new(staged.out.open(id)?, &sc.plant)
                .with_context(|| format!("writing {}", staged.out.shown(id).display()))?,
        ),
        None => None,
    };
    let mut rig_log = match staged.rig_log {
        Some(id) => Some(RigLogWriter::new(
            std::io::BufWriter::new(staged.out.open(id)?),
            &sc.plant,
        )),
        None => None,
    };
    let mut rerun = match (a.sink(staged.rrd_tmp().as_deref()), &plan) {
        (Some(s), Planned::Point(p)) => Some(RerunRecorder::new(s, &sc.spec.name, &sc.plant, p)?),
        (Some(s), Planned::Body(p)) => Some(RerunRecorder::new_body(s, &sc.spec.name, &sc.plant, p)?),
        (Some(s), Planned::Chain(p)) => Some(RerunRecorder::new_chain(s, &sc.spec.name, &sc.plant, p)?),
        (None, _) => None,
    };
    let mut tee = Tee::default();
    if a.plots.is_some() {
        tee.recorders.push(&mut memory);
    }
    if let Some(c) = csv.as_mut() {
        tee.recorders.push(c);
    }
    if let Some(r) = rig_log.as_mut() {
        tee.recorders.push(r);
    }
    if let Some(r) = rerun.as_mut() {
        tee.recorders.push(r as &mut dyn Recorder);
    }
    if let Some(p) = progress.as_mut() {
        tee.recorders.push(p);
    }
    let cooperation = crate::interrupt::cooperate();
    let ran = plan.run(&sc, &mut tee);
    drop(tee);
    let interrupted_at = match &ran {
        Err(ScenarioError::Sim {
            source: taut_sim::SimError::Interrupted { time_s },
            ..
        }) => Some(format!("at t = {time_s:.4} s of {simulated_s:.4} s simulated")),
        _ if crate::interrupt::requested() => Some(format!("after the run ({simulated_s:.4} s simulated)")),
        _ => None,
    };
    if let Some(when) = interrupted_at {
        // the recorders go first (a Rerun file's temporary is removed), then the staged outputs
        drop((rerun, csv, rig_log, staged));
        return Ok(crate::interrupt::report(&format!(
            "{}: interrupted ({}) {when}; nothing written",
            sc.file,
            crate::interrupt::signal_name()
        )));
    }
    drop(cooperation);
    let outcome = ran?;
    if let Some(r) = rerun {
        r.finish_recording()?;
    }
    if let (Some(c), Some(id)) = (csv, staged.csv) {
        c.finish_file()
            .with_context(|| format!("writing {}", staged.out.shown(id).display()))?;
    }
    if let (Some(r), Some(id)) = (rig_log, staged.rig_log) {
        r.finish_file()
            .with_context(|| format!("writing {}", staged.out.shown(id).display()))?;
    }
    if let Some(dir) = staged.plots {
        let name = &sc.spec.name;
        let mut figs = outcome.plan_figures(&sc)?;
        figs.extend(crate::plots::run_figures(name, &sc.plant, &memory.samples).map_err(anyhow::Error::msg)?);
        figs.extend(crate::plots::orientation_error_figure(name, &memory.samples));
        staged.out.figures(dir, figs);
    }
    staged.out.commit()?;
    let (json, text) = match &outcome {
        Ran::Point(o) => (serde_json::to_string_pretty(&o.json(&sc))?, o.text(&sc)),
        Ran::Body(o) => (serde_json::to_string_pretty(&o.json(&sc))?, o.text(&sc)),
        Ran::Chain(o) => (serde_json::to_string_pretty(&o.json(&sc))?, o.text(&sc)),
    };
    if a.json {
        println!("{json}");
    } else {
        print!("{text}");
    }
    Ok(if outcome.summary().passed {
        ExitCode::SUCCESS
    } else {
        ExitCode::from(1)
    })
}

/// The plan of a run: a point payload's, a rigid body's or a payload's on a passive chain.
enum Planned {
    Point(Box<taut_planner::Plan>),
    Body(Box<taut_planner::body_plan::BodyPlan>),
    Chain(Box<taut_planner::chain_plan::ChainPlan>),
}

impl Planned {
    fn of(sc: &crate::Scenario) -> Result<Planned, ScenarioError> {
        Ok(match (&sc.chain, &sc.body) {
            (Some(_), _) => Planned::Chain(Box::new(sc.plan_chain()?)),
            (None, None) => Planned::Point(Box::new(sc.plan()?)),
            (None, Some(_)) => Planned::Body(Box::new(sc.plan_body()?)),
        })
    }

    fn duration_s(&self) -> f64 {
        match self {
            Planned::Point(p) => p.tf_s,
            Planned::Body(p) => p.duration_s,
            Planned::Chain(p) => p.duration_s,
        }
    }

    fn run(self, sc: &crate::Scenario, recorder: &mut dyn Recorder) -> Result<Ran, ScenarioError> {
        Ok(match self {
            Planned::Point(p) => Ran::Point(Box::new(run_plan(sc, *p, recorder)?)),
            Planned::Body(p) => Ran::Body(Box::new(run_body_plan(sc, *p, recorder)?)),
            Planned::Chain(p) => Ran::Chain(Box::new(run_chain_plan(sc, *p, recorder)?)),
        })
    }
}

/// What a run gave: a point payload's outcome, a rigid body's or a chain's.
enum Ran {
    Point(Box<RunOutcome>),
    Body(Box<BodyOutcome>),
    Chain(Box<ChainOutcome>),
}

impl Ran {
    fn summary(&self) -> &crate::summary::RunSummary {
        match self {
            Ran::Point(o) => &o.summary,
            Ran::Body(o) => &o.summary,
            Ran::Chain(o) => &o.summary,
        }
    }

    /// The plan's figures: a point's envelopes, or a body's profile and scene (the run's
    /// `tensions.svg` draws the simulated tensions).
    fn plan_figures(&self, sc: &crate::Scenario) -> Result<Vec<(String, String)>> {
        let name = &sc.spec.name;
        match (self, &sc.body) {
            (Ran::Point(o), _) => {
                crate::plots::plan_figures(name, &sc.robot, &o.plan).map_err(anyhow::Error::msg)
            }
            (Ran::Body(o), Some(b)) => {
                let drawn = crate::report_body::samples(
                    &sc.robot,
                    b,
                    &o.plan,
                    crate::report_body::even_times(&o.plan, 2000),
                );
                let figs = crate::plots::body_plan_figures(name, &sc.robot, &drawn, b.limits.speed_limit);
                Ok(figs.into_iter().filter(|(f, _)| f != "tensions.svg").collect())
            }
            // a chain's run figures draw the simulated motion; its plan's are `taut plan --plots`
            (Ran::Body(_), None) | (Ran::Chain(_), _) => Ok(Vec::new()),
        }
    }
}

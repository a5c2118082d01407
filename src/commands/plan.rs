//! `taut plan`: plan a scenario's path, verify it densely, report it.

use super::timing::Edits;
use crate::output::{sibling, DirId, FileId, Outputs};
use crate::report::{actuator_csv, envelope_csv, timed_csv, PlanSummary};
use anyhow::Result;
use std::path::PathBuf;
use std::process::ExitCode;
use taut_sim::prelude::Controller;
use taut_sim::Reference as _;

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
    /// Write the actuator-space setpoints (per tick and cable: free length to command, pulley
    /// angle, speed and acceleration, feed-forward motor torque, tension) to FILE.
    #[arg(long, value_name = "FILE")]
    actuators: Option<PathBuf>,
    /// Sample rate of the timed plan (default 1000) and of the actuator setpoints (default the
    /// scenario's `sim.control_rate_hz`), Hz.
    #[arg(long, value_name = "HZ")]
    rate_hz: Option<f64>,
    /// Write SVG figures (envelopes with the planned profiles, SEW map with the path) into DIR.
    #[arg(long, value_name = "DIR")]
    plots: Option<PathBuf>,
    #[command(flatten)]
    edits: Edits,
}

impl Args {
    /// `--rate-hz`, or `default` without it.
    fn rate_hz(&self, default: f64) -> Result<f64> {
        let Some(rate_hz) = self.rate_hz else {
            return Ok(default);
        };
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
        let actuators = self
            .actuators
            .as_deref()
            .map(|f| out.file("--actuators", f))
            .transpose()?;
        let plots = self.plots.as_deref().map(|p| out.dir("--plots", p)).transpose()?;
        Ok(Staged {
            out,
            csv,
            actuators,
            plots,
        })
    }
}

/// The staged outputs of `taut plan`: the envelopes and timed-plan files, the figures' folder.
struct Staged {
    out: Outputs,
    csv: Option<(FileId, FileId)>,
    actuators: Option<FileId>,
    plots: Option<DirId>,
}

/// Plan, write the requested files, print the summary.
pub fn run(a: Args) -> Result<ExitCode> {
    crate::input::preflight_scenario(&a.scenario).map_err(anyhow::Error::msg)?;
    let sc = a.edits.load(Some(&a.scenario))?;
    let rate_hz = a.rate_hz(1000.0)?;
    let setpoint_rate_hz = a.rate_hz(sc.run.sim().control_rate_hz)?;
    let staged = a.outputs()?;
    if sc.chain.is_some() {
        return plan_chain(&sc, a.json, staged, (rate_hz, setpoint_rate_hz));
    }
    if let Some(b) = &sc.body {
        return plan_body(&sc, b, a.json, staged, (rate_hz, setpoint_rate_hz));
    }
    let Staged {
        mut out,
        csv,
        actuators,
        plots,
    } = staged;
    let plan = sc.plan()?;
    let summary = PlanSummary::new(&sc.spec.name, &plan);
    if let Some((envelopes, timed)) = csv {
        out.write(envelopes, envelope_csv(&plan).as_bytes())?;
        out.write(timed, timed_csv(&sc.robot, &plan, rate_hz).as_bytes())?;
    }
    if let Some(file) = actuators {
        let mut controller = Controller::new(&sc.robot, &sc.run, plan.start_m())?;
        let setpoints = controller.actuator_setpoints(&plan, setpoint_rate_hz)?;
        out.write(file, actuator_csv(&setpoints).as_bytes())?;
    }
    if let Some(dir) = plots {
        let figs = crate::plots::plan_figures(&sc.spec.name, &sc.robot, &plan).map_err(anyhow::Error::msg)?;
        out.figures(dir, figs);
    }
    out.commit()?;
    if a.json {
        println!("{}", serde_json::to_string_pretty(&summary)?);
    } else {
        print!("{}", summary.text(|i| crate::run::cable_label(&sc, i)));
    }
    Ok(ExitCode::SUCCESS)
}

/// `taut plan` of a rigid body: the body's plan, its CSV files and figures, the summary.
fn plan_body(
    sc: &crate::Scenario,
    b: &crate::scenario_body::BodyRequest,
    json: bool,
    Staged {
        mut out,
        csv,
        actuators,
        plots,
    }: Staged,
    (rate_hz, setpoint_rate_hz): (f64, f64),
) -> Result<ExitCode> {
    use crate::report_body::{even_times, path_csv, rate_times, samples, timed_csv, BodyPlanSummary};
    let plan = sc.plan_body()?;
    let n = plan.verification.samples.clamp(2, 100_000);
    let dense = samples(&sc.robot, b, &plan, even_times(&plan, n));
    let summary = BodyPlanSummary::new(&sc.spec.name, b, sc.request.path.kind(), &plan, &dense);
    if let Some((path, timed)) = csv {
        let points = (b.limits.grid_points * b.path.pieces().len()).min(1_000_000);
        out.write(path, path_csv(&sc.robot, b, points).as_bytes())?;
        let at = samples(&sc.robot, b, &plan, rate_times(&plan, rate_hz).into_iter());
        out.write(timed, timed_csv(sc.robot.cable_count(), &at).as_bytes())?;
    }
    if let Some(file) = actuators {
        let start = plan.sample_pose(0.0).pose()[0];
        let mut controller = taut_sim::controller::BodyController::new(&sc.robot, &sc.run, start)?;
        let setpoints = controller.actuator_setpoints(&plan, setpoint_rate_hz)?;
        out.write(file, actuator_csv(&setpoints).as_bytes())?;
    }
    if let Some(dir) = plots {
        let drawn = samples(&sc.robot, b, &plan, even_times(&plan, 2000));
        let figs = crate::plots::body_plan_figures(&sc.spec.name, &sc.robot, &drawn, b.limits.speed_limit);
        out.figures(dir, figs);
    }
    out.commit()?;
    if json {
        println!("{}", serde_json::to_string_pretty(&summary)?);
    } else {
        print!("{}", summary.text(|i| crate::run::cable_label(sc, i)));
    }
    Ok(ExitCode::SUCCESS)
}

/// `taut plan` of a payload on a passive chain: the chain's plan, its timed CSV and figures, the
/// summary.
fn plan_chain(
    sc: &crate::Scenario,
    json: bool,
    Staged {
        mut out,
        csv,
        actuators,
        plots,
    }: Staged,
    (rate_hz, setpoint_rate_hz): (f64, f64),
) -> Result<ExitCode> {
    use crate::report_chain::{even_times, rate_times, samples, timed_csv, ChainPlanSummary};
    let c = sc
        .chain
        .as_ref()
        .ok_or_else(|| anyhow::anyhow!("{}: no chain", sc.file))?;
    let plan = sc.plan_chain()?;
    let chain = taut_planner::chain_plan::chain_of(&sc.robot)?;
    let (lo, hi) = (sc.robot.params.limits.min_n(), sc.robot.params.limits.max_n());
    let at = |times: &mut dyn Iterator<Item = f64>| {
        samples(&chain, &plan, times, lo, hi).map_err(|e| anyhow::anyhow!("{}: {e}", sc.file))
    };
    let n = plan.verification.samples.clamp(2, 100_000);
    let dense = at(&mut even_times(&plan, n))?;
    let summary = ChainPlanSummary::new(&sc.spec.name, &chain, c, sc.request.path.kind(), &plan, &dense);
    if let Some((path, timed)) = csv {
        // the plan's own samples, then the timed plan at the rate
        out.write(path, timed_csv(&chain, &dense).as_bytes())?;
        let rows = at(&mut rate_times(&plan, rate_hz).into_iter())?;
        out.write(timed, timed_csv(&chain, &rows).as_bytes())?;
    }
    if let Some(file) = actuators {
        // the controller's own start: its model's inverse kinematics of the plan's start
        let start = taut_sim::controller::joint_reference(&chain, &plan.reference_at(0.0), 0.0)?[0].clone();
        let mut controller = taut_sim::controller::ChainController::new(&sc.robot, &sc.run, &start)?;
        let setpoints = controller.actuator_setpoints(&plan, setpoint_rate_hz)?;
        out.write(file, actuator_csv(&setpoints).as_bytes())?;
    }
    if let Some(dir) = plots {
        let drawn = at(&mut even_times(&plan, 2000))?;
        out.figures(
            dir,
            crate::plots::chain_plan_figures(&sc.spec.name, &sc.robot, &drawn, c.limits.speed_limit),
        );
    }
    out.commit()?;
    if json {
        println!("{}", serde_json::to_string_pretty(&summary)?);
    } else {
        print!("{}", summary.text(|i| crate::run::cable_label(sc, i)));
    }
    Ok(ExitCode::SUCCESS)
}

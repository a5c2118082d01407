//! `taut`: plan tension-safe trajectories for cable robots, simulate them, report.
//!
//! This file parses the command line and dispatches; each subcommand lives in
//! `src/commands/`.

use clap::{Parser, Subcommand};
use std::process::ExitCode;
use taut::commands::{check, compare, identify, init, plan, run, sew, sweep};

#[derive(Parser)]
#[command(
    name = "taut",
    version,
    about = "Testbed for cable-driven parallel robots: tension-safe planning, elastic-cable simulation, telemetry"
)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand)]
enum Command {
    /// Plan a scenario's path and verify its tensions densely.
    Plan(plan::Args),
    /// Plan a scenario, simulate it with elastic cables, motors and the controller, and check it.
    /// Without a file, runs the paper's T1 built into the binary.
    Run(run::Args),
    /// The three timings (quintic, time-optimal, smooth) side by side, planned and simulated.
    Compare(compare::Args),
    /// Run every scenario found (in parallel) and summarise; exit 1 if any check failed.
    Check(check::Args),
    /// Grid or Monte Carlo sweep over numeric scenario keys, in parallel; one CSV row per run.
    Sweep(sweep::Args),
    /// Monte Carlo over plant uncertainty: slack probability, tension and tracking quantiles, the
    /// worst sample; a robust tension margin; shards and their merge.
    Robust(taut::robust::command::Args),
    /// Map the static equilibrium workspace of a robot over its base polygon.
    Sew(sew::Args),
    /// Fit a robot's payload mass and drive parameters (inertia, viscous and Coulomb friction) to a
    /// rig log by least squares, with standard errors; say what the log could not identify.
    Identify(identify::Args),
    /// Write a commented starting robot file or scenario file (never over an existing file).
    Init(init::Args),
}

fn main() -> ExitCode {
    let cli = match Cli::try_parse() {
        Ok(cli) => cli,
        // help and version go to stdout as clap prints them; a usage error to stderr, bounded
        // (clap repeats the value, which may be a 40 000-character key)
        Err(e) if !e.use_stderr() => e.exit(),
        Err(e) => {
            eprintln!("{}", taut::message::tidy(e.render().to_string().trim_end()));
            return ExitCode::from(2);
        }
    };
    taut::interrupt::install(match &cli.command {
        Command::Plan(_) => "plan",
        Command::Run(_) => "run",
        Command::Compare(_) => "compare",
        Command::Check(_) => "check",
        Command::Sweep(_) => "sweep",
        Command::Robust(_) => "robust",
        Command::Sew(_) => "sew",
        Command::Init(_) => "init",
        Command::Identify(_) => "identify",
    });
    let result = match cli.command {
        Command::Plan(a) => plan::run(a),
        Command::Run(a) => run::run(a),
        Command::Compare(a) => compare::run(a),
        Command::Check(a) => check::run(a),
        Command::Sweep(a) => sweep::run(a),
        Command::Sew(a) => sew::run(a),
        Command::Init(a) => init::run(a),
        Command::Identify(a) => identify::run(a),
        Command::Robust(a) => taut::robust::command::run(a),
    };
    result.unwrap_or_else(|e| {
        eprintln!("error: {}", taut::message::tidy(&describe(&e)));
        ExitCode::from(2)
    })
}

/// The error and its causes, up to the first cause whose text the message already contains
/// (that cause was shown with all it chose to show of its own causes).
fn describe(e: &anyhow::Error) -> String {
    let mut msg = e.to_string();
    for cause in e.chain().skip(1) {
        let c = cause.to_string();
        if msg.contains(&c) {
            break;
        }
        msg = format!("{msg}: {c}");
    }
    msg
}

//! `taut`: plan tension-safe trajectories for cable robots, simulate them, report.
//!
//! This file parses the command line and dispatches; each subcommand lives in
//! `src/commands/`. A reader that closes stdout early (`taut ... | head`) ends every command
//! quietly with exit code 141 ([`quiet_broken_pipe`]).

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
    /// Every timing side by side, planned and simulated (a point's quintic rules, time-optimal,
    /// smooth and rate-limited; a rigid body's three; a chain's quintic and time-optimal, with the
    /// reason it has no other).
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

/// Whether `text` (a panic's message or an error's) is a write to a closed pipe.
fn is_broken_pipe(text: &str) -> bool {
    text.contains(&std::io::Error::from(std::io::ErrorKind::BrokenPipe).to_string())
        || text.contains(&std::io::Error::from_raw_os_error(libc::EPIPE).to_string())
}

/// Rust ignores SIGPIPE, so a write to stdout after its reader has gone fails with EPIPE:
/// `println!` then panics ("failed printing to stdout") and an explicit write returns the error.
/// Both end the process quietly with 141 instead ([`taut::interrupt::broken_pipe`]): the panic
/// hook for the first, [`main`]'s error path for the second; any other panic is reported as
/// before.
fn quiet_broken_pipe() {
    let default = std::panic::take_hook();
    std::panic::set_hook(Box::new(move |info| {
        let payload = info.payload();
        let text = payload
            .downcast_ref::<String>()
            .map(String::as_str)
            .or_else(|| payload.downcast_ref::<&str>().copied())
            .unwrap_or("");
        if text.contains("failed printing to stdout") && is_broken_pipe(text) {
            taut::interrupt::broken_pipe();
        }
        default(info);
    }));
}

fn main() -> ExitCode {
    quiet_broken_pipe();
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
        let pipe = e.chain().any(|c| {
            c.downcast_ref::<std::io::Error>()
                .is_some_and(|io| io.kind() == std::io::ErrorKind::BrokenPipe)
        });
        if pipe {
            taut::interrupt::broken_pipe();
        }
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

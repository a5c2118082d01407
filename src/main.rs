//! `taut`: plan tension-safe trajectories for cable robots, simulate them, report.

use anyhow::{Context, Result};
use clap::{Parser, Subcommand};
use std::path::{Path, PathBuf};
use std::process::ExitCode;
use taut::output::{sibling, write_atomic, Csv};
use taut::report::{envelope_csv, timed_csv, PlanSummary};
use taut::Scenario;
use taut_robot::prelude::*;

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
    Plan {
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
    },
    /// Plan a scenario, simulate it with elastic cables, motors and the controller, and check it.
    /// Without a file, runs the paper's T1 built into the binary.
    Run {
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
    },
    /// The three timings (quintic, time-optimal, smooth) side by side, planned and simulated.
    Compare {
        /// Scenario TOML file.
        scenario: PathBuf,
        /// Print JSON.
        #[arg(long)]
        json: bool,
    },
    /// Run every scenario found (in parallel) and summarise; exit 1 if any check failed.
    Check {
        /// Scenario files or folders (searched recursively for *.toml); default `scenarios/`.
        paths: Vec<PathBuf>,
        /// Write JUnit XML (one testcase per scenario) to FILE.
        #[arg(long, value_name = "FILE")]
        junit: Option<PathBuf>,
        /// Print the summary as JSON.
        #[arg(long)]
        json: bool,
    },
    /// Grid or Monte Carlo sweep over numeric scenario keys, in parallel; one CSV row per run.
    Sweep {
        /// Scenario TOML file.
        scenario: PathBuf,
        /// `key=a..b:n`: vary a dotted scenario key (e.g. overrides.payload_mass_kg=1.5..2.5:5). Repeatable.
        #[arg(long, required = true)]
        vary: Vec<taut::sweep::Vary>,
        /// Monte Carlo: N uniform samples in the ranges instead of a grid.
        #[arg(long, value_name = "N")]
        samples: Option<usize>,
        /// Seed of the Monte Carlo samples.
        #[arg(long, default_value_t = 1)]
        seed: u64,
        /// Run only the K-th of N slices (1-based), for array jobs; slices' CSVs concatenate.
        #[arg(long, value_name = "K/N")]
        shard: Option<taut::sweep::Shard>,
        /// CSV output (default: stdout). Only slice 1 writes the header.
        #[arg(long, value_name = "FILE")]
        csv: Option<PathBuf>,
    },
    /// Map the static equilibrium workspace of a robot over its base polygon.
    Sew {
        /// Robot TOML file.
        robot: PathBuf,
        /// Print one JSON object.
        #[arg(long)]
        json: bool,
        /// Write one row per grid point (x_m, y_m, class, tension1_n, tension2_n).
        #[arg(long, value_name = "FILE")]
        csv: Option<PathBuf>,
        /// Grid points along X.
        #[arg(long, default_value_t = 72)]
        nx: usize,
        /// Grid points along Y.
        #[arg(long, default_value_t = 112)]
        ny: usize,
    },
}

/// Timing methods on the command line.
#[derive(Clone, Copy, clap::ValueEnum)]
enum Timing {
    Quintic,
    TimeOptimal,
    Smooth,
}

impl From<Timing> for taut_planner::TimingMethod {
    fn from(t: Timing) -> Self {
        match t {
            Timing::Quintic => taut_planner::TimingMethod::Quintic,
            Timing::TimeOptimal => taut_planner::TimingMethod::TimeOptimal,
            Timing::Smooth => taut_planner::TimingMethod::Smooth,
        }
    }
}

fn load(path: Option<&Path>, timing: Option<Timing>) -> Result<Scenario> {
    let mut sc = match path {
        Some(p) => Scenario::load(p)?,
        None => Scenario::embedded_t1(),
    };
    if let Some(t) = timing {
        sc.request.settings.timing = t.into();
        sc.spec.planner.timing = t.into();
    }
    Ok(sc)
}

fn main() -> ExitCode {
    let cli = Cli::parse();
    match run(cli) {
        Ok(code) => code,
        Err(e) => {
            eprintln!("error: {}", describe(&e));
            ExitCode::from(2)
        }
    }
}

/// The error and its causes, skipping causes whose text the message already contains.
fn describe(e: &anyhow::Error) -> String {
    let mut msg = e.to_string();
    for cause in e.chain().skip(1) {
        let c = cause.to_string();
        if !msg.contains(&c) {
            msg = format!("{msg}: {c}");
        }
    }
    msg
}

fn run(cli: Cli) -> Result<ExitCode> {
    match cli.command {
        Command::Plan {
            scenario,
            json,
            csv,
            rate_hz,
            plots,
            timing,
        } => cmd_plan(
            &load(Some(&scenario), timing)?,
            json,
            csv.as_deref(),
            rate_hz,
            plots.as_deref(),
        ),
        Command::Compare { scenario, json } => cmd_compare(&scenario, json),
        Command::Check { paths, junit, json } => cmd_check(paths, junit.as_deref(), json),
        Command::Sweep {
            scenario,
            vary,
            samples,
            seed,
            shard,
            csv,
        } => cmd_sweep(&scenario, &vary, samples, seed, shard, csv.as_deref()),
        Command::Run {
            scenario,
            json,
            csv,
            plots,
            timing,
            rrd,
            spawn,
            connect,
        } => {
            let sink = match (rrd, spawn, connect) {
                (Some(f), _, _) => Some(taut_telemetry::Sink::File(f)),
                (None, true, _) => Some(taut_telemetry::Sink::Spawn),
                (None, false, Some(a)) => Some(taut_telemetry::Sink::Connect(a)),
                _ => None,
            };
            cmd_run(
                &load(scenario.as_deref(), timing)?,
                json,
                csv.as_deref(),
                plots.as_deref(),
                sink,
            )
        }
        Command::Sew {
            robot,
            json,
            csv,
            nx,
            ny,
        } => cmd_sew(&robot, json, csv.as_deref(), nx, ny),
    }
}

fn cmd_plan(
    sc: &Scenario,
    json: bool,
    csv: Option<&Path>,
    rate_hz: f64,
    plots: Option<&Path>,
) -> Result<ExitCode> {
    anyhow::ensure!(
        rate_hz.is_finite() && rate_hz > 0.0 && rate_hz <= 1e6,
        "--rate-hz {rate_hz}: must be a number in (0, 1e6]"
    );
    let plan = sc.plan()?;
    let summary = PlanSummary::new(&sc.spec.name, &plan);
    if let Some(file) = csv {
        let timed = sibling(file, "timed");
        write_atomic(file, envelope_csv(&plan).as_bytes())
            .with_context(|| format!("writing {}", file.display()))?;
        write_atomic(&timed, timed_csv(&sc.robot, &plan, rate_hz).as_bytes())
            .with_context(|| format!("writing {}", timed.display()))?;
    }
    if let Some(dir) = plots {
        let figs = taut::plots::plan_figures(&sc.spec.name, &sc.robot, &plan).map_err(anyhow::Error::msg)?;
        taut::plots::write_figures(dir, &figs)
            .with_context(|| format!("writing figures into {}", dir.display()))?;
    }
    if json {
        println!("{}", serde_json::to_string_pretty(&summary)?);
    } else {
        print!("{}", summary.text());
    }
    Ok(ExitCode::SUCCESS)
}

fn cmd_compare(path: &Path, json: bool) -> Result<ExitCode> {
    let sc = Scenario::load(path)?;
    let rows = taut::compare::compare(&sc);
    if json {
        println!("{}", serde_json::to_string_pretty(&rows)?);
    } else {
        print!("{}", taut::compare::table(&sc, &rows));
    }
    Ok(ExitCode::SUCCESS)
}

fn cmd_run(
    sc: &Scenario,
    json: bool,
    csv: Option<&Path>,
    plots: Option<&Path>,
    sink: Option<taut_telemetry::Sink>,
) -> Result<ExitCode> {
    let plan = sc.plan()?;
    let mut memory = taut_sim::MemoryRecorder::new();
    let mut rerun = match sink {
        Some(s) => Some(taut_telemetry::RerunRecorder::new(
            s,
            &sc.spec.name,
            &sc.robot,
            &plan,
        )?),
        None => None,
    };
    let mut tee = taut::run::Tee::default();
    if csv.is_some() || plots.is_some() {
        tee.recorders.push(&mut memory);
    }
    if let Some(r) = rerun.as_mut() {
        tee.recorders.push(r);
    }
    let outcome = taut::run::run_plan(sc, plan, &mut tee)?;
    drop(tee);
    if let Some(r) = rerun {
        r.finish_recording()?;
    }
    if let Some(file) = csv {
        let mut bytes = Vec::new();
        memory.write_csv(&mut bytes)?;
        write_atomic(file, &bytes).with_context(|| format!("writing {}", file.display()))?;
    }
    if let Some(dir) = plots {
        let name = &sc.spec.name;
        let mut figs =
            taut::plots::plan_figures(name, &sc.robot, &outcome.plan).map_err(anyhow::Error::msg)?;
        figs.extend(taut::plots::run_figures(name, &sc.robot, &memory.samples).map_err(anyhow::Error::msg)?);
        taut::plots::write_figures(dir, &figs)
            .with_context(|| format!("writing figures into {}", dir.display()))?;
    }
    if json {
        println!("{}", serde_json::to_string_pretty(&outcome.json(sc))?);
    } else {
        print!("{}", outcome.text(sc));
    }
    Ok(if outcome.passed {
        ExitCode::SUCCESS
    } else {
        ExitCode::from(1)
    })
}

fn cmd_check(paths: Vec<PathBuf>, junit: Option<&Path>, json: bool) -> Result<ExitCode> {
    use std::io::IsTerminal;
    let paths = if paths.is_empty() {
        vec![PathBuf::from("scenarios")]
    } else {
        paths
    };
    let files = taut::suite::collect(&paths).map_err(anyhow::Error::msg)?;
    anyhow::ensure!(!files.is_empty(), "no scenario files (*.toml) under {paths:?}");
    let n = files.len();
    let tty = std::io::stderr().is_terminal();
    let bar = indicatif::ProgressBar::new(n as u64);
    if tty {
        bar.set_style(
            indicatif::ProgressStyle::with_template("{bar:40} {pos}/{len} scenarios  {msg}")
                .unwrap_or_else(|_| indicatif::ProgressStyle::default_bar()),
        );
    } else {
        bar.set_draw_target(indicatif::ProgressDrawTarget::hidden());
    }
    let done = std::sync::atomic::AtomicUsize::new(0);
    let cases = taut::suite::run_all(&files, &|c| {
        let k = done.fetch_add(1, std::sync::atomic::Ordering::SeqCst) + 1;
        if tty {
            bar.inc(1);
            bar.set_message(c.scenario.clone());
        } else {
            eprintln!(
                "[{k}/{n}] {} {} ({:.2} s)",
                c.scenario,
                c.status.to_uppercase(),
                c.wall_s
            );
        }
    });
    bar.finish_and_clear();
    if let Some(file) = junit {
        write_atomic(file, taut::suite::junit(&cases).as_bytes())
            .with_context(|| format!("writing {}", file.display()))?;
    }
    if json {
        println!("{}", serde_json::to_string_pretty(&cases)?);
    } else {
        print!("{}", taut::suite::table(&cases));
    }
    let errors = cases.iter().any(|c| c.status == "error");
    let failed = cases.iter().any(|c| c.status == "fail");
    Ok(if errors {
        ExitCode::from(2)
    } else if failed {
        ExitCode::from(1)
    } else {
        ExitCode::SUCCESS
    })
}

fn cmd_sweep(
    path: &Path,
    vary: &[taut::sweep::Vary],
    samples: Option<usize>,
    seed: u64,
    shard: Option<taut::sweep::Shard>,
    csv: Option<&Path>,
) -> Result<ExitCode> {
    use std::io::IsTerminal;
    if let Some(n) = samples {
        anyhow::ensure!(
            (1..=10_000_000).contains(&n),
            "--samples {n}: must be between 1 and 10000000"
        );
    }
    let text = std::fs::read_to_string(path).with_context(|| format!("{}: cannot read", path.display()))?;
    // the file itself must be valid, and so must every corner of the ranges
    Scenario::load_text(&text, path)?;
    let base: toml::Table = toml::from_str(&text).with_context(|| format!("{}", path.display()))?;
    let corners: Vec<Vec<f64>> = vec![
        vary.iter().map(|v| v.from).collect(),
        vary.iter().map(|v| v.to).collect(),
    ];
    for c in &corners {
        taut::sweep::scenario_for(&base, path, vary, c).map_err(|e| {
            let keys: Vec<String> = vary
                .iter()
                .zip(c)
                .map(|(v, x)| format!("{} = {x}", v.key))
                .collect();
            anyhow::anyhow!(
                "--vary: the scenario with {} is not valid (positions refer to the modified copy): {e}",
                keys.join(", ")
            )
        })?;
    }
    if samples.is_none() {
        let total = vary.iter().try_fold(1usize, |acc, v| acc.checked_mul(v.n));
        anyhow::ensure!(
            total.is_some_and(|t| t <= 1_000_000),
            "--vary: the grid has {} runs (the product of the n's); at most 1000000: use fewer points, \
             or --samples N for Monte Carlo",
            total
                .map(|t| t.to_string())
                .unwrap_or_else(|| "more than 2^64".into())
        );
    }
    let all = taut::sweep::design(vary, samples, seed);
    let shard = shard.unwrap_or(taut::sweep::Shard { k: 1, n: 1 });
    let range = shard.range(all.len());
    let runs: Vec<(usize, Vec<f64>)> = range.clone().map(|i| (i, all[i].clone())).collect();
    let tty = std::io::stderr().is_terminal();
    let bar = indicatif::ProgressBar::new(runs.len() as u64);
    if !tty {
        bar.set_draw_target(indicatif::ProgressDrawTarget::hidden());
    }
    eprintln!(
        "sweep of {} runs; slice {}/{} runs {}..{}",
        all.len(),
        shard.k,
        shard.n,
        range.start,
        range.end
    );
    let rows = taut::sweep::run(&base, path, vary, &runs, &|| bar.inc(1));
    bar.finish_and_clear();
    let table = taut::sweep::csv(vary, &rows, shard.k == 1);
    match csv {
        Some(f) => write_atomic(f, table.as_bytes()).with_context(|| format!("writing {}", f.display()))?,
        None => print!("{}", table.into_string()),
    }
    eprint!("{}", taut::sweep::summary(vary, &rows));
    let all_ok = rows.iter().all(|r| r.outcome.as_ref().is_ok_and(|o| o.passed));
    Ok(if all_ok {
        ExitCode::SUCCESS
    } else {
        ExitCode::from(1)
    })
}

fn cmd_sew(path: &Path, json: bool, csv: Option<&Path>, nx: usize, ny: usize) -> Result<ExitCode> {
    anyhow::ensure!((2..=2000).contains(&nx), "--nx {nx}: must be between 2 and 2000");
    anyhow::ensure!((2..=2000).contains(&ny), "--ny {ny}: must be between 2 and 2000");
    let robot = Robot::load(path)?;
    let map = sew_map(&robot, nx, ny);
    if let Some(file) = csv {
        let mut out = Csv::new(&["x_m", "y_m", "class", "tension1_n", "tension2_n"]);
        for p in &map.points {
            let class = serde_json::to_value(p.class)?.as_str().unwrap_or("?").to_string();
            out.raw(&format!(
                "{},{},{},{},{}",
                p.x_m, p.y_m, class, p.tension_n[0], p.tension_n[1]
            ));
        }
        write_atomic(file, out.as_bytes()).with_context(|| format!("writing {}", file.display()))?;
    }
    let counts = [
        ("feasible", map.count(SewClass::Feasible)),
        ("slack", map.count(SewClass::Slack)),
        ("overload", map.count(SewClass::Overload)),
        ("unreachable", map.count(SewClass::Unreachable)),
        ("singular", map.count(SewClass::Singular)),
    ];
    if json {
        let mut obj = serde_json::json!({
            "robot": robot.params.name,
            "nx": nx, "ny": ny,
            "fraction": map.fraction(),
            "fraction_within_tension_max": map.fraction_within_limits(),
        });
        for (k, v) in counts {
            obj[k] = v.into();
        }
        println!("{}", serde_json::to_string_pretty(&obj)?);
    } else {
        println!("robot        {}", robot.params.name);
        println!(
            "base polygon {} x {} m, grid {nx} x {ny}",
            robot.params.base.width_m, robot.params.base.height_m
        );
        println!(
            "SEW fraction {:.1} % of the base polygon (static tensions > 0); {:.1} % also within tension_max",
            100.0 * map.fraction(),
            100.0 * map.fraction_within_limits()
        );
        for (k, v) in counts {
            println!("  {k:<12}{v:>7} points");
        }
        print!("{}", ascii_map(&map));
    }
    Ok(ExitCode::SUCCESS)
}

/// A coarse picture of the map, top row first: `#` feasible, `.` slack, `^` overload,
/// ` ` unreachable, `x` singular.
fn ascii_map(map: &SewMap) -> String {
    let step_x = (map.nx / 36).max(1);
    let step_y = (map.ny / 28).max(1);
    let mut s = String::new();
    for iy in (0..map.ny).rev().step_by(step_y) {
        s.push_str("  |");
        for ix in (0..map.nx).step_by(step_x) {
            s.push(match map.points[iy * map.nx + ix].class {
                SewClass::Feasible => '#',
                SewClass::Slack => '.',
                SewClass::Overload => '^',
                SewClass::Unreachable => ' ',
                SewClass::Singular => 'x',
            });
        }
        s.push_str("|\n");
    }
    s
}

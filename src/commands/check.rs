//! `taut check`: every scenario found, run in parallel, summarised.

use crate::output::Outputs;
use crate::suite;
use anyhow::Result;
use std::path::PathBuf;
use std::process::ExitCode;
use std::sync::atomic::{AtomicUsize, Ordering};

#[derive(clap::Args)]
pub struct Args {
    /// Scenario files or folders (searched recursively for *.toml; robot files found are skipped
    /// with a note); default `scenarios/`.
    paths: Vec<PathBuf>,
    /// Write JUnit XML (one testcase per scenario) to FILE.
    #[arg(long, value_name = "FILE")]
    junit: Option<PathBuf>,
    /// Print the summary as JSON.
    #[arg(long)]
    json: bool,
}

/// Run every scenario, write the JUnit file, print the summary; exit 1 if a check failed, 2 if a
/// scenario could not be run or a robot file found has mistakes.
pub fn run(a: Args) -> Result<ExitCode> {
    let paths = if a.paths.is_empty() {
        vec![PathBuf::from("scenarios")]
    } else {
        a.paths
    };
    let (robots, files): (Vec<PathBuf>, Vec<PathBuf>) = suite::collect(&paths)
        .map_err(anyhow::Error::msg)?
        .into_iter()
        .partition(|f| suite::is_robot_file(f));
    anyhow::ensure!(
        !files.is_empty() || !robots.is_empty(),
        "no scenario files (*.toml) under {paths:?}"
    );
    // robot files are skipped with a note (their mistakes, if any, make the exit code 2)
    let mut robots_valid = true;
    for r in &robots {
        let (note, valid) = suite::robot_note(r);
        eprintln!("{note}");
        robots_valid &= valid;
    }
    let mut out = Outputs::new();
    for f in &files {
        out.scenario(f);
    }
    let junit = a.junit.as_deref().map(|f| out.file("--junit", f)).transpose()?;
    let n = files.len();
    let bar = crate::progress::bar(n, "scenarios");
    let done = AtomicUsize::new(0);
    let cases = suite::run_all(&files, &|c| {
        let k = done.fetch_add(1, Ordering::SeqCst) + 1;
        if bar.is_hidden() {
            eprintln!(
                "[{k}/{n}] {} {} ({:.2} s)",
                c.scenario,
                c.status.to_uppercase(),
                c.wall_s
            );
        } else {
            bar.inc(1);
            bar.set_message(c.scenario.clone());
        }
    });
    bar.finish_and_clear();
    if let Some(id) = junit {
        out.write(id, suite::junit(&cases).as_bytes())?;
    }
    out.commit()?;
    if a.json {
        println!("{}", serde_json::to_string_pretty(&cases)?);
    } else {
        print!("{}", suite::table(&cases));
    }
    let errors = !robots_valid || cases.iter().any(|c| c.status == "error");
    let failed = cases.iter().any(|c| c.status == "fail");
    Ok(if errors {
        ExitCode::from(2)
    } else if failed {
        ExitCode::from(1)
    } else {
        ExitCode::SUCCESS
    })
}

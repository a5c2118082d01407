//! `taut compare`: every timing of one scenario side by side (a rigid body's three, a chain's two
//! and the reason it lacks the others).

use crate::Scenario;
use anyhow::Result;
use std::path::PathBuf;
use std::process::ExitCode;

#[derive(clap::Args)]
pub struct Args {
    /// Scenario TOML file.
    scenario: PathBuf,
    /// Print JSON.
    #[arg(long)]
    json: bool,
}

/// Plan with every timing, simulate each, print the table or JSON.
pub fn run(a: Args) -> Result<ExitCode> {
    let sc = Scenario::load(&a.scenario)?;
    let rows = crate::compare::compare(&sc);
    if a.json {
        println!("{}", serde_json::to_string_pretty(&rows)?);
    } else {
        print!("{}", crate::compare::table(&sc, &rows));
    }
    Ok(ExitCode::SUCCESS)
}

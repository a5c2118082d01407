//! `taut sew`: map the static equilibrium workspace of a robot file, or of a scenario's robot
//! (with its `[overrides]` and tension bounds).

use crate::output::Outputs;
use anyhow::Result;
use std::path::PathBuf;
use std::process::ExitCode;
use taut_robot::prelude::*;

#[derive(clap::Args)]
pub struct Args {
    /// Robot TOML file, or a scenario TOML file (its robot with `[overrides]` and the scenario's
    /// tension bounds).
    file: PathBuf,
    /// Print one JSON object.
    #[arg(long)]
    json: bool,
    /// Write one row per grid point (x_m, y_m, class, tension1_n, ..., tensionM_n).
    #[arg(long, value_name = "FILE")]
    csv: Option<PathBuf>,
    /// Grid points along X.
    #[arg(long, default_value_t = 72)]
    nx: usize,
    /// Grid points along Y.
    #[arg(long, default_value_t = 112)]
    ny: usize,
}

/// Map the robot's base polygon, write the CSV, print the report.
pub fn run(a: Args) -> Result<ExitCode> {
    let (nx, ny) = (a.nx, a.ny);
    anyhow::ensure!((2..=2000).contains(&nx), "--nx {nx}: must be between 2 and 2000");
    anyhow::ensure!((2..=2000).contains(&ny), "--ny {ny}: must be between 2 and 2000");
    let text = crate::input::read_text(&a.file, crate::input::MAX_TEXT_BYTES)
        .map_err(|e| anyhow::anyhow!("{}: cannot read: {e}", a.file.display()))?;
    let mut out = Outputs::new();
    // a scenario names its robot and has a path; anything else is read as a robot file (whose
    // own errors then say what is wrong)
    let scenario =
        toml::from_str::<toml::Table>(&text).is_ok_and(|t| t.contains_key("robot") && t.contains_key("path"));
    if scenario {
        out.scenario(&a.file);
    } else {
        out.input(format!("the robot file {}", a.file.display()), &a.file);
    }
    let csv = a.csv.as_deref().map(|f| out.file("--csv", f)).transpose()?;
    let robot = if scenario {
        crate::scenario::Scenario::load(&a.file)?.robot
    } else {
        Robot::from_toml_str(&text, &a.file.display().to_string())?
    };
    anyhow::ensure!(
        robot.body().is_none(),
        "{}: {}",
        a.file.display(),
        crate::scenario::BODY_UNSUPPORTED
    );
    let map = sew_map(&robot, nx, ny);
    if let Some(id) = csv {
        out.write(id, crate::sew::csv(&map).as_bytes())?;
    }
    out.commit()?;
    if a.json {
        let mut json = crate::sew::json(&robot, &map);
        if scenario {
            json["scenario"] = a.file.display().to_string().into();
        }
        println!("{}", serde_json::to_string_pretty(&json)?);
    } else {
        if scenario {
            println!(
                "scenario     {} (its robot with [overrides] and tension bounds)",
                a.file.display()
            );
        }
        print!("{}", crate::sew::text(&robot, &map));
    }
    Ok(ExitCode::SUCCESS)
}

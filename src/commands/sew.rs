//! `taut sew`: map the static equilibrium workspace of a robot file.

use crate::output::Outputs;
use anyhow::Result;
use std::path::PathBuf;
use std::process::ExitCode;
use taut_robot::prelude::*;

#[derive(clap::Args)]
pub struct Args {
    /// Robot TOML file.
    robot: PathBuf,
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
    let text = crate::input::read_text(&a.robot, crate::input::MAX_TEXT_BYTES)
        .map_err(|e| anyhow::anyhow!("{}: cannot read: {e}", a.robot.display()))?;
    let mut out = Outputs::new();
    out.input(format!("the robot file {}", a.robot.display()), &a.robot);
    let csv = a.csv.as_deref().map(|f| out.file("--csv", f)).transpose()?;
    let robot = Robot::from_toml_str(&text, &a.robot.display().to_string())?;
    anyhow::ensure!(
        robot.body().is_none(),
        "{}: {}",
        a.robot.display(),
        crate::scenario::BODY_UNSUPPORTED
    );
    let map = sew_map(&robot, nx, ny);
    if let Some(id) = csv {
        out.write(id, crate::sew::csv(&map).as_bytes())?;
    }
    out.commit()?;
    if a.json {
        println!(
            "{}",
            serde_json::to_string_pretty(&crate::sew::json(&robot, &map))?
        );
    } else {
        print!("{}", crate::sew::text(&robot, &map));
    }
    Ok(ExitCode::SUCCESS)
}

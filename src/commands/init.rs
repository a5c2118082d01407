//! `taut init`: write a commented starting robot or scenario file (never over an existing file).

use crate::output::Outputs;
use anyhow::{bail, Result};
use std::path::{Path, PathBuf};
use std::process::ExitCode;

#[derive(clap::Args)]
pub struct Args {
    #[command(subcommand)]
    what: What,
}

#[derive(clap::Subcommand)]
enum What {
    /// A robot file: a point payload on M cables (exits at the corners and the sides' midpoints),
    /// shared cable keys in [cable_defaults].
    Robot {
        /// The file to write (it must not exist).
        file: PathBuf,
        /// Number of cables, 2 to 8.
        #[arg(long, default_value_t = 3)]
        cables: usize,
        /// Carry the payload on the paper's passive two-link arm.
        #[arg(long)]
        arm: bool,
    },
    /// A scenario for a robot file: a line through its static equilibrium workspace, checked.
    Scenario {
        /// The file to write (it must not exist).
        file: PathBuf,
        /// The robot file the scenario uses (written relative to the scenario's folder).
        #[arg(long, value_name = "ROBOT")]
        robot: PathBuf,
    },
}

/// Refuse an existing `file`: `taut init` never replaces a file.
fn fresh(file: &Path) -> Result<()> {
    if std::fs::symlink_metadata(file).is_ok() {
        bail!(
            "{}: exists; `taut init` never overwrites a file: choose another name or remove it first",
            file.display()
        );
    }
    Ok(())
}

/// Write the file, print what was written and what to do next.
pub fn run(a: Args) -> Result<ExitCode> {
    let (file, text, next) = match a.what {
        What::Robot { file, cables, arm } => {
            fresh(&file)?;
            let name = file
                .file_stem()
                .map(|s| s.to_string_lossy().replace(['"', '\\'], "_"))
                .unwrap_or_else(|| "my_robot".into());
            let text = crate::init::robot_file(&name, cables, arm)?;
            let next = format!(
                "next: `taut sew {f}` maps where the payload can rest; `taut init scenario my_first.toml --robot {f}` writes a scenario for it",
                f = file.display()
            );
            (file, text, next)
        }
        What::Scenario { file, robot } => {
            fresh(&file)?;
            let text = crate::init::scenario_file(&file, &robot)?;
            let next = format!(
                "next: `taut plan {f}` plans it, `taut run {f}` simulates and checks it",
                f = file.display()
            );
            (file, text, next)
        }
    };
    let mut out = Outputs::new();
    let id = out.file("the file", &file)?;
    out.write(id, text.as_bytes())?;
    out.commit()?;
    println!("wrote {}\n{next}", file.display());
    Ok(ExitCode::SUCCESS)
}

//! `taut sew`: map the static equilibrium workspace of a robot file, or of a scenario's robot
//! (with its `[overrides]` and tension bounds); for a rigid body at one orientation, or over a
//! range of orientations (the total-orientation workspace); for a payload on a passive chain, in
//! its joints' static balance ([`crate::sew_chain`]).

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
    /// Write one row per grid point (x_m, y_m, class, tension1_n, ..., tensionM_n; a chain adds
    /// joint1_rad, ..., jointF_rad before the tensions).
    #[arg(long, value_name = "FILE")]
    csv: Option<PathBuf>,
    /// Grid points along X.
    #[arg(long, default_value_t = 72)]
    nx: usize,
    /// Grid points along Y.
    #[arg(long, default_value_t = 112)]
    ny: usize,
    /// A rigid body, or a body on a passive chain that is pivoted or welded to three links: map it
    /// at this orientation, rad (default 0).
    #[arg(long, value_name = "PHI", allow_hyphen_values = true)]
    orientation_rad: Option<f64>,
    /// A rigid body (or a body on a chain, as --orientation-rad): the total-orientation workspace
    /// over N orientations from A to B (rad, both included), e.g. -0.5..0.5:21.
    #[arg(
        long,
        value_name = "A..B:N",
        allow_hyphen_values = true,
        conflicts_with = "orientation_rad"
    )]
    orientation_range: Option<String>,
    /// Write the map as an SVG figure into DIR (`sew.svg`, or `orientation_workspace.svg`).
    #[arg(long, value_name = "DIR")]
    plots: Option<std::path::PathBuf>,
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
    let plots = a.plots.as_deref().map(|p| out.dir("--plots", p)).transpose()?;
    let range = a
        .orientation_range
        .as_deref()
        .map(crate::sew_body::parse_range)
        .transpose()
        .map_err(anyhow::Error::msg)?;
    if let Some(phi) = a.orientation_rad {
        let max = crate::scenario_body::MAX_ORIENTATION_RAD;
        anyhow::ensure!(
            phi.is_finite() && phi.abs() <= max,
            "--orientation-rad {phi}: must be a finite orientation with |PHI| <= {max} (rad)"
        );
    }
    let robot = if scenario {
        crate::scenario::Scenario::load(&a.file)?.robot
    } else {
        Robot::from_toml_str(&text, &a.file.display().to_string())?
    };
    let name = robot.params.name.clone();
    if let Some(chain) = robot.chain() {
        let chain = chain.map_err(|e| anyhow::anyhow!("{}: {e}", a.file.display()))?;
        return run_chain(&a, &robot, &chain, out, csv, plots, range, scenario);
    }
    if robot.body().is_none() {
        let flag = if a.orientation_rad.is_some() {
            Some("--orientation-rad")
        } else {
            range.map(|_| "--orientation-range")
        };
        if let Some(flag) = flag {
            anyhow::bail!(
                "{flag}: {}: the robot's payload is a point, which has no orientation (the flag applies to a rigid \
                 body, [payload] kind = \"body\")",
                a.file.display()
            );
        }
    }
    if let Some((from, to, n)) = range {
        check_evaluations(&a, n)?;
        let phis = taut_robot::body::orientations(from, to, n);
        let map = taut_robot::body::orientation_map(&robot, &phis, nx, ny)
            .ok_or_else(|| anyhow::anyhow!("not a rigid body"))?;
        if let Some(id) = csv {
            out.write(id, crate::sew_body::csv(&map).as_bytes())?;
        }
        if let Some(dir) = plots {
            let fig = crate::plots::orientation_figure(&name, &robot, &map);
            out.figures(dir, vec![("orientation_workspace.svg".into(), fig)]);
        }
        out.commit()?;
        return report(
            &a,
            scenario,
            || crate::sew_body::json(&robot, &map),
            || crate::sew_body::text(&robot, &map),
        );
    }
    let phi = robot.body().map(|_| a.orientation_rad.unwrap_or(0.0));
    let map = match phi {
        Some(phi) => taut_robot::body::body_sew_map(&robot, phi, nx, ny)
            .ok_or_else(|| anyhow::anyhow!("not a rigid body"))?,
        None => sew_map(&robot, nx, ny),
    };
    if let Some(dir) = plots {
        let fig = match phi {
            Some(phi) => {
                crate::plots::body_scene(&name, &robot, phi, &[], &[], &format!("workspace at {phi} rad"))
            }
            None => crate::plots::sew_figure(&name, &robot, &[]).map_err(anyhow::Error::msg)?,
        };
        out.figures(dir, vec![("sew.svg".into(), fig)]);
    }
    if let Some(id) = csv {
        out.write(id, crate::sew::csv(&map).as_bytes())?;
    }
    out.commit()?;
    report(
        &a,
        scenario,
        || crate::sew::json(&robot, &map, phi),
        || {
            let text = crate::sew::text(&robot, &map);
            match (phi, text.split_once('\n')) {
                (Some(phi), Some((first, rest))) => {
                    format!("{first}\norientation  {phi} rad (rigid body: the workspace at this orientation)\n{rest}")
                }
                _ => text,
            }
        },
    )
}

/// At most [`crate::sew_body::MAX_EVALUATIONS`] poses: the grid at `n` orientations.
fn check_evaluations(a: &Args, n: usize) -> Result<()> {
    let (nx, ny) = (a.nx, a.ny);
    anyhow::ensure!(
        nx * ny * n <= crate::sew_body::MAX_EVALUATIONS,
        "--orientation-range {}: {nx} x {ny} grid points at {n} orientations are {} poses, more than {}; use \
         fewer orientations or a coarser grid",
        a.orientation_range.as_deref().unwrap_or(""),
        nx * ny * n,
        crate::sew_body::MAX_EVALUATIONS
    );
    Ok(())
}

/// `taut sew` of a payload on a passive chain: its map at one orientation (where the pose takes
/// one; `--orientation-rad`, default 0), or the total-orientation map over `--orientation-range`.
#[allow(clippy::too_many_arguments)]
fn run_chain(
    a: &Args,
    robot: &Robot,
    chain: &taut_robot::chain::Chain,
    mut out: Outputs,
    csv: Option<crate::output::FileId>,
    plots: Option<crate::output::DirId>,
    range: Option<(f64, f64, usize)>,
    scenario: bool,
) -> Result<ExitCode> {
    let name = &robot.params.name;
    let flag = if a.orientation_rad.is_some() {
        Some("--orientation-rad")
    } else {
        range.map(|_| "--orientation-range")
    };
    if let (Some(flag), Some(why)) = (flag, chain.no_orientation_reason()) {
        anyhow::bail!("{flag}: {}: {why}", a.file.display());
    }
    let chain_err = |e: taut_robot::ChainError| anyhow::anyhow!("{}: {e}", a.file.display());
    if let Some((from, to, n)) = range {
        check_evaluations(a, n)?;
        let phis = taut_robot::body::orientations(from, to, n);
        let map = taut_robot::chain::chain_orientation_map(robot, &phis, a.nx, a.ny)
            .ok_or_else(|| anyhow::anyhow!("not a chain"))?
            .map_err(chain_err)?;
        if let Some(id) = csv {
            out.write(id, crate::sew_body::csv(&map).as_bytes())?;
        }
        if let Some(dir) = plots {
            let fig = crate::plots::orientation_figure(name, robot, &map);
            out.figures(dir, vec![("orientation_workspace.svg".into(), fig)]);
        }
        out.commit()?;
        return report(
            a,
            scenario,
            || {
                let mut json = crate::sew_body::json(robot, &map);
                json["chain"] = crate::sew_chain::chain_json(chain);
                json
            },
            || {
                let text = crate::sew_body::text(robot, &map);
                match text.split_once('\n') {
                    Some((first, rest)) => format!("{first}\n{}{rest}", crate::sew_chain::chain_line(chain)),
                    None => text,
                }
            },
        );
    }
    let phi = match chain.rest_orientation() {
        taut_robot::chain::RestOrientation::Given => Some(a.orientation_rad.unwrap_or(0.0)),
        _ => None,
    };
    let map = taut_robot::chain::chain_sew_map(robot, phi, a.nx, a.ny)
        .ok_or_else(|| anyhow::anyhow!("not a chain"))?
        .map_err(chain_err)?;
    if let Some(dir) = plots {
        let fig = crate::plots::chain_sew_figure(name, robot, chain, &map);
        out.figures(dir, vec![("sew.svg".into(), fig)]);
    }
    if let Some(id) = csv {
        out.write(id, crate::sew_chain::csv(&map).as_bytes())?;
    }
    out.commit()?;
    report(
        a,
        scenario,
        || crate::sew_chain::json(robot, chain, &map),
        || crate::sew_chain::text(robot, chain, &map),
    )
}

/// Print a map's report: its JSON object (with the scenario's path when the robot is a
/// scenario's) or its text (after the scenario's line).
fn report(
    a: &Args,
    scenario: bool,
    json: impl FnOnce() -> serde_json::Value,
    text: impl FnOnce() -> String,
) -> Result<ExitCode> {
    if a.json {
        let mut json = json();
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
        print!("{}", text());
    }
    Ok(ExitCode::SUCCESS)
}

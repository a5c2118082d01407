//! `taut identify`: fit a robot's payload mass and drive parameters to a rig log (the algorithm:
//! `taut_sim::identify`).

use crate::output::Outputs;
use anyhow::{anyhow, Result};
use std::path::PathBuf;
use std::process::ExitCode;
use taut_robot::Robot;
use taut_sim::identify::{fitted::fitted_robot_toml, identify, Fit, Options, RigLog};

/// The largest rig log read, bytes (256 MiB: about 30 minutes at 1 kHz for four cables).
pub const MAX_LOG_BYTES: u64 = 1 << 28;

#[derive(clap::Args)]
pub struct Args {
    /// The rig log (CSV; its format: docs/outputs.md, "Rig log"; `taut run --rig-log` writes it).
    log: PathBuf,
    /// The robot file the log was recorded on (its geometry with the guide pulleys, arm, chain
    /// links and pulley radii are taken as known; the payload mass, a body's inertia and the
    /// drive parameters are fitted).
    #[arg(long, value_name = "ROBOT.toml")]
    robot: PathBuf,
    /// Write the robot file with the identified values replaced to FILE.
    #[arg(long, value_name = "FILE")]
    out: Option<PathBuf>,
    /// Print one JSON object instead of the text report.
    #[arg(long)]
    json: bool,
    /// Half-width of the differentiation window, s (a local degree-4 polynomial fit over 2 h + 1 samples).
    #[arg(long, value_name = "S", default_value_t = Options::default().half_window_s, value_parser = half_window)]
    half_window_s: f64,
}

/// `--half-window-s`: a duration in (0, 1] s.
fn half_window(s: &str) -> Result<f64, String> {
    match s.trim().parse::<f64>() {
        Ok(h) if h > 0.0 && h <= 1.0 => Ok(h),
        _ => Err("must be a duration in seconds, > 0 and <= 1".into()),
    }
}

/// Read, fit, write, report.
pub fn run(a: Args) -> Result<ExitCode> {
    let mut out = Outputs::new();
    out.input(format!("the rig log {}", a.log.display()), &a.log);
    out.input(format!("the robot file {}", a.robot.display()), &a.robot);
    let fitted_id = a.out.as_deref().map(|p| out.file("--out", p)).transpose()?;
    let robot_text = crate::input::read_text(&a.robot, crate::input::MAX_TEXT_BYTES)
        .map_err(|e| anyhow!("{}: cannot read: {e}", a.robot.display()))?;
    let robot = Robot::from_toml_str(&robot_text, &a.robot.display().to_string())?;
    let log_text = crate::input::read_text(&a.log, MAX_LOG_BYTES)
        .map_err(|e| anyhow!("{}: cannot read: {e}", a.log.display()))?;
    let m = robot.cable_count();
    let log = RigLog::parse(&log_text, m, robot.arm().is_some())
        .map_err(|e| anyhow!("{}: {e}", a.log.display()))?;
    let opts = Options {
        half_window_s: a.half_window_s,
        ..Options::default()
    };
    let fit = identify(&robot, &log, &opts).map_err(|e| anyhow!("{}: {e}", a.log.display()))?;
    if let Some(id) = fitted_id {
        let text = fitted_robot_toml(&robot_text, &fit, &a.log.display().to_string())
            .map_err(|e| anyhow!("{}: {e}", a.robot.display()))?;
        // the fitted file must read back (e.g. a fitted friction that breaks a stiction bound)
        Robot::from_toml_str(&text, &out.shown(id).display().to_string())
            .map_err(|e| anyhow!("the fitted robot file would not read back: {e}"))?;
        out.write(id, text.as_bytes())?;
    }
    out.commit()?;
    if a.json {
        println!("{}", serde_json::to_string_pretty(&fit)?);
    } else {
        print!("{}", text(&fit));
    }
    Ok(ExitCode::SUCCESS)
}

/// The text report: one line per parameter.
pub fn text(fit: &Fit) -> String {
    let mut s = format!(
        "{} rows, {} samples ({:.0} ms windows), {} used ({} near a speed reversal, {} where the model has no dynamics)\nrank {} of {}, condition {:.3e}, force-balance residual {:.3e} N rms\n\n",
        fit.rows,
        fit.samples,
        2000.0 * fit.half_window_s,
        fit.samples_used,
        fit.dropped_reversal,
        fit.dropped_model,
        fit.rank,
        fit.unknowns,
        fit.condition,
        fit.residual_rms_n
    );
    s.push_str(&format!(
        "{:<36} {:>13} {:>11} {:>13}\n",
        "parameter", "estimate", "std error", "given"
    ));
    for e in &fit.estimates {
        let given = if e.given.is_finite() {
            format!("{:.5e}", e.given)
        } else {
            "-".into()
        };
        if e.value.is_finite() {
            s.push_str(&format!(
                "{:<36} {:>13.5e} {:>11.2e} {:>13}",
                e.key, e.value, e.standard_error, given
            ));
        } else {
            s.push_str(&format!("{:<36} {:>13} {:>11} {:>13}", e.key, "-", "-", given));
        }
        if !e.identified {
            s.push_str(&format!("  NOT IDENTIFIED: {}", e.why));
        }
        s.push('\n');
    }
    if let Some(fc) = fit.friction_feedforward_nm() {
        s.push_str(&format!(
            "\nfriction feed-forward for the controller: controller.friction_compensation_nm = {fc:.4} (the smallest identified Coulomb level)\n"
        ));
    }
    s.push_str("\nnot in the model (not identified):\n");
    for (k, why) in &fit.not_in_model {
        s.push_str(&format!("  {k}: {why}\n"));
    }
    s
}

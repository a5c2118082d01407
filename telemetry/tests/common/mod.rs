#![allow(dead_code)]
//! The T1 scenario of the paper, as in planner/tests/common, the robot files, and the row
//! counts every recording must have.

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use taut_planner::prelude::*;
use taut_robot::Robot;
use taut_sim::RunResult;
use taut_telemetry::layout;
use taut_telemetry::{DEFAULT_SCENE_RATE_HZ, TRACE_PIECE_ROWS};

/// `assets/robots/NAME.toml`.
pub fn robot_file(name: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../assets/robots")
        .join(format!("{name}.toml"))
}

/// The paper's machine.
pub fn robot() -> Robot {
    Robot::load(&robot_file("padova_2cable")).unwrap()
}

/// T1 at `time_scale` (below 1: faster than allowed, with the violation allowed).
pub fn t1_plan(robot: &Robot, time_scale: f64) -> Plan {
    let mut req = t1_request();
    req.settings.time_scale = time_scale;
    req.settings.allow_violation = time_scale < 1.0;
    plan(robot, &req).unwrap()
}

/// A fresh, empty directory for one test.
pub fn scratch_dir(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("taut-telemetry-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

/// File names in `dir`.
pub fn files(dir: &Path) -> Vec<String> {
    let mut v: Vec<String> = std::fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    v.sort();
    v
}

/// Scene rows for `n` ticks at decimation `d`: ticks 0, d, 2d, ... plus the last one.
pub fn scene_rows(n: usize, d: usize) -> usize {
    (n - 1) / d + 1 + usize::from((n - 1) % d != 0)
}

pub fn count(rows: &BTreeMap<String, usize>, entity: &str) -> usize {
    rows.get(entity).copied().unwrap_or(0)
}

/// The rows of every entity of a recording of `robot` running `plan` at 1 kHz, given the run's
/// `result` and the recorder's `counts` (ticks, scene rows).
pub fn check_rows(
    rows: &BTreeMap<String, usize>,
    robot: &Robot,
    plan: &Plan,
    result: &RunResult,
    counts: (usize, usize),
) {
    let ticks = result.control_ticks as usize + 1;
    assert_eq!(counts.0, ticks);
    // one style row (SeriesLines) per series entity
    for e in [
        layout::POSITION,
        layout::VELOCITY,
        layout::ERROR_TRUE,
        layout::ERROR_ENCODER,
        layout::TENSION,
        layout::TORQUE,
        layout::PLANT_TORQUE,
        layout::PLANT_WRAP,
    ] {
        assert_eq!(count(rows, e), ticks + 1, "{e}");
    }
    let d = (1000.0 / DEFAULT_SCENE_RATE_HZ).round() as usize;
    let scene = scene_rows(ticks, d);
    assert_eq!(counts.1, scene);
    let m = robot.cable_count();
    let mut per_row: Vec<String> = (0..m).map(layout::cable).collect();
    per_row.extend([layout::PAYLOAD.to_string(), layout::PLANNED_TCP.to_string()]);
    for e in &per_row {
        assert_eq!(count(rows, e), scene + 1, "{e}");
    }
    // no cable beyond the robot's
    let cables = rows.keys().filter(|k| k.starts_with(layout::CABLE)).count();
    assert_eq!(cables, m);
    let arm = usize::from(robot.arm().is_some());
    assert_eq!(count(rows, layout::ARM), arm * (scene + 1));
    assert_eq!(count(rows, layout::ARM_BASE), arm);
    let pieces = scene.div_ceil(TRACE_PIECE_ROWS);
    let trace: Vec<(&String, &usize)> = rows
        .iter()
        .filter(|(k, _)| k.starts_with(&format!("{}/", layout::TRACE)))
        .collect();
    assert_eq!(trace.len(), pieces);
    assert_eq!(trace.iter().map(|(_, n)| **n).sum::<usize>(), scene);
    assert!(rows.contains_key(&layout::trace_piece(pieces - 1)));
    let grid = plan.envelope.points.len();
    for (e, n) in [
        (layout::WORLD, 1),
        (layout::BASE, 1),
        (layout::FRAME, 1),
        (layout::SEW, 2),
        (layout::EXITS, 1),
        (layout::PATH, 1),
        (layout::PATH_ENDS, 1),
        // t = 0, tf and the end of the settle time, + style
        (layout::TENSION_LIMITS, 4),
        (layout::TORQUE_LIMITS, 4),
        (layout::SPEED_LIMIT, 3),
        (layout::SPEED_PLANNED, 2002),
        (layout::ACC_PLANNED, 2002),
        (layout::ACC_BOUNDS, grid + 1),
        (layout::ROWS_U, grid + 1),
        (layout::ROWS_S, grid + 1),
        (layout::LOG_RUN, 2),
        (layout::LOG_SLACK, 2 * result.slack_events.len()),
    ] {
        assert_eq!(count(rows, e), n, "{e}");
    }
}

#![allow(dead_code)]
//! The T1 scenario of the paper, as in planner/tests/common.

use std::path::{Path, PathBuf};
use taut_planner::prelude::*;
use taut_robot::Robot;

pub fn robot() -> Robot {
    Robot::load(Path::new(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../assets/robots/padova_2cable.toml"
    )))
    .unwrap()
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

#![allow(dead_code)]
use std::path::Path as FsPath;
use taut_planner::prelude::*;
use taut_robot::Robot;

pub fn robot() -> Robot {
    Robot::load(FsPath::new(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../assets/robots/padova_2cable.toml"
    )))
    .unwrap()
}

pub fn bounds() -> TensionBounds {
    TensionBounds::new(0.0, 200.0).unwrap()
}

/// T1 of the paper (docs/model.md section 6), as [`taut_planner::paper::t1_request`].
pub fn t1() -> PlanRequest {
    taut_planner::paper::t1_request()
}

/// T2 of the paper (docs/model.md section 6), as [`taut_planner::paper::t2_request`].
pub fn t2() -> PlanRequest {
    taut_planner::paper::t2_request()
}

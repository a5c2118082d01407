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
    TensionBounds {
        min_n: 0.0,
        max_n: 200.0,
    }
}

pub fn t1() -> PlanRequest {
    PlanRequest {
        path: PathSpec::Line(Line {
            start_m: [0.0, -0.554],
            end_m: [0.3, 0.046],
        }),
        speed_limit: SpeedLimit::Value(1.5),
        bounds: bounds(),
        settings: PlannerSettings::default(),
    }
}

pub fn t2() -> PlanRequest {
    PlanRequest {
        path: PathSpec::Arc(Arc {
            center_m: [0.1, -0.1],
            radius_m: 0.1,
            start_angle_rad: 0.0,
            sweep_rad: std::f64::consts::TAU,
        }),
        speed_limit: SpeedLimit::Value(4.0),
        bounds: bounds(),
        settings: PlannerSettings::default(),
    }
}

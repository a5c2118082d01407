//! Shared fixtures: the reference robot and the paper's two plans, built as
//! planner/tests/common/mod.rs does.
#![allow(dead_code)]

use std::path::Path;
use taut_planner::prelude::*;
use taut_robot::Robot;

pub fn robot() -> Robot {
    Robot::load(Path::new(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../assets/robots/padova_2cable.toml"
    )))
    .expect("the reference robot file loads")
}

pub fn bounds() -> TensionBounds {
    TensionBounds {
        min_n: 0.0,
        max_n: 200.0,
    }
}

/// T1: line (0, -0.554) -> (0.3, 0.046), ld_lim 1.5 m/s, quintic.
pub fn t1_request(settings: PlannerSettings) -> PlanRequest {
    PlanRequest {
        path: PathSpec::Line(Line {
            start_m: [0.0, -0.554],
            end_m: [0.3, 0.046],
        }),
        speed_limit: SpeedLimit::Value(1.5),
        bounds: bounds(),
        settings,
    }
}

/// T2: full circle, centre (0.1, -0.1), radius 0.1, from phi = 0, ld_lim 4 rad/s, quintic.
pub fn t2_request(settings: PlannerSettings) -> PlanRequest {
    PlanRequest {
        path: PathSpec::Arc(Arc {
            center_m: [0.1, -0.1],
            radius_m: 0.1,
            start_angle_rad: 0.0,
            sweep_rad: std::f64::consts::TAU,
        }),
        speed_limit: SpeedLimit::Value(4.0),
        bounds: bounds(),
        settings,
    }
}

pub fn t1(robot: &Robot) -> Plan {
    plan(robot, &t1_request(PlannerSettings::default())).expect("T1 plans")
}

pub fn t2(robot: &Robot) -> Plan {
    plan(robot, &t2_request(PlannerSettings::default())).expect("T2 plans")
}

/// The model's tensions along a plan (eq. 4 at the planned state), N.
pub fn plan_tension(robot: &Robot, plan: &Plan, time_s: f64) -> [f64; 2] {
    let p = plan.sample(time_s);
    let tau = robot
        .tensions(p.x, p.xd, p.xdd)
        .expect("the plan stays in the model's domain");
    [tau.x, tau.y]
}

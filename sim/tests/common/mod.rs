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

/// T1 (docs/model.md section 6, [`taut_planner::paper::t1_request`]) with `settings`.
pub fn t1_request(settings: PlannerSettings) -> PlanRequest {
    PlanRequest {
        settings,
        ..taut_planner::paper::t1_request()
    }
}

/// T2 (docs/model.md section 6, [`taut_planner::paper::t2_request`]) with `settings`.
pub fn t2_request(settings: PlannerSettings) -> PlanRequest {
    PlanRequest {
        settings,
        ..taut_planner::paper::t2_request()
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

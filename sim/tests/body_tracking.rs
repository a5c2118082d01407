//! Closed-loop tracking of rigid-body plans: `plan_body`'s smooth line and rotation at a fixed
//! point on the vertical KNTU platform and on the suspended three-cable platform, run on the
//! elastic-cable world with the pose-space controller from the motor encoders alone.
//!
//! The plans are timed with tension bounds narrowed by a margin (the controller's corrections
//! need room) and the smooth timing (the time-optimal profile averaged over the body's natural
//! period, verified by the planner): the time-optimal profile's acceleration steps are tension
//! steps the elastic cables and drives cannot follow (measured: 13 slack intervals and 155 N
//! peaks on the KNTU line; on the suspended platform, whose static tensions are 4-12 N, the
//! cables go slack, the motor-encoder pose estimate is lost and the run diverges to 0.3 m). The
//! run keeps every cable taut, never falls back from the tension distribution, and stays within
//! 2e-4 m and 6e-4 rad, two to ten times a measured run (measured with this file's settings,
//! max position and orientation error: KNTU line 5.7e-5 m, 9.8e-5 rad, rotation 1.3e-5 m,
//! 2.7e-4 rad; suspended line 5.2e-5 m, 1.2e-4 rad, rotation 1.9e-5 m, 1.0e-4 rad), and ends
//! within a tenth of the bound. The suspended platform settles for 1.5 s: the controller's
//! correction in the direction its feedback bound clips (docs/model.md, section 11.2) decays at
//! about 2 /s, and after the 0.5 s of the KNTU runs its line still ends 3.6e-5 m off (1.2e-5 m
//! after 1.5 s).

mod body_common;

use body_common::load;
use taut_planner::body_plan::{gyration_radius_m, plan_body, BodyLimits, BodyPlan, BodyTiming};
use taut_planner::path::Line;
use taut_planner::path_spec::PathSpec;
use taut_planner::pose_path::{Orientation, PosePath};
use taut_robot::{Robot, TensionBounds};
use taut_sim::prelude::*;

/// `robot` with its tension bounds narrowed to `[lo, hi]` N (what the plan is timed with).
fn narrowed(robot: &Robot, lo: f64, hi: f64) -> Robot {
    let mut r = robot.clone();
    r.params.limits = TensionBounds::new(lo, hi).unwrap();
    r
}

/// The smooth plan of `path` (path acceleration at most `acc`, m/s^2, if given).
fn plan(robot: &Robot, path: &PosePath, acc: Option<f64>) -> BodyPlan {
    let limits = BodyLimits {
        speed_limit: None,
        acceleration_limit: acc,
        grid_points: 300,
    };
    plan_body(robot, path, BodyTiming::Smooth, &limits, 10).unwrap()
}

fn line(robot: &Robot, a: [f64; 2], b: [f64; 2], phi: f64) -> PosePath {
    let rho = gyration_radius_m(&robot.body().unwrap());
    PosePath::new(
        &PathSpec::Line(Line { start_m: a, end_m: b }),
        &Orientation::Constant { phi_rad: phi },
        rho,
    )
    .unwrap()
}

/// Run `plan` on `robot` with `settle_s` after it and check it against the bounds (m, rad).
fn track(
    name: &str,
    robot: &Robot,
    plan: &BodyPlan,
    settle_s: f64,
    max_error_m: f64,
    max_orientation_rad: f64,
) {
    let mut rec = NullRecorder;
    let mut cfg = RunTables::default();
    cfg.sim.settle_s = settle_s;
    let r = simulate(robot, plan, &cfg.validate().unwrap(), &mut rec).unwrap();
    let orient = r.orientation_error_max_rad.unwrap();
    println!(
        "{name}: {:.3} s plan: max error {:.3e} m (rms {:.3e}), max orientation error {:.3e} rad (rms {:.3e}), \
         final {:.3e} m, tensions {:.2?}..{:.2?} N, slack events {}, fallbacks {}",
        plan.duration_s,
        r.tracking_error_max_m,
        r.tracking_error_rms_m,
        orient,
        r.orientation_error_rms_rad.unwrap(),
        r.final_error_m,
        r.tension_min_n,
        r.tension_max_n,
        r.slack_events.len(),
        r.distribution_failed_ticks
    );
    assert!(r.slack_events.is_empty(), "{name}: slack {:?}", r.slack_events);
    assert_eq!(r.distribution_failed_ticks, 0, "{name}: distribution fallbacks");
    assert!(
        r.tracking_error_max_m < max_error_m,
        "{name}: {:.3e} m",
        r.tracking_error_max_m
    );
    assert!(orient < max_orientation_rad, "{name}: {orient:.3e} rad");
    assert!(
        r.final_error_m < 0.1 * max_error_m,
        "{name}: final {:.3e} m",
        r.final_error_m
    );
}

#[test]
fn kntu_vertical_tracks_a_smooth_line_and_a_rotation() {
    let robot = load("kntu_planar_4cable_vertical");
    let planning = narrowed(&robot, 5.0, 50.0);
    let rho = gyration_radius_m(&robot.body().unwrap());
    let l = plan(&planning, &line(&robot, [-0.2, -0.2], [0.2, 0.1], 0.0), None);
    track("kntu vertical line", &robot, &l, 0.5, 2e-4, 6e-4);
    let rotation = PosePath::rotation([0.0, -0.3], -0.15, 0.2, rho).unwrap();
    let rot = plan(&planning, &rotation, None);
    track("kntu vertical rotation", &robot, &rot, 0.5, 2e-4, 6e-4);
}

#[test]
fn suspended_body_tracks_a_smooth_line_and_a_rotation() {
    let robot = load("suspended_3cable_body");
    let planning = narrowed(&robot, 3.0, 95.0);
    let rho = gyration_radius_m(&robot.body().unwrap());
    let l = plan(
        &planning,
        &line(&robot, [-0.02, -0.25], [0.02, -0.15], 0.0),
        Some(1.0),
    );
    track("suspended line", &robot, &l, 1.5, 2e-4, 6e-4);
    let rotation = PosePath::rotation([0.0, -0.2], -0.03, 0.04, rho).unwrap();
    let rot = plan(&planning, &rotation, None);
    track("suspended rotation", &robot, &rot, 1.5, 2e-4, 6e-4);
}

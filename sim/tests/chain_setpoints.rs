//! The actuator-space setpoints of a passive chain (`ChainController::actuator_setpoints`, `taut
//! plan --actuators` of a `[chain]` robot) checked two ways:
//!
//! * a second formulation: the paper's arm written as a chain (`ChainParams::from_arm`, the elbow
//!   encoder lumped into link 1, as in `padova_2cable_chain.toml`) along the paper's T1 gives the
//!   setpoints of the `[arm]` robot's own controller on the same plan: tensions from the chain's
//!   `M(q) q'' + h = J^T W T` against the arm's eq. 4, the cable lengths from the chain's forward
//!   kinematics against the point's;
//! * the closed loop: on the library's chains, the simulated chain controller commands what the
//!   setpoints say up to its feedback on a tracking error of micrometres (ideal plant, default
//!   gains).

mod chain_common;
mod common;

use taut_planner::body_plan::BodyLimits;
use taut_planner::chain_plan::{plan_chain, ChainTiming};
use taut_planner::path::Line;
use taut_planner::path_spec::PathSpec;
use taut_planner::pose_path::{Orientation, PosePath};
use taut_robot::chain::ChainParams;
use taut_robot::Reference;
use taut_sim::controller::{chain_model, joint_reference, ChainController};
use taut_sim::prelude::*;

/// The largest `|a - b|` over two setpoint fields, and the largest `|a|`.
fn differ(a: &[f64], b: &[f64]) -> (f64, f64) {
    assert_eq!(a.len(), b.len());
    a.iter().zip(b).fold((0.0f64, 0.0f64), |(d, s), (x, y)| {
        (d.max((x - y).abs()), s.max(x.abs()))
    })
}

/// The controller of a chain robot calibrated at its inverse kinematics of `reference`'s start.
fn chain_controller(robot: &Robot, cfg: &RunConfig, reference: &dyn Reference) -> ChainController {
    let chain = chain_model(robot).unwrap();
    let q0 = joint_reference(&chain, &reference.reference_at(0.0), 0.0).unwrap()[0].clone();
    ChainController::new(robot, cfg, &q0).unwrap()
}

#[test]
fn the_paper_arm_as_a_chain_gives_the_arm_setpoints_along_t1() {
    let arm = common::load("padova_2cable");
    let mut p = arm.params.clone();
    p.chain = Some(ChainParams::from_arm(p.arm.as_ref().unwrap(), p.payload.mass_kg));
    p.arm = None;
    let chain = Robot::new(p);
    let cfg = RunTables::default().validate().unwrap();
    let plan = common::t1(&arm);
    let rate = cfg.sim().control_rate_hz;
    let a = Controller::new(&arm, &cfg, plan.start_m())
        .unwrap()
        .actuator_setpoints(&plan, rate)
        .unwrap();
    let c = chain_controller(&chain, &cfg, &plan)
        .actuator_setpoints(&plan, rate)
        .unwrap();
    assert_eq!((a.cables, a.ticks()), (c.cables, c.ticks()));
    assert!(a.ticks() > 500, "{} ticks", a.ticks());
    assert_eq!(a.time_s, c.time_s);
    let fields = [
        ("tension_n", &a.tension_n, &c.tension_n),
        ("free_length_m", &a.free_length_m, &c.free_length_m),
        ("pulley_angle_rad", &a.pulley_angle_rad, &c.pulley_angle_rad),
        ("pulley_speed_radps", &a.pulley_speed_radps, &c.pulley_speed_radps),
        (
            "pulley_accel_radps2",
            &a.pulley_accel_radps2,
            &c.pulley_accel_radps2,
        ),
        ("motor_torque_nm", &a.motor_torque_nm, &c.motor_torque_nm),
    ];
    for (what, x, y) in fields {
        let (d, scale) = differ(x, y);
        println!("T1, arm against chain: {what}: max difference {d:.3e} of {scale:.3e}");
        // two formulations of the same mechanics in floating point; the accelerations are second
        // differences over half a period (1e6 s^-2 at 1 kHz), which scale their rounding up
        let tol = if what == "pulley_accel_radps2" { 1e-6 } else { 1e-9 };
        assert!(d <= tol * scale, "{what}: {d:.3e} of {scale:.3e}");
    }
}

/// The quintic of a 0.1 m line near the library chains' home, at orientation 0 (where the
/// chain's pose takes one).
fn library_line(robot: &Robot) -> taut_planner::chain_plan::ChainPlan {
    let c = robot.chain().unwrap().unwrap();
    let radius = c
        .params
        .payload
        .body()
        .map_or(0.1, |b| (b.inertia_kgm2 / b.mass_kg).sqrt());
    let path = PosePath::new(
        &PathSpec::Line(Line {
            start_m: [0.05, -0.1],
            end_m: [0.15, -0.1],
        }),
        &Orientation::Constant { phi_rad: 0.0 },
        radius,
    )
    .unwrap();
    let limits = BodyLimits {
        speed_limit: Some(0.2),
        acceleration_limit: None,
        grid_points: 100,
    };
    plan_chain(robot, &path, ChainTiming::Quintic, &limits, 10).unwrap()
}

#[test]
fn the_closed_loop_commands_what_the_chain_setpoints_say() {
    for name in ["hybrid_3link_welded_3cable", "padova_2cable_chain"] {
        let robot = common::load(name);
        let plan = library_line(&robot);
        let mut tables = RunTables::default();
        tables.sim.settle_s = 0.0;
        let cfg = tables.validate().unwrap();
        let mut rec = MemoryRecorder::new();
        let res = simulate(&robot, &plan, &cfg, &mut rec).expect("run");
        let s = chain_controller(&robot, &cfg, &plan)
            .actuator_setpoints(&plan, cfg.sim().control_rate_hz)
            .unwrap();
        let m = robot.cable_count();
        let u_max = s.motor_torque_nm.iter().fold(0.0f64, |a, u| a.max(u.abs()));
        let (mut du, mut dl, mut dt, mut du_sum, mut compared) = (0.0f64, 0.0f64, 0.0f64, 0.0, 0);
        for (k, sample) in rec.samples.iter().enumerate().take(s.ticks()) {
            assert!((sample.time_s - s.time_s[k]).abs() < 1e-9, "{name}: tick {k}");
            for i in 0..m {
                let r = robot.params.cables[i].pulley_radius_m;
                let d = (sample.motor_torque_nm[i] - s.motor_torque_nm[k * m + i]).abs();
                du = du.max(d);
                du_sum += d;
                let planned = sample.planned_tension_n[i].max(cfg.controller().tension_floor_n);
                dt = dt.max((planned - s.tension_n[k * m + i]).abs());
                dl = dl.max(r * (sample.pulley_angle_rad[i] - s.pulley_angle_rad[k * m + i]).abs());
            }
            compared += 1;
        }
        println!(
            "{name}: {compared} ticks, torque max |u_loop - u_set| {du:.3e} N m of {u_max:.3} N m, \
             cable wound |r (beta - beta_set)| max {dl:.3e} m (tracking error max {:.3e} m)",
            res.tracking_error_max_m
        );
        let du_mean = du_sum / (compared * m) as f64;
        println!("{name}: mean |u_loop - u_set| {du_mean:.3e} N m, planned tensions differ by {dt:.3e} N");
        assert!(res.slack_events.is_empty(), "{name}: slack");
        assert!(compared + 1 >= s.ticks(), "{name}: {compared} of {}", s.ticks());
        // the export is the loop's own feed-forward: the same model on the same reference
        assert!(dt < 1e-9, "{name}: planned tensions differ by {dt} N");
        // the rest is the feedback on a tracking error of micrometres: small on average, at its
        // largest where the joint encoders' quantisation steps the estimate (the hybrid's light
        // links, 0.15 N m at most)
        assert!(
            du_mean < 0.02 * u_max,
            "{name}: torques differ by {du_mean} N m on average, of {u_max}"
        );
        assert!(du < 0.1 * u_max, "{name}: torques differ by {du} N m of {u_max}");
        assert!(
            dl < 2e-4,
            "{name}: the pulleys wound {dl} m away from the setpoints"
        );
    }
}

//! taut's side of the MuJoCo peer for a rigid platform (`bench/peer_mujoco_body.py`): the
//! vertical KNTU platform (`assets/robots/kntu_planar_4cable_vertical.toml`) on its elastic
//! cables, drives locked, cable damping off.
//!
//! Prints one JSON object: the static pose `q0`, the tensions and free lengths taut starts it
//! with, the pose every step of a free oscillation from `q0 + dq` (for the physical check), the
//! time per world step (best of 7 runs of 20000 steps) and per closed-loop step (the smooth plan
//! of a line with a turn, `simulate` with a `NullRecorder`, best of 7).
//!
//! `cargo test --release --workspace --bench body_peer -- [SECONDS]` (the oscillation's length,
//! default 0.2 s; run by the peer script)

use nalgebra::Vector3;
use std::path::Path;
use std::time::Instant;
use taut_planner::body_plan::{gyration_radius_m, plan_body, BodyLimits, BodyTiming};
use taut_planner::path::Line;
use taut_planner::path_spec::PathSpec;
use taut_planner::pose_path::{Orientation, PosePath};
use taut_sim::prelude::*;

const ROBOT: &str = "assets/robots/kntu_planar_4cable_vertical.toml";
const STEPS: usize = 20_000;

fn list(v: impl IntoIterator<Item = f64>) -> String {
    let s: Vec<String> = v.into_iter().map(|x| format!("{x:.17e}")).collect();
    format!("[{}]", s.join(","))
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let seconds: f64 = std::env::args().nth(1).map_or(Ok(0.2), |s| s.parse())?;
    let file = Path::new(env!("CARGO_MANIFEST_DIR")).join("..").join(ROBOT);
    let robot = Robot::load(&file)?;
    let q0 = Vector3::new(0.1, -0.2, 0.1);
    let dq = Vector3::new(2e-5, -1e-5, 1e-4);
    let sim = SimConfig {
        cable_damping_scale: 0.0,
        ..SimConfig::default()
    };
    let dt = sim.dt_s;
    let cfg = RunConfig::with_sim(SimConfig {
        control_rate_hz: 1.0 / dt,
        ..sim
    })?;
    let m = robot.cable_count();
    let mut w = World::new(&robot, &cfg, true)?;
    w.start_pose_at_rest(q0)?;
    w.set_drives_locked(true);
    let s = w.state();
    let tension: Vec<f64> = s.cables.iter().map(|c| c.tension_n).collect();
    let free: Vec<f64> = s.cables.iter().map(|c| c.free_length_m).collect();
    // the free oscillation
    w.set_pose(q0 + dq, Vector3::zeros())?;
    let zero = vec![0.0; m];
    let mut poses = Vec::new();
    for _ in 0..(seconds / dt).round() as usize {
        w.step(&zero);
        let s = w.state();
        poses.push(format!(
            "[{:.17e},{:.17e},{:.17e}]",
            s.x_m.x,
            s.x_m.y,
            s.body.map_or(f64::NAN, |b| b.phi_rad)
        ));
    }
    // the world step, drives holding the static pose
    let cfg_timing = RunConfig::default();
    let mut w = World::new(&robot, &cfg_timing, true)?;
    let hold = w.start_pose_at_rest(q0)?;
    let mut world_us = f64::INFINITY;
    for _ in 0..7 {
        let t = Instant::now();
        for _ in 0..STEPS {
            std::hint::black_box(w.step(std::hint::black_box(&hold)));
        }
        world_us = world_us.min(t.elapsed().as_secs_f64() * 1e6 / STEPS as f64);
    }
    // the closed loop on the smooth plan of a line with a turn
    let rho = gyration_radius_m(&robot.body().ok_or("not a body")?);
    let path = PosePath::new(
        &PathSpec::Line(Line {
            start_m: [-0.15, -0.1],
            end_m: [0.15, -0.25],
        }),
        &Orientation::Linear {
            start_rad: 0.0,
            end_rad: 0.2,
        },
        rho,
    )?;
    let limits = BodyLimits {
        speed_limit: None,
        acceleration_limit: None,
        grid_points: 200,
    };
    let mut planning = robot.clone();
    planning.params.limits = taut_robot::TensionBounds::new(5.0, 50.0)?;
    let plan = plan_body(&planning, &path, BodyTiming::Smooth, &limits, 10)?;
    let (mut loop_us, mut loop_steps) = (f64::INFINITY, 0);
    for _ in 0..7 {
        let t = Instant::now();
        let r = simulate(&robot, &plan, &cfg_timing, &mut NullRecorder)?;
        loop_steps = r.steps;
        loop_us = loop_us.min(t.elapsed().as_secs_f64() * 1e6 / r.steps as f64);
    }
    println!(
        "{{\"robot\":\"{ROBOT}\",\"dt_s\":{dt:e},\"q0\":{},\"dq\":{},\"tension_n\":{},\"free_length_m\":{},\
         \"poses\":[{}],\"world_us_per_step\":{world_us:.4},\"world_steps\":{STEPS},\
         \"loop_us_per_step\":{loop_us:.4},\"loop_steps\":{loop_steps},\"loop_plan_s\":{:.4}}}",
        list(q0.iter().copied()),
        list(dq.iter().copied()),
        list(tension),
        list(free),
        poses.join(","),
        plan.duration_s
    );
    Ok(())
}

//! Cost of the testbed: microseconds per physics step of the world alone (cables and pulleys
//! included) for each pulley layout, and of the whole closed loop (world, sensors, observer,
//! controller at 1 kHz) over T1 with a `NullRecorder`, with its real-time factor (free and folded
//! payload joint).
//!
//! `cargo bench -p taut-sim --bench step` (`TAUT_STEPPER=pipeline cargo bench ...`: the same through
//! rapier's full pipeline instead of the world's direct multibody step).

use criterion::{criterion_group, criterion_main, Criterion, Throughput};
use std::hint::black_box;
use std::path::Path;
use std::time::Instant;
use taut_planner::prelude::*;
use taut_sim::prelude::*;

const STEPS: u64 = 1000;

/// `sim.stepper` from the environment variable `TAUT_STEPPER` (`pipeline`; default `direct`).
fn stepper_from_env() -> Stepper {
    match std::env::var("TAUT_STEPPER").as_deref() {
        Ok("pipeline") => Stepper::Pipeline,
        _ => Stepper::Direct,
    }
}

fn robot() -> Robot {
    Robot::load(Path::new(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../assets/robots/padova_2cable.toml"
    )))
    .expect("robot file")
}

fn t1(robot: &Robot) -> Plan {
    plan(robot, &t1_request()).expect("T1 plans")
}

fn world_step(c: &mut Criterion) {
    let robot = robot();
    let mut group = c.benchmark_group("world_step");
    group.throughput(Throughput::Elements(STEPS));
    for layout in [PulleyLayout::Locked, PulleyLayout::Separate, PulleyLayout::Shared] {
        let sim = SimConfig {
            pulley_layout: layout,
            stepper: stepper_from_env(),
            ..SimConfig::default()
        };
        let mut world = World::new(&robot, &RunConfig::with_sim(sim).expect("world"), true).expect("world");
        let hold = world.start_at_rest(Vector2::new(0.1, -0.2)).expect("start");
        group.bench_function(format!("{layout:?}").to_lowercase(), |b| {
            b.iter(|| {
                for _ in 0..STEPS {
                    black_box(world.step(black_box(hold)));
                }
            })
        });
    }
    group.finish();
}

fn closed_loop(c: &mut Criterion) {
    let robot = robot();
    let plan = t1(&robot);
    let cfg = RunConfig::default();
    let steps = simulate(&robot, &plan, &cfg, &mut NullRecorder)
        .expect("T1 runs")
        .steps;
    let mut group = c.benchmark_group("closed_loop");
    group.sample_size(10);
    group.throughput(Throughput::Elements(steps));
    group.bench_function("t1_null_recorder", |b| {
        b.iter(|| simulate(&robot, black_box(&plan), &cfg, &mut NullRecorder).expect("T1 runs"))
    });
    group.finish();

    // A plain summary: the best of a few runs (the box may be shared), for both payload joints.
    for payload_joint in [PayloadJoint::Free, PayloadJoint::Folded] {
        let mut t = RunTables::default();
        t.sim.payload_joint = payload_joint;
        t.sim.stepper = stepper_from_env();
        let cfg = t.validate().expect("config");
        let mut best = f64::INFINITY;
        let mut sim_s = 0.0;
        for _ in 0..7 {
            let t = Instant::now();
            let r = simulate(&robot, &plan, &cfg, &mut NullRecorder).expect("T1 runs");
            best = best.min(t.elapsed().as_secs_f64());
            sim_s = r.sim_time_s;
        }
        println!(
            "T1 closed loop (dt {} s, {} Hz control, {} substep(s), {:?} pulleys, {:?} payload): {:.2} us/step, \
             {:.1}x real time ({} steps, {:.3} s simulated, best of 7: {:.1} ms)",
            cfg.sim().dt_s,
            cfg.sim().control_rate_hz,
            cfg.sim().substeps,
            cfg.sim().pulley_layout,
            payload_joint,
            best * 1e6 / steps as f64,
            sim_s / best,
            steps,
            sim_s,
            best * 1e3
        );
    }
}

criterion_group!(benches, world_step, closed_loop);
criterion_main!(benches);

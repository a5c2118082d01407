//! Cost of the testbed: microseconds per physics step of the world alone (cables and pulleys
//! included) for every robot file (the Padova machine for each pulley layout), and of the whole
//! closed loop (world, sensors, observers, controller at 1 kHz) with a `NullRecorder`: the Padova
//! machine over T1 (free and folded payload joint), every robot over the 1 s quintic line of the
//! tests, with their real-time factors.
//!
//! `cargo bench -p taut-sim --bench step` (`TAUT_STEPPER=pipeline cargo bench ...`: the same through
//! rapier's full pipeline instead of the world's direct step).

mod common;

use common::{best_of_7, load, Line};
use criterion::{criterion_group, criterion_main, Criterion, Throughput};
use std::hint::black_box;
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

const ROBOTS: [&str; 4] = [
    "padova_2cable",
    "point_mass_2cable",
    "point_mass_3cable",
    "point_mass_4cable",
];

fn world_step(c: &mut Criterion) {
    let mut group = c.benchmark_group("world_step");
    group.throughput(Throughput::Elements(STEPS));
    let padova = load("padova_2cable");
    let mut cases: Vec<(String, Robot, PulleyLayout)> =
        [PulleyLayout::Locked, PulleyLayout::Separate, PulleyLayout::Shared]
            .into_iter()
            .map(|l| (format!("{l:?}").to_lowercase(), padova.clone(), l))
            .collect();
    for name in &ROBOTS[1..] {
        cases.push((name.to_string(), load(name), PulleyLayout::Locked));
    }
    for (label, robot, layout) in cases {
        let sim = SimConfig {
            pulley_layout: layout,
            stepper: stepper_from_env(),
            ..SimConfig::default()
        };
        let mut world = World::new(&robot, &RunConfig::with_sim(sim).expect("world"), true).expect("world");
        let hold = world.start_at_rest(Vector2::new(0.1, -0.2)).expect("start");
        group.bench_function(label, |b| {
            b.iter(|| {
                for _ in 0..STEPS {
                    black_box(world.step(black_box(&hold)));
                }
            })
        });
    }
    group.finish();
}

fn closed_loop(c: &mut Criterion) {
    let robot = load("padova_2cable");
    let plan = plan(&robot, &t1_request()).expect("T1 plans");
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
    let pm = load("point_mass_3cable");
    group.bench_function("point_mass_3cable_line", |b| {
        b.iter(|| simulate(&pm, black_box(&Line::for_robot(&pm)), &cfg, &mut NullRecorder).expect("runs"))
    });
    group.finish();

    // A plain summary: the best of a few runs, for both payload joints and every robot.
    for payload_joint in [PayloadJoint::Free, PayloadJoint::Folded] {
        let mut t = RunTables::default();
        t.sim.payload_joint = payload_joint;
        t.sim.stepper = stepper_from_env();
        let cfg = t.validate().expect("config");
        let (us, rtf, steps) = best_of_7(&robot, &plan, &cfg);
        println!(
            "T1 closed loop (dt {} s, {} Hz control, {} substep(s), {:?} pulleys, {:?} payload): {us:.2} us/step, \
             {rtf:.1}x real time ({steps} steps)",
            cfg.sim().dt_s,
            cfg.sim().control_rate_hz,
            cfg.sim().substeps,
            cfg.sim().pulley_layout,
            payload_joint,
        );
    }
    let mut t = RunTables::default();
    t.sim.stepper = stepper_from_env();
    let cfg = t.validate().expect("config");
    for name in ROBOTS {
        let r = load(name);
        let (us, rtf, steps) = best_of_7(&r, &Line::for_robot(&r), &cfg);
        println!(
            "{name}, 1 s quintic line closed loop: {us:.2} us/step, {rtf:.1}x real time ({steps} steps)"
        );
    }
}

criterion_group!(benches, world_step, closed_loop);
criterion_main!(benches);

//! Cost of a rigid-body payload against a point payload on the same number of cables:
//! microseconds per physics step of the world alone (cables and pulleys included) and of the
//! whole closed loop (world, sensors, observers, controller at 1 kHz; a body's controller runs the
//! forward kinematics every tick) with a `NullRecorder`, for the vertical KNTU platform
//! (`assets/robots/kntu_planar_4cable_vertical.toml`) and `point_mass_4cable`, each over a
//! quintic line.
//!
//! `cargo bench --workspace --bench body_step`

mod common;

use common::{best_of_7, load};
use criterion::{criterion_group, criterion_main, Criterion, Throughput};
use nalgebra::Vector3;
use std::hint::black_box;
use taut_planner::body_plan::{gyration_radius_m, plan_body, BodyLimits, BodyTiming};
use taut_planner::path::Line;
use taut_planner::path_spec::PathSpec;
use taut_planner::pose_path::{Orientation, PosePath};
use taut_sim::prelude::*;

const STEPS: u64 = 1000;

fn body() -> Robot {
    load("kntu_planar_4cable_vertical")
}

fn point() -> Robot {
    load("point_mass_4cable")
}

fn world_step(c: &mut Criterion) {
    let mut group = c.benchmark_group("body_world_step");
    group.throughput(Throughput::Elements(STEPS));
    let cfg = RunConfig::default();
    let mut w = World::new(&body(), &cfg, true).expect("world");
    let hold = w.start_pose_at_rest(Vector3::new(0.1, -0.2, 0.1)).expect("start");
    group.bench_function("kntu_vertical_body", |b| {
        b.iter(|| {
            for _ in 0..STEPS {
                black_box(w.step(black_box(&hold)));
            }
        })
    });
    let mut w = World::new(&point(), &cfg, true).expect("world");
    let hold = w.start_at_rest(Vector2::new(0.1, -0.2)).expect("start");
    group.bench_function("point_mass_4cable", |b| {
        b.iter(|| {
            for _ in 0..STEPS {
                black_box(w.step(black_box(&hold)));
            }
        })
    });
    group.finish();
}

fn closed_loop(c: &mut Criterion) {
    let cfg = RunConfig::default();
    let b = body();
    let rho = gyration_radius_m(&b.body().expect("a body"));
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
    )
    .expect("path");
    let limits = BodyLimits {
        speed_limit: None,
        acceleration_limit: None,
        grid_points: 200,
    };
    let body_plan = plan_body(&b, &path, BodyTiming::Quintic, &limits, 10).expect("plans");
    let p = point();
    let point_plan = common::Line(Vector2::new(-0.15, -0.1), Vector2::new(0.15, -0.25));
    let mut group = c.benchmark_group("body_closed_loop");
    group.sample_size(10);
    group.bench_function("kntu_vertical_body_line", |bench| {
        bench.iter(|| simulate(&b, black_box(&body_plan), &cfg, &mut NullRecorder).expect("runs"))
    });
    group.bench_function("point_mass_4cable_line", |bench| {
        bench.iter(|| simulate(&p, black_box(&point_plan), &cfg, &mut NullRecorder).expect("runs"))
    });
    group.finish();
    for (name, robot, reference) in [
        ("kntu_vertical_body", &b, &body_plan as &dyn Reference),
        ("point_mass_4cable", &p, &point_plan as &dyn Reference),
    ] {
        let (us, rtf, steps) = best_of_7(robot, reference, &cfg);
        println!("{name}, quintic line closed loop: {us:.2} us/step, {rtf:.1}x real time ({steps} steps)");
    }
}

criterion_group!(benches, world_step, closed_loop);
criterion_main!(benches);

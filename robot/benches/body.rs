//! The rigid body's model per call against the point payload's: the exact tension distribution
//! (the shared active-set enumeration), the structure matrix, and the forward kinematics from a
//! nearby pose. `cargo bench --workspace --bench body`.

use criterion::{criterion_group, criterion_main, Criterion};
use nalgebra::{Vector2, Vector3};
use std::hint::black_box;
use std::path::Path;
use taut_robot::Robot;

fn load(rel: &str) -> Robot {
    Robot::load(&Path::new(env!("CARGO_MANIFEST_DIR")).join(rel)).unwrap()
}

fn bench(c: &mut Criterion) {
    let body_robot = load("../assets/robots/kntu_planar_4cable_vertical.toml");
    let point = load("../assets/robots/point_mass_4cable.toml");
    let b = body_robot.body().unwrap();
    let (lo, hi) = (body_robot.params.limits.min_n(), body_robot.params.limits.max_n());
    let q = Vector3::new(0.2, -0.1, 0.15);
    let w = b.required_wrench(q, Vector3::zeros(), Vector3::new(0.5, 0.3, 1.0));
    c.bench_function("body 4 cables: distribute", |bch| {
        bch.iter(|| b.distribute(black_box(q), black_box(w), lo, hi).unwrap())
    });
    let x = Vector2::new(0.1, -0.05);
    let wp = point.payload_wrench(Vector2::new(0.5, 0.3));
    c.bench_function("point 4 cables: distribute_exact", |bch| {
        bch.iter(|| point.distribute_exact(black_box(x), black_box(wp)).unwrap())
    });
    c.bench_function("body 4 cables: structure matrix", |bch| {
        bch.iter(|| b.structure_matrix(black_box(q)))
    });
    let lengths = b.lengths(q);
    let guess = q + Vector3::new(0.01, -0.01, 0.02);
    c.bench_function("body 4 cables: forward kinematics (1 cm, 0.02 rad off)", |bch| {
        bch.iter(|| b.forward_kinematics(black_box(&lengths), guess, 1e-9).unwrap())
    });
}

criterion_group!(benches, bench);
criterion_main!(benches);

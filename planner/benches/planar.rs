//! Planning for the point-mass family (issue 14) at 1000 grid points for 2, 3 and 4 cables:
//! time-optimal and quintic with the dense verification (10 000 samples), TOPP-RA alone (rows and
//! both passes), and one tension distribution (closed form and exact) as the controller calls it
//! at every tick. Target (issue 14): planning under 5 ms for 4 cables.

use criterion::{criterion_group, criterion_main, Criterion};
use nalgebra::Vector2;
use std::hint::black_box;
use std::path::Path as FsPath;
use taut_planner::path::Arc;
use taut_planner::planar::{plan_quintic, plan_time_optimal, wrench_problem, PlanarSettings};
use taut_planner::toppra;
use taut_robot::planar::PlanarRobot;

fn robot(name: &str) -> PlanarRobot {
    PlanarRobot::load(&FsPath::new(env!("CARGO_MANIFEST_DIR")).join(format!("../assets/robots/{name}.toml")))
        .expect("the robot file loads")
}

fn bench(c: &mut Criterion) {
    let path = Arc {
        center_m: [0.0, -0.05],
        radius_m: 0.2,
        start_angle_rad: -1.0,
        sweep_rad: 5.0,
    };
    let settings = PlanarSettings::default();
    for m in [2, 3, 4] {
        let r = robot(&format!("point_mass_{m}cable"));
        c.bench_function(
            &format!("planar/{m}cable/time-optimal/plan_with_verification"),
            |b| b.iter(|| plan_time_optimal(&r, black_box(&path), &settings).unwrap()),
        );
        c.bench_function(
            &format!("planar/{m}cable/time-optimal/plan_without_verification"),
            |b| {
                b.iter(|| {
                    let p = wrench_problem(&r, black_box(&path), &settings).unwrap();
                    toppra::solve(&p, 0.0, 0.0).unwrap()
                })
            },
        );
        c.bench_function(&format!("planar/{m}cable/quintic/plan_with_verification"), |b| {
            b.iter(|| plan_quintic(&r, black_box(&path), &settings).unwrap())
        });
        // a wrench of a moving payload, where some tensions sit at a bound
        let x = Vector2::new(0.1, -0.1);
        let w = r.payload_wrench(Vector2::new(30.0, 20.0));
        c.bench_function(&format!("planar/{m}cable/distribute_closed_form"), |b| {
            b.iter(|| r.distribute(black_box(x), black_box(w)))
        });
        c.bench_function(&format!("planar/{m}cable/distribute_exact"), |b| {
            b.iter(|| r.distribute_exact(black_box(x), black_box(w)))
        });
        let w0 = r.payload_wrench(Vector2::zeros());
        c.bench_function(&format!("planar/{m}cable/distribute_exact_static"), |b| {
            b.iter(|| r.distribute_exact(black_box(x), black_box(w0)))
        });
    }
}

criterion_group! {
    name = benches;
    config = Criterion::default().sample_size(30).warm_up_time(std::time::Duration::from_millis(500)).measurement_time(std::time::Duration::from_secs(2));
    targets = bench
}
criterion_main!(benches);

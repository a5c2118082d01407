//! Planning every robot file of `assets/robots/` at 1000 grid points (an arc through the middle
//! of its workspace): time-optimal and quintic with the dense verification (10 000 samples); and
//! one exact tension distribution as the controller calls it at every tick, for the library's
//! 2-, 3- and 4-cable robots and for rings of 4, 8 and 16 cables (active-set enumeration up to 6
//! cables, the dual Newton method above).

use criterion::{criterion_group, criterion_main, Criterion};
use nalgebra::Vector2;
use std::hint::black_box;
use std::path::Path as FsPath;
use taut_planner::prelude::*;
use taut_robot::Robot;

fn robot(name: &str) -> Robot {
    Robot::load(&FsPath::new(env!("CARGO_MANIFEST_DIR")).join(format!("../assets/robots/{name}.toml")))
        .expect("the robot file loads")
}

/// `m` exits evenly around a circle of radius 0.6 m, bounds [5, 150] N.
fn ring(m: usize) -> Robot {
    let mut p = robot("point_mass_4cable").params.clone();
    let c0 = p.cables[0].clone();
    p.cables = (0..m)
        .map(|i| {
            let a = std::f64::consts::TAU * i as f64 / m as f64 + 0.1;
            let mut c = c0.clone();
            c.exit_point_m = [0.6 * a.cos(), 0.6 * a.sin()];
            c
        })
        .collect();
    p.limits = TensionBounds::new(5.0, 150.0).unwrap();
    Robot::new(p)
}

fn bench(c: &mut Criterion) {
    let arc = |center: [f64; 2], radius: f64| {
        PathSpec::Arc(Arc {
            center_m: center,
            radius_m: radius,
            start_angle_rad: -1.0,
            sweep_rad: 5.0,
        })
    };
    let cases = [
        ("padova_2cable", arc([0.0, -0.25], 0.1)),
        ("point_mass_2cable", arc([0.0, -0.05], 0.2)),
        ("point_mass_3cable", arc([0.0, -0.05], 0.2)),
        ("point_mass_4cable", arc([0.0, -0.05], 0.2)),
        ("point_mass_4cable_horizontal", arc([0.0, 0.0], 0.3)),
    ];
    for (name, path) in cases {
        let r = robot(name);
        for timing in [TimingMethod::TimeOptimal, TimingMethod::Quintic] {
            let req = PlanRequest {
                path: path.clone(),
                speed_limit: SpeedLimit::Value(4.0),
                bounds: r.params.limits,
                settings: PlannerSettings {
                    timing,
                    ..Default::default()
                },
            };
            c.bench_function(&format!("robots/{name}/{timing}/plan_with_verification"), |b| {
                b.iter(|| plan(&r, black_box(&req)).unwrap())
            });
        }
    }
    // a wrench of a moving payload, where some tensions sit at a bound
    for (label, r) in [
        ("point_mass_2cable".to_string(), robot("point_mass_2cable")),
        ("point_mass_3cable".to_string(), robot("point_mass_3cable")),
        ("point_mass_4cable".to_string(), robot("point_mass_4cable")),
        ("ring_4".to_string(), ring(4)),
        ("ring_8".to_string(), ring(8)),
        ("ring_16".to_string(), ring(16)),
    ] {
        let x = Vector2::new(0.1, -0.1);
        let w = r.payload_wrench(Vector2::new(30.0, 20.0));
        c.bench_function(&format!("distribution/{label}/distribute_exact"), |b| {
            b.iter(|| r.distribute_exact(black_box(x), black_box(w)))
        });
    }
}

criterion_group! {
    name = benches;
    config = Criterion::default().sample_size(30).warm_up_time(std::time::Duration::from_millis(500)).measurement_time(std::time::Duration::from_secs(2));
    targets = bench
}
criterion_main!(benches);

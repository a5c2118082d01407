//! Planning T1 and T2 (docs/model.md section 6) at 1000 grid points, with and without the dense
//! verification (10x the grid in time samples). Target: under 1 ms each on one core.

use criterion::{criterion_group, criterion_main, Criterion};
use std::hint::black_box;
use std::path::Path as FsPath;
use taut_planner::constraints;
use taut_planner::optimal::{self, optimal_limits};
use taut_planner::prelude::*;
use taut_robot::Robot;

fn robot() -> Robot {
    Robot::load(FsPath::new(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../assets/robots/padova_2cable.toml"
    )))
    .expect("the reference robot file loads")
}

fn bench(c: &mut Criterion) {
    let r = robot();
    for (name, base) in [("t1", t1_request()), ("t2", t2_request())] {
        c.bench_function(&format!("{name}/grid_1000"), |b| {
            b.iter(|| constraints::grid_with_rates(&r, &base.path, 1000, base.bounds).unwrap())
        });
        for timing in TimingMethod::ALL {
            let mut req = base.clone();
            req.settings.timing = timing;
            let p = plan(&r, &req).unwrap();
            c.bench_function(&format!("{name}/{timing}/verify_10000"), |b| {
                b.iter(|| verify(&r, &req.path, &p.profile, 10_000, req.bounds))
            });
            c.bench_function(&format!("{name}/{timing}/plan_with_verification"), |b| {
                b.iter(|| plan(&r, black_box(&req)).unwrap())
            });
        }
        // time-optimal without the dense verification: grid (one model evaluation per point),
        // constraint rows, backward and forward passes, table profile
        let limits = optimal_limits(&r, &base);
        c.bench_function(&format!("{name}/time-optimal/plan_without_verification"), |b| {
            b.iter(|| {
                let (grid, rates) = constraints::grid_with_rates(&r, &base.path, 1000, base.bounds).unwrap();
                optimal::time_optimal(&grid, &rates, black_box(&limits), &[], "m").unwrap()
            })
        });
        let (grid, rates) = constraints::grid_with_rates(&r, &base.path, 1000, base.bounds).unwrap();
        c.bench_function(&format!("{name}/time-optimal/toppra_only"), |b| {
            b.iter(|| optimal::time_optimal(&grid, &rates, black_box(&limits), &[], "m").unwrap())
        });
    }
}

criterion_group! {
    name = benches;
    config = Criterion::default().sample_size(30).warm_up_time(std::time::Duration::from_millis(500)).measurement_time(std::time::Duration::from_secs(2));
    targets = bench
}
criterion_main!(benches);

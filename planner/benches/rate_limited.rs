//! The rate-limited timing for T1 and T2 (docs/model.md section 6) without a speed limit, R = 2 kN/s,
//! at 1000 and at the planner's default 200 third-order grid points: the third-order solve alone
//! (model rows, TOPP2-RA, coarse start, TOPP3-LP linearisations, exact profile), and the whole
//! plan (the rigid time-optimal reference, the solve, the dense rate and speed checks, repair,
//! dense verification).

use criterion::{criterion_group, criterion_main, Criterion};
use std::hint::black_box;
use std::path::Path as FsPath;
use taut_planner::optimal::optimal_limits;
use taut_planner::prelude::*;
use taut_planner::rate_limited::{rate_limited, RateOptions};
use taut_planner::settings::TensionRateLimit;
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
        let mut req = base.clone();
        req.speed_limit = SpeedLimit::Auto;
        let limits = optimal_limits(&r, &req);
        for points in [1000, 200] {
            let opts = RateOptions {
                grid_points: points,
                ..Default::default()
            };
            c.bench_function(&format!("{name}/rate-limited/solve_{points}"), |b| {
                b.iter(|| rate_limited(&r, &req.path, black_box(&limits), 2000.0, &opts).unwrap())
            });
        }
        for points in [1000, 200] {
            let mut q = req.clone();
            q.settings.timing = TimingMethod::RateLimited;
            q.settings.tension_rate_max_n_per_s = Some(TensionRateLimit::Value(2000.0));
            q.settings.rate_grid_points = Some(points);
            c.bench_function(&format!("{name}/rate-limited/plan_{points}"), |b| {
                b.iter(|| plan(&r, black_box(&q)).unwrap())
            });
        }
    }
}

criterion_group! {
    name = benches;
    config = Criterion::default().sample_size(10).warm_up_time(std::time::Duration::from_millis(100)).measurement_time(std::time::Duration::from_secs(1));
    targets = bench
}
criterion_main!(benches);

//! Planning speed: time-optimal T1 and T2 at 1000 grid points (target under 1 ms each on one
//! core, without the dense verification). The assertion leaves 5x headroom for loaded machines;
//! the numbers are printed (`cargo test --release -- --nocapture`), `cargo bench` measures properly.

mod common;
use common::*;
use std::time::Instant;
use taut_planner::plan::optimal_limits;
use taut_planner::prelude::*;
use taut_planner::{constraints, optimal};

/// The median of `n` timings of `f`, s.
fn median<F: FnMut()>(n: usize, mut f: F) -> f64 {
    let mut t: Vec<f64> = (0..n)
        .map(|_| {
            let s = Instant::now();
            f();
            s.elapsed().as_secs_f64()
        })
        .collect();
    t.sort_by(f64::total_cmp);
    t[n / 2]
}

#[test]
fn time_optimal_planning_at_1000_points_is_fast() {
    if cfg!(debug_assertions) {
        println!("(timings are only meaningful in release builds)");
        return;
    }
    let r = robot();
    for (name, mut req) in [("T1", t1()), ("T2", t2())] {
        req.settings.timing = TimingMethod::TimeOptimal;
        let limits = optimal_limits(&r, &req);
        let unit = req.path.unit();
        let without = median(21, || {
            let (grid, rates) = constraints::grid_with_rates(&r, &req.path, 1000, req.bounds).unwrap();
            std::hint::black_box(
                optimal::time_optimal(&grid, &rates, &limits, &req.path.breakpoints(), unit).unwrap(),
            );
        });
        let with = median(21, || {
            std::hint::black_box(plan(&r, &req).unwrap());
        });
        println!(
            "{name} time-optimal, 1000 grid points: {:.3} ms without, {:.3} ms with the dense verification (10000 samples)",
            without * 1e3,
            with * 1e3
        );
        assert!(without < 5e-3, "{name}: {without} s");
        assert!(with < 20e-3, "{name}: {with} s");
    }
}

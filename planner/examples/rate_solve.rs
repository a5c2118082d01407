//! One rate-limited solve, for profiling: `rate_solve [t1|t2] [points] [repeats] [speed]`
//! (`speed` = "auto", "paper" or a value in m/s) `[rate]` (N/s, default 2000).

use std::path::Path as FsPath;
use std::time::Instant;
use taut_planner::optimal::optimal_limits;
use taut_planner::prelude::*;
use taut_planner::rate_limited::{rate_limited, RateOptions};
use taut_robot::Robot;

fn main() {
    let args: Vec<String> = std::env::args().collect();
    let which = args.get(1).map(String::as_str).unwrap_or("t1");
    let points: usize = args.get(2).and_then(|a| a.parse().ok()).unwrap_or(1000);
    let repeats: usize = args.get(3).and_then(|a| a.parse().ok()).unwrap_or(1);
    let speed = args.get(4).map(String::as_str).unwrap_or("auto");
    let rate: f64 = args.get(5).and_then(|a| a.parse().ok()).unwrap_or(2000.0);
    let robot = Robot::load(FsPath::new(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../assets/robots/padova_2cable.toml"
    )))
    .expect("the reference robot file loads");
    let mut req = if which == "t2" { t2_request() } else { t1_request() };
    req.speed_limit = match speed {
        "auto" => SpeedLimit::Auto,
        "paper" => req.speed_limit,
        v => SpeedLimit::Value(v.parse().expect("a speed in m/s")),
    };
    let limits = optimal_limits(&robot, &req);
    let opts = RateOptions {
        grid_points: points,
        ..Default::default()
    };
    for _ in 0..repeats {
        let t0 = Instant::now();
        let sol = rate_limited(&robot, &req.path, &limits, rate, &opts).expect("a solution");
        println!(
            "{which} {points}: {:.1} ms, duration {:.9} s, TOPP2 {:.9} s, solves {:?}",
            t0.elapsed().as_secs_f64() * 1e3,
            sol.profile.duration(),
            sol.topp2_duration_s,
            sol.durations_s
        );
    }
}

//! The whole T1 loop from the library, for profiling and step-size studies.
//!
//! * `cargo run --release -p taut-sim --example t1_loop -- once`: one T1 run with the default
//!   configuration (for `valgrind --tool=callgrind`; prints the result).
//! * `... -- line ROBOT`: the 1 s quintic line of the tests (`(-0.15, -0.1) -> (0.15, -0.25)` m
//!   without an arm) on the robot file `assets/robots/ROBOT.toml`, default configuration (the same
//!   for callgrind).
//! * `... -- dump FILE [ideal]`: T1 with the settings of `tests/plant_loop.rs` (today's pinned numbers;
//!   `ideal [DT_S]`: the default settings with unquantised encoders, optionally at step DT_S),
//!   every tick's tensions and true TCP written to FILE (`time tau1 tau2 x y`, 17 digits).
//! * `... -- diff FILE_A FILE_B`: max |delta| of the tensions and of the TCP between two dumps.
//! * `T1_PAYLOAD=folded` runs all of these with `sim.payload_joint = "folded"`.
//! * `TAUT_STEPPER=pipeline` runs them through rapier's full `PhysicsPipeline::step` instead of the
//!   world's direct multibody step (bit-identical dumps; for instruction and time comparisons).
//! * `... -- conv [ideal]`: the step-size convergence table, dt = 0.025 (reference), 0.05, 0.1, 0.2,
//!   0.5 ms, on T1 and on the too-fast T1 (time scale 0.8), with real-time factors (`ideal`:
//!   unquantised encoders).

#[path = "../benches/common/mod.rs"]
mod common;

use common::{load, Line};
use std::io::Write;
use std::time::Instant;
use taut_planner::prelude::*;
use taut_sim::prelude::*;

fn robot() -> Robot {
    load("padova_2cable")
}

fn t1(robot: &Robot, time_scale: f64) -> Plan {
    let settings = PlannerSettings {
        time_scale,
        allow_violation: time_scale < 1.0,
        ..PlannerSettings::default()
    };
    let req = PlanRequest {
        settings,
        ..t1_request()
    };
    plan(robot, &req).expect("T1 plans")
}

/// `RunTables::default()` with `sim.payload_joint` from the environment variable `T1_PAYLOAD`
/// (`free` or `folded`; default `free`).
fn tables() -> RunTables {
    let mut t = RunTables::default();
    if std::env::var("T1_PAYLOAD").as_deref() == Ok("folded") {
        t.sim.payload_joint = PayloadJoint::Folded;
    }
    t.sim.stepper = stepper_from_env();
    t
}

/// `sim.stepper` from the environment variable `TAUT_STEPPER` (`pipeline`; default `direct`).
fn stepper_from_env() -> Stepper {
    match std::env::var("TAUT_STEPPER").as_deref() {
        Ok("pipeline") => Stepper::Pipeline,
        _ => Stepper::Direct,
    }
}

fn pinned_cfg() -> RunConfig {
    let mut t = tables();
    t.sim.actuation_delay_ticks = 0;
    t.sim.torque_time_constant_s = 0.0;
    t.sensors.quantise = Quantise::Round;
    t.controller.friction_compensation_nm = 0.0;
    t.controller.ki_per_s3 = 0.0;
    t.validate().expect("config")
}

fn read_dump(path: &str) -> Vec<[f64; 5]> {
    std::fs::read_to_string(path)
        .expect("dump file")
        .lines()
        .map(|l| {
            let v: Vec<f64> = l.split_whitespace().map(|w| w.parse().expect("number")).collect();
            [v[0], v[1], v[2], v[3], v[4]]
        })
        .collect()
}

fn main() {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let robot = robot();
    match args.first().map(String::as_str) {
        Some("once") => {
            let plan = t1(&robot, 1.0);
            let cfg = tables().validate().expect("config");
            let r = simulate(&robot, &plan, &cfg, &mut NullRecorder).expect("T1 runs");
            println!("{:?}", r.without_timing());
        }
        Some("line") => {
            let r = load(args.get(1).map_or("point_mass_3cable", String::as_str));
            let mut t = RunTables::default();
            t.sim.stepper = stepper_from_env();
            let res = simulate(
                &r,
                &Line::for_robot(&r),
                &t.validate().expect("config"),
                &mut NullRecorder,
            )
            .expect("runs");
            println!("{:?}", res.without_timing());
        }
        Some("dump") => {
            let plan = t1(&robot, 1.0);
            let mut rec = MemoryRecorder::new();
            let cfg = if args.get(2).map(String::as_str) == Some("ideal") {
                let mut t = tables();
                t.sensors.quantise = Quantise::Off;
                if let Some(dt) = args.get(3) {
                    t.sim.dt_s = dt.parse().expect("dt_s");
                }
                t.validate().expect("config")
            } else {
                pinned_cfg()
            };
            let r = simulate_plant(&robot, &robot, &plan, &cfg, &mut rec).expect("T1 runs");
            let mut f = std::fs::File::create(&args[1]).expect("dump file");
            for s in &rec.samples {
                writeln!(
                    f,
                    "{:e} {:e} {:e} {:e} {:e}",
                    s.time_s, s.tension_n[0], s.tension_n[1], s.true_x_m.x, s.true_x_m.y
                )
                .expect("write");
            }
            println!("{:?}", r.without_timing());
        }
        Some("diff") => {
            let (a, b) = (read_dump(&args[1]), read_dump(&args[2]));
            assert_eq!(a.len(), b.len(), "same number of ticks");
            let (mut dt, mut dx) = (0.0f64, 0.0f64);
            for (p, q) in a.iter().zip(&b) {
                assert_eq!(p[0], q[0], "same tick times");
                dt = dt.max((p[1] - q[1]).abs()).max((p[2] - q[2]).abs());
                dx = dx.max(((p[3] - q[3]).powi(2) + (p[4] - q[4]).powi(2)).sqrt());
            }
            println!(
                "{} ticks: max |delta tension| {dt:.3e} N, max |delta TCP| {dx:.3e} m",
                a.len()
            );
        }
        Some("conv") => conv(&robot, args.get(1).map(String::as_str) == Some("ideal")),
        _ => eprintln!("usage: t1_loop once | line ROBOT | dump FILE | diff A B | conv"),
    }
}

struct Row {
    dt_s: f64,
    r: RunResult,
    wall_s: f64,
}

fn conv(robot: &Robot, ideal: bool) {
    for (name, scale) in [("T1", 1.0), ("too-fast T1 (time scale 0.8)", 0.8)] {
        let plan = t1(robot, scale);
        let rows: Vec<Row> = [2.5e-5, 5e-5, 1e-4, 2e-4, 5e-4]
            .iter()
            .map(|&dt_s| {
                let mut t = tables();
                t.sim.dt_s = dt_s;
                if ideal {
                    t.sensors.quantise = Quantise::Off;
                }
                let cfg = t.validate().expect("config");
                let mut best = f64::INFINITY;
                let mut out = None;
                for _ in 0..3 {
                    let w = Instant::now();
                    let r = simulate(robot, &plan, &cfg, &mut NullRecorder).expect("runs");
                    best = best.min(w.elapsed().as_secs_f64());
                    out = Some(r);
                }
                Row {
                    dt_s,
                    r: out.expect("a run"),
                    wall_s: best,
                }
            })
            .collect();
        let reference = &rows[0].r;
        let rel = |a: f64, b: f64| 100.0 * (a - b) / b;
        let enc = if ideal {
            "ideal encoders"
        } else {
            "quantised encoders"
        };
        println!("\n{name}, default config ({enc}), reference dt = 0.025 ms");
        println!(
            "| dt ms | tau1 min N | tau1 max N | tau2 min N | tau2 max N | max dev of extremes % | first slack s | max err um | err dev % | us/step | RTF |"
        );
        println!("|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|");
        for row in &rows {
            let r = &row.r;
            let ext = [
                (r.tension_min_n[0], reference.tension_min_n[0]),
                (r.tension_max_n[0], reference.tension_max_n[0]),
                (r.tension_min_n[1], reference.tension_min_n[1]),
                (r.tension_max_n[1], reference.tension_max_n[1]),
            ];
            // relative deviation of each extreme (a reference of exactly 0 N: absolute, in N)
            let dev = ext
                .iter()
                .map(|&(a, b)| if b == 0.0 { (a - b).abs() } else { rel(a, b).abs() })
                .fold(0.0, f64::max);
            let slack = r
                .slack_events
                .first()
                .map_or("-".to_string(), |e| format!("{:.5} (c{})", e.start_s, e.cable));
            println!(
                "| {:.3} | {:.4} | {:.4} | {:.4} | {:.4} | {:.3} | {} | {:.3} | {:+.2} | {:.2} | {:.0} |",
                row.dt_s * 1e3,
                r.tension_min_n[0],
                r.tension_max_n[0],
                r.tension_min_n[1],
                r.tension_max_n[1],
                dev,
                slack,
                r.tracking_error_max_m * 1e6,
                rel(r.tracking_error_max_m, reference.tracking_error_max_m),
                row.wall_s * 1e6 / r.steps as f64,
                r.sim_time_s / row.wall_s
            );
        }
    }
}

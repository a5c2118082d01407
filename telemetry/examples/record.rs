//! Record a run (for looking at the layout):
//! `cargo run --release -p taut-telemetry --example record -- SINK [ROBOT.toml] [TIME_SCALE [SETTLE_S [STOP_S]]]`
//! where SINK is a path ending in `.rrd`, `spawn`, or a viewer address (`host:port` or URL).
//! Without a robot file: the paper's T1 on its machine; with one (e.g.
//! `assets/robots/point_mass_4cable_horizontal.toml`), the line (-0.2, -0.2) -> (0.2, 0.1) m at
//! 1.5 m/s on that robot. A time scale below 1 runs faster than the plan allows, with slack; with
//! `STOP_S` only the ticks and events up to that time are recorded, so that a viewer following
//! the data shows the scene at `STOP_S`.

use std::path::Path;
use taut_planner::prelude::*;
use taut_sim::prelude::*;
use taut_telemetry::prelude::*;

fn main() {
    if let Err(e) = run() {
        eprintln!("error: {e}");
        std::process::exit(1);
    }
}

fn run() -> Result<(), Box<dyn std::error::Error>> {
    let mut args: Vec<String> = std::env::args().skip(1).collect();
    if args.is_empty() {
        return Err(
            "usage: record OUT.rrd|spawn|HOST:PORT [ROBOT.toml] [TIME_SCALE [SETTLE_S [STOP_S]]]".into(),
        );
    }
    let out = args.remove(0);
    let robot_file = match args.first() {
        Some(a) if a.ends_with(".toml") => Some(args.remove(0)),
        _ => None,
    };
    let sink = if out.ends_with(".rrd") {
        Sink::File(out.clone().into())
    } else if out == "spawn" {
        Sink::Spawn
    } else {
        Sink::Connect(out.clone())
    };
    let time_scale: f64 = args.first().map(|s| s.parse()).transpose()?.unwrap_or(1.0);
    let settle_s: f64 = args.get(1).map(|s| s.parse()).transpose()?.unwrap_or(0.5);
    let stop_s: f64 = args
        .get(2)
        .map(|s| s.parse())
        .transpose()?
        .unwrap_or(f64::INFINITY);
    let (robot, mut req, name) = match &robot_file {
        None => (
            Robot::load(Path::new(concat!(
                env!("CARGO_MANIFEST_DIR"),
                "/../assets/robots/padova_2cable.toml"
            )))?,
            t1_request(),
            "T1".to_string(),
        ),
        Some(file) => {
            let robot = Robot::load(Path::new(file))?;
            let req = PlanRequest {
                path: PathSpec::Line(Line {
                    start_m: [-0.2, -0.2],
                    end_m: [0.2, 0.1],
                }),
                speed_limit: SpeedLimit::Value(1.5),
                bounds: robot.params.limits,
                settings: PlannerSettings::default(),
            };
            let name = format!("line on {}", robot.params.name);
            (robot, req, name)
        }
    };
    req.settings.time_scale = time_scale;
    req.settings.allow_violation = time_scale < 1.0;
    let plan = plan(&robot, &req)?;
    let mut cfg = RunTables::default();
    cfg.sim.settle_s = settle_s;
    let cfg = cfg.validate()?;
    let mut rec = RerunRecorder::new(sink, &name, &robot, &plan)?;
    let r = if stop_s.is_finite() {
        simulate(
            &robot,
            &plan,
            &cfg,
            &mut Until {
                inner: &mut rec,
                stop_s,
            },
        )?
    } else {
        simulate(&robot, &plan, &cfg, &mut rec)?
    };
    rec.finish_recording()?;
    for e in &r.slack_events {
        println!(
            "  cable {} slack from {:.4} s for {:.2} ms",
            e.cable,
            e.start_s,
            1e3 * e.duration_s
        );
    }
    println!(
        "{out}: {} ticks, {} slack interval(s), error max {:.3} mm",
        r.control_ticks,
        r.slack_events.len(),
        1e3 * r.tracking_error_max_m
    );
    Ok(())
}

/// Forwards ticks and events up to `stop_s`, not the end of the run.
struct Until<'a> {
    inner: &'a mut RerunRecorder,
    stop_s: f64,
}

impl Recorder for Until<'_> {
    fn tick(&mut self, s: &TickSample) {
        if s.time_s <= self.stop_s {
            self.inner.tick(s);
        }
    }
    fn event(&mut self, e: &SimEvent) {
        let t = match *e {
            SimEvent::SlackStart { time_s, .. } => time_s,
            SimEvent::SlackEnd(ev) => ev.start_s + ev.duration_s,
        };
        if t <= self.stop_s {
            self.inner.event(e);
        }
    }
}

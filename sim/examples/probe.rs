//! Scratch probe: run T1/T2/hold with the default config and print the result.
use std::path::Path;
use taut_planner::prelude::*;
use taut_sim::prelude::*;

fn req(which: &str, scale: f64) -> PlanRequest {
    let bounds = TensionBounds {
        min_n: 0.0,
        max_n: 200.0,
    };
    let settings = PlannerSettings {
        time_scale: scale,
        allow_violation: scale < 1.0,
        ..Default::default()
    };
    match which {
        "t2" => PlanRequest {
            path: PathSpec::Arc(Arc {
                center_m: [0.1, -0.1],
                radius_m: 0.1,
                start_angle_rad: 0.0,
                sweep_rad: std::f64::consts::TAU,
            }),
            speed_limit: SpeedLimit::Value(4.0),
            bounds,
            settings,
        },
        _ => PlanRequest {
            path: PathSpec::Line(Line {
                start_m: [0.0, -0.554],
                end_m: [0.3, 0.046],
            }),
            speed_limit: SpeedLimit::Value(1.5),
            bounds,
            settings,
        },
    }
}

fn main() {
    let args: Vec<String> = std::env::args().collect();
    let which = args.get(1).map(String::as_str).unwrap_or("t1");
    let robot = Robot::load(Path::new(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../assets/robots/padova_2cable.toml"
    )))
    .unwrap();
    let mut cfg = RunConfig::default();
    for kv in &args[2..] {
        let (k, v) = kv.split_once('=').unwrap();
        let f: f64 = v.parse().unwrap();
        match k {
            "dt" => cfg.sim.dt_s = f,
            "rate" => cfg.sim.control_rate_hz = f,
            "sub" => cfg.sim.substeps = f as usize,
            "scale" => cfg.sim.stiffness_scale = f,
            "dscale" => cfg.sim.cable_damping_scale = f,
            "settle" => cfg.sim.settle_s = f,
            "kp" => cfg.controller.kp_per_s2 = f,
            "kd" => cfg.controller.kd_per_s = f,
            "fb" => cfg.controller.feedback = f != 0.0,
            "pkp" => cfg.controller.pulley_kp_nm_per_rad = f,
            "pkd" => cfg.controller.pulley_kd_nms_per_rad = f,
            "obs" => cfg.controller.observer_bandwidth_rad_per_s = f,
            "fuse" => cfg.controller.motor_encoder_fusion = f != 0.0,
            "tau" => cfg.controller.fusion_time_constant_s = f,
            "pobs" => cfg.controller.pulley_observer_bandwidth_rad_per_s = f,
            "mass" => cfg.controller.payload_mass_kg = Some(f),
            "noise" => cfg.sensors.link_noise_counts = f,
            "mnoise" => cfg.sensors.motor_noise_counts = f,
            "shared" => {
                cfg.sim.pulley_layout = if f != 0.0 {
                    PulleyLayout::Shared
                } else {
                    PulleyLayout::Separate
                }
            }
            "ts" => {}
            _ => panic!("{k}"),
        }
    }
    let ts = args[2..]
        .iter()
        .find_map(|kv| kv.strip_prefix("ts="))
        .map(|v| v.parse().unwrap())
        .unwrap_or(1.0);
    let mut rec = MemoryRecorder::new();
    let r = if which == "hold" {
        simulate(
            &robot,
            &Hold {
                x_m: Vector2::new(0.0, -0.3),
            },
            &cfg,
            &mut rec,
        )
        .unwrap()
    } else {
        let plan = plan(&robot, &req(which, ts)).unwrap();
        println!(
            "plan tf {:.4} s, model tension min {:?} at {:?}, max {:?}",
            plan.tf_s,
            plan.verification.tension_min_n,
            plan.verification.time_of_min_s,
            plan.verification.tension_max_n
        );
        let r = simulate(&robot, &plan, &cfg, &mut rec).unwrap();
        // compare tensions with the model along the plan
        let mut worst = [0.0f64; 2];
        for s in &rec.samples {
            for i in 0..2 {
                worst[i] = worst[i].max((s.tension_n[i] - s.planned_tension_n[i]).abs());
            }
        }
        println!("max |tau_sim - tau_plan| = {worst:?}");
        let mut wm = [0.0f64; 2];
        let tick = 1.0 / cfg.sim.control_rate_hz;
        let per = cfg.sim.steps_per_tick();
        for s in &rec.samples[1..] {
            let mut m = [0.0; 2];
            for j in 0..per {
                let t = s.time_s - tick + j as f64 * cfg.sim.dt_s;
                let p = plan.sample(t);
                let tau = robot.tensions(p.x, p.xd, p.xdd).unwrap();
                m[0] += tau[0] / per as f64;
                m[1] += tau[1] / per as f64;
            }
            for i in 0..2 {
                wm[i] = wm[i].max((s.tension_mean_n[i] - m[i]).abs());
            }
        }
        println!("max |mean tau_sim - mean tau_plan| = {wm:?}");
        let mut w2 = [0.0f64; 2];
        let mut at = [0.0f64; 2];
        let n = rec.samples.len();
        for k in 1..n - 1 {
            let (a, b, c) = (&rec.samples[k - 1], &rec.samples[k], &rec.samples[k + 1]);
            let acc = (c.true_xd_mps - a.true_xd_mps) / (c.time_s - a.time_s);
            let tau = robot.tensions(b.true_x_m, b.true_xd_mps, acc).unwrap();
            for i in 0..2 {
                let d = (b.tension_n[i] - tau[i]).abs();
                if d > w2[i] {
                    w2[i] = d;
                    at[i] = b.time_s;
                }
            }
        }
        println!("max |tau_sim - tau_model(true state)| = {w2:?} at {at:?}");
        r
    };
    let mut r2 = r.clone();
    r2.slack_events.truncate(10);
    println!("{}", format!("{r2:#?}"));
    println!("slack events: {}", r.slack_events.len());
    if let Ok(p) = std::env::var("CSV") {
        let mut f = std::fs::File::create(p).unwrap();
        rec.write_csv(&mut f).unwrap();
    }
}

//! Scratch: dt convergence of T1 for several settings.
use std::path::Path;
use taut_planner::prelude::*;
use taut_sim::prelude::*;
fn main() {
    let robot = Robot::load(Path::new(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../assets/robots/padova_2cable.toml"
    )))
    .unwrap();
    let req = PlanRequest {
        path: PathSpec::Line(Line {
            start_m: [0.0, -0.554],
            end_m: [0.3, 0.046],
        }),
        speed_limit: SpeedLimit::Value(1.5),
        bounds: TensionBounds {
            min_n: 0.0,
            max_n: 200.0,
        },
        settings: PlannerSettings::default(),
    };
    let plan = plan(&robot, &req).unwrap();
    for (name, f) in [
        (
            "fb",
            Box::new(|_c: &mut RunConfig| {}) as Box<dyn Fn(&mut RunConfig)>,
        ),
        (
            "ff",
            Box::new(|c: &mut RunConfig| {
                c.controller.feedback = false;
            }),
        ),
        (
            "ff pkp1",
            Box::new(|c: &mut RunConfig| {
                c.controller.feedback = false;
                c.controller.pulley_kp_nm_per_rad = 1.0;
                c.controller.pulley_kd_nms_per_rad = 0.0;
            }),
        ),
        (
            "ff sub4",
            Box::new(|c: &mut RunConfig| {
                c.controller.feedback = false;
                c.sim.substeps = 4;
            }),
        ),
        (
            "fb sub4",
            Box::new(|c: &mut RunConfig| {
                c.sim.substeps = 4;
            }),
        ),
        (
            "fb ideal",
            Box::new(|c: &mut RunConfig| {
                c.sensors.quantise = false;
            }),
        ),
        (
            "fb ideal sub4",
            Box::new(|c: &mut RunConfig| {
                c.sensors.quantise = false;
                c.sim.substeps = 4;
            }),
        ),
        (
            "ff ideal",
            Box::new(|c: &mut RunConfig| {
                c.sensors.quantise = false;
                c.controller.feedback = false;
            }),
        ),
    ] {
        let mut out = vec![];
        for dt in [1e-4, 5e-5, 2.5e-5] {
            let mut cfg = RunConfig::default();
            cfg.sim.dt_s = dt;
            f(&mut cfg);
            let mut rec = MemoryRecorder::new();
            let r = simulate(&robot, &plan, &cfg, &mut rec).unwrap();
            out.push((r, rec));
        }
        let d = |a: usize, b: usize| {
            out[a]
                .1
                .samples
                .iter()
                .zip(&out[b].1.samples)
                .map(|(x, y)| (x.true_x_m - y.true_x_m).norm())
                .fold(0.0, f64::max)
        };
        println!("{name}: err max {:.3} {:.3} {:.3} um; tmin2 {:.4} {:.4} {:.4}; tmax1 {:.4} {:.4} {:.4}; |x_dt - x_dt/2| {:.3} um, {:.3} um",
            out[0].0.tracking_error_max_m*1e6, out[1].0.tracking_error_max_m*1e6, out[2].0.tracking_error_max_m*1e6,
            out[0].0.tension_min_n[1], out[1].0.tension_min_n[1], out[2].0.tension_min_n[1],
            out[0].0.tension_max_n[0], out[1].0.tension_max_n[0], out[2].0.tension_max_n[0], d(0,1)*1e6, d(1,2)*1e6);
    }
}

//! The run loop with a rigid-body payload: its CSV ends with the orientation columns, each row's
//! error is the planned less the true orientation, and the result's maximum is the largest of
//! them (a second computation from the written table); a point payload's CSV and result carry
//! none; a plant and a model with different payload kinds, and the point controller's terms the
//! body law does not have, are refused with the key and the reason.

mod body_common;

use body_common::load;
use taut_planner::body_plan::{gyration_radius_m, plan_body, BodyLimits, BodyTiming};
use taut_planner::pose_path::PosePath;
use taut_sim::prelude::*;

#[test]
fn a_body_run_writes_and_reports_its_orientation() {
    let robot = load("kntu_planar_4cable_vertical");
    let rho = gyration_radius_m(&robot.body().unwrap());
    let path = PosePath::rotation([0.0, -0.3], -0.1, 0.15, rho).unwrap();
    let limits = BodyLimits {
        speed_limit: None,
        acceleration_limit: None,
        grid_points: 100,
    };
    let plan = plan_body(&robot, &path, BodyTiming::Quintic, &limits, 10).unwrap();
    let cfg = RunConfig::with_sim(SimConfig {
        settle_s: 0.1,
        ..SimConfig::default()
    })
    .unwrap();
    let mut rec = MemoryRecorder::new();
    let r = simulate(&robot, &plan, &cfg, &mut rec).unwrap();
    let mut out = Vec::new();
    rec.write_csv(&mut out).unwrap();
    let text = String::from_utf8(out).unwrap();
    let mut lines = text.lines();
    let head: Vec<&str> = lines.next().unwrap().split(',').collect();
    assert_eq!(
        head[head.len() - 3..],
        [
            "orientation_rad",
            "planned_orientation_rad",
            "orientation_error_rad"
        ]
    );
    let mut worst: f64 = 0.0;
    let mut rows = 0;
    for line in lines {
        let v: Vec<f64> = line.split(',').map(|x| x.parse().unwrap()).collect();
        assert_eq!(v.len(), head.len());
        let (phi, planned, err) = (v[v.len() - 3], v[v.len() - 2], v[v.len() - 1]);
        assert_eq!(err, planned - phi);
        worst = worst.max(err.abs());
        rows += 1;
    }
    assert_eq!(rows as u64, r.control_ticks + 1);
    assert_eq!(r.orientation_error_max_rad, Some(worst));
    assert!(worst > 0.0 && worst < 1e-3, "{worst:.3e} rad");
    // the plan turns by 0.25 rad and the run ends there
    let last = rec.samples.last().unwrap();
    assert!((last.orientation_rad.unwrap() - 0.15).abs() < 1e-4);
}

#[test]
fn a_point_run_has_no_orientation() {
    let robot = taut_sim::prelude::Robot::load(std::path::Path::new(&format!(
        "{}/../assets/robots/point_mass_3cable.toml",
        env!("CARGO_MANIFEST_DIR")
    )))
    .unwrap();
    let hold = Hold {
        x_m: nalgebra::Vector2::new(0.1, -0.1),
    };
    let cfg = RunConfig::with_sim(SimConfig {
        settle_s: 0.05,
        ..SimConfig::default()
    })
    .unwrap();
    let mut rec = MemoryRecorder::new();
    let r = simulate(&robot, &hold, &cfg, &mut rec).unwrap();
    assert_eq!(r.orientation_error_max_rad, None);
    assert!(rec.samples.iter().all(|s| s.orientation_rad.is_none()));
    let mut out = Vec::new();
    rec.write_csv(&mut out).unwrap();
    let text = String::from_utf8(out).unwrap();
    assert_eq!(text.lines().next().unwrap(), MemoryRecorder::csv_header(3, false));
    assert!(!text.contains("orientation"));
}

#[test]
fn mixed_payload_kinds_and_point_only_terms_are_refused() {
    let body = load("kntu_planar_4cable_vertical");
    let point = taut_sim::prelude::Robot::load(std::path::Path::new(&format!(
        "{}/../assets/robots/point_mass_4cable.toml",
        env!("CARGO_MANIFEST_DIR")
    )))
    .unwrap();
    let hold = Hold {
        x_m: nalgebra::Vector2::new(0.0, -0.1),
    };
    let cfg = RunConfig::default();
    let e = simulate_plant(&body, &point, &hold, &cfg, &mut NullRecorder).unwrap_err();
    assert!(e.to_string().contains("same kind of payload"), "{e}");
    for key in [
        "ki_per_s3",
        "delay_compensation_s",
        "stretch_damping_ns_per_m",
        "cascade_proportional_gain",
    ] {
        let mut t = RunTables::default();
        match key {
            "ki_per_s3" => {
                // a key of the computed-torque structure, the one a body's gains are set with
                t.controller.structure = ControlStructure::ComputedTorque;
                t.controller.ki_per_s3 = 10.0
            }
            "cascade_proportional_gain" => t.controller.cascade_proportional_gain = 1.0,
            "delay_compensation_s" => t.controller.delay_compensation_s = 0.001,
            _ => t.controller.stretch_damping_ns_per_m = 100.0,
        }
        let cfg = t.validate().unwrap();
        let e = simulate(&body, &hold, &cfg, &mut NullRecorder).unwrap_err();
        assert!(
            e.to_string().contains(&format!("controller.{key}")) && e.to_string().contains("rigid"),
            "{e}"
        );
    }
}

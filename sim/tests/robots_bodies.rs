//! The rigid-body robot files of `assets/robots/` in the simulator's feature matrix: they are the
//! robots the body tests (`body_world.rs`, `body_run.rs`, `body_tracking.rs`) simulate, so every
//! file of the library is simulated by one matrix or the other; the point controller's terms the
//! body law lacks (integral action, delay compensation, the stretch damper) and the arm's keys are
//! refused for each with the key named.

#[path = "body_common/mod.rs"]
mod body_common;
mod common;

use nalgebra::Vector2;
use taut_sim::prelude::*;
use taut_sim::Hold;

type Setter = fn(&mut RunTables);

fn body_files() -> Vec<String> {
    let dir = format!("{}/../assets/robots", env!("CARGO_MANIFEST_DIR"));
    let mut names: Vec<String> = std::fs::read_dir(&dir)
        .unwrap()
        .filter_map(|e| {
            let name = e.ok()?.file_name().into_string().ok()?;
            name.strip_suffix(".toml").map(str::to_string)
        })
        .filter(|n| common::load(n).body().is_some())
        .collect();
    names.sort();
    names
}

#[test]
fn every_body_file_is_a_body_test_robot_and_the_point_files_are_the_point_matrix() {
    let bodies = body_files();
    assert!(bodies.len() >= 3, "{bodies:?}");
    let tested: Vec<String> = body_common::robots()
        .iter()
        .map(|(n, _, _)| n.to_string())
        .collect();
    assert_eq!(bodies, tested);
    assert!(common::robots().iter().all(|(_, r)| r.body().is_none()));
}

#[test]
fn the_point_only_keys_are_refused_for_every_body_naming_the_key() {
    let why = "the rigid-body controller has no such term";
    let settings: [(&str, Setter, &str); 6] = [
        (
            "controller.ki_per_s3",
            |t| {
                // a key of the computed-torque structure, the one a body's gains are set with
                t.controller.structure = ControlStructure::ComputedTorque;
                t.controller.ki_per_s3 = 1.0
            },
            why,
        ),
        (
            "controller.cascade_proportional_gain",
            |t| t.controller.cascade_proportional_gain = 1.0,
            "controlled by computed torque in pose space",
        ),
        (
            "controller.delay_compensation_s",
            |t| t.controller.delay_compensation_s = 1e-3,
            why,
        ),
        (
            "controller.stretch_damping_ns_per_m",
            |t| t.controller.stretch_damping_ns_per_m = 10.0,
            why,
        ),
        (
            "sensors.link_noise_counts",
            |t| t.sensors.link_noise_counts = 0.5,
            "has no [arm]",
        ),
        (
            "sim.payload_joint",
            |t| t.sim.payload_joint = PayloadJoint::Folded,
            "has no [arm]",
        ),
    ];
    for (name, r, q0) in body_common::robots() {
        let hold = Hold {
            x_m: Vector2::new(q0.x, q0.y),
        };
        let mut ok = RunTables::default();
        ok.sim.settle_s = 0.01;
        let res = simulate(&r, &hold, &ok.validate().unwrap(), &mut NullRecorder);
        assert!(res.is_ok(), "{name}: the hold itself runs: {res:?}");
        for (key, set, says) in settings {
            let mut t = RunTables::default();
            t.sim.settle_s = 0.01;
            set(&mut t);
            let e = simulate(&r, &hold, &t.validate().unwrap(), &mut NullRecorder)
                .expect_err(key)
                .to_string();
            assert!(e.starts_with(key) && e.contains(says), "{name}: {key}: {e}");
        }
    }
}

//! The robot files of `assets/robots/` on a passive `[chain]` in the simulator's feature matrix.
//! The point matrix (`common::robots`) leaves them out: its closed forms (the static hang of a
//! free point, its free fall and small oscillations, the point controller's integral action, delay
//! compensation and stretch damper) are a free point payload's. Here, for every chain file:
//!
//! * what does not apply is an error naming the key and why: the point controller's terms
//!   the joint-space law lacks, and the arm's keys (folding, encoder fusion);
//! * what applies runs: holding the home pose on a plant 5 % heavier than the model with the
//!   drives' effects (actuation delay, current-loop lag, quantised and noisy motor and joint
//!   encoders), every cable taut, the chain held near its pose and, after the settle time, in the
//!   static balance `W(q) T = g(q)` of the plant's chain model (the recorded tensions and joint
//!   angles). Drive friction is not exercised: at a hold the drives stick and the chain never
//!   moves.

mod common;

use nalgebra::{DVector, Vector2};
use taut_robot::chain::ChainPayload;
use taut_sim::prelude::*;
use taut_sim::Hold;

type Setter = fn(&mut RunTables);

/// The chain files, sorted by name.
fn chain_files() -> Vec<(String, Robot)> {
    let dir = format!("{}/../assets/robots", env!("CARGO_MANIFEST_DIR"));
    let mut names: Vec<String> = std::fs::read_dir(&dir)
        .unwrap()
        .filter_map(|e| {
            let name = e.ok()?.file_name().into_string().ok()?;
            name.strip_suffix(".toml").map(str::to_string)
        })
        .collect();
    names.sort();
    names
        .into_iter()
        .map(|n| (n.clone(), common::load(&n)))
        .filter(|(_, r)| r.params.chain.is_some())
        .collect()
}

/// Poses tried in order for the hold: the first whose plain hold runs is the file's home.
const HOMES: [[f64; 2]; 3] = [[0.1, -0.1], [0.0, -0.1], [0.0, -0.2]];

fn tables() -> RunTables {
    let mut t = RunTables::default();
    t.sim.settle_s = 0.01;
    t
}

/// The hold of the first of [`HOMES`] that runs on `r`.
fn home(name: &str, r: &Robot) -> Hold {
    HOMES
        .iter()
        .map(|&[x, y]| Hold {
            x_m: Vector2::new(x, y),
        })
        .find(|h| simulate(r, h, &tables().validate().unwrap(), &mut NullRecorder).is_ok())
        .unwrap_or_else(|| panic!("{name}: no pose of HOMES holds; add one"))
}

#[test]
fn the_keys_without_meaning_for_a_chain_are_refused_naming_the_key_and_why() {
    let files = chain_files();
    assert!(!files.is_empty(), "no chain file in assets/robots");
    assert!(common::robots().iter().all(|(_, r)| r.params.chain.is_none()));
    let law = "the chain controller has no such term";
    let settings: [(&str, Setter, &str); 6] = [
        (
            "controller.ki_per_s3",
            |t| {
                t.controller.structure = ControlStructure::ComputedTorque;
                t.controller.ki_per_s3 = 1.0
            },
            law,
        ),
        (
            "controller.delay_compensation_s",
            |t| t.controller.delay_compensation_s = 1e-3,
            law,
        ),
        (
            "controller.stretch_damping_ns_per_m",
            |t| t.controller.stretch_damping_ns_per_m = 10.0,
            law,
        ),
        (
            "sim.payload_joint",
            |t| t.sim.payload_joint = PayloadJoint::Folded,
            "payload_joint says how the payload sits",
        ),
        (
            "controller.motor_encoder_fusion",
            |t| t.controller.motor_encoder_fusion = false,
            "does not fuse the motor encoders",
        ),
        (
            "controller.fusion_time_constant_s",
            |t| t.controller.fusion_time_constant_s = 0.1,
            "does not fuse the motor encoders",
        ),
    ];
    for (name, r) in files {
        let hold = home(&name, &r);
        for (key, set, says) in settings {
            let mut t = tables();
            set(&mut t);
            let e = simulate(&r, &hold, &t.validate().unwrap(), &mut NullRecorder)
                .expect_err(key)
                .to_string();
            assert!(e.starts_with(key) && e.contains(says), "{name}: {key}: {e}");
            if !key.starts_with("controller.ki")
                && !key.starts_with("controller.delay")
                && !key.starts_with("controller.stretch")
            {
                assert!(e.contains("passive [chain]"), "{name}: {key}: {e}");
            }
        }
    }
}

#[test]
fn every_drive_effect_runs_on_every_chain_holding_it_in_static_balance() {
    for (name, r) in chain_files() {
        let hold = home(&name, &r);
        // a plant 5 % heavier than the model: the chain must move to a new balance
        let mut plant = r.clone();
        plant.params.payload.mass_kg *= 1.05;
        if let Some(ChainPayload::Welded { body, .. } | ChainPayload::PivotBody(body)) =
            plant.params.chain.as_mut().map(|c| &mut c.payload)
        {
            body.mass_kg *= 1.05;
        }
        if let Some(ChainPayload::PivotPoint { mass_kg }) =
            plant.params.chain.as_mut().map(|c| &mut c.payload)
        {
            *mass_kg *= 1.05;
        }
        let mut t = tables();
        t.sim.settle_s = 0.5;
        t.sim.actuation_delay_ticks = 1;
        t.sim.torque_time_constant_s = 5e-4;
        t.sensors.quantise = Quantise::Edges;
        t.sensors.motor_noise_counts = 0.3;
        t.sensors.link_noise_counts = 0.3;
        let mut rec = MemoryRecorder::new();
        let res = simulate_plant(&plant, &r, &hold, &t.validate().unwrap(), &mut rec)
            .unwrap_or_else(|e| panic!("{name}: {e}"));
        // the hold ran its settle time at the control rate (1 kHz)
        assert!(rec.samples.len() > 400, "{name}: {} ticks", rec.samples.len());
        let moved = rec
            .samples
            .iter()
            .any(|s| s.joint_rad != rec.samples[0].joint_rad);
        assert!(moved, "{name}: the chain never moved");
        // the plant's static balance at the last tick, in the chain model of the plant's data:
        // the generalised forces of the recorded tensions against gravity's at the recorded
        // coordinates, relative to gravity's
        let chain = plant.chain().unwrap().unwrap();
        let s = rec.samples.last().unwrap();
        let q = DVector::from_column_slice(&s.joint_rad);
        let w = chain.structure_matrix(&q);
        let g = chain.gravity_terms(&q);
        let residual = (&w * DVector::from_column_slice(&s.tension_mean_n) - &g).norm() / g.norm();
        println!(
            "{name}, drive effects, hold: joint error max {:.3e} rad, tensions [{:.2?}, {:.2?}] N, \
             {} slack events; static balance off by {residual:.3e} of |g(q)|",
            res.joint_error_max_rad.unwrap(),
            res.tension_min_n,
            res.tension_max_n,
            res.slack_events.len()
        );
        assert!(res.slack_events.is_empty(), "{name}: {:?}", res.slack_events);
        assert!(res.joint_error_max_rad.unwrap() < 5e-3, "{name}: {res:?}");
        assert!(residual < 0.01, "{name}: static balance off by {residual}");
        assert!(
            rec.samples.iter().any(|s| s.drive_torque_nm != s.motor_torque_nm),
            "{name}: the lag shows"
        );
    }
}

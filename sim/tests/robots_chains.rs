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
//!   angles). Drive friction is not exercised there: at a hold the drives stick and the chain
//!   never moves;
//! * drive friction on a moving chain: the chain planner's quintic near the home (a line of
//!   0.1 m, a one-link chain's arc of 0.1 m on its circle), run on the frictionless plant, on a
//!   plant whose drives have `drive_coulomb_friction_nm` = 0.03 N m (the realistic files' level)
//!   and with the controller's `friction_compensation_nm` at that level: the friction costs
//!   joint tracking (measured 6.6 to 44 times the frictionless joint error), its feed-forward
//!   recovers most of it (53 to 77 % of the increase), and the dry friction's work over the
//!   run, `sum_i sum_k f_dry,i |d beta_i|` from the recorded friction torques and pulley angles,
//!   is the Coulomb level times the pulley travel the plan's geometry demands
//!   (`F sum_i TV(l_i) / r_i`, the total variation of each cable's length along the planned
//!   joint angles; measured within 1 %), and zero with the drives locked.

mod common;

use nalgebra::{DVector, Vector2};
use taut_planner::body_plan::BodyLimits;
use taut_planner::chain_plan::{plan_chain, ChainPlan, ChainTiming};
use taut_planner::path::{Arc, Line};
use taut_planner::path_spec::PathSpec;
use taut_planner::pose_path::{Orientation, PosePath};
use taut_robot::chain::{ChainPayload, RestOrientation};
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

/// The chain planner's quintic of about 0.1 m near the home of `r` at a constant orientation 0:
/// a line along X through the home, or, for one link (whose end moves on the circle of its
/// length about the base joint), the arc of that circle through the point nearest the home.
fn moving_plan(name: &str, r: &Robot) -> ChainPlan {
    let home = home(name, r).x_m;
    let c = r.params.chain.as_ref().unwrap();
    let spec = if c.links.len() == 1 {
        let o = Vector2::from(c.base_joint_m);
        let d = home - o;
        let radius = c.links[0].length_m;
        PathSpec::Arc(Arc {
            center_m: c.base_joint_m,
            radius_m: radius,
            start_angle_rad: d.y.atan2(d.x) - 0.05 / radius,
            sweep_rad: 0.1 / radius,
        })
    } else {
        PathSpec::Line(Line {
            start_m: [home.x - 0.05, home.y],
            end_m: [home.x + 0.05, home.y],
        })
    };
    let rho = c
        .payload
        .body()
        .map_or(1.0, |b| (b.inertia_kgm2 / b.mass_kg).sqrt());
    let path = PosePath::new(&spec, &Orientation::Constant { phi_rad: 0.0 }, rho).unwrap();
    let limits = BodyLimits {
        speed_limit: Some(0.2),
        acceleration_limit: None,
        grid_points: 100,
    };
    plan_chain(r, &path, ChainTiming::Quintic, &limits, 10).unwrap_or_else(|e| panic!("{name}: {e}"))
}

/// The plant `r` with every drive's Coulomb friction at `nm`.
fn with_friction(r: &Robot, nm: f64) -> Robot {
    let mut p = r.clone();
    for c in &mut p.params.cables {
        c.drive_coulomb_friction_nm = nm;
    }
    p
}

/// The dry friction's work over the recorded run, J: the recorded friction torque less its
/// viscous part, times each tick's pulley turn.
fn dry_friction_work(r: &Robot, rec: &MemoryRecorder) -> f64 {
    let mut work = 0.0;
    for w in rec.samples.windows(2) {
        let dt = w[1].time_s - w[0].time_s;
        for (i, c) in r.params.cables.iter().enumerate() {
            let turn = w[1].pulley_angle_rad[i] - w[0].pulley_angle_rad[i];
            let dry = w[1].friction_torque_nm[i] - c.pulley_damping_nms * turn / dt;
            work += dry * turn;
        }
    }
    work
}

#[test]
fn drive_friction_on_a_moving_chain_costs_tracking_its_feed_forward_recovers_it_and_it_dissipates_its_level_times_the_travel(
) {
    const F: f64 = 0.03;
    for (name, r) in chain_files() {
        let plan = moving_plan(&name, &r);
        let run = |plant_nm: f64, fed_nm: f64| {
            let mut t = tables();
            t.sim.settle_s = 0.2;
            t.controller.friction_compensation_nm = fed_nm;
            let mut rec = MemoryRecorder::new();
            let res = simulate_plant(
                &with_friction(&r, plant_nm),
                &r,
                &plan,
                &t.validate().unwrap(),
                &mut rec,
            )
            .unwrap_or_else(|e| panic!("{name}: {e}"));
            assert!(
                res.slack_events.is_empty(),
                "{name}: slack at {plant_nm} N m, fed {fed_nm}"
            );
            (res.joint_error_max_rad.unwrap(), rec)
        };
        let (clean, rec0) = run(0.0, 0.0);
        let (rough, rec) = run(F, 0.0);
        let (fed, _) = run(F, F);
        // the pulley travel the plan's geometry demands: each cable's length along the planned
        // joint angles (the chain model's lengths), its total variation over the drive's radius
        let chain = r.chain().unwrap().unwrap();
        let lengths: Vec<Vec<f64>> = rec
            .samples
            .iter()
            .map(|s| chain.cable_lengths(&DVector::from_column_slice(&s.planned_joint_rad)))
            .collect();
        let travel: f64 = r
            .params
            .cables
            .iter()
            .enumerate()
            .map(|(i, c)| {
                lengths.windows(2).map(|w| (w[1][i] - w[0][i]).abs()).sum::<f64>() / c.pulley_radius_m
            })
            .sum();
        let (work, work0) = (dry_friction_work(&r, &rec), dry_friction_work(&r, &rec0));
        println!(
            "{name}: {:.3} s quintic; joint error max {clean:.3e} rad frictionless, {rough:.3e} rad with {F} N m \
             ({:.1} x), {fed:.3e} rad fed forward ({:.0} % of the increase recovered); dry friction work \
             {work:.4e} J against F x travel {:.4e} J ({travel:.3} rad of pulley travel; frictionless {work0:.1e} J)",
            plan.duration_s,
            rough / clean,
            100.0 * (rough - fed) / (rough - clean),
            F * travel
        );
        // 0.03 N m is 0.78 N of cable tension on a 38 mm pulley, unmodelled: the error grows
        // well beyond the frictionless run's (encoder quantisation, the cables' stretch)
        assert!(
            rough > 3.0 * clean,
            "{name}: {rough} rad with friction, {clean} rad without"
        );
        // the feed-forward of the true level cancels the slipping friction; what remains is
        // at the pulleys' starts and reversals, where the commanded speed's sign is not the
        // pulley's (measured: 53 to 77 % of the increase recovered): at least 40 %
        assert!(
            rough - fed > 0.4 * (rough - clean),
            "{name}: fed {fed} rad, rough {rough} rad"
        );
        // dissipation: positive, the level times the travel (the pulleys turn with the cables;
        // the cables' stretch, a few newtons over 1e5 N/m, and the controller's corrections add
        // little: measured within 1 %), nothing without friction
        assert!(work > 0.0, "{name}: {work} J");
        assert!(
            (work - F * travel).abs() < 0.03 * F * travel,
            "{name}: {work} J against {} J",
            F * travel
        );
        assert!(work0.abs() < 1e-3 * F * travel, "{name}: frictionless {work0} J");
        // with the drives locked the pulleys never turn: no work, whatever the friction
        let cfg = RunConfig::with_sim(SimConfig::default()).unwrap();
        let mut w = World::new(&with_friction(&r, F), &cfg, true).unwrap();
        let q0 = chain.ik(
            home(&name, &r).x_m,
            (chain.rest_orientation() == RestOrientation::Given).then_some(0.0),
        );
        w.start_chain_at_rest(q0.unwrap().as_slice()).unwrap();
        w.set_drives_locked(true);
        let beta0 = w.state().pulley_angle_rad.clone();
        for _ in 0..2000 {
            w.step(&vec![0.5; r.cable_count()]);
        }
        assert_eq!(w.state().pulley_angle_rad, beta0, "{name}: a locked drive turned");
    }
}

//! The direct step (`Stepper::Direct`: the multibodies and the free payload body stepped by the
//! world) against rapier's full `PhysicsPipeline::step` (`Stepper::Pipeline`), the second
//! formulation of the same arithmetic: two worlds driven identically must agree bit for bit in
//! every state variable, every step, for every robot file, pulley layout, payload joint (with an
//! arm) and substep count, across payload, joint and pulley states set mid-run.

mod common;

use taut_sim::prelude::*;
use taut_sim::world::Stepper;

fn world(robot: &Robot, sim: &SimConfig, stepper: Stepper) -> World {
    let mut w = World::new(robot, &RunConfig::with_sim(sim.clone()).unwrap(), true).unwrap();
    assert_eq!(w.set_stepper(stepper), stepper);
    w
}

/// Every quantity the world reports, printed exactly (`{:?}` of an `f64` round-trips its bits).
fn snapshot(w: &World) -> String {
    format!(
        "{:?} {:?} {:?} {:?} {:?} {:?} {:?} {:?}",
        w.state(),
        w.body_energy_j(),
        w.energy_j(),
        w.disk_position_m(),
        w.link_body_angles_rad(),
        w.pulley_body_angles_rad(),
        w.last_cables(),
        w.last_friction_nm()
    )
}

/// A start point of each robot (inside every file's static equilibrium workspace).
fn start(robot: &Robot) -> Vector2<f64> {
    if robot.arm().is_some() {
        Vector2::new(0.15, -0.25)
    } else {
        Vector2::new(0.1, -0.15)
    }
}

#[test]
fn direct_step_is_bit_identical_to_the_pipeline() {
    for (name, robot) in common::robots() {
        let m = robot.cable_count();
        let joints: &[PayloadJoint] = if robot.arm().is_some() {
            &[PayloadJoint::Free, PayloadJoint::Folded]
        } else {
            &[PayloadJoint::Free]
        };
        for layout in [PulleyLayout::Locked, PulleyLayout::Separate, PulleyLayout::Shared] {
            for &payload_joint in joints {
                for substeps in [1, 3] {
                    let sim = SimConfig {
                        pulley_layout: layout,
                        payload_joint,
                        substeps,
                        ..SimConfig::default()
                    };
                    let mut a = world(&robot, &sim, Stepper::Direct);
                    let mut b = world(&robot, &sim, Stepper::Pipeline);
                    let x0 = start(&robot);
                    let hold = a.start_at_rest(x0).unwrap();
                    assert_eq!(b.start_at_rest(x0).unwrap(), hold);
                    let what = format!("{name} {layout:?} {payload_joint:?} substeps {substeps}");
                    let mut u = vec![0.0; m];
                    for k in 0..3000 {
                        // a torque pattern that swings the payload through fast motions and slack
                        let t = k as f64 * 1e-4;
                        for (i, ui) in u.iter_mut().enumerate() {
                            let (f, p) = (40.0 - 15.0 * i as f64, i as f64);
                            *ui = hold[i] * (1.0 + 0.8 * (f * t + p).sin());
                        }
                        if k == 1500 {
                            // states set between steps: the direct step skips the pipeline's
                            // pre-step forward kinematics, which must not matter
                            match a.state().arm {
                                Some(arm) => {
                                    let s = ArmState {
                                        phi1d_radps: 1.5,
                                        phi2rd_radps: -2.0,
                                        ..arm
                                    };
                                    a.set_arm_state(s).unwrap();
                                    b.set_arm_state(s).unwrap();
                                }
                                None => {
                                    let x = a.state().x_m;
                                    a.set_payload(x, Vector2::new(0.3, -0.2)).unwrap();
                                    b.set_payload(x, Vector2::new(0.3, -0.2)).unwrap();
                                }
                            }
                            let beta = a.state().pulley_angle_rad.clone();
                            let rates: Vec<f64> = (0..m).map(|i| 3.0 - 7.0 * (i % 2) as f64).collect();
                            a.set_pulleys(&beta, &rates);
                            b.set_pulleys(&beta, &rates);
                        }
                        a.step(&u);
                        b.step(&u);
                        assert_eq!(snapshot(&a), snapshot(&b), "{what}, step {k}");
                    }
                    // the payload moved (the comparison is not between two resting worlds)
                    let s = a.state();
                    assert!(s.xd_mps.norm() > 1e-4, "{what}: {s:?}");
                    assert!((s.x_m - x0).norm() > 1e-4, "{what}: {s:?}");
                }
            }
        }
    }
}

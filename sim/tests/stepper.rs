//! The direct multibody step (`Stepper::Direct`) against rapier's full `PhysicsPipeline::step`
//! (`Stepper::Pipeline`), the second formulation of the same arithmetic: two worlds driven
//! identically must agree bit for bit in every state variable, every step, for every pulley
//! layout, payload joint and substep count, across joint and pulley states set mid-run.

mod common;

use taut_sim::prelude::*;
use taut_sim::world::Stepper;

fn world(sim: &SimConfig, stepper: Stepper) -> World {
    let robot = common::robot();
    let mut w = World::new(&robot, &RunConfig::with_sim(sim.clone()).unwrap(), true).unwrap();
    assert_eq!(w.set_stepper(stepper), stepper);
    w
}

/// Every quantity the world reports, printed exactly (`{:?}` of an `f64` round-trips its bits).
fn snapshot(w: &World) -> String {
    format!(
        "{:?} {:?} {:?} {:?} {:?}",
        w.state(),
        w.arm_energy_j(),
        w.disk_position_m(),
        w.link_body_angles_rad(),
        w.last_cables()
    )
}

#[test]
fn direct_step_is_bit_identical_to_the_pipeline() {
    let x0 = Vector2::new(0.15, -0.25);
    for layout in [PulleyLayout::Locked, PulleyLayout::Separate, PulleyLayout::Shared] {
        for payload_joint in [PayloadJoint::Free, PayloadJoint::Folded] {
            for substeps in [1, 3] {
                let sim = SimConfig {
                    pulley_layout: layout,
                    payload_joint,
                    substeps,
                    ..SimConfig::default()
                };
                let mut a = world(&sim, Stepper::Direct);
                let mut b = world(&sim, Stepper::Pipeline);
                let hold = a.start_at_rest(x0).unwrap();
                assert_eq!(b.start_at_rest(x0).unwrap(), hold);
                let what = format!("{layout:?} {payload_joint:?} substeps {substeps}");
                for k in 0..3000 {
                    // a torque pattern that swings the arm through fast motions and slack
                    let t = k as f64 * 1e-4;
                    let u = [
                        hold[0] * (1.0 + 0.8 * (40.0 * t).sin()),
                        hold[1] * (1.0 - 0.8 * (25.0 * t).cos()),
                    ];
                    if k == 1500 {
                        // states set between steps: the direct step skips the pipeline's
                        // pre-step forward kinematics, which must not matter
                        let s = ArmState {
                            phi1d_radps: 1.5,
                            phi2rd_radps: -2.0,
                            ..a.state().arm
                        };
                        a.set_arm_state(s);
                        b.set_arm_state(s);
                        let beta = a.state().pulley_angle_rad;
                        a.set_pulleys(beta, [3.0, -4.0]);
                        b.set_pulleys(beta, [3.0, -4.0]);
                    }
                    a.step(u);
                    b.step(u);
                    assert_eq!(snapshot(&a), snapshot(&b), "{what}, step {k}");
                }
                // the arm moved (the comparison is not between two resting worlds)
                let s = a.state().arm;
                assert!(s.phi1d_radps.abs() + s.phi2rd_radps.abs() > 1e-3, "{what}: {s:?}");
            }
        }
    }
}

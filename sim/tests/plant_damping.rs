//! Cable damping: Dyneema's loss factor suggests ~10 N s/m, not the 150 N s/m of the robot file.
//! The plant's cables are damped less than the controller's model says (the controller keeps the
//! robot file). At 0.1x (15 N s/m) the computed-torque structure goes unstable: the motor-encoder
//! fusion feeds the lightly damped drive-cable mode (80-100 Hz) into the TCP estimate, and the
//! outer loop's `M K_P`, `M K_D` send it back into the motors. The default cascaded structure
//! (planned tensions fed forward, the pulley targets moved by the integrated payload error) has
//! only the collocated drive loop at those frequencies and holds T1 with the default settings.

mod common;

use taut_sim::prelude::*;
use taut_sim::ControlStructure;

fn t1_at(damping_ns_per_m: f64, structure: ControlStructure) -> RunResult {
    let model = common::robot();
    let mut plant = model.clone();
    for c in &mut plant.params.cables {
        c.damping_ns_per_m = damping_ns_per_m;
    }
    let plan = common::t1(&model);
    let mut t = RunTables::default();
    t.controller.structure = structure;
    let r = simulate_plant(&plant, &model, &plan, &t.validate().unwrap(), &mut NullRecorder).unwrap();
    println!(
        "T1, plant damping {damping_ns_per_m} N s/m, {structure:?}: error max {:.4} mm, \
         tension min {:.3?} max {:.2?} N, {} slack events",
        r.tracking_error_max_m * 1e3,
        r.tension_min_n,
        r.tension_max_n,
        r.slack_events.len(),
    );
    r
}

#[test]
fn the_default_controller_holds_t1_at_a_tenth_of_the_cable_damping_and_computed_torque_does_not() {
    for damping in [15.0, 7.5] {
        let r = t1_at(damping, ControlStructure::default());
        assert!(r.slack_events.is_empty(), "{damping}: {:?}", r.slack_events);
        // measured 0.046 / 0.057 mm at 7.5 / 15 N s/m without delay (docs/results.md)
        assert!(
            r.tracking_error_max_m < 1e-4,
            "{damping}: {} m",
            r.tracking_error_max_m
        );
        for i in 0..2 {
            assert!(r.tension_min_n[i] > 0.5 && r.tension_max_n[i] < 40.0, "{damping}");
        }
        assert_eq!(r.saturated_ticks, 0);
    }
    // the finding this answers: computed torque at 0.1x does not stay bounded (measured: 220 mm,
    // 35 slack events, 1017 N)
    let r = t1_at(15.0, ControlStructure::ComputedTorque);
    assert!(!r.slack_events.is_empty() && r.tracking_error_max_m > 1e-2);
}

//! Cable damping: Dyneema's loss factor suggests ~10 N s/m, not the 150 N s/m of the
//! robot file. At 0.1x (15 N s/m) the default loop goes unstable: the motor-encoder fusion feeds
//! the lightly damped drive-cable mode (80-100 Hz) into the TCP estimate, and a TCP observer of
//! 150 rad/s passes it on to the outer loop. A TCP observer bandwidth of 50 rad/s (fusion still on)
//! keeps T1 bounded and tracking, with no slack and the tensions inside [0, 200] N.

mod common;

use taut_sim::prelude::*;

fn t1_at(damping_scale: f64, observer_bandwidth_rad_per_s: f64) -> RunResult {
    let robot = common::robot();
    let plan = common::t1(&robot);
    let mut t = RunTables::default();
    t.sim.cable_damping_scale = damping_scale;
    t.controller.observer_bandwidth_rad_per_s = observer_bandwidth_rad_per_s;
    assert!(t.controller.motor_encoder_fusion);
    let r = simulate(&robot, &plan, &t.validate().unwrap(), &mut NullRecorder).unwrap();
    println!(
        "T1, damping {damping_scale}x, observer {observer_bandwidth_rad_per_s} rad/s: error max {:.4} mm, \
         tensions [{:.3}, {:.2}] / [{:.3}, {:.2}] N, {} slack events, torque max {:.2?} N m",
        r.tracking_error_max_m * 1e3,
        r.tension_min_n[0],
        r.tension_max_n[0],
        r.tension_min_n[1],
        r.tension_max_n[1],
        r.slack_events.len(),
        r.torque_max_nm
    );
    r
}

#[test]
fn t1_at_a_tenth_of_the_cable_damping_stays_bounded_with_a_slower_tcp_observer() {
    for scale in [0.1, 0.05] {
        let r = t1_at(scale, 50.0);
        assert!(r.slack_events.is_empty(), "{scale}: {:?}", r.slack_events);
        assert!(
            r.tracking_error_max_m < 1e-4,
            "{scale}: {} m",
            r.tracking_error_max_m
        );
        for i in 0..2 {
            assert!(r.tension_min_n[i] > 0.0 && r.tension_max_n[i] < 200.0);
        }
        assert_eq!(r.saturated_ticks, 0);
    }
    // the finding this answers: the default observer at 0.1x does not stay bounded
    let r = t1_at(0.1, 150.0);
    assert!(!r.slack_events.is_empty() && r.tracking_error_max_m > 1e-2);
}

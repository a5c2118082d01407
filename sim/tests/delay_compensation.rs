//! Delay compensation in the controller (`controller.delay_compensation_s`): a loop whose torque
//! acts `n` ticks late, with the law evaluated for `t_k + n T` and the observers fed the command
//! that acts now, tracks as the loop without delay does; without compensation the error grows
//! with the delay. The reference of the check is the undelayed loop itself (a second run), not
//! a number of this code.

mod common;

use taut_sim::prelude::*;

/// Max tracking error of T1 (ideal plant, ideal encoders) with `delay_ticks` of actuation delay and
/// `lead_s` of compensation.
fn t1_error_m(delay_ticks: usize, lead_s: f64) -> f64 {
    let robot = common::robot();
    let plan = common::t1(&robot);
    let mut t = common::computed_torque();
    t.sim.actuation_delay_ticks = delay_ticks;
    t.controller.delay_compensation_s = lead_s;
    let cfg = t.validate().unwrap();
    let r = simulate(&robot, &plan, &cfg, &mut NullRecorder).unwrap();
    assert!(r.slack_events.is_empty(), "delay {delay_ticks}, lead {lead_s}");
    r.tracking_error_max_m
}

#[test]
fn a_compensated_delay_tracks_as_no_delay_and_an_uncompensated_one_does_not() {
    let none = t1_error_m(0, 0.0);
    let tick_s = 1e-3; // control_rate_hz = 1000 by default
    for n in 1..=3 {
        let late = t1_error_m(n, 0.0);
        let compensated = t1_error_m(n, n as f64 * tick_s);
        // uncompensated: the feed-forward lags by n ticks and the observer expects the wrong
        // acceleration, so the error grows with n (measured 1.6x, 2.7x, 3.7x)
        assert!(late > (1.0 + 0.4 * n as f64) * none, "n {n}: {late} vs {none}");
        // compensated: within 10 % of the undelayed loop (measured within 3 %)
        assert!(
            (compensated - none).abs() < 0.1 * none,
            "n {n}: {compensated} vs {none}"
        );
    }
}

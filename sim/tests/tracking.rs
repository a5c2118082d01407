//! Test 4: the paper's experiments T1 and T2 with the default controller: tracking within tens of
//! micrometres (true TCP) and within the link encoders' quantisation (encoder TCP), no slack, and
//! the tensions inside the plan's bounds [0, 200] N.

mod common;

use taut_sim::prelude::*;

fn check(name: &str, plan: &taut_planner::Plan) {
    let robot = common::robot();
    let cfg = RunConfig::default();
    let r = simulate(&robot, plan, &cfg, &mut NullRecorder).unwrap();
    println!(
        "{name}: tf {:.4} s; true TCP error max {:.1} um, rms {:.1} um; encoder TCP error max {:.1} um, rms {:.1} um; \
         tensions [{:.2}, {:.2}] and [{:.2}, {:.2}] N; plan [{:.2}, {:.2}] and [{:.2}, {:.2}] N; torque max {:.3?} N m; \
         {} slack events; {:.1}x real time",
        plan.tf_s,
        r.tracking_error_max_m * 1e6,
        r.tracking_error_rms_m * 1e6,
        r.encoder_tracking_error_max_m * 1e6,
        r.encoder_tracking_error_rms_m * 1e6,
        r.tension_min_n[0],
        r.tension_max_n[0],
        r.tension_min_n[1],
        r.tension_max_n[1],
        plan.verification.tension_min_n[0],
        plan.verification.tension_max_n[0],
        plan.verification.tension_min_n[1],
        plan.verification.tension_max_n[1],
        r.torque_max_nm,
        r.slack_events.len(),
        r.real_time_factor
    );
    assert!(r.slack_events.is_empty(), "{:?}", r.slack_events);
    assert!(
        r.tracking_error_max_m < 1e-4,
        "true max error {} m",
        r.tracking_error_max_m
    );
    assert!(
        r.tracking_error_rms_m < 4e-5,
        "true rms error {} m",
        r.tracking_error_rms_m
    );
    assert!(
        r.encoder_tracking_error_max_m < 4e-4,
        "encoder max error {} m",
        r.encoder_tracking_error_max_m
    );
    for i in 0..2 {
        assert!(r.tension_min_n[i] > 0.0 && r.tension_max_n[i] < 200.0);
        // and close to the plan's own extremes (within 3 N: the held torque's ripple and the
        // controller's reaction to encoder quantisation)
        assert!((r.tension_min_n[i] - plan.verification.tension_min_n[i]).abs() < 3.0);
        assert!((r.tension_max_n[i] - plan.verification.tension_max_n[i]).abs() < 3.0);
    }
    assert_eq!(r.saturated_ticks, 0);
    assert!(r.final_error_m < 5e-5, "final error {} m", r.final_error_m);
}

#[test]
fn t1_line_tracks() {
    let robot = common::robot();
    check("T1", &common::t1(&robot));
}

#[test]
fn t2_circle_tracks() {
    let robot = common::robot();
    check("T2", &common::t2(&robot));
}

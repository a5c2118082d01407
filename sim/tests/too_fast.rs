//! Test 5: T1 run 25% faster than its minimum time (`time_scale = 0.8`, accepted with
//! `allow_violation`) needs a negative tension in cable 2 near the end of the upward line. The
//! simulation, which knows nothing of the plan's verification, shows cable 2 going slack there.

mod common;

use taut_planner::prelude::*;
use taut_sim::prelude::*;

#[test]
fn too_fast_t1_slackens_cable_2_where_the_model_predicts() {
    let robot = common::robot();
    let settings = PlannerSettings {
        time_scale: 0.8,
        allow_violation: true,
        ..PlannerSettings::default()
    };
    let plan = plan(&robot, &common::t1_request(settings)).unwrap();
    let v = &plan.verification;
    assert!(v.tension_min_n[1] < 0.0, "the model predicts slack on cable 2");
    assert!(v.tension_min_n[0] > 0.0, "and not on cable 1");
    // the interval where the plan's cable-2 tension is negative, by a dense scan of the model
    let n = 20_000;
    let (mut first, mut last) = (f64::NAN, f64::NAN);
    for k in 0..=n {
        let t = plan.tf_s * k as f64 / n as f64;
        if common::plan_tension(&robot, &plan, t)[1] < 0.0 {
            if first.is_nan() {
                first = t;
            }
            last = t;
        }
    }
    let r = simulate(&robot, &plan, &RunConfig::default(), &mut NullRecorder).unwrap();
    println!(
        "too fast T1 (tf {:.4} s): plan tension 2 < 0 on [{first:.4}, {last:.4}] s, min {:.2} N at {:.4} s; \
         simulated slack events {:?}; true TCP error max {:.2} mm",
        plan.tf_s,
        v.tension_min_n[1],
        v.time_of_min_s[1],
        r.slack_events,
        r.tracking_error_max_m * 1e3
    );
    let first_event = r.slack_events.first().expect("a slack event");
    assert_eq!(first_event.cable, 2, "the first cable to go slack is cable 2");
    assert!(
        first_event.start_s > first - 0.05 && first_event.start_s < last,
        "slack starts at {} s, the plan's tension is negative on [{first}, {last}] s",
        first_event.start_s
    );
    // it lasts a good part of the predicted interval
    let slack_2: f64 = r
        .slack_events
        .iter()
        .filter(|e| e.cable == 2)
        .map(|e| e.duration_s)
        .sum();
    assert!(
        slack_2 > 0.5 * (last - first),
        "cable 2 slack for {slack_2} s in total"
    );
    // a slack cable carries no tension
    assert_eq!(r.tension_min_n[1], 0.0);
}

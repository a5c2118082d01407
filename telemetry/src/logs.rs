//! The lines of the text logs: the legend at `t = 0`, every slack start and end, and the run
//! summary with every cable's tension extremes.

use crate::styles::cable_note;
use taut_planner::path::Path as _;
use taut_planner::Plan;
use taut_robot::Robot;
use taut_sim::{RunResult, SimEvent};

/// The values joined by `" / "`, two decimals each.
fn list(v: &[f64]) -> String {
    v.iter()
        .map(|x| format!("{x:.2}"))
        .collect::<Vec<_>>()
        .join(" / ")
}

/// The legend at `t = 0`: the plan and what the scene's colours mean.
pub(crate) fn legend(scenario_name: &str, plan: &Plan) -> String {
    let b = plan.request.bounds;
    format!(
        "{scenario_name}: plan tf = {:.4} s (minimum {:.4} s), path {:.4} {} ({:.4} m). Scene: cables \
         cyan at {:.0} N to red at {:.0} N, grey dashed when slack; magenta dot = planned TCP; \
         yellow = TCP trace; green = static equilibrium workspace.",
        plan.tf_s,
        plan.tf_min_s,
        plan.length,
        plan.request.path.unit(),
        plan.length_m,
        b.min_n(),
        b.max_n()
    )
}

/// `"cable I (NAME)"` of a 1-based cable number.
fn cable(robot: &Robot, cable: usize) -> String {
    let note = match cable.checked_sub(1) {
        Some(i) if i < robot.cable_count() => cable_note(robot, i),
        _ => String::new(),
    };
    format!("cable {cable}{note}")
}

/// The time and text of a slack event.
pub(crate) fn slack(robot: &Robot, e: &SimEvent) -> (f64, String) {
    match *e {
        SimEvent::SlackStart { cable: c, time_s } => (time_s, format!("{} went slack", cable(robot, c))),
        SimEvent::SlackEnd(ev) => (
            ev.start_s + ev.duration_s,
            format!(
                "{} slack ended: {:.2} ms from {:.4} s",
                cable(robot, ev.cable),
                1e3 * ev.duration_s,
                ev.start_s
            ),
        ),
    }
}

/// The run summary at its end: errors, every cable's tension extremes, slack, saturation, and for
/// a redundant robot the ticks without tensions in the bounds.
pub(crate) fn summary(robot: &Robot, r: &RunResult) -> String {
    let distribution = if robot.is_redundant() {
        format!(
            "; {} tick(s) without tensions in the bounds",
            r.distribution_failed_ticks
        )
    } else {
        String::new()
    };
    format!(
        "run finished at {:.4} s: tracking error max {:.3} mm (encoders {:.3} mm), RMS {:.3} mm; \
         tension min {} N, max {} N; {} slack interval(s); {} saturated tick(s){distribution}; \
         {:.2}x real time",
        r.sim_time_s,
        1e3 * r.tracking_error_max_m,
        1e3 * r.encoder_tracking_error_max_m,
        1e3 * r.tracking_error_rms_m,
        list(&r.tension_min_n),
        list(&r.tension_max_n),
        r.slack_events.len(),
        r.saturated_ticks,
        r.real_time_factor
    )
}

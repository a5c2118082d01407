//! The text log of a planar recording: the legend, the slack events and the run summary.

use super::*;

pub(super) fn list(v: &[f64]) -> String {
    v.iter()
        .map(|x| format!("{x:.2}"))
        .collect::<Vec<_>>()
        .join(" / ")
}

/// The legend at `t = 0`, the slack starts and ends, and the run summary at its end.
pub(super) fn logs<P: Path>(
    rec: &RecordingStream,
    scenario_name: &str,
    robot: &PlanarRobot,
    plan: &PlanarPlan<P>,
    r: &PlanarRunResult,
) -> Result<(), TelemetryError> {
    let b = robot.params.limits;
    let m = robot.cable_count();
    let mut run = LogColumns::default();
    run.push(
        0.0,
        TextLogLevel::INFO,
        format!(
            "{scenario_name}: point mass on {m} cables, plan tf = {:.4} s, path {:.4} {} ({:.4} m). Scene: \
             cables cyan at {:.0} N to red at {:.0} N, grey dashed when slack; magenta dot = planned \
             payload; yellow = payload trace; green = wrench-feasible static workspace (dark red: only \
             with a tension above {:.0} N).",
            plan.tf_s,
            plan.path.length(),
            plan.path.unit(),
            plan.path.arc_length_m(),
            b.min_n(),
            b.max_n(),
            b.max_n()
        ),
    );
    let level = if r.slack_events.is_empty() {
        TextLogLevel::INFO
    } else {
        TextLogLevel::WARN
    };
    run.push(
        r.sim_time_s,
        level,
        format!(
            "run finished at {:.4} s: tracking error max {:.3} mm, RMS {:.3} mm, final {:.3} mm; tension \
             min {} N, max {} N; {} slack interval(s); {} saturated tick(s); {} tick(s) without \
             tensions in the bounds",
            r.sim_time_s,
            1e3 * r.tracking_error_max_m,
            1e3 * r.tracking_error_rms_m,
            1e3 * r.final_error_m,
            list(&r.tension_min_n),
            list(&r.tension_max_n),
            r.slack_events.len(),
            r.saturated_ticks,
            r.distribution_failed_ticks
        ),
    );
    // slack lines in time order (the events are sorted by start; ends interleave)
    let mut slack: Vec<(f64, String)> = Vec::new();
    for ev in &r.slack_events {
        slack.push((ev.start_s, format!("cable {} went slack", ev.cable)));
        slack.push((
            ev.start_s + ev.duration_s,
            format!(
                "cable {} slack ended: {:.2} ms from {:.4} s",
                ev.cable,
                1e3 * ev.duration_s,
                ev.start_s
            ),
        ));
    }
    slack.sort_by(|a, b| a.0.total_cmp(&b.0));
    let mut slack_log = LogColumns::default();
    for (t, text) in slack {
        slack_log.push(t, TextLogLevel::WARN, text);
    }
    slack_log.send(rec, LOG_SLACK)?;
    run.send(rec, LOG_RUN)
}

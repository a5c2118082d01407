//! A rigid body's recording: the vertical KNTU platform's smooth line run through the recorder.
//! Every row of the body's outline has the robot file's outline at the pose of the run's tick
//! at that time, `x + R(phi) v_k` (the outline read from the robot file's TOML text and turned
//! by a rotation written here), the attachments' and the axis' rows are there, the orientation
//! series has one row per tick, and the point payload's workspace map and envelopes are absent.

mod common;

use common::{count, scratch_dir};
use std::path::PathBuf;
use taut_planner::body_plan::{gyration_radius_m, plan_body, BodyLimits, BodyTiming};
use taut_planner::path::Line;
use taut_planner::path_spec::PathSpec;
use taut_planner::pose_path::{Orientation, PosePath};
use taut_robot::Robot;
use taut_sim::prelude::*;
use taut_telemetry::prelude::*;
use taut_telemetry::{layout, read_strips};

/// Keeps the true pose of every tick.
struct Poses<'a> {
    inner: &'a mut RerunRecorder,
    poses: Vec<(f64, [f64; 3])>,
}

impl Recorder for Poses<'_> {
    fn tick(&mut self, s: &TickSample) {
        self.poses
            .push((s.time_s, [s.true_x_m.x, s.true_x_m.y, s.orientation_rad.unwrap()]));
        self.inner.tick(s);
    }
    fn event(&mut self, e: &SimEvent) {
        self.inner.event(e);
    }
    fn finish(&mut self, r: &RunResult) {
        self.inner.finish(r);
    }
}

#[test]
fn a_body_recording_draws_the_outline_at_the_pose() {
    let file =
        PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../assets/robots/kntu_planar_4cable_vertical.toml");
    let robot = Robot::load(&file).unwrap();
    let rho = gyration_radius_m(&robot.body().unwrap());
    let path = PosePath::new(
        &PathSpec::Line(Line {
            start_m: [-0.2, -0.2],
            end_m: [0.2, 0.1],
        }),
        &Orientation::Linear {
            start_rad: -0.15,
            end_rad: 0.2,
        },
        rho,
    )
    .unwrap();
    let limits = BodyLimits {
        speed_limit: None,
        acceleration_limit: None,
        grid_points: 200,
    };
    let mut planning = robot.clone();
    planning.params.limits = taut_robot::TensionBounds::new(5.0, 50.0).unwrap();
    let plan = plan_body(&planning, &path, BodyTiming::Smooth, &limits, 10).unwrap();
    let dir = scratch_dir("body");
    let out = dir.join("body.rrd");
    let mut rec = RerunRecorder::new_body(Sink::File(out.clone()), "body line", &robot, &plan).unwrap();
    let mut poses = Poses {
        inner: &mut rec,
        poses: Vec::new(),
    };
    let r = simulate(&robot, &plan, &RunConfig::default(), &mut poses).unwrap();
    let poses = poses.poses;
    assert!(r.slack_events.is_empty());
    rec.finish_recording().unwrap();

    // the outline from the robot file's text, not from taut_robot
    let text: toml::Value = toml::from_str(&std::fs::read_to_string(&file).unwrap()).unwrap();
    let outline: Vec<[f64; 2]> = text["payload"]["outline_body_m"]
        .as_array()
        .unwrap()
        .iter()
        .map(|v| {
            let p = v.as_array().unwrap();
            [p[0].as_float().unwrap(), p[1].as_float().unwrap()]
        })
        .collect();
    let rows = read_strips(&out, layout::BODY_OUTLINE).unwrap();
    let counts = read_back(&out).unwrap();
    let (_, scene_rows) = rec_counts(&counts);
    assert_eq!(rows.len(), scene_rows);
    assert!(rows.len() > 20, "{} rows", rows.len());
    let mut worst = 0.0f64;
    for (t, strips) in &rows {
        let (_, [x, y, phi]) = poses
            .iter()
            .min_by(|a, b| (a.0 - t).abs().total_cmp(&(b.0 - t).abs()))
            .copied()
            .unwrap();
        assert_eq!(strips.len(), 1);
        let strip = &strips[0];
        // closed: the first vertex again at the end
        assert_eq!(strip.len(), outline.len() + 1);
        assert_eq!(strip[0], strip[outline.len()]);
        let (c, s) = (phi.cos(), phi.sin());
        for (v, b) in strip.iter().zip(&outline) {
            let w = [x + c * b[0] - s * b[1], y + s * b[0] + c * b[1]];
            worst = worst
                .max((v[0] as f64 - w[0]).abs())
                .max((v[1] as f64 - w[1]).abs());
        }
    }
    println!(
        "{} outline rows, worst vertex error {worst:.2e} m (f32)",
        rows.len()
    );
    assert!(worst < 1e-6, "vertex off by {worst} m");
    // the orientation turns over the run (the check above is not at one angle)
    let phis: Vec<f64> = poses.iter().map(|p| p.1[2]).collect();
    assert!(
        phis.iter().cloned().fold(f64::MIN, f64::max) - phis.iter().cloned().fold(f64::MAX, f64::min) > 0.3
    );
    let ticks = r.control_ticks as usize + 1;
    for e in [layout::ORIENTATION, layout::ORIENTATION_ERROR] {
        assert_eq!(count(&counts, e), ticks + 1, "{e}");
    }
    for e in [layout::BODY_AXIS, layout::BODY_ATTACHMENTS, layout::BODY_PLANNED] {
        assert_eq!(count(&counts, e), rows.len() + 1, "{e}");
    }
    for e in [layout::SEW, layout::SPEED_PLANNED, layout::ROWS_U] {
        assert_eq!(count(&counts, e), 0, "{e}");
    }
    // keep the recording for a look when asked
    if let Ok(keep) = std::env::var("TAUT_KEEP_BODY_RRD") {
        std::fs::copy(&out, keep).unwrap();
    }
    let _ = std::fs::remove_dir_all(dir);
}

/// (ticks, scene rows) from the recording's row counts: the payload dot has one row per scene
/// row plus its style.
fn rec_counts(counts: &std::collections::BTreeMap<String, usize>) -> (usize, usize) {
    (
        count(counts, layout::TENSION) - 1,
        count(counts, layout::PAYLOAD) - 1,
    )
}

//! The recording of a rigid-body robot file: a short turning line planned with the smooth timing,
//! simulated and recorded; every cable of the scene runs from the file's exit to the attachment
//! `x + R(phi) b_i` of the tick's true pose (`b_i` read from the file's text, the rotation written
//! here), the orientation series holds the tick's planned and true orientation and their
//! difference in mrad, and the point payload's workspace map, envelopes and planner rows are
//! absent.

use super::{decode, exits_of, ns, Both};
use crate::common::{count, scratch_dir};
use std::path::Path;
use taut_planner::body_plan::{gyration_radius_m, plan_body, BodyLimits, BodyPlan, BodyTiming};
use taut_planner::path::Line;
use taut_planner::path_spec::PathSpec;
use taut_planner::pose_path::{Orientation, PosePath};
use taut_robot::Robot;
use taut_sim::prelude::*;
use taut_telemetry::layout::{self, TENSION};
use taut_telemetry::prelude::*;

/// Candidate lines `(start, end, orientation from, to)`, tried in order on a body file: the first
/// that plans within the file's bounds (with a 2 N floor) is recorded.
const LINES: [([f64; 2], [f64; 2], f64, f64); 3] = [
    ([-0.2, -0.2], [0.2, 0.1], -0.15, 0.2),
    ([0.0, -0.2], [0.05, -0.25], 0.0, 0.05),
    ([-0.05, -0.05], [0.05, 0.05], 0.0, 0.05),
];

/// The attachments `b_i` of a robot file, from its text.
fn attachments_of(file: &Path) -> Vec<[f64; 2]> {
    let r: toml::Value = toml::from_str(&std::fs::read_to_string(file).unwrap()).unwrap();
    r["cables"]
        .as_array()
        .unwrap()
        .iter()
        .map(|c| {
            let p = c["attachment_body_m"].as_array().unwrap();
            [p[0].as_float().unwrap(), p[1].as_float().unwrap()]
        })
        .collect()
}

/// The first of [`LINES`] that plans on `robot` (smooth timing, a 2 N floor).
fn body_plan(robot: &Robot) -> BodyPlan {
    let rho = gyration_radius_m(&robot.body().unwrap());
    let mut planning = robot.clone();
    let b = robot.params.limits;
    planning.params.limits = taut_robot::TensionBounds::new(b.min_n().max(2.0), b.max_n()).unwrap();
    let limits = BodyLimits {
        speed_limit: None,
        acceleration_limit: None,
        grid_points: 200,
    };
    LINES
        .iter()
        .find_map(|&(start_m, end_m, from, to)| {
            let path = PosePath::new(
                &PathSpec::Line(Line { start_m, end_m }),
                &Orientation::Linear {
                    start_rad: from,
                    end_rad: to,
                },
                rho,
            )
            .ok()?;
            plan_body(&planning, &path, BodyTiming::Smooth, &limits, 10).ok()
        })
        .unwrap_or_else(|| panic!("{}: no test line plans; add one to LINES", robot.params.name))
}

/// Record a run of the body file `name` and check the cables, the orientation series and the
/// absent point-payload entities.
pub(crate) fn check_body(name: &str, file: &Path) {
    let robot = Robot::load(file).unwrap();
    let plan = body_plan(&robot);
    let dir = scratch_dir(&format!("body-{name}"));
    let rrd = dir.join("run.rrd");
    let mut rerun = RerunRecorder::new_body(Sink::File(rrd.clone()), name, &robot, &plan).unwrap();
    let mut memory = MemoryRecorder::new();
    let mut cfg = RunTables::default();
    cfg.sim.settle_s = 0.1;
    let cfg = cfg.validate().unwrap();
    simulate(&robot, &plan, &cfg, &mut Both(&mut memory, &mut rerun)).unwrap();
    rerun.finish_recording().unwrap();
    let (counts, rec) = (read_back(&rrd).unwrap(), decode(&rrd));
    std::fs::remove_dir_all(&dir).ok();
    let samples = &memory.samples;
    assert!(samples.len() > 100, "{name}: {} ticks", samples.len());

    let (exits, b) = (exits_of(file), attachments_of(file));
    assert_eq!(rec.exits.len(), exits.len(), "{name}");
    let tension = &rec.scalars[TENSION];
    assert_eq!(tension.len(), samples.len(), "{name}: tension rows vs ticks");
    let (orientation, error) = (
        &rec.scalars[layout::ORIENTATION],
        &rec.scalars[layout::ORIENTATION_ERROR],
    );
    assert_eq!(orientation.len(), samples.len(), "{name}: orientation rows");
    for (k, s) in samples.iter().enumerate() {
        let want: Vec<f64> = s.tension_n.iter().chain(&s.planned_tension_n).copied().collect();
        assert_eq!((tension[k].0, &tension[k].1), (ns(s.time_s), &want), "{name}");
        let (phi, planned) = (s.orientation_rad.unwrap(), s.planned_orientation_rad.unwrap());
        assert_eq!(
            orientation[k].1,
            vec![planned, phi],
            "{name}: orientation row {k}"
        );
        let mrad = error[k].1[0];
        assert!(
            (mrad - 1e3 * (planned - phi)).abs() < 1e-9,
            "{name}: error row {k}: {mrad}"
        );
    }

    let tick_of: std::collections::BTreeMap<i64, usize> = samples
        .iter()
        .enumerate()
        .map(|(k, s)| (ns(s.time_s), k))
        .collect();
    let near = |a: [f32; 2], w: [f64; 2]| (a[0] as f64 - w[0]).hypot(a[1] as f64 - w[1]) <= 1e-6;
    let (mut worst, mut turned) = (0.0f64, (f64::MAX, f64::MIN));
    for (i, exit) in exits.iter().enumerate() {
        let entity = layout::cable(i);
        let scene = &rec.strips[&entity];
        assert!(scene.len() > 20, "{entity}: {} scene rows", scene.len());
        for (t, strips) in scene {
            let s = &samples[tick_of[t]];
            let (x, y, phi) = (s.true_x_m.x, s.true_x_m.y, s.orientation_rad.unwrap());
            turned = (turned.0.min(phi), turned.1.max(phi));
            let (c, sn) = (phi.cos(), phi.sin());
            let end = [x + c * b[i][0] - sn * b[i][1], y + sn * b[i][0] + c * b[i][1]];
            let (first, last) = (strips[0][0], *strips.last().unwrap().last().unwrap());
            assert!(
                near(first, *exit),
                "{entity} at {t} ns starts at {first:?}, not {exit:?}"
            );
            if s.slack[i] {
                assert!(strips.len() > 1, "{entity} at {t} ns: slack but one strip");
            } else {
                assert_eq!(strips.len(), 1, "{entity} at {t} ns: taut but dashed");
                worst = worst.max((last[0] as f64 - end[0]).hypot(last[1] as f64 - end[1]));
            }
        }
    }
    println!("{name}: worst cable end off the attachment by {worst:.2e} m");
    assert!(worst < 1e-6, "{name}: a cable ends {worst} m from its attachment");
    // the cable ends are checked at more than one orientation
    assert!(turned.1 - turned.0 > 0.04, "{name}: turned {turned:?}");
    for e in [layout::SEW, layout::SPEED_PLANNED, layout::ROWS_U, layout::ROWS_S] {
        assert_eq!(count(&counts, e), 0, "{name}: {e}");
    }
}

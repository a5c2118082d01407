//! The recording of a robot file on a passive `[chain]`: a short line of the payload planned with
//! the quintic timing, simulated and recorded. Checked against the run's [`MemoryRecorder`] and
//! the robot file's text (read with `toml`, the kinematics written here): every scene row's links
//! run from the file's base joint along the file's link lengths at the tick's true joint angles
//! (`p_{k+1} = p_k + l_k (cos q_k, sin q_k)`) and end at the tick's payload, the joints marked at
//! those points; a welded body's orientation is its last link's angle plus the file's
//! `welded_angle_rad`; every cable runs from the file's exit to its attachment on the tick's
//! payload pose (`x + R(phi) b_i`, `b_i` from the file, or `x` for a point); the coordinate series
//! hold the tick's planned and true angles and their difference in mrad, a body's orientation
//! series its planned and true orientation; the point payload's workspace map and envelopes are
//! absent.

use super::{decode, exits_of, ns, Both};
use crate::common::{count, scratch_dir};
use std::collections::BTreeMap;
use std::path::Path;
use taut_planner::body_plan::BodyLimits;
use taut_planner::chain_plan::{plan_chain, ChainPlan, ChainTiming};
use taut_planner::path::Line;
use taut_planner::path_spec::PathSpec;
use taut_planner::pose_path::{Orientation, PosePath};
use taut_robot::Robot;
use taut_sim::prelude::*;
use taut_telemetry::layout::{self, TENSION};
use taut_telemetry::prelude::*;

/// Candidate lines `(start, end, orientation)` of the payload, tried in order on a chain file:
/// the first that plans within the file's bounds is recorded.
const LINES: [([f64; 2], [f64; 2], f64); 3] = [
    ([0.05, -0.1], [0.15, -0.1], 0.0),
    ([-0.05, -0.1], [0.05, -0.05], 0.0),
    ([0.0, -0.2], [0.05, -0.15], 0.0),
];

/// The chain of a robot file as its text gives it: base joint, link lengths, payload joint
/// ("pivot" or "welded") and welded angle, and each cable's attachment if it has one.
struct FileChain {
    base: [f64; 2],
    lengths: Vec<f64>,
    welded_angle_rad: Option<f64>,
    attachments: Option<Vec<[f64; 2]>>,
}

fn pair(v: &toml::Value) -> [f64; 2] {
    let a = v.as_array().unwrap();
    let f = |x: &toml::Value| x.as_float().or_else(|| x.as_integer().map(|i| i as f64)).unwrap();
    [f(&a[0]), f(&a[1])]
}

fn file_chain(file: &Path) -> FileChain {
    let r: toml::Value = toml::from_str(&std::fs::read_to_string(file).unwrap()).unwrap();
    let c = &r["chain"];
    let welded = c["payload_joint"].as_str() == Some("welded");
    let attachments: Option<Vec<[f64; 2]>> = r["cables"]
        .as_array()
        .unwrap()
        .iter()
        .map(|c| c.get("attachment_body_m").map(pair))
        .collect();
    FileChain {
        base: pair(&c["base_joint_m"]),
        lengths: c["links"]
            .as_array()
            .unwrap()
            .iter()
            .map(|l| l["length_m"].as_float().unwrap())
            .collect(),
        welded_angle_rad: welded.then(|| c.get("welded_angle_rad").map_or(0.0, |v| v.as_float().unwrap())),
        attachments,
    }
}

/// The first of [`LINES`] that plans on `robot` (quintic timing).
fn chain_plan(robot: &Robot) -> ChainPlan {
    let c = robot.params.chain.as_ref().unwrap();
    let rho = c
        .payload
        .body()
        .map_or(0.05, |b| (b.inertia_kgm2 / b.mass_kg).sqrt());
    let limits = BodyLimits {
        speed_limit: Some(0.3),
        acceleration_limit: None,
        grid_points: 100,
    };
    LINES
        .iter()
        .find_map(|&(start_m, end_m, phi_rad)| {
            // one link: its end moves on its circle, so the arc of it through the point nearest the line's start
            let spec = match c.links.as_slice() {
                [l] => {
                    let [ox, oy] = c.base_joint_m;
                    let a = (start_m[1] - oy).atan2(start_m[0] - ox);
                    let sweep = 0.1 / l.length_m;
                    PathSpec::Arc(taut_planner::path::Arc {
                        center_m: c.base_joint_m,
                        radius_m: l.length_m,
                        start_angle_rad: a - 0.5 * sweep,
                        sweep_rad: sweep,
                    })
                }
                _ => PathSpec::Line(Line { start_m, end_m }),
            };
            let path = PosePath::new(&spec, &Orientation::Constant { phi_rad }, rho).ok()?;
            plan_chain(robot, &path, ChainTiming::Quintic, &limits, 10).ok()
        })
        .unwrap_or_else(|| panic!("{}: no test line plans; add one to LINES", robot.params.name))
}

/// Record a run of the chain file `name` and check its links, joints, cables and series.
pub(crate) fn check_chain(name: &str, file: &Path) {
    let robot = Robot::load(file).unwrap();
    let plan = chain_plan(&robot);
    let dir = scratch_dir(&format!("chain-{name}"));
    let rrd = dir.join("run.rrd");
    let mut rerun = RerunRecorder::new_chain(Sink::File(rrd.clone()), name, &robot, &plan).unwrap();
    let mut memory = MemoryRecorder::new();
    let mut cfg = RunTables::default();
    cfg.sim.settle_s = 0.1;
    let cfg = cfg.validate().unwrap();
    simulate(&robot, &plan, &cfg, &mut Both(&mut memory, &mut rerun)).unwrap();
    let (ticks, scene_rows) = rerun.counts();
    rerun.finish_recording().unwrap();
    let (counts, rec) = (read_back(&rrd).unwrap(), decode(&rrd));
    std::fs::remove_dir_all(&dir).ok();
    let samples = &memory.samples;
    assert_eq!(ticks, samples.len(), "{name}");
    assert!(samples.len() > 100, "{name}: {} ticks", samples.len());
    let fc = file_chain(file);
    let n = fc.lengths.len();
    let f = samples[0].joint_rad.len();
    assert!(f >= n, "{name}: {f} coordinates for {n} links");

    // the series: tensions, the coordinates planned and true with their error, a body's orientation
    let tension = &rec.scalars[TENSION];
    let (joints, joint_error) = (&rec.scalars[layout::JOINTS], &rec.scalars[layout::JOINT_ERROR]);
    assert_eq!(tension.len(), samples.len(), "{name}: tension rows vs ticks");
    assert_eq!(joints.len(), samples.len(), "{name}: joint rows vs ticks");
    assert_eq!(
        joint_error.len(),
        samples.len(),
        "{name}: joint error rows vs ticks"
    );
    let body = fc.welded_angle_rad.is_some() || f > n;
    for (k, s) in samples.iter().enumerate() {
        let want: Vec<f64> = s.tension_n.iter().chain(&s.planned_tension_n).copied().collect();
        assert_eq!((tension[k].0, &tension[k].1), (ns(s.time_s), &want), "{name}");
        let want: Vec<f64> = (0..f)
            .flat_map(|j| [s.planned_joint_rad[j], s.joint_rad[j]])
            .collect();
        assert_eq!(
            (joints[k].0, &joints[k].1),
            (ns(s.time_s), &want),
            "{name}: row {k}"
        );
        for j in 0..f {
            let mrad = joint_error[k].1[j];
            let err = 1e3 * (s.planned_joint_rad[j] - s.joint_rad[j]);
            assert!(
                (mrad - err).abs() < 1e-9,
                "{name}: joint error row {k}: {mrad} vs {err}"
            );
        }
        if body {
            let (phi, planned) = (s.orientation_rad.unwrap(), s.planned_orientation_rad.unwrap());
            assert_eq!(
                rec.scalars[layout::ORIENTATION][k].1,
                vec![planned, phi],
                "{name}"
            );
        }
    }

    // the links of every scene row: from the base joint along each link at the tick's angle,
    // ending at the tick's payload; the joints marked at those points
    let tick_of: BTreeMap<i64, usize> = samples
        .iter()
        .enumerate()
        .map(|(k, s)| (ns(s.time_s), k))
        .collect();
    let off = |a: [f32; 2], w: [f64; 2]| (a[0] as f64 - w[0]).hypot(a[1] as f64 - w[1]);
    let links = &rec.strips[layout::CHAIN_LINKS];
    let marked = &rec.points[layout::CHAIN_JOINTS];
    assert_eq!(links.len(), scene_rows, "{name}: link rows");
    assert_eq!(marked.len(), scene_rows, "{name}: joint rows");
    let (mut worst_fk, mut worst_end) = (0.0f64, 0.0f64);
    for ((t, strips), (tj, points)) in links.iter().zip(marked) {
        assert_eq!(t, tj, "{name}: links and joints at other times");
        let s = &samples[tick_of[t]];
        let p = &strips[0];
        assert_eq!(p.len(), n + 1, "{name} at {t} ns: {p:?}");
        let mut at = fc.base;
        worst_fk = worst_fk.max(off(p[0], at));
        for k in 0..n {
            let q = s.joint_rad[k];
            at = [at[0] + fc.lengths[k] * q.cos(), at[1] + fc.lengths[k] * q.sin()];
            worst_fk = worst_fk.max(off(p[k + 1], at));
        }
        worst_end = worst_end.max(off(p[n], [s.true_x_m.x, s.true_x_m.y]));
        assert_eq!(points, p, "{name} at {t} ns: joints marked off the links");
        if let (Some(a), Some(phi)) = (fc.welded_angle_rad, s.orientation_rad) {
            // the welded body turns with its last link
            let d = (phi - (s.joint_rad[n - 1] + a) + std::f64::consts::PI).rem_euclid(std::f64::consts::TAU)
                - std::f64::consts::PI;
            assert!(
                d.abs() < 1e-9,
                "{name} at {t} ns: orientation off the last link by {d} rad"
            );
        }
    }
    println!("{name}: links off the kinematics by {worst_fk:.2e} m, chain end off the payload by {worst_end:.2e} m");
    assert!(worst_fk < 2e-6, "{name}: a joint is drawn {worst_fk} m off");
    assert!(
        worst_end < 2e-6,
        "{name}: the chain ends {worst_end} m from the payload"
    );

    // the cables: from the file's exit to the attachment on the tick's payload pose
    let exits = exits_of(file);
    let mut worst = 0.0f64;
    for (i, exit) in exits.iter().enumerate() {
        let entity = layout::cable(i);
        let scene = &rec.strips[&entity];
        assert_eq!(scene.len(), scene_rows, "{entity}");
        for (t, strips) in scene {
            let s = &samples[tick_of[t]];
            let (x, y) = (s.true_x_m.x, s.true_x_m.y);
            let end = match (&fc.attachments, s.orientation_rad) {
                (Some(b), Some(phi)) => {
                    let (c, sn) = (phi.cos(), phi.sin());
                    [x + c * b[i][0] - sn * b[i][1], y + sn * b[i][0] + c * b[i][1]]
                }
                _ => [x, y],
            };
            let (first, last) = (strips[0][0], *strips.last().unwrap().last().unwrap());
            assert!(
                off(first, *exit) <= 1e-6,
                "{entity} at {t} ns starts at {first:?}"
            );
            if s.slack[i] {
                assert!(strips.len() > 1, "{entity} at {t} ns: slack but one strip");
            } else {
                assert_eq!(strips.len(), 1, "{entity} at {t} ns: taut but dashed");
                worst = worst.max(off(last, end));
            }
        }
    }
    println!("{name}: worst cable end off the attachment by {worst:.2e} m");
    assert!(worst < 2e-6, "{name}: a cable ends {worst} m from its attachment");
    assert_eq!(count(&counts, layout::CHAIN_BASE), 1, "{name}");
    for e in [
        layout::SEW,
        layout::SPEED_PLANNED,
        layout::ROWS_U,
        layout::ROWS_S,
        layout::ARM,
    ] {
        assert_eq!(count(&counts, e), 0, "{name}: {e}");
    }
    if body {
        assert!(
            count(&counts, layout::BODY_OUTLINE) > scene_rows,
            "{name}: no outline"
        );
    }
}

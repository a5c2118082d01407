//! The one recorder on every robot file of `assets/robots/`: the paper's machine (two cables and
//! the arm), the point masses on two, three and four cables (gravity in the plane or not), and the
//! rigid bodies (`robots_recording/body.rs`) and the payloads on a passive chain
//! (`robots_recording/chain.rs`).
//!
//! Independent routes: the recording is decoded with the Rerun SDK's own decoder; the ticks, the
//! tensions, the motor torques, the payload and the slack flags are those the same run handed to
//! a [`MemoryRecorder`] (not the Rerun recorder's buffers); the cable exits are read from the
//! robot file's text with the `toml` crate, not through `taut_robot`.

#[path = "robots_recording/body.rs"]
mod body;
#[path = "robots_recording/chain.rs"]
mod chain;
mod common;

use common::*;
use std::collections::BTreeMap;
use std::path::Path;
use taut_planner::prelude::*;
use taut_sim::prelude::*;
use taut_telemetry::layout::{self, EXITS, TENSION, TORQUE};
use taut_telemetry::prelude::*;

/// Forwards everything to both recorders.
struct Both<'a>(&'a mut MemoryRecorder, &'a mut RerunRecorder);

impl Recorder for Both<'_> {
    fn tick(&mut self, s: &TickSample) {
        self.0.tick(s);
        self.1.tick(s);
    }
    fn event(&mut self, e: &SimEvent) {
        self.0.event(e);
        self.1.event(e);
    }
    fn finish(&mut self, r: &RunResult) {
        self.0.finish(r);
        self.1.finish(r);
    }
}

/// Rows of line strips: (time ns, the strips of the row).
type StripRows = Vec<(i64, Vec<Vec<[f32; 2]>>)>;
/// Rows of points: (time ns, the points of the row).
type PointRows = Vec<(i64, Vec<[f32; 2]>)>;

/// What the test reads back: per entity, the rows of scalars and of strips with their time (ns on
/// the timeline `time`, or `l`; static rows have none), the rows of points, and the static points
/// of the exits.
#[derive(Default)]
struct Decoded {
    scalars: BTreeMap<String, Vec<(i64, Vec<f64>)>>,
    strips: BTreeMap<String, StripRows>,
    points: BTreeMap<String, PointRows>,
    exits: Vec<[f32; 2]>,
}

fn decode(rrd: &Path) -> Decoded {
    use re_sdk::external::re_log_encoding::DecoderApp;
    use re_sdk::log::{Chunk, LogMsg};
    let mut out = Decoded::default();
    let file = std::fs::File::open(rrd).unwrap();
    for msg in DecoderApp::decode_eager(std::io::BufReader::new(file)).unwrap() {
        let LogMsg::ArrowMsg(store_id, arrow) = msg.unwrap() else {
            continue;
        };
        if store_id.kind() != re_sdk::StoreKind::Recording {
            continue;
        }
        let chunk = Chunk::from_arrow_msg(&arrow).unwrap();
        let entity = chunk.entity_path().to_string();
        // the timeline `time`, or `l` of the envelopes
        let times: Vec<i64> = chunk
            .timelines()
            .iter()
            .find(|(name, _)| [layout::TIME, layout::PATH_COORD].contains(&name.as_str()))
            .map(|(_, col)| col.times_raw().to_vec())
            .unwrap_or_default();
        let components: Vec<_> = chunk.component_descriptors().map(|c| c.component).collect();
        for c in components {
            let name = c.as_str().to_string();
            if name.ends_with(":scalars") && !times.is_empty() {
                let rows = out.scalars.entry(entity.clone()).or_default();
                for (k, row) in chunk.iter_slices::<f64>(c).enumerate() {
                    rows.push((times[k], row.to_vec()));
                }
            } else if name.ends_with(":strips") && !times.is_empty() {
                let rows = out.strips.entry(entity.clone()).or_default();
                for (k, row) in chunk.iter_slices::<&[[f32; 2]]>(c).enumerate() {
                    rows.push((times[k], row.iter().map(|s| s.to_vec()).collect()));
                }
            } else if name.ends_with(":positions") && entity == EXITS {
                for row in chunk.iter_slices::<[f32; 2]>(c) {
                    out.exits.extend_from_slice(row);
                }
            } else if name.ends_with(":positions") && !times.is_empty() {
                let rows = out.points.entry(entity.clone()).or_default();
                for (k, row) in chunk.iter_slices::<[f32; 2]>(c).enumerate() {
                    rows.push((times[k], row.to_vec()));
                }
            }
        }
    }
    for rows in out.scalars.values_mut() {
        rows.sort_by_key(|r| r.0);
    }
    for rows in out.strips.values_mut() {
        rows.sort_by_key(|r| r.0);
    }
    for rows in out.points.values_mut() {
        rows.sort_by_key(|r| r.0);
    }
    out
}

/// The cable exits `[x, y]` of a robot file, from its text.
fn exits_of(file: &Path) -> Vec<[f64; 2]> {
    let r: toml::Value = toml::from_str(&std::fs::read_to_string(file).unwrap()).unwrap();
    r["cables"]
        .as_array()
        .unwrap()
        .iter()
        .map(|c| {
            let p = c["exit_point_m"].as_array().unwrap();
            [p[0].as_float().unwrap(), p[1].as_float().unwrap()]
        })
        .collect()
}

/// Seconds to the recording's nanoseconds.
fn ns(t_s: f64) -> i64 {
    (t_s * 1e9).round() as i64
}

/// A line plan on `robot` with the robot file's tension bounds.
fn line_plan(robot: &Robot, start_m: [f64; 2], end_m: [f64; 2], timing: TimingMethod) -> Plan {
    try_line_plan(robot, start_m, end_m, timing).unwrap()
}

/// [`line_plan`], `None` where it does not plan (outside the robot's workspace).
fn try_line_plan(robot: &Robot, start_m: [f64; 2], end_m: [f64; 2], timing: TimingMethod) -> Option<Plan> {
    let req = PlanRequest {
        path: PathSpec::Line(Line { start_m, end_m }),
        speed_limit: SpeedLimit::Value(1.5),
        bounds: robot.params.limits,
        settings: PlannerSettings {
            timing,
            grid_points: 400,
            ..Default::default()
        },
    };
    plan(robot, &req).ok()
}

/// Record a run of `plan` on the robot file `name` (settle 0.1 s, in a scratch directory named by
/// `test`) and check everything of it; returns the number of slack scene rows seen.
fn check(test: &str, name: &str, plan: &Plan) -> usize {
    let file = robot_file(name);
    let robot = Robot::load(&file).unwrap();
    let dir = scratch_dir(test);
    let rrd = dir.join("run.rrd");
    let mut rerun = RerunRecorder::new(Sink::File(rrd.clone()), name, &robot, plan).unwrap();
    let mut memory = MemoryRecorder::new();
    let mut cfg = RunTables::default();
    cfg.sim.settle_s = 0.1;
    let cfg = cfg.validate().unwrap();
    let result = simulate(&robot, plan, &cfg, &mut Both(&mut memory, &mut rerun)).unwrap();
    let counts = rerun.counts();
    rerun.finish_recording().unwrap();
    let (rows, rec) = (read_back(&rrd).unwrap(), decode(&rrd));
    std::fs::remove_dir_all(&dir).ok();
    check_rows(&rows, &robot, plan, &result, counts);
    let samples = &memory.samples;
    let m = robot.cable_count();
    assert!(samples.len() > 100, "{name}: {} ticks", samples.len());

    // the exits where the robot file puts them (f32 in the recording)
    let exits = exits_of(&file);
    assert_eq!(exits.len(), m, "{name}");
    assert_eq!(rec.exits.len(), m, "{name}: exits {:?}", rec.exits);
    for (got, want) in rec.exits.iter().zip(&exits) {
        for k in 0..2 {
            assert!(
                (got[k] as f64 - want[k]).abs() <= 1e-6,
                "{name}: exit {got:?} != file's {want:?}"
            );
        }
    }

    // one tension row per tick: the m tensions then the m planned tensions of that tick, and one
    // torque row of the m motor torques
    let (tension, torque) = (&rec.scalars[TENSION], &rec.scalars[TORQUE]);
    assert_eq!(tension.len(), samples.len(), "{name}: tension rows vs ticks");
    assert_eq!(torque.len(), samples.len(), "{name}: torque rows vs ticks");
    for (k, s) in samples.iter().enumerate() {
        assert_eq!(tension[k].0, ns(s.time_s), "{name}: time of row {k}");
        let want: Vec<f64> = s.tension_n.iter().chain(&s.planned_tension_n).copied().collect();
        assert_eq!(tension[k].1, want, "{name}: tension row {k}");
        assert_eq!(torque[k].1, s.motor_torque_nm, "{name}: torque row {k}");
    }
    // the drives' tension estimates: one row of m per tick, in the tension panel
    let estimated = &rec.scalars[layout::TENSION_ESTIMATED];
    assert_eq!(estimated.len(), samples.len(), "{name}: estimate rows vs ticks");
    for (row, s) in estimated.iter().zip(samples) {
        assert_eq!((row.0, &row.1), (ns(s.time_s), &s.estimated_tension_n), "{name}");
    }

    // every cable of the scene runs from its exit to the payload: one strip when taut, dashes along
    // that segment when the tick says slack
    let tick_of: BTreeMap<i64, usize> = samples
        .iter()
        .enumerate()
        .map(|(k, s)| (ns(s.time_s), k))
        .collect();
    let near = |a: [f32; 2], b: [f64; 2], tol: f64| (a[0] as f64 - b[0]).hypot(a[1] as f64 - b[1]) <= tol;
    let mut slack_rows = 0;
    for (i, exit) in exits.iter().enumerate() {
        let entity = layout::cable(i);
        let scene = &rec.strips[&entity];
        assert!(scene.len() >= 2, "{entity}: {} scene rows", scene.len());
        assert_eq!(
            scene.last().unwrap().0,
            ns(samples.last().unwrap().time_s),
            "{entity}: last tick missing"
        );
        for (t, strips) in scene {
            let s = &samples[tick_of[t]];
            let payload = [s.true_x_m.x, s.true_x_m.y];
            let (first, last) = (strips[0][0], *strips.last().unwrap().last().unwrap());
            assert!(
                near(first, *exit, 1e-6),
                "{entity} at {t} ns starts at {first:?}, not {exit:?}"
            );
            if s.slack[i] {
                slack_rows += 1;
                assert!(
                    strips.len() > 1,
                    "{entity} at {t} ns: slack but drawn as one strip"
                );
                // the last dash ends 0.45 / 12 of the cable short of the payload
                let len = (payload[0] - exit[0]).hypot(payload[1] - exit[1]);
                assert!(
                    near(last, payload, 0.05 * len),
                    "{entity} at {t} ns: dashes end at {last:?}"
                );
            } else {
                assert_eq!(strips.len(), 1, "{entity} at {t} ns: taut but dashed");
                assert!(
                    near(last, payload, 1e-6),
                    "{entity} at {t} ns ends at {last:?}, not {payload:?}"
                );
            }
        }
    }

    // the arm, where there is one: O-E-P with P the payload and both links of the file's lengths
    if let Some(arm) = robot.arm() {
        let links = [arm.params.link1_length_m, arm.params.link2_length_m];
        for (t, strips) in &rec.strips[layout::ARM] {
            let s = &samples[tick_of[t]];
            let p = strips[0].as_slice();
            assert_eq!(p.len(), 3, "arm at {t} ns: {p:?}");
            assert!(
                near(p[2], [s.true_x_m.x, s.true_x_m.y], 1e-6),
                "arm at {t} ns ends at {:?}",
                p[2]
            );
            for (k, len) in links.iter().enumerate() {
                let d = (p[k + 1][0] - p[k][0]).hypot(p[k + 1][1] - p[k][1]) as f64;
                assert!(
                    (d - len).abs() < 1e-5,
                    "arm at {t} ns: link {} is {d} m, not {len} m",
                    k + 1
                );
            }
        }
    }

    // on the timeline l, at each grid point one u and one s per tension row: a cable each, or for
    // a redundant robot a facet along each cable
    for entity in [layout::ROWS_U, layout::ROWS_S] {
        let rows = &rec.scalars[entity];
        assert_eq!(rows.len(), plan.grid.len(), "{name}: {entity}");
        for ((l, row), g) in rows.iter().zip(&plan.grid) {
            assert_eq!(*l, ns(g.l), "{name}: {entity}");
            assert_eq!(row.len(), m, "{name}: {entity} at l = {}", g.l);
        }
    }
    slack_rows
}

/// Candidate lines of a point payload without an arm, tried in order: the first that plans on
/// the robot file is recorded.
const POINT_LINES: [([f64; 2], [f64; 2]); 2] = [([-0.2, -0.3], [0.25, 0.1]), ([-0.2, -0.2], [0.2, 0.15])];

#[test]
fn every_robot_file_s_recording_holds_its_ticks_and_cables() {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("../assets/robots");
    let mut names: Vec<String> = std::fs::read_dir(&dir)
        .unwrap()
        .filter_map(|e| {
            let p = e.unwrap().path();
            (p.extension()? == "toml").then(|| p.file_stem().unwrap().to_string_lossy().into_owned())
        })
        .collect();
    names.sort();
    // one thread per file (the runs are independent)
    let kinds: Vec<Payload> = std::thread::scope(|scope| {
        let runs: Vec<_> = names
            .iter()
            .map(|name| scope.spawn(move || record(name)))
            .collect();
        runs.into_iter().map(|r| r.join().unwrap()).collect()
    });
    let of = |k: Payload| kinds.iter().filter(|p| **p == k).count();
    assert!(
        names.len() >= 12 && of(Payload::Body) >= 3 && of(Payload::Chain) >= 1,
        "{names:?}"
    );
}

/// What a robot file carries.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Payload {
    Point,
    Body,
    Chain,
}

/// Record and check a run of the robot file `name`; what it carries.
fn record(name: &str) -> Payload {
    let robot = Robot::load(&robot_file(name)).unwrap();
    if robot.params.chain.is_some() {
        chain::check_chain(name, &robot_file(name));
        return Payload::Chain;
    }
    if robot.body().is_some() {
        body::check_body(name, &robot_file(name));
        return Payload::Body;
    }
    let plan = if robot.arm().is_some() {
        t1_plan(&robot, 1.0)
    } else {
        POINT_LINES
            .iter()
            .find_map(|&(a, b)| try_line_plan(&robot, a, b, TimingMethod::Quintic))
            .unwrap_or_else(|| panic!("{name}: no test line plans; add one to POINT_LINES"))
    };
    // a quintic plan within the bounds: no cable goes slack, none is drawn dashed
    assert_eq!(check(name, name, &plan), 0, "{name}");
    Payload::Point
}

#[test]
fn a_three_cable_time_optimal_recording_draws_its_slack() {
    // the bang-bang tensions of the time-optimal timing slack the cables: some scene rows are
    // dashed, each along its cable
    let robot = Robot::load(&robot_file("point_mass_3cable")).unwrap();
    let plan = line_plan(&robot, [-0.2, -0.3], [0.25, 0.1], TimingMethod::TimeOptimal);
    assert!(check("three-slack", "point_mass_3cable", &plan) > 0);
}

#[test]
fn a_tick_of_another_robot_is_an_error_and_leaves_no_file() {
    // a recorder of the three-cable robot handed a two-cable tick (e.g. the run of another robot)
    let robot = Robot::load(&robot_file("point_mass_3cable")).unwrap();
    let plan = line_plan(&robot, [-0.2, -0.3], [0.25, 0.1], TimingMethod::Quintic);
    let dir = scratch_dir("other-robot");
    let mut rec = RerunRecorder::new(Sink::File(dir.join("run.rrd")), "x", &robot, &plan).unwrap();
    let two = TickSample {
        tension_n: vec![1.0; 2],
        ..Default::default()
    };
    rec.tick(&two);
    assert_eq!(rec.counts(), (0, 0), "the tick is not recorded");
    let e = rec.finish_recording().unwrap_err();
    assert!(
        e.to_string().contains("2 tensions for the robot's 3 cables"),
        "{e}"
    );
    assert!(files(&dir).is_empty(), "{:?}", files(&dir));
    std::fs::remove_dir_all(&dir).ok();
}

//! Recordings written by short runs, read back with the SDK's decoder.

mod common;

use common::*;
use std::collections::BTreeMap;
use taut_sim::prelude::*;
use taut_telemetry::layout;
use taut_telemetry::prelude::*;

/// Record a run of `plan` with `settle_s`; the rows, the run and the recorder's (ticks, scene rows).
fn record(
    name: &str,
    plan: &taut_planner::Plan,
    settle_s: f64,
    batch: Option<usize>,
) -> (BTreeMap<String, usize>, RunResult, (usize, usize)) {
    let robot = robot();
    let dir = scratch_dir(name);
    let path = dir.join("run.rrd");
    let mut rec = RerunRecorder::new(Sink::File(path.clone()), name, &robot, plan).unwrap();
    if let Some(b) = batch {
        rec = rec.with_batch_ticks(b).unwrap();
    }
    let mut cfg = RunTables::default();
    cfg.sim.settle_s = settle_s;
    let cfg = cfg.validate().unwrap();
    let result = simulate(&robot, plan, &cfg, &mut rec).unwrap();
    // nothing at the target before the end; the temporary file sits next to it
    assert!(!path.exists());
    assert_eq!(files(&dir).len(), 1);
    assert!(files(&dir)[0].ends_with(".partial"), "{:?}", files(&dir));
    let counts = rec.counts();
    rec.finish_recording().unwrap();
    assert_eq!(
        files(&dir),
        vec!["run.rrd".to_string()],
        "the temporary file is renamed"
    );
    let rows = read_back(&path).unwrap();
    std::fs::remove_dir_all(&dir).ok();
    (rows, result, counts)
}

#[test]
fn t1_recording_holds_every_tick() {
    let plan = t1_plan(&robot(), 1.0);
    let (rows, result, counts) = record("t1", &plan, 0.1, None);
    assert!(result.control_ticks > 500, "{}", result.control_ticks);
    check_rows(&rows, &robot(), &plan, &result, counts);
}

#[test]
fn small_batches_give_the_same_rows() {
    let plan = t1_plan(&robot(), 1.0);
    let (rows, result, counts) = record("batches", &plan, 0.05, Some(7));
    check_rows(&rows, &robot(), &plan, &result, counts);
}

#[test]
fn too_fast_t1_logs_every_slack_event() {
    let plan = t1_plan(&robot(), 0.8);
    assert!(!plan.verification.ok);
    let (rows, result, counts) = record("slack", &plan, 0.1, None);
    assert!(
        !result.slack_events.is_empty(),
        "T1 at 0.8 tf_min should go slack"
    );
    check_rows(&rows, &robot(), &plan, &result, counts);
    assert_eq!(count(&rows, layout::LOG_SLACK), 2 * result.slack_events.len());
}

#[test]
fn dropping_without_finishing_leaves_no_file() {
    let robot = robot();
    let plan = t1_plan(&robot, 1.0);
    let dir = scratch_dir("drop");
    let path = dir.join("run.rrd");
    {
        let mut rec = RerunRecorder::new(Sink::File(path.clone()), "drop", &robot, &plan).unwrap();
        let mut cfg = RunTables::default();
        cfg.sim.settle_s = 0.01;
        let cfg = cfg.validate().unwrap();
        let hold = Hold {
            x_m: Vector2::new(0.0, -0.3),
        };
        simulate(&robot, &hold, &cfg, &mut rec).unwrap();
        assert_eq!(files(&dir).len(), 1);
        // e.g. a later step of the run failed: the recorder is dropped
    }
    assert!(files(&dir).is_empty(), "{:?}", files(&dir));
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn user_errors_are_errors() {
    let robot = robot();
    let plan = t1_plan(&robot, 1.0);
    let missing = std::env::temp_dir().join("taut-telemetry-no-such-dir/sub/run.rrd");
    let e = RerunRecorder::new(Sink::File(missing), "x", &robot, &plan).unwrap_err();
    assert!(matches!(e, TelemetryError::File { .. }), "{e}");
    let e = RerunRecorder::new(Sink::File("/".into()), "x", &robot, &plan).unwrap_err();
    assert!(matches!(e, TelemetryError::File { .. }), "{e}");
    let e = RerunRecorder::new(Sink::Connect("nonsense".into()), "x", &robot, &plan).unwrap_err();
    assert!(matches!(e, TelemetryError::Address { .. }), "{e}");
    // a port nobody listens on (just released by the OS)
    let port = std::net::TcpListener::bind("127.0.0.1:0")
        .unwrap()
        .local_addr()
        .unwrap()
        .port();
    let e = RerunRecorder::new(Sink::Connect(format!("127.0.0.1:{port}")), "x", &robot, &plan).unwrap_err();
    assert!(matches!(e, TelemetryError::NotListening { .. }), "{e}");
    assert!(e.to_string().contains(VIEWER_INSTALL), "{e}");
    let dir = scratch_dir("opts");
    let rec = RerunRecorder::new(Sink::File(dir.join("o.rrd")), "x", &robot, &plan).unwrap();
    assert!(rec.with_scene_rate_hz(f64::NAN).is_err());
    let rec = RerunRecorder::new(Sink::File(dir.join("o.rrd")), "x", &robot, &plan).unwrap();
    assert!(rec.with_batch_ticks(0).is_err());
    assert!(files(&dir).is_empty());
    std::fs::remove_dir_all(&dir).ok();
    assert!(read_back(dir.join("none.rrd")).is_err());
}

const CHILD: &str = "TAUT_TELEMETRY_SPAWN_CHILD";

/// `Sink::Spawn` with an empty PATH, in a child process (PATH is process-wide): the error says
/// how to install the matching viewer.
#[test]
fn spawn_without_viewer_says_how_to_install_it() {
    if std::net::TcpStream::connect(("127.0.0.1", taut_telemetry::VIEWER_PORT)).is_ok() {
        eprintln!("skipped: a viewer already listens on the default port, Spawn would reuse it");
        return;
    }
    let out = std::process::Command::new(std::env::current_exe().unwrap())
        .args([
            "spawn_child",
            "--exact",
            "--ignored",
            "--nocapture",
            "--test-threads=1",
        ])
        .env("PATH", "")
        .env(CHILD, "1")
        .output()
        .unwrap();
    let text = String::from_utf8_lossy(&out.stdout).into_owned() + &String::from_utf8_lossy(&out.stderr);
    assert!(out.status.success(), "{text}");
    assert!(text.contains("1 passed"), "{text}");
}

#[test]
#[ignore = "run by spawn_without_viewer_says_how_to_install_it, with PATH cleared"]
fn spawn_child() {
    if std::env::var_os(CHILD).is_none() {
        return;
    }
    let robot = robot();
    let plan = t1_plan(&robot, 1.0);
    let e = RerunRecorder::new(Sink::Spawn, "spawn", &robot, &plan).unwrap_err();
    assert!(matches!(e, TelemetryError::ViewerNotFound { .. }), "{e}");
    assert!(e.to_string().contains("pip install rerun-sdk==0.36.3"), "{e}");
}

//! A scenario's `[limits]` tension bounds reach every consumer: the planner's request and its
//! dense verification, the static equilibrium workspace, the `--plots` figures and the limit
//! series of the Rerun recording.
//!
//! Independent routes: the SEW classes are recomputed from the model's static tensions
//! `d = -S^-1 (p_S + p_E)` (docs/model.md section 2.1) against 150 N; the plan's tensions are recomputed
//! from the model's inverse dynamics (eq. 4); the figures of a 150 N scenario on the 200 N robot
//! must equal, byte for byte, those of the same scenario on a robot file that itself says 150 N;
//! the recording is decoded with the Rerun SDK's own decoder.

use std::path::{Path, PathBuf};
use std::process::Command;
use taut_robot::prelude::*;

const MIN_N: f64 = 1.0;
const MAX_N: f64 = 150.0;

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

fn tmpdir(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("taut-bounds-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

/// Paper T1 with the robot file `robot` and `limits` as the tension lines of `[limits]`.
fn t1_scenario(dir: &Path, file: &str, robot: &Path, limits: &str) -> PathBuf {
    let text = std::fs::read_to_string(root().join("scenarios/paper_t1_line.toml")).unwrap();
    let text = text
        .replace(
            "robot = \"../assets/robots/padova_2cable.toml\"",
            &format!("robot = {:?}", robot.display().to_string()),
        )
        .replace(
            "speed_limit_mps = 1.5\ntension_max_n = 200.0\n",
            &format!("speed_limit_mps = 1.5\n{limits}"),
        );
    assert!(text.contains("speed_limit_mps = 1.5\n"));
    let f = dir.join(file);
    std::fs::write(&f, text).unwrap();
    f
}

/// The Padova robot file with its own `[limits]` set to `min_n`, `max_n`.
fn robot_with_limits(dir: &Path, min_n: f64, max_n: f64) -> PathBuf {
    let text = std::fs::read_to_string(root().join("assets/robots/padova_2cable.toml")).unwrap();
    let from = "tension_min_n = 0.0\ntension_max_n = 200.0";
    assert!(text.contains(from));
    let text = text.replace(
        from,
        &format!("tension_min_n = {min_n:?}\ntension_max_n = {max_n:?}"),
    );
    let f = dir.join("robot.toml");
    std::fs::write(&f, text).unwrap();
    f
}

fn padova() -> PathBuf {
    root().join("assets/robots/padova_2cable.toml")
}

fn limits_lines() -> String {
    format!("tension_min_n = {MIN_N:?}\ntension_max_n = {MAX_N:?}\n")
}

#[test]
fn the_plan_and_its_verification_use_the_scenario_bounds() {
    let d = tmpdir("plan");
    let sc = taut::Scenario::load(&t1_scenario(&d, "t1.toml", &padova(), &limits_lines())).unwrap();
    let plan = sc.plan().unwrap();
    assert_eq!(plan.verification.bound_min_n, MIN_N);
    assert_eq!(plan.verification.bound_max_n, MAX_N);
    // the model's tensions along the plan (eq. 4), sampled independently of the verifier
    let n = 4000;
    for k in 0..=n {
        let p = plan.sample(plan.tf_s * k as f64 / n as f64);
        let tau = sc.robot.tensions(p.x, p.xd, p.xdd).unwrap();
        for &t in tau.iter() {
            assert!((MIN_N - 1e-6..=MAX_N + 1e-6).contains(&t), "{t} N at sample {k}");
        }
    }
    let _ = std::fs::remove_dir_all(&d);
}

#[test]
fn the_sew_map_of_a_scenario_uses_its_tension_bounds() {
    let d = tmpdir("sew");
    let sc = taut::Scenario::load(&t1_scenario(&d, "t1.toml", &padova(), &limits_lines())).unwrap();
    let (nx, ny) = (72, 112);
    let map = sew_map(&sc.robot, nx, ny);
    let mut between = 0;
    for p in &map.points {
        let Ok(t) = sc.robot.static_tensions(Vector2::new(p.x_m, p.y_m)) else {
            continue;
        };
        // at or below tension_min the cable cannot be held there at rest (as the planner's check
        // of a rest point says)
        if t[0] <= MIN_N || t[1] <= MIN_N {
            assert_eq!(p.class, SewClass::Slack, "({}, {})", p.x_m, p.y_m);
            continue;
        }
        let max = t[0].max(t[1]);
        if max > MAX_N && max <= 200.0 {
            between += 1;
        }
        let expect = if max > MAX_N {
            SewClass::Overload
        } else {
            SewClass::Feasible
        };
        assert_eq!(p.class, expect, "({}, {}): static tensions {t:?}", p.x_m, p.y_m);
    }
    assert!(
        between > 0,
        "no grid point has a static tension in (150, 200] N: the test cannot tell the bounds apart"
    );
    let _ = std::fs::remove_dir_all(&d);
}

fn taut_run(scenario: &Path, extra: &[&std::ffi::OsStr]) {
    let out = Command::new(env!("CARGO_BIN_EXE_taut"))
        .arg("run")
        .arg(scenario)
        .args(extra)
        .output()
        .unwrap();
    assert_eq!(
        out.status.code(),
        Some(0),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
}

fn figures(dir: &Path) -> Vec<(String, String)> {
    let mut v: Vec<(String, String)> = std::fs::read_dir(dir)
        .unwrap()
        .map(|e| {
            let p = e.unwrap().path();
            (
                p.file_name().unwrap().to_string_lossy().to_string(),
                std::fs::read_to_string(&p).unwrap(),
            )
        })
        .collect();
    v.sort();
    v
}

/// `(tension_min, tension_max)` of every row of the recording's tension limit series.
/// The rows of the recording's tension-limit series, and the text of its blueprint (where a
/// limit too far from the data to draw is named in the tension panel's title).
fn recorded_tension_limits(rrd: &Path) -> (Vec<Vec<f64>>, String) {
    use re_sdk::external::re_log_encoding::DecoderApp;
    use re_sdk::log::{Chunk, LogMsg};
    let file = std::fs::File::open(rrd).unwrap();
    let (mut rows, mut blueprint) = (Vec::new(), String::new());
    for msg in DecoderApp::decode_eager(std::io::BufReader::new(file)).unwrap() {
        let LogMsg::ArrowMsg(store_id, arrow) = msg.unwrap() else {
            continue;
        };
        let chunk = Chunk::from_arrow_msg(&arrow).unwrap();
        if store_id.kind() != re_sdk::StoreKind::Recording {
            blueprint += &format!("{chunk}");
            continue;
        }
        if chunk.entity_path().to_string() != taut_telemetry::layout::TENSION_LIMITS {
            continue;
        }
        let scalars: Vec<_> = chunk
            .component_descriptors()
            .filter(|c| c.component.as_str().ends_with(":scalars"))
            .map(|c| c.component)
            .collect();
        for c in scalars {
            for row in chunk.iter_slices::<f64>(c) {
                rows.push(row.to_vec());
            }
        }
    }
    (rows, blueprint)
}

#[test]
fn figures_and_recording_of_a_scenario_use_its_tension_bounds() {
    let d = tmpdir("figs");
    // the scenario's [limits] on the 200 N robot
    let a = t1_scenario(&d, "a.toml", &padova(), &limits_lines());
    let rrd = d.join("a.rrd");
    taut_run(
        &a,
        &[
            "--plots".as_ref(),
            d.join("figs_a").as_os_str(),
            "--rrd".as_ref(),
            rrd.as_os_str(),
        ],
    );
    // the same bounds from a robot file that says them itself
    let robot = robot_with_limits(&d, MIN_N, MAX_N);
    let b = t1_scenario(&d, "b.toml", &robot, "");
    taut_run(&b, &["--plots".as_ref(), d.join("figs_b").as_os_str()]);
    // the robot file's 200 N
    let c = t1_scenario(&d, "c.toml", &padova(), "");
    taut_run(&c, &["--plots".as_ref(), d.join("figs_c").as_os_str()]);
    let (fa, fb, fc) = (
        figures(&d.join("figs_a")),
        figures(&d.join("figs_b")),
        figures(&d.join("figs_c")),
    );
    assert_eq!(
        fa.iter().map(|f| &f.0).collect::<Vec<_>>(),
        fb.iter().map(|f| &f.0).collect::<Vec<_>>()
    );
    for ((name, svg_a), (_, svg_b)) in fa.iter().zip(&fb) {
        assert!(
            svg_a == svg_b,
            "{name}: the scenario's bounds are drawn differently from a robot file's"
        );
    }
    // and the bounds make a visible difference, so the comparison above means something
    for file in ["sew.svg", "tensions.svg"] {
        let get = |v: &[(String, String)]| v.iter().find(|f| f.0 == file).unwrap().1.clone();
        assert_ne!(get(&fa), get(&fc), "{file} does not depend on the bounds");
    }
    // the recording draws the slack line and the scenario's tension_min (the robot file's is 0 N, which
    // would not be drawn at all); its tension_max is far above the data, so the tension panel's title
    // names it as off scale rather than flattening the plot with it
    let (rows, blueprint) = recorded_tension_limits(&rrd);
    assert!(rows.len() >= 3, "{rows:?}");
    for r in rows {
        assert_eq!(r, vec![0.0, MIN_N]);
    }
    let off = format!("tension_max {MAX_N} N, off scale");
    assert!(blueprint.contains(&off), "the blueprint does not say {off:?}");
    assert!(
        !blueprint.contains("tension_max 200 N"),
        "the robot file's 200 N reached the recording"
    );
    let _ = std::fs::remove_dir_all(&d);
}

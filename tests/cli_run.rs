//! `taut run`, `taut check` and `taut sweep` from the outside, with the numbers cross-checked by
//! routes independent of the simulator (the model's own tensions along the plan, integration of
//! logged velocities, determinism across shards).

mod common;

use std::path::PathBuf;
use std::process::Command;
use taut_planner::path::Path as _;

fn taut() -> Command {
    Command::new(env!("CARGO_BIN_EXE_taut"))
}

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

fn tmpdir(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("taut-run-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

fn json(out: &std::process::Output) -> serde_json::Value {
    serde_json::from_slice(&out.stdout).unwrap_or_else(|e| {
        panic!(
            "{e}: {}\n{}",
            String::from_utf8_lossy(&out.stdout),
            String::from_utf8_lossy(&out.stderr)
        )
    })
}

#[test]
fn run_without_a_file_runs_the_embedded_t1_and_reports_the_documented_fields() {
    let out = taut().args(["run", "--json"]).output().unwrap();
    assert_eq!(
        out.status.code(),
        Some(0),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let v = json(&out);
    for k in [
        "passed",
        "tf_s",
        "tracking_error_max_m",
        "tracking_error_rms_m",
        "tension_min_n",
        "tension_max_n",
        "slack_events",
        "torque_max_nm",
        "steps",
        "wall_s",
        "real_time_factor",
        "checks",
    ] {
        assert!(v.get(k).is_some(), "missing {k}");
    }
    assert_eq!(v["passed"], true);
    assert!(v["slack_events"].as_array().unwrap().is_empty());
    let (max, rms) = (
        v["tracking_error_max_m"].as_f64().unwrap(),
        v["tracking_error_rms_m"].as_f64().unwrap(),
    );
    assert!(rms <= max && max < 1e-3, "{rms} {max}");
    // steps x dt covers the motion plus the settle time
    let steps = v["steps"].as_f64().unwrap();
    let sim_time = v["sim_time_s"].as_f64().unwrap();
    assert!(
        (steps * v["dt_s"].as_f64().unwrap() - sim_time).abs() < 2e-4,
        "{steps} steps, {sim_time} s"
    );
    assert!(sim_time >= v["tf_s"].as_f64().unwrap());
    for c in v["checks"].as_array().unwrap() {
        assert!(
            c.get("name").is_some()
                && c.get("passed").is_some()
                && c.get("value").is_some()
                && c.get("limit").is_some()
        );
    }
}

#[test]
fn too_fast_t1_goes_slack_on_cable_2_where_the_model_predicts() {
    let file = root().join("scenarios/paper_t1_too_fast.toml");
    let out = taut().arg("run").arg(&file).arg("--json").output().unwrap();
    assert_eq!(
        out.status.code(),
        Some(0),
        "{}",
        String::from_utf8_lossy(&out.stdout)
    );
    let v = json(&out);
    let first = &v["slack_events"][0];
    assert_eq!(first["cable"], 2);
    let t_sim = first["start_s"].as_f64().unwrap();
    // independent prediction: the rigid model's tension of cable 2 along the plan (eq. 4)
    let sc = taut::Scenario::load(&file).unwrap();
    let plan = sc.plan().unwrap();
    let t_model = (0..100_000)
        .map(|k| plan.tf_s * k as f64 / 99_999.0)
        .find(|&t| {
            let p = plan.sample(t);
            sc.robot.tensions(p.x, p.xd, p.xdd).unwrap()[1] < 0.0
        })
        .expect("the model predicts slack");
    assert!(
        (t_sim - t_model).abs() < 0.01,
        "simulated slack at {t_sim} s, model predicts {t_model} s"
    );
}

#[test]
fn a_failed_check_exits_1_and_names_the_check() {
    let d = tmpdir("fail");
    let text = std::fs::read_to_string(root().join("scenarios/paper_t1_line.toml")).unwrap();
    let text = text
        .replace("../assets/", &format!("{}/assets/", root().display()))
        .replace("tracking_error_max_m = 1.0e-4", "tracking_error_max_m = 1.0e-9");
    let f = d.join("strict.toml");
    std::fs::write(&f, text).unwrap();
    let out = taut().arg("run").arg(&f).arg("--json").output().unwrap();
    assert_eq!(out.status.code(), Some(1));
    let v = json(&out);
    assert_eq!(v["passed"], false);
    let failed: Vec<_> = v["checks"]
        .as_array()
        .unwrap()
        .iter()
        .filter(|c| c["passed"] == false)
        .collect();
    assert_eq!(failed.len(), 1);
    assert_eq!(failed[0]["name"], "tracking_error_max_m");
}

#[test]
fn run_csv_has_one_row_per_tick_and_positions_integrate_the_velocities() {
    let d = tmpdir("csv");
    let f = d.join("t2.csv");
    let out = taut()
        .arg("run")
        .arg(root().join("scenarios/paper_t2_circle.toml"))
        .arg("--csv")
        .arg(&f)
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(0));
    let text = std::fs::read_to_string(&f).unwrap();
    let mut lines = text.lines();
    let header: Vec<&str> = lines.next().unwrap().split(',').collect();
    let col = |name: &str| {
        header
            .iter()
            .position(|h| *h == name)
            .unwrap_or_else(|| panic!("no column {name}"))
    };
    let rows: Vec<Vec<f64>> = lines
        .map(|l| l.split(',').map(|x| x.parse().unwrap()).collect())
        .collect();
    let (t, x, xd) = (col("time_s"), col("true_x_m"), col("true_xd_mps"));
    // one row per 1 ms control tick
    for w in rows.windows(2) {
        assert!((w[1][t] - w[0][t] - 1e-3).abs() < 1e-9);
    }
    // the logged true position is the integral of the logged true velocity (trapezoid, 1 ms)
    let mut xi = rows[0][x];
    let mut worst: f64 = 0.0;
    for w in rows.windows(2) {
        xi += 0.5 * (w[0][xd] + w[1][xd]) * (w[1][t] - w[0][t]);
        worst = worst.max((xi - w[1][x]).abs());
    }
    assert!(
        worst < 2e-5,
        "position drifts {worst} m from the integrated velocity"
    );
    for name in [
        "tension1_n",
        "tension2_n",
        "motor_torque1_nm",
        "motor_torque2_nm",
        "pulley_angle1_rad",
        "pulley_angle2_rad",
        "phi1_rad",
        "phi2r_rad",
        "encoder_x_m",
        "planned_x_m",
    ] {
        col(name);
    }
}

#[test]
fn check_runs_the_library_and_writes_well_formed_junit() {
    let d = tmpdir("junit");
    let j = d.join("junit.xml");
    let out = taut()
        .arg("check")
        .arg(root().join("scenarios"))
        .arg("--junit")
        .arg(&j)
        .output()
        .unwrap();
    assert_eq!(
        out.status.code(),
        Some(0),
        "{}",
        String::from_utf8_lossy(&out.stdout)
    );
    let xml = std::fs::read_to_string(&j).unwrap();
    let doc = roxmltree::Document::parse(&xml).expect("well-formed XML");
    let cases = doc.descendants().filter(|n| n.has_tag_name("testcase")).count();
    assert_eq!(cases, common::library_scenario_count());
    assert!(doc
        .descendants()
        .all(|n| !n.has_tag_name("failure") && !n.has_tag_name("error")));
}

#[test]
fn check_reports_a_bad_file_as_an_error_case() {
    let d = tmpdir("junit-bad");
    let j = d.join("junit.xml");
    let out = taut()
        .arg("check")
        .arg(root().join("scenarios/paper_t1_line.toml"))
        .arg(root().join("tests/bad/11_negative_speed_limit.toml"))
        .arg("--junit")
        .arg(&j)
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(2));
    let xml = std::fs::read_to_string(&j).unwrap();
    let doc = roxmltree::Document::parse(&xml).unwrap();
    assert_eq!(doc.descendants().filter(|n| n.has_tag_name("error")).count(), 1);
    assert_eq!(
        doc.descendants().filter(|n| n.has_tag_name("testcase")).count(),
        2
    );
}

#[test]
fn sweep_shards_concatenate_to_the_whole_sweep() {
    let d = tmpdir("sweep");
    let args = |extra: &[&str], out: &PathBuf| {
        let mut c = taut();
        c.arg("sweep")
            .arg(root().join("scenarios/paper_t2_circle.toml"))
            .args([
                "--vary",
                "controller.payload_mass_kg=1.6..2.4:3",
                "--vary",
                "sim.settle_s=0.1..0.2:2",
            ])
            .args(extra)
            .arg("--csv")
            .arg(out);
        c.output().unwrap()
    };
    let whole = d.join("whole.csv");
    args(&[], &whole);
    let (a, b) = (d.join("a.csv"), d.join("b.csv"));
    args(&["--shard", "1/2"], &a);
    args(&["--shard", "2/2"], &b);
    let strip_timing = |s: String| -> Vec<String> { s.lines().map(String::from).collect() };
    let whole = strip_timing(std::fs::read_to_string(&whole).unwrap());
    let mut joined = strip_timing(std::fs::read_to_string(&a).unwrap());
    joined.extend(strip_timing(std::fs::read_to_string(&b).unwrap()));
    assert_eq!(whole.len(), 1 + 6);
    // the simulation is deterministic, so the slices reproduce the whole sweep exactly
    assert_eq!(whole, joined);
    // and the grid is what was asked for
    let masses: Vec<f64> = whole[1..]
        .iter()
        .map(|l| l.split(',').nth(1).unwrap().parse().unwrap())
        .collect();
    assert_eq!(masses, vec![1.6, 1.6, 2.0, 2.0, 2.4, 2.4]);
}

#[test]
fn the_scenario_library_covers_the_paths_and_plans_within_bounds() {
    let mut kinds = std::collections::BTreeSet::new();
    let mut free_cables = std::collections::BTreeSet::new();
    for e in std::fs::read_dir(root().join("scenarios")).unwrap() {
        let p = e.unwrap().path();
        let sc = taut::Scenario::load(&p).unwrap();
        if sc.robot.arm().is_none() && sc.chain.is_none() {
            free_cables.insert(sc.robot.cable_count());
        }
        kinds.insert(sc.request.path.kind());
        if sc.chain.is_some() {
            // a payload on a passive chain: the chain planner's plan, verified
            assert!(sc.plan_chain().unwrap().verification.ok, "{}", p.display());
            continue;
        }
        if sc.body.is_some() {
            // a rigid body: the body planner's plan, verified
            assert!(sc.plan_body().unwrap().verification.ok, "{}", p.display());
            continue;
        }
        let plan = sc.plan().unwrap();
        if !sc.request.settings.allow_violation {
            assert!(plan.verification.ok, "{}", p.display());
        }
        assert!(plan.request.path.length() > 0.0);
    }
    for k in ["line", "arc", "waypoints", "spline"] {
        assert!(kinds.contains(k), "no scenario with a {k} path");
    }
    // point payloads without an arm on 2, 3 and 4 cables
    assert_eq!(free_cables.into_iter().collect::<Vec<_>>(), vec![2, 3, 4]);
}

#[test]
fn a_run_beyond_the_step_cap_is_refused_up_front_with_the_key_and_the_count() {
    // `sim.dt_s = 1e-9` is a valid value, but T1 would take 1.454e9 physics steps (hours):
    // refused before simulating anything, exit 2, nothing written
    let d = tmpdir("cap");
    let text = std::fs::read_to_string(root().join("scenarios/paper_t1_line.toml"))
        .unwrap()
        .replace(
            "robot = \"../assets/",
            &format!("robot = \"{}/assets/", root().display()),
        );
    let text = if text.contains("[sim]") {
        text.replace("[sim]", "[sim]\ndt_s = 1e-9\ncontrol_rate_hz = 1000.0")
    } else {
        format!("{text}\n[sim]\ndt_s = 1e-9\n")
    };
    let f = d.join("tiny_step.toml");
    std::fs::write(&f, text).unwrap();
    let csv = d.join("out.csv");
    let out = taut()
        .args(["run".as_ref(), f.as_os_str(), "--csv".as_ref(), csv.as_os_str()])
        .output()
        .unwrap();
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "{err}");
    assert!(
        err.contains("`sim.dt_s` = 0.000000001")
            && err.contains("1.454e9")
            && err.contains("--allow-long-run"),
        "{err}"
    );
    assert!(!csv.exists());
    let _ = std::fs::remove_dir_all(&d);
}

/// Ctrl-C during a long run: the run ends at the next control tick, exit 130, a message with the
/// simulated time reached, and neither the CSV nor the Rerun file (nor its temporary) is written.
#[test]
fn ctrl_c_ends_a_run_cleanly_and_writes_nothing() {
    let d = tmpdir("sigint");
    let (csv, rrd) = (d.join("out.csv"), d.join("out.rrd"));
    // T1 at 0.2 us steps: 7.3e6 physics steps, about 20 s of wall time (under the step cap)
    let child = taut()
        .args([
            "run".as_ref(),
            root().join("scenarios/paper_t1_line.toml").as_os_str(),
            "--set".as_ref(),
            "sim.dt_s=2e-7".as_ref(),
            "--csv".as_ref(),
            csv.as_os_str(),
            "--rrd".as_ref(),
            rrd.as_os_str(),
        ])
        .stdout(std::process::Stdio::piped())
        .stderr(std::process::Stdio::piped())
        .spawn()
        .unwrap();
    // well after planning (tens of ms), well before the end
    std::thread::sleep(std::time::Duration::from_secs(3));
    // SAFETY: kill(2) on our own child's pid
    assert_eq!(unsafe { libc::kill(child.id() as libc::pid_t, libc::SIGINT) }, 0);
    let out = child.wait_with_output().unwrap();
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(130), "{err}");
    assert!(
        err.contains("interrupted (Ctrl-C) at t = ") && err.contains("nothing written"),
        "{err}"
    );
    let left: Vec<_> = std::fs::read_dir(&d)
        .unwrap()
        .map(|e| e.unwrap().file_name())
        .collect();
    assert!(left.is_empty(), "files left behind: {left:?}");
    let _ = std::fs::remove_dir_all(&d);
}

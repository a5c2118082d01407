//! `taut plan` of a rigid body, checked by independent routes: every sample of the timed CSV
//! satisfies Newton-Euler for the platform (written here from the robot file's numbers, not the
//! model's code) with the tensions it reports, inside the bounds; the duration is the library's
//! `plan_body` on the same pose path; the JSON has the point payload's keys; the scenarios of
//! `scenarios/` plan, and the turning line is slower than the same line at a constant
//! orientation because of the moment. Bad input is exit 2 with the reason.

mod common;

use common::*;
use nalgebra::{Matrix2, Vector2};
use std::path::{Path, PathBuf};
use std::time::Duration;

const LIMIT: Duration = Duration::from_secs(300);

fn scenario(name: &str) -> PathBuf {
    root().join(format!("scenarios/{name}.toml"))
}

/// The numbers of a body robot file, read from its TOML.
struct Platform {
    exits: Vec<Vector2<f64>>,
    attach: Vec<Vector2<f64>>,
    mass: f64,
    inertia: f64,
    com: Vector2<f64>,
    gravity: Vector2<f64>,
    bounds: (f64, f64),
}

fn pair(v: &toml::Value) -> Vector2<f64> {
    let a = v.as_array().unwrap();
    Vector2::new(a[0].as_float().unwrap(), a[1].as_float().unwrap())
}

fn platform(scenario: &Path) -> Platform {
    let sc: toml::Table = toml::from_str(&std::fs::read_to_string(scenario).unwrap()).unwrap();
    let file = scenario.parent().unwrap().join(sc["robot"].as_str().unwrap());
    let t: toml::Table = toml::from_str(&std::fs::read_to_string(file).unwrap()).unwrap();
    let p = t["payload"].as_table().unwrap();
    let cables = t["cables"].as_array().unwrap();
    let gravity = match &t["gravity_mps2"] {
        toml::Value::Float(g) => Vector2::new(0.0, -g),
        v => pair(v),
    };
    let l = t["limits"].as_table().unwrap();
    Platform {
        exits: cables.iter().map(|c| pair(&c["exit_point_m"])).collect(),
        attach: cables.iter().map(|c| pair(&c["attachment_body_m"])).collect(),
        mass: p["mass_kg"].as_float().unwrap(),
        inertia: p["inertia_kgm2"].as_float().unwrap(),
        com: pair(&p["com_body_m"]),
        gravity,
        bounds: (
            l["tension_min_n"].as_float().unwrap(),
            l["tension_max_n"].as_float().unwrap(),
        ),
    }
}

fn plan(args: &[&str], file: &Path) -> std::process::Output {
    let out = run_within(taut().arg("plan").arg(file).args(args), LIMIT);
    assert_eq!(out.status.code(), Some(0), "{}: {}", file.display(), stderr(&out));
    out
}

fn json(file: &Path, extra: &[&str]) -> serde_json::Value {
    let mut args = vec!["--json"];
    args.extend(extra);
    serde_json::from_slice(&plan(&args, file).stdout).unwrap()
}

/// The timed CSV's rows by column name.
fn timed(file: &Path, dir: &Path) -> (Vec<String>, Vec<Vec<f64>>) {
    let csv = dir.join("p.csv");
    plan(&["--csv", csv.to_str().unwrap(), "--rate-hz", "500"], file);
    let text = std::fs::read_to_string(dir.join("p.timed.csv")).unwrap();
    let mut lines = text.lines().filter(|l| !l.starts_with('#'));
    let header: Vec<String> = lines.next().unwrap().split(',').map(String::from).collect();
    let rows = lines
        .map(|l| l.split(',').map(|v| v.parse::<f64>().unwrap()).collect())
        .collect();
    (header, rows)
}

/// The largest Newton-Euler residual over the rows (force in N, moment in N m, relative to the
/// weight plus the tensions), and the largest excursion out of the bounds, N.
fn newton_euler(p: &Platform, header: &[String], rows: &[Vec<f64>]) -> (f64, f64) {
    let col = |n: &str| {
        header
            .iter()
            .position(|h| h == n)
            .unwrap_or_else(|| panic!("no column {n}"))
    };
    let m = p.exits.len();
    let (x, y, phi) = (col("x_m"), col("y_m"), col("orientation_rad"));
    let (xd, yd, phid) = (col("xd_mps"), col("yd_mps"), col("orientation_rate_radps"));
    let (xdd, ydd, phidd) = (col("xdd_mps2"), col("ydd_mps2"), col("orientation_accel_radps2"));
    let tcol: Vec<usize> = (1..=m).map(|i| col(&format!("tension{i}_n"))).collect();
    let (mut worst, mut out) = (0.0f64, 0.0f64);
    for r in rows {
        let (s, c) = r[phi].sin_cos();
        let rot = Matrix2::new(c, -s, s, c);
        let origin = Vector2::new(r[x], r[y]);
        let cg = rot * p.com;
        let (w, alpha) = (r[phid], r[phidd]);
        // acceleration of the centre of mass: a_O + alpha k x c - w^2 c
        let a_g = Vector2::new(r[xdd], r[ydd]) + alpha * Vector2::new(-cg.y, cg.x) - w * w * cg;
        let (mut force, mut moment, mut scale) = (Vector2::zeros(), 0.0, 0.0);
        for i in 0..m {
            let at = origin + rot * p.attach[i];
            let u = (p.exits[i] - at).normalize();
            let t = r[tcol[i]];
            let f = t * u;
            force += f;
            let arm = at - (origin + cg);
            moment += arm.x * f.y - arm.y * f.x;
            scale += t.abs();
            out = out.max(p.bounds.0 - t).max(t - p.bounds.1);
        }
        let scale = scale + p.mass * p.gravity.norm() + 1.0;
        let rf = (force + p.mass * p.gravity - p.mass * a_g).norm() / scale;
        let rm = (moment - p.inertia * alpha).abs() / scale;
        worst = worst.max(rf).max(rm);
        let _ = (xd, yd);
    }
    (worst, out)
}

#[test]
fn the_timed_plan_satisfies_newton_euler_with_its_tensions() {
    for name in [
        "kntu_vertical_line",
        "kntu_vertical_rotation",
        "kntu_horizontal_turning_line",
        "suspended_3cable_waypoints",
    ] {
        let d = tmpdir("plan-body", name);
        let file = scenario(name);
        let p = platform(&file);
        let (header, rows) = timed(&file, &d);
        assert!(rows.len() > 20, "{name}: {} rows", rows.len());
        let (worst, out) = newton_euler(&p, &header, &rows);
        // the rates: central differences of the pose against the reported velocity
        let col = |n: &str| header.iter().position(|h| h == n).unwrap();
        let (t, x, xd, phi, phid) = (
            col("time_s"),
            col("x_m"),
            col("xd_mps"),
            col("orientation_rad"),
            col("orientation_rate_radps"),
        );
        let mut rate_err = 0.0f64;
        let peak = rows
            .iter()
            .map(|r| r[xd].abs().max(r[phid].abs()))
            .fold(0.0, f64::max);
        for w in rows.windows(3) {
            let h = w[2][t] - w[0][t];
            if (w[1][t] - w[0][t] - (w[2][t] - w[1][t])).abs() > 1e-9 {
                continue;
            }
            rate_err = rate_err
                .max(((w[2][x] - w[0][x]) / h - w[1][xd]).abs())
                .max(((w[2][phi] - w[0][phi]) / h - w[1][phid]).abs());
        }
        println!(
            "{name}: {} samples: Newton-Euler residual {worst:.2e} (relative), out of bounds by {out:.2e} N, velocity vs central differences {rate_err:.2e} (peak rate {peak:.3})",
            rows.len()
        );
        assert!(worst < 1e-9, "{name}: Newton-Euler residual {worst}");
        assert!(out < 1e-6, "{name}: a tension leaves the bounds by {out} N");
        assert!(
            rate_err < 2e-2 * peak + 1e-9,
            "{name}: rates {rate_err} vs peak {peak}"
        );
        let _ = std::fs::remove_dir_all(&d);
    }
}

#[test]
fn the_duration_is_the_library_plan_of_the_same_pose_path() {
    use taut_planner::body_plan::{gyration_radius_m, plan_body, BodyLimits, BodyTiming};
    use taut_planner::path::Line;
    use taut_planner::path_spec::PathSpec;
    use taut_planner::pose_path::{Orientation, PosePath};
    let file = scenario("kntu_horizontal_turning_line");
    let robot =
        taut_robot::Robot::load(&root().join("assets/robots/kntu_planar_4cable_horizontal.toml")).unwrap();
    // the scenario's own tension floor, if it sets one
    let sc: toml::Table = toml::from_str(&std::fs::read_to_string(&file).unwrap()).unwrap();
    let robot = match sc.get("limits").and_then(|l| l.get("tension_min_n")) {
        Some(t) => robot.with_bounds(
            taut_robot::TensionBounds::new(t.as_float().unwrap(), robot.params.limits.max_n()).unwrap(),
        ),
        None => robot,
    };
    let rho = gyration_radius_m(&robot.body().unwrap());
    let line = PathSpec::Line(Line {
        start_m: [-0.3, 0.0],
        end_m: [0.3, 0.0],
    });
    let o = Orientation::Linear {
        start_rad: -0.5,
        end_rad: 0.5,
    };
    let path = PosePath::new(&line, &o, rho).unwrap();
    let limits = BodyLimits {
        speed_limit: None,
        acceleration_limit: None,
        grid_points: 1000,
    };
    for (timing, flag) in [
        (BodyTiming::TimeOptimal, "time-optimal"),
        (BodyTiming::Quintic, "quintic"),
    ] {
        let lib = plan_body(&robot, &path, timing, &limits, 10).unwrap();
        let j = json(&file, &["--timing", flag]);
        let tf = j["tf_s"].as_f64().unwrap();
        println!(
            "{flag}: taut plan tf = {tf:.6} s, plan_body {:.6} s",
            lib.duration_s
        );
        assert!(
            (tf - lib.duration_s).abs() <= 1e-12 * tf,
            "{flag}: {tf} vs {}",
            lib.duration_s
        );
        assert_eq!(j["timing"], flag);
        assert_eq!(j["body"]["rotation_length_m"].as_f64().unwrap(), rho);
        assert!(j["verified"].as_bool().unwrap());
    }
}

#[test]
fn the_json_has_the_point_payloads_keys_and_says_the_orientation() {
    let body = json(&scenario("kntu_vertical_rotation"), &[]);
    let point = json(&root().join("scenarios/paper_t1_line.toml"), &[]);
    let keys = |v: &serde_json::Value| v.as_object().unwrap().keys().cloned().collect::<Vec<_>>();
    assert_eq!(keys(&body), keys(&point));
    assert!(point["body"].is_null());
    for k in ["ldd_max", "critical_l", "critical_ldd", "quintic_rule"] {
        assert!(body[k].is_null(), "{k}: {}", body[k]);
    }
    let b = &body["body"];
    assert_eq!(b["orientation_profile"], "linear");
    assert!((b["orientation_start_rad"].as_f64().unwrap() + 0.2).abs() < 1e-12);
    assert!((b["orientation_end_rad"].as_f64().unwrap() - 0.2).abs() < 1e-12);
    // a rotation at a fixed point: the position does not move, the path is rho times the angle
    assert!(body["path_length_m"].as_f64().unwrap() < 1e-12);
    let rho = b["rotation_length_m"].as_f64().unwrap();
    assert!((body["path_length"].as_f64().unwrap() - 0.4 * rho).abs() < 1e-12);
    assert!(b["peak_orientation_rate_radps"].as_f64().unwrap() > 0.0);
    // the moment binds a rotation: a facet with a moment component
    let runs = b["binding_runs"].as_array().unwrap();
    assert!(
        runs.iter()
            .any(|r| r["limit"] == "tension" && r["normal"][2].as_f64().unwrap().abs() > 1e-3),
        "{runs:?}"
    );
}

#[test]
fn the_turning_line_is_slowed_down_by_the_moment() {
    let file = scenario("kntu_horizontal_turning_line");
    let d = tmpdir("plan-body", "constant");
    let text = std::fs::read_to_string(&file).unwrap();
    let robot = root().join("assets/robots/kntu_planar_4cable_horizontal.toml");
    let constant = text
        .replace(
            "orientation_start_rad = -0.5\norientation_end_rad = 0.5",
            "orientation_rad = 0.0",
        )
        .replace(
            "\"../assets/robots/kntu_planar_4cable_horizontal.toml\"",
            &format!("{:?}", robot.display().to_string()),
        );
    assert_ne!(constant, text);
    let c = d.join("constant.toml");
    std::fs::write(&c, constant).unwrap();
    let (turn, flat) = (json(&file, &[]), json(&c, &[]));
    let (t1, t0) = (turn["tf_s"].as_f64().unwrap(), flat["tf_s"].as_f64().unwrap());
    println!(
        "KNTU horizontal, line (-0.3, 0) -> (0.3, 0) m: turning -0.5..0.5 rad {t1:.4} s, at 0 rad {t0:.4} s"
    );
    assert!(t1 > 1.1 * t0, "{t1} vs {t0}");
    let runs = turn["body"]["binding_runs"].as_array().unwrap();
    assert!(runs
        .iter()
        .any(|r| r["limit"] == "tension" && r["normal"][2].as_f64().unwrap().abs() > 1e-3));
    let _ = std::fs::remove_dir_all(&d);
}

#[test]
fn the_figures_draw_the_tensions_the_profile_and_the_platform() {
    let d = tmpdir("plan-body", "plots");
    let file = scenario("kntu_vertical_line");
    plan(&["--plots", d.to_str().unwrap()], &file);
    for f in ["tensions.svg", "profile.svg", "scene.svg"] {
        assert!(d.join(f).exists(), "{f}");
    }
    let scene = std::fs::read_to_string(d.join("scene.svg")).unwrap();
    assert_eq!(scene.matches("class=\"platform\"").count(), 9);
    assert_eq!(scene.matches("class=\"attachment\"").count(), 36);
    let tensions = std::fs::read_to_string(d.join("tensions.svg")).unwrap();
    assert_eq!(
        tensions.matches("class=\"series\"").count(),
        4,
        "one line per cable"
    );
    let _ = std::fs::remove_dir_all(&d);
}

fn refused(cmd: &mut std::process::Command, needles: &[&str]) {
    let out = run_within(cmd, LIMIT);
    let err = stderr(&out);
    assert_eq!(out.status.code(), Some(2), "{err}");
    assert!(!err.contains("panicked"), "{err}");
    for n in needles {
        assert!(err.contains(n), "lacks {n:?}: {err}");
    }
}

#[test]
fn what_means_nothing_for_a_body_is_refused_with_the_reason() {
    let file = scenario("kntu_vertical_line");
    let d = tmpdir("plan-body", "refused");
    refused(
        taut().arg("plan").arg(&file).args(["--timing", "rate-limited"]),
        &["planner.timing", "\"quintic\", \"time-optimal\" or \"smooth\""],
    );
    // a sweep of a key that means nothing for a body's planner: refused naming the key and why
    refused(
        taut()
            .arg("sweep")
            .arg(&file)
            .args(["--vary", "planner.time_scale=0.9..1.1:2"]),
        &["kntu_vertical_line.toml", "planner.time_scale", "rigid body"],
    );
    refused(
        taut()
            .arg("sew")
            .arg(root().join("assets/robots/padova_2cable.toml"))
            .args(["--orientation-rad", "0.1"]),
        &["--orientation-rad", "has no orientation"],
    );
    let robot = root().join("assets/robots/kntu_planar_4cable_vertical.toml");
    for bad in ["0.5..-0.5:3", "0..1", "0..1:1", "a..1:3", "0..1:100000"] {
        refused(
            taut()
                .arg("sew")
                .arg(&robot)
                .arg(format!("--orientation-range={bad}")),
            &["--orientation-range", "A..B:N"],
        );
    }
    let _ = std::fs::remove_dir_all(&d);
}

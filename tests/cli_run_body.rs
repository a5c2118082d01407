//! `taut run` of a rigid body, checked by routes outside the run's summary: the CSV's orientation
//! columns start and end at the orientations the scenario file names, the simulated body ends
//! where the plan does, each row's error is planned minus true, the JSON's orientation error is
//! the largest of the rows', the JSON has a point run's keys; the text names the orientation
//! error; the point controller's terms the body law lacks are exit 2 naming the key.

mod common;

use common::*;
use std::time::Duration;

const LIMIT: Duration = Duration::from_secs(300);

fn column(header: &[&str], name: &str) -> usize {
    header
        .iter()
        .position(|h| *h == name)
        .unwrap_or_else(|| panic!("no column {name}: {header:?}"))
}

#[test]
fn a_body_run_writes_its_orientation_and_reaches_the_planned_pose() {
    let file = root().join("scenarios/kntu_vertical_rotation.toml");
    let d = tmpdir("run-body", "rotation");
    let (csv, plots) = (d.join("run.csv"), d.join("plots"));
    let out = run_within(
        taut()
            .arg("run")
            .arg(&file)
            .arg("--json")
            .arg("--csv")
            .arg(&csv)
            .arg("--plots")
            .arg(&plots),
        LIMIT,
    );
    assert_eq!(out.status.code(), Some(0), "{}", stderr(&out));
    let json: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    let text = std::fs::read_to_string(&csv).unwrap();
    let mut lines = text.lines();
    let header: Vec<&str> = lines.next().unwrap().split(',').collect();
    let rows: Vec<Vec<f64>> = lines
        .map(|l| l.split(',').map(|v| v.parse().unwrap()).collect())
        .collect();
    assert!(rows.len() > 100, "{} rows", rows.len());
    assert!(
        rows.iter().all(|r| r.len() == header.len()),
        "rows cut unlike the header"
    );
    let (phi, planned, error) = (
        column(&header, "orientation_rad"),
        column(&header, "planned_orientation_rad"),
        column(&header, "orientation_error_rad"),
    );
    // the scenario file: from -0.2 rad to 0.2 rad at the centre
    let (first, last) = (&rows[0], rows.last().unwrap());
    assert!((first[planned] + 0.2).abs() < 1e-9, "{}", first[planned]);
    assert!((last[planned] - 0.2).abs() < 1e-9, "{}", last[planned]);
    assert!(
        (last[phi] - 0.2).abs() < 1e-3,
        "the body ends at {} rad",
        last[phi]
    );
    let (x, y) = (column(&header, "true_x_m"), column(&header, "true_y_m"));
    assert!(
        last[x].hypot(last[y]) < 1e-3,
        "the body ends at ({}, {}) m",
        last[x],
        last[y]
    );
    for r in &rows {
        assert!((r[error] - (r[planned] - r[phi])).abs() < 1e-12, "{r:?}");
    }
    let worst = rows.iter().map(|r| r[error].abs()).fold(0.0, f64::max);
    let max = json["orientation_error_max_rad"].as_f64().unwrap();
    let rms = json["orientation_error_rms_rad"].as_f64().unwrap();
    assert!(worst <= max * (1.0 + 1e-9) + 1e-15, "rows {worst}, json {max}");
    assert!(worst >= 0.5 * max, "rows {worst}, json {max}");
    assert!(rms > 0.0 && rms <= max, "{rms} {max}");
    assert_eq!(json["tension_min_n"].as_array().unwrap().len(), 4);
    for f in ["tensions.svg", "orientation_error.svg", "tracking_error.svg"] {
        assert!(plots.join(f).is_file(), "no {f}");
    }
    let text = run_within(taut().arg("run").arg(&file), LIMIT);
    let text = String::from_utf8_lossy(&text.stdout);
    assert!(text.contains("orientation  error max"), "{text}");
    let _ = std::fs::remove_dir_all(&d);
}

#[test]
fn a_body_run_has_the_keys_of_a_point_run() {
    let keys = |file: &str| -> Vec<String> {
        let out = run_within(taut().arg("run").arg(root().join(file)).arg("--json"), LIMIT);
        assert!(out.status.code().is_some_and(|c| c < 2), "{}", stderr(&out));
        let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
        v.as_object().unwrap().keys().cloned().collect()
    };
    assert_eq!(
        keys("scenarios/suspended_3cable_waypoints.toml"),
        keys("scenarios/point_mass_3cable_line.toml")
    );
}

#[test]
fn the_point_controllers_terms_are_refused_for_a_body_naming_the_key() {
    // integral action is a key of the computed-torque structure (a body's law): the scenario
    // chooses that structure, beside the library's robot file
    let d = tmpdir("run-body", "point-terms");
    let text = std::fs::read_to_string(root().join("scenarios/kntu_vertical_line.toml")).unwrap();
    let robot = root().join("assets/robots/kntu_planar_4cable_vertical.toml");
    let text = text.replace(
        "../assets/robots/kntu_planar_4cable_vertical.toml",
        &robot.display().to_string(),
    ) + "\n[controller]\nstructure = \"computed_torque\"\n";
    let file = d.join("kntu_vertical_line.toml");
    std::fs::write(&file, text).unwrap();
    for key in [
        "controller.ki_per_s3=1.0",
        "controller.delay_compensation_s=0.001",
        "controller.stretch_damping_ns_per_m=10.0",
    ] {
        let out = run_within(taut().arg("run").arg(&file).args(["--set", key]), LIMIT);
        let err = stderr(&out);
        assert_eq!(out.status.code(), Some(2), "{key}: {err}");
        let name = key.split('=').next().unwrap();
        assert!(
            err.contains(name) && err.contains("rigid-body controller"),
            "{err}"
        );
        assert!(!err.contains("panicked"), "{err}");
    }
    let _ = std::fs::remove_dir_all(&d);
}

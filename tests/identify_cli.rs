//! `taut run --rig-log` and `taut identify` from the outside: the log holds what a rig records and
//! nothing else, the fitted robot file reads back, and every bad log is refused with exit 2, a
//! message naming the file and what is wrong, and nothing written.

mod common;
use common::{root, snapshot, stderr, taut, tmpdir};

/// A rig log of the 3-cable excitation in `dir` (the fastest of the identification scenarios).
fn log_in(dir: &std::path::Path) -> std::path::PathBuf {
    let log = dir.join("pm3.csv");
    let sc = root().join("scenarios/identification_point_mass_3cable.toml");
    let out = taut()
        .arg("run")
        .arg(&sc)
        .arg("--rig-log")
        .arg(&log)
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(0), "{}", stderr(&out));
    log
}

#[test]
fn the_rig_log_has_only_sensor_columns_and_identify_writes_a_readable_robot_file() {
    let dir = tmpdir("identify", "roundtrip");
    let log = log_in(&dir);
    let text = std::fs::read_to_string(&log).unwrap();
    let header = text.lines().find(|l| !l.starts_with('#')).unwrap();
    let mut want = vec!["time_s".to_string()];
    want.extend((1..=3).map(|i| format!("motor_torque{i}_nm")));
    want.extend((1..=3).map(|i| format!("motor_encoder{i}_counts")));
    assert_eq!(header, want.join(","));
    // the counts are whole numbers
    for line in text.lines().filter(|l| !l.starts_with('#')).skip(1).take(500) {
        for c in line.split(',').skip(4) {
            let v: f64 = c.parse().unwrap();
            assert_eq!(v, v.round(), "{line}");
        }
    }
    let robot = root().join("assets/robots/point_mass_3cable.toml");
    let fitted = dir.join("fitted.toml");
    let out = taut()
        .arg("identify")
        .arg(&log)
        .arg("--robot")
        .arg(&robot)
        .arg("--out")
        .arg(&fitted)
        .arg("--json")
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(0), "{}", stderr(&out));
    let j: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    let mass = j["estimates"]
        .as_array()
        .unwrap()
        .iter()
        .find(|e| e["key"] == "payload.mass_kg")
        .unwrap()["value"]
        .as_f64()
        .unwrap();
    let back = taut_robot::Robot::load(&fitted).unwrap();
    assert_eq!(back.params.payload.mass_kg, mass);
    // the fitted file is a robot file every command takes
    let out = taut()
        .arg("sew")
        .arg(&fitted)
        .args(["--nx", "4", "--ny", "4"])
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(0), "{}", stderr(&out));
    // never over an input
    let before = snapshot(&dir);
    let out = taut()
        .arg("identify")
        .arg(&log)
        .arg("--robot")
        .arg(&robot)
        .arg("--out")
        .arg(&log)
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(2));
    assert_eq!(snapshot(&dir), before);
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn bad_logs_are_refused_with_exit_2_and_a_reason() {
    let dir = tmpdir("identify", "bad");
    let log = log_in(&dir);
    let text = std::fs::read_to_string(&log).unwrap();
    let robot3 = root().join("assets/robots/point_mass_3cable.toml");
    let lines: Vec<&str> = text.lines().collect();
    let header_at = lines.iter().position(|l| !l.starts_with('#')).unwrap();
    let swap_rows = {
        let mut l = lines.clone();
        l.swap(header_at + 10, header_at + 11);
        l.join("\n")
    };
    let cases: Vec<(&str, String, &std::path::Path, &str)> = vec![
        (
            "missing_column",
            text.replace("motor_encoder2_counts", "encoder2"),
            &robot3,
            "missing column `motor_encoder2_counts`",
        ),
        (
            "time_backwards",
            swap_rows,
            &robot3,
            "time must increase strictly",
        ),
        (
            "too_short",
            lines[..header_at + 300].join("\n"),
            &robot3,
            "too short",
        ),
        (
            "not_a_number",
            text.replacen(",0,0,0\n", ",0,x,0\n", 1),
            &robot3,
            "is not a finite number",
        ),
        (
            "no_counts_per_rev",
            text.replace("# motor_encoder_counts_per_rev", "# motor_counts"),
            &robot3,
            "motor_encoder_counts_per_rev",
        ),
    ];
    let four = root().join("assets/robots/point_mass_4cable.toml");
    let mut cases = cases;
    cases.push((
        "wrong_cable_count",
        text.clone(),
        &four,
        "expected 4 (one per cable of the robot)",
    ));
    for (name, body, robot, why) in cases {
        let bad = dir.join(format!("{name}.csv"));
        std::fs::write(&bad, body).unwrap();
        let fitted = dir.join(format!("{name}.toml"));
        let out = taut()
            .arg("identify")
            .arg(&bad)
            .arg("--robot")
            .arg(robot)
            .arg("--out")
            .arg(&fitted)
            .output()
            .unwrap();
        let e = stderr(&out);
        assert_eq!(out.status.code(), Some(2), "{name}: {e}");
        assert!(
            e.contains(why) && e.contains(&format!("{name}.csv")),
            "{name}: {e}"
        );
        assert!(!fitted.exists(), "{name}: nothing written");
    }
    std::fs::remove_dir_all(&dir).ok();
}

//! The commands on a rigid-body robot file (the body part of the feature matrix).

use super::{json, ok, refused, strip_wall, taut, tmpdir};
use crate::common::robots::scenario;
use std::path::Path;

/// The commands on a rigid-body robot file: plan, run (CSV, plots), check and sew take it; the
/// actuator setpoints, the Rerun recording, compare, sweep and robust are refused with the reason.
pub(crate) fn every_command_on_a_body(name: &str, file: &Path, r: &taut_robot::Robot) {
    let m = r.cable_count();
    let d = tmpdir(name);
    let sc = scenario(&d, name, file, r, "[checks]\nslack = \"forbidden\"\n");
    let sc_s = sc.to_str().unwrap();
    let plan = json(&ok(&taut(&["plan", sc_s, "--json"]), &format!("{name} plan")));
    assert_eq!(plan["tension_min_n"].as_array().unwrap().len(), m, "{name}");
    assert_eq!(plan["verified"], true, "{name}");
    let act = d.join("act.csv");
    let out = taut(&["plan", sc_s, "--actuators", act.to_str().unwrap()]);
    refused(&out, name, &["--actuators", "a rigid body's"]);
    assert!(!act.exists(), "{name}");
    let run_csv = d.join("run.csv");
    let a = json(&ok(
        &taut(&["run", sc_s, "--json", "--csv", run_csv.to_str().unwrap()]),
        &format!("{name} run"),
    ));
    let b = json(&ok(&taut(&["run", sc_s, "--json"]), name));
    assert_eq!(strip_wall(a.clone()), strip_wall(b), "{name}: two runs differ");
    assert_eq!(a["slack_events"].as_array().unwrap().len(), 0, "{name}");
    assert!(a["orientation_error_max_rad"].as_f64().is_some(), "{name}: {a}");
    let text = std::fs::read_to_string(&run_csv).unwrap();
    let header: Vec<&str> = text.lines().next().unwrap().split(',').collect();
    assert!(header.ends_with(&[
        "orientation_rad",
        "planned_orientation_rad",
        "orientation_error_rad"
    ]));
    for i in 1..=m {
        let col = header.iter().position(|h| *h == format!("tension{i}_n")).unwrap();
        let min = text
            .lines()
            .skip(1)
            .map(|l| l.split(',').nth(col).unwrap().parse::<f64>().unwrap())
            .fold(f64::INFINITY, f64::min);
        let lo = a["tension_min_n"][i - 1].as_f64().unwrap();
        assert!(
            min >= lo - 1e-9,
            "{name} cable {i}: CSV {min} below the run's minimum {lo}"
        );
    }
    // the run's orientation error is the largest |orientation_error_rad| of the CSV's ticks, and
    // a limit below it fails the check (exit 1) with that value
    let col = header.iter().position(|h| *h == "orientation_error_rad").unwrap();
    let csv_max = text
        .lines()
        .skip(1)
        .map(|l| l.split(',').nth(col).unwrap().parse::<f64>().unwrap().abs())
        .fold(0.0, f64::max);
    let run_max = a["orientation_error_max_rad"].as_f64().unwrap();
    assert!(
        (csv_max - run_max).abs() <= 1e-9 * run_max.max(1e-12),
        "{name}: CSV {csv_max} vs run {run_max}"
    );
    let strict = scenario(
        &d,
        &format!("{name}_strict"),
        file,
        r,
        &format!("[checks]\norientation_error_max_rad = {:e}\n", 0.5 * run_max),
    );
    let out = taut(&["run", strict.to_str().unwrap(), "--json"]);
    assert_eq!(
        out.status.code(),
        Some(1),
        "{name}: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    let failed = json(&String::from_utf8_lossy(&out.stdout));
    let check = failed["checks"]
        .as_array()
        .unwrap()
        .iter()
        .find(|c| c["name"] == "orientation_error_max_rad")
        .unwrap_or_else(|| panic!("{name}: {failed}"));
    assert_eq!(
        (check["passed"].as_bool(), check["value"].as_f64()),
        (Some(false), Some(run_max))
    );
    let rrd = d.join("run.rrd");
    ok(&taut(&["run", sc_s, "--rrd", rrd.to_str().unwrap()]), name);
    let rows = taut_telemetry::read_back(&rrd).unwrap();
    let cables = (0..m)
        .filter(|&i| rows.contains_key(&taut_telemetry::layout::cable(i)))
        .count();
    assert_eq!(cables, m, "{name}: {rows:?}");
    assert!(rows.contains_key(taut_telemetry::layout::BODY_OUTLINE), "{name}");
    ok(
        &taut(&["run", sc_s, "--plots", d.join("run").to_str().unwrap()]),
        name,
    );
    for f in ["tensions.svg", "orientation_error.svg", "scene.svg"] {
        assert!(d.join("run").join(f).is_file(), "{name}: no {f}");
    }
    ok(&taut(&["check", sc_s]), &format!("{name} check"));
    let why = "compare, sweep and robust";
    refused(&taut(&["compare", sc_s]), name, &[why]);
    refused(
        &taut(&["sweep", sc_s, "--vary", "controller.kp_per_s2=300..500:2"]),
        name,
        &[why],
    );
    refused(&taut(&["robust", sc_s, "--samples", "4"]), name, &[why]);
    let sew = json(&ok(
        &taut(&[
            "sew",
            file.to_str().unwrap(),
            "--json",
            "--nx",
            "20",
            "--ny",
            "20",
        ]),
        name,
    ));
    assert!(sew["fraction"].as_f64().unwrap() > 0.0, "{name}");
}

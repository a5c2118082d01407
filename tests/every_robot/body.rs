//! The commands on a rigid-body robot file (the body part of the feature matrix).

use super::{json, ok, strip_wall, taut, tmpdir};
use crate::common::robots::scenario;
use std::path::Path;

/// The commands on a rigid-body robot file: plan, run (CSV, plots, a Rerun file), check, compare,
/// sweep, robust and sew take it; the actuator setpoints hold the body at rest within the drives' limits.
pub(crate) fn every_command_on_a_body(name: &str, file: &Path, r: &taut_robot::Robot) {
    let m = r.cable_count();
    let d = tmpdir(name);
    let sc = scenario(&d, name, file, r, "[checks]\nslack = \"forbidden\"\n");
    let sc_s = sc.to_str().unwrap();
    let plan = json(&ok(&taut(&["plan", sc_s, "--json"]), &format!("{name} plan")));
    assert_eq!(plan["tension_min_n"].as_array().unwrap().len(), m, "{name}");
    assert_eq!(plan["verified"], true, "{name}");
    let act = d.join("act.csv");
    ok(&taut(&["plan", sc_s, "--actuators", act.to_str().unwrap()]), name);
    crate::common::robots::actuators_hold_at_rest(name, &act, r);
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
    studies(name, &d, file, r, sc_s);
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

/// `compare`, `sweep` and `robust` on the body scenario `sc_s` of robot file `file`: the
/// time-optimal timing is no longer than the quintic for the same limits, every verified plan's
/// tensions lie within the scenario's bounds; the sweep's CSV has each run's orientation error;
/// the study's quantiles of the orientation error are ordered.
fn studies(name: &str, d: &Path, file: &Path, r: &taut_robot::Robot, sc_s: &str) {
    let m = r.cable_count();
    let cmp = json(&ok(
        &taut(&["compare", sc_s, "--json"]),
        &format!("{name} compare"),
    ));
    let rows = cmp.as_array().unwrap();
    let timings: Vec<&str> = rows.iter().map(|c| c["timing"].as_str().unwrap()).collect();
    assert_eq!(timings, ["quintic", "time-optimal", "smooth"], "{name}");
    let tf = |k: usize| rows[k]["plan"]["tf_s"].as_f64().unwrap();
    assert!(
        tf(1) <= tf(0) * (1.0 + 1e-9),
        "{name}: time-optimal {} > quintic {}",
        tf(1),
        tf(0)
    );
    // the scenario's floor is max(file's, 2 N); the ceiling the file's
    let (lo, hi) = (r.params.limits.min_n().max(2.0), r.params.limits.max_n());
    for c in rows {
        let p = &c["plan"];
        assert_eq!(p["verified"], true, "{name}: {c}");
        for i in 0..m {
            let (a, b) = (
                p["tension_min_n"][i].as_f64().unwrap(),
                p["tension_max_n"][i].as_f64().unwrap(),
            );
            assert!(
                a >= lo - 1e-6 && b <= hi + 1e-6,
                "{name} {}: cable {i}: {a}..{b}",
                c["timing"]
            );
        }
        assert!(c["orientation_error_max_rad"].as_f64().is_some(), "{name}: {c}");
    }
    let text = ok(&taut(&["compare", sc_s]), &format!("{name} compare"));
    assert!(
        text.contains(&format!("planned tension {m} [N]")),
        "{name}: {text}"
    );
    assert!(
        text.contains("sim max orientation error [mrad]"),
        "{name}: {text}"
    );

    let sweep = d.join("sweep.csv");
    let mass = r.params.payload.mass_kg;
    let vary = format!("plant.payload_mass_kg={:?}..{:?}:2", 0.99 * mass, 1.01 * mass);
    ok(
        &taut(&["sweep", sc_s, "--vary", &vary, "--csv", sweep.to_str().unwrap()]),
        &format!("{name} sweep"),
    );
    let csv = std::fs::read_to_string(&sweep).unwrap();
    let head: Vec<&str> = csv.lines().next().unwrap().split(',').collect();
    let col = head
        .iter()
        .position(|h| *h == "orientation_error_max_rad")
        .unwrap();
    assert_eq!(
        head.iter().filter(|h| h.starts_with("tension_min")).count(),
        m,
        "{name}"
    );
    for row in csv.lines().skip(1) {
        let e: f64 = row.split(',').nth(col).unwrap().parse().unwrap();
        assert!(e.is_finite() && e >= 0.0, "{name}: {row}");
    }

    let unc = scenario(
        d,
        &format!("{name}_uncertain"),
        file,
        r,
        &format!(
            "[uncertainty]\npayload_mass_kg = {{ uniform = [{:?}, {:?}] }}\n",
            0.99 * mass,
            1.01 * mass
        ),
    );
    let robust = json(&ok(
        &taut(&["robust", unc.to_str().unwrap(), "--samples", "4", "--json"]),
        &format!("{name} robust"),
    ));
    assert_eq!(
        robust["per_cable"].as_array().map(|a| a.len()),
        Some(m),
        "{name}: {robust}"
    );
    let q = &robust["orientation_error_max_rad"];
    let (p50, p95) = (q["p50"].as_f64().unwrap(), q["p95"].as_f64().unwrap());
    assert!(0.0 <= p50 && p50 <= p95, "{name}: {q}");
}

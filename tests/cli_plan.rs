//! `taut plan` and `taut sew` from the outside: exit codes, JSON fields, CSV files, and the
//! numbers cross-checked against the library by an independent evaluation.

use std::path::PathBuf;
use std::process::Command;

fn taut() -> Command {
    Command::new(env!("CARGO_BIN_EXE_taut"))
}

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

fn tmpdir(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("taut-test-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

#[test]
fn plan_json_has_the_documented_fields_and_agrees_with_quintic_closed_forms() {
    let out = taut()
        .arg("plan")
        .arg(root().join("scenarios/paper_t1_line.toml"))
        .arg("--json")
        .output()
        .unwrap();
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    for k in [
        "path_length",
        "tf_s",
        "binding",
        "ld_lim",
        "ldd_max",
        "critical_l",
        "critical_ldd",
        "tension_min_n",
        "tension_max_n",
    ] {
        assert!(v.get(k).is_some(), "missing {k}");
    }
    let l = v["path_length"].as_f64().unwrap();
    assert!((l - (0.3f64.powi(2) + 0.6f64.powi(2)).sqrt()).abs() < 1e-12);
    let tf = v["tf_s"].as_f64().unwrap();
    let ldd_max = v["ldd_max"].as_f64().unwrap();
    // eq. 10 when the acceleration bound decides
    assert_eq!(v["binding"], "acceleration");
    assert!((tf - (10.0 * l / (3f64.sqrt() * ldd_max)).sqrt()).abs() < 1e-12);
    assert!(15.0 * l / (8.0 * tf) <= v["ld_lim"].as_f64().unwrap());
    assert!(v["critical_ldd"].as_f64().unwrap() < 0.0);
    let tmin = v["tension_min_n"].as_array().unwrap();
    assert_eq!(tmin.len(), 2);
    assert!(tmin.iter().all(|t| t.as_f64().unwrap() >= 0.0));
}

#[test]
fn plan_text_names_binding_and_tensions() {
    let out = taut()
        .arg("plan")
        .arg(root().join("scenarios/paper_t2_circle.toml"))
        .output()
        .unwrap();
    assert!(out.status.success());
    let s = String::from_utf8_lossy(&out.stdout);
    assert!(s.contains("velocity bound"), "{s}");
    assert!(s.contains("cable 1") && s.contains("cable 2"), "{s}");
}

#[test]
fn plan_csv_writes_envelopes_and_the_timed_plan() {
    let d = tmpdir("csv");
    let f = d.join("t1.csv");
    let out = taut()
        .arg("plan")
        .arg(root().join("scenarios/paper_t1_line.toml"))
        .arg("--csv")
        .arg(&f)
        .output()
        .unwrap();
    assert!(out.status.success());
    let env = std::fs::read_to_string(&f).unwrap();
    let mut lines = env.lines();
    assert!(lines.next().unwrap().starts_with("l,ld_lim,ldd_inf,ldd_sup"));
    assert_eq!(lines.count(), 1000);
    let timed = std::fs::read_to_string(d.join("t1.timed.csv")).unwrap();
    let rows: Vec<Vec<f64>> = timed
        .lines()
        .skip(1)
        .map(|l| l.split(',').map(|x| x.parse().unwrap()).collect())
        .collect();
    // the x column integrates the xd column (trapezoid), an independent check of the sampling
    let mut x = rows[0][4];
    for w in rows.windows(2) {
        x += 0.5 * (w[0][6] + w[1][6]) * (w[1][0] - w[0][0]);
    }
    assert!((x - rows.last().unwrap()[4]).abs() < 1e-5, "{x}");
    assert!((rows.last().unwrap()[4] - 0.3).abs() < 1e-9);
    // no temporary files left behind
    assert_eq!(std::fs::read_dir(&d).unwrap().count(), 2);
}

#[test]
fn sew_reports_a_fraction_between_zero_and_one() {
    let out = taut()
        .args(["sew", "--json", "--nx", "36", "--ny", "56"])
        .arg(root().join("assets/robots/padova_2cable.toml"))
        .output()
        .unwrap();
    assert!(out.status.success());
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    let f = v["fraction"].as_f64().unwrap();
    assert!(f > 0.3 && f < 1.0, "{f}");
}

/// `taut sew SCENARIO` maps the scenario's robot with its `[overrides]`: the 3 kg payload of
/// `t1_heavy_payload` gives the map of a robot file edited by hand to 3 kg, not the 1.977 kg one.
#[test]
fn sew_of_a_scenario_maps_its_overridden_robot() {
    let d = tmpdir("sew-scenario");
    let sew = |file: &std::path::Path| -> serde_json::Value {
        let out = taut()
            .args(["sew", "--json", "--nx", "36", "--ny", "56"])
            .arg(file)
            .output()
            .unwrap();
        assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
        serde_json::from_slice(&out.stdout).unwrap()
    };
    let robot = root().join("assets/robots/padova_2cable.toml");
    let text = std::fs::read_to_string(&robot).unwrap();
    let heavy = d.join("padova_3kg.toml");
    std::fs::write(&heavy, text.replace("mass_kg = 1.977 ", "mass_kg = 3.0 ")).unwrap();
    let (nominal, edited) = (sew(&robot), sew(&heavy));
    let scenario = sew(&root().join("scenarios/t1_heavy_payload.toml"));
    for key in [
        "fraction",
        "fraction_within_tension_max",
        "feasible",
        "slack",
        "overload",
    ] {
        assert_eq!(scenario[key], edited[key], "{key}");
    }
    assert_ne!(
        scenario["fraction_within_tension_max"],
        nominal["fraction_within_tension_max"]
    );
    assert!(scenario["scenario"]
        .as_str()
        .unwrap()
        .ends_with("t1_heavy_payload.toml"));
}

#[test]
fn missing_file_exits_2_with_the_file_named() {
    let out = taut().args(["plan", "no/such/file.toml"]).output().unwrap();
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("no/such/file.toml"));
}

/// The tangent rule's touching point on T1 is the quintic's peak deceleration, `l/L = P(1/2 +
/// sqrt(3)/6)` with `P(tau) = 10 tau^3 - 15 tau^4 + 6 tau^5` (the paper's 0.626 m), within a grid
/// spacing; the text names it; the quintic there decelerates at the reported bound.
#[test]
fn plan_reports_the_tangent_touching_point_at_the_quintic_peak_deceleration() {
    let f = root().join("scenarios/t1_quintic_tangent.toml");
    let out = taut().arg("plan").arg(&f).arg("--json").output().unwrap();
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    let q = &v["quintic_rule"];
    assert_eq!(q["rule"], "tangent");
    assert_eq!(q["touched"], "ldd_inf");
    assert_eq!(q["cable"], 2);
    let (len, tf) = (v["path_length"].as_f64().unwrap(), v["tf_s"].as_f64().unwrap());
    let tau: f64 = 0.5 + 3f64.sqrt() / 6.0;
    let peak = len * (10.0 * tau.powi(3) - 15.0 * tau.powi(4) + 6.0 * tau.powi(5));
    let l = q["l"].as_f64().unwrap();
    assert!(
        (l - peak).abs() <= len / 999.0,
        "touching at {l}, peak deceleration at {peak}"
    );
    assert!((peak - 0.626).abs() < 5e-4);
    // the quintic's deceleration there, l''(t) = L/tf^2 (60 tau - 180 tau^2 + 120 tau^3)
    let t = q["time_s"].as_f64().unwrap() / tf;
    let a = len / (tf * tf) * (60.0 * t - 180.0 * t * t + 120.0 * t.powi(3));
    assert!(
        (a - q["bound"].as_f64().unwrap()).abs() < 1e-6 * a.abs(),
        "{a} vs {}",
        q["bound"]
    );
    let text = taut().arg("plan").arg(&f).output().unwrap();
    let s = String::from_utf8_lossy(&text.stdout);
    assert!(
        s.contains("quintic rule tangent: ldd_inf") && s.contains("cable 2"),
        "{s}"
    );
}

/// `taut compare` lists the quintic with each rule next to the other timings, the rules never
/// slower than the one before.
#[test]
fn compare_lists_the_three_quintic_rules() {
    let out = taut()
        .arg("compare")
        .arg(root().join("scenarios/paper_t1_line.toml"))
        .arg("--json")
        .output()
        .unwrap();
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let rows: Vec<serde_json::Value> = serde_json::from_slice(&out.stdout).unwrap();
    let rules: Vec<_> = rows
        .iter()
        .map(|r| (r["timing"].clone(), r["quintic_rule"].clone()))
        .collect();
    let q = |s: &str| (serde_json::json!("quintic"), serde_json::json!(s));
    assert_eq!(rules[..3], [q("eq10"), q("tangent"), q("exact")]);
    assert!(rows
        .iter()
        .any(|r| r["timing"] == "time-optimal" && r["quintic_rule"].is_null()));
    let tf: Vec<f64> = rows[..3]
        .iter()
        .map(|r| r["plan"]["tf_s"].as_f64().unwrap())
        .collect();
    assert!(tf[1] <= tf[0] && tf[2] <= tf[1], "{tf:?}");
}

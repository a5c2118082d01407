//! `taut plan` on a payload riding a passive chain (tests/data/chain/): the text summary, the
//! JSON object (the `chain` key; a point plan's keys, `null` where meaningless), the timed CSV
//! with one column per joint angle whose angles reproduce the path through the chain's forward
//! kinematics (an independent route: the CSV's joint angles against the scenario's line), and the
//! figures.

mod common;

use common::*;
use std::path::PathBuf;
use std::time::Duration;

const LIMIT: Duration = Duration::from_secs(120);

fn data(name: &str) -> PathBuf {
    root().join("tests/data/chain").join(name)
}

#[test]
fn plan_reports_a_chain_in_text_json_csv_and_figures() {
    let sc = data("hybrid_line.toml");
    let out = run_within(taut().arg("plan").arg(&sc), LIMIT);
    assert_eq!(out.status.code(), Some(0), "{}", stderr(&out));
    let text = String::from_utf8_lossy(&out.stdout).to_string();
    for needle in [
        "chain        3 links, welded body payload",
        "q3 ",
        "verified     yes",
    ] {
        assert!(text.contains(needle), "lacks {needle:?}:\n{text}");
    }
    let out = run_within(taut().arg("plan").arg(&sc).arg("--json"), LIMIT);
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    assert_eq!(v["chain"]["links"], 3);
    assert_eq!(v["chain"]["payload_joint"], "welded");
    assert_eq!(v["timing"], "time-optimal");
    assert!(v["tf_s"].as_f64().unwrap() > 0.0);
    assert!(v["ldd_max"].is_null() && v["body"].is_null());
    let d = tmpdir("plan-chain", "csv");
    let csv = d.join("plan.csv");
    let out = run_within(
        taut()
            .arg("plan")
            .arg(&sc)
            .arg("--csv")
            .arg(&csv)
            .arg("--plots")
            .arg(d.join("figs")),
        LIMIT,
    );
    assert_eq!(out.status.code(), Some(0), "{}", stderr(&out));
    let timed = std::fs::read_to_string(d.join("plan.timed.csv")).unwrap();
    let mut lines = timed.lines();
    let header: Vec<&str> = lines.next().unwrap().split(',').collect();
    let col = |n: &str| {
        header
            .iter()
            .position(|h| *h == n)
            .unwrap_or_else(|| panic!("no {n}"))
    };
    let (q1, q2, q3) = (col("q1_rad"), col("q2_rad"), col("q3_rad"));
    assert!(header.contains(&"tension3_n") && !header.contains(&"q4_rad"));
    // the robot file's chain: base (0, -0.25) m, links 0.35, 0.35, 0.15 m, the platform's origin at
    // the end of link 3; the line runs at y = -0.1 m from x = 0.05 m to 0.15 m
    let mut rows = 0;
    for l in lines {
        let r: Vec<f64> = l.split(',').map(|v| v.parse().unwrap()).collect();
        let x = 0.35 * r[q1].cos() + 0.35 * r[q2].cos() + 0.15 * r[q3].cos();
        let y = -0.25 + 0.35 * r[q1].sin() + 0.35 * r[q2].sin() + 0.15 * r[q3].sin();
        assert!(
            (y + 0.1).abs() < 1e-9 && (0.05 - 1e-9..=0.15 + 1e-9).contains(&x),
            "({x}, {y})"
        );
        // the orientation: link 3's angle plus pi (the welded angle), constant 0
        let phi = (r[q3] + std::f64::consts::PI).sin();
        assert!(phi.abs() < 1e-9, "{phi}");
        rows += 1;
    }
    assert!(rows > 50, "{rows} rows");
    let figs: Vec<String> = std::fs::read_dir(d.join("figs"))
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    for f in ["tensions.svg", "profile.svg", "scene.svg"] {
        assert!(figs.iter().any(|x| x == f), "{figs:?}");
    }
    // the scene on equal scales: metres per pixel the same along x and y (the panel's data range
    // over its size in the SVG, sizes written to 0.1 px)
    let scene = std::fs::read_to_string(d.join("figs/scene.svg")).unwrap();
    let g = &scene[scene.find("<g class=\"panel\"").expect("a panel")..];
    let g = &g[..g.find('>').unwrap()];
    let attr = |name: &str| -> f64 {
        let at = g.find(&format!("{name}=\"")).unwrap() + name.len() + 2;
        g[at..].split('"').next().unwrap().parse().unwrap()
    };
    let mx = (attr("data-x1") - attr("data-x0")) / attr("data-width");
    let my = (attr("data-y1") - attr("data-y0")) / attr("data-height");
    assert!(
        (mx / my - 1.0).abs() < 1e-3,
        "scene scales: {mx} m/px in x, {my} m/px in y"
    );
    let _ = std::fs::remove_dir_all(&d);
}

#[test]
fn plan_times_a_rotation_at_a_fixed_point_and_with_its_tension_rates_bounded() {
    let sc = data("hybrid_rotation.toml");
    let out = run_within(taut().arg("plan").arg(&sc).arg("--json"), LIMIT);
    assert_eq!(out.status.code(), Some(0), "{}", stderr(&out));
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    assert_eq!(v["timing"], "quintic");
    assert_eq!(v["verified"], true);
    let quintic_rate = v["chain"]["peak_tension_rate_n_per_s"]
        .as_array()
        .unwrap()
        .clone();
    let out = run_within(
        taut()
            .arg("plan")
            .arg(&sc)
            .args(["--timing", "rate-limited", "--json"]),
        LIMIT,
    );
    assert_eq!(out.status.code(), Some(0), "{}", stderr(&out));
    let r: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    assert_eq!(r["timing"], "rate-limited");
    assert_eq!(r["verified"], true);
    assert_eq!(r["chain"]["binding_runs"][0]["limit"], "tension_rate");
    // "auto": the tension span per natural period of the chain on its cables (about 50 ms)
    let bound = r["chain"]["tension_rate_bound_n_per_s"].as_f64().unwrap();
    assert!(bound > 99.5 / 0.1 && bound < 99.5 / 0.02, "{bound} N/s");
    let peaks = r["chain"]["peak_tension_rate_n_per_s"].as_array().unwrap();
    assert_eq!((peaks.len(), quintic_rate.len()), (3, 3));
    // the summary's own differences of its evenly spaced tensions, within the bound
    for p in peaks {
        assert!(p.as_f64().unwrap() <= bound * 1.01, "{p} N/s against {bound} N/s");
    }
    assert!(v["chain"]["tension_rate_bound_n_per_s"].is_null());
    // the drives are checked: every torque within its limit
    for (u, l) in r["chain"]["torque_abs_max_nm"]
        .as_array()
        .unwrap()
        .iter()
        .zip(r["chain"]["torque_limit_nm"].as_array().unwrap())
    {
        assert!(u.as_f64().unwrap() <= l.as_f64().unwrap(), "{u} N m, limit {l}");
    }
}

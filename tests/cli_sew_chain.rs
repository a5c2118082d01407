//! `taut sew` of a payload on a passive chain: the library hybrid's map (the JSON's counts and
//! `chain` object against the CSV's rows, each reachable row's joint angles putting the chain's
//! end at its point by the file's link lengths summed here, the feasible rows' tensions within the
//! file's bounds), its total-orientation map (no larger than its map at an orientation it
//! includes), and a pivoted point payload (the paper's arm written as a chain): mapped without an
//! orientation, and `--orientation-rad` / `--orientation-range` refused with the reason (exit 2,
//! nothing written). The classes and tensions themselves are checked in
//! `robot/tests/chain_workspace.rs`.

mod common;

use common::*;
use std::path::Path;
use std::time::Duration;
use taut_robot::chain::ChainParams;
use taut_robot::RobotParams;

const LIMIT: Duration = Duration::from_secs(300);

fn sew(file: &Path, args: &[&str]) -> serde_json::Value {
    let out = run_within(taut().arg("sew").arg(file).arg("--json").args(args), LIMIT);
    assert_eq!(out.status.code(), Some(0), "{}", stderr(&out));
    serde_json::from_slice(&out.stdout).unwrap()
}

/// The CSV's header and its rows as fields.
fn rows(csv: &Path) -> (Vec<String>, Vec<Vec<String>>) {
    let text = std::fs::read_to_string(csv).unwrap();
    let mut lines = text.lines().filter(|l| !l.starts_with('#'));
    let header = lines.next().unwrap().split(',').map(str::to_string).collect();
    let rows = lines
        .map(|l| l.split(',').map(str::to_string).collect())
        .collect();
    (header, rows)
}

#[test]
fn the_hybrids_map_reports_its_classes_joint_angles_and_tensions() {
    let file = root().join("assets/robots/hybrid_3link_welded_3cable.toml");
    let robot = taut_robot::Robot::load(&file).unwrap();
    let chain = robot.params.chain.clone().unwrap();
    let d = tmpdir("sew-chain", "hybrid");
    let (csv, plots) = (d.join("map.csv"), d.join("plots"));
    let j = sew(
        &file,
        &[
            "--nx",
            "30",
            "--ny",
            "28",
            "--csv",
            csv.to_str().unwrap(),
            "--plots",
            plots.to_str().unwrap(),
        ],
    );
    assert_eq!(j["orientation_rad"], 0.0);
    assert_eq!(j["chain"]["links"], 3);
    assert_eq!(j["chain"]["freedom"], 3);
    assert_eq!(j["chain"]["payload_joint"], "welded");
    assert_eq!(j["chain"]["redundant"], false);
    assert!(j["orientations"].is_null());
    let (header, rows) = rows(&csv);
    let want: Vec<&str> = [
        "x_m",
        "y_m",
        "class",
        "joint1_rad",
        "joint2_rad",
        "joint3_rad",
        "tension1_n",
        "tension2_n",
        "tension3_n",
    ]
    .to_vec();
    assert_eq!(header, want);
    assert_eq!(rows.len(), 30 * 28);
    let mut total = 0;
    for class in ["feasible", "slack", "overload", "unreachable", "singular"] {
        let n = rows.iter().filter(|r| r[2] == class).count();
        assert_eq!(j[class].as_u64(), Some(n as u64), "{class}");
        total += n;
    }
    assert_eq!(total, rows.len());
    let feasible = j["feasible"].as_u64().unwrap() as f64;
    assert!((j["fraction_within_tension_max"].as_f64().unwrap() - feasible / 840.0).abs() < 1e-12);
    assert!(feasible > 0.0 && j["unreachable"].as_u64().unwrap() > 0);
    let (lo, hi) = (robot.params.limits.min_n(), robot.params.limits.max_n());
    for r in &rows {
        let v: Vec<f64> = r
            .iter()
            .enumerate()
            .filter(|(k, _)| *k != 2)
            .map(|(_, s)| s.parse().unwrap())
            .collect();
        let (x, y, q, t) = (v[0], v[1], &v[2..5], &v[5..8]);
        if r[2] == "unreachable" {
            assert!(q.iter().all(|a| a.is_nan()));
            continue;
        }
        // the end by the links' lengths summed from the base joint
        let (mut ex, mut ey) = (chain.base_joint_m[0], chain.base_joint_m[1]);
        for (l, a) in chain.links.iter().zip(q) {
            ex += l.length_m * a.cos();
            ey += l.length_m * a.sin();
        }
        assert!(
            (ex - x).hypot(ey - y) < 1e-9,
            "({x}, {y}): the joints reach ({ex}, {ey})"
        );
        // welded at pi to link 3: the platform at orientation 0
        assert!(
            (q[2] + std::f64::consts::PI).sin().abs() < 1e-9 && (q[2] + std::f64::consts::PI).cos() > 0.0
        );
        if r[2] == "feasible" {
            assert!(t.iter().all(|&v| v > lo && v <= hi), "({x}, {y}): {t:?}");
        }
    }
    let svg = std::fs::read_to_string(plots.join("sew.svg")).unwrap();
    assert!(svg.contains("chain base joint"));
    // the total-orientation map over orientations that include 0
    let t = sew(
        &file,
        &["--nx", "30", "--ny", "28", "--orientation-range=-0.2..0.2:5"],
    );
    assert_eq!(t["orientations"]["n"], 5);
    assert_eq!(t["chain"]["freedom"], 3);
    assert!(t["feasible"].as_u64().unwrap() as f64 <= feasible);
    assert!(t["orientations"]["fraction_some"].as_f64().unwrap() >= feasible / 840.0);
    let _ = std::fs::remove_dir_all(&d);
}

#[test]
fn a_pivoted_point_payload_takes_no_orientation() {
    let d = tmpdir("sew-chain", "pivot");
    let text = std::fs::read_to_string(root().join("assets/robots/padova_2cable.toml")).unwrap();
    let mut p = RobotParams::from_toml_str(&text, "padova").unwrap();
    p.chain = Some(ChainParams::from_arm(p.arm.as_ref().unwrap(), p.payload.mass_kg));
    p.arm = None;
    let file = d.join("padova_chain.toml");
    std::fs::write(&file, toml::to_string(&p).unwrap()).unwrap();
    let (csv, plots) = (d.join("out.csv"), d.join("plots"));
    for flag in ["--orientation-rad=0.1", "--orientation-range=-0.1..0.1:3"] {
        let out = run_within(
            taut().arg("sew").arg(&file).args([
                flag,
                "--csv",
                csv.to_str().unwrap(),
                "--plots",
                plots.to_str().unwrap(),
            ]),
            LIMIT,
        );
        let e = stderr(&out);
        assert_eq!(out.status.code(), Some(2), "{flag}: {e}");
        let flag_name = flag.split('=').next().unwrap();
        assert!(
            e.contains(flag_name) && e.contains("free and carries no moment"),
            "{flag}: {e}"
        );
        assert!(!csv.exists() && !plots.exists(), "{flag} wrote a file");
    }
    let j = sew(
        &file,
        &["--nx", "12", "--ny", "16", "--csv", csv.to_str().unwrap()],
    );
    assert!(j["orientation_rad"].is_null());
    assert_eq!(j["chain"]["payload"], "point");
    assert_eq!(j["chain"]["freedom"], 2);
    let (header, rows) = rows(&csv);
    assert_eq!(header[3..5], ["joint1_rad", "joint2_rad"]);
    assert_eq!(rows.len(), 12 * 16);
    let _ = std::fs::remove_dir_all(&d);
}

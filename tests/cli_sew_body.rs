//! `taut sew` of a rigid body: the map at one orientation (symmetric in x for the symmetric KNTU
//! vertical platform at 0 rad, the mirror of the map at `-phi` at `phi`), the total-orientation
//! map (no larger than the map at any of its orientations), one set of JSON keys with the point
//! payload's, the figures. The classes themselves are checked against an LP in
//! `robot/tests/body_workspace.rs`.

mod common;

use common::*;
use std::collections::BTreeMap;
use std::path::Path;
use std::time::Duration;

const LIMIT: Duration = Duration::from_secs(300);

fn sew(file: &Path, args: &[&str]) -> serde_json::Value {
    let out = run_within(taut().arg("sew").arg(file).arg("--json").args(args), LIMIT);
    assert_eq!(out.status.code(), Some(0), "{}", stderr(&out));
    serde_json::from_slice(&out.stdout).unwrap()
}

/// `(x, y) -> third column` of a sew CSV (coordinates in micrometres).
fn cells(csv: &Path) -> BTreeMap<(i64, i64), String> {
    std::fs::read_to_string(csv)
        .unwrap()
        .lines()
        .filter(|l| !l.starts_with('#'))
        .skip(1)
        .map(|l| {
            let f: Vec<&str> = l.split(',').collect();
            let um = |s: &str| (s.parse::<f64>().unwrap() * 1e6).round() as i64;
            ((um(f[0]), um(f[1])), f[2].to_string())
        })
        .collect()
}

fn mirrored(a: &BTreeMap<(i64, i64), String>, b: &BTreeMap<(i64, i64), String>) -> usize {
    a.iter().filter(|((x, y), c)| b.get(&(-x, *y)) != Some(c)).count()
}

#[test]
fn the_symmetric_platform_maps_symmetrically_and_the_total_orientation_map_is_smaller() {
    let robot = root().join("assets/robots/kntu_planar_4cable_vertical.toml");
    let d = tmpdir("sew-body", "kntu");
    let (c0, cp, cm) = (d.join("0.csv"), d.join("p.csv"), d.join("m.csv"));
    let grid = ["--nx", "40", "--ny", "30"];
    let j0 = sew(&robot, &[&grid[..], &["--csv", c0.to_str().unwrap()]].concat());
    sew(
        &robot,
        &[
            &grid[..],
            &["--orientation-rad", "0.25", "--csv", cp.to_str().unwrap()],
        ]
        .concat(),
    );
    sew(
        &robot,
        &[
            &grid[..],
            &["--orientation-rad", "-0.25", "--csv", cm.to_str().unwrap()],
        ]
        .concat(),
    );
    let (m0, mp, mm) = (cells(&c0), cells(&cp), cells(&cm));
    assert_eq!(m0.len(), 1200);
    assert_eq!(mirrored(&m0, &m0), 0, "the map at 0 rad is not symmetric in x");
    assert_eq!(
        mirrored(&mp, &mm),
        0,
        "the map at 0.25 rad is not the mirror of the map at -0.25 rad"
    );
    assert_eq!(j0["orientation_rad"], 0.0);
    let f0 = j0["fraction_within_tension_max"].as_f64().unwrap();
    let (ct, plots) = (d.join("t.csv"), d.join("plots"));
    let jt = sew(
        &robot,
        &[
            &grid[..],
            &[
                "--orientation-range=-0.25..0.25:3",
                "--csv",
                ct.to_str().unwrap(),
                "--plots",
                plots.to_str().unwrap(),
            ],
        ]
        .concat(),
    );
    let all = jt["orientations"]["fraction_all"].as_f64().unwrap();
    let fractions: Vec<f64> = [&m0, &mp, &mm]
        .iter()
        .map(|m| m.values().filter(|c| *c == "feasible").count() as f64 / 1200.0)
        .collect();
    println!(
        "KNTU vertical, 40 x 30: within the bounds at -0.25 / 0 / 0.25 rad {:.4} / {:.4} / {:.4}; at all three {all:.4}, at some {:.4}",
        fractions[2],
        fractions[0],
        fractions[1],
        jt["orientations"]["fraction_some"].as_f64().unwrap()
    );
    assert!((fractions[0] - f0).abs() < 1e-12);
    // a point feasible at all three is feasible at each: the counts of the maps bound it
    let tow = cells(&ct);
    for (k, n) in &tow {
        let feasible = [&m0, &mp, &mm].iter().filter(|m| m[k] == "feasible").count();
        assert_eq!(n.parse::<usize>().unwrap(), feasible, "{k:?}");
    }
    assert!(all <= fractions.iter().copied().fold(1.0, f64::min) + 1e-12);
    assert!(plots.join("orientation_workspace.svg").exists());
    let _ = std::fs::remove_dir_all(&d);
}

#[test]
fn sew_prints_one_set_of_json_keys_for_points_bodies_and_orientation_ranges() {
    let keys = |v: &serde_json::Value| v.as_object().unwrap().keys().cloned().collect::<Vec<_>>();
    let point = sew(
        &root().join("assets/robots/padova_2cable.toml"),
        &["--nx", "8", "--ny", "8"],
    );
    let robot = root().join("assets/robots/suspended_3cable_body.toml");
    let body = sew(&robot, &["--nx", "8", "--ny", "8", "--orientation-rad", "0.1"]);
    let range = sew(
        &robot,
        &["--nx", "8", "--ny", "8", "--orientation-range=0..0.2:3"],
    );
    assert_eq!(keys(&point), keys(&body));
    assert_eq!(keys(&point), keys(&range));
    assert!(point["orientation_rad"].is_null() && point["orientations"].is_null());
    assert!(range["orientation_rad"].is_null() && range["orientations"]["n"] == 3);
}

//! `taut sweep` and `taut robust` on a rigid body, against routes outside the study: a sweep over
//! the payload mass of the suspended three-cable platform (as many cables as degrees of freedom,
//! so its tensions are unique) held near its home pose gives tensions about the static ones,
//! solved here from the robot file's text (`sum T_i u_i = -M g`, `sum T_i (r_i x u_i) = -c x M g`),
//! which scale with the mass; the worst sample of a study replays, with the `--set` the study
//! prints, to the minimum tension the study reported.

mod common;

use common::*;
use std::time::Duration;

const LIMIT: Duration = Duration::from_secs(120);

fn pair(v: &toml::Value) -> [f64; 2] {
    let a = v.as_array().unwrap();
    [a[0].as_float().unwrap(), a[1].as_float().unwrap()]
}

/// The static tensions per kg of payload of the suspended platform at pose `(x, 0)`, N/kg,
/// solved by Cramer's rule from the robot file's text.
fn static_tensions_per_kg(x: [f64; 2]) -> [f64; 3] {
    let file = root().join("assets/robots/suspended_3cable_body.toml");
    let t: toml::Value = toml::from_str(&std::fs::read_to_string(file).unwrap()).unwrap();
    let g = t["gravity_mps2"].as_float().unwrap();
    let c = pair(&t["payload"]["com_body_m"]);
    // columns: the unit vector from attachment to exit, and its moment about the origin x
    let cols: Vec<[f64; 3]> = t["cables"]
        .as_array()
        .unwrap()
        .iter()
        .map(|k| {
            let (a, b) = (pair(&k["exit_point_m"]), pair(&k["attachment_body_m"]));
            let p = [x[0] + b[0], x[1] + b[1]];
            let d = [a[0] - p[0], a[1] - p[1]];
            let n = d[0].hypot(d[1]);
            let u = [d[0] / n, d[1] / n];
            [u[0], u[1], b[0] * u[1] - b[1] * u[0]]
        })
        .collect();
    // per kg: forces (0, g), moment -(c x (0, -g)) = c_x g
    let rhs = [0.0, g, c[0] * g];
    let det = |m: [[f64; 3]; 3]| {
        m[0][0] * (m[1][1] * m[2][2] - m[1][2] * m[2][1]) - m[0][1] * (m[1][0] * m[2][2] - m[1][2] * m[2][0])
            + m[0][2] * (m[1][0] * m[2][1] - m[1][1] * m[2][0])
    };
    // the matrix of the columns, column `j` replaced by the right-hand side if `j` < 3
    let a = |j: usize| -> [[f64; 3]; 3] {
        let mut m = [[0.0; 3]; 3];
        for (k, col) in cols.iter().enumerate() {
            let col = if k == j { rhs } else { *col };
            for (r, v) in col.iter().enumerate() {
                m[r][k] = *v;
            }
        }
        m
    };
    let d0 = det(a(3));
    [0, 1, 2].map(|j| det(a(j)) / d0)
}

#[test]
fn a_mass_sweep_of_the_suspended_platform_holds_the_static_tensions_scaled_by_the_mass() {
    let d = tmpdir("body-studies", "sweep");
    let robot = root().join("assets/robots/suspended_3cable_body.toml");
    let sc = d.join("hold.toml");
    std::fs::write(
        &sc,
        format!(
            "name = \"hold\"\nrobot = \"{}\"\n[path]\nkind = \"line\"\nstart_m = [0.0, -0.2]\nend_m = [0.0, -0.201]\n\
             [limits]\ntension_min_n = 3.0\nspeed_limit_mps = 0.01\n[planner]\ntiming = \"quintic\"\n\
             [sim]\nsettle_s = 0.3\n[checks]\nslack = \"forbidden\"\n",
            robot.display()
        ),
    )
    .unwrap();
    let csv = d.join("sweep.csv");
    let out = run_within(
        taut()
            .arg("sweep")
            .arg(&sc)
            .args(["--vary", "overrides.payload_mass_kg=1.5..2.0:2", "--csv"])
            .arg(&csv),
        LIMIT,
    );
    assert_eq!(out.status.code(), Some(0), "{}", stderr(&out));
    let per_kg = static_tensions_per_kg([0.0, -0.2]);
    // the file's own statement: T2 = M g / 2
    assert!((per_kg[1] - 9.81 / 2.0).abs() < 1e-9, "{per_kg:?}");
    let text = std::fs::read_to_string(&csv).unwrap();
    let head: Vec<&str> = text.lines().next().unwrap().split(',').collect();
    let col = |name: &str| head.iter().position(|h| *h == name).unwrap();
    let rows: Vec<Vec<&str>> = text.lines().skip(1).map(|l| l.split(',').collect()).collect();
    assert_eq!(rows.len(), 2);
    for row in &rows {
        let mass: f64 = row[col("overrides.payload_mass_kg")].parse().unwrap();
        for (i, t) in per_kg.iter().enumerate() {
            let get = |k: &str| row[col(&format!("{k}{}_n", i + 1))].parse::<f64>().unwrap();
            let (lo, hi, want) = (get("tension_min"), get("tension_max"), mass * t);
            // the run's extremes bracket the static tension, and their middle is it within 5 %
            // (the drives ring about it)
            assert!(
                lo <= want && want <= hi,
                "M {mass} cable {}: {lo}..{hi} vs {want}",
                i + 1
            );
            let mid = 0.5 * (lo + hi);
            assert!(
                (mid - want).abs() <= 0.05 * want,
                "M {mass} cable {}: middle {mid} vs static {want}",
                i + 1
            );
        }
    }
    let _ = std::fs::remove_dir_all(&d);
}

#[test]
fn a_body_study_s_worst_sample_replays_to_its_minimum_tension() {
    let d = tmpdir("body-studies", "robust");
    let text = std::fs::read_to_string(root().join("scenarios/suspended_3cable_waypoints.toml")).unwrap();
    let sc = d.join("study.toml");
    let robot = root().join("assets/robots/suspended_3cable_body.toml");
    let text = text.replace(
        "../assets/robots/suspended_3cable_body.toml",
        &robot.display().to_string(),
    );
    std::fs::write(
        &sc,
        format!("{text}\n[uncertainty]\npayload_mass_kg = {{ uniform = [1.96, 2.04] }}\n"),
    )
    .unwrap();
    let out = run_within(
        taut().arg("robust").arg(&sc).args(["--samples", "6", "--json"]),
        LIMIT,
    );
    assert!(matches!(out.status.code(), Some(0 | 1)), "{}", stderr(&out));
    let study: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    let worst = &study["worst"];
    let mass = worst["parameters"]["payload_mass_kg"].as_f64().unwrap();
    let run = run_within(
        taut()
            .arg("run")
            .arg(&sc)
            .arg("--set")
            .arg(format!("plant.payload_mass_kg={mass:?}"))
            .arg("--json"),
        LIMIT,
    );
    let r: serde_json::Value = serde_json::from_slice(&run.stdout).unwrap();
    let mins: Vec<f64> = r["tension_min_n"]
        .as_array()
        .unwrap()
        .iter()
        .map(|v| v.as_f64().unwrap())
        .collect();
    let lowest = mins.iter().copied().fold(f64::INFINITY, f64::min);
    let cable = mins.iter().position(|&t| t == lowest).unwrap() + 1;
    assert_eq!(worst["min_tension_n"].as_f64(), Some(lowest), "{worst} vs {r}");
    assert_eq!(worst["cable"].as_u64(), Some(cable as u64));
    // the orientation error is among the study's metrics: quantiles in order, the replay's a value
    let q = &study["orientation_error_max_rad"];
    let p = ["p50", "p95", "p99"].map(|k| q[k].as_f64().unwrap());
    assert!(0.0 <= p[0] && p[0] <= p[1] && p[1] <= p[2], "{q}");
    assert!(r["orientation_error_max_rad"].as_f64().unwrap() >= 0.0);
    let _ = std::fs::remove_dir_all(&d);
}

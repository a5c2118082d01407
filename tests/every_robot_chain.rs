//! The robot files of `assets/robots/` on a passive `[chain]` in the CLI's feature matrix: `taut
//! plan` plans them (text, JSON, the timed CSV with a column per joint angle, the figures; every
//! timing, the rate-limited one within its bound; the drives' setpoints), `taut
//! run`, `taut check`, `taut compare`, `taut sweep` and `taut robust` simulate them (`taut run
//! --rrd` and `taut robust --rrd-worst` record them); `taut sew` maps them and `taut init scenario`
//! writes a scenario for them that `taut check` passes.

mod common;

use common::robots::chain_robots;
use std::path::Path;
use std::process::{Command, Output};

fn taut(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_taut"))
        .args(args)
        .output()
        .unwrap()
}

/// A short line near the chain's home (the library hybrid's (0.1, -0.1) m), at a constant
/// orientation where the chain's pose takes one (a body welded to three links or pivoting); for
/// one link, whose end moves on the circle of its length about the base joint, the arc of 0.1 m
/// of that circle through the point nearest the home.
fn chain_scenario(dir: &Path, name: &str, robot: &Path) -> std::path::PathBuf {
    let r = taut_robot::Robot::from_toml_str(&std::fs::read_to_string(robot).unwrap(), name).unwrap();
    let given = r.chain().unwrap().unwrap().rest_orientation() == taut_robot::chain::RestOrientation::Given;
    let c = r.params.chain.as_ref().unwrap();
    let path = if c.links.len() == 1 {
        let ([ox, oy], l) = (c.base_joint_m, c.links[0].length_m);
        format!(
            "kind = \"arc\"\ncenter_m = [{ox:?}, {oy:?}]\nradius_m = {l:?}\nstart_angle_rad = {:?}\nsweep_rad = {:?}\n",
            (-0.1 - oy).atan2(0.1 - ox) - 0.05 / l,
            0.1 / l
        )
    } else {
        "kind = \"line\"\nstart_m = [0.05, -0.1]\nend_m = [0.15, -0.1]\n".to_string()
    };
    let text = format!(
        "name = \"{name}\"\nrobot = \"{}\"\n[path]\n{path}{}[limits]\nspeed_limit_mps = 0.2\n",
        robot.display(),
        if given { "orientation_rad = 0.0\n" } else { "" }
    );
    let p = dir.join(format!("{name}.toml"));
    std::fs::write(&p, text).unwrap();
    p
}

/// The scenario at `sc` with a 1 % normal spread of the payload's mass in its `[uncertainty]`.
fn with_uncertainty(dir: &Path, sc: &Path, r: &taut_robot::Robot) -> std::path::PathBuf {
    let m = r.params.payload.mass_kg;
    let text = std::fs::read_to_string(sc).unwrap()
        + &format!(
            "[uncertainty]\npayload_mass_kg = {{ normal = [{m}, {}], within = [{}, {}] }}\n",
            0.01 * m,
            0.9 * m,
            1.1 * m
        );
    let p = dir.join("robust.toml");
    std::fs::write(&p, text).unwrap();
    p
}

#[test]
fn plan_takes_a_chain_robot_with_every_timing_and_its_setpoints() {
    let robots = chain_robots();
    assert!(!robots.is_empty(), "no chain robot file in assets/robots");
    for (name, file, r) in robots {
        let d = std::env::temp_dir().join(format!("taut-every-chain-{}-{name}", std::process::id()));
        let _ = std::fs::remove_dir_all(&d);
        std::fs::create_dir_all(&d).unwrap();
        let sc = chain_scenario(&d, &name, &file);
        let sc = sc.to_str().unwrap();
        let out_csv = d.join("out.csv");
        let out_csv = out_csv.to_str().unwrap();
        let plan = taut(&["plan", sc, "--json"]);
        assert_eq!(
            plan.status.code(),
            Some(0),
            "{name} plan: {}",
            String::from_utf8_lossy(&plan.stderr)
        );
        let v: serde_json::Value = serde_json::from_slice(&plan.stdout).unwrap();
        assert_eq!(v["verified"], true, "{name}");
        assert_eq!(v["chain"]["freedom"].as_u64(), Some(r.dof() as u64), "{name}");
        assert!(v["body"].is_null() && v["quintic_rule"].is_null(), "{name}");
        // every timing, the drives checked; the rate-limited one within its ("auto") bound
        for timing in ["time-optimal", "smooth", "rate-limited"] {
            let out = taut(&["plan", sc, "--timing", timing, "--json"]);
            assert_eq!(
                out.status.code(),
                Some(0),
                "{name} plan {timing}: {}",
                String::from_utf8_lossy(&out.stderr)
            );
            let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
            let c = &v["chain"];
            assert_eq!(
                (&v["timing"], &v["verified"]),
                (&serde_json::json!(timing), &serde_json::json!(true))
            );
            assert_eq!(
                c["torque_limit_nm"].as_array().map(Vec::len),
                Some(r.cable_count()),
                "{name} {timing}"
            );
            if timing == "rate-limited" {
                let bound = c["tension_rate_bound_n_per_s"].as_f64().unwrap();
                for p in c["peak_tension_rate_n_per_s"].as_array().unwrap() {
                    assert!(
                        p.as_f64().unwrap() <= 1.01 * bound,
                        "{name}: {p} N/s against {bound}"
                    );
                }
            }
        }
        // the drive setpoints: at rest at the end each motor holds its cable's tension
        let out = taut(&["plan", sc, "--actuators", out_csv]);
        assert_eq!(
            out.status.code(),
            Some(0),
            "{name} plan --actuators: {}",
            String::from_utf8_lossy(&out.stderr)
        );
        common::robots::actuators_hold_at_rest(&name, Path::new(out_csv), &r);
        let _ = std::fs::remove_dir_all(&d);
    }
}

/// `taut sew` maps a chain robot (the JSON's `chain` object and counts, a CSV row per grid point
/// with a column per coordinate) and `taut init scenario` writes a scenario for it that `taut
/// check` passes as it is.
#[test]
fn sew_and_init_take_a_chain_robot() {
    for (name, file, r) in chain_robots() {
        let d = std::env::temp_dir().join(format!("taut-sew-init-chain-{}-{name}", std::process::id()));
        let _ = std::fs::remove_dir_all(&d);
        std::fs::create_dir_all(&d).unwrap();
        let f = file.to_str().unwrap();
        let csv = d.join("sew.csv");
        let out = taut(&[
            "sew",
            f,
            "--json",
            "--nx",
            "20",
            "--ny",
            "24",
            "--csv",
            csv.to_str().unwrap(),
        ]);
        assert_eq!(
            out.status.code(),
            Some(0),
            "{name} sew: {}",
            String::from_utf8_lossy(&out.stderr)
        );
        let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
        let freedom = r.params.chain.as_ref().unwrap().freedom();
        assert_eq!(v["chain"]["freedom"].as_u64(), Some(freedom as u64), "{name}");
        assert!(
            v["fraction_within_tension_max"].as_f64().unwrap() > 0.0,
            "{name}: {v}"
        );
        let text = std::fs::read_to_string(&csv).unwrap();
        let header = text.lines().next().unwrap();
        assert!(
            header.contains(&format!("joint{freedom}_rad")),
            "{name}: {header}"
        );
        assert_eq!(text.lines().count(), 1 + 20 * 24, "{name}");
        let init = d.join("init.toml");
        let out = taut(&["init", "scenario", init.to_str().unwrap(), "--robot", f]);
        assert_eq!(
            out.status.code(),
            Some(0),
            "{name} init: {}",
            String::from_utf8_lossy(&out.stderr)
        );
        let out = taut(&["check", init.to_str().unwrap()]);
        assert_eq!(
            out.status.code(),
            Some(0),
            "{name} check of the written scenario: {}{}",
            String::from_utf8_lossy(&out.stdout),
            String::from_utf8_lossy(&out.stderr)
        );
        let _ = std::fs::remove_dir_all(&d);
    }
}

/// `taut run` and `taut check` take a chain robot: the joint-space controller's run, its JSON's
/// `joint_error_max_rad`, the CSV's joint columns, the Rerun recording with the chain's links
/// and coordinates (its geometry is checked in telemetry/tests/robots_recording.rs), the suite's
/// verdict.
#[test]
fn run_and_check_take_a_chain_robot() {
    for (name, file, r) in chain_robots() {
        let d = std::env::temp_dir().join(format!("taut-run-chain-{}-{name}", std::process::id()));
        let _ = std::fs::remove_dir_all(&d);
        std::fs::create_dir_all(&d).unwrap();
        let sc = chain_scenario(&d, &name, &file);
        let csv = d.join("run.csv");
        let rrd = d.join("run.rrd");
        let out = taut(&[
            "run",
            sc.to_str().unwrap(),
            "--json",
            "--csv",
            csv.to_str().unwrap(),
            "--rrd",
            rrd.to_str().unwrap(),
        ]);
        let e = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(0), "{name} run: {e}");
        let json: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
        let joint = json["joint_error_max_rad"].as_f64().unwrap();
        assert!(
            joint.is_finite() && joint < 1e-2,
            "{name}: joint error {joint} rad"
        );
        assert!(
            json["slack_events"].as_array().unwrap().is_empty(),
            "{name}: {json}"
        );
        let text = std::fs::read_to_string(&csv).unwrap();
        let header = text.lines().next().unwrap();
        let f = r.params.chain.as_ref().unwrap().freedom();
        for k in 1..=f {
            for col in [
                format!("joint{k}_rad"),
                format!("planned_joint{k}_rad"),
                format!("joint_error{k}_rad"),
            ] {
                assert!(
                    header.split(',').any(|c| c == col),
                    "{name}: no {col} in {header}"
                );
            }
        }
        let rows = taut_telemetry::read_back(&rrd).unwrap();
        let ticks = text.lines().count() - 1;
        for (entity, want) in [
            (taut_telemetry::layout::JOINTS, ticks + 1),
            (taut_telemetry::layout::JOINT_ERROR, ticks + 1),
            (taut_telemetry::layout::TENSION, ticks + 1),
            (taut_telemetry::layout::CHAIN_BASE, 1),
        ] {
            assert_eq!(rows.get(entity).copied(), Some(want), "{name}: {entity} rows");
        }
        assert!(
            rows.get(taut_telemetry::layout::CHAIN_LINKS)
                .copied()
                .unwrap_or(0)
                > 2,
            "{name}: no links"
        );
        let width = header.split(',').count();
        assert!(
            text.lines().skip(1).all(|l| l.split(',').count() == width),
            "{name}: ragged rows"
        );
        let out = taut(&["check", sc.to_str().unwrap()]);
        assert_eq!(
            out.status.code(),
            Some(0),
            "{name} check: {}{}",
            String::from_utf8_lossy(&out.stdout),
            String::from_utf8_lossy(&out.stderr)
        );
        let _ = std::fs::remove_dir_all(&d);
    }
}

/// `taut compare`, `taut sweep` (a model key, a chain link's plant key and a limit) and `taut robust`
/// take every chain robot: exit 0 or 1 (a check), never 2, and a row or sample for each run.
#[test]
fn compare_sweep_and_robust_take_a_chain_robot() {
    for (name, file, r) in chain_robots() {
        let d = std::env::temp_dir().join(format!("taut-study-chain-{}-{name}", std::process::id()));
        let _ = std::fs::remove_dir_all(&d);
        std::fs::create_dir_all(&d).unwrap();
        let sc = chain_scenario(&d, &name, &file);
        let robust = with_uncertainty(&d, &sc, &r);
        let sc = sc.to_str().unwrap();
        let out = taut(&["compare", sc, "--json"]);
        assert_eq!(
            out.status.code(),
            Some(0),
            "{name} compare: {}",
            String::from_utf8_lossy(&out.stderr)
        );
        let rows: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
        let planned = rows
            .as_array()
            .unwrap()
            .iter()
            .filter(|r| !r["plan"].is_null())
            .count();
        assert_eq!(planned, 3, "{name}: {rows}");
        let m0 = r.params.payload.mass_kg;
        let l0 = r.params.chain.as_ref().unwrap().links[0].mass_kg;
        for vary in [
            format!("overrides.payload_mass_kg={}..{}:2", m0, 1.1 * m0),
            format!("plant.chain.links.0.mass_kg={}..{}:2", l0, 1.1 * l0),
            "limits.speed_limit_mps=0.1..0.2:2".to_string(),
        ] {
            let out = taut(&["sweep", sc, "--vary", &vary]);
            let e = String::from_utf8_lossy(&out.stderr);
            assert!(
                matches!(out.status.code(), Some(0 | 1)),
                "{name} sweep {vary}: {e}"
            );
            let csv = String::from_utf8_lossy(&out.stdout);
            let mut lines = csv.lines();
            let header = lines.next().unwrap();
            assert!(header.contains("joint_error_max_rad"), "{name}: {header}");
            let rows: Vec<&str> = lines.collect();
            assert_eq!(rows.len(), 2, "{name} {vary}: {csv}");
            assert!(
                rows.iter().all(|l| l.ends_with(',')),
                "{name} {vary}: a run failed: {csv}"
            );
        }
        let out = taut(&["robust", robust.to_str().unwrap(), "--samples", "3", "--json"]);
        let e = String::from_utf8_lossy(&out.stderr);
        assert!(matches!(out.status.code(), Some(0 | 1)), "{name} robust: {e}");
        let s: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
        assert_eq!(
            (s["samples"].as_u64(), s["errors"].as_u64()),
            (Some(3), Some(0)),
            "{name}: {s}"
        );
        let _ = std::fs::remove_dir_all(&d);
    }
}

/// The drives' dry friction on a moving chain (a plant effect): `plant.drive_coulomb_friction_nm`
/// costs more than three times the frictionless plant's tracking error (the hybrid: 70 times, the
/// paper's arm as a chain: 7, the luffing boom: 58), and the controller's feed-forward of the same level
/// (`controller.friction_compensation_nm`) recovers more than half of it.
#[test]
fn drive_friction_and_its_feed_forward_act_on_a_chain() {
    for (name, file, _) in chain_robots() {
        let d = std::env::temp_dir().join(format!("taut-friction-chain-{}-{name}", std::process::id()));
        let _ = std::fs::remove_dir_all(&d);
        std::fs::create_dir_all(&d).unwrap();
        let sc = chain_scenario(&d, &name, &file);
        let error = |plant_nm: f64, fed_nm: f64| {
            let out = taut(&[
                "run",
                sc.to_str().unwrap(),
                "--json",
                "--set",
                &format!("plant.drive_coulomb_friction_nm={plant_nm}"),
                "--set",
                &format!("controller.friction_compensation_nm={fed_nm}"),
            ]);
            assert!(
                matches!(out.status.code(), Some(0 | 1)),
                "{name} run: {}",
                String::from_utf8_lossy(&out.stderr)
            );
            let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
            v["tracking_error_max_m"].as_f64().unwrap()
        };
        let (clean, rough, fed) = (error(0.0, 0.0), error(0.03, 0.0), error(0.03, 0.03));
        assert!(
            rough > 5.0 * clean,
            "{name}: {rough} m with friction against {clean} m without"
        );
        assert!(fed < 0.5 * rough, "{name}: {fed} m fed forward against {rough} m");
        let _ = std::fs::remove_dir_all(&d);
    }
}

//! The robot files of `assets/robots/` on a passive `[chain]` in the CLI's feature matrix: `taut
//! plan` plans them (text, JSON, the timed CSV with a column per joint angle, the figures), `taut
//! run` and `taut check` simulate them (`taut run --rrd` records them); every other command
//! refuses them with the reason (exit 2, nothing written).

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

/// A short line at a constant orientation near the chain's home (the library hybrid's (0.1, -0.1)
/// m).
fn chain_scenario(dir: &Path, name: &str, robot: &Path) -> std::path::PathBuf {
    let text = format!(
        "name = \"{name}\"\nrobot = \"{}\"\n[path]\nkind = \"line\"\nstart_m = [0.05, -0.1]\nend_m = [0.15, -0.1]\n\
         orientation_rad = 0.0\n[limits]\nspeed_limit_mps = 0.2\n",
        robot.display()
    );
    let p = dir.join(format!("{name}.toml"));
    std::fs::write(&p, text).unwrap();
    p
}

#[test]
fn every_command_refuses_a_chain_robot_naming_the_reason() {
    let robots = chain_robots();
    assert!(!robots.is_empty(), "no chain robot file in assets/robots");
    for (name, file, r) in robots {
        let d = std::env::temp_dir().join(format!("taut-every-chain-{}-{name}", std::process::id()));
        let _ = std::fs::remove_dir_all(&d);
        std::fs::create_dir_all(&d).unwrap();
        let sc = chain_scenario(&d, &name, &file);
        let (sc, f) = (sc.to_str().unwrap(), file.to_str().unwrap());
        let out_csv = d.join("out.csv");
        let out_csv = out_csv.to_str().unwrap();
        let init = d.join("init.toml");
        let rrd = d.join("run.rrd");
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
        for args in [
            vec!["plan", sc, "--actuators", out_csv],
            vec!["compare", sc],
            vec!["sweep", sc, "--vary", "controller.kp_per_s2=300..500:2"],
            vec!["robust", sc, "--samples", "4"],
            vec!["sew", f, "--csv", out_csv],
            vec!["init", "scenario", init.to_str().unwrap(), "--robot", f],
        ] {
            let out = taut(&args);
            let e = String::from_utf8_lossy(&out.stderr);
            let what = format!("{name} {}", args[0]);
            assert!(
                out.status.code() == Some(2),
                "{what}: exit {:?}: {e}",
                out.status.code()
            );
            let all = format!("{e}{}", String::from_utf8_lossy(&out.stdout));
            assert!(all.contains("passive [chain]"), "{what}: {all}");
            assert!(
                !Path::new(out_csv).exists() && !init.exists() && !rrd.exists(),
                "{what} wrote a file"
            );
        }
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

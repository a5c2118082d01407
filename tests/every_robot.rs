//! Every command and every plant effect on every robot file of `assets/robots/` (the feature
//! matrix of the CLI): for each robot a short line through the middle of its static workspace
//! becomes a scenario, and `plan`, `run` (text, JSON, CSV, figures, a Rerun file), `compare`,
//! `check`, `sweep`, `robust` and `sew` run on it, then `run` again on a plant with each
//! non-ideal effect. The assertions hold for every robot: the documented exit codes, per-cable
//! outputs sized by the robot's cables, determinism, no slack where the plan is verified on the
//! ideal plant, the CSV's tensions equal to the JSON's extremes. A rigid-body robot file runs
//! every command (`every_robot/body.rs`); the actuator setpoints are asserted refused with the reason.

#[path = "every_robot/body.rs"]
mod body;
mod common;

use common::robots::{line_for, robots, scenario};
use std::path::PathBuf;
use std::process::{Command, Output};

fn taut(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_taut"))
        .args(args)
        .output()
        .unwrap()
}

fn ok(out: &Output, what: &str) -> String {
    assert_eq!(
        out.status.code(),
        Some(0),
        "{what}: {}\n{}",
        String::from_utf8_lossy(&out.stdout),
        String::from_utf8_lossy(&out.stderr)
    );
    String::from_utf8_lossy(&out.stdout).into_owned()
}

fn tmpdir(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("taut-every-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

fn json(s: &str) -> serde_json::Value {
    serde_json::from_str(s).unwrap_or_else(|e| panic!("{e}: {s}"))
}

fn strip_wall(mut v: serde_json::Value) -> serde_json::Value {
    if let Some(o) = v.as_object_mut() {
        for k in ["wall_s", "real_time_factor", "us_per_step"] {
            o.remove(k);
        }
    }
    v
}

#[test]
fn every_command_runs_on_every_robot() {
    for (name, file, r) in robots() {
        if r.body().is_some() {
            body::every_command_on_a_body(&name, &file, &r);
            continue;
        }
        let m = r.cable_count();
        let d = tmpdir(&name);
        let sc = scenario(&d, &name, &file, &r, "[checks]\nslack = \"forbidden\"\n");
        let sc_s = sc.to_str().unwrap();
        // plan: per-cable extremes sized by the robot
        let plan = json(&ok(&taut(&["plan", sc_s, "--json"]), &format!("{name} plan")));
        assert_eq!(plan["tension_min_n"].as_array().unwrap().len(), m, "{name}");
        assert_eq!(plan["verified"], true, "{name}");
        let csv = d.join("env.csv");
        ok(
            &taut(&[
                "plan",
                sc_s,
                "--csv",
                csv.to_str().unwrap(),
                "--plots",
                d.join("plan").to_str().unwrap(),
                "--actuators",
                d.join("act.csv").to_str().unwrap(),
            ]),
            &name,
        );
        let timed = std::fs::read_to_string(d.join("env.timed.csv")).unwrap();
        assert_eq!(
            timed.lines().next().unwrap().matches("tension").count(),
            m,
            "{name}"
        );
        // the actuator setpoints: 1 + 6 m columns, a row per timed row; their tensions (the
        // controller's model, floored at 0 N by default) are the timed plan's (the robot crate's)
        // where those are unique, and free length + r beta is the calibrated l0 on every row
        // before the last
        let act = std::fs::read_to_string(d.join("act.csv")).unwrap();
        let rows = |t: &str| -> Vec<Vec<f64>> {
            t.lines()
                .skip(1)
                .map(|l| l.split(',').map(|v| v.parse().unwrap()).collect())
                .collect()
        };
        let (act, timed) = (rows(&act), rows(&timed));
        assert_eq!(act.len(), timed.len(), "{name}");
        let radius: Vec<f64> = r.params.cables.iter().map(|c| c.pulley_radius_m).collect();
        let last = act.len() - 1;
        for (k, (a, t)) in act.iter().zip(&timed).enumerate() {
            assert_eq!(a.len(), 1 + 6 * m, "{name}");
            // the last control tick is at or after tf, where the timed plan's last row stops
            if k == last {
                assert!(a[0] >= t[0] && a[0] - t[0] < 1e-3, "{name}");
                continue;
            }
            assert!((a[0] - t[0]).abs() < 1e-12, "{name}");
            for i in 0..m {
                let l0 = act[0][1 + i];
                assert!(
                    (a[1 + i] + radius[i] * a[1 + m + i] - l0).abs() < 1e-12,
                    "{name} cable {i}"
                );
                if !r.is_redundant() {
                    let (ta, tt) = (a[1 + 5 * m + i], t[10 + i].max(0.0));
                    assert!(
                        (ta - tt).abs() <= 1e-9 * tt.abs().max(1.0),
                        "{name} cable {i}: {ta} vs {tt}"
                    );
                }
            }
        }
        assert!(d.join("plan/sew.svg").is_file());
        // run: deterministic, no slack on the ideal plant, CSV tensions = the JSON's extremes
        let run_csv = d.join("run.csv");
        let rrd = d.join("run.rrd");
        let a = json(&ok(
            &taut(&[
                "run",
                sc_s,
                "--json",
                "--csv",
                run_csv.to_str().unwrap(),
                "--rrd",
                rrd.to_str().unwrap(),
            ]),
            &format!("{name} run"),
        ));
        let b = json(&ok(&taut(&["run", sc_s, "--json"]), &name));
        assert_eq!(strip_wall(a.clone()), strip_wall(b), "{name}: two runs differ");
        assert_eq!(a["slack_events"].as_array().unwrap().len(), 0, "{name}");
        assert!(rrd.is_file(), "{name}: no recording");
        let text = std::fs::read_to_string(&run_csv).unwrap();
        let header: Vec<&str> = text.lines().next().unwrap().split(',').collect();
        for i in 1..=m {
            let col = header.iter().position(|h| *h == format!("tension{i}_n")).unwrap();
            let min = text
                .lines()
                .skip(1)
                .map(|l| l.split(',').nth(col).unwrap().parse::<f64>().unwrap())
                .fold(f64::INFINITY, f64::min);
            // the CSV samples the control ticks, the extremes every physics step
            let lo = a["tension_min_n"][i - 1].as_f64().unwrap();
            assert!(
                min >= lo - 1e-9,
                "{name} cable {i}: CSV {min} below the run's minimum {lo}"
            );
            // the drives' estimate: the JSON's minimum is the CSV column's (both at the ticks)
            let col = header
                .iter()
                .position(|h| *h == format!("estimated_tension{i}_n"))
                .unwrap();
            let est = text
                .lines()
                .skip(1)
                .map(|l| l.split(',').nth(col).unwrap().parse::<f64>().unwrap())
                .fold(f64::INFINITY, f64::min);
            assert_eq!(
                a["estimated_tension_min_n"][i - 1].as_f64(),
                Some(est),
                "{name} cable {i}"
            );
        }
        // checks.estimated_tension_min_n judges the lowest estimate of any cable
        let lowest = (0..m)
            .map(|i| a["estimated_tension_min_n"][i].as_f64().unwrap())
            .fold(f64::INFINITY, f64::min);
        for (limit, code) in [(lowest - 0.01, 0), (lowest + 0.01, 1)] {
            let set = format!("checks.estimated_tension_min_n={limit}");
            let out = taut(&["run", sc_s, "--json", "--set", &set]);
            assert_eq!(out.status.code(), Some(code), "{name}: {set}");
            let v = json(&String::from_utf8_lossy(&out.stdout));
            let check = v["checks"]
                .as_array()
                .unwrap()
                .iter()
                .find(|c| c["name"] == "estimated_tension_min_n")
                .unwrap_or_else(|| panic!("{name}: no estimated_tension_min_n check"));
            assert_eq!(check["value"].as_f64(), Some(lowest), "{name}");
        }
        ok(
            &taut(&["run", sc_s, "--plots", d.join("run").to_str().unwrap()]),
            &name,
        );
        assert!(d.join("run/tensions.svg").is_file());
        // compare, check, sweep, robust, sew
        let cmp = ok(&taut(&["compare", sc_s]), &format!("{name} compare"));
        assert!(cmp.contains(&format!("planned tension {m} [N]")), "{name}: {cmp}");
        ok(&taut(&["check", sc_s]), &format!("{name} check"));
        let sweep = d.join("sweep.csv");
        ok(
            &taut(&[
                "sweep",
                sc_s,
                "--vary",
                "controller.pulley_kp_nm_per_rad=1..3:2",
                "--csv",
                sweep.to_str().unwrap(),
            ]),
            &format!("{name} sweep"),
        );
        let rows = std::fs::read_to_string(&sweep).unwrap();
        let head = rows.lines().next().unwrap();
        assert_eq!(head.matches(",tension_min").count(), m, "{name}");
        assert_eq!(head.matches(",estimated_tension_min").count(), m, "{name}");
        for row in rows.lines().skip(1) {
            assert_eq!(row.split(',').count(), head.split(',').count(), "{name}: {row}");
        }
        let unc = scenario(
            &d,
            &format!("{name}_uncertain"),
            &file,
            &r,
            &format!(
                "[uncertainty]\npayload_mass_kg = {{ uniform = [{:?}, {:?}] }}\n",
                0.98 * r.params.payload.mass_kg,
                1.02 * r.params.payload.mass_kg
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
            &name,
        ));
        assert!(sew["fraction"].as_f64().unwrap() > 0.0, "{name}");
    }
}

#[test]
fn every_plant_effect_runs_on_every_robot() {
    let effects = [
        (
            "drive friction",
            "[plant]\ncable_drive_coulomb_friction_nm = 0.02\ncable_drive_stiction_nm = 0.03\n",
        ),
        (
            "one cable's friction",
            "[plant]\ncables.1.drive_coulomb_friction_nm = 0.02\n",
        ),
        ("guide pulleys", "[plant]\ncable_guide_pulley_radius_m = 0.01\n"),
        (
            "exit offsets",
            "[plant]\ncable_exit_offset_x_m = 0.5e-3\ncables.0.exit_offset_y_m = -0.5e-3\n",
        ),
        ("payload mass", "[plant]\npayload_mass_kg = MASS\n"),
        (
            "delay and current loop",
            "[sim]\nactuation_delay_ticks = 1\ntorque_time_constant_s = 1e-4\n",
        ),
        ("edge encoders", "[sensors]\nquantise = \"edges\"\n"),
    ];
    for (name, file, r) in robots() {
        let d = tmpdir(&format!("{name}-plant"));
        for (effect, table) in effects {
            let table = table.replace("MASS", &format!("{:?}", 1.05 * r.params.payload.mass_kg));
            let table = table.as_str();
            // `[sim]` and `[sensors]` must not repeat the scenario's own table
            let extra = table.replacen("[sim]\n", "", 1);
            let sc = if table.starts_with("[sim]") {
                let (a, b) = line_for(&r);
                let orientation = if r.body().is_some() {
                    "orientation_rad = 0.0\n"
                } else {
                    ""
                };
                let text = format!(
                    "name = \"x\"\nrobot = \"{}\"\n[path]\nkind = \"line\"\nstart_m = [{}, {}]\nend_m = [{}, {}]\n{orientation}\
                     [limits]\nspeed_limit_mps = 0.5\n[planner]\ngrid_points = 300\n[sim]\nsettle_s = 0.2\n{extra}\
                     [controller]\nobserver_bandwidth_rad_per_s = 30.0\n[checks]\nslack = \"allowed\"\n",
                    file.display(),
                    a[0],
                    a[1],
                    b[0],
                    b[1]
                );
                let p = d.join("delay.toml");
                std::fs::write(&p, text).unwrap();
                p
            } else {
                scenario(
                    &d,
                    &effect.replace(' ', "_"),
                    &file,
                    &r,
                    &format!("{table}[checks]\nslack = \"allowed\"\n"),
                )
            };
            let out = taut(&["run", sc.to_str().unwrap(), "--json"]);
            let v = json(&ok(&out, &format!("{name}: {effect}")));
            assert_eq!(v["tension_min_n"].as_array().unwrap().len(), r.cable_count());
            assert!(
                v["tracking_error_max_m"].as_f64().unwrap() < 5e-3,
                "{name}: {effect}: {v}"
            );
        }
    }
}

#[test]
fn a_key_that_means_nothing_for_a_robot_is_an_error_saying_why() {
    for (name, file, r) in robots() {
        let d = tmpdir(&format!("{name}-keys"));
        if r.arm().is_none() {
            let sc = scenario(&d, "folded", &file, &r, "[sensors]\nlink_noise_counts = 1.0\n");
            let out = taut(&["plan", sc.to_str().unwrap()]);
            assert_eq!(out.status.code(), Some(2), "{name}");
            let e = String::from_utf8_lossy(&out.stderr);
            assert!(
                e.contains("sensors.link_noise_counts") && e.contains("no [arm]"),
                "{name}: {e}"
            );
            let sc = scenario(&d, "armkey", &file, &r, "[plant]\nlink1_mass_kg = 2.0\n");
            let e = String::from_utf8_lossy(&taut(&["plan", sc.to_str().unwrap()]).stderr).into_owned();
            assert!(
                e.contains("plant.link1_mass_kg") && e.contains("no [arm]"),
                "{name}: {e}"
            );
        }
        let m = r.cable_count();
        let sc = scenario(
            &d,
            "index",
            &file,
            &r,
            &format!("[plant]\ncables.{m}.damping_ns_per_m = 1.0\n"),
        );
        let out = taut(&["plan", sc.to_str().unwrap()]);
        assert_eq!(out.status.code(), Some(2), "{name}");
        let e = String::from_utf8_lossy(&out.stderr);
        assert!(
            e.contains(&format!("plant.cables.{m}.damping_ns_per_m")) && e.contains(&format!("{m} cables")),
            "{name}: {e}"
        );
    }
}

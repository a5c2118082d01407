//! `taut init` from the outside: the files it writes pass `taut check` and `taut plan` as they
//! are, for every cable count, with and without the arm, and for every robot of the library; it
//! never replaces a file; `taut check DIR` skips the robot files it finds with a note.

mod common;

use common::*;
use std::path::Path;
use std::time::Duration;

const LIMIT: Duration = Duration::from_secs(300);

fn init(args: &[&dyn AsRef<std::ffi::OsStr>]) -> std::process::Output {
    let mut c = taut();
    c.arg("init");
    for a in args {
        c.arg(a);
    }
    run_within(&mut c, LIMIT)
}

fn check(dir: &Path) -> std::process::Output {
    run_within(taut().arg("check").arg(dir), LIMIT)
}

#[test]
fn written_robots_and_scenarios_pass_check_as_they_are() {
    let d = tmpdir("init", "written");
    let robots: [(&str, &[&str]); 5] = [
        ("r2.toml", &["--cables", "2"]),
        ("r3.toml", &[]),
        ("r4.toml", &["--cables", "4"]),
        ("r6.toml", &["--cables", "6"]),
        ("arm2.toml", &["--cables", "2", "--arm"]),
    ];
    std::fs::create_dir_all(d.join("robots")).unwrap();
    for (name, extra) in robots {
        let file = d.join("robots").join(name);
        let mut args: Vec<&dyn AsRef<std::ffi::OsStr>> = vec![&"robot", &file];
        args.extend(extra.iter().map(|a| a as &dyn AsRef<std::ffi::OsStr>));
        let out = init(&args);
        assert_eq!(out.status.code(), Some(0), "{name}: {}", stderr(&out));
        let scenario = d.join(format!("s_{name}"));
        let out = init(&[&"scenario", &scenario, &"--robot", &file]);
        assert_eq!(out.status.code(), Some(0), "{name}: {}", stderr(&out));
        let text = std::fs::read_to_string(&scenario).unwrap();
        assert!(text.contains(&format!("robot = \"robots/{name}\"")), "{text}");
        let out = run_within(taut().arg("plan").arg(&scenario), LIMIT);
        assert_eq!(out.status.code(), Some(0), "plan {name}: {}", stderr(&out));
    }
    let out = check(&d);
    let err = stderr(&out);
    assert_eq!(
        out.status.code(),
        Some(0),
        "{err}\n{}",
        String::from_utf8_lossy(&out.stdout)
    );
    assert!(String::from_utf8_lossy(&out.stdout).contains("5 passed, 0 failed, 0 errors, 5 scenarios"));
    for (name, _) in robots {
        assert!(err.contains(&format!("{name}: a robot file (")), "{err}");
    }
    let _ = std::fs::remove_dir_all(&d);
}

#[test]
fn a_scenario_for_every_library_robot_passes_check() {
    let d = tmpdir("init", "library");
    let lib = root().join("assets/robots");
    let mut n = 0;
    for e in std::fs::read_dir(&lib).unwrap() {
        let r = e.unwrap().path();
        let s = d.join(format!("s_{}", r.file_name().unwrap().to_string_lossy()));
        let out = init(&[&"scenario", &s, &"--robot", &r]);
        assert_eq!(out.status.code(), Some(0), "{}: {}", r.display(), stderr(&out));
        n += 1;
    }
    let out = check(&d);
    let stdout = String::from_utf8_lossy(&out.stdout).to_string();
    assert_eq!(out.status.code(), Some(0), "{}\n{stdout}", stderr(&out));
    assert!(stdout.contains(&format!("{n} passed, 0 failed")), "{stdout}");
    let _ = std::fs::remove_dir_all(&d);
}

#[test]
fn init_never_replaces_a_file_and_a_broken_robot_file_fails_check() {
    let d = tmpdir("init", "refuse");
    let r = d.join("r.toml");
    std::fs::write(&r, "# mine\n").unwrap();
    for args in [
        vec!["robot".to_string(), r.display().to_string()],
        vec![
            "scenario".into(),
            r.display().to_string(),
            "--robot".into(),
            root()
                .join("assets/robots/point_mass_2cable.toml")
                .display()
                .to_string(),
        ],
    ] {
        let out = run_within(taut().arg("init").args(&args), LIMIT);
        assert_eq!(out.status.code(), Some(2), "{}", stderr(&out));
        assert!(
            stderr(&out).contains("exists; `taut init` never overwrites a file"),
            "{}",
            stderr(&out)
        );
        assert_eq!(std::fs::read_to_string(&r).unwrap(), "# mine\n");
    }
    let out = run_within(
        taut()
            .args(["init", "robot"])
            .arg(d.join("one.toml"))
            .args(["--cables", "1"]),
        LIMIT,
    );
    assert_eq!(out.status.code(), Some(2), "{}", stderr(&out));
    assert!(
        stderr(&out).contains("--cables 1: must be from 2"),
        "{}",
        stderr(&out)
    );
    assert!(!d.join("one.toml").exists());
    // a robot file with mistakes in a checked folder: skipped, its mistakes shown, exit 2
    std::fs::remove_file(&r).unwrap();
    std::fs::copy(root().join("tests/bad/robots/five_mistakes.toml"), &r).unwrap();
    let out = check(&d);
    assert_eq!(out.status.code(), Some(2), "{}", stderr(&out));
    assert!(
        stderr(&out).contains("a robot file, not a scenario, and it has mistakes"),
        "{}",
        stderr(&out)
    );
    assert!(
        stderr(&out).contains("cables[2].exit_point_m"),
        "{}",
        stderr(&out)
    );
    let _ = std::fs::remove_dir_all(&d);
}

/// The nearest cell's class in a `taut sew` CSV (`x_m, y_m, class, ...`) to `p`.
fn class_near(csv: &Path, p: [f64; 2]) -> String {
    std::fs::read_to_string(csv)
        .unwrap()
        .lines()
        .filter(|l| !l.starts_with('#'))
        .skip(1)
        .map(|l| {
            let f: Vec<&str> = l.split(',').collect();
            let d = (f[0].parse::<f64>().unwrap() - p[0]).hypot(f[1].parse::<f64>().unwrap() - p[1]);
            (d, f[2].to_string())
        })
        .min_by(|a, b| a.0.total_cmp(&b.0))
        .unwrap()
        .1
}

#[test]
fn a_chain_robots_scenario_is_a_line_or_its_circles_arc_through_its_workspace_that_plans_and_passes_check() {
    let d = tmpdir("init", "chain");
    let lib = root().join("assets/robots");
    let mut n = 0;
    for e in std::fs::read_dir(&lib).unwrap() {
        let r = e.unwrap().path();
        let robot = taut_robot::Robot::load(&r).unwrap();
        let Some(chain) = robot.params.chain.clone() else {
            continue;
        };
        let stem = r.file_stem().unwrap().to_string_lossy().to_string();
        let s = d.join(format!("s_{stem}.toml"));
        let out = init(&[&"scenario", &s, &"--robot", &r]);
        assert_eq!(out.status.code(), Some(0), "{stem}: {}", stderr(&out));
        let doc: toml::Table = toml::from_str(&std::fs::read_to_string(&s).unwrap()).unwrap();
        let path = doc["path"].as_table().unwrap();
        // one link: its end moves on the circle of its length about the base joint, so the
        // scenario is an arc of that circle
        let one = chain.links.len() == 1;
        assert_eq!(
            path["kind"].as_str(),
            Some(if one { "arc" } else { "line" }),
            "{stem}"
        );
        if chain.payload.body().is_some() {
            assert_eq!(path["orientation_rad"].as_float(), Some(0.0), "{stem}");
        }
        let float = |k: &str| path[k].as_float().unwrap();
        let point = |k: &str| -> [f64; 2] {
            if one {
                assert_eq!(float("radius_m"), chain.links[0].length_m, "{stem}");
                let c = path["center_m"].as_array().unwrap();
                assert_eq!(
                    [c[0].as_float().unwrap(), c[1].as_float().unwrap()],
                    chain.base_joint_m,
                    "{stem}"
                );
                let a = float("start_angle_rad") + if k == "end_m" { float("sweep_rad") } else { 0.0 };
                let r = float("radius_m");
                return [
                    chain.base_joint_m[0] + r * a.cos(),
                    chain.base_joint_m[1] + r * a.sin(),
                ];
            }
            let a = path[k].as_array().unwrap();
            [a[0].as_float().unwrap(), a[1].as_float().unwrap()]
        };
        // both ends in the chain's map at orientation 0, on a finer grid than init's
        let csv = d.join(format!("{stem}.csv"));
        let out = run_within(
            taut()
                .arg("sew")
                .arg(&r)
                .args(["--nx", "140", "--ny", "140", "--csv"])
                .arg(&csv),
            LIMIT,
        );
        assert_eq!(out.status.code(), Some(0), "{stem} sew: {}", stderr(&out));
        for k in ["start_m", "end_m"] {
            assert_eq!(
                class_near(&csv, point(k)),
                "feasible",
                "{stem}: {k} {:?}",
                point(k)
            );
        }
        let out = run_within(taut().arg("plan").arg(&s).arg("--json"), LIMIT);
        assert_eq!(out.status.code(), Some(0), "{stem} plan: {}", stderr(&out));
        let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
        assert_eq!(v["verified"], true, "{stem}");
        assert_eq!(v["chain"]["freedom"].as_u64(), Some(chain.freedom() as u64));
        std::fs::remove_file(&csv).unwrap();
        n += 1;
    }
    assert!(n > 0, "no chain robot in assets/robots");
    let out = check(&d);
    let stdout = String::from_utf8_lossy(&out.stdout).to_string();
    assert_eq!(out.status.code(), Some(0), "{}\n{stdout}", stderr(&out));
    assert!(stdout.contains(&format!("{n} passed, 0 failed")), "{stdout}");
    let _ = std::fs::remove_dir_all(&d);
}

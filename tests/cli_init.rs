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
        // a robot on a passive [chain] is refused, with the reason, and no file is written
        if taut_robot::Robot::load(&r).unwrap().params.chain.is_some() {
            assert_eq!(out.status.code(), Some(2), "{}: {}", r.display(), stderr(&out));
            assert!(stderr(&out).contains("passive [chain]"), "{}", stderr(&out));
            assert!(!s.exists());
            continue;
        }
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

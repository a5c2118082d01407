//! The human output's wording: a count of one is singular, a path's length is printed once (and
//! again in metres only when its own unit is not metres), timings are named as the command line
//! spells them.

mod common;

use common::*;
use std::time::Duration;

const LIMIT: Duration = Duration::from_secs(120);

fn stdout_of(cmd: &mut std::process::Command) -> (Option<i32>, String) {
    let out = run_within(cmd, LIMIT);
    (
        out.status.code(),
        String::from_utf8_lossy(&out.stdout).to_string(),
    )
}

fn line<'a>(text: &'a str, head: &str) -> &'a str {
    text.lines()
        .find(|l| l.starts_with(head))
        .unwrap_or_else(|| panic!("no line {head:?} in\n{text}"))
}

#[test]
fn a_path_length_is_printed_once_in_metres_and_an_arc_also_in_radians() {
    let (code, t1) = stdout_of(
        taut()
            .arg("plan")
            .arg(root().join("scenarios/paper_t1_line.toml")),
    );
    assert_eq!(code, Some(0), "{t1}");
    // the T1 line from (0, -0.554) to (0.3, 0.046) m
    let l = (0.3f64.powi(2) + 0.6f64.powi(2)).sqrt();
    assert_eq!(
        line(&t1, "path "),
        format!("path         line of {l:.4} m, 1000 grid points")
    );
    let (code, t2) = stdout_of(
        taut()
            .arg("plan")
            .arg(root().join("scenarios/paper_t2_circle.toml")),
    );
    assert_eq!(code, Some(0), "{t2}");
    // a full circle of radius 0.1 m: 2 pi rad, 2 pi 0.1 m
    let tau = std::f64::consts::TAU;
    assert_eq!(
        line(&t2, "path "),
        format!(
            "path         arc of {tau:.4} rad ({:.4} m), 1000 grid points",
            0.1 * tau
        )
    );
}

#[test]
fn timings_are_named_as_the_command_line_spells_them() {
    let s = root().join("scenarios/paper_t1_line.toml");
    for timing in ["quintic", "time-optimal", "smooth"] {
        let (code, text) = stdout_of(taut().arg("plan").arg(&s).args(["--timing", timing]));
        assert_eq!(code, Some(0), "{text}");
        assert_eq!(line(&text, "timing "), format!("timing       {timing}"));
        for capital in ["Quintic", "Time-optimal", "TimeOptimal", "Smooth"] {
            assert!(!text.contains(capital), "{timing}: {capital} in\n{text}");
        }
    }
    let (code, text) = stdout_of(taut().arg("run").arg(&s).args(["--timing", "smooth"]));
    // ran (the T1 file's 0.1 mm bound is the quintic's, not the smooth timing's: 0 or 1)
    assert!(matches!(code, Some(0) | Some(1)), "{text}");
    assert!(
        line(&text, "plan ").starts_with("plan         smooth timing, "),
        "{text}"
    );
    assert!(!text.contains("Smooth"), "{text}");
}

#[test]
fn a_count_of_one_is_singular() {
    let d = tmpdir("text", "one");
    let (s, _) = t1_in(&d, "");
    // one scenario, no errors
    let (code, text) = stdout_of(taut().arg("check").arg(&s));
    assert_eq!(code, Some(0), "{text}");
    assert!(
        text.ends_with("1 passed, 0 failed, 0 errors, 1 scenario\n"),
        "{text}"
    );
    // one run of a sweep (n = 1 is the point a)
    let out = run_within(
        taut()
            .arg("sweep")
            .arg(&s)
            .args(["--vary", "controller.pulley_kp_nm_per_rad=2..3:1"]),
        LIMIT,
    );
    // the rows go to stdout, the summary to stderr
    let text = stderr(&out);
    assert_eq!(out.status.code(), Some(0), "{text}");
    assert!(
        text.contains("1 run: 1 passed, 0 failed their checks, 0 could not run"),
        "{text}"
    );
    assert!(!text.contains("1 runs"), "{text}");
    // a run with a single check
    let one = std::fs::read_to_string(&s).unwrap();
    let cut = one.find("[checks]").unwrap();
    let one = format!("{}[checks]\nslack = \"forbidden\"\n", &one[..cut]);
    std::fs::write(d.join("one_check.toml"), one).unwrap();
    let (code, text) = stdout_of(taut().arg("run").arg(d.join("one_check.toml")));
    assert_eq!(code, Some(0), "{text}");
    assert_eq!(line(&text, "result "), "result       PASS (1 of 1 check passed)");
}

#[test]
fn the_robot_files_cable_names_are_used_in_plan_and_run() {
    let d = tmpdir("text", "names");
    let (s, r) = t1_in(&d, "");
    let robot =
        std::fs::read_to_string(&r)
            .unwrap()
            .replacen("name = \"cable 1\"", "name = \"left winch\"", 1);
    std::fs::write(&r, robot).unwrap();
    let (code, plan) = stdout_of(taut().arg("plan").arg(&s));
    assert_eq!(code, Some(0), "{plan}");
    assert!(
        line(&plan, "cable 1 ").starts_with("cable 1 (left winch) tension "),
        "{plan}"
    );
    assert!(
        line(&plan, "cable 2 ").starts_with("cable 2      tension "),
        "{plan}"
    );
    let (code, run) = stdout_of(taut().arg("run").arg(&s));
    assert_eq!(code, Some(0), "{run}");
    assert!(
        line(&run, "cable 1 ").starts_with("cable 1 (left winch) tension "),
        "{run}"
    );
}

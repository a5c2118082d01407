//! Inputs that could make taut read forever, wait forever, recurse without end or allocate without
//! bound: devices, FIFOs and oversized files as scenario or robot files, symbolically linked
//! folders under `taut check`, keys thousands of levels deep, partial results claiming absurd
//! sizes. Each must end within seconds with exit 2 (or run each file once), never a panic, an
//! abort or a hang.

mod common;

use common::*;
use std::time::Duration;

const LIMIT: Duration = Duration::from_secs(60);

fn refused(cmd: &mut std::process::Command, needles: &[&str]) {
    let out = run_within(cmd, LIMIT);
    let err = stderr(&out);
    let cmd = format!("{cmd:?}").chars().take(300).collect::<String>();
    assert_eq!(out.status.code(), Some(2), "{cmd:?}: {err}");
    assert!(!err.contains("panicked"), "{cmd:?}: {err}");
    for n in needles {
        assert!(err.contains(n), "{cmd:?}: lacks {n:?}: {err}");
    }
    assert!(err.len() < 4000, "{cmd:?}: {} bytes of message", err.len());
}

#[test]
fn devices_fifos_and_huge_files_are_refused_at_once() {
    let d = tmpdir("inputs", "special");
    let (s, _) = t1_in(&d, "");
    let text = std::fs::read_to_string(&s).unwrap();
    // the robot file is a device that never ends
    let zero = d.join("zero.toml");
    std::fs::write(
        &zero,
        text.replace("robot = \"robot.toml\"", "robot = \"/dev/zero\""),
    )
    .unwrap();
    // the robot file is a FIFO nobody writes
    mkfifo(&d.join("pipe_robot.toml"));
    let piped = d.join("piped.toml");
    std::fs::write(&piped, text.replace("robot.toml", "pipe_robot.toml")).unwrap();
    // the plant robot file is a device
    let plant = d.join("plant_dev.toml");
    std::fs::write(
        &plant,
        text.replace(
            "robot = \"robot.toml\"",
            "robot = \"robot.toml\"\nplant_robot = \"/dev/zero\"",
        ),
    )
    .unwrap();
    // the scenario itself is a FIFO
    let fifo = d.join("fifo_scenario.toml");
    mkfifo(&fifo);
    // a scenario far beyond any real one
    let huge = d.join("huge.toml");
    std::fs::write(&huge, format!("{text}\n# {}\n", "x".repeat(3 << 20))).unwrap();
    for cmd in ["plan", "run"] {
        refused(taut().arg(cmd).arg(&zero), &["`robot`", "character device"]);
        refused(taut().arg(cmd).arg(&piped), &["`robot`", "FIFO"]);
        refused(
            taut().arg(cmd).arg(&plant),
            &["`plant_robot`", "character device"],
        );
        refused(taut().arg(cmd).arg(&fifo), &["fifo_scenario.toml", "FIFO"]);
        refused(taut().arg(cmd).arg(&huge), &["huge.toml", "bytes"]);
    }
    refused(
        taut().arg("sew").arg("/dev/zero"),
        &["/dev/zero", "character device"],
    );
    refused(
        taut()
            .args(["sweep", "--vary", "controller.kp_per_s2=1..2"])
            .arg(&zero),
        &["`robot`"],
    );
    // a FIFO named *.toml in a folder is an error case of `taut check`, not a hang
    let out = run_within(taut().arg("check").arg(&d), Duration::from_secs(300));
    let table = String::from_utf8_lossy(&out.stdout).to_string();
    assert_eq!(out.status.code(), Some(2), "{table}{}", stderr(&out));
    assert!(table.contains("FIFO"), "{table}");
    let _ = std::fs::remove_dir_all(&d);
}

#[test]
fn check_runs_each_file_once_through_linked_folders() {
    let d = tmpdir("inputs", "links");
    let sub = d.join("sub");
    std::fs::create_dir(&sub).unwrap();
    t1_in(&sub, "");
    std::os::unix::fs::symlink(".", sub.join("self")).unwrap();
    std::os::unix::fs::symlink("..", sub.join("up")).unwrap();
    std::os::unix::fs::symlink("s.toml", sub.join("again.toml")).unwrap();
    let out = run_within(
        taut().arg("check").arg(&d).arg("--json"),
        Duration::from_secs(120),
    );
    // robot.toml is a robot file: skipped with a note; s.toml once, by the first path in sorted
    // order that reaches it (again.toml)
    assert_eq!(out.status.code(), Some(0), "{}", stderr(&out));
    assert!(
        stderr(&out).contains("robot.toml: a robot file"),
        "{}",
        stderr(&out)
    );
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    let cases: Vec<(&str, &str)> = v
        .as_array()
        .unwrap()
        .iter()
        .map(|c| (c["file"].as_str().unwrap(), c["status"].as_str().unwrap()))
        .collect();
    assert_eq!(cases.len(), 1, "{cases:?}");
    assert!(
        cases[0].0.ends_with("sub/again.toml") && cases[0].1 == "pass",
        "{cases:?}"
    );
    let _ = std::fs::remove_dir_all(&d);
}

#[test]
fn keys_thousands_of_levels_deep_are_refused_with_the_flag() {
    let d = tmpdir("inputs", "deep");
    let (s, _) = t1_in(&d, "");
    let deep = vec!["a"; 20_000].join(".");
    refused(
        taut().arg("run").arg(&s).arg("--set").arg(format!("{deep}=1")),
        &["--set", "characters"],
    );
    refused(
        taut()
            .arg("sweep")
            .arg(&s)
            .arg("--vary")
            .arg(format!("{deep}=1..2")),
        &["--vary", "characters"],
    );
    refused(
        taut().arg("run").arg(&s).arg("--set").arg("a.b.c.d.e.f=1"),
        &["--set", "dotted parts"],
    );
    let _ = std::fs::remove_dir_all(&d);
}

#[test]
fn partial_results_claiming_absurd_sizes_are_refused_before_allocating() {
    let d = tmpdir("inputs", "parts");
    for (name, samples) in [("big", "1000000000000000"), ("huge", "9223372036854775808")] {
        let part = format!(
            r#"{{"taut_robust_partial":2,"meta":{{"scenario":"t1","file":"s.toml","digest":"{}","seed":1,"samples":{samples},"keys":["payload_mass_kg"],"slack_probability_max":null,"allow_sample_errors":false}},"shard":[1,1],"records":[]}}"#,
            "ab".repeat(32)
        );
        let f = d.join(format!("{name}.json"));
        std::fs::write(&f, part).unwrap();
        refused(
            taut().args(["robust", "merge"]).arg(&f),
            &[&format!("{name}.json"), "samples"],
        );
    }
    // a part that is a device
    refused(
        taut().args(["robust", "merge", "/dev/zero"]),
        &["/dev/zero", "character device"],
    );
    let _ = std::fs::remove_dir_all(&d);
}

#[test]
fn a_syntax_error_on_a_very_long_line_prints_a_short_excerpt() {
    let d = tmpdir("inputs", "longline");
    let (s, _) = t1_in(&d, "");
    let text = std::fs::read_to_string(&s).unwrap();
    let f = d.join("long.toml");
    std::fs::write(
        &f,
        format!("{text}\nbad = [{} \"unclosed\n", "1, ".repeat(200_000)),
    )
    .unwrap();
    refused(taut().arg("plan").arg(&f), &["long.toml", "line"]);
    let _ = std::fs::remove_dir_all(&d);
}

//! `taut run --set` of words and booleans: `controller.structure=computed_torque` and
//! `planner.timing=time-optimal` give what the same keys written into the file give (a second
//! route: the file's loader), `planner.allow_violation=true` lets a plan faster than its verified
//! minimum through (and it breaks its bounds); a value of the wrong type is exit 2 naming the key,
//! and the valid words where the key takes words.

mod common;

use common::*;
use std::path::{Path, PathBuf};
use std::time::Duration;

const LIMIT: Duration = Duration::from_secs(120);

/// The line scenario of the two-cable point mass, with `extra` appended, in `d`.
fn line(d: &Path, name: &str, extra: &str) -> PathBuf {
    let text = std::fs::read_to_string(root().join("scenarios/point_mass_2cable_line.toml")).unwrap();
    let robot = root().join("assets/robots/point_mass_2cable.toml");
    let text = text.replace(
        "../assets/robots/point_mass_2cable.toml",
        &robot.display().to_string(),
    );
    let p = d.join(format!("{name}.toml"));
    std::fs::write(&p, format!("{text}\n{extra}")).unwrap();
    p
}

/// `--json` of `taut CMD FILE ARGS`, without the wall-clock keys; exit 0 or 1 required.
fn json(cmd: &str, file: &Path, args: &[&str]) -> serde_json::Value {
    let out = run_within(taut().arg(cmd).arg(file).args(args).arg("--json"), LIMIT);
    assert!(
        matches!(out.status.code(), Some(0 | 1)),
        "{cmd} {args:?}: {}",
        stderr(&out)
    );
    let mut v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    for k in ["wall_s", "real_time_factor", "us_per_step"] {
        v.as_object_mut().unwrap().remove(k);
    }
    v
}

/// Exit 2, the message naming every needle.
fn refused(file: &Path, set: &str, needles: &[&str]) {
    let out = run_within(taut().arg("plan").arg(file).args(["--set", set]), LIMIT);
    let e = stderr(&out);
    assert_eq!(out.status.code(), Some(2), "--set {set}: {e}");
    for n in needles {
        assert!(e.contains(n), "--set {set}: lacks {n:?}: {e}");
    }
}

#[test]
fn a_word_set_from_the_command_line_is_the_word_written_in_the_file() {
    let d = tmpdir("set-values", "words");
    let base = line(&d, "base", "");
    let written = line(&d, "written", "[controller]\nstructure = \"computed_torque\"\n");
    let set = json("run", &base, &["--set", "controller.structure=computed_torque"]);
    assert_eq!(set, json("run", &written, &[]));
    // and the structure changes the run: the default (cascaded) tracks differently
    let default = json("run", &base, &[]);
    assert_ne!(set["tracking_error_max_m"], default["tracking_error_max_m"]);
    // a quoted word is the same word; the timing's word replaces the file's
    let quoted = json("plan", &base, &["--set", "planner.timing=\"time-optimal\""]);
    assert_eq!(quoted["timing"], "time-optimal");
    assert_eq!(quoted, json("plan", &base, &["--timing", "time-optimal"]));
    let _ = std::fs::remove_dir_all(&d);
}

#[test]
fn a_boolean_set_lets_a_plan_faster_than_its_minimum_through() {
    let d = tmpdir("set-values", "bool");
    let base = line(&d, "base", "");
    let fast = ["--set", "planner.time_scale=0.8"];
    refused(&base, "planner.time_scale=0.8", &["planner.time_scale"]);
    let plan = json(
        "plan",
        &base,
        &[fast[0], fast[1], "--set", "planner.allow_violation=true"],
    );
    assert_eq!(plan["verified"], false, "{plan}");
    let nominal = json("plan", &base, &[]);
    let tf = |v: &serde_json::Value| v["tf_s"].as_f64().unwrap();
    assert!((tf(&plan) - 0.8 * tf(&nominal)).abs() < 1e-9 * tf(&nominal));
    let _ = std::fs::remove_dir_all(&d);
}

#[test]
fn a_value_of_the_wrong_type_names_the_key_and_what_it_takes() {
    let d = tmpdir("set-values", "wrong");
    let base = line(&d, "base", "");
    let words = ["controller.structure", "computed_torque", "cascaded"];
    refused(&base, "controller.structure=3", &words);
    refused(&base, "controller.structure=fast", &words);
    refused(&base, "controller.structure=true", &words);
    refused(
        &base,
        "planner.allow_violation=maybe",
        &["planner.allow_violation", "boolean"],
    );
    refused(
        &base,
        "plant.payload_mass_kg=heavy",
        &["plant.payload_mass_kg", "heavy"],
    );
    refused(&base, "name=two words", &["--set name=two words", "quote it"]);
    let _ = std::fs::remove_dir_all(&d);
}

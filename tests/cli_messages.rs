//! Error messages name what the user wrote: the `[plant]` key (not the robot-file key it
//! reaches), the flag and key of `--set`/`--vary` (not a position in an internal copy), the flag
//! of a negative number, the `plant_robot` key of a file that is no robot file; and numbers print
//! short (`1e300`, not 301 digits); a rigid body's Rerun recording is written with the run's
//! other outputs.

mod common;

use common::*;
use std::time::Duration;

const LIMIT: Duration = Duration::from_secs(60);

/// Exit 2 and a message that contains every needle, holds no number of more than 20 digits and
/// no line longer than 400 characters.
fn says(cmd: &mut std::process::Command, needles: &[&str]) -> String {
    let out = run_within(cmd, LIMIT);
    let err = stderr(&out);
    let cmd = format!("{cmd:?}").chars().take(300).collect::<String>();
    assert_eq!(out.status.code(), Some(2), "{cmd:?}: {err}");
    for n in needles {
        assert!(err.contains(n), "{cmd:?}: lacks {n:?}: {err}");
    }
    let longest_digits = err
        .split(|c: char| !c.is_ascii_digit())
        .map(str::len)
        .max()
        .unwrap_or(0);
    assert!(
        longest_digits <= 20,
        "{cmd:?}: a {longest_digits}-digit number: {err}"
    );
    assert!(err.lines().all(|l| l.chars().count() <= 410), "{cmd:?}: {err}");
    err
}

#[test]
fn a_plant_value_that_breaks_a_rule_of_two_keys_is_reported_under_the_plant_key() {
    let d = tmpdir("messages", "plant");
    for (plant, key, rule) in [
        // m1 zG1^2 above the file's inertia about O
        (
            "link1_mass_kg = 10.0",
            "plant.link1_mass_kg",
            "arm.link1_inertia_o_kgm2",
        ),
        // link 1 shorter than its centre of gravity
        ("link1_length_m = 0.2", "plant.link1_length_m", "arm.link1_cog_m"),
        // cable 1's exit moved onto cable 2's
        (
            "cables.0.exit_offset_x_m = 0.712",
            "plant.cables.0.exit_offset_x_m",
            "cables[1].exit_point_m",
        ),
        // extreme values: named, and short
        ("payload_mass_kg = 1e300", "plant.payload_mass_kg", "1e300"),
        (
            "link2_inertia_g_kgm2 = 1e-300",
            "plant.link2_inertia_g_kgm2",
            "1e-300",
        ),
    ] {
        let (s, _) = t1_in(&d, &format!("[plant]\n{plant}\n"));
        let err = says(taut().arg("run").arg(&s), &[&format!("`{key}`"), rule]);
        assert!(
            !err.contains("`arm.") || err.find(key) < err.find("`arm."),
            "{err}"
        );
    }
    let _ = std::fs::remove_dir_all(&d);
}

#[test]
fn set_and_vary_errors_name_the_flag_and_the_key_not_a_copy() {
    let d = tmpdir("messages", "set");
    let (s, _) = t1_in(&d, "");
    let err = says(
        taut().arg("run").arg(&s).args(["--set", "bogus.x=1"]),
        &["--set bogus.x=1", "bogus"],
    );
    assert!(!err.contains("line") && !err.contains("column"), "{err}");
    says(
        taut().arg("sweep").arg(&s).args(["--vary", "bogus.x=1..2"]),
        &["--vary bogus.x", "bogus"],
    );
    says(
        taut()
            .arg("run")
            .arg(&s)
            .args(["--set", "uncertainty.payload_mass_kg=1"]),
        &["--set", "[uncertainty]", "plant.payload_mass_kg"],
    );
    says(
        taut()
            .arg("sweep")
            .arg(&s)
            .args(["--vary", "controller.kp_per_s2=300...400:2"]),
        &["--vary controller.kp_per_s2", "one `..`"],
    );
    says(
        taut().arg("sweep").arg(&s).args([
            "--vary",
            "controller.kp_per_s2=300..400:2",
            "--vary",
            "controller.kp_per_s2=100..200:2",
        ]),
        &["controller.kp_per_s2", "twice"],
    );
    let _ = std::fs::remove_dir_all(&d);
}

#[test]
fn negative_numbers_for_count_flags_name_the_flag() {
    let d = tmpdir("messages", "negative");
    let (s, _) = t1_in(&d, UNCERTAIN);
    for (flags, flag) in [
        (vec!["robust", "--samples", "-1"], "--samples"),
        (vec!["robust", "--seed", "-1"], "--seed"),
        (vec!["robust", "--shard", "-1/2"], "--shard"),
        (
            vec!["robust", "--tune-margin", "--target-slack-probability", "-0.1"],
            "--target-slack-probability",
        ),
        (
            vec!["sweep", "--vary", "controller.kp_per_s2=1..2", "--samples", "-1"],
            "--samples",
        ),
        (
            vec!["sweep", "--vary", "controller.kp_per_s2=1..2", "--seed", "-5"],
            "--seed",
        ),
    ] {
        let err = says(taut().args(&flags).arg(&s), &[flag]);
        assert!(!err.contains("unexpected argument"), "{flags:?}: {err}");
    }
    let _ = std::fs::remove_dir_all(&d);
}

#[test]
fn a_plant_robot_that_is_not_a_robot_file_names_plant_robot() {
    let d = tmpdir("messages", "plant_robot");
    let (s, _) = t1_in(&d, "");
    std::fs::write(d.join("binary.toml"), [b'n', b'a', 0xff, 0xfe, b'\n']).unwrap();
    for target in ["s.toml", "binary.toml"] {
        let text = std::fs::read_to_string(&s).unwrap().replace(
            "robot = \"robot.toml\"",
            &format!("robot = \"robot.toml\"\nplant_robot = \"{target}\""),
        );
        let f = d.join(format!("with_{target}"));
        std::fs::write(&f, text).unwrap();
        says(taut().arg("plan").arg(&f), &["`plant_robot`", target]);
    }
    let _ = std::fs::remove_dir_all(&d);
}

#[test]
fn a_control_rate_of_one_tick_per_step_is_valid() {
    let d = tmpdir("messages", "rate");
    let (s, _) = t1_in(&d, "[sim]\ndt_s = 1e-5\ncontrol_rate_hz = 100000.0\n");
    let out = run_within(taut().arg("plan").arg(&s), LIMIT);
    assert_eq!(out.status.code(), Some(0), "{}", stderr(&out));
    let _ = std::fs::remove_dir_all(&d);
}

#[test]
fn a_rigid_body_s_rerun_recording_is_written_with_the_other_outputs() {
    let scenario = root().join("scenarios/kntu_vertical_rotation.toml");
    let dir = tmpdir("body", "run");
    let (csv, rrd) = (dir.join("run.csv"), dir.join("run.rrd"));
    let out = run_within(
        taut()
            .arg("run")
            .arg(&scenario)
            .arg("--csv")
            .arg(&csv)
            .arg("--rrd")
            .arg(&rrd),
        LIMIT,
    );
    assert_eq!(out.status.code(), Some(0), "{}", stderr(&out));
    // one outline row per scene row, as many as the cables' rows; nothing else left in the folder
    let rows = taut_telemetry::read_back(&rrd).unwrap();
    let outline = rows[taut_telemetry::layout::BODY_OUTLINE];
    assert!(outline > 10, "{rows:?}");
    assert_eq!(rows[&taut_telemetry::layout::cable(0)], outline, "{rows:?}");
    assert!(csv.is_file());
    assert_eq!(std::fs::read_dir(&dir).unwrap().count(), 2);
    let _ = std::fs::remove_dir_all(&dir);
}

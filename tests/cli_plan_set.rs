//! `taut plan --set`: a key set on the command line plans exactly what the file with that key
//! edited plans, a heavier payload needs more tension, and a bad key is refused by `plan` with the
//! message `run` gives.

mod common;

use common::*;
use std::time::Duration;

const LIMIT: Duration = Duration::from_secs(120);

fn plan_json(cmd: &mut std::process::Command) -> serde_json::Value {
    let out = run_within(cmd.arg("--json"), LIMIT);
    assert!(out.status.success(), "{}", stderr(&out));
    serde_json::from_slice(&out.stdout).unwrap()
}

fn numbers(v: &serde_json::Value) -> Vec<f64> {
    v.as_array()
        .unwrap()
        .iter()
        .map(|x| x.as_f64().unwrap())
        .collect()
}

#[test]
fn a_set_key_plans_what_the_edited_file_plans() {
    let d = tmpdir("plan-set", "edited");
    let (s, _) = t1_in(&d, "");
    let base = plan_json(taut().arg("plan").arg(&s));
    let set = plan_json(
        taut()
            .arg("plan")
            .arg(&s)
            .args(["--set", "overrides.payload_mass_kg=3.0"]),
    );
    // the same file with the key written in it, read by the ordinary loader
    let e = d.join("edited.toml");
    let text = std::fs::read_to_string(&s).unwrap();
    std::fs::write(&e, text + "\n[overrides]\npayload_mass_kg = 3.0\n").unwrap();
    let edited = plan_json(taut().arg("plan").arg(&e));
    assert_eq!(set, edited, "--set and the edited file plan differently");
    // a heavier payload (1.977 -> 3.0 kg) hangs on the same cables: every cable's largest planned
    // tension rises, and the plan changes
    assert_ne!(set, base);
    let (hi_base, hi_set) = (numbers(&base["tension_max_n"]), numbers(&set["tension_max_n"]));
    assert_eq!(hi_base.len(), hi_set.len());
    for (i, (b, h)) in hi_base.iter().zip(&hi_set).enumerate() {
        assert!(
            h > b,
            "cable {}: max tension {h} N with 3 kg, {b} N with 1.977 kg",
            i + 1
        );
    }
}

#[test]
fn a_set_key_that_changes_the_timing_key_is_overridden_by_the_timing_flag() {
    let d = tmpdir("plan-set", "timing");
    let (s, _) = t1_in(&d, "");
    let flag = plan_json(taut().arg("plan").arg(&s).args([
        "--set",
        "planner.grid_points=400",
        "--timing",
        "time-optimal",
    ]));
    let e = d.join("edited.toml");
    let text = std::fs::read_to_string(&s)
        .unwrap()
        .replace("timing = \"quintic\"", "timing = \"time-optimal\"")
        .replace("grid_points = 1000", "grid_points = 400");
    std::fs::write(&e, text).unwrap();
    assert_eq!(flag, plan_json(taut().arg("plan").arg(&e)));
}

#[test]
fn plan_refuses_a_bad_key_as_run_does() {
    let d = tmpdir("plan-set", "bad");
    let (s, _) = t1_in(&d, "");
    for set in [
        "bogus.x=1",
        "overrides.payload_mass_kg=-1",
        "overrides.payload_mass_kg",
        "uncertainty.payload_mass_kg=1",
        "a.b.c.d.e=1",
    ] {
        let plan = run_within(taut().arg("plan").arg(&s).args(["--set", set]), LIMIT);
        let run = run_within(taut().arg("run").arg(&s).args(["--set", set]), LIMIT);
        assert_eq!(plan.status.code(), Some(2), "plan --set {set}: {}", stderr(&plan));
        assert_eq!(run.status.code(), Some(2), "run --set {set}: {}", stderr(&run));
        assert_eq!(stderr(&plan), stderr(&run), "--set {set}");
        assert!(stderr(&plan).contains("--set"), "--set {set}: {}", stderr(&plan));
    }
    let twice = run_within(
        taut().arg("plan").arg(&s).args([
            "--set",
            "overrides.payload_mass_kg=2",
            "--set",
            "overrides.payload_mass_kg=3",
        ]),
        LIMIT,
    );
    assert_eq!(twice.status.code(), Some(2));
    assert!(stderr(&twice).contains("set twice"), "{}", stderr(&twice));
}

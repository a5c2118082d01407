//! Studies that cannot lie, from the outside: a merged study gives the unsharded study's text and
//! exit code, verdict included; parts of a scenario edited between shards are refused while
//! `./s.toml` and `/abs/s.toml` are one study; a study whose samples could not run fails (unless
//! allowed) and says so first; `[uncertainty]` is checked by every command that loads the file.

mod common;

use common::*;
use std::path::Path;
use std::process::Output;
use std::time::Duration;

const LIMIT: Duration = Duration::from_secs(300);

fn text(out: &Output) -> String {
    String::from_utf8_lossy(&out.stdout).to_string()
}

/// Shards `1/2` and `2/2` of `scenario` (as spelled) run in `dir`, merged; the merge's output.
fn sharded(dir: &Path, spellings: [&str; 2], samples: &str, extra: &[&str]) -> Output {
    let mut parts = Vec::new();
    for (k, spelling) in spellings.iter().enumerate() {
        let part = format!("part{}.json", k + 1);
        let out = run_within(
            taut()
                .current_dir(dir)
                .args(["robust", spelling, "--samples", samples])
                .args(extra)
                .args(["--shard", &format!("{}/2", k + 1), "--out", &part]),
            LIMIT,
        );
        assert_eq!(out.status.code(), Some(0), "{}", stderr(&out));
        parts.push(part);
    }
    run_within(
        taut().current_dir(dir).args(["robust", "merge"]).args(&parts),
        LIMIT,
    )
}

#[test]
fn a_merged_study_keeps_the_verdict_and_the_exit_code() {
    let d = tmpdir("studies", "verdict");
    // 4 samples without slack: the 95 % upper end is 0.49, above the limit 0.1
    let (s, _) = t1_in(&d, "");
    let text_s = std::fs::read_to_string(&s)
        .unwrap()
        .replace("[checks]", "[checks]\nslack_probability_max = 0.1");
    std::fs::write(&s, text_s + UNCERTAIN).unwrap();
    let whole = run_within(
        taut()
            .current_dir(&d)
            .args(["robust", "s.toml", "--samples", "4"]),
        LIMIT,
    );
    assert_eq!(whole.status.code(), Some(1), "{}", stderr(&whole));
    assert!(
        text(&whole).contains("check        FAIL  slack_probability_max"),
        "{}",
        text(&whole)
    );
    // one shard named ./s.toml, the other by its absolute path: the same study
    let abs = s.to_str().unwrap().to_string();
    let merged = sharded(&d, ["s.toml", &abs], "4", &[]);
    assert_eq!(merged.status.code(), Some(1), "{}", stderr(&merged));
    assert_eq!(text(&merged), text(&whole));
    let _ = std::fs::remove_dir_all(&d);
}

#[test]
fn parts_of_a_scenario_edited_between_shards_are_refused() {
    let d = tmpdir("studies", "edited");
    let (s, _) = t1_in(&d, UNCERTAIN);
    let run = |k: usize| {
        let out = run_within(
            taut()
                .current_dir(&d)
                .args([
                    "robust",
                    "s.toml",
                    "--samples",
                    "4",
                    "--shard",
                    &format!("{k}/2"),
                    "--out",
                ])
                .arg(format!("part{k}.json")),
            LIMIT,
        );
        assert_eq!(out.status.code(), Some(0), "{}", stderr(&out));
    };
    run(1);
    // the robot file changes between the shards (the scenario text does not)
    let robot = d.join("robot.toml");
    let r = std::fs::read_to_string(&robot)
        .unwrap()
        .replace("mass_kg = 1.977", "mass_kg = 1.9");
    std::fs::write(&robot, r).unwrap();
    run(2);
    let out = run_within(
        taut()
            .current_dir(&d)
            .args(["robust", "merge", "part1.json", "part2.json"]),
        LIMIT,
    );
    let err = stderr(&out);
    assert_eq!(out.status.code(), Some(2), "{err}");
    assert!(err.contains("part2.json") && err.contains("digests"), "{err}");
    drop(s);
    let _ = std::fs::remove_dir_all(&d);
}

#[test]
fn samples_that_could_not_run_fail_the_study_unless_allowed() {
    let d = tmpdir("studies", "errors");
    // pulley inertias of 1e-11 kg m^2: every sample's simulation diverges
    let (s, _) = t1_in(
        &d,
        "[uncertainty]\ncable_pulley_inertia_kgm2 = { uniform = [1e-11, 2e-11] }\n",
    );
    let rrd = d.join("worst.rrd");
    let out = run_within(
        taut()
            .arg("robust")
            .arg(&s)
            .args(["--samples", "3", "--rrd-worst"])
            .arg(&rrd),
        LIMIT,
    );
    let t = text(&out);
    assert_eq!(out.status.code(), Some(1), "{t}{}", stderr(&out));
    // the summary leads with them: the line after the header
    assert!(
        t.lines()
            .nth(1)
            .unwrap()
            .starts_with("errors       3 of 3 samples could not run"),
        "{t}"
    );
    assert!(t.ends_with("result       FAIL\n"), "{t}");
    assert!(
        stderr(&out).contains("--rrd-worst") && !rrd.exists(),
        "{}",
        stderr(&out)
    );
    // allowed, a study in which no sample ran still fails; the merge says the same
    let out = run_within(
        taut()
            .arg("robust")
            .arg(&s)
            .args(["--samples", "3", "--allow-sample-errors"]),
        LIMIT,
    );
    assert_eq!(out.status.code(), Some(1), "{}", text(&out));
    let merged = sharded(&d, ["s.toml", "s.toml"], "3", &["--allow-sample-errors"]);
    assert_eq!(merged.status.code(), Some(1));
    assert_eq!(
        text(&merged).replace("(s.toml)", ""),
        text(&out).replace(&format!("({})", s.display()), "")
    );
    let _ = std::fs::remove_dir_all(&d);
}

#[test]
fn uncertainty_is_checked_by_every_command_that_loads_the_file() {
    let d = tmpdir("studies", "uncertainty");
    let (s, _) = t1_in(&d, "[uncertainty]\nbogus = { gamma = 1 }\n");
    for cmd in [
        vec!["plan"],
        vec!["run"],
        vec!["check"],
        vec!["robust", "--samples", "2"],
    ] {
        let out = run_within(taut().args(&cmd).arg(&s), LIMIT);
        let all = text(&out) + &stderr(&out);
        assert_eq!(out.status.code(), Some(2), "{cmd:?}: {all}");
        assert!(all.contains("uncertainty.bogus"), "{cmd:?}: {all}");
    }
    let _ = std::fs::remove_dir_all(&d);
}

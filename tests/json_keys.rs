//! One set of JSON keys for every robot: `taut sew ROBOT --json`, and `taut plan`, `run`,
//! `compare`, `check` and `robust` with `--json` on a scenario of each robot file of `assets/robots/` (point payloads, the
//! paper's arm, redundant and horizontal robots) print the same keys at every level; a key that
//! means nothing for a robot is present with `null` (docs/outputs.md). The comparison is of key
//! paths, not values: an element of an array stands for every element (`checks[].name`), and an
//! empty array's element keys are not known, so a robot with no slack event is not compared below
//! `slack_events[]`; nor are a `null` key's (a rigid body's `quintic_rule`).

mod common;

use common::robots::{robots, scenario};
use common::*;
use std::collections::{BTreeMap, BTreeSet};
use std::time::Duration;

const LIMIT: Duration = Duration::from_secs(300);

/// The key paths of one output, and the paths of its empty arrays.
type KeySets = (BTreeSet<String>, BTreeSet<String>);

/// The key paths of `v` (`a`, `a.b`, `a[].c`), and the paths of its empty arrays.
fn paths(v: &serde_json::Value, at: &str, keys: &mut BTreeSet<String>, empty: &mut BTreeSet<String>) {
    match v {
        serde_json::Value::Object(o) => {
            for (k, x) in o {
                let p = if at.is_empty() {
                    k.clone()
                } else {
                    format!("{at}.{k}")
                };
                keys.insert(p.clone());
                paths(x, &p, keys, empty);
            }
        }
        serde_json::Value::Array(a) if a.is_empty() => {
            empty.insert(format!("{at}[]"));
        }
        // a key that means nothing for this robot: present with null, its inner keys unknown
        serde_json::Value::Null => {
            empty.insert(format!("{at}."));
        }
        serde_json::Value::Array(a) => {
            for x in a {
                paths(x, &format!("{at}[]"), keys, empty);
            }
        }
        _ => {}
    }
}

/// Where the key sets of `got` differ from the union over every robot, beyond what `got`'s empty
/// arrays hide.
fn differences(all: &BTreeSet<String>, keys: &BTreeSet<String>, empty: &BTreeSet<String>) -> Vec<String> {
    let hidden = |p: &str| empty.iter().any(|e| p.starts_with(e.as_str()));
    all.iter()
        .filter(|p| !keys.contains(*p) && !hidden(p))
        .map(|p| format!("lacks {p}"))
        .collect()
}

fn json_of(cmd: &mut std::process::Command, what: &str) -> serde_json::Value {
    let out = run_within(cmd, LIMIT);
    assert!(
        out.status.code() == Some(0) || out.status.code() == Some(1),
        "{what}: {}",
        stderr(&out)
    );
    serde_json::from_slice(&out.stdout).unwrap_or_else(|e| panic!("{what}: {e}"))
}

#[test]
fn every_robot_prints_the_same_json_keys_for_every_command() {
    // command -> robot -> (keys, empty arrays)
    let mut seen: BTreeMap<&str, BTreeMap<String, KeySets>> = BTreeMap::new();
    let robots = robots();
    assert!(robots.len() >= 8, "{} robot files", robots.len());
    for (name, file, r) in &robots {
        let d = tmpdir("json-keys", name);
        let m = r.params.payload.mass_kg;
        let extra = format!(
            "[checks]\nslack = \"forbidden\"\ntracking_error_max_m = 1.0\n\
             [uncertainty]\npayload_mass_kg = {{ uniform = [{}, {}] }}\n",
            0.98 * m,
            1.02 * m
        );
        let sc = scenario(&d, name, file, r, &extra);
        let mut outputs = vec![
            (
                "sew",
                json_of(
                    taut()
                        .arg("sew")
                        .arg(file)
                        .args(["--json", "--nx", "12", "--ny", "12"]),
                    &format!("{name} sew"),
                ),
            ),
            (
                "plan",
                json_of(taut().arg("plan").arg(&sc).arg("--json"), &format!("{name} plan")),
            ),
            (
                "run",
                json_of(taut().arg("run").arg(&sc).arg("--json"), &format!("{name} run")),
            ),
            (
                "check",
                json_of(
                    taut().arg("check").arg(&sc).arg("--json"),
                    &format!("{name} check"),
                ),
            ),
        ];
        outputs.extend([
            (
                "compare",
                json_of(
                    taut().arg("compare").arg(&sc).arg("--json"),
                    &format!("{name} compare"),
                ),
            ),
            (
                "robust",
                json_of(
                    taut().arg("robust").arg(&sc).args(["--samples", "4", "--json"]),
                    &format!("{name} robust"),
                ),
            ),
        ]);
        for (command, v) in outputs {
            let (mut keys, mut empty) = (BTreeSet::new(), BTreeSet::new());
            paths(&v, "", &mut keys, &mut empty);
            seen.entry(command)
                .or_default()
                .insert(name.clone(), (keys, empty));
        }
    }
    let mut wrong = Vec::new();
    for (command, by_robot) in &seen {
        let all: BTreeSet<String> = by_robot.values().flat_map(|(k, _)| k.iter().cloned()).collect();
        for (robot, (keys, empty)) in by_robot {
            for d in differences(&all, keys, empty) {
                wrong.push(format!("{command} --json on {robot}: {d}"));
            }
        }
    }
    assert!(wrong.is_empty(), "{}", wrong.join("\n"));
    // the comparison can fail: a key set that lacks a key is found
    let (mut keys, mut empty) = (BTreeSet::new(), BTreeSet::new());
    paths(
        &serde_json::json!({"a": 1, "b": [{"c": 2}], "e": [], "n": null}),
        "",
        &mut keys,
        &mut empty,
    );
    let all: BTreeSet<String> = ["a", "b", "b[].c", "b[].d", "e", "e[].f", "g", "n", "n.x"]
        .map(String::from)
        .into();
    assert_eq!(differences(&all, &keys, &empty), ["lacks b[].d", "lacks g"]);
}

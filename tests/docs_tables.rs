//! `docs/scenarios.md` cannot drift from the code: its tables of `[planner]`, `[sim]`,
//! `[controller]`, `[sensors]` and `[checks]` are read, and
//! - every documented default equals what the code gives for an empty table (deserialised, then
//!   serialised back to TOML: an "unset" default is an absent key);
//! - every documented numeric bound is fed just inside and just outside (in a copy of the paper's
//!   T1), and the scenario must load and plan-validate inside and be rejected outside, the error
//!   naming the key.

use std::path::{Path, PathBuf};
use taut_robot::Robot;

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

/// One row of a table: key, type, default, valid.
#[derive(Debug, Clone)]
struct Row {
    key: String,
    ty: String,
    default: String,
    valid: String,
}

/// The rows of the table under the heading `` ## `[name]` ``.
fn table(doc: &str, name: &str) -> Vec<Row> {
    let heading = format!("## `[{name}]`");
    let start = doc
        .find(&heading)
        .unwrap_or_else(|| panic!("no heading {heading}"));
    let body = &doc[start + heading.len()..];
    let body = &body[..body.find("\n## ").unwrap_or(body.len())];
    let mut rows = Vec::new();
    let mut header: Option<Vec<String>> = None;
    for line in body.lines().filter(|l| l.starts_with('|')) {
        // split on `|` that is not escaped as `\|`
        let cells: Vec<String> = line
            .replace("\\|", "\u{1}")
            .split('|')
            .map(|c| c.trim().replace('\u{1}', "|"))
            .collect();
        let cells = cells[1..cells.len() - 1].to_vec();
        match &header {
            None => header = Some(cells),
            Some(_) if cells[0].starts_with("---") => {}
            Some(h) => {
                let col = |n: &str| cells[h.iter().position(|x| x == n).unwrap()].clone();
                rows.push(Row {
                    key: col("key").trim_matches('`').to_string(),
                    ty: col("type"),
                    default: col("default"),
                    valid: col("valid").replace('`', ""),
                });
            }
        }
    }
    assert!(!rows.is_empty(), "table [{name}] has no rows");
    rows
}

fn doc() -> String {
    std::fs::read_to_string(root().join("docs/scenarios.md")).unwrap()
}

/// The code's defaults of a table: the empty table deserialised, serialised back.
fn code_defaults(name: &str) -> toml::Table {
    fn back<T: serde::Serialize>(v: T) -> toml::Table {
        toml::Table::try_from(v).unwrap()
    }
    match name {
        "planner" => back(toml::from_str::<taut_planner::PlannerSettings>("").unwrap()),
        "sim" | "controller" | "sensors" => {
            let all = back(toml::from_str::<taut_sim::RunTables>("").unwrap());
            all[name].as_table().unwrap().clone()
        }
        "checks" => back(toml::from_str::<taut::checks::ChecksSpec>("").unwrap()),
        _ => unreachable!(),
    }
}

const TABLES: [&str; 5] = ["planner", "sim", "controller", "sensors", "checks"];

#[test]
fn documented_defaults_are_the_code_defaults() {
    let doc = doc();
    for name in TABLES {
        let code = code_defaults(name);
        let rows = table(&doc, name);
        for r in &rows {
            let d = r.default.trim_matches('`');
            let got = code.get(&r.key);
            if d.starts_with("unset") {
                assert!(
                    got.is_none(),
                    "[{name}] {}: documented unset, code {got:?}",
                    r.key
                );
                continue;
            }
            let want: toml::Value = toml::from_str::<toml::Table>(&format!("v = {d}"))
                .unwrap_or_else(|e| panic!("[{name}] {}: default {d:?} is not TOML: {e}", r.key))["v"]
                .clone();
            let got = got.unwrap_or_else(|| panic!("[{name}] {}: no such key in the code", r.key));
            let same = match (want.as_float().or(want.as_integer().map(|i| i as f64)), got) {
                (Some(w), toml::Value::Float(g)) => w == *g,
                (Some(w), toml::Value::Integer(g)) => w == *g as f64,
                _ => &want == got,
            };
            assert!(same, "[{name}] {}: documented {want}, code {got}", r.key);
        }
        // and the documentation lists every key of the code
        for k in code.keys() {
            assert!(rows.iter().any(|r| &r.key == k), "[{name}] {k} is not documented");
        }
    }
}

/// A documented bound: value, whether the value itself is valid, and whether it is a lower bound.
#[derive(Debug, Clone, Copy)]
struct Bound {
    value: f64,
    closed: bool,
    lower: bool,
}

/// Numbers in a bound, with the symbols the tables use for the default control rate.
fn number(s: &str) -> Option<f64> {
    let s = s.trim().replace(' ', "").replace('−', "-");
    match s.as_str() {
        // `(0, 0.5 × R]`: R is sim.control_rate_hz, 1000 by default
        "0.5×R" => Some(500.0),
        // `(0, 1/dt_s]`: dt_s is 1e-4 by default
        "1/dt_s" => Some(1e4),
        _ => s.parse().ok(),
    }
}

/// The numeric bounds of a `valid` cell; `None` if it has none this test can read.
fn bounds(valid: &str) -> Option<Vec<Bound>> {
    // the smooth margin's bound, (tension_max − tension_min)/2 of the Padova robot
    let v = valid.trim().replace("(tension_max − tension_min)/2", "100");
    let first = v.split([';']).next().unwrap().trim();
    if let Some(rest) = first.strip_prefix(['(', '[']) {
        let (lo, rest) = rest.split_once(',')?;
        let close = rest.find([')', ']'])?;
        let hi = &rest[..close];
        return Some(vec![
            Bound {
                value: number(lo)?,
                closed: first.starts_with('['),
                lower: true,
            },
            Bound {
                value: number(hi)?,
                closed: rest[close..].starts_with(']'),
                lower: false,
            },
        ]);
    }
    if let Some((lo, hi)) = first.split_once("..=") {
        return Some(vec![
            Bound {
                value: number(lo)?,
                closed: true,
                lower: true,
            },
            Bound {
                value: number(hi.split(['(', ',']).next().unwrap())?,
                closed: true,
                lower: false,
            },
        ]);
    }
    let lower = |s: &str| -> Option<Bound> {
        let s = s
            .trim()
            .trim_start_matches("finite")
            .trim_start_matches(',')
            .trim();
        let (closed, n) = if let Some(n) = s.strip_prefix('≥') {
            (true, n)
        } else if let Some(n) = s.strip_prefix('>') {
            (false, n)
        } else {
            return None;
        };
        Some(Bound {
            value: number(n.split(',').next().unwrap())?,
            closed,
            lower: true,
        })
    };
    lower(first).map(|b| vec![b])
}

/// Keys whose valid range depends on `key`, set so that only `key` decides: the control rate
/// must divide the physics rate and bounds the observer bandwidths and the tension estimate's
/// filter (`0.5 R`); a structure's gains need that structure.
fn companions(name: &str, key: &str) -> &'static [(&'static str, &'static str, &'static str)] {
    match (name, key) {
        ("sim", "dt_s") => &[
            ("sim", "control_rate_hz", "100.0"),
            ("controller", "observer_bandwidth_rad_per_s", "40.0"),
            ("controller", "pulley_observer_bandwidth_rad_per_s", "40.0"),
        ],
        ("sim", "control_rate_hz") => &[
            ("controller", "observer_bandwidth_rad_per_s", "1e-10"),
            ("controller", "pulley_observer_bandwidth_rad_per_s", "1e-10"),
            ("sensors", "estimate_filter_hz", "1e-10"),
        ],
        // the computed-torque structure's gains mean something only with that structure
        ("controller", "kp_per_s2" | "kd_per_s" | "ki_per_s3" | "integral_limit_mps2") => {
            &[("controller", "structure", "\"computed_torque\"")]
        }
        // a link's length and inertia fed near 0 need its centre of gravity at the joint
        ("plant", "link1_length_m") | ("plant", "link1_inertia_o_kgm2") => &[("plant", "link1_cog_m", "0.0")],
        ("plant", "link2_length_m") => &[("plant", "link2_cog_m", "0.0")],
        _ => &[],
    }
}

/// Paper T1 with `[name] key = value` (and its companions).
fn scenario_with(name: &str, key: &str, value: &str) -> String {
    scenario_from("paper_t1_line", name, key, value)
}

/// `scenarios/BASE.toml` with `[name] key = value` (and its companions).
fn scenario_from(base: &str, name: &str, key: &str, value: &str) -> String {
    let t1 = std::fs::read_to_string(root().join(format!("scenarios/{base}.toml"))).unwrap();
    let mut doc: toml::Table = toml::from_str(&t1).unwrap();
    for (n, k, v) in companions(name, key) {
        let t = doc
            .entry(n.to_string())
            .or_insert_with(|| toml::Value::Table(toml::Table::new()));
        t.as_table_mut().unwrap().insert(
            k.to_string(),
            toml::from_str::<toml::Table>(&format!("v = {v}")).unwrap()["v"].clone(),
        );
    }
    let entry = doc
        .entry(name.to_string())
        .or_insert_with(|| toml::Value::Table(toml::Table::new()));
    let table = entry.as_table_mut().unwrap();
    table.insert(
        key.to_string(),
        toml::from_str::<toml::Table>(&format!("v = {value}")).unwrap()["v"].clone(),
    );
    toml::to_string(&doc).unwrap()
}

/// Load the text as a scenario and validate its plan request: `Ok` or the error text.
fn accepts(text: &str, robot: &Robot, file: &Path) -> Result<(), String> {
    let sc = taut::Scenario::from_text(text, &file.display().to_string(), robot.clone())
        .map_err(|e| e.to_string())?;
    sc.request.validate().map_err(|e| e.to_string())
}

#[test]
fn documented_ranges_are_the_validators_ranges() {
    let doc = doc();
    let robot = Robot::load(&root().join("assets/robots/padova_2cable.toml")).unwrap();
    // a key of a rigid body only: its bounds on the KNTU platform's line, and an error on T1
    let body = Robot::load(&root().join("assets/robots/kntu_planar_4cable_vertical.toml")).unwrap();
    let file = root().join("scenarios/docs_check.toml");
    let mut checked = 0;
    let mut failures = Vec::new();
    for name in TABLES {
        for r in table(&doc, name) {
            let numeric = r.ty.contains("float") || r.ty.contains("integer");
            let Some(bs) = bounds(&r.valid) else {
                // only words, booleans and ranges that are not intervals (a cable number, a
                // window, a bound relative to another key) have no numeric bounds to feed
                assert!(
                    !numeric
                        // the seed's range is its TOML type (a non-negative integer)
                        || ["tension_min_n", "estimated_tension_min_n", "tension_max_n", "slack_cable", "slack_start_window_s", "seed"]
                            .contains(&r.key.as_str()),
                    "[{name}] {}: cannot read the range {:?}",
                    r.key,
                    r.valid
                );
                continue;
            };
            let integer = r.ty.contains("integer");
            for b in bs {
                let step = if integer {
                    1.0
                } else {
                    1e-9 * b.value.abs().max(1.0)
                };
                let toward_inside = if b.lower { step } else { -step };
                let inside = if b.closed {
                    b.value
                } else {
                    b.value + toward_inside
                };
                let outside = if b.closed {
                    b.value - toward_inside
                } else {
                    b.value
                };
                for (x, want_ok) in [(inside, true), (outside, false)] {
                    let lit = if integer {
                        format!("{}", x as i64)
                    } else {
                        format!("{x:?}")
                    };
                    let got = if r.valid.contains("a rigid body only") {
                        let point = accepts(&scenario_with(name, &r.key, &lit), &robot, &file);
                        if !point
                            .as_ref()
                            .is_err_and(|e| e.contains(&format!("{name}.{}", r.key)))
                        {
                            failures.push(format!("{name}.{} on a point payload: {point:?}", r.key));
                        }
                        let text = scenario_from("kntu_vertical_line", name, &r.key, &lit);
                        accepts(&text, &body, &file)
                    } else {
                        accepts(&scenario_with(name, &r.key, &lit), &robot, &file)
                    };
                    let key = format!("{name}.{}", r.key);
                    match (&got, want_ok) {
                        (Ok(()), true) => {}
                        (Err(e), false) if e.contains(&key) => {}
                        // a negative whole number for an unsigned key: rejected by its TOML type,
                        // the message pointing at the key's line
                        (Err(e), false)
                            if integer
                                && x < 0.0
                                && e.contains(&format!("{} = ", r.key))
                                && e.contains("expected usize") => {}
                        _ => failures.push(format!(
                            "{key} = {lit} ({:?}): expected {}, got {got:?}",
                            r.valid,
                            if want_ok {
                                "accept"
                            } else {
                                "reject naming the key"
                            }
                        )),
                    }
                    checked += 1;
                }
            }
        }
    }
    assert!(failures.is_empty(), "{}", failures.join("\n"));
    eprintln!("{checked} values at documented bounds checked");
    assert!(checked >= 40, "only {checked} bounds checked");
}

/// `[plant]`: the documented keys are exactly `taut::plant::plant_keys()`, with the same valid
/// ranges, and every numeric bound is fed just inside (accepted) and just outside (rejected naming
/// `plant.KEY`), for a `cable_KEY` row also in its one-cable spelling `cables.1.KEY`, a chain's
/// link row `chain.links.K.FIELD` on the hybrid's first and last links.
#[test]
fn documented_plant_keys_are_the_code_keys() {
    let doc = doc();
    let robot = Robot::load(&root().join("assets/robots/padova_2cable.toml")).unwrap();
    let file = root().join("scenarios/docs_check.toml");
    let mut documented = Vec::new();
    let mut doc_names: Vec<String> = Vec::new();
    for r in table(&doc, "plant") {
        doc_names.push(r.key.clone());
        let names = match (r.key.strip_prefix("cable_"), r.key.strip_prefix("chain.links.K.")) {
            (Some(k), _) => vec![r.key.clone(), format!("cables.1.{k}")],
            // a chain's link: the first and the last of the hybrid's three
            (_, Some(k)) => vec![format!("chain.links.0.{k}"), format!("chain.links.2.{k}")],
            _ => vec![r.key.clone()],
        };
        for name in names {
            documented.push((name, r.clone()));
        }
    }
    let mut code: Vec<&str> = taut::plant::plant_keys()
        .iter()
        .chain(taut::plant::link_plant_keys())
        .map(|k| k.name)
        .collect();
    let hybrid = Robot::load(&root().join("assets/robots/hybrid_3link_welded_3cable.toml")).unwrap();
    let mut doc_names: Vec<&str> = doc_names.iter().map(String::as_str).collect();
    code.sort();
    doc_names.sort();
    assert_eq!(doc_names, code);
    let (mut checked, mut failures) = (0, Vec::new());
    for (name, r) in &documented {
        let k = taut::plant::plant_key(name).unwrap();
        assert_eq!(r.valid, k.valid.replace('`', ""), "[plant] {name}");
        let Some(bs) = bounds(&r.valid) else {
            continue;
        };
        for b in bs {
            let step = 1e-9 * b.value.abs().max(1.0);
            let toward_inside = if b.lower { step } else { -step };
            let (inside, outside) = if b.closed {
                (b.value, b.value - toward_inside)
            } else {
                (b.value + toward_inside, b.value)
            };
            for (x, want_ok) in [(inside, true), (outside, false)] {
                let got = if name.starts_with("chain.") {
                    let text = scenario_from("hybrid_line", "plant", name, &format!("{x:?}"));
                    accepts(&text, &hybrid, &file)
                } else {
                    accepts(&scenario_with("plant", name, &format!("{x:?}")), &robot, &file)
                };
                let key = format!("plant.{name}");
                match (&got, want_ok) {
                    (Ok(()), true) => {}
                    (Err(e), false) if e.contains(&key) => {}
                    _ => failures.push(format!(
                        "{key} = {x:?} ({:?}): want ok {want_ok}, got {got:?}",
                        r.valid
                    )),
                }
                checked += 1;
            }
        }
    }
    assert!(failures.is_empty(), "{}", failures.join("\n"));
    assert!(checked >= 60, "only {checked} plant bounds checked");
}

/// The `[[cables]]` table of the robot-file docs lists exactly the keys a cable takes, in order.
#[test]
fn documented_cable_keys_are_the_robot_file_keys() {
    let doc = doc();
    let start = doc.find("## `[[cables]]`").expect("a [[cables]] heading");
    let body = &doc[start..];
    let body = &body[..body[3..].find("\n#").map_or(body.len(), |i| i + 3)];
    let keys: Vec<String> = body
        .lines()
        .filter(|l| l.starts_with("| `"))
        .map(|l| l[3..].split('`').next().unwrap().to_string())
        .collect();
    assert_eq!(keys, taut_robot::RobotParams::cable_keys());
}

/// The keys of a documented robot-file table (under `heading`), in order.
fn robot_table_keys(heading: &str) -> Vec<String> {
    let doc = doc();
    let start = doc.find(heading).unwrap_or_else(|| panic!("a {heading} heading"));
    let body = &doc[start + heading.len()..];
    let body = &body[..body.find("\n#").unwrap_or(body.len())];
    body.lines()
        .filter(|l| l.starts_with("| `"))
        .map(|l| l[3..].split('`').next().unwrap().to_string())
        .collect()
}

/// The `[chain]` and `[[chain.links]]` tables list exactly the keys the reader takes, in order.
#[test]
fn documented_chain_keys_are_the_robot_file_keys() {
    let (chain, link) = taut_robot::RobotParams::chain_keys();
    assert_eq!(robot_table_keys("## `[chain]`"), chain);
    assert_eq!(robot_table_keys("## `[[chain.links]]`"), link);
}

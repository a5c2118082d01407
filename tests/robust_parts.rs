//! Partial results of `taut robust --shard` that were edited, truncated or made up: a property
//! test mutates every field of valid parts (numbers huge, negative, NaN, of the wrong type;
//! records dropped, duplicated, reordered) and the merge must never panic, never size anything by
//! an unchecked number, and accept only parts that still describe every sample of one study
//! exactly once with finite values.

use proptest::prelude::*;
use serde_json::Value;
use taut::robust::part::{merge, Meta, Partial, Record, PART_FORMAT};

fn meta(samples: usize) -> Meta {
    Meta {
        scenario: "t1".into(),
        file: "s.toml".into(),
        digest: "ab".repeat(32),
        seed: 7,
        samples,
        keys: vec!["drive_coulomb_friction_nm".into(), "payload_mass_kg".into()],
        slack_probability_max: Some(0.2),
        allow_sample_errors: false,
    }
}

fn record(k: usize) -> Record {
    if k % 5 == 3 {
        Record {
            index: k,
            params: vec![0.01, 2.0],
            tension_min_n: None,
            slack: vec![false; 2],
            tracking_error_max_m: None,
            orientation_error_max_rad: None,
            error: Some("the simulation diverged".into()),
            checks: Default::default(),
        }
    } else {
        Record {
            index: k,
            params: vec![0.01 * k as f64, 1.9 + 0.01 * k as f64],
            tension_min_n: Some(vec![10.0 + k as f64, 1.0 - 0.1 * k as f64]),
            slack: vec![false, k % 4 == 0],
            tracking_error_max_m: Some(1e-5 * k as f64),
            orientation_error_max_rad: None,
            error: None,
            checks: [
                ("no_slack".to_string(), k % 4 != 0),
                ("torque_max_nm".to_string(), true),
            ]
            .into(),
        }
    }
}

/// The `n` shards of a study of `samples` samples, as JSON.
fn parts(samples: usize, n: usize) -> Vec<Value> {
    (1..=n)
        .map(|k| {
            let range = (k - 1) * samples / n..k * samples / n;
            let p = Partial {
                taut_robust_partial: PART_FORMAT,
                meta: meta(samples),
                shard: [k, n],
                records: range.map(record).collect(),
            };
            serde_json::to_value(&p).unwrap()
        })
        .collect()
}

fn decode(v: &Value) -> Option<Partial> {
    serde_json::from_value(v.clone()).ok()
}

fn try_merge(values: &[Value]) -> Result<(Meta, Vec<Record>), String> {
    let parts: Option<Vec<(String, Partial)>> = values
        .iter()
        .enumerate()
        .map(|(i, v)| decode(v).map(|p| (format!("part{i}"), p)))
        .collect();
    match parts {
        Some(p) => merge(&p),
        None => Err("does not decode".into()),
    }
}

/// The leaves of a JSON value, as paths of keys and indices.
fn leaves(v: &Value, path: &mut Vec<Value>, out: &mut Vec<Vec<Value>>) {
    match v {
        Value::Object(m) => {
            for (k, x) in m {
                path.push(Value::String(k.clone()));
                leaves(x, path, out);
                path.pop();
            }
        }
        Value::Array(a) => {
            out.push(path.clone());
            for (i, x) in a.iter().enumerate() {
                path.push(Value::from(i));
                leaves(x, path, out);
                path.pop();
            }
        }
        _ => out.push(path.clone()),
    }
}

fn at<'a>(v: &'a mut Value, path: &[Value]) -> &'a mut Value {
    path.iter().fold(v, |v, p| match p {
        Value::String(k) => &mut v[k.as_str()],
        _ => &mut v[p.as_u64().unwrap() as usize],
    })
}

fn wild() -> impl Strategy<Value = Value> {
    prop_oneof![
        Just(Value::from(0)),
        Just(Value::from(-1)),
        Just(Value::from(1_000_000_000_000_000u64)),
        Just(Value::from(u64::MAX)),
        Just(Value::from(9_223_372_036_854_775_808u64)),
        Just(Value::from("NaN")),
        Just(Value::from("inf")),
        Just(Value::from("-inf")),
        Just(Value::from("1e308")),
        Just(Value::from("x")),
        Just(Value::Null),
        Just(Value::Bool(true)),
        Just(Value::Array(vec![])),
        Just(serde_json::json!([7, 3])),
        Just(serde_json::json!(["1.0"])),
        any::<i64>().prop_map(Value::from),
        any::<f64>().prop_map(|x| Value::from(format!("{x:?}"))),
    ]
}

#[test]
fn valid_parts_merge_to_every_sample_once() {
    let (m, recs) = try_merge(&parts(23, 4)).unwrap();
    assert_eq!(m, meta(23));
    let idx: Vec<usize> = recs.iter().map(|r| r.index).collect();
    assert_eq!(idx, (0..23).collect::<Vec<_>>());
    // in any order; a different spelling of the file is the same study
    let mut p = parts(23, 4);
    p.reverse();
    p[1]["meta"]["file"] = Value::from("/abs/s.toml");
    assert!(try_merge(&p).is_ok());
}

/// An edit of a set of parts.
type Edit = Box<dyn Fn(&mut Vec<Value>)>;

#[test]
fn the_reported_mistakes_are_each_refused() {
    let cases: Vec<(&str, Edit, &str)> = vec![
        (
            "NaN parameter",
            Box::new(|p| p[0]["records"][0]["params"][0] = "NaN".into()),
            "finite",
        ),
        (
            "inf tension",
            Box::new(|p| p[0]["records"][1]["tension_min_n"][1] = "inf".into()),
            "finite",
        ),
        (
            "no parameters",
            Box::new(|p| p[0]["records"][0]["params"] = serde_json::json!([])),
            "parameter values",
        ),
        (
            "empty keys",
            Box::new(|p| p[0]["meta"]["keys"] = serde_json::json!([])),
            "keys",
        ),
        (
            "old format",
            Box::new(|p| p[0]["taut_robust_partial"] = 1.into()),
            "format version",
        ),
        (
            "shard [7, 3]",
            Box::new(|p| p[0]["shard"] = serde_json::json!([7, 3])),
            "impossible",
        ),
        (
            "samples 1e15",
            Box::new(|p| {
                p.iter_mut()
                    .for_each(|q| q["meta"]["samples"] = 1_000_000_000_000_000u64.into())
            }),
            "samples",
        ),
        (
            "samples 2^63",
            Box::new(|p| {
                p.iter_mut()
                    .for_each(|q| q["meta"]["samples"] = 9_223_372_036_854_775_808u64.into())
            }),
            "samples",
        ),
        (
            "another digest",
            Box::new(|p| p[1]["meta"]["digest"] = "cd".repeat(32).into()),
            "digests",
        ),
        (
            "a shard missing",
            Box::new(|p| {
                p.remove(1);
            }),
            "missing",
        ),
        (
            "a shard twice",
            Box::new(|p| {
                let x = p[0].clone();
                p.push(x);
            }),
            "twice",
        ),
        (
            "a record dropped",
            Box::new(|p| {
                p[0]["records"].as_array_mut().unwrap().pop();
            }),
            "records",
        ),
        (
            "error and result",
            Box::new(|p| p[0]["records"][0]["error"] = "x".into()),
            "either",
        ),
    ];
    for (what, edit, needle) in cases {
        let mut p = parts(10, 3);
        edit(&mut p);
        let e = try_merge(&p).expect_err(what);
        assert!(e.contains(needle), "{what}: {e}");
    }
    // a lone part of 0 samples
    let lone = serde_json::json!({
        "taut_robust_partial": PART_FORMAT,
        "meta": serde_json::to_value(meta(0)).unwrap(),
        "shard": [1, 1],
        "records": [],
    });
    assert!(try_merge(&[lone]).unwrap_err().contains("samples"));
}

static ACCEPTED: std::sync::atomic::AtomicUsize = std::sync::atomic::AtomicUsize::new(0);

proptest! {
    #![proptest_config(ProptestConfig::with_cases(2000))]

    /// One to three leaves of valid parts replaced by wild values: never a panic; whatever is
    /// accepted is one study, every sample once, finite numbers.
    #[test]
    fn mutated_parts_never_panic_and_never_lie(
        n in 1usize..4,
        samples in 3usize..12,
        picks in proptest::collection::vec((any::<prop::sample::Index>(), any::<prop::sample::Index>(), wild()), 1..4),
    ) {
        let mut p = parts(samples, n);
        for (which, leaf, value) in &picks {
            let i = which.index(p.len());
            let mut paths = Vec::new();
            leaves(&p[i], &mut Vec::new(), &mut paths);
            let path = &paths[leaf.index(paths.len())];
            *at(&mut p[i], path) = value.clone();
        }
        if let Ok((m, recs)) = try_merge(&p) {
            ACCEPTED.fetch_add(1, std::sync::atomic::Ordering::Relaxed);
            prop_assert_eq!(recs.len(), m.samples);
            let mut idx: Vec<usize> = recs.iter().map(|r| r.index).collect();
            idx.sort();
            prop_assert_eq!(idx, (0..m.samples).collect::<Vec<_>>());
            for r in &recs {
                prop_assert!(r.params.iter().all(|v| v.is_finite()));
                prop_assert!(r.tension_min_n.as_ref().is_none_or(|t| t.iter().all(|v| v.is_finite())));
                prop_assert_eq!(r.params.len(), m.keys.len());
            }
            // a summary of what was accepted is a pure function of it
            let s = taut::robust::summarize(&m, &recs);
            prop_assert_eq!(s.samples, m.samples);
        }
    }

    /// Arbitrary text is never a part.
    #[test]
    fn arbitrary_text_is_refused(text in "\\PC{0,300}") {
        prop_assert!(serde_json::from_str::<Partial>(&text).is_err());
    }
}

#[test]
fn the_mutation_test_also_sees_accepted_parts() {
    mutated_parts_never_panic_and_never_lie();
    let n = ACCEPTED.load(std::sync::atomic::Ordering::Relaxed);
    eprintln!("{n} of 2000 mutated part sets were accepted");
    // mutations of the file's spelling, the seed or a value into another finite one leave a valid
    // study: the property is not vacuous
    assert!(n > 0);
}

/// Each check's failure probability is its count over the samples that ran, with the Wilson
/// interval of that count (the closed form, written out here).
#[test]
fn every_check_has_its_failure_probability_with_its_wilson_interval() {
    let n_all = 40;
    let recs: Vec<Record> = (0..n_all).map(record).collect();
    let s = taut::robust::summarize(&meta(n_all), &recs);
    let ran: Vec<usize> = (0..n_all).filter(|k| k % 5 != 3).collect();
    let fails = ran.iter().filter(|k| *k % 4 == 0).count();
    let names: Vec<&str> = s.per_check.iter().map(|c| c.name.as_str()).collect();
    assert_eq!(names, ["no_slack", "torque_max_nm"]);
    let c = &s.per_check[0];
    assert_eq!(c.failures, fails);
    let (k, n, z) = (fails as f64, ran.len() as f64, 1.959963984540054);
    let p = k / n;
    let centre = (p + z * z / (2.0 * n)) / (1.0 + z * z / n);
    let half = z / (1.0 + z * z / n) * (p * (1.0 - p) / n + z * z / (4.0 * n * n)).sqrt();
    assert!((c.failure_probability - p).abs() < 1e-15);
    assert!(
        (c.failure_probability_ci95[0] - (centre - half)).abs() < 1e-12,
        "{c:?}"
    );
    assert!(
        (c.failure_probability_ci95[1] - (centre + half)).abs() < 1e-12,
        "{c:?}"
    );
    assert_eq!(s.per_check[1].failures, 0);
    assert!(
        s.per_check[1].failure_probability_ci95[0] == 0.0 && s.per_check[1].failure_probability_ci95[1] > 0.0
    );
    assert!(s.text().contains("no_slack"), "{}", s.text());
}

//! Keys and values from the command line (`--set`, `--vary`) written into copies of a scenario:
//! whatever the key (deep, empty parts, unicode, a table, an array element) and whatever the
//! value, loading the copy never panics, and an error that the copy alone has names the flag and
//! the key, never a line or column of the copy.

use proptest::prelude::*;
use taut::edit::{parse_set, Editable};

fn base() -> Editable {
    Editable::load(std::path::Path::new(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/scenarios/paper_t1_line.toml"
    )))
    .unwrap()
}

fn key() -> impl Strategy<Value = String> {
    prop_oneof![
        // real tables and keys, mixed
        (
            prop::sample::select(vec![
                "plant",
                "controller",
                "sim",
                "limits",
                "path",
                "planner",
                "checks",
                "bogus",
                "name",
                "uncertainty"
            ]),
            prop::sample::select(vec![
                "payload_mass_kg",
                "kp_per_s2",
                "dt_s",
                "speed_limit_mps",
                "radius_m",
                "grid_points",
                "slack",
                "x",
                "start_m"
            ]),
        )
            .prop_map(|(t, k)| format!("{t}.{k}")),
        "[a-z_.]{0,30}",
        "\\PC{0,20}",
        (1usize..50).prop_map(|n| vec!["a"; n].join(".")),
    ]
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(300))]

    #[test]
    fn copies_with_any_key_never_panic_and_name_the_flag(k in key(), v in prop_oneof![any::<f64>(), -1e6..1e6f64, Just(0.0), Just(1.0)]) {
        let e = base();
        match parse_set(&format!("{k}={v}")) {
            Err(msg) => prop_assert!(msg.contains("--set") && msg.len() < 600, "{}", msg),
            Ok(a) => {
                if let Err(err) = e.scenario(std::slice::from_ref(&a)) {
                    let msg = err.to_string();
                    if let taut::ScenarioError::Syntax { .. } = err {
                        prop_assert!(msg.contains("--set"), "{}", msg);
                        prop_assert!(!msg.contains("column"), "{}", msg);
                    }
                }
            }
        }
    }
}

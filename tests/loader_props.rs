//! The scenario loader never panics: not on arbitrary text, not on arbitrary numbers in any key.
//! Whatever loads also plans (or fails with an error) without panicking.

use proptest::prelude::*;
use std::path::PathBuf;

fn at() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("scenarios/fuzz.toml")
}

const TEMPLATE: &str = r#"name = "fuzz"
robot = "../assets/robots/padova_2cable.toml"
[path]
PATH
[limits]
SPEEDKEY = G
tension_min_n = H
tension_max_n = I
[planner]
grid_points = J
time_scale = K
[sim]
dt_s = L
settle_s = M
[controller]
kp_per_s2 = N
payload_mass_kg = O
[overrides]
payload_mass_kg = P
cable_diameter_m = Q
[checks]
tracking_error_max_m = R
"#;

/// A sensible value for a key (19 times in 20) or a wild one.
fn number(lo: f64, hi: f64) -> impl Strategy<Value = String> {
    prop_oneof![
        19 => (lo..hi).prop_map(|x| format!("{x:?}")),
        1 => prop_oneof![
            any::<f64>().prop_map(|x| format!("{x:?}")),
            Just("nan".to_string()),
            Just("inf".to_string()),
            Just("-inf".to_string()),
            Just("0.0".to_string()),
            Just("-1.0".to_string()),
            Just("1e308".to_string()),
            Just("\"text\"".to_string()),
            any::<i64>().prop_map(|x| x.to_string()),
        ],
    ]
}

fn numbers() -> impl Strategy<Value = Vec<String>> {
    let ranges: [(f64, f64); 18] = [
        (-0.2, 0.3),
        (-0.5, 0.0),
        (-0.2, 0.3),
        (-0.5, 0.0),
        (0.02, 0.3),
        (0.3, 6.0),
        (0.2, 2.0),
        (0.0, 2.0),
        (100.0, 300.0),
        (50.0, 400.0),
        (0.9, 1.5),
        (1e-4, 1e-4),
        (0.0, 0.5),
        (0.0, 1000.0),
        (1.0, 3.0),
        (1.0, 3.0),
        (1e-3, 3e-3),
        (1e-4, 1e-2),
    ];
    ranges
        .map(|(lo, hi)| number(lo, hi.max(lo + 1e-12)).boxed())
        .to_vec()
}

static LOADED: std::sync::atomic::AtomicUsize = std::sync::atomic::AtomicUsize::new(0);
static PLANNED: std::sync::atomic::AtomicUsize = std::sync::atomic::AtomicUsize::new(0);

proptest! {
    #![proptest_config(ProptestConfig::with_cases(400))]

    #[test]
    fn arbitrary_text_never_panics(text in "\\PC{0,400}") {
        let _ = taut::Scenario::load_text(&text, &at());
    }

    #[test]
    fn arbitrary_toml_lines_never_panic(lines in proptest::collection::vec("[a-z_\\[\\]\\.]{1,20} ?= ?[-0-9a-z\\.\"\\[\\], ]{0,20}", 0..12)) {
        let _ = taut::Scenario::load_text(&lines.join("\n"), &at());
    }

    #[test]
    fn arbitrary_numbers_never_panic(kind in prop_oneof![Just("line"), Just("arc"), Just("spline"), Just("waypoints")],
                                     speed in prop_oneof![Just("speed_limit_mps"), Just("angular_speed_limit_radps")],
                                     nums in numbers(),
                                     drop in proptest::collection::vec(any::<bool>(), 30)) {
        let keys = ["A", "B", "C", "D", "E", "F", "G", "H", "I", "J", "K", "L", "M", "N", "O", "P", "Q", "R"];
        let path = match kind {
            "line" => "kind = \"line\"\nstart_m = [A, B]\nend_m = [C, D]",
            "arc" => "kind = \"arc\"\ncenter_m = [A, B]\nradius_m = E\nsweep_rad = F",
            "spline" => "kind = \"spline\"\npoints_m = [[A, B], [C, D], [E, F]]",
            _ => "kind = \"waypoints\"\npoints_m = [[A, B], [C, D], [E, F]]",
        };
        let mut text = TEMPLATE.replace("PATH", path).replace("SPEEDKEY", speed);
        for (k, v) in keys.iter().zip(&nums) {
            // grid_points is an integer key
            let v = if *k == "J" { v.parse::<f64>().map(|x| (x as i64).to_string()).unwrap_or(v.clone()) } else { v.clone() };
            text = text.replace(&format!(" {k}\n"), &format!(" {v}\n")).replace(&format!("[{k},"), &format!("[{v},")).replace(&format!(" {k}]"), &format!(" {v}]")).replace(&format!("[{k}, "), &format!("[{v}, "));
        }
        // drop some lines to get missing keys too
        let text: String = text.lines().zip(drop.iter().cycle()).filter(|(l, d)| !**d || l.starts_with('[') || l.starts_with("name") || l.starts_with("robot")).map(|(l, _)| format!("{l}\n")).collect();
        if let Ok(sc) = taut::Scenario::load_text(&text, &at()) {
            LOADED.fetch_add(1, std::sync::atomic::Ordering::Relaxed);
            if sc.plan().is_ok() {
                PLANNED.fetch_add(1, std::sync::atomic::Ordering::Relaxed);
            }
        }
    }
}

#[test]
fn the_number_fuzzer_reaches_the_planner() {
    // run the property directly so this test sees its counters
    arbitrary_numbers_never_panic();
    let (l, p) = (
        LOADED.load(std::sync::atomic::Ordering::Relaxed),
        PLANNED.load(std::sync::atomic::Ordering::Relaxed),
    );
    eprintln!("{l} of the fuzzed scenarios loaded, {p} planned");
    assert!(
        l > 0,
        "no fuzzed scenario got past the loader: the property test would not test the planner"
    );
}

//! The loop from identification to control, as a user runs it, in a temporary folder: record the
//! excitation on the realistic machine (`taut run identification_padova.toml --rig-log`), fit it
//! with the geometry the machine's drawing gives (`padova_2cable_guided.toml`: the nominal file
//! with the 15 mm guide pulleys, no friction, nominal cable damping), then run the realistic T1
//! and T2 with the fitted file as the controller's model and the fitted Coulomb level fed
//! forward. Target: at most 0.5 mm of tracking error and no slack on every sensor seed (the
//! nominal model: 4.26 mm on T1). Met by the computed-torque structure tuned for this plant (the
//! realistic scenarios' former settings: 0.24-0.30 mm on T1, 0.33-0.45 mm on T2); the default
//! cascaded structure, which holds on every plant without tuning, gives 0.48-0.52 mm and
//! 0.67-0.79 mm with the same fitted file (bound 0.9 mm: the trade-off, measured).

mod common;
use common::{root, stderr, taut, tmpdir};
use std::path::Path;

/// `taut run FILE --json --set sensors.seed=SEED`, parsed.
fn run(scenario: &Path, seed: u64) -> serde_json::Value {
    let out = taut()
        .arg("run")
        .arg(scenario)
        .arg("--json")
        .arg("--set")
        .arg(format!("sensors.seed={seed}"))
        .output()
        .unwrap();
    assert!(out.status.code().is_some_and(|c| c <= 1), "{}", stderr(&out));
    serde_json::from_slice(&out.stdout).unwrap()
}

/// The library scenario `name` in `dir` with `robot` as the controller's model and `[controller]`
/// keys `set` (replacing the file's own values).
fn with_model(
    dir: &Path,
    name: &str,
    robot: &Path,
    set: &[(&str, toml::Value)],
    tag: &str,
) -> std::path::PathBuf {
    let text = std::fs::read_to_string(root().join(format!("scenarios/{name}.toml"))).unwrap();
    let mut doc: toml::Table = toml::from_str(&text).unwrap();
    doc.insert("robot".into(), robot.display().to_string().into());
    let plant = root().join("assets/robots/padova_2cable_realistic.toml");
    doc.insert("plant_robot".into(), plant.display().to_string().into());
    let ctl = doc["controller"].as_table_mut().unwrap();
    for (k, v) in set {
        ctl.insert(k.to_string(), v.clone());
    }
    let p = dir.join(format!("{name}{tag}.toml"));
    std::fs::write(&p, toml::to_string(&doc).unwrap()).unwrap();
    p
}

#[test]
fn the_identified_model_tracks_the_realistic_t1_and_t2_to_half_a_millimetre() {
    let dir = tmpdir("identify_loop", "padova");
    let log = dir.join("log.csv");
    let out = taut()
        .arg("run")
        .arg(root().join("scenarios/identification_padova.toml"))
        .arg("--rig-log")
        .arg(&log)
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(0), "{}", stderr(&out));
    let fitted = dir.join("fitted.toml");
    let out = taut()
        .arg("identify")
        .arg(&log)
        .arg("--robot")
        .arg(root().join("assets/robots/padova_2cable_guided.toml"))
        .arg("--out")
        .arg(&fitted)
        .arg("--json")
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(0), "{}", stderr(&out));
    let fit: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    let est = |key: &str| {
        fit["estimates"]
            .as_array()
            .unwrap()
            .iter()
            .find(|e| e["key"] == key)
            .unwrap()
            .clone()
    };
    // with the guide geometry in the model the mass comes back (the plant's 1.977 kg)
    let mass = est("payload.mass_kg");
    let (m, se) = (
        mass["value"].as_f64().unwrap(),
        mass["standard_error"].as_f64().unwrap(),
    );
    assert!((m - 1.977).abs() <= 3.0 * se, "{m} +- {se}");
    // the feed-forward level the fitted file names: the smallest identified Coulomb level
    let fc = (0..2)
        .map(|i| {
            let e = est(&format!("cables[{i}].drive_coulomb_friction_nm"));
            assert_eq!(e["identified"], true, "{e}");
            e["value"].as_f64().unwrap()
        })
        .fold(f64::INFINITY, f64::min);
    let text = std::fs::read_to_string(&fitted).unwrap();
    assert!(
        text.contains(&format!("controller.friction_compensation_nm = {fc:.4}")),
        "{text}"
    );
    let fc: f64 = format!("{fc:.4}").parse().unwrap();
    let cascaded = [("friction_compensation_nm", toml::Value::Float(fc))];
    let tuned = [
        ("friction_compensation_nm", toml::Value::Float(fc)),
        ("structure", toml::Value::String("computed_torque".into())),
        ("observer_bandwidth_rad_per_s", toml::Value::Float(30.0)),
        ("ki_per_s3", toml::Value::Float(4000.0)),
        ("integral_limit_mps2", toml::Value::Float(10.0)),
        ("pulley_kp_nm_per_rad", toml::Value::Float(5.0)),
        ("pulley_observer_bandwidth_rad_per_s", toml::Value::Float(300.0)),
    ];
    for (set, tag, bound) in [(&tuned[..], "_tuned", 0.5e-3), (&cascaded[..], "", 0.9e-3)] {
        for name in ["paper_t1_realistic", "paper_t2_realistic"] {
            let sc = with_model(&dir, name, &fitted, set, tag);
            for seed in 1..=8 {
                let j = run(&sc, seed);
                let err = j["tracking_error_max_m"].as_f64().unwrap();
                assert!(err <= bound, "{name}{tag} seed {seed}: {:.3} mm", 1e3 * err);
                assert_eq!(
                    j["slack_events"].as_array().unwrap().len(),
                    0,
                    "{name}{tag} seed {seed}"
                );
                assert_eq!(j["passed"], true, "{name}{tag} seed {seed}: {}", j["checks"]);
            }
        }
    }
}

//! A robot file's form: every mistake of a file in one run, `[cable_defaults]` shared by every
//! cable (a cable's own key wins), "did you mean" for a misspelt key.

use taut_robot::RobotParams;

fn robots() -> Vec<std::path::PathBuf> {
    let dir = concat!(env!("CARGO_MANIFEST_DIR"), "/../assets/robots");
    let mut v: Vec<_> = std::fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|x| x == "toml"))
        .collect();
    v.sort();
    v
}

/// The file with every key that all its cables share moved into `[cable_defaults]`.
fn with_defaults(text: &str) -> (String, usize) {
    let mut doc: toml::Table = toml::from_str(text).unwrap();
    let cables = doc["cables"].as_array().unwrap().clone();
    let first = cables[0].as_table().unwrap();
    let shared: Vec<String> = first
        .iter()
        .filter(|(k, v)| {
            k.as_str() != "name"
                && k.as_str() != "exit_point_m"
                && cables
                    .iter()
                    .all(|c| c.as_table().unwrap().get(k.as_str()) == Some(*v))
        })
        .map(|(k, _)| k.clone())
        .collect();
    let defaults: toml::Table = shared.iter().map(|k| (k.clone(), first[k].clone())).collect();
    let stripped: Vec<toml::Value> = cables
        .iter()
        .map(|c| {
            let mut t = c.as_table().unwrap().clone();
            t.retain(|k, _| !shared.iter().any(|s| s == k));
            toml::Value::Table(t)
        })
        .collect();
    doc.insert("cables".into(), toml::Value::Array(stripped));
    doc.insert("cable_defaults".into(), toml::Value::Table(defaults));
    (toml::to_string(&doc).unwrap(), shared.len())
}

#[test]
fn cable_defaults_give_the_same_robot_as_every_key_written_per_cable() {
    for p in robots() {
        let text = std::fs::read_to_string(&p).unwrap();
        let full = RobotParams::from_toml_str(&text, "full.toml").unwrap();
        let (short, n) = with_defaults(&text);
        assert!(n >= 10, "{}: only {n} shared keys", p.display());
        let shared = RobotParams::from_toml_str(&short, "short.toml")
            .unwrap_or_else(|e| panic!("{}: {e}\n{short}", p.display()));
        assert_eq!(full, shared, "{}", p.display());
    }
}

#[test]
fn a_cable_s_own_key_overrides_the_default() {
    let text = std::fs::read_to_string(&robots()[0]).unwrap();
    let (short, _) = with_defaults(&text);
    let mut doc: toml::Table = toml::from_str(&short).unwrap();
    let cables = doc["cables"].as_array_mut().unwrap();
    cables[1]
        .as_table_mut()
        .unwrap()
        .insert("diameter_m".into(), toml::Value::Float(2.5e-3));
    let p = RobotParams::from_toml_str(&toml::to_string(&doc).unwrap(), "r.toml").unwrap();
    let full = RobotParams::from_toml_str(&text, "r.toml").unwrap();
    assert_eq!(p.cables[1].diameter_m, 2.5e-3);
    assert_eq!(p.cables[0].diameter_m, full.cables[0].diameter_m);
    assert_ne!(p.cables[0].diameter_m, 2.5e-3);
}

#[test]
fn a_file_written_back_reads_as_the_same_robot() {
    for p in robots() {
        let r = RobotParams::load(&p).unwrap();
        let back = RobotParams::from_toml_str(&toml::to_string(&r).unwrap(), "back.toml").unwrap();
        assert_eq!(r, back, "{}", p.display());
    }
}

#[test]
fn five_mistakes_are_five_messages_with_their_keys() {
    let file = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../tests/bad/robots/five_mistakes.toml"
    );
    let e = RobotParams::load(std::path::Path::new(file)).unwrap_err();
    let mut keys = e.keys();
    keys.sort();
    assert_eq!(
        keys,
        [
            "cable_defaults.pulley_raduis_m",
            "cables[1].diameter_m",
            "cables[2].exit_point_m",
            "gravity",
            "payload.mass_kg"
        ],
        "{e}"
    );
    let text = e.to_string();
    assert!(text.contains("5 mistakes"), "{text}");
    assert!(text.contains("did you mean `pulley_radius_m`?"), "{text}");
    assert!(text.contains("did you mean `gravity_mps2`?"), "{text}");
    assert_eq!(text.lines().count(), 6, "{text}");
}

#[test]
fn every_missing_key_of_every_cable_is_named_with_its_index() {
    let text = std::fs::read_to_string(&robots()[0]).unwrap();
    let mut doc: toml::Table = toml::from_str(&text).unwrap();
    let n = doc["cables"].as_array().unwrap().len();
    for c in doc["cables"].as_array_mut().unwrap() {
        let t = c.as_table_mut().unwrap();
        t.remove("pulley_inertia_kgm2");
        t.remove("youngs_modulus_pa");
    }
    let e = RobotParams::from_toml_str(&toml::to_string(&doc).unwrap(), "r.toml").unwrap_err();
    let keys = e.keys();
    assert_eq!(keys.len(), 2 * n, "{e}");
    for i in 0..n {
        for k in ["pulley_inertia_kgm2", "youngs_modulus_pa"] {
            assert!(keys.contains(&format!("cables[{i}].{k}").as_str()), "{e}");
        }
    }
    assert!(e.to_string().contains("[cable_defaults]"), "{e}");
}

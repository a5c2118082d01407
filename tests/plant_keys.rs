//! The `[plant]` table's keys against the robot file: every key reaches exactly its field(s),
//! per-cable keys win over every-cable keys, offsets add to the exit points, dependent keys go in
//! in a valid order, and errors are reported under the plant key.

use taut::plant::{plant_keys, PlantOp, PlantSpec};
use taut_robot::params::RobotParams;

fn padova() -> RobotParams {
    RobotParams::load(std::path::Path::new(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/assets/robots/padova_2cable.toml"
    )))
    .unwrap()
}

fn spec(pairs: &[(&str, f64)]) -> PlantSpec {
    PlantSpec(pairs.iter().map(|(k, v)| (k.to_string(), *v)).collect())
}

#[test]
fn keys_are_unique_and_every_key_reaches_the_robot() {
    let keys = plant_keys();
    let mut names: Vec<_> = keys.iter().map(|k| k.name).collect();
    names.sort();
    names.dedup();
    assert_eq!(names.len(), keys.len());
    // 10 arm/payload keys, the unprefixed drive friction, 10 every-cable keys
    assert_eq!(keys.len(), 10 + 1 + taut::plant::CABLE_FIELDS.len());
    assert_eq!(taut::plant::CABLE_FIELDS.len(), 10);
    let p = padova();
    for k in keys {
        // the robot's own value (or a zero offset) is accepted and changes nothing
        let v = match k.op {
            PlantOp::Offset => 0.0,
            PlantOp::Set => {
                let one = k.robot_key.replace("cables[*]", "cables[0]");
                let t = toml::Value::try_from(&p).unwrap();
                let mut cur = &t;
                for part in one.split('.') {
                    cur = match part.split_once('[') {
                        Some((name, idx)) => {
                            let i: usize = idx.trim_end_matches(']').parse().unwrap();
                            &cur[name][i]
                        }
                        None => &cur[part],
                    };
                }
                cur.as_float().or(cur.as_integer().map(|i| i as f64)).unwrap()
            }
        };
        let q = spec(&[(k.name, v)])
            .apply(&p)
            .unwrap_or_else(|e| panic!("{}: {e}", k.name));
        assert_eq!(q, p, "{}", k.name);
    }
}

#[test]
fn values_land_on_the_right_fields() {
    let p = padova();
    let q = spec(&[
        ("payload_mass_kg", 2.1747),
        ("cable_damping_ns_per_m", 10.0),
        ("cables.1.damping_ns_per_m", 20.0),
        ("cables.0.exit_offset_x_m", 1e-3),
        ("cable_exit_offset_y_m", -2e-3),
    ])
    .apply(&p)
    .unwrap();
    assert_eq!(q.payload.mass_kg, 2.1747);
    // the per-cable key wins over the both-cable key for its cable
    assert_eq!(q.cables[0].damping_ns_per_m, 10.0);
    assert_eq!(q.cables[1].damping_ns_per_m, 20.0);
    // offsets are added to the file's exit points
    assert_eq!(q.cables[0].exit_point_m[0], p.cables[0].exit_point_m[0] + 1e-3);
    assert_eq!(q.cables[1].exit_point_m[0], p.cables[1].exit_point_m[0]);
    for i in 0..2 {
        assert_eq!(q.cables[i].exit_point_m[1], p.cables[i].exit_point_m[1] - 2e-3);
    }
    // nothing else moved
    let mut r = q.clone();
    r.payload.mass_kg = p.payload.mass_kg;
    for i in 0..2 {
        r.cables[i].damping_ns_per_m = p.cables[i].damping_ns_per_m;
        r.cables[i].exit_point_m = p.cables[i].exit_point_m;
    }
    assert_eq!(r, p);
}

#[test]
fn errors_name_the_plant_key() {
    let p = padova();
    let e = spec(&[("payload_mass_kg", -1.0)]).apply(&p).unwrap_err();
    assert_eq!(
        e.to_string(),
        "`plant.payload_mass_kg` = -1: must be a finite number > 0"
    );
    let e = spec(&[("payload_mass", 1.0)]).apply(&p).unwrap_err();
    assert_eq!(e.key, "plant.payload_mass");
    assert!(e.reason.contains("link2_cog_m"), "{e}");
    let e = spec(&[("cables.1.exit_offset_y_m", f64::NAN)])
        .apply(&p)
        .unwrap_err();
    assert_eq!(e.key, "plant.cables.1.exit_offset_y_m");
    // an index beyond the robot's cables, and the earlier spelling with its mend
    let e = spec(&[("cables.2.damping_ns_per_m", 1.0)]).apply(&p).unwrap_err();
    assert!(e.reason.contains("has 2 cables"), "{e}");
    let e = spec(&[("cable2_damping_ns_per_m", 1.0)]).apply(&p).unwrap_err();
    assert!(e.reason.contains("cables.1.damping_ns_per_m"), "{e}");
    let e = spec(&[("cable_pulley_radius_m", 0.0)]).apply(&p).unwrap_err();
    assert_eq!(e.key, "plant.cable_pulley_radius_m");
}

#[test]
fn keys_that_depend_on_each_other_go_in_in_a_valid_order() {
    let p = padova();
    // a shorter link 1 with its centre of gravity moved onto it: the length alone is invalid
    // (the old cog lies beyond it), the cog alone is valid; together they are
    let arm = p.arm.as_ref().unwrap();
    let l1 = arm.link1_cog_m * 0.9;
    let cog = l1 * 0.5;
    assert!(spec(&[("link1_length_m", l1)]).apply(&p).is_err());
    let q = spec(&[("link1_length_m", l1), ("link1_cog_m", cog)])
        .apply(&p)
        .unwrap();
    let qa = q.arm.as_ref().unwrap();
    assert_eq!((qa.link1_length_m, qa.link1_cog_m), (l1, cog));
}

#[test]
fn a_rule_of_two_keys_is_reported_under_the_plant_key_with_the_value_written() {
    let p = padova();
    // m1 zG1^2 = 10 x 0.2741^2 = 0.751 kg m^2 > the file's I1_O = 0.23434 kg m^2
    let e = spec(&[("link1_mass_kg", 10.0)]).apply(&p).unwrap_err();
    assert_eq!((e.key.as_str(), e.value.as_str()), ("plant.link1_mass_kg", "10"));
    assert!(e.reason.contains("`arm.link1_inertia_o_kgm2` = 0.23434"), "{e}");
    // an offset is shown as written, not as the exit point it makes
    let e = spec(&[("cables.0.exit_offset_x_m", 0.712)])
        .apply(&p)
        .unwrap_err();
    assert_eq!(
        (e.key.as_str(), e.value.as_str()),
        ("plant.cables.0.exit_offset_x_m", "0.712")
    );
    assert!(e.reason.contains("`cables[1].exit_point_m`"), "{e}");
    // magnitudes no machine has are refused with the key, in short notation
    for (k, v, shown) in [
        ("payload_mass_kg", 1e300, "1e300"),
        ("link2_inertia_g_kgm2", 1e-300, "1e-300"),
    ] {
        let e = spec(&[(k, v)]).apply(&p).unwrap_err();
        assert_eq!((e.key, e.value), (format!("plant.{k}"), shown.to_string()));
    }
}

//! The `[chain]` table of robot files: the paper's arm written as a `[chain]` reads into the
//! chain `ChainParams::from_arm` builds from its `[arm]` (a second route to the same values), a
//! file written back reads into the same robot, a changed payload value reaches the chain, and
//! every mistake of a chain file is reported in one run with its key.

use taut_robot::chain::{ChainParams, ChainPayload};
use taut_robot::{Robot, RobotError, RobotParams};

fn padova_text() -> String {
    std::fs::read_to_string(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../assets/robots/padova_2cable.toml"
    ))
    .unwrap()
}

/// The Padova file with its `[arm]` replaced by the same chain written as `[chain]`.
fn padova_as_chain() -> (String, ChainParams) {
    let p = RobotParams::from_toml_str(&padova_text(), "padova").unwrap();
    let want = ChainParams::from_arm(p.arm.as_ref().unwrap(), p.payload.mass_kg);
    let mut doc: toml::Table = toml::from_str(&padova_text()).unwrap();
    doc.remove("arm");
    let links: Vec<toml::Value> = want
        .links
        .iter()
        .map(|l| {
            let mut t = toml::Table::new();
            t.insert("length_m".into(), l.length_m.into());
            t.insert("mass_kg".into(), l.mass_kg.into());
            t.insert(
                "com_m".into(),
                toml::Value::Array(vec![l.com_m[0].into(), l.com_m[1].into()]),
            );
            t.insert("inertia_kgm2".into(), l.inertia_kgm2.into());
            t.insert(
                "encoder_counts_per_rev".into(),
                i64::from(l.encoder_counts_per_rev.unwrap()).into(),
            );
            toml::Value::Table(t)
        })
        .collect();
    let mut chain = toml::Table::new();
    chain.insert(
        "base_joint_m".into(),
        toml::Value::Array(vec![want.base_joint_m[0].into(), want.base_joint_m[1].into()]),
    );
    chain.insert("elbow_branch".into(), "positive".into());
    chain.insert("payload_joint".into(), "pivot".into());
    chain.insert("links".into(), toml::Value::Array(links));
    doc.insert("chain".into(), toml::Value::Table(chain));
    (toml::to_string(&doc).unwrap(), want)
}

#[test]
fn the_papers_arm_as_a_chain_reads_into_the_chain_of_its_arm() {
    let (text, want) = padova_as_chain();
    let p = RobotParams::from_toml_str(&text, "padova as a chain").unwrap();
    assert_eq!(p.chain.as_ref(), Some(&want));
    assert!(p.arm.is_none());
    assert_eq!(p.dof(), 2);
    let r = Robot::new(p);
    assert!(r.body().is_none());
    let c = r.chain().unwrap().unwrap();
    assert_eq!((c.freedom(), c.cable_count()), (2, 2));
}

#[test]
fn a_chain_file_written_back_reads_into_the_same_robot() {
    let (text, _) = padova_as_chain();
    let p = RobotParams::from_toml_str(&text, "a").unwrap();
    let back = toml::to_string(&p).unwrap();
    let q = RobotParams::from_toml_str(&back, "b").unwrap_or_else(|e| panic!("{e}\n{back}"));
    assert_eq!(p, q);
}

#[test]
fn a_changed_payload_mass_reaches_the_chain() {
    let (text, _) = padova_as_chain();
    let r = Robot::new(RobotParams::from_toml_str(&text, "a").unwrap());
    for r in [
        r.with_payload_mass(3.5),
        r.with_scalar("payload.mass_kg", 3.5, "overrides.payload_mass_kg")
            .unwrap(),
    ] {
        match &r.params.chain.as_ref().unwrap().payload {
            ChainPayload::PivotPoint { mass_kg } => assert_eq!(*mass_kg, 3.5),
            other => panic!("{other:?}"),
        }
    }
}

fn mistakes(text: &str) -> Vec<String> {
    match RobotParams::from_toml_str(text, "f") {
        Err(e @ (RobotError::Fields { .. } | RobotError::Param { .. })) => {
            e.keys().into_iter().map(str::to_string).collect()
        }
        other => panic!("{other:?}"),
    }
}

#[test]
fn every_mistake_of_a_chain_is_reported_in_one_run() {
    let (text, _) = padova_as_chain();
    let bad = text
        .replace(
            "payload_joint = \"pivot\"",
            "payload_joint = \"pivto\"\nwelded_angl_rad = 1.0",
        )
        .replacen("\nlength_m = 0.622", "\nlength_m = -0.622", 1)
        .replacen("\ninertia_kgm2 =", "\ninertia_kg =", 1);
    let keys = mistakes(&bad);
    for k in [
        "chain.payload_joint",
        "chain.links[0].length_m",
        "chain.welded_angl_rad",
        "chain.links[0].inertia_kgm2",
        "chain.links[0].inertia_kg",
    ] {
        assert!(keys.iter().any(|x| x == k), "{k} not in {keys:?}");
    }
    // a welded angle with a pivot, a branch on one link, a missing branch on two
    let pivot_angle = text.replace(
        "payload_joint = \"pivot\"",
        "payload_joint = \"pivot\"\nwelded_angle_rad = 1.0",
    );
    assert_eq!(mistakes(&pivot_angle), ["chain.welded_angle_rad"]);
    let no_branch = text.replace("elbow_branch = \"positive\"\n", "");
    assert_eq!(mistakes(&no_branch), ["chain.elbow_branch"]);
    // a base joint outside the base polygon
    let outside = text.replace("base_joint_m = [0.0, 0.554]", "base_joint_m = [0.0, 0.9]");
    assert_eq!(mistakes(&outside), ["chain.base_joint_m"]);
}

fn hybrid() -> Robot {
    Robot::load(std::path::Path::new(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../assets/robots/hybrid_3link_welded_3cable.toml"
    )))
    .unwrap()
}

/// The library's hybrid: three links, a welded platform, three cables that determine it; at its
/// home pose (0.1, -0.1) m, 0 rad the tensions that hold it are within its bounds, and they do
/// the virtual work of gravity (finite differences of the cable lengths and of the potential
/// energy, a route independent of `W` and `g`).
#[test]
fn the_hybrid_is_determined_and_held_at_home_within_its_bounds() {
    let r = hybrid();
    let c = r.chain().unwrap().unwrap();
    assert_eq!((c.link_count(), c.freedom(), c.cable_count()), (3, 3, 3));
    assert!(matches!(c.params.payload, ChainPayload::Welded { .. }));
    assert_eq!(r.dof(), 3);
    let q = c.ik(nalgebra::Vector2::new(0.1, -0.1), Some(0.0)).unwrap();
    let d = c.determinacy(&q).unwrap();
    assert_eq!((d.rank, d.redundant()), (3, false));
    let zero = nalgebra::DVector::zeros(3);
    let (lo, hi) = (r.params.limits.min_n(), r.params.limits.max_n());
    let t = c.inverse_dynamics(&q, &zero, &zero, lo, hi).unwrap();
    assert!(t.iter().all(|&x| x >= lo && x <= hi), "{t}");
    let h = 1e-6;
    for k in 0..3 {
        let mut e = nalgebra::DVector::zeros(3);
        e[k] = h;
        let (lp, lm) = (c.cable_lengths(&(&q + &e)), c.cable_lengths(&(&q - &e)));
        let dl: f64 = (0..3).map(|i| t[i] * (lp[i] - lm[i]) / (2.0 * h)).sum();
        let dv = (c.potential_energy(&(&q + &e)) - c.potential_energy(&(&q - &e))) / (2.0 * h);
        // the cables do work -T dl, gravity -dV: at rest they cancel
        assert!(
            (dl + dv).abs() < 1e-6 * (1.0 + dv.abs()),
            "coordinate {k}: {dl} {dv}"
        );
    }
}

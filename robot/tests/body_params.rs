//! Rigid-body robot files: the library's load with three degrees of freedom, their text survives a
//! round trip through the parameters, and each mistake is refused naming the file, the key, the
//! value and what would be valid. Point-payload files are read as before.

mod common_body;

use common_body::{load, path, BODY_ROBOTS};
use taut_robot::params::PayloadKind;
use taut_robot::{Robot, RobotError, RobotParams};

#[test]
fn library_body_files_load_with_three_degrees_of_freedom() {
    for name in BODY_ROBOTS {
        let r = load(name);
        assert_eq!(r.params.payload.kind(), PayloadKind::Body, "{name}");
        assert_eq!(r.dof(), 3, "{name}");
        let body = r.body().unwrap();
        assert!(body.params.inertia_kgm2 > 0.0);
        // the derived drawing radius: the farthest outline vertex from the body origin
        let far = body
            .params
            .outline_body_m
            .iter()
            .map(|p| p[0].hypot(p[1]))
            .fold(0.0, f64::max);
        assert_eq!(r.params.payload.disk_radius_m, far);
        // a robot file written back from the parameters reads as the same parameters
        let text = toml::to_string(&r.params).unwrap();
        let again = RobotParams::from_toml_str(&text, "round trip").unwrap();
        assert_eq!(again, r.params, "{name}");
    }
}

#[test]
fn point_payload_files_are_unchanged() {
    let root = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../assets/robots");
    for e in std::fs::read_dir(root).unwrap() {
        let p = e.unwrap().path();
        if p.extension().is_none_or(|x| x != "toml") {
            continue;
        }
        let r = Robot::load(&p).unwrap();
        if r.params.payload.kind() == PayloadKind::Body {
            // the library's rigid-body files: three dof (on a passive chain, the chain's
            // freedom), an attachment for every cable
            let dof = r.params.chain.as_ref().map_or(3, |c| c.freedom());
            assert_eq!(r.dof(), dof, "{}", p.display());
            assert!(r.params.cables.iter().all(|c| c.attachment_body_m.is_some()));
            continue;
        }
        assert_eq!(r.params.payload.kind(), PayloadKind::Point);
        assert!(r.body().is_none());
        assert_eq!(r.dof(), 2);
        assert!(r.params.cables.iter().all(|c| c.attachment_body_m.is_none()));
        let text = toml::to_string(&r.params).unwrap();
        assert!(!text.contains("kind"), "a point payload writes no kind: {text}");
        assert_eq!(RobotParams::from_toml_str(&text, "round trip").unwrap(), r.params);
    }
}

/// The KNTU file with `from` replaced by `to` (once), parsed.
fn edited(from: &str, to: &str) -> RobotError {
    let text = std::fs::read_to_string(path("kntu_planar_4cable_vertical")).unwrap();
    assert!(text.contains(from), "{from}");
    let text = text.replacen(from, to, 1);
    RobotParams::from_toml_str(&text, "kntu.toml").unwrap_err()
}

fn says(e: RobotError, key: &str, parts: &[&str]) {
    let msg = e.to_string();
    assert!(msg.starts_with("kntu.toml: "), "{msg}");
    assert!(msg.contains(&format!("`{key}`")), "{key}: {msg}");
    for p in parts {
        assert!(msg.contains(p), "`{p}` missing: {msg}");
    }
}

#[test]
fn mistakes_of_a_body_file_are_refused_with_the_key_and_the_reason() {
    says(
        edited("inertia_kgm2 = 0.1 ", "inertia_kgm2 = -0.1 "),
        "payload.inertia_kgm2",
        &["-0.1", "finite number > 0"],
    );
    says(
        edited("inertia_kgm2 = 0.1 ", "# "),
        "payload.inertia_kgm2",
        &["missing", "rotational inertia"],
    );
    says(
        edited("com_body_m = [0.0, 0.0]", "com_body_m = [0.0, nan]"),
        "payload.com_body_m",
        &["finite"],
    );
    says(
        edited("mass_kg = 5.0 ", "disk_radius_m = 0.1\nmass_kg = 5.0 "),
        "payload.disk_radius_m",
        &["outline_body_m"],
    );
    says(
        edited(
            "outline_body_m = [[-0.15, -0.05], [0.15, -0.05], [0.15, 0.05], [-0.15, 0.05]]",
            "outline_body_m = [[0.0, 0.0], [0.1, 0.0]]",
        ),
        "payload.outline_body_m",
        &["2 points", "3 to"],
    );
    says(
        edited(
            "outline_body_m = [[-0.15, -0.05], [0.15, -0.05], [0.15, 0.05], [-0.15, 0.05]]",
            "outline_body_m = [[0.0, 0.0], [0.1, 0.0], [0.2, 0.0]]",
        ),
        "payload.outline_body_m",
        &["no area"],
    );
    says(
        edited(
            "attachment_body_m = [0.15, 0.0]  # right end (CASPR link 1)\n",
            "",
        ),
        "cables[2].attachment_body_m",
        &["missing", "body frame"],
    );
    let text = std::fs::read_to_string(path("kntu_planar_4cable_vertical")).unwrap();
    let arm = "\n[arm]\nbase_joint_m = [0.0, 0.5]\nelbow_branch = \"positive\"\nlink1_length_m = 0.6\n\
               link2_length_m = 0.6\nlink1_cog_m = 0.3\nlink2_cog_m = 0.3\nlink1_mass_kg = 1.0\n\
               link2_mass_kg = 1.0\nelbow_encoder_mass_kg = 0.0\nlink1_inertia_o_kgm2 = 0.2\n\
               link2_inertia_g_kgm2 = 0.05\nlink_encoder_counts_per_rev = 20000\n";
    says(
        RobotParams::from_toml_str(&(text + arm), "kntu.toml").unwrap_err(),
        "payload.kind",
        &["[arm]", "not supported yet"],
    );
    let e = edited("kind = \"body\"", "kind = \"plate\"");
    let shown = e.to_string();
    assert!(
        shown.contains("`plate`") && shown.contains("point") && shown.contains("body"),
        "{e}"
    );
    // the cables' attachment points are not judged against a payload that did not parse
    assert!(!shown.contains("attachment_body_m"), "{e}");
}

#[test]
fn a_body_needs_three_to_six_cables() {
    let text = std::fs::read_to_string(path("suspended_3cable_body")).unwrap();
    let cut = text.rfind("[[cables]]").unwrap();
    let e = RobotParams::from_toml_str(&text[..cut], "two.toml").unwrap_err();
    let msg = e.to_string();
    assert!(
        msg.contains("`cables` = 2 entries") && msg.contains("3 degrees of freedom"),
        "{msg}"
    );
}

#[test]
fn body_keys_on_a_point_payload_are_refused() {
    let p = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../assets/robots/point_mass_3cable.toml");
    let text = std::fs::read_to_string(p).unwrap();
    let with = |from: &str, to: &str| {
        let t = text.replacen(from, to, 1);
        RobotParams::from_toml_str(&t, "p.toml").unwrap_err().to_string()
    };
    let msg = with(
        "exit_point_m = [0.5, 0.554]",
        "exit_point_m = [0.5, 0.554]\nattachment_body_m = [0.1, 0.0]",
    );
    assert!(
        msg.contains("`cables[1].attachment_body_m`") && msg.contains("the payload is a point"),
        "{msg}"
    );
    let msg = with("mass_kg = 2.0", "mass_kg = 2.0\ninertia_kgm2 = 0.1");
    assert!(
        msg.contains("`payload.inertia_kgm2`") && msg.contains("kind = \"body\""),
        "{msg}"
    );
    let msg = with("disk_radius_m = 0.03", "");
    assert!(msg.contains("`payload.disk_radius_m` = missing"), "{msg}");
    // a scalar override of a point's key on a body
    let body = load("suspended_3cable_body");
    let e = body
        .params
        .with_scalar("payload.disk_radius_m", 0.1, "overrides.x")
        .unwrap_err();
    assert!(e.reason.contains("rigid body"), "{e}");
}

//! The plant keys of `[[cables]]`: defaults when absent, validation with key, value and
//! range, and every one settable through `with_scalar`.

use taut_robot::prelude::*;

fn padova_text() -> String {
    std::fs::read_to_string(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../assets/robots/padova_2cable.toml"
    ))
    .unwrap()
}

#[test]
fn absent_keys_take_the_ideal_defaults() {
    let p = RobotParams::from_toml_str(&padova_text(), "padova").unwrap();
    for c in &p.cables {
        assert_eq!(
            (
                c.drive_coulomb_friction_nm,
                c.drive_stiction_nm,
                c.guide_pulley_radius_m
            ),
            (0.0, 0.0, 0.0)
        );
        assert_eq!((c.guide_arrival_deg, c.guide_pulley_efficiency), (-90.0, 1.0));
    }
}

#[test]
fn bad_values_name_key_value_and_range() {
    let p = RobotParams::from_toml_str(&padova_text(), "padova").unwrap();
    let cases = [
        (
            "cables[0].drive_coulomb_friction_nm",
            -0.01,
            "must be in [0, 100]",
        ),
        ("cables[1].guide_pulley_radius_m", 0.2, "must be in [0, 0.1]"),
        ("cables[0].guide_pulley_efficiency", 0.0, "must be in (0, 1]"),
        ("cables[1].guide_pulley_efficiency", 1.01, "must be in (0, 1]"),
        ("cables[0].guide_arrival_deg", f64::NAN, "must be in [-180, 180]"),
    ];
    for (key, v, reason) in cases {
        let e = p.with_scalar(key, v, key).unwrap_err();
        assert_eq!((e.key.as_str(), e.reason.as_str()), (key, reason), "{e}");
        assert_eq!(e.value, v.to_string());
    }
    // stiction below Coulomb: an error naming the stiction key and the Coulomb level
    let q = p.with_scalar("cables[*].drive_stiction_nm", 0.05, "s").unwrap();
    let e = q
        .with_scalar(
            "cables[*].drive_coulomb_friction_nm",
            0.06,
            "plant.drive_coulomb_friction_nm",
        )
        .unwrap_err();
    assert_eq!(e.key, "cables[0].drive_stiction_nm");
    assert!(e.reason.contains(">= drive_coulomb_friction_nm = 0.06"), "{e}");
    // stiction 0 means "breakaway at the Coulomb level": Coulomb alone is valid
    let q = p
        .with_scalar("cables[*].drive_coulomb_friction_nm", 0.03, "c")
        .unwrap();
    assert_eq!(q.cables[1].drive_coulomb_friction_nm, 0.03);
}

#[test]
fn a_file_with_the_keys_parses_and_rejects_bad_ones() {
    let text = padova_text().replace(
        "motor_encoder_counts_per_rev = 8192",
        "motor_encoder_counts_per_rev = 8192\ndrive_coulomb_friction_nm = 0.03\ndrive_stiction_nm = 0.045\n\
         guide_pulley_radius_m = 0.015\nguide_pulley_efficiency = 0.98",
    );
    let p = RobotParams::from_toml_str(&text, "r").unwrap();
    assert_eq!(p.cables[1].guide_pulley_radius_m, 0.015);
    let bad = text.replace("drive_stiction_nm = 0.045", "drive_stiction_nm = 0.01");
    let e = RobotParams::from_toml_str(&bad, "r").unwrap_err().to_string();
    assert!(
        e.contains("cables[0].drive_stiction_nm") && e.contains("0.01"),
        "{e}"
    );
}

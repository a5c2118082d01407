//! Tests of the run configuration.
use super::*;

#[test]
fn defaults_are_valid() {
    let d = RunTables::default();
    assert_eq!(d.clone().validate().unwrap(), RunConfig::default());
    assert_eq!(RunConfig::default().tables(), d);
}

#[test]
fn bad_dt_names_key_value_and_range() {
    let mut c = RunTables::default();
    c.sim.dt_s = -1.0;
    let e = c.validate().unwrap_err().to_string();
    assert_eq!(e, "sim.dt_s = -1: must be in (0, 0.01]");
}

#[test]
fn control_rate_must_divide() {
    let mut c = RunTables::default();
    c.sim.control_rate_hz = 3000.0;
    let e = c.clone().validate().unwrap_err().to_string();
    assert!(e.starts_with("sim.control_rate_hz = 3000"), "{e}");
    c.sim.control_rate_hz = 2000.0;
    let c = c.validate().unwrap();
    assert_eq!(c.sim().steps_per_tick(), 5);
}

#[test]
fn nan_and_substeps_rejected() {
    let mut c = RunTables::default();
    c.controller.kp_per_s2 = f64::NAN;
    assert!(c
        .validate()
        .unwrap_err()
        .to_string()
        .starts_with("controller.kp_per_s2 = NaN"));
    let mut c = RunTables::default();
    c.sim.substeps = 0;
    assert!(c.validate().is_err());
}

#[test]
fn deserialises_only_valid_settings() {
    let c: RunConfig = toml::from_str("[sim]\nsettle_s = 2.0\n").unwrap();
    assert_eq!(c.sim().settle_s, 2.0);
    let e = toml::from_str::<RunConfig>("[sim]\ndt_s = -1e-4\n").unwrap_err();
    assert!(
        e.to_string().contains("sim.dt_s = -0.0001: must be in (0, 0.01]"),
        "{e}"
    );
}

#[test]
fn plant_keys_validate_and_quantise_reads_bool_or_edges() {
    let c: RunConfig = toml::from_str(
        "[sim]\nactuation_delay_ticks = 2\ntorque_time_constant_s = 1e-4\n[sensors]\nquantise = \"edges\"\n",
    )
    .unwrap();
    assert_eq!(c.sim().actuation_delay_ticks, 2);
    assert_eq!(c.sensors().quantise, Quantise::Edges);
    let c: RunConfig = toml::from_str("[sensors]\nquantise = false\n").unwrap();
    assert_eq!(c.sensors().quantise, Quantise::Off);
    assert_eq!(RunConfig::default().sensors().quantise, Quantise::Round);
    let e = toml::from_str::<RunConfig>("[sensors]\nquantise = \"nearest\"\n").unwrap_err();
    assert!(e.to_string().contains("\"edges\""), "{e}");
    for (text, key) in [
        (
            "[sim]\nactuation_delay_ticks = 101\n",
            "sim.actuation_delay_ticks = 101",
        ),
        (
            "[sim]\ntorque_time_constant_s = -1e-3\n",
            "sim.torque_time_constant_s = -0.001",
        ),
        ("[controller]\nki_per_s3 = -1\n", "controller.ki_per_s3 = -1"),
        (
            "[controller]\nfriction_compensation_nm = 11\n",
            "controller.friction_compensation_nm = 11",
        ),
        (
            "[controller]\nintegral_limit_mps2 = nan\n",
            "controller.integral_limit_mps2 = NaN",
        ),
    ] {
        let e = toml::from_str::<RunConfig>(text).unwrap_err().to_string();
        assert!(e.contains(key), "{e}");
    }
}

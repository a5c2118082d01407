//! The lower-level pieces: the world's static start, the pulley layouts, the cable law, and the
//! configuration's TOML form and validation.

mod common;

use taut_sim::prelude::*;

#[test]
fn start_at_rest_pre_stretches_to_the_static_tensions() {
    let robot = common::robot();
    let x0 = Vector2::new(0.05, -0.35);
    let mut w = World::new(&robot, &RunConfig::default(), true).unwrap();
    let hold = w.start_at_rest(x0).unwrap();
    let d = robot.static_tensions(x0).unwrap();
    let s = w.state();
    assert!((s.x_m - x0).norm() < 1e-15);
    for i in 0..2 {
        assert!((s.cables[i].tension_n - d[i]).abs() < 1e-9 * d[i]);
        assert!((hold[i] - robot.params.cables[i].pulley_radius_m * d[i]).abs() < 1e-15);
        assert_eq!(s.pulley_angle_rad[i], 0.0);
        // e = tau l_free / (E A)
        let c = &robot.params.cables[i];
        let e = d[i] * s.cables[i].free_length_m / c.axial_rigidity_n();
        assert!((s.cables[i].stretch_m - e).abs() < 1e-12);
    }
}

#[test]
fn pulley_layouts_give_the_same_motion() {
    let robot = common::robot();
    let run = |layout| {
        let mut sim = SimConfig {
            pulley_layout: layout,
            ..SimConfig::default()
        };
        sim.substeps = 1;
        let mut w = World::new(&robot, &RunConfig::with_sim(sim).unwrap(), true).unwrap();
        let u = w.start_at_rest(Vector2::new(0.1, -0.2)).unwrap();
        // a torque pulse winds the pulleys several turns in each direction
        for k in 0..20_000 {
            let f = if k < 10_000 { 1.3 } else { 0.8 };
            w.step(&[u[0] * f, u[1] * (2.0 - f)]);
        }
        w.state().clone()
    };
    let a = run(PulleyLayout::Locked);
    let b = run(PulleyLayout::Separate);
    let c = run(PulleyLayout::Shared);
    println!(
        "after 2 s: x {:?} / {:?} / {:?}, beta {:?} / {:?} / {:?}",
        a.x_m, b.x_m, c.x_m, a.pulley_angle_rad, b.pulley_angle_rad, c.pulley_angle_rad
    );
    // the multibody layouts agree to round-off; the locked bodies are integrated by rapier's
    // rigid-body solver instead, which differs by ~1e-7 relative after 2 s
    assert!((b.x_m - c.x_m).norm() < 1e-12);
    assert!((a.x_m - b.x_m).norm() < 1e-6);
    for i in 0..2 {
        assert!((b.pulley_angle_rad[i] - c.pulley_angle_rad[i]).abs() < 1e-12);
        assert!((a.pulley_angle_rad[i] - b.pulley_angle_rad[i]).abs() < 1e-5);
    }
    assert!(
        a.pulley_angle_rad.iter().any(|b| b.abs() > std::f64::consts::TAU),
        "{:?}",
        a.pulley_angle_rad
    );
}

#[test]
fn config_tables_parse_with_defaults_and_reject_unknown_keys() {
    let cfg: RunConfig = toml::from_str(
        "[sim]\ndt_s = 5e-5\n[controller]\nstructure = \"computed_torque\"\nkp_per_s2 = 900.0\npayload_mass_kg = 2.2\n[sensors]\nseed = 3\n",
    )
    .unwrap();
    assert_eq!(cfg.sim().dt_s, 5e-5);
    assert_eq!(cfg.sim().control_rate_hz, 1000.0);
    assert_eq!(cfg.controller().payload_mass_kg, Some(2.2));
    assert_eq!(cfg.controller().kd_per_s, ControllerConfig::default().kd_per_s);
    assert_eq!(cfg.sensors().seed, 3);
    let layout: SimConfig = toml::from_str("pulley_layout = \"shared\"").unwrap();
    assert_eq!(layout.pulley_layout, PulleyLayout::Shared);
    assert!(toml::from_str::<RunConfig>("[sim]\ndt = 1e-4\n").is_err());
    assert!(toml::from_str::<SimConfig>("pulley_layout = \"tree\"").is_err());
    // the tables as written parse; checking them against each other is the one validation
    let bad: RunTables = toml::from_str("[controller]\nobserver_bandwidth_rad_per_s = 800.0\n").unwrap();
    assert_eq!(
        bad.validate().unwrap_err().to_string(),
        "controller.observer_bandwidth_rad_per_s = 800: must be in (0, 500]"
    );
    // and a RunConfig cannot be deserialised invalid
    assert!(toml::from_str::<RunConfig>("[controller]\nobserver_bandwidth_rad_per_s = 800.0\n").is_err());
}

#[test]
fn bad_inputs_are_errors_not_panics() {
    let robot = common::robot();
    let mut cfg = RunTables::default();
    cfg.sim.dt_s = -1.0;
    let e = cfg.validate().unwrap_err();
    assert_eq!(e.to_string(), "sim.dt_s = -1: must be in (0, 0.01]");
    // a start point out of reach
    let e = simulate(
        &robot,
        &Hold {
            x_m: Vector2::new(0.0, -2.0),
        },
        &RunConfig::default(),
        &mut NullRecorder,
    )
    .unwrap_err();
    assert!(matches!(e, SimError::Robot(_)), "{e}");
    // a start point outside the static equilibrium workspace (some d_i < 0), found on a grid
    let x = (0..=40)
        .flat_map(|i| {
            (0..=40).map(move |j| Vector2::new(-0.35 + 0.0175 * i as f64, -0.54 + 0.027 * j as f64))
        })
        .find(|&x| robot.static_tensions(x).is_ok_and(|d| d[0] < -1.0 || d[1] < -1.0))
        .expect("the base polygon is not all static equilibrium workspace");
    let e = simulate(&robot, &Hold { x_m: x }, &RunConfig::default(), &mut NullRecorder).unwrap_err();
    assert!(e.to_string().contains("static equilibrium workspace"), "{e}");
    // every table is checked
    assert!(RunConfig::new(
        SimConfig::default(),
        ControllerConfig::default(),
        SensorConfig {
            link_noise_counts: -1.0,
            ..SensorConfig::default()
        }
    )
    .is_err());
}

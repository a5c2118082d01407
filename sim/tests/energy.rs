//! Test 3: without cables the arm is a passive double pendulum carrying the payload disk. Released
//! from rest away from equilibrium it swings with its mechanical energy conserved, up to the
//! first-order dissipation of rapier's multibody integrator (it folds the Coriolis terms linearly
//! implicitly into the mass matrix, see the notes): the drift is measured and must scale with the
//! substep `dt / substeps`.
//!
//! The energy is `World::body_energy_j` (rapier poses, masses, generalized velocities); it is first
//! checked against the robot crate's mass matrix and gravity torques, an independent route.

mod common;

use taut_sim::prelude::*;

/// Energy from the robot crate: `1/2 qd' M(q) qd + 1/2 M |J qd|^2 + 1/2 I_disk phi2d^2 + V`, with
/// `V = g [(m1 zG1 + (m_enc2 + m2) z1) sin phi1 + m2 zG2 sin phi2 + (m1 + m_enc2 + m2) y_O + M y_P]`.
fn model_energy(robot: &Robot, s: &ArmState) -> f64 {
    let arm = robot.arm().expect("an arm");
    let a = arm.params;
    let m = robot.params.payload.mass_kg;
    let q = Vector2::new(s.phi1_rad, s.phi1_rad + s.phi2r_rad);
    let qd = Vector2::new(s.phi1d_radps, s.phi1d_radps + s.phi2rd_radps);
    let kinetic = 0.5 * qd.dot(&(arm.mass_matrix(q) * qd))
        + 0.5 * m * (arm.jacobian(q) * qd).norm_squared()
        + 0.5 * (0.5 * m * robot.params.payload.disk_radius_m.powi(2)) * qd.y * qd.y;
    let y_o = arm.base_joint().y;
    let potential = -robot.gravity().y
        * ((a.link1_mass_kg * a.link1_cog_m
            + (a.elbow_encoder_mass_kg + a.link2_mass_kg) * a.link1_length_m)
            * q.x.sin()
            + a.link2_mass_kg * a.link2_cog_m * q.y.sin()
            + (a.link1_mass_kg + a.elbow_encoder_mass_kg + a.link2_mass_kg) * y_o
            + m * arm.fk(q).y);
    kinetic + potential
}

fn swing(robot: &Robot, dt_s: f64, substeps: usize, seconds: f64) -> (f64, f64, f64) {
    let sim = SimConfig {
        dt_s,
        control_rate_hz: 1.0 / dt_s,
        substeps,
        ..SimConfig::default()
    };
    let mut world = World::new(robot, &RunConfig::with_sim(sim).unwrap(), false).unwrap();
    let start = ArmState {
        phi1_rad: (-30f64).to_radians(),
        phi2r_rad: 100f64.to_radians(),
        phi1d_radps: 0.0,
        phi2rd_radps: 0.0,
    };
    world.set_arm_state(start).unwrap();
    let e0 = world.body_energy_j();
    let hanging = ArmState {
        phi1_rad: -std::f64::consts::FRAC_PI_2,
        ..Default::default()
    };
    let scale = e0 - model_energy(robot, &hanging);
    let n = (seconds / dt_s).round() as usize;
    let mut worst: f64 = 0.0;
    for _ in 0..n {
        world.step(&[0.0; 2]);
        worst = worst.max((world.body_energy_j() - e0).abs());
    }
    ((world.body_energy_j() - e0) / scale, worst / scale, scale)
}

#[test]
fn energy_function_matches_the_robot_model() {
    let robot = common::robot();
    for joint in [PayloadJoint::Free, PayloadJoint::Folded] {
        let sim = SimConfig {
            payload_joint: joint,
            ..SimConfig::default()
        };
        let mut world = World::new(&robot, &RunConfig::with_sim(sim).unwrap(), false).unwrap();
        for s in [
            ArmState {
                phi1_rad: -1.2,
                phi2r_rad: 1.4,
                phi1d_radps: 0.7,
                phi2rd_radps: -1.9,
            },
            ArmState {
                phi1_rad: 0.3,
                phi2r_rad: -2.0,
                phi1d_radps: -3.0,
                phi2rd_radps: 0.4,
            },
        ] {
            world.set_arm_state(s).unwrap();
            let (e_world, e_model) = (world.body_energy_j(), model_energy(&robot, &s));
            assert!(
                (e_world - e_model).abs() < 1e-11 * e_model.abs().max(1.0),
                "{e_world} vs {e_model}"
            );
            // the world's TCP is where rapier puts the disk
            assert!((world.state().x_m - world.disk_position_m()).norm() < 1e-14);
        }
    }
}

#[test]
fn passive_swing_conserves_energy() {
    let robot = common::robot();
    let (end_1, worst_1, scale) = swing(&robot, 1e-4, 1, 5.0);
    let (end_h, worst_h, _) = swing(&robot, 5e-5, 1, 5.0);
    let (end_4, worst_4, _) = swing(&robot, 1e-4, 4, 5.0);
    println!(
        "passive swing, 5 s, energy scale E0 - E_min = {scale:.3} J: drift at the end / worst, relative: \
         dt 1e-4 x1 {end_1:.3e} / {worst_1:.3e}; dt 5e-5 x1 {end_h:.3e} / {worst_h:.3e}; \
         dt 1e-4 x4 substeps {end_4:.3e} / {worst_4:.3e}"
    );
    // the stated tolerance at the default setting (dt 1e-4, 1 substep)
    assert!(worst_1 < 5e-3, "worst relative energy error {worst_1}");
    // first order in the substep h = dt / substeps: halving h halves the drift
    let ratio = worst_1 / worst_h;
    assert!(
        (1.6..2.4).contains(&ratio),
        "halving dt changed the drift by {ratio}x"
    );
    let ratio4 = worst_1 / worst_4;
    assert!(
        (3.0..5.0).contains(&ratio4),
        "4 substeps changed the drift by {ratio4}x"
    );
}

//! The world's mechanics against the robot crate's model, one step at a time: rapier's forward
//! dynamics of the passive arm with the payload, and with cables, must match eq. 2-4
//! (`(M - I_S) xdd = S tau + N_S (J^-1 xd)^2 + p_S + p_E`), with an error first order in the step.

mod common;

use nalgebra::Matrix2;
use taut_sim::prelude::*;

/// `xdd` over one step from the change of the generalized velocities:
/// `xdd = J qdd + Jd qd` with `qdd = (qd1 - qd0) / dt` (absolute angle rates).
fn xdd_one_step(robot: &Robot, w: &mut World, dt: f64) -> (TrueState, Vector2<f64>) {
    let s0 = w.state().clone();
    w.step(&[0.0; 2]);
    let s1 = w.state().clone();
    let qd = |s: &TrueState| {
        let a = s.arm.unwrap();
        Vector2::new(a.phi1d_radps, a.phi1d_radps + a.phi2rd_radps)
    };
    let a0 = s0.arm.unwrap();
    let q = Vector2::new(a0.phi1_rad, a0.phi1_rad + a0.phi2r_rad);
    let qdd = (qd(&s1) - qd(&s0)) / dt;
    let arm = robot.arm().unwrap();
    let xdd = arm.jacobian(q) * qdd + arm.jd_qd(q, qd(&s0));
    (s0, xdd)
}

/// Both ways of attaching the payload (a free disk, or folded into link 2) must pass every test.
const JOINTS: [PayloadJoint; 2] = [PayloadJoint::Free, PayloadJoint::Folded];

fn world(robot: &Robot, dt: f64, cables: bool, payload_joint: PayloadJoint) -> World {
    let sim = SimConfig {
        dt_s: dt,
        control_rate_hz: 1.0 / dt,
        payload_joint,
        ..SimConfig::default()
    };
    World::new(robot, &RunConfig::with_sim(sim).unwrap(), cables).unwrap()
}

#[test]
fn passive_arm_accelerations_match_the_model() {
    let robot = common::robot();
    let x = Vector2::new(0.15, -0.25);
    let q = robot.configuration(x).unwrap();
    let d = robot.dynamics(x).unwrap();
    let m = robot.params.payload.mass_kg;
    let p_e = m * robot.gravity();
    let lhs = (Matrix2::identity() * m - d.i_s).try_inverse().unwrap();
    for (joint, (w1, w2)) in JOINTS
        .iter()
        .flat_map(|&j| [(0.0, 0.0), (2.0, -1.0), (-3.0, 2.5)].map(|v| (j, v)))
    {
        let mut errors = vec![];
        for dt in [1e-5, 1e-6] {
            let mut w = world(&robot, dt, false, joint);
            w.set_arm_state(ArmState {
                phi1_rad: q.x,
                phi2r_rad: q.y - q.x,
                phi1d_radps: w1,
                phi2rd_radps: w2 - w1,
            })
            .unwrap();
            let (s0, xdd) = xdd_one_step(&robot, &mut w, dt);
            let rates = d.j_inv * s0.xd_mps;
            let model = lhs * (d.n_s * rates.component_mul(&rates) + d.p_s + p_e);
            errors.push((xdd - model).norm());
        }
        println!(
            "{joint:?}: qd = ({w1}, {w2}) rad/s: |xdd_rapier - xdd_model| = {:.2e} (dt 1e-5), {:.2e} (dt 1e-6) m/s^2",
            errors[0], errors[1]
        );
        assert!(errors[1] < 1e-4, "{errors:?}");
        if w1 != 0.0 {
            let ratio = errors[0] / errors[1];
            assert!((8.0..12.0).contains(&ratio), "first order in dt: ratio {ratio}");
        } else {
            assert!(errors[0] < 1e-12, "at rest the step is exact: {errors:?}");
        }
    }
}

#[test]
fn cable_forces_act_as_eq_4_says() {
    let robot = common::robot();
    let dt = 1e-6;
    for joint in JOINTS {
        let mut w = world(&robot, dt, true, joint);
        let x = Vector2::new(0.15, -0.25);
        w.start_at_rest(x).unwrap();
        let q = robot.configuration(x).unwrap();
        let r = [0, 1].map(|i| robot.params.cables[i].pulley_radius_m);
        for (w1, w2, beta) in [
            (0.0, 0.0, [0.01, 0.005]),
            (2.0, -1.0, [0.008, 0.02]),
            (-3.0, 2.5, [0.02, 0.01]),
        ] {
            w.set_arm_state(ArmState {
                phi1_rad: q.x,
                phi2r_rad: q.y - q.x,
                phi1d_radps: w1,
                phi2rd_radps: w2 - w1,
            })
            .unwrap();
            // pulley rates with zero stretch rate, so the tension is the spring's
            let s = w.state();
            let rate = [0, 1].map(|i| s.cables[i].unit.dot(&s.xd_mps) / r[i]);
            w.set_pulleys(&beta, &rate);
            let (s0, xdd) = xdd_one_step(&robot, &mut w, dt);
            let model = robot.tensions(s0.x_m, s0.xd_mps, xdd).unwrap();
            for i in 0..2 {
                let tau = s0.cables[i].tension_n;
                println!(
                    "qd = ({w1}, {w2}): cable {} tension {tau:.6} N, eq. 4 from the motion {:.6} N",
                    i + 1,
                    model[i]
                );
                assert!(tau > 20.0, "the cable is loaded: {tau} N");
                assert!((tau - model[i]).abs() < 1e-3, "{joint:?}: {tau} vs {}", model[i]);
            }
        }
    }
}

//! Scratch: rapier forward dynamics of the passive arm + payload vs the robot crate's eq. 2.
use nalgebra::{Matrix2, Vector2 as V2};
use std::path::Path;
use taut_sim::prelude::*;

fn main() {
    with_cables();
    let robot = Robot::load(Path::new(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../assets/robots/padova_2cable.toml"
    )))
    .unwrap();
    for &dt in &[1e-5, 1e-6] {
        let mut sim = SimConfig::default();
        sim.dt_s = dt;
        sim.control_rate_hz = 1.0 / dt;
        let mut w = World::new(&robot, &sim, false).unwrap();
        let x = V2::new(0.15, -0.25);
        let q = robot.ik(x).unwrap();
        for &(w1, w2) in &[(0.0, 0.0), (2.0, -1.0), (-3.0, 2.5)] {
            w.set_arm_state(ArmState {
                phi1_rad: q.x,
                phi2r_rad: q.y - q.x,
                phi1d_radps: w1,
                phi2rd_radps: w2 - w1,
            });
            let s0 = w.state();
            w.step([0.0; 2]);
            let s1 = w.state();
            let qdd = V2::new(
                (s1.arm.phi1d_radps - s0.arm.phi1d_radps) / dt,
                (s1.arm.phi1d_radps + s1.arm.phi2rd_radps - s0.arm.phi1d_radps - s0.arm.phi2rd_radps) / dt,
            );
            let qd = V2::new(w1, w2);
            let xdd_sim = robot.jacobian(q) * qdd + robot.jd_qd(q, qd);
            let d = robot.dynamics(x).unwrap();
            let xd = d.j * qd;
            let m = robot.params.payload.mass_kg;
            let pe = V2::new(0.0, -m * robot.params.gravity_mps2);
            let wsq = (d.j_inv * xd).component_mul(&(d.j_inv * xd));
            let xdd_model =
                (Matrix2::identity() * m - d.i_s).try_inverse().unwrap() * (d.n_s * wsq + d.p_s + pe);
            println!(
                "dt {dt:e} qd ({w1},{w2}): xdd sim {:?} model {:?} diff {:.3e}",
                xdd_sim.as_slice(),
                xdd_model.as_slice(),
                (xdd_sim - xdd_model).norm()
            );
        }
    }
}

#[allow(dead_code)]
pub fn with_cables() {
    let robot = Robot::load(Path::new(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../assets/robots/padova_2cable.toml"
    )))
    .unwrap();
    let dt = 1e-6;
    let mut sim = SimConfig::default();
    sim.dt_s = dt;
    sim.control_rate_hz = 1.0 / dt;
    let mut w = World::new(&robot, &sim, true).unwrap();
    let x = V2::new(0.15, -0.25);
    w.start_at_rest(x).unwrap();
    let q = robot.ik(x).unwrap();
    for &(w1, w2) in &[(0.0, 0.0), (2.0, -1.0), (-3.0, 2.5)] {
        w.set_arm_state(ArmState {
            phi1_rad: q.x,
            phi2r_rad: q.y - q.x,
            phi1d_radps: w1,
            phi2rd_radps: w2 - w1,
        });
        // pulley rates chosen so that the stretch rate is zero
        let s = w.state();
        let r = robot.params.cables[0].pulley_radius_m;
        let bd = [0, 1].map(|i| s.cables[i].unit.dot(&s.xd_mps) / r);
        w.set_pulleys([0.01, -0.02], bd);
        let s0 = w.state();
        w.step([0.0; 2]);
        let s1 = w.state();
        let qd = V2::new(w1, w2);
        let qdd = V2::new(
            (s1.arm.phi1d_radps - s0.arm.phi1d_radps) / dt,
            (s1.arm.phi1d_radps + s1.arm.phi2rd_radps - s0.arm.phi1d_radps - s0.arm.phi2rd_radps) / dt,
        );
        let xdd = robot.jacobian(q) * qdd + robot.jd_qd(q, qd);
        let tau = robot.tensions(s0.x_m, s0.xd_mps, xdd).unwrap();
        println!(
            "qd ({w1},{w2}): tau sim [{:.6}, {:.6}] model {:?}",
            s0.cables[0].tension_n,
            s0.cables[1].tension_n,
            tau.as_slice()
        );
    }
}

//! The paper's arm as a two-link chain with a point payload: the chain's Lagrangian model
//! (composite over the links' mass points, in a general form) against the arm model's own
//! closed forms (docs/model.md section 1) on the Padova robot: inverse kinematics bit for bit,
//! the Jacobian, `M`, `h`, `g` to 1e-12, and the cable tensions of a motion against the robot
//! model's eq. 3-4 (the arm's forces felt at the payload).

mod common_chain;

use common_chain::Lcg;
use nalgebra::{DVector, Vector2};
use taut_robot::chain::{Chain, ChainParams};
use taut_robot::Robot;

fn padova() -> (Robot, Chain) {
    let robot = Robot::load(std::path::Path::new("../assets/robots/padova_2cable.toml")).unwrap();
    let arm = robot.arm().unwrap();
    let params = ChainParams::from_arm(arm.params, robot.params.payload.mass_kg);
    let exits = (0..robot.cable_count()).map(|i| robot.exit_point(i)).collect();
    let chain = Chain::new(params, robot.gravity(), exits).unwrap();
    (robot, chain)
}

fn close(a: f64, b: f64, scale: f64) -> bool {
    (a - b).abs() <= 1e-12 * scale.max(1.0)
}

/// Payload positions in the robot's workspace (below the base joint, off the singular lines).
fn workspace_points(n: usize) -> Vec<Vector2<f64>> {
    let mut rng = Lcg(7);
    let mut out = Vec::new();
    while out.len() < n {
        let p = Vector2::new(rng.range(-0.3, 0.3), rng.range(-0.5, 0.4));
        let r = (p - Vector2::new(0.0, 0.554)).norm();
        if r > 0.1 && r < 1.2 {
            out.push(p);
        }
    }
    out
}

#[test]
fn inverse_kinematics_equals_the_arm_bit_for_bit_on_both_branches() {
    let (robot, chain) = padova();
    let arm = robot.arm().unwrap();
    for p in workspace_points(200) {
        let q = arm.ik(p).unwrap();
        let qc = chain.ik(p, None).unwrap();
        assert_eq!((qc[0], qc[1]), (q.x, q.y), "at {p:?}");
        let [pos, neg] = chain.ik_branches(p).unwrap();
        assert_eq!((pos[0], pos[1]), (q.x, q.y));
        // the negative branch mirrors the elbow about the line O-P: the same end point
        let end = chain.fk(&neg).end;
        assert!(
            (end - p).norm() < 1e-12,
            "negative branch misses {p:?} by {}",
            (end - p).norm()
        );
        assert!((neg[1] - neg[0]) * (q.y - q.x) < 0.0);
    }
    // out of reach: refused like the arm
    assert!(chain.ik(Vector2::new(0.0, 0.554 - 1.3), None).is_err());
    assert!(arm.ik(Vector2::new(0.0, 0.554 - 1.3)).is_err());
}

#[test]
fn jacobian_and_dynamics_equal_the_arm_closed_forms() {
    let (robot, chain) = padova();
    let arm = robot.arm().unwrap();
    let mp = robot.params.payload.mass_kg;
    let g = robot.gravity();
    let mut rng = Lcg(11);
    for p in workspace_points(100) {
        let q2 = arm.ik(p).unwrap();
        let q = DVector::from_column_slice(q2.as_slice());
        let qd2 = Vector2::new(rng.range(-3.0, 3.0), rng.range(-3.0, 3.0));
        let qd = DVector::from_column_slice(qd2.as_slice());
        let j = arm.jacobian(q2);
        let jc = chain.payload_jacobian(&q);
        let fk = chain.fk(&q);
        assert!((fk.end - arm.fk(q2)).norm() < 1e-12);
        assert!((fk.joints[1] - arm.elbow(q2)).norm() < 1e-12);
        for r in 0..2 {
            for c in 0..2 {
                assert!(close(jc[(r, c)], j[(r, c)], 1.0));
            }
        }
        // the chain carries the payload: M = M_arm + M_p J^T J, h = n + M_p J^T Jd qd,
        // g = g_arm - M_p J^T g_vec
        let m = arm.mass_matrix(q2) + mp * j.transpose() * j;
        let h = arm.velocity_torques(q2, qd2) + mp * j.transpose() * arm.jd_qd(q2, qd2);
        let gt = arm.gravity_torques(q2) - mp * j.transpose() * g;
        let (mc, hc, gc) = (
            chain.mass_matrix(&q),
            chain.velocity_terms(&q, &qd),
            chain.gravity_terms(&q),
        );
        for r in 0..2 {
            assert!(close(hc[r], h[r], h.norm()), "h {hc} vs {h}");
            assert!(close(gc[r], gt[r], gt.norm()), "g {gc} vs {gt}");
            for c in 0..2 {
                assert!(close(mc[(r, c)], m[(r, c)], m.norm()), "M {mc} vs {m}");
            }
        }
    }
}

#[test]
fn tensions_of_a_motion_equal_the_robot_models() {
    let (robot, chain) = padova();
    let arm = robot.arm().unwrap();
    let mut rng = Lcg(5);
    let mut worst: f64 = 0.0;
    let mut used = 0;
    for p in workspace_points(100) {
        let q2 = arm.ik(p).unwrap();
        if (q2.y - q2.x).sin().abs() < 0.05 {
            continue;
        }
        let qd2 = Vector2::new(rng.range(-2.0, 2.0), rng.range(-2.0, 2.0));
        let qdd2 = Vector2::new(rng.range(-10.0, 10.0), rng.range(-10.0, 10.0));
        let j = arm.jacobian(q2);
        let xd = j * qd2;
        let xdd = j * qdd2 + arm.jd_qd(q2, qd2);
        let Ok(t) = robot.tensions(p, xd, xdd) else {
            continue;
        };
        let v = |x: Vector2<f64>| DVector::from_column_slice(x.as_slice());
        used += 1;
        let tc = chain
            .inverse_dynamics(&v(q2), &v(qd2), &v(qdd2), 0.0, 200.0)
            .unwrap();
        for i in 0..2 {
            let err = (tc[i] - t[i]).abs() / t.norm().max(1.0);
            worst = worst.max(err);
        }
    }
    assert!(used >= 50, "only {used} motions compared");
    assert!(worst < 1e-9, "worst relative tension difference {worst:.2e}");
}

#[test]
fn encoders_read_the_joints_within_half_a_count() {
    let (_, chain) = padova();
    let res = std::f64::consts::TAU / 20000.0;
    for p in workspace_points(50) {
        let q = chain.ik(p, None).unwrap();
        let counts = chain.encoder_counts(&q).unwrap();
        let read = chain.joints_from_encoders(&counts).unwrap();
        // the first joint within half a count, the second (two relative readings) within one
        assert!((read[0] - q[0]).abs() <= 0.5 * res + 1e-12);
        assert!((read[1] - q[1]).abs() <= res + 1e-12);
        let pose = chain.fk_from_encoders(&counts).unwrap();
        assert!((pose.end - p).norm() <= (0.622 + 0.622) * res * 1.5);
    }
}

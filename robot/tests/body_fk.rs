//! Forward kinematics of a free rigid body: pose -> cable lengths (inverse kinematics) -> pose by
//! least squares, at random poses and starting points; and clear errors for lengths that no pose
//! has.

mod common_body;

use common_body::load;
use nalgebra::Vector3;
use proptest::prelude::*;
use taut_robot::BodyError;

proptest! {
    #![proptest_config(ProptestConfig::with_cases(200))]

    #[test]
    fn four_cable_round_trip(
        x in -0.6f64..0.6, y in -0.6f64..0.6, phi in -0.6f64..0.6,
        dx in -0.1f64..0.1, dy in -0.1f64..0.1, dphi in -0.2f64..0.2,
        vertical in any::<bool>(),
    ) {
        let r = load(if vertical { "kntu_planar_4cable_vertical" } else { "kntu_planar_4cable_horizontal" });
        let b = r.body().unwrap();
        let q = Vector3::new(x, y, phi);
        let lengths = b.lengths(q);
        let guess = q + Vector3::new(dx, dy, dphi);
        let sol = b.forward_kinematics(&lengths, guess, 1e-9).unwrap();
        prop_assert!((sol.pose.xy() - q.xy()).norm() < 1e-8, "{:?} vs {:?}", sol.pose, q);
        prop_assert!((sol.pose.z - q.z).abs() < 1e-8);
        prop_assert!(sol.iterations < 50, "{} iterations", sol.iterations);
    }

    #[test]
    fn four_cable_round_trip_from_the_centre(x in -0.5f64..0.5, y in -0.5f64..0.5, phi in -0.5f64..0.5) {
        // four cables determine the pose: from the workspace's centre the solver finds it
        let r = load("kntu_planar_4cable_horizontal");
        let b = r.body().unwrap();
        let q = Vector3::new(x, y, phi);
        let sol = b.forward_kinematics(&b.lengths(q), Vector3::zeros(), 1e-9).unwrap();
        prop_assert!((sol.pose - q).norm() < 1e-8, "{:?} vs {:?}", sol.pose, q);
    }

    #[test]
    fn three_cable_round_trip(x in -0.1f64..0.1, y in -0.3f64..-0.1, phi in -0.3f64..0.3,
                              dx in -0.03f64..0.03, dy in -0.03f64..0.03, dphi in -0.05f64..0.05) {
        let r = load("suspended_3cable_body");
        let b = r.body().unwrap();
        let q = Vector3::new(x, y, phi);
        let sol = b.forward_kinematics(&b.lengths(q), q + Vector3::new(dx, dy, dphi), 1e-9).unwrap();
        prop_assert!((sol.pose - q).norm() < 1e-8, "{:?} vs {:?}", sol.pose, q);
    }

    #[test]
    fn noisy_lengths_give_the_least_squares_pose(x in -0.4f64..0.4, y in -0.4f64..0.4, phi in -0.4f64..0.4,
                                                 noise in proptest::collection::vec(-1e-4f64..1e-4, 4)) {
        // the residual of the solution is orthogonal to the lengths' Jacobian (normal equations),
        // to 1e-5 of its size: a pose off the least-squares one by d gives a gradient of about |d|
        let r = load("kntu_planar_4cable_vertical");
        let b = r.body().unwrap();
        let q = Vector3::new(x, y, phi);
        let lengths: Vec<f64> = b.lengths(q).iter().zip(&noise).map(|(l, n)| l + n).collect();
        let sol = b.forward_kinematics(&lengths, q, 1e-3).unwrap();
        let res: Vec<f64> = b.lengths(sol.pose).iter().zip(&lengths).map(|(a, b)| a - b).collect();
        let w = b.structure_matrix(sol.pose);
        let res = nalgebra::DVector::from_vec(res);
        let g = &w * &res;
        prop_assert!(g.norm() < 1e-5 * res.norm() + 1e-13, "gradient {} of a residual {}", g.norm(), res.norm());
        prop_assert!((sol.pose - q).norm() < 1e-3);
    }
}

#[test]
fn lengths_no_pose_has_fail_clearly() {
    let r = load("kntu_planar_4cable_horizontal");
    let b = r.body().unwrap();
    // every cable 0.1 m long: the exits are more than 1.3 m from any attachment's reach
    let e = b
        .forward_kinematics(&[0.1; 4], Vector3::zeros(), 1e-6)
        .unwrap_err();
    match &e {
        BodyError::NotConverged { residual_m, .. } => assert!(*residual_m > 0.1, "{e}"),
        other => panic!("{other}"),
    }
    assert!(e.to_string().contains("did not converge"), "{e}");
    let e = b
        .forward_kinematics(&[1.0; 3], Vector3::zeros(), 1e-6)
        .unwrap_err();
    assert!(
        e.to_string().contains("3 lengths given, the robot has 4 cables"),
        "{e}"
    );
    let e = b
        .forward_kinematics(&[1.0, f64::NAN, 1.0, 1.0], Vector3::zeros(), 1e-6)
        .unwrap_err();
    assert!(e.to_string().contains("cable 1's length is NaN"), "{e}");
}

//! Chain kinematics and which chains the cables determine: the payload Jacobian against finite
//! differences of the forward kinematics, the forward kinematics against an independent
//! geometry, inverse -> forward round trips (the 3-dof hybrid at random poses), the encoders, and
//! the refusals with their reasons.

mod common_chain;

use common_chain::{every_chain, geometry, params, pivot_body, point, welded, Lcg};
use nalgebra::{DVector, Vector2};
use taut_robot::chain::{Chain, ChainPayload};
use taut_robot::ChainError;

fn pose(c: &Chain, q: &DVector<f64>) -> DVector<f64> {
    let p = c.fk(q);
    let mut x = vec![p.end.x, p.end.y];
    x.extend(p.phi);
    DVector::from_vec(x)
}

#[test]
fn forward_kinematics_and_jacobian_against_an_independent_geometry() {
    let mut rng = Lcg(17);
    for (name, c) in every_chain() {
        for _ in 0..20 {
            let q = rng.vector(c.freedom(), -3.0, 3.0);
            let fk = c.fk(&q);
            let g = geometry(&c, &q);
            for (a, b) in fk.joints.iter().zip(&g.joints) {
                assert!((a - b).norm() < 1e-12, "{name}: joint");
            }
            for (a, b) in fk.attachments.iter().zip(&g.attachments) {
                assert!((a - b).norm() < 1e-12, "{name}: attachment");
            }
            let j = c.payload_jacobian(&q);
            for k in 0..c.freedom() {
                let mut e = DVector::zeros(c.freedom());
                e[k] = 1e-5;
                let d = (pose(&c, &(&q + &e)) - pose(&c, &(&q - &e))) / 2e-5;
                assert!((d - j.column(k)).norm() < 1e-8, "{name}: column {k}");
            }
        }
    }
}

#[test]
fn hybrid_inverse_then_forward_kinematics_round_trip_at_random_poses() {
    let c = welded(3, 3).unwrap();
    let mut rng = Lcg(29);
    let mut trips = 0;
    let mut worst: f64 = 0.0;
    while trips < 500 {
        let q = rng.vector(3, -3.0, 3.0);
        let x = pose(&c, &q);
        let qi = c.ik(Vector2::new(x[0], x[1]), Some(x[2])).unwrap();
        let back = pose(&c, &qi);
        worst = worst.max((&back - &x).norm());
        // the configured branch: the elbow angle q2 - q1 has the branch's sign
        assert!((qi[1] - qi[0]).sin() >= -1e-12);
        trips += 1;
    }
    assert!(worst < 1e-12, "worst pose error {worst:.2e}");
    assert!(matches!(
        c.ik(Vector2::new(0.0, 0.0), None),
        Err(ChainError::Pose(_))
    ));
    assert!(matches!(
        c.ik(Vector2::new(9.0, 0.0), Some(0.0)),
        Err(ChainError::Unreachable { .. })
    ));
}

#[test]
fn inverse_kinematics_round_trips_for_every_chain() {
    let mut rng = Lcg(31);
    for (name, c) in every_chain() {
        for _ in 0..50 {
            let mut q = rng.vector(c.freedom(), -3.0, 3.0);
            if c.link_count() >= 2 && (q[1] - q[0]).sin() < 0.0 {
                q[1] = 2.0 * q[0] - q[1]; // onto the configured (positive) elbow branch
            }
            let x = pose(&c, &q);
            let needs_phi = c.freedom() == 3 || matches!(c.params.payload, ChainPayload::PivotBody(_));
            let phi = needs_phi.then(|| x[2]);
            let qi = c.ik(Vector2::new(x[0], x[1]), phi).unwrap();
            let mut d = pose(&c, &qi) - &x;
            if d.len() == 3 {
                d[2] = d[2].sin().atan2(d[2].cos()); // the orientation modulo a turn
            }
            let err = d.norm();
            assert!(err < 1e-12, "{name}: {err:.2e} at q = {q}");
        }
    }
    // one link: the points on its circle only
    let c = point(1, 2).unwrap();
    let o = c.base_joint();
    let q = c.ik(o + Vector2::new(0.0, -0.6), None).unwrap();
    assert!((q[0] + std::f64::consts::FRAC_PI_2).abs() < 1e-15);
    let e = c.ik(o + Vector2::new(0.0, -0.5), None).unwrap_err();
    assert!(e.to_string().contains("circle of radius 0.6000 m"), "{e}");
}

#[test]
fn refuses_what_the_cables_cannot_determine_with_the_reason() {
    // three links and a point: 3 dof, every cable at one point, rank <= 2
    let e = point(3, 3).unwrap_err();
    let ChainError::Undetermined {
        freedom,
        cables,
        rank,
        ref q,
        ref reason,
    } = e
    else {
        panic!("{e}")
    };
    assert_eq!((freedom, cables, rank, q.len()), (3, 3, 2, 3));
    assert!(reason.contains("one point"), "{reason}");
    let text = e.to_string();
    assert!(
        text.contains("3 degrees of freedom, 3 cables") && text.contains("rank 2"),
        "{text}"
    );
    // fewer cables than the freedom
    let e = welded(3, 2).unwrap_err();
    assert!(
        matches!(
            e,
            ChainError::Undetermined {
                freedom: 3,
                cables: 2,
                ..
            }
        ),
        "{e}"
    );
    // a pivoted body on three links: 4 dof, at most 3 generalised forces
    let e = pivot_body(3, 4).unwrap_err();
    assert!(
        matches!(
            e,
            ChainError::Undetermined {
                freedom: 4,
                cables: 4,
                rank: 3,
                ..
            }
        ),
        "{e}"
    );
    // a pivoted body whose cables all pass through its pivot leaves its orientation free
    let mut p = params(1, ChainPayload::PivotBody(common_chain::body(2)));
    if let ChainPayload::PivotBody(b) = &mut p.payload {
        b.attachments_m = vec![[0.0, 0.0]; 2];
    }
    let e = Chain::new(p, Vector2::new(0.0, -9.81), common_chain::exits(2)).unwrap_err();
    assert!(
        matches!(
            e,
            ChainError::Undetermined {
                freedom: 2,
                rank: 1,
                ..
            }
        ),
        "{e}"
    );
    // accepted: one link on two cables is redundant, the hybrid is unique
    let c = point(1, 2).unwrap();
    let d = c.determinacy(&c.reference_configuration()).unwrap();
    assert!(d.redundant() && d.freedom == 1 && d.rank == 1);
    let c = welded(3, 3).unwrap();
    let d = c.determinacy(&c.reference_configuration()).unwrap();
    assert!(!d.redundant() && d.rank == 3);
}

#[test]
fn bad_values_are_field_errors_naming_key_value_and_range() {
    let mut p = params(2, ChainPayload::PivotPoint { mass_kg: -1.0 });
    p.links[1].length_m = 0.0;
    p.links[0].encoder_counts_per_rev = Some(0);
    let ChainError::Fields(f) = Chain::new(p, Vector2::new(0.0, -9.81), common_chain::exits(2)).unwrap_err()
    else {
        panic!()
    };
    let keys: Vec<_> = f.iter().map(|e| e.key.as_str()).collect();
    assert_eq!(
        keys,
        [
            "chain.links[0].encoder_counts_per_rev",
            "chain.links[1].length_m",
            "chain.payload.mass_kg"
        ]
    );
    assert_eq!(
        f[1].to_string(),
        "`chain.links[1].length_m` = 0: must be a finite number > 0"
    );
    let p = params(
        3,
        ChainPayload::Welded {
            body: common_chain::body(2),
            angle_rad: 0.0,
        },
    );
    let ChainError::Fields(f) = Chain::new(p, Vector2::new(0.0, -9.81), common_chain::exits(3)).unwrap_err()
    else {
        panic!()
    };
    assert_eq!(f[0].key, "chain.payload.attachments_m");
    assert!(f[0].reason.contains("3 cables"));
    let mut p = params(1, ChainPayload::PivotPoint { mass_kg: 1.0 });
    p.links = Vec::new();
    assert!(Chain::new(p, Vector2::zeros(), common_chain::exits(1)).is_err());
}

#[test]
fn encoders_give_the_pose_to_their_resolution() {
    let c = welded(3, 3).unwrap();
    let res = std::f64::consts::TAU / 20000.0;
    let mut rng = Lcg(2);
    for _ in 0..100 {
        let q = rng.vector(3, -3.0, 3.0);
        let counts = c.encoder_counts(&q).unwrap();
        let read = c.joints_from_encoders(&counts).unwrap();
        for k in 0..3 {
            // joint k sums k + 1 relative readings, each within half a count
            assert!((read[k] - q[k]).abs() <= 0.5 * res * (k + 1) as f64 + 1e-12);
        }
        let end = c.fk_from_encoders(&counts).unwrap().end;
        assert!((end - c.fk(&q).end).norm() <= 1.4 * 3.0 * res * 1.5);
    }
    assert!(matches!(
        pivot_body(1, 2).unwrap().fk_from_encoders(&[0]),
        Err(ChainError::Encoder(_))
    ));
    assert!(matches!(
        c.joints_from_encoders(&[0, 0]),
        Err(ChainError::Encoder(_))
    ));
}

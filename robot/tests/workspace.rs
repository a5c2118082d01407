//! The static workspace of point payloads against hand-derived tensions, and its classes against
//! the exact distribution with and without the upper bound.

#![allow(unused_imports)]
mod common_point_mass;
use common_point_mass::*;
use nalgebra::{DMatrix, DVector, Vector2};
use taut_robot::sew::{sew_map, SewClass};
use taut_robot::Robot;

#[test]
fn two_cable_static_workspace_is_below_and_between_the_exits_up_to_the_overload_boundary() {
    // exits moved inside the base so that some points are above or outside them: at rest,
    // T = W^-1 (0, m g) by Cramer; feasible iff both in [t_min, t_max], overload iff both > 0 and
    // some > t_max, slack otherwise; and "both > 0" is "below the exits' line and strictly between
    // their verticals" (the payload hangs in the V of the cables).
    let mut r = load("point_mass_2cable");
    r.params.cables[0].exit_point_m = [-0.3, 0.2];
    r.params.cables[1].exit_point_m = [0.35, 0.3];
    r.params.limits = taut_robot::TensionBounds::new(0.0, 60.0).unwrap();
    let mg = r.params.payload.mass_kg * r.params.gravity_mps2.magnitude();
    let map = sew_map(&r, 41, 45);
    let (a1, a2) = (Vector2::new(-0.3, 0.2), Vector2::new(0.35, 0.3));
    let mut counts = [0usize; 3];
    for p in &map.points {
        let x = Vector2::new(p.x_m, p.y_m);
        let (u1, u2) = ((a1 - x).normalize(), (a2 - x).normalize());
        let det = u1.x * u2.y - u1.y * u2.x;
        let (t1, t2) = ((0.0 * u2.y - u2.x * mg) / det, (u1.x * mg - u1.y * 0.0) / det);
        let below_between = x.x > a1.x && x.x < a2.x && (a2 - a1).perp(&(x - a1)) < 0.0;
        assert_eq!(t1 > 0.0 && t2 > 0.0, below_between, "{x:?}: {t1} {t2}");
        let expected = if t1 <= 0.0 || t2 <= 0.0 {
            SewClass::Slack
        } else if t1 > 60.0 || t2 > 60.0 {
            SewClass::Overload
        } else {
            SewClass::Feasible
        };
        if (t1.abs() > 1e-6 && t2.abs() > 1e-6) && ((t1 - 60.0).abs() > 1e-6 && (t2 - 60.0).abs() > 1e-6) {
            assert_eq!(p.class, expected, "{x:?}: {t1} {t2}");
        }
        if p.class == SewClass::Feasible {
            assert!((p.tension_n[0] - t1).abs() < 1e-9 * 60.0 && (p.tension_n[1] - t2).abs() < 1e-9 * 60.0);
        }
        counts[match p.class {
            SewClass::Feasible => 0,
            SewClass::Overload => 1,
            _ => 2,
        }] += 1;
    }
    assert!(counts.iter().all(|&c| c > 20), "{counts:?}");
    assert!((map.fraction_within_limits() - counts[0] as f64 / map.points.len() as f64).abs() < 1e-15);
    assert!((map.fraction() - (counts[0] + counts[1]) as f64 / map.points.len() as f64).abs() < 1e-15);
}

#[test]
fn static_workspace_points_by_hand() {
    // symmetric exits (-0.5, 0.554), (0.5, 0.554), m = 2 kg, limits [0, 200] N: on the axis the
    // cables share the weight, T = m g / (2 sin theta), sin theta = dy / sqrt(0.25 + dy^2); the
    // overload boundary on the axis is where sin theta = m g / 400, dy = 0.5 s / sqrt(1 - s^2).
    let r = load("point_mass_2cable");
    let mg = 2.0 * 9.81;
    for y in [-0.5, 0.0, 0.4, 0.5] {
        let dy: f64 = 0.554 - y;
        let t = mg / (2.0 * dy / (0.25 + dy * dy).sqrt());
        let (class, tn) = r.classify_static_point(Vector2::new(0.0, y));
        assert_eq!(class, SewClass::Feasible);
        assert!(
            (tn[0] - t).abs() < 1e-9 && (tn[1] - t).abs() < 1e-9,
            "{tn:?} vs {t}"
        );
    }
    let s: f64 = mg / 400.0;
    let dy_star = 0.5 * s / (1.0 - s * s).sqrt();
    assert_eq!(
        r.classify_static_point(Vector2::new(0.0, 0.554 - 1.01 * dy_star))
            .0,
        SewClass::Feasible
    );
    assert_eq!(
        r.classify_static_point(Vector2::new(0.0, 0.554 - 0.99 * dy_star))
            .0,
        SewClass::Overload
    );
    // a point right of both exits hangs from nothing: slack
    let mut wide = r.clone();
    wide.params.cables[1].exit_point_m = [0.2, 0.554];
    assert_eq!(
        wide.classify_static_point(Vector2::new(0.4, 0.0)).0,
        SewClass::Slack
    );
    // four cables from the corners: feasible at the centre with all four in bounds
    let r4 = load("point_mass_4cable");
    let (c, t4) = r4.classify_static_point(Vector2::zeros());
    assert_eq!(c, SewClass::Feasible);
    assert_eq!(t4.len(), 4);
    assert!(sew_map(&r4, 20, 20).fraction() > 0.9);
}

#[test]
fn static_workspace_classes_agree_with_the_distribution_with_and_without_the_upper_bound() {
    // second formulation of the overload / slack split: the exact distribution with t_max raised
    // to 1e7 N (instead of the cone test the map uses)
    for r in robots() {
        let map = sew_map(&r, 25, 25);
        let b = r.params.limits;
        let w = r.payload_wrench(Vector2::zeros());
        let mut seen = std::collections::BTreeSet::new();
        for p in &map.points {
            let x = Vector2::new(p.x_m, p.y_m);
            let within = r.distribute_exact(x, w).is_ok();
            let above = r.distribute_exact_within(x, w, b.min_n(), 1e7).is_ok();
            let expected = match (within, above) {
                (true, _) => SewClass::Feasible,
                (false, true) => SewClass::Overload,
                (false, false) => SewClass::Slack,
            };
            if p.class != SewClass::Singular {
                assert_eq!(p.class, expected, "{} at {x:?}", r.params.name);
            }
            seen.insert(format!("{:?}", p.class));
        }
        eprintln!(
            "{}: fraction {:.3}, classes {seen:?}",
            r.params.name,
            map.fraction()
        );
    }
}

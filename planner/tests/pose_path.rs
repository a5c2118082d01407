//! Pose paths: `q'(s)` and `q''(s)` against central finite differences of `q(s)` on every path
//! kind and orientation profile, the path coordinate against `ds^2 = dx^2 + (rho dphi)^2` by
//! quadrature, and the errors of inconsistent orientation profiles.

use nalgebra::Vector3;
use taut_planner::path::{Arc, Line};
use taut_planner::path_spec::PathSpec;
use taut_planner::pose_path::{Orientation, PosePath};
use taut_planner::waypoints::{Spline, Waypoints};

const RHO: f64 = 0.14;

fn cases() -> Vec<(&'static str, PosePath)> {
    let line = PathSpec::Line(Line {
        start_m: [-0.3, 0.1],
        end_m: [0.4, -0.2],
    });
    let arc = PathSpec::Arc(Arc {
        center_m: [0.1, 0.0],
        radius_m: 0.25,
        start_angle_rad: 0.3,
        sweep_rad: -2.0,
    });
    let pts = vec![[-0.4, 0.0], [-0.1, 0.3], [0.2, 0.1], [0.5, 0.35]];
    let wp = PathSpec::Waypoints(Waypoints::new(pts.clone()).unwrap());
    let sp = PathSpec::Spline(Spline::new(pts).unwrap());
    let lin = Orientation::Linear {
        start_rad: -0.4,
        end_rad: 0.6,
    };
    let per = Orientation::Waypoints {
        phi_rad: vec![0.0, 0.5, -0.2, 0.3],
    };
    let konst = Orientation::Constant { phi_rad: 0.2 };
    vec![
        ("line, constant", PosePath::new(&line, &konst, RHO).unwrap()),
        ("line, linear", PosePath::new(&line, &lin, RHO).unwrap()),
        ("arc, constant", PosePath::new(&arc, &konst, RHO).unwrap()),
        ("arc, linear", PosePath::new(&arc, &lin, RHO).unwrap()),
        ("waypoints, per waypoint", PosePath::new(&wp, &per, RHO).unwrap()),
        ("spline, per waypoint", PosePath::new(&sp, &per, RHO).unwrap()),
        ("spline, linear", PosePath::new(&sp, &lin, RHO).unwrap()),
        (
            "rotation",
            PosePath::rotation([0.1, -0.2], 0.3, -1.1, RHO).unwrap(),
        ),
    ]
}

#[test]
fn derivatives_match_finite_differences() {
    for (name, p) in cases() {
        let len = p.length();
        let h = 1e-5 * len;
        let mut corners = p.breakpoints();
        corners.push(0.0);
        corners.push(len);
        for k in 1..40 {
            let s = len * k as f64 / 40.0 + 0.37e-3 * len;
            if corners.iter().any(|c| (s - c).abs() < 3.0 * h) {
                continue;
            }
            let (a, b, c) = (p.at(s - h), p.at(s), p.at(s + h));
            let dq = (c.q - a.q) / (2.0 * h);
            let ddq = (c.dq - a.dq) / (2.0 * h);
            let ddq2 = (c.q - 2.0 * b.q + a.q) / (h * h);
            let scale = b.dq.norm().max(1.0);
            assert!(
                (dq - b.dq).norm() < 1e-8 * scale,
                "{name} s = {s}: q' {:?} vs fd {:?}",
                b.dq,
                dq
            );
            let s2 = b.ddq.norm().max(1.0);
            assert!(
                (ddq - b.ddq).norm() < 1e-6 * s2,
                "{name} s = {s}: q'' {:?} vs fd {:?}",
                b.ddq,
                ddq
            );
            assert!(
                (ddq2 - b.ddq).norm() < 1e-3 * s2,
                "{name} s = {s}: q'' vs fd of q"
            );
        }
    }
}

/// The path coordinate is the length in `ds^2 = dx^2 + (rho dphi)^2`: unit speed on lines, arcs
/// and polylines, the chord-length parameter on a spline (speed close to one, and the integral of
/// the speed within the chord/arc gap of the knots).
#[test]
fn the_coordinate_is_the_pose_length() {
    let metric = |d: Vector3<f64>| (d.x * d.x + d.y * d.y + RHO * RHO * d.z * d.z).sqrt();
    for (name, p) in cases() {
        let len = p.length();
        let n = 4000;
        let mut integral = 0.0;
        for k in 0..n {
            let s = len * (k as f64 + 0.5) / n as f64;
            let v = metric(p.at(s).dq);
            if !name.starts_with("spline") {
                assert!((v - 1.0).abs() < 1e-12, "{name} s = {s}: |q'| = {v}");
            }
            integral += v * len / n as f64;
        }
        if name.starts_with("spline") {
            // a chord is never longer than its arc, and the spline's bulge is small here
            assert!(
                integral >= len * (1.0 - 1e-9) && integral < 1.1 * len,
                "{name}: {integral} vs {len}"
            );
        }
    }
    // a rotation: s = rho |dphi|, at the fixed point
    let r = PosePath::rotation([0.1, -0.2], 0.3, -1.1, RHO).unwrap();
    assert!((r.length() - RHO * 1.4).abs() < 1e-15);
    let end = r.at(r.length());
    assert!((end.q - Vector3::new(0.1, -0.2, -1.1)).norm() < 1e-12);
    assert_eq!(r.at(0.5 * r.length()).dq.xy().norm(), 0.0);
}

#[test]
fn the_orientation_reaches_every_waypoint() {
    let pts = vec![[-0.4, 0.0], [-0.1, 0.3], [0.2, 0.1], [0.5, 0.35]];
    let phi = [0.0, 0.5, -0.2, 0.3];
    let o = Orientation::Waypoints {
        phi_rad: phi.to_vec(),
    };
    let wp = PosePath::new(
        &PathSpec::Waypoints(Waypoints::new(pts.clone()).unwrap()),
        &o,
        RHO,
    )
    .unwrap();
    let sp = PosePath::new(&PathSpec::Spline(Spline::new(pts.clone()).unwrap()), &o, RHO).unwrap();
    for p in [wp, sp] {
        let mut at = vec![0.0];
        at.extend(p.breakpoints());
        at.push(p.length());
        for (k, s) in at.iter().enumerate() {
            let q = p.at(*s).q;
            assert!((q.x - pts[k][0]).abs() < 1e-12 && (q.y - pts[k][1]).abs() < 1e-12);
            assert!(
                (q.z - phi[k]).abs() < 1e-12,
                "waypoint {k}: {} vs {}",
                q.z,
                phi[k]
            );
        }
    }
}

#[test]
fn inconsistent_orientation_profiles_are_refused() {
    let line = PathSpec::Line(Line {
        start_m: [0.0, 0.0],
        end_m: [0.0, 0.0],
    });
    let e = PosePath::new(&line, &Orientation::Constant { phi_rad: 0.0 }, RHO).unwrap_err();
    assert!(e.to_string().contains("pose equals"), "{e}");
    let wp = PathSpec::Waypoints(Waypoints::new(vec![[0.0, 0.0], [1.0, 0.0], [1.0, 1.0]]).unwrap());
    let e = PosePath::new(
        &wp,
        &Orientation::Waypoints {
            phi_rad: vec![0.0, 1.0],
        },
        RHO,
    )
    .unwrap_err();
    assert!(
        e.to_string().contains("one orientation (rad) per waypoint: 3"),
        "{e}"
    );
    let e = PosePath::new(
        &line,
        &Orientation::Waypoints {
            phi_rad: vec![0.0, 1.0],
        },
        RHO,
    )
    .unwrap_err();
    assert!(e.to_string().contains("no waypoints"), "{e}");
    let e = PosePath::new(&wp, &Orientation::Constant { phi_rad: f64::NAN }, RHO).unwrap_err();
    assert!(e.to_string().contains("finite"), "{e}");
    assert!(PosePath::rotation([0.0, 0.0], 0.0, 1.0, 0.0).is_err());
}

//! The tension-rate-limited timing of a rigid body: on the upright KNTU platform (four cables)
//! and the suspended three-cable platform, the tensions of the equations of motion recomputed
//! at 1999 evenly spaced times (not the planner's samples; the pose's rate and acceleration by
//! central finite differences of the timed pose) change at most at the bound between
//! neighbours and stay within the tension bounds; the plan is slower than the time-optimal one
//! (whose tensions step) and the bound is nearly reached.

mod common_body;

use common_body::load;
use nalgebra::Vector3;
use taut_planner::body_drives::body_drives;
use taut_planner::body_plan::{
    gyration_radius_m, plan_body, plan_body_rate_limited, BodyLimits, BodyPlan, BodyRate, BodyTiming,
};
use taut_planner::path::Line;
use taut_planner::path_spec::PathSpec;
use taut_planner::pose_path::{Orientation, PosePath};
use taut_robot::Robot;

fn limits() -> BodyLimits {
    BodyLimits {
        speed_limit: None,
        acceleration_limit: None,
        grid_points: 200,
    }
}

fn pose(p: &BodyPlan, t: f64) -> Vector3<f64> {
    let s = p.sample_pose(t);
    Vector3::new(s.x_m.x, s.x_m.y, s.phi_rad)
}

/// The largest tension rate between neighbours of `n` evenly spaced times, N/s, and the tension
/// extremes.
fn rates(r: &Robot, p: &BodyPlan, n: usize) -> (f64, f64, f64) {
    let body = r.body().unwrap();
    let h = 1e-5;
    let dt = (p.duration_s - 4.0 * h) / (n - 1) as f64;
    let mut prev: Option<Vec<f64>> = None;
    let (mut worst, mut lo, mut hi) = (0.0f64, f64::INFINITY, f64::NEG_INFINITY);
    for k in 0..n {
        let t = 2.0 * h + k as f64 * dt;
        let (qm, q0, qp) = (pose(p, t - h), pose(p, t), pose(p, t + h));
        let qd = (qp - qm) / (2.0 * h);
        let qdd = (qp - 2.0 * q0 + qm) / (h * h);
        let tn: Vec<f64> = body
            .motion_tensions(q0, qd, qdd)
            .unwrap()
            .iter()
            .copied()
            .collect();
        for v in &tn {
            lo = lo.min(*v);
            hi = hi.max(*v);
        }
        if let Some(pt) = &prev {
            for (a, b) in tn.iter().zip(pt) {
                worst = worst.max((a - b).abs() / dt);
            }
        }
        prev = Some(tn);
    }
    (worst, lo, hi)
}

#[test]
fn the_rate_limited_timing_keeps_every_tension_rate_within_the_bound() {
    let kntu = load("kntu_planar_4cable_vertical");
    let sus = load("suspended_3cable_body");
    let cases = [
        (
            "kntu_planar_4cable_vertical",
            &kntu,
            [[-0.4, -0.3], [0.3, 0.2]],
            (-0.2, 0.3),
            600.0,
        ),
        (
            "suspended_3cable_body",
            &sus,
            [[-0.03, -0.3], [0.03, -0.12]],
            (0.0, 0.0),
            300.0,
        ),
    ];
    for (name, r, [a, b], (phi0, phi1), rate) in cases {
        let rho = gyration_radius_m(&r.body().unwrap());
        let path = PosePath::new(
            &PathSpec::Line(Line { start_m: a, end_m: b }),
            &Orientation::Linear {
                start_rad: phi0,
                end_rad: phi1,
            },
            rho,
        )
        .unwrap();
        let opt = plan_body(r, &path, BodyTiming::TimeOptimal, &limits(), 4).unwrap();
        let drives = body_drives(&r.body().unwrap());
        let bound = BodyRate {
            rate_n_per_s: rate,
            grid_points: 100,
        };
        let p = plan_body_rate_limited(r, &path, &limits(), 4, Some(&drives), &bound)
            .unwrap_or_else(|e| panic!("{name}: {e}"));
        let (worst, lo, hi) = rates(r, &p, 1999);
        let (opt_worst, _, _) = rates(r, &opt, 1999);
        let lim = r.params.limits;
        println!(
            "{name}: R = {rate} N/s: rate-limited {:.4} s (scale {:.4}), largest rate {worst:.1} N/s, tensions \
             {lo:.3}..{hi:.3} N; time-optimal {:.4} s, largest rate {opt_worst:.1} N/s",
            p.duration_s, p.time_scale, opt.duration_s
        );
        assert!(worst <= rate * 1.01, "{name}: {worst} N/s");
        assert!(
            worst >= 0.8 * rate,
            "{name}: the bound is far from reached ({worst} N/s)"
        );
        assert!(
            opt_worst > 2.0 * rate,
            "{name}: the time-optimal timing's rates {opt_worst}"
        );
        let tol = 1e-6 * lim.max_n();
        assert!(
            lo >= lim.min_n() - tol && hi <= lim.max_n() + tol,
            "{name}: {lo}..{hi}"
        );
        assert!(p.duration_s > opt.duration_s, "{name}");
        let c = p.rate_check.as_ref().unwrap();
        assert!(c.ok && c.worst() <= rate * 1.01, "{name}: {c:?}");
        assert!(p.verification.ok, "{name}");
    }
}

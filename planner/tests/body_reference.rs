//! A body's plan as the controller's reference: the sampled velocity and acceleration of the
//! pose (x, y, phi) against central finite differences of the sampled pose and velocity, on a
//! line that turns, an arc that turns and a rotation at a fixed point, with both timings; at rest
//! at the start before 0 and at the end after the duration.

mod common_body;

use common_body::load;
use nalgebra::Vector3;
use taut_planner::body_plan::{gyration_radius_m, plan_body, BodyLimits, BodyPlan, BodyTiming};
use taut_planner::path::{Arc, Line};
use taut_planner::path_spec::PathSpec;
use taut_planner::pose_path::{Orientation, PosePath};
use taut_robot::{Reference, Robot};

/// A turning line, a turning arc and a rotation at a fixed point about `(0, -0.2)` m, of size
/// `size` m, turning by `turn` rad.
fn paths(robot: &Robot, turn: f64, size: f64) -> Vec<(&'static str, PosePath)> {
    let rho = gyration_radius_m(&robot.body().unwrap());
    let turning = Orientation::Linear {
        start_rad: -0.4 * turn,
        end_rad: 0.6 * turn,
    };
    vec![
        (
            "line",
            PosePath::new(
                &PathSpec::Line(Line {
                    start_m: [-size, -0.2 - 0.5 * size],
                    end_m: [size, -0.2 + 0.5 * size],
                }),
                &turning,
                rho,
            )
            .unwrap(),
        ),
        (
            "arc",
            PosePath::new(
                &PathSpec::Arc(Arc {
                    center_m: [-size, -0.2],
                    radius_m: size,
                    start_angle_rad: 0.0,
                    sweep_rad: 1.5,
                }),
                &turning,
                rho,
            )
            .unwrap(),
        ),
        (
            "rotation",
            PosePath::rotation([0.3 * size, -0.2], -0.4 * turn, 0.6 * turn, rho).unwrap(),
        ),
    ]
}

fn pose(plan: &BodyPlan, t: f64) -> [Vector3<f64>; 3] {
    plan.reference_at(t).pose()
}

/// Largest gap between `rate(t)` and the central difference of `value` over `t +- h` at `n`
/// interior times, relative to the largest `|rate|`.
fn fd_gap(plan: &BodyPlan, n: usize, value: usize, h: f64) -> f64 {
    let tf = plan.duration_s();
    let (mut gap, mut scale) = (0.0f64, 0.0f64);
    for k in 1..n {
        let t = tf * k as f64 / n as f64;
        let fd = (pose(plan, t + h)[value] - pose(plan, t - h)[value]) / (2.0 * h);
        let rate = pose(plan, t)[value + 1];
        for c in 0..3 {
            gap = gap.max((fd[c] - rate[c]).abs());
            scale = scale.max(rate[c].abs());
        }
    }
    gap / scale
}

#[test]
fn pose_rates_match_finite_differences_of_the_pose() {
    let limits = BodyLimits {
        speed_limit: None,
        acceleration_limit: None,
        grid_points: 200,
    };
    // the hanging platform turns less: its cables hold it only near level
    for (name, turn, size) in [
        ("kntu_planar_4cable_vertical", 0.45, 0.15),
        ("suspended_3cable_body", 0.04, 0.03),
    ] {
        let robot = load(name);
        for (what, path) in paths(&robot, turn, size) {
            for timing in [BodyTiming::Quintic, BodyTiming::TimeOptimal] {
                let plan = plan_body(&robot, &path, timing, &limits, 10).unwrap();
                let tag = format!("{name} {what} {timing:?}");
                // velocity: continuous for both timings (second-order differences, h^2 small)
                let gv = fd_gap(&plan, 97, 0, 1e-6);
                assert!(gv < 1e-6, "{tag}: velocity vs d/dt pose: {gv:.3e}");
                // acceleration: the quintic is smooth; the time-optimal table's acceleration is
                // piecewise constant, so only its median is compared
                if timing == BodyTiming::Quintic {
                    let ga = fd_gap(&plan, 97, 1, 1e-6);
                    assert!(ga < 1e-5, "{tag}: acceleration vs d/dt rate: {ga:.3e}");
                }
                let tf = plan.duration_s();
                let (start, end) = (path.at(0.0).q, path.at(path.length()).q);
                for (t, q) in [(-0.5, start), (0.0, start), (tf, end), (tf + 0.5, end)] {
                    let [p, v, a] = pose(&plan, t);
                    assert!(
                        (p - q).norm() < 1e-9,
                        "{tag}: pose at {t} s {p:?}, path end {q:?}"
                    );
                    if t < 0.0 || t > tf {
                        assert!(v.norm() == 0.0 && a.norm() == 0.0, "{tag}: moving at {t} s");
                    }
                }
                assert_eq!(plan.start_m(), start.xy());
                // the orientation really moves (the test cannot pass on a zero orientation)
                let mid = pose(&plan, 0.5 * tf);
                assert!(mid[1].z.abs() > 1e-3, "{tag}: phid {:.3e}", mid[1].z);
            }
        }
    }
}

#[test]
fn time_optimal_acceleration_matches_differences_of_the_rate_between_switches() {
    let robot = load("kntu_planar_4cable_vertical");
    let limits = BodyLimits {
        speed_limit: None,
        acceleration_limit: None,
        grid_points: 200,
    };
    for (what, path) in paths(&robot, 0.45, 0.15) {
        let plan = plan_body(&robot, &path, BodyTiming::TimeOptimal, &limits, 10).unwrap();
        let tf = plan.duration_s();
        let h = 1e-7;
        let mut gaps: Vec<f64> = (1..400)
            .map(|k| {
                let t = tf * k as f64 / 400.0;
                let fd = (pose(&plan, t + h)[1] - pose(&plan, t - h)[1]) / (2.0 * h);
                (fd - pose(&plan, t)[2]).norm() / (1.0 + pose(&plan, t)[2].norm())
            })
            .collect();
        gaps.sort_by(f64::total_cmp);
        let median = gaps[gaps.len() / 2];
        assert!(median < 1e-4, "{what}: median acceleration gap {median:.3e}");
    }
}

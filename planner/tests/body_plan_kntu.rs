//! The KNTU platform (horizontal and vertical) plans a turning line, a rotation at a fixed
//! point, a polyline and a spline with both timings, and at dense samples of every plan
//! clarabel's LP finds tensions within the bounds for the wrench of the equations of motion
//! (a second solver, not the planner's distribution); the quintic is never faster than the
//! time-optimal timing, and a speed limit on the pose coordinate holds.

mod common_body;

use common_body::{feasible, load};
use taut_planner::body_plan::{gyration_radius_m, plan_body, BodyLimit, BodyLimits, BodyPlan, BodyTiming};
use taut_planner::path::Line;
use taut_planner::path_spec::PathSpec;
use taut_planner::pose_path::{Orientation, PosePath};
use taut_planner::profile::Cursor;
use taut_planner::waypoints::{Spline, Waypoints};
use taut_robot::Robot;

fn limits(speed: Option<f64>) -> BodyLimits {
    BodyLimits {
        speed_limit: speed,
        acceleration_limit: None,
        grid_points: 300,
    }
}

/// Every one of `n` evenly spaced samples has tensions within the bounds (widened by the LP's
/// tolerance) for the wrench `M qdd + h - g`.
fn lp_check(robot: &Robot, path: &PosePath, plan: &BodyPlan, n: usize) {
    let body = robot.body().unwrap();
    let b = robot.params.limits;
    let tol = 1e-6 * (b.max_n() - b.min_n());
    let tf = plan.profile.duration();
    let mut cursor = Cursor::default();
    for k in 0..n {
        let t = tf * k as f64 / (n - 1) as f64;
        let e = plan.profile.eval_piece_with(t, &mut cursor);
        let p = path.at_piece(e.piece, e.local_l, e.l);
        let w = body.required_wrench(p.q, p.dq * e.ld, p.dq * e.ldd + p.ddq * e.ld * e.ld);
        let wm = body.structure_matrix(p.q);
        assert!(
            feasible(&wm, w, b.min_n() - tol, b.max_n() + tol),
            "t = {t}: no tensions for {w:?} at {:?}",
            p.q
        );
    }
}

fn facets(p: &BodyPlan) -> Vec<String> {
    p.binding
        .iter()
        .map(|b| match b.limit {
            BodyLimit::Facet {
                cables,
                upper,
                normal,
            } => format!(
                "cables {}-{} {} (nu_z {:.2}) on s {:.3}..{:.3}",
                cables[0] + 1,
                cables[1] + 1,
                if upper { "hi" } else { "lo" },
                normal[2],
                b.s_from,
                b.s_to
            ),
            BodyLimit::Speed => format!("speed on s {:.3}..{:.3}", b.s_from, b.s_to),
            BodyLimit::Acceleration => format!("acceleration on s {:.3}..{:.3}", b.s_from, b.s_to),
            BodyLimit::Torque { motor, upper } => format!(
                "motor {} {} on s {:.3}..{:.3}",
                motor + 1,
                if upper { "hi" } else { "lo" },
                b.s_from,
                b.s_to
            ),
        })
        .collect()
}

#[test]
fn kntu_platforms_plan_lines_rotations_polylines_and_splines_within_the_bounds() {
    for name in ["kntu_planar_4cable_horizontal", "kntu_planar_4cable_vertical"] {
        let r = load(name);
        let rho = gyration_radius_m(&r.body().unwrap());
        let pts = vec![[-0.3, -0.2], [0.0, 0.1], [0.3, -0.1]];
        let paths = [
            (
                "line",
                PosePath::new(
                    &PathSpec::Line(Line {
                        start_m: [-0.3, -0.2],
                        end_m: [0.3, 0.2],
                    }),
                    &Orientation::Linear {
                        start_rad: -0.2,
                        end_rad: 0.2,
                    },
                    rho,
                )
                .unwrap(),
            ),
            (
                "rotation",
                PosePath::rotation([0.0, 0.0], -0.2, 0.2, rho).unwrap(),
            ),
            (
                "waypoints",
                PosePath::new(
                    &PathSpec::Waypoints(Waypoints::new(pts.clone()).unwrap()),
                    &Orientation::Waypoints {
                        phi_rad: vec![0.0, 0.15, -0.1],
                    },
                    rho,
                )
                .unwrap(),
            ),
            (
                "spline",
                PosePath::new(
                    &PathSpec::Spline(Spline::new(pts.clone()).unwrap()),
                    &Orientation::Waypoints {
                        phi_rad: vec![0.0, 0.15, -0.1],
                    },
                    rho,
                )
                .unwrap(),
            ),
        ];
        for (what, path) in &paths {
            let opt = plan_body(&r, path, BodyTiming::TimeOptimal, &limits(None), 10).unwrap();
            let quin = plan_body(&r, path, BodyTiming::Quintic, &limits(None), 10).unwrap();
            for p in [&opt, &quin] {
                assert!(p.verification.ok, "{name} {what}: {:?}", p.verification);
                let v = &p.verification;
                for i in 0..4 {
                    assert!(
                        v.tension_min_n[i] >= v.bound_min_n - 1e-9
                            && v.tension_max_n[i] <= v.bound_max_n + 1e-9
                    );
                }
                lp_check(&r, path, p, 400);
            }
            assert!(
                quin.duration_s >= opt.duration_s,
                "{name} {what}: quintic {} < optimal {}",
                quin.duration_s,
                opt.duration_s
            );
            let t_min: Vec<String> = opt
                .verification
                .tension_min_n
                .iter()
                .map(|t| format!("{t:.2}"))
                .collect();
            let t_max: Vec<String> = opt
                .verification
                .tension_max_n
                .iter()
                .map(|t| format!("{t:.2}"))
                .collect();
            println!(
                "{name} {what} (length {:.4} m): time-optimal tf = {:.4} s (scale {:.6}), binding: {:?}; quintic tf = {:.4} s, decided by {:?}; dense tensions {t_min:?}..{t_max:?} N",
                path.length(),
                opt.duration_s,
                opt.time_scale,
                facets(&opt),
                quin.duration_s,
                facets(&quin)
            );
        }
        // a speed limit on the pose coordinate holds and binds
        let (_, line) = &paths[0];
        let slow = plan_body(&r, line, BodyTiming::TimeOptimal, &limits(Some(0.5)), 10).unwrap();
        assert!(
            slow.verification.speed_max <= 0.5 * (1.0 + 1e-9),
            "{:?}",
            slow.verification
        );
        assert!(slow.binding.iter().any(|b| b.limit == BodyLimit::Speed));
        assert!(slow.duration_s > line.length() / 0.5);
    }
}

#[test]
fn a_point_payload_is_refused() {
    let r = Robot::load(std::path::Path::new(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../assets/robots/point_mass_4cable.toml"
    )))
    .unwrap();
    let path = PosePath::rotation([0.0, 0.0], 0.0, 1.0, 0.1).unwrap();
    let e = plan_body(&r, &path, BodyTiming::TimeOptimal, &limits(None), 10).unwrap_err();
    assert!(e.to_string().contains("no rigid body"), "{e}");
}

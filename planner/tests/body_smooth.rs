//! The smooth timing of a rigid body: on the KNTU platforms (a turning line, a rotation at a
//! fixed point, a polyline) and the suspended three-cable platform its dense tensions are within
//! the bounds (clarabel's LP at times other than the planner's samples), its path acceleration is
//! continuous (the time-optimal profile's jumps become ramps of at most one window), its
//! duration is longer than the time-optimal one by the window and the time scale, and shorter
//! than the quintic's when the motion lasts five periods or more (not for a few periods:
//! measured, a 0.15 s rotation of the vertical KNTU platform, window 34 ms: smooth 0.182 s,
//! quintic 0.176 s; the suspended platform's 0.36 s line, window 0.15 s: 0.518 s against
//! 0.516 s), and the averaging window is the body's natural period
//! (checked against the roots of `det(K - omega^2 M)`, `K` by finite differences of the cables'
//! elastic wrench).

mod common_body;

use common_body::{feasible, load};
use nalgebra::{Matrix3, Vector3};
use taut_planner::body_plan::{gyration_radius_m, plan_body, BodyLimits, BodyPlan, BodyTiming};
use taut_planner::body_smooth::body_natural_period;
use taut_planner::path::Line;
use taut_planner::path_spec::PathSpec;
use taut_planner::pose_path::{Orientation, PosePath};
use taut_planner::profile::{Cursor, Profile};
use taut_planner::waypoints::Waypoints;
use taut_robot::Robot;

fn limits() -> BodyLimits {
    BodyLimits {
        speed_limit: None,
        acceleration_limit: None,
        grid_points: 300,
    }
}

/// `n` samples at the midpoints of `n` equal time intervals: tensions within the bounds (widened by the
/// LP's tolerance) for the wrench of the equations of motion.
fn lp_check(robot: &Robot, path: &PosePath, plan: &BodyPlan, n: usize) {
    let body = robot.body().unwrap();
    let b = robot.params.limits;
    let tol = 1e-6 * (b.max_n() - b.min_n());
    let tf = plan.profile.duration();
    let mut cursor = Cursor::default();
    for k in 0..n {
        let t = tf * (k as f64 + 0.5) / n as f64;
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

/// The largest change of the path acceleration between samples `dt` apart, m/s^2.
fn largest_acceleration_step(profile: &Profile, dt: f64) -> f64 {
    let n = (profile.duration() / dt) as usize;
    let mut prev = profile.eval(0.0).2;
    let mut worst = 0.0f64;
    for k in 1..=n {
        let a = profile.eval(k as f64 * dt).2;
        worst = worst.max((a - prev).abs());
        prev = a;
    }
    worst
}

/// The slowest natural period at `q` by a second route: `K = -d(W T)/dq` by central
/// differences with `T_i = k_i (l_i(q) - l_i(q0))` (zero pretension), then the smallest root
/// of `det(K - omega^2 M)` by a scan and bisection.
fn period_at(robot: &Robot, q0: Vector3<f64>) -> f64 {
    let body = robot.body().unwrap();
    let l0 = body.lengths(q0);
    let k: Vec<f64> = robot
        .params
        .cables
        .iter()
        .zip(&l0)
        .map(|(c, l)| c.axial_rigidity_n() / (l + c.route_length_m))
        .collect();
    let wrench = |q: Vector3<f64>| {
        let l = body.lengths(q);
        let wm = body.structure_matrix(q);
        let t = nalgebra::DVector::from_iterator(k.len(), (0..k.len()).map(|i| k[i] * (l[i] - l0[i])));
        let w = wm * t;
        Vector3::new(w[0], w[1], w[2])
    };
    let h = 1e-7;
    let mut kk = Matrix3::zeros();
    for j in 0..3 {
        let mut d = Vector3::zeros();
        d[j] = h;
        kk.set_column(j, &(-(wrench(q0 + d) - wrench(q0 - d)) / (2.0 * h)));
    }
    let kk = 0.5 * (kk + kk.transpose());
    let m = body.mass_matrix(q0.z);
    let det = |w2: f64| (kk - m * w2).determinant();
    let (mut a, mut b) = (1e-6, 1e-6);
    while det(b).signum() == det(1e-6).signum() {
        a = b;
        b *= 1.001;
        assert!(b < 1e12, "no root");
    }
    for _ in 0..100 {
        let mid = 0.5 * (a + b);
        if det(mid).signum() == det(a).signum() {
            a = mid;
        } else {
            b = mid;
        }
    }
    2.0 * std::f64::consts::PI / (0.5 * (a + b)).sqrt()
}

#[test]
fn smooth_body_plans_stay_within_the_bounds_between_the_time_optimal_and_the_quintic() {
    let cases: [(&str, [[f64; 2]; 3], f64); 3] = [
        (
            "kntu_planar_4cable_vertical",
            [[-0.3, -0.2], [0.0, 0.1], [0.3, -0.1]],
            0.2,
        ),
        (
            "kntu_planar_4cable_horizontal",
            [[-0.3, -0.2], [0.0, 0.1], [0.3, -0.1]],
            0.2,
        ),
        (
            "suspended_3cable_body",
            [[-0.02, -0.25], [0.0, -0.2], [0.02, -0.15]],
            0.03,
        ),
    ];
    let mut compared = 0;
    for (name, pts, turn) in cases {
        let r = load(name);
        let body = r.body().unwrap();
        let rho = gyration_radius_m(&body);
        let paths = [
            (
                "line",
                PosePath::new(
                    &PathSpec::Line(Line {
                        start_m: pts[0],
                        end_m: pts[2],
                    }),
                    &Orientation::Linear {
                        start_rad: -turn,
                        end_rad: turn,
                    },
                    rho,
                )
                .unwrap(),
            ),
            ("rotation", PosePath::rotation(pts[1], -turn, turn, rho).unwrap()),
            (
                "waypoints",
                PosePath::new(
                    &PathSpec::Waypoints(Waypoints::new(pts.to_vec()).unwrap()),
                    &Orientation::Waypoints {
                        phi_rad: vec![0.0, turn, -turn],
                    },
                    rho,
                )
                .unwrap(),
            ),
        ];
        for (what, path) in &paths {
            let opt = plan_body(&r, path, BodyTiming::TimeOptimal, &limits(), 10).unwrap();
            let quin = plan_body(&r, path, BodyTiming::Quintic, &limits(), 10).unwrap();
            let smooth = plan_body(&r, path, BodyTiming::Smooth, &limits(), 10).unwrap();
            assert!(smooth.verification.ok, "{name} {what}: {:?}", smooth.verification);
            lp_check(&r, path, &smooth, 1001);
            let period = body_natural_period(&body, path).unwrap();
            // the natural period along the path by the second route, at the 33 points
            let independent = (0..33)
                .map(|k| period_at(&r, path.at(path.length() * k as f64 / 32.0).q))
                .fold(0.0, f64::max);
            assert!(
                (period - independent).abs() < 1e-4 * independent,
                "{name} {what}: period {period} s, independently {independent} s"
            );
            // acceleration steps: the time-optimal profile jumps by its full range, the smooth
            // one ramps over a window at least the period long
            let dt = 1e-4;
            let (jump_opt, jump_smooth) = (
                largest_acceleration_step(&opt.profile, dt),
                largest_acceleration_step(&smooth.profile, dt),
            );
            let range = |p: &Profile| {
                let n = (p.duration() / dt) as usize;
                let a: Vec<f64> = (0..=n).map(|k| p.eval(k as f64 * dt).2).collect();
                a.iter().fold(0.0f64, |m, v| m.max(*v)) - a.iter().fold(0.0f64, |m, v| m.min(*v))
            };
            // the jerk is at most the base's acceleration range over the shortest piece's window
            let window = path
                .pieces()
                .iter()
                .map(|p| body_natural_period(&body, p).unwrap())
                .fold(f64::INFINITY, f64::min);
            assert!(
                jump_smooth <= 1.01 * range(&opt.profile) * dt / window,
                "{name} {what}: the smooth acceleration steps {jump_smooth} m/s^2 in {dt} s"
            );
            println!(
                "{name} {what}: time-optimal {:.4} s, smooth {:.4} s (window {:.4} s = period, scale {:.4}), quintic {:.4} s; \
                 largest acceleration step in {dt} s: time-optimal {jump_opt:.3}, smooth {jump_smooth:.4} m/s^2; dense tensions {:.2?}..{:.2?} N",
                opt.duration_s,
                smooth.duration_s,
                period,
                smooth.time_scale,
                quin.duration_s,
                smooth.verification.tension_min_n,
                smooth.verification.tension_max_n,
            );
            // the average adds one window (at most the whole path's period) to each piece's
            // time-optimal duration, then the time scale
            let pieces = path.pieces().len() as f64;
            let longest = smooth.time_scale * (opt.duration_s + pieces * period);
            assert!(
                smooth.duration_s > opt.duration_s && smooth.duration_s <= longest * (1.0 + 1e-9),
                "{name} {what}: smooth {} s, time-optimal {} s, window {period} s, scale {}",
                smooth.duration_s,
                opt.duration_s,
                smooth.time_scale
            );
            if pieces == 1.0 {
                assert!((smooth.duration_s - longest).abs() < 1e-9 * longest);
            }
            // faster than the quintic when the motion lasts five periods or more
            if opt.duration_s >= 5.0 * period {
                compared += 1;
                assert!(
                    smooth.duration_s < quin.duration_s,
                    "{name} {what}: smooth {} s, quintic {} s",
                    smooth.duration_s,
                    quin.duration_s
                );
            }
        }
    }
    assert!(
        compared >= 4,
        "{compared} plans long enough to compare with the quintic"
    );
}

//! Every timing on every robot file of `assets/robots/` (the feature matrix of the planner): a
//! short line through the middle of each robot's static workspace is planned with the quintic,
//! time-optimal, smooth and rate-limited timings, and each plan's tensions are recomputed at
//! off-grid times by a route independent of the planner's rows and of its verification: the
//! robot crate's eq. 3-4 (`Robot::tensions`, Jacobian form) for robots whose cables span exactly
//! the payload's freedom, and the exact QP distribution of the required wrench
//! (`Robot::distribute_exact`) for redundant ones, which must exist at every sample. A rigid-body
//! robot file is planned with the body planner (`plan_body`: every body timing on a line at
//! orientation 0, verified, the time-optimal never slower than the quintic).

use std::path::Path as FsPath;
use taut_planner::prelude::*;
use taut_planner::settings::TensionRateLimit;
use taut_robot::sew::{sew_map, SewClass};
use taut_robot::Robot;

/// Every robot file of `assets/robots/` (point payloads and rigid bodies).
fn all_robots() -> Vec<(String, Robot)> {
    let dir = FsPath::new(env!("CARGO_MANIFEST_DIR")).join("../assets/robots");
    let mut files: Vec<_> = std::fs::read_dir(&dir)
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|e| e == "toml"))
        .collect();
    files.sort();
    assert!(files.len() >= 10, "{files:?}");
    files
        .into_iter()
        .map(|p| {
            let name = p.file_stem().unwrap().to_string_lossy().to_string();
            (name, Robot::load(&p).unwrap())
        })
        .collect()
}

/// The point-payload robot files (the point planner's; the free point, on a passive `[arm]`, not
/// on a `[chain]`).
fn robots() -> Vec<(String, Robot)> {
    all_robots()
        .into_iter()
        .filter(|(_, r)| r.body().is_none() && r.params.chain.is_none())
        .collect()
}

/// A short line at orientation 0 inside a rigid body's static workspace: from the feasible cell
/// nearest the centre of the feasible ones, 0.08 m in the first of eight directions whose end
/// and midpoint rest feasibly too.
fn body_line(r: &Robot) -> PathSpec {
    let b = r.body().unwrap();
    let map = taut_robot::body::body_sew_map(r, 0.0, 40, 40).unwrap();
    let ok = |x: f64, y: f64| b.classify_at_rest(nalgebra::Vector3::new(x, y, 0.0)).0 == SewClass::Feasible;
    let feasible: Vec<_> = map
        .points
        .iter()
        .filter(|p| p.class == SewClass::Feasible)
        .collect();
    assert!(feasible.len() > 20, "{}", r.params.name);
    let n = feasible.len() as f64;
    let (cx, cy) = feasible
        .iter()
        .fold((0.0, 0.0), |(x, y), p| (x + p.x_m / n, y + p.y_m / n));
    let d = |p: &&&taut_robot::sew::SewPoint| (p.x_m - cx).powi(2) + (p.y_m - cy).powi(2);
    let start = feasible.iter().min_by(|a, b| d(a).total_cmp(&d(b))).unwrap();
    for k in 0..8 {
        let a = k as f64 * std::f64::consts::FRAC_PI_4 + 0.3;
        let (ex, ey) = (start.x_m + 0.08 * a.cos(), start.y_m + 0.08 * a.sin());
        if ok(ex, ey) && ok(0.5 * (start.x_m + ex), 0.5 * (start.y_m + ey)) {
            return PathSpec::Line(Line {
                start_m: [start.x_m, start.y_m],
                end_m: [ex, ey],
            });
        }
    }
    panic!("{}: no short line inside the static workspace", r.params.name);
}

#[test]
fn every_body_timing_plans_every_rigid_body_robot() {
    use taut_planner::body_plan::{gyration_radius_m, plan_body, BodyLimits, BodyTiming};
    use taut_planner::pose_path::{Orientation, PosePath};
    let bodies: Vec<_> = all_robots()
        .into_iter()
        .filter(|(_, r)| r.body().is_some())
        .collect();
    assert!(bodies.len() >= 3, "{} rigid-body robot files", bodies.len());
    for (name, r) in bodies {
        let rho = gyration_radius_m(&r.body().unwrap());
        let path = PosePath::new(&body_line(&r), &Orientation::Constant { phi_rad: 0.0 }, rho).unwrap();
        let limits = BodyLimits {
            speed_limit: Some(0.5),
            acceleration_limit: None,
            grid_points: 200,
        };
        let mut tf = Vec::new();
        for timing in [BodyTiming::Quintic, BodyTiming::TimeOptimal] {
            let p =
                plan_body(&r, &path, timing, &limits, 4).unwrap_or_else(|e| panic!("{name} {timing:?}: {e}"));
            let v = &p.verification;
            assert!(v.ok && v.worst_violation_n == 0.0, "{name} {timing:?}: {v:?}");
            assert_eq!(v.tension_min_n.len(), r.cable_count(), "{name}");
            assert!(
                v.tension_min_n.iter().all(|t| *t >= v.bound_min_n - 1e-6),
                "{name}"
            );
            assert!(
                v.tension_max_n.iter().all(|t| *t <= v.bound_max_n + 1e-6),
                "{name}"
            );
            assert!(p.duration_s > 0.0 && p.duration_s.is_finite(), "{name}");
            tf.push(p.duration_s);
        }
        assert!(
            tf[1] <= tf[0] * (1.0 + 1e-6),
            "{name}: time-optimal {} s, quintic {} s",
            tf[1],
            tf[0]
        );
    }
}

/// The point planner's entry point refuses a rigid body (it would time the body's origin as a
/// point and drop its orientation and moments) and names the body's planner.
#[test]
fn the_point_planner_refuses_every_rigid_body_robot() {
    for (name, r) in all_robots().into_iter().filter(|(_, r)| r.body().is_some()) {
        for timing in [TimingMethod::Quintic, TimingMethod::TimeOptimal] {
            let req = PlanRequest {
                path: body_line(&r),
                speed_limit: SpeedLimit::Value(0.5),
                bounds: r.params.limits,
                settings: PlannerSettings {
                    timing,
                    grid_points: 50,
                    ..Default::default()
                },
            };
            let e = plan(&r, &req).expect_err(&name).to_string();
            assert!(
                e.contains("body_plan::plan_body") && e.contains("rigid body"),
                "{name}: {e}"
            );
        }
    }
}

/// A short line inside the static workspace: from the feasible grid cell nearest to the centroid
/// of the feasible cells, 0.08 m in the first of eight directions whose end and midpoint are
/// feasible too.
fn line_for(r: &Robot) -> PathSpec {
    let map = sew_map(r, 40, 40);
    let feasible: Vec<_> = map
        .points
        .iter()
        .filter(|p| p.class == SewClass::Feasible)
        .collect();
    assert!(feasible.len() > 20, "{}", r.params.name);
    let (cx, cy) = feasible
        .iter()
        .fold((0.0, 0.0), |(x, y), p| (x + p.x_m, y + p.y_m));
    let (cx, cy) = (cx / feasible.len() as f64, cy / feasible.len() as f64);
    let start = feasible
        .iter()
        .min_by(|a, b| {
            let da = (a.x_m - cx).powi(2) + (a.y_m - cy).powi(2);
            let db = (b.x_m - cx).powi(2) + (b.y_m - cy).powi(2);
            da.total_cmp(&db)
        })
        .unwrap();
    let ok =
        |x: f64, y: f64| taut_robot::sew::classify(r, nalgebra::Vector2::new(x, y)).0 == SewClass::Feasible;
    for k in 0..8 {
        let a = k as f64 * std::f64::consts::FRAC_PI_4 + 0.3;
        let (ex, ey) = (start.x_m + 0.08 * a.cos(), start.y_m + 0.08 * a.sin());
        let (mx, my) = (0.5 * (start.x_m + ex), 0.5 * (start.y_m + ey));
        if ok(ex, ey) && ok(mx, my) {
            return PathSpec::Line(Line {
                start_m: [start.x_m, start.y_m],
                end_m: [ex, ey],
            });
        }
    }
    panic!("{}: no short line inside the static workspace", r.params.name);
}

fn request(r: &Robot, timing: TimingMethod) -> PlanRequest {
    let mut settings = PlannerSettings {
        timing,
        grid_points: 200,
        ..Default::default()
    };
    if timing == TimingMethod::RateLimited {
        settings.tension_rate_max_n_per_s = Some(TensionRateLimit::Value(2000.0));
        settings.rate_grid_points = Some(60);
    }
    PlanRequest {
        path: line_for(r),
        speed_limit: SpeedLimit::Value(0.5),
        bounds: r.params.limits,
        settings,
    }
}

/// The tensions at `t` by the independent route of the module doc; `None` for a redundant robot
/// where no tensions within the bounds exist.
fn tensions(r: &Robot, p: &Plan, t: f64) -> Option<Vec<f64>> {
    let s = p.sample(t);
    let terms = r.dynamics(s.x).unwrap();
    if !terms.redundant {
        return Some(terms.tensions(s.xd, s.xdd).iter().copied().collect());
    }
    let w = terms.required_wrench(s.xd, s.xdd);
    r.distribute_exact_within(s.x, w, p.request.bounds.min_n(), p.request.bounds.max_n())
        .ok()
        .map(|t| t.iter().copied().collect())
}

#[test]
fn every_timing_plans_every_robot_within_its_bounds() {
    for (name, r) in robots() {
        for timing in [
            TimingMethod::Quintic,
            TimingMethod::TimeOptimal,
            TimingMethod::Smooth,
            TimingMethod::RateLimited,
        ] {
            let req = request(&r, timing);
            let p = plan(&r, &req).unwrap_or_else(|e| panic!("{name} {timing}: {e}"));
            assert!(p.verification.ok, "{name} {timing}");
            assert_eq!(p.verification.tension_min_n.len(), r.cable_count(), "{name}");
            assert!(p.tf_s > 0.0 && p.tf_s.is_finite());
            let b = p.request.bounds;
            let tol = 1e-6 * b.max_n();
            for k in 0..997 {
                let t = p.tf_s * ((k as f64 * 0.618_033_988_749_895 + 0.1) % 1.0);
                let tau = tensions(&r, &p, t)
                    .unwrap_or_else(|| panic!("{name} {timing}: no tensions within the bounds at t = {t}"));
                for (i, v) in tau.iter().enumerate() {
                    assert!(
                        *v >= b.min_n() - tol && *v <= b.max_n() + tol,
                        "{name} {timing}: cable {} at {v} N at t = {t} outside [{}, {}]",
                        i + 1,
                        b.min_n(),
                        b.max_n()
                    );
                }
            }
        }
    }
}

#[test]
fn the_time_optimal_timing_is_never_slower_than_the_quintic() {
    for (name, r) in robots() {
        let q = plan(&r, &request(&r, TimingMethod::Quintic)).unwrap();
        let o = plan(&r, &request(&r, TimingMethod::TimeOptimal)).unwrap();
        assert!(
            o.tf_s <= q.tf_s * (1.0 + 1e-6),
            "{name}: {} vs {}",
            o.tf_s,
            q.tf_s
        );
    }
}

/// The suspended two-cable robot swinging out beyond its right exit: right of x = 0.5 m the
/// payload is outside the static workspace (both cables pull to the left), but moving round the
/// arc about (0.25, -0.2) m it accelerates to the left, which the cables can give at speed. The
/// time-optimal and rate-limited timings find such motions; an independent tension solve
/// (Cramer's rule on the cable directions with `w = M (xdd - g)`) confirms every sample; the
/// quintic (eq. 9-10) refuses the path and says why.
#[test]
fn a_swing_beyond_the_static_workspace_is_timed_and_holds() {
    let r = robots()
        .into_iter()
        .find(|(n, _)| n == "point_mass_2cable")
        .unwrap()
        .1;
    let arc = PathSpec::Arc(Arc {
        center_m: [0.25, -0.2],
        radius_m: 0.32,
        start_angle_rad: 200f64.to_radians(),
        sweep_rad: 250f64.to_radians(),
    });
    let out = nalgebra::Vector2::new(0.57, -0.2);
    assert_eq!(taut_robot::sew::classify(&r, out).0, SewClass::Slack);
    let mut req = PlanRequest {
        path: arc,
        speed_limit: SpeedLimit::Value(12.0),
        bounds: r.params.limits,
        settings: PlannerSettings {
            timing: TimingMethod::TimeOptimal,
            ..Default::default()
        },
    };
    for timing in [TimingMethod::TimeOptimal, TimingMethod::RateLimited] {
        req.settings.timing = timing;
        let p = plan(&r, &req).unwrap();
        assert!(p.verification.ok);
        let (mass, g) = (r.params.payload.mass_kg, r.gravity());
        let mut outside = 0usize;
        for k in 0..20_011 {
            let t = p.tf_s * k as f64 / 20_010.0;
            let s = p.sample(t);
            let w = mass * (s.xdd - g);
            let (u1, u2) = (
                (r.exit_point(0) - s.x).normalize(),
                (r.exit_point(1) - s.x).normalize(),
            );
            let det = u1.x * u2.y - u1.y * u2.x;
            let t1 = (w.x * u2.y - w.y * u2.x) / det;
            let t2 = (u1.x * w.y - u1.y * w.x) / det;
            let tol = 1e-6 * r.params.limits.max_n();
            assert!(t1 >= -tol && t2 >= -tol, "t = {t}: {t1} {t2} N");
            assert!(t1 <= r.params.limits.max_n() + tol && t2 <= r.params.limits.max_n() + tol);
            if taut_robot::sew::classify(&r, s.x).0 != SewClass::Feasible {
                outside += 1;
            }
        }
        // a good part of the motion is outside the static workspace
        assert!(outside > 1000, "{timing}: {outside} samples outside");
    }
    req.settings.timing = TimingMethod::Quintic;
    let e = plan(&r, &req).unwrap_err().to_string();
    assert!(
        e.contains("outside the static equilibrium workspace") && e.contains("time-optimal"),
        "{e}"
    );
}

//! Property tests: random segments inside the workspace either plan, with tensions that an
//! independent evaluation finds inside the bounds, or fail with an error that says why.

mod common;
use common::*;
use proptest::prelude::*;
use taut_planner::prelude::*;

proptest! {
    #![proptest_config(ProptestConfig::with_cases(48))]
    #[test]
    fn random_segments_plan_within_bounds(x0 in -0.25f64..0.3, y0 in -0.5f64..0.0,
                                          x1 in -0.25f64..0.3, y1 in -0.5f64..0.0,
                                          v in 0.2f64..2.5, arc in proptest::bool::ANY) {
        let r = robot();
        let path = if arc {
            let c = [0.5 * (x0 + x1), 0.5 * (y0 + y1)];
            PathSpec::Arc(Arc { center_m: c, radius_m: 0.02 + 0.1 * (x1 - x0).abs(), start_angle_rad: y0 * 10.0, sweep_rad: (y1 - y0) * 10.0 })
        } else {
            PathSpec::Line(Line { start_m: [x0, y0], end_m: [x1, y1] })
        };
        prop_assume!(path.length() > 1e-3);
        let req = PlanRequest { path, speed_limit: SpeedLimit::Value(v), bounds: bounds(), settings: PlannerSettings { grid_points: 200, ..Default::default() } };
        match plan(&r, &req) {
            Ok(p) => {
                prop_assert!(p.verification.ok);
                for k in 0..997 {
                    let t = p.tf_s * k as f64 / 996.0;
                    let s = p.sample(t);
                    let tau = r.tensions(s.x, s.xd, s.xdd).unwrap();
                    // the sufficient condition holds between grid points only up to the grid's resolution
                    prop_assert!(tau[0] >= -0.5 && tau[1] >= -0.5 && tau[0] <= 200.5 && tau[1] <= 200.5, "tau {} at t {}", tau, t);
                }
            }
            Err(e) => {
                let msg = e.to_string();
                prop_assert!(msg.contains("l =") || msg.contains("limit"), "{}", msg);
            }
        }
    }
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(200))]
    /// Random segments, arcs and splines with the time-optimal and smooth timings: a plan keeps
    /// the tensions (by `Robot::tensions`, off the verification's samples) and the motor torques in
    /// bounds, the time-optimal one is no slower than the quintic where both exist (the smooth one
    /// can be, on short moves: its ramps last a cable period), and a failure says where.
    #[test]
    fn random_paths_time_optimal_and_smooth(x0 in -0.25f64..0.3, y0 in -0.5f64..0.0,
                                            x1 in -0.25f64..0.3, y1 in -0.5f64..0.0,
                                            v in 0.2f64..2.5, kind in 0usize..3, smooth in proptest::bool::ANY) {
        let r = robot();
        let path = match kind {
            0 => PathSpec::Line(Line { start_m: [x0, y0], end_m: [x1, y1] }),
            1 => PathSpec::Arc(Arc { center_m: [0.5 * (x0 + x1), 0.5 * (y0 + y1)], radius_m: 0.02 + 0.1 * (x1 - x0).abs(), start_angle_rad: y0 * 10.0, sweep_rad: (y1 - y0) * 10.0 }),
            _ => match Spline::new(vec![[x0, y0], [0.5 * (x0 + x1) + 0.05, 0.5 * (y0 + y1)], [x1, y1]]) {
                Ok(s) => PathSpec::Spline(s),
                Err(_) => return Ok(()),
            },
        };
        prop_assume!(path.length() > 1e-3);
        let timing = if smooth { TimingMethod::Smooth } else { TimingMethod::TimeOptimal };
        let req = PlanRequest { path, speed_limit: SpeedLimit::Value(v), bounds: bounds(), settings: PlannerSettings { grid_points: 200, timing, ..Default::default() } };
        match plan(&r, &req) {
            Ok(p) => {
                prop_assert!(p.verification.ok);
                for k in 0..997 {
                    let t = p.tf_s * ((k as f64 * 0.618_033_988_749_895) % 1.0);
                    let s = p.sample(t);
                    let tau = r.tensions(s.x, s.xd, s.xdd).unwrap();
                    prop_assert!(tau.min() >= -1e-9 && tau.max() <= 200.0 + 1e-9, "tau {} at t {}", tau, t);
                }
                for i in 0..2 {
                    prop_assert!(p.verification.torque_max_abs_nm[i] <= 10.0 * (1.0 + 1e-9));
                }
                let mut q = req.clone();
                q.settings.timing = TimingMethod::Quintic;
                if let (false, Ok(q)) = (smooth, plan(&r, &q)) {
                    prop_assert!(p.tf_s <= q.tf_s * (1.0 + 1e-9), "{} vs quintic {}", p.tf_s, q.tf_s);
                }
            }
            Err(e) => {
                let msg = e.to_string();
                prop_assert!(msg.contains("l =") || msg.contains("limit"), "{}", msg);
            }
        }
    }
}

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
                    prop_assert!(tau.x >= -0.5 && tau.y >= -0.5 && tau.x <= 200.5 && tau.y <= 200.5, "tau {} at t {}", tau, t);
                }
            }
            Err(e) => {
                let msg = e.to_string();
                prop_assert!(msg.contains("l =") || msg.contains("limit"), "{}", msg);
            }
        }
    }
}

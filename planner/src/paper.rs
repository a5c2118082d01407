//! The paper's two reference plan requests (docs/model.md section 6), in one place for tests,
//! benchmarks and examples.
//!
//! Both use tension bounds `[0, 200]` N and [`PlannerSettings::default()`]; change `.settings`
//! on the returned request for another timing, grid or time scale.

use crate::path::{Arc, Line};
use crate::path_spec::PathSpec;
use crate::settings::{PlanRequest, PlannerSettings, SpeedLimit};
use taut_robot::TensionBounds;

/// The tension bounds of both reference trajectories, N.
fn paper_bounds() -> TensionBounds {
    TensionBounds::new(0.0, 200.0).expect("[0, 200] N are valid tension bounds")
}

/// T1 (docs/model.md section 6): the straight line from (0, -0.554) m to (0.3, 0.046) m, speed limit
/// 1.5 m/s, tensions in `[0, 200]` N, default planner settings.
pub fn t1_request() -> PlanRequest {
    PlanRequest {
        path: PathSpec::Line(Line {
            start_m: [0.0, -0.554],
            end_m: [0.3, 0.046],
        }),
        speed_limit: SpeedLimit::Value(1.5),
        bounds: paper_bounds(),
        settings: PlannerSettings::default(),
    }
}

/// T2 (docs/model.md section 6): the full circle with centre (0.1, -0.1) m and radius 0.1 m, from
/// angle 0 (sweep 2 pi), speed limit 4 rad/s, tensions in `[0, 200]` N, default planner settings.
///
/// The paper prints T2's start as (0.25, -0.1), which is not on that circle; the circle's point
/// at angle 0, (0.2, -0.1), is used.
pub fn t2_request() -> PlanRequest {
    PlanRequest {
        path: PathSpec::Arc(Arc {
            center_m: [0.1, -0.1],
            radius_m: 0.1,
            start_angle_rad: 0.0,
            sweep_rad: std::f64::consts::TAU,
        }),
        speed_limit: SpeedLimit::Value(4.0),
        bounds: paper_bounds(),
        settings: PlannerSettings::default(),
    }
}

//! What the controller tracks: a timed trajectory of the TCP.

use nalgebra::Vector2;
use taut_planner::Plan;

/// One reference sample: position, velocity and acceleration of the TCP.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct ReferenceSample {
    pub x_m: Vector2<f64>,
    pub xd_mps: Vector2<f64>,
    pub xdd_mps2: Vector2<f64>,
}

/// A timed TCP trajectory, at rest at its start point before `t = 0` and at its end point after
/// `duration_s`.
pub trait Reference {
    /// Duration of the motion, s.
    fn duration_s(&self) -> f64;
    /// The start point (the run starts there in static equilibrium), m.
    fn start(&self) -> Vector2<f64>;
    /// Position, velocity, acceleration at `time_s`.
    fn sample(&self, time_s: f64) -> ReferenceSample;
}

/// Note that `plan.sample(t)` on a `Plan` value calls the planner's inherent method (a
/// `TrajectoryPoint`); this impl is reached through `&dyn Reference` or `Reference::sample(&plan, t)`.
impl Reference for Plan {
    fn duration_s(&self) -> f64 {
        self.tf_s
    }
    fn start(&self) -> Vector2<f64> {
        Plan::sample(self, 0.0).x
    }
    fn sample(&self, time_s: f64) -> ReferenceSample {
        // the plan is at rest before 0 and after tf
        let p = Plan::sample(self, time_s);
        ReferenceSample {
            x_m: p.x,
            xd_mps: p.xd,
            xdd_mps2: p.xdd,
        }
    }
}

/// Stay at `x_m` (an idle run: its duration is zero, the run lasts `settle_s`).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Hold {
    pub x_m: Vector2<f64>,
}

impl Reference for Hold {
    fn duration_s(&self) -> f64 {
        0.0
    }
    fn start(&self) -> Vector2<f64> {
        self.x_m
    }
    fn sample(&self, _time_s: f64) -> ReferenceSample {
        ReferenceSample {
            x_m: self.x_m,
            ..Default::default()
        }
    }
}

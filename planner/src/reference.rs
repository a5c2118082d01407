//! A plan is what the simulator's controller tracks: [`taut_robot::Reference`] for [`Plan`].

use crate::plan::Plan;
use nalgebra::Vector2;
use taut_robot::{Reference, ReferenceSample};

impl Reference for Plan {
    fn duration_s(&self) -> f64 {
        self.tf_s
    }
    fn start_m(&self) -> Vector2<f64> {
        self.sample(0.0).x
    }
    /// The plan is at rest before 0 and after `tf`, like [`Plan::sample`].
    fn reference_at(&self, time_s: f64) -> ReferenceSample {
        let p = self.sample(time_s);
        ReferenceSample {
            x_m: p.x,
            xd_mps: p.xd,
            xdd_mps2: p.xdd,
            ..Default::default()
        }
    }
}

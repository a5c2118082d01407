//! What a controller tracks: a timed trajectory of the TCP (with the orientation of a rigid-body
//! payload). The planner implements it for its plans; the simulator runs any implementation, so
//! the physics crate does not need the planner.

use nalgebra::{Vector2, Vector3};

/// One reference sample: position, velocity and acceleration of the TCP (a rigid body's origin),
/// and the body's orientation with its rates (zero for a point payload).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct ReferenceSample {
    pub x_m: Vector2<f64>,
    pub xd_mps: Vector2<f64>,
    pub xdd_mps2: Vector2<f64>,
    /// `phi`, rad (0 for a point payload).
    pub phi_rad: f64,
    /// `phid`, rad/s.
    pub phid_radps: f64,
    /// `phidd`, rad/s^2.
    pub phidd_radps2: f64,
}

impl ReferenceSample {
    /// The pose `(x, y, phi)`, its rate and its acceleration.
    pub fn pose(&self) -> [Vector3<f64>; 3] {
        [
            Vector3::new(self.x_m.x, self.x_m.y, self.phi_rad),
            Vector3::new(self.xd_mps.x, self.xd_mps.y, self.phid_radps),
            Vector3::new(self.xdd_mps2.x, self.xdd_mps2.y, self.phidd_radps2),
        ]
    }
}

/// A timed TCP trajectory, at rest at its start point before `t = 0` and at its end point after
/// `duration_s`.
pub trait Reference {
    /// Duration of the motion, s.
    fn duration_s(&self) -> f64;
    /// The start point (a run starts there in static equilibrium), m.
    fn start_m(&self) -> Vector2<f64>;
    /// Position, velocity and acceleration at `time_s`.
    fn reference_at(&self, time_s: f64) -> ReferenceSample;
}

/// Stay at `x_m` (an idle run: its duration is zero).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Hold {
    pub x_m: Vector2<f64>,
}

impl Reference for Hold {
    fn duration_s(&self) -> f64 {
        0.0
    }
    fn start_m(&self) -> Vector2<f64> {
        self.x_m
    }
    fn reference_at(&self, _time_s: f64) -> ReferenceSample {
        ReferenceSample {
            x_m: self.x_m,
            ..Default::default()
        }
    }
}

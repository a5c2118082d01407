//! The static equilibrium workspace (SEW): the points of the base polygon where the arm is
//! regular and both static tensions `d = -S^-1 (p_S + p_E)` are positive.

use crate::model::Robot;
use nalgebra::Vector2;
use serde::Serialize;

/// What one grid point of the base polygon is.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum SewClass {
    /// Both static tensions in `(0, tension_max]`.
    Feasible,
    /// Some static tension is `<= 0`: gravity alone cannot keep that cable taut.
    Slack,
    /// Some static tension exceeds `tension_max`.
    Overload,
    /// The arm cannot reach the point.
    Unreachable,
    /// The arm is singular there (or both cables are parallel).
    Singular,
}

/// One grid point.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct SewPoint {
    pub x_m: f64,
    pub y_m: f64,
    pub class: SewClass,
    /// Static tensions, N (NaN where the model is undefined).
    pub tension_n: [f64; 2],
}

/// The map over an `nx` x `ny` grid of the base polygon (points at cell centres).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct SewMap {
    pub nx: usize,
    pub ny: usize,
    /// Row-major from the bottom-left corner: index `iy * nx + ix`.
    pub points: Vec<SewPoint>,
}

impl SewMap {
    /// Fraction of the grid (hence of the polygon's area) in the SEW: both static tensions > 0
    /// (docs/model.md section 2.4), whatever their size.
    pub fn fraction(&self) -> f64 {
        (self.count(SewClass::Feasible) + self.count(SewClass::Overload)) as f64 / self.points.len() as f64
    }

    /// Fraction where both static tensions are in `(0, tension_max]`.
    pub fn fraction_within_limits(&self) -> f64 {
        self.count(SewClass::Feasible) as f64 / self.points.len() as f64
    }

    /// Number of points in a class.
    pub fn count(&self, class: SewClass) -> usize {
        self.points.iter().filter(|p| p.class == class).count()
    }
}

/// Classify one point.
pub fn classify(robot: &Robot, x: Vector2<f64>) -> (SewClass, [f64; 2]) {
    use crate::error::RobotError as E;
    match robot.dynamics(x) {
        Ok(t) => {
            let d = [t.d.x, t.d.y];
            let class = if d.iter().any(|&v| v <= 0.0) {
                SewClass::Slack
            } else if d.iter().any(|&v| v > robot.params.limits.max_n()) {
                SewClass::Overload
            } else {
                SewClass::Feasible
            };
            (class, d)
        }
        Err(E::Unreachable { .. }) => (SewClass::Unreachable, [f64::NAN; 2]),
        Err(_) => (SewClass::Singular, [f64::NAN; 2]),
    }
}

/// Map the base polygon on an `nx` x `ny` grid of cell centres.
pub fn sew_map(robot: &Robot, nx: usize, ny: usize) -> SewMap {
    let (w, h) = (robot.params.base.width_m, robot.params.base.height_m);
    let mut points = Vec::with_capacity(nx * ny);
    for iy in 0..ny {
        for ix in 0..nx {
            let x = -w / 2.0 + w * (ix as f64 + 0.5) / nx as f64;
            let y = -h / 2.0 + h * (iy as f64 + 0.5) / ny as f64;
            let (class, tension_n) = classify(robot, Vector2::new(x, y));
            points.push(SewPoint {
                x_m: x,
                y_m: y,
                class,
                tension_n,
            });
        }
    }
    SewMap { nx, ny, points }
}

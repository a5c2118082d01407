//! The static equilibrium workspace (SEW): the points of the base polygon where tensions in
//! `[t_min, t_max]` hold the payload at rest, `W(x) T = w_0` (the weight of the payload and of
//! the arm felt at the tip, docs/model.md section 2), for every robot.
//!
//! * Cables spanning exactly the payload's freedom: the static tensions `d = W^-1 w_0` are
//!   unique; a point is [`SewClass::Slack`] if some `d_i <= t_min` (gravity alone cannot keep that
//!   cable taut), [`SewClass::Overload`] if some `d_i > t_max`.
//! * More cables: the exact distribution ([`crate::distribution`]) decides; if no tensions in the
//!   bounds exist but some `T >= t_min` do (no upper bound), only `t_max` is in the way
//!   ([`SewClass::Overload`]); otherwise [`SewClass::Slack`]. `{W T : T >= t_min} = W t_min 1 +
//!   cone(u_1..u_m)`, and in the plane a point of a cone lies in the cone of at most two of its
//!   generators (Caratheodory), so that test is a 2 x 2 solve per pair of cables.

use crate::error::RobotError;
use crate::model::Robot;
use nalgebra::Vector2;
use serde::Serialize;

/// What one grid point of the base polygon is.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum SewClass {
    /// Tensions in `[t_min, t_max]` hold the payload at rest.
    Feasible,
    /// Gravity alone cannot keep every cable at `t_min` or above.
    Slack,
    /// Tensions `>= t_min` hold it, but not below `t_max`.
    Overload,
    /// The arm, or the passive chain, cannot reach the point.
    Unreachable,
    /// The arm is singular there, or the cables do not span the plane; on a passive chain, the
    /// cables cannot determine its motion there (the structure matrix's rank is below the
    /// freedom, [`crate::chain::determinacy`]).
    Singular,
}

/// One grid point.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct SewPoint {
    pub x_m: f64,
    pub y_m: f64,
    pub class: SewClass,
    /// Static tensions, N, one per cable: the unique ones, or the exact distribution's where
    /// feasible and the minimum-norm ones elsewhere (NaN where the model is undefined).
    pub tension_n: Vec<f64>,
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
    /// Fraction of the grid (hence of the polygon's area) held at rest by tensions `>= t_min`,
    /// whatever their size (feasible or overload).
    pub fn fraction(&self) -> f64 {
        (self.count(SewClass::Feasible) + self.count(SewClass::Overload)) as f64
            / self.points.len().max(1) as f64
    }

    /// Fraction held by tensions in `[t_min, t_max]`.
    pub fn fraction_within_limits(&self) -> f64 {
        self.count(SewClass::Feasible) as f64 / self.points.len().max(1) as f64
    }

    /// Number of points in a class.
    pub fn count(&self, class: SewClass) -> usize {
        self.points.iter().filter(|p| p.class == class).count()
    }
}

/// The class of unique static tensions `d` (as many cables as degrees of freedom): slack if some
/// `d_i <= lo` (gravity alone cannot keep that cable at the floor), overload if some `d_i > hi`.
pub fn unique_class(d: &[f64], lo: f64, hi: f64) -> SewClass {
    if d.iter().any(|&v| v <= lo) {
        SewClass::Slack
    } else if d.iter().any(|&v| v > hi) {
        SewClass::Overload
    } else {
        SewClass::Feasible
    }
}

/// Classify one point for the payload at rest; the static tensions with it.
pub fn classify(robot: &Robot, x: Vector2<f64>) -> (SewClass, Vec<f64>) {
    let m = robot.cable_count();
    let terms = match robot.dynamics(x) {
        Ok(t) => t,
        Err(RobotError::Unreachable { .. }) => return (SewClass::Unreachable, vec![f64::NAN; m]),
        Err(_) => return (SewClass::Singular, vec![f64::NAN; m]),
    };
    let b = robot.params.limits;
    if !terms.redundant {
        let d: Vec<f64> = terms.d.iter().copied().collect();
        return (unique_class(&d, b.min_n(), b.max_n()), d);
    }
    match robot.distribute_exact(x, terms.weight) {
        Ok(t) => (SewClass::Feasible, t.iter().copied().collect()),
        Err(_) => {
            let class = if robot.wrench_feasible_above(x, terms.weight, b.min_n()) {
                SewClass::Overload
            } else {
                SewClass::Slack
            };
            (class, terms.d.iter().copied().collect())
        }
    }
}

impl Robot {
    /// Can tensions `T_i >= lo` (no upper bound) give the wrench `w` at `x`? `w - lo sum u_i` in
    /// the cone of the `u_i`, tested on every single cable and every pair (Caratheodory in 2-D).
    pub fn wrench_feasible_above(&self, x: Vector2<f64>, w: Vector2<f64>, lo: f64) -> bool {
        let u = self.unit_vectors(x);
        let rest = u.iter().fold(w, |acc, ui| acc - lo * ui);
        let tol = 1e-9 * rest.norm().max(1.0);
        if rest.norm() <= tol {
            return true;
        }
        for (i, ui) in u.iter().enumerate() {
            // along u_i alone
            if (ui.x * rest.y - ui.y * rest.x).abs() <= tol && ui.dot(&rest) >= 0.0 {
                return true;
            }
            for uj in &u[i + 1..] {
                let det = ui.x * uj.y - ui.y * uj.x;
                if det.abs() < 1e-12 {
                    continue;
                }
                let a = (rest.x * uj.y - rest.y * uj.x) / det;
                let b = (ui.x * rest.y - ui.y * rest.x) / det;
                if a >= -tol && b >= -tol {
                    return true;
                }
            }
        }
        false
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

//! The wrench-feasible static workspace of a point-mass payload: the points of the base rectangle
//! where tensions in `[t_min, t_max]` hold the payload at rest, `W(x) T = -m g` (for `m = 2` the
//! static equilibrium workspace of [`crate::sew`], with its classes).
//!
//! A point outside is classed by what fails: if some tensions `T >= t_min` (no upper bound) hold
//! it, only `t_max` is in the way ([`SewClass::Overload`]); otherwise gravity cannot keep the
//! cables at `t_min` ([`SewClass::Slack`]). `{W T : T >= t_min} = W t_min 1 + cone(u_1..u_m)`, and
//! in the plane a point of a cone lies in the cone of at most two of its generators
//! (Caratheodory), so the test is a 2 x 2 solve per pair of cables.

use super::model::PlanarRobot;
use crate::sew::SewClass;
use nalgebra::Vector2;
use serde::Serialize;

/// One grid point of the planar workspace map.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct PlanarWorkspacePoint {
    pub x_m: f64,
    pub y_m: f64,
    /// `Feasible`, `Slack`, `Overload` or `Singular` (cables not spanning the plane).
    pub class: SewClass,
    /// The static tensions of the exact distribution where feasible, N (empty elsewhere).
    pub tension_n: Vec<f64>,
}

/// The map over an `nx` x `ny` grid of the base rectangle (cell centres, row-major from the
/// bottom-left corner: index `iy * nx + ix`).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct PlanarWorkspace {
    pub nx: usize,
    pub ny: usize,
    pub points: Vec<PlanarWorkspacePoint>,
}

impl PlanarWorkspace {
    /// Number of points in a class.
    pub fn count(&self, class: SewClass) -> usize {
        self.points.iter().filter(|p| p.class == class).count()
    }

    /// Fraction of the grid (hence of the rectangle's area) that is wrench-feasible at rest.
    pub fn fraction(&self) -> f64 {
        self.count(SewClass::Feasible) as f64 / self.points.len().max(1) as f64
    }

    /// Fraction held by tensions `>= t_min` whatever their size (feasible or overload).
    pub fn fraction_without_max(&self) -> f64 {
        (self.count(SewClass::Feasible) + self.count(SewClass::Overload)) as f64
            / self.points.len().max(1) as f64
    }
}

impl PlanarRobot {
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

    /// Classify one point for the payload at rest.
    pub fn classify_static(&self, x: Vector2<f64>) -> (SewClass, Vec<f64>) {
        if self.is_degenerate(x) {
            return (SewClass::Singular, Vec::new());
        }
        let w = self.required_wrench(Vector2::zeros());
        match self.distribute_exact(x, w) {
            Ok(t) => (SewClass::Feasible, t.iter().copied().collect()),
            Err(_) if self.wrench_feasible_above(x, w, self.params.limits.min_n()) => {
                (SewClass::Overload, Vec::new())
            }
            Err(_) => (SewClass::Slack, Vec::new()),
        }
    }

    /// The wrench-feasible static workspace on an `nx` x `ny` grid of cell centres of the base.
    pub fn static_workspace(&self, nx: usize, ny: usize) -> PlanarWorkspace {
        let (w, h) = (self.params.base.width_m, self.params.base.height_m);
        let mut points = Vec::with_capacity(nx * ny);
        for iy in 0..ny {
            for ix in 0..nx {
                let x = -w / 2.0 + w * (ix as f64 + 0.5) / nx as f64;
                let y = -h / 2.0 + h * (iy as f64 + 0.5) / ny as f64;
                let (class, tension_n) = self.classify_static(Vector2::new(x, y));
                points.push(PlanarWorkspacePoint {
                    x_m: x,
                    y_m: y,
                    class,
                    tension_n,
                });
            }
        }
        PlanarWorkspace { nx, ny, points }
    }
}

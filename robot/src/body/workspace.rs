//! The workspaces of a rigid body over the base polygon (docs/model.md section "Workspaces of a
//! rigid body"): at one orientation `phi`, and over a range of orientations.
//!
//! At rest at `q = (x, y, phi)` the cables must supply `w = -g(q)` (the weight and its moment
//! about the body origin; zero on a horizontal robot, where the cables must then hold each other
//! taut). A pose is
//!
//! * [`SewClass::Feasible`] (the **wrench-feasible** workspace for the weight): tensions in
//!   `[t_min, t_max]` give `w`: the exact distribution of [`Body::distribute`] exists (the unique
//!   `W^-1 w` with every tension above `t_min` and at most `t_max` for three cables, as the point
//!   payload's rule);
//! * [`SewClass::Overload`]: tensions `>= t_min` give it, but not below `t_max`;
//! * [`SewClass::Slack`]: not even unbounded tensions `>= t_min` give it;
//! * [`SewClass::Singular`]: the cables do not span the three degrees of freedom.
//!
//! The **static** workspace is Feasible or Overload (tensions `>= t_min` hold the body). The test
//! for `T >= t_min` alone is `w - t_min sum_i w_i` in the cone of the columns `w_i` of `W`: when
//! `W` spans the space, a point of the cone lies in the cone of three independent columns
//! (Caratheodory), so it is a 3 x 3 solve per triple of cables.
//!
//! The **total-orientation** workspace over orientations `phi_1 .. phi_N` holds the points that are
//! Feasible at every one of them; each point also carries how many were feasible and the longest
//! run of consecutive feasible orientations.

use super::{Body, BodyError};
use crate::distribution::cone::held_above;
use crate::model::Robot;
use crate::sew::{unique_class, SewClass, SewMap, SewPoint};
use nalgebra::{DVector, Vector3};
use serde::Serialize;

impl Body<'_> {
    /// Can tensions `T_i >= lo` (no upper bound) give the wrench `w` at `q`?
    /// ([`crate::distribution::cone::held_above`] on the structure matrix.)
    pub fn wrench_feasible_above(
        &self,
        q: Vector3<f64>,
        w: Vector3<f64>,
        lo: f64,
    ) -> Result<bool, BodyError> {
        let wm = self.spanning_structure_matrix(q)?;
        Ok(held_above(&wm, &DVector::from_column_slice(w.as_slice()), lo))
    }

    /// The class of the pose `q` at rest and its static tensions (the distribution's where
    /// feasible, `W^-1 w` for three cables, NaN elsewhere).
    pub fn classify_at_rest(&self, q: Vector3<f64>) -> (SewClass, Vec<f64>) {
        let m = self.cable_count();
        let nan = vec![f64::NAN; m];
        let w = -self.gravity_wrench(q.z);
        let b = self.robot.limits;
        let (lo, hi) = (b.min_n(), b.max_n());
        let Ok(wm) = self.spanning_structure_matrix(q) else {
            return (SewClass::Singular, nan);
        };
        if m == 3 {
            let Some(d) = wm.lu().solve(&DVector::from_column_slice(w.as_slice())) else {
                return (SewClass::Singular, nan);
            };
            let d: Vec<f64> = d.iter().copied().collect();
            return (unique_class(&d, lo, hi), d);
        }
        match self.distribute(q, w, lo, hi) {
            Ok(t) => (SewClass::Feasible, t.iter().copied().collect()),
            Err(_) => match self.wrench_feasible_above(q, w, lo) {
                Ok(true) => (SewClass::Overload, nan),
                Ok(false) => (SewClass::Slack, nan),
                Err(_) => (SewClass::Singular, nan),
            },
        }
    }
}

/// The cell centres of an `nx` x `ny` grid of the base polygon, row-major from the bottom-left.
pub(crate) fn grid(robot: &Robot, nx: usize, ny: usize) -> impl Iterator<Item = (f64, f64)> + '_ {
    let (w, h) = (robot.params.base.width_m, robot.params.base.height_m);
    (0..ny).flat_map(move |iy| {
        (0..nx).map(move |ix| {
            (
                -w / 2.0 + w * (ix as f64 + 0.5) / nx as f64,
                -h / 2.0 + h * (iy as f64 + 0.5) / ny as f64,
            )
        })
    })
}

/// The body's workspace map at orientation `phi` (rad); `None` for a point payload.
pub fn body_sew_map(robot: &Robot, phi: f64, nx: usize, ny: usize) -> Option<SewMap> {
    let body = robot.body()?;
    let points = grid(robot, nx, ny)
        .map(|(x, y)| {
            let (class, tension_n) = body.classify_at_rest(Vector3::new(x, y, phi));
            SewPoint {
                x_m: x,
                y_m: y,
                class,
                tension_n,
            }
        })
        .collect();
    Some(SewMap { nx, ny, points })
}

/// One grid point of the total-orientation map.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct OrientationPoint {
    pub x_m: f64,
    pub y_m: f64,
    /// Orientations (of the map's list) at which the point is [`SewClass::Feasible`].
    pub feasible: usize,
    /// Orientations at which tensions `>= t_min` hold it (Feasible or Overload).
    pub held: usize,
    /// The longest run of consecutive feasible orientations, `[first, last]` (rad), if any.
    pub range_rad: Option<[f64; 2]>,
}

/// The total-orientation map: each grid point over the orientations `orientations_rad`.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct OrientationMap {
    pub nx: usize,
    pub ny: usize,
    pub orientations_rad: Vec<f64>,
    /// Row-major from the bottom-left corner.
    pub points: Vec<OrientationPoint>,
}

impl OrientationMap {
    fn share(&self, f: impl Fn(&OrientationPoint) -> bool) -> f64 {
        self.points.iter().filter(|p| f(p)).count() as f64 / self.points.len().max(1) as f64
    }
    /// Fraction of the grid feasible at every orientation (the total-orientation workspace).
    pub fn fraction_all(&self) -> f64 {
        let n = self.orientations_rad.len();
        self.share(|p| p.feasible == n)
    }
    /// Fraction feasible at one orientation at least.
    pub fn fraction_some(&self) -> f64 {
        self.share(|p| p.feasible > 0)
    }
    /// Fraction held by tensions `>= t_min` at every orientation (the static total-orientation
    /// workspace).
    pub fn fraction_all_held(&self) -> f64 {
        let n = self.orientations_rad.len();
        self.share(|p| p.held == n)
    }
}

/// `n` orientations evenly from `from` to `to` (both included; `from` alone if `n == 1`).
pub fn orientations(from: f64, to: f64, n: usize) -> Vec<f64> {
    match n {
        0 => Vec::new(),
        1 => vec![from],
        _ => (0..n)
            .map(|k| from + (to - from) * k as f64 / (n - 1) as f64)
            .collect(),
    }
}

/// One grid point `(x, y)` of a total-orientation map over `orientations_rad`, whose class at
/// orientation `phi` is `class(phi)`.
pub(crate) fn orientation_point(
    x: f64,
    y: f64,
    orientations_rad: &[f64],
    class: impl Fn(f64) -> SewClass,
) -> OrientationPoint {
    let (mut feasible, mut held) = (0, 0);
    let (mut best, mut run): (Option<(usize, usize)>, Option<usize>) = (None, None);
    for (k, &phi) in orientations_rad.iter().enumerate() {
        let class = class(phi);
        held += usize::from(matches!(class, SewClass::Feasible | SewClass::Overload));
        if class == SewClass::Feasible {
            feasible += 1;
            let start = *run.get_or_insert(k);
            if best.is_none_or(|(a, b)| k - start > b - a) {
                best = Some((start, k));
            }
        } else {
            run = None;
        }
    }
    OrientationPoint {
        x_m: x,
        y_m: y,
        feasible,
        held,
        range_rad: best.map(|(a, b)| [orientations_rad[a], orientations_rad[b]]),
    }
}

/// The total-orientation map over `orientations_rad`; `None` for a point payload.
pub fn orientation_map(
    robot: &Robot,
    orientations_rad: &[f64],
    nx: usize,
    ny: usize,
) -> Option<OrientationMap> {
    let body = robot.body()?;
    let points = grid(robot, nx, ny)
        .map(|(x, y)| {
            orientation_point(x, y, orientations_rad, |phi| {
                body.classify_at_rest(Vector3::new(x, y, phi)).0
            })
        })
        .collect();
    Some(OrientationMap {
        nx,
        ny,
        orientations_rad: orientations_rad.to_vec(),
        points,
    })
}

//! The static workspace of a payload on a passive chain (docs/model.md section 13.3): over the
//! grid of the base polygon every other kind is mapped on, the payload's position `p` (with the
//! orientation `phi` where the pose needs one) goes through the inverse kinematics on the file's
//! elbow branch (the planner's, [`Chain::ik`]) into the coordinates `q`, and at rest the cables must
//! supply the gravity terms: `W(q) T = g(q)` (`M qdd + h + g = W T` at `qd = qdd = 0`). A point is
//!
//! * [`SewClass::Unreachable`]: the chain cannot put its end there;
//! * [`SewClass::Singular`]: the cables cannot determine the motion at `q` (the rank of `W` is
//!   below the freedom, [`Chain::determinacy`]: parallel cables, a stretched or folded elbow);
//! * with as many cables as the freedom, the unique `T = W^-1 g` decides as for every kind
//!   ([`crate::sew::unique_class`]: [`SewClass::Slack`] if some `T_i <= t_min`,
//!   [`SewClass::Overload`] if some `T_i > t_max`, else [`SewClass::Feasible`]);
//! * with more cables, the exact distribution within `[t_min, t_max]` ([`Chain::tensions_for`],
//!   the body's active sets) makes it [`SewClass::Feasible`]; where none exists, tensions
//!   `>= t_min` alone ([`crate::distribution::cone::held_above`]) make it [`SewClass::Overload`],
//!   else it is [`SewClass::Slack`].
//!
//! A one-link chain's end moves on the circle of its length about the base joint, which passes
//! through no cell centre in general: there a cell is classed at the circle's point nearest its
//! centre where that point lies in the cell (the ring of cells the circle crosses,
//! [`Chain::cell_point`]), and is unreachable elsewhere.
//!
//! The orientation: a point pivoting at the chain's end has none (it spins freely and carries no
//! moment); a body welded to the last of one or two links has the one its joints give it at each
//! position; a body welded to three links, or pivoting, takes it with the position (its own
//! coordinate, or the one fixing the last link), and only then is a total-orientation map defined.

use super::{Chain, ChainError, ChainPayload};
use crate::body::{base_grid, orientation_point, OrientationMap};
use crate::distribution::cone::held_above;
use crate::model::Robot;
use crate::sew::{unique_class, SewClass, SewMap, SewPoint};
use nalgebra::{DVector, Vector2};

/// How a chain's payload orientation enters its pose at rest.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum RestOrientation {
    /// A point pivoting at the chain's end: it has no orientation (free, no moment).
    Free,
    /// A body welded to the last of one or two links: the joints fix its orientation.
    FixedByJoints,
    /// A body welded to three links, or pivoting at the end: the orientation is part of the pose.
    Given,
}

/// The payload at rest at one position.
#[derive(Debug, Clone, PartialEq)]
pub struct ChainRest {
    pub class: SewClass,
    /// The coordinates from the inverse kinematics, rad (NaN where unreachable).
    pub q_rad: Vec<f64>,
    /// The static tensions, N: the unique `W^-1 g` with as many cables as the freedom, the exact
    /// distribution's where feasible with more; NaN elsewhere.
    pub tension_n: Vec<f64>,
}

/// A chain's map at one orientation.
#[derive(Debug, Clone, PartialEq)]
pub struct ChainSewMap {
    /// The classes and static tensions, on the base polygon's grid.
    pub map: SewMap,
    /// Each point's coordinates (as `map.points`), rad; NaN where unreachable.
    pub q_rad: Vec<Vec<f64>>,
    /// The orientation of the map, rad, where the pose takes one ([`RestOrientation::Given`]).
    pub orientation_rad: Option<f64>,
}

impl Chain {
    /// How the payload's orientation enters its pose at rest.
    pub fn rest_orientation(&self) -> RestOrientation {
        match self.params.payload {
            ChainPayload::PivotPoint { .. } => RestOrientation::Free,
            ChainPayload::PivotBody(_) => RestOrientation::Given,
            ChainPayload::Welded { .. } if self.link_count() == 3 => RestOrientation::Given,
            ChainPayload::Welded { .. } => RestOrientation::FixedByJoints,
        }
    }

    /// Why a map of this chain takes no orientation (`None`: it takes one).
    pub fn no_orientation_reason(&self) -> Option<String> {
        let n = self.link_count();
        match self.rest_orientation() {
            RestOrientation::Free => Some(format!(
                "the payload is a point pivoting freely at the end of the chain's {n} link{}: its orientation is free and \
                 carries no moment, so there is no orientation to map it at",
                if n == 1 { "" } else { "s" }
            )),
            RestOrientation::FixedByJoints => Some(format!(
                "the body is welded to the last of the chain's {n} link{}: the joints fix its orientation at every \
                 position (the last link's angle plus welded_angle_rad), so there is no orientation to choose",
                if n == 1 { "" } else { "s" }
            )),
            RestOrientation::Given => None,
        }
    }

    /// The class of the payload at rest at the configuration `q`, and the static tensions, for
    /// tensions bounded by `[lo, hi]`.
    pub fn classify_configuration(&self, q: &DVector<f64>, lo: f64, hi: f64) -> (SewClass, Vec<f64>) {
        let (f, m) = (self.freedom(), self.cable_count());
        let nan = vec![f64::NAN; m];
        if self.determinacy(q).is_err() {
            return (SewClass::Singular, nan);
        }
        let g = self.gravity_terms(q);
        match self.tensions_for(q, &g, lo, hi) {
            Ok(t) if t.iter().any(|v| !v.is_finite()) => (SewClass::Singular, nan),
            Ok(t) if m == f => {
                let d: Vec<f64> = t.iter().copied().collect();
                (unique_class(&d, lo, hi), d)
            }
            Ok(t) => (SewClass::Feasible, t.iter().copied().collect()),
            Err(ChainError::Infeasible { .. }) => {
                if held_above(&self.structure_matrix(q), &g, lo) {
                    (SewClass::Overload, nan)
                } else {
                    (SewClass::Slack, nan)
                }
            }
            Err(_) => (SewClass::Singular, nan),
        }
    }

    /// The payload at rest with its end at `p` (and the body at `phi` where the pose takes an
    /// orientation, [`RestOrientation::Given`]; `None` otherwise).
    pub fn classify_at_rest(&self, p: Vector2<f64>, phi: Option<f64>, lo: f64, hi: f64) -> ChainRest {
        let (f, m) = (self.freedom(), self.cable_count());
        match self.ik(p, phi) {
            Ok(q) => {
                let (class, tension_n) = self.classify_configuration(&q, lo, hi);
                ChainRest {
                    class,
                    q_rad: q.iter().copied().collect(),
                    tension_n,
                }
            }
            Err(e) => ChainRest {
                class: if matches!(e, ChainError::Unreachable { .. }) {
                    SewClass::Unreachable
                } else {
                    SewClass::Singular
                },
                q_rad: vec![f64::NAN; f],
                tension_n: vec![f64::NAN; m],
            },
        }
    }

    /// The point of the cell centred at `(x, y)` with half-sizes `(hx, hy)` at which a map
    /// classes the payload: the centre, or for one link the point of its circle nearest the
    /// centre where that point lies in the cell (else the centre, which it cannot reach).
    pub fn cell_point(&self, x: f64, y: f64, hx: f64, hy: f64) -> Vector2<f64> {
        let c = Vector2::new(x, y);
        if self.link_count() != 1 {
            return c;
        }
        let (o, l) = (self.base_joint(), self.params.links[0].length_m);
        let d = c - o;
        if d.norm() == 0.0 {
            return c;
        }
        let p = o + d * (l / d.norm());
        if (p.x - x).abs() <= hx && (p.y - y).abs() <= hy {
            p
        } else {
            c
        }
    }

    /// `phi` as the pose takes it: required where it is [`RestOrientation::Given`], refused
    /// elsewhere with the reason.
    fn check_orientation(&self, phi: Option<f64>) -> Result<(), ChainError> {
        match (self.no_orientation_reason(), phi) {
            (None, Some(v)) if v.is_finite() => Ok(()),
            (None, _) => Err(ChainError::Pose(
                "this chain's payload pose needs a finite orientation phi (rad)".into(),
            )),
            (Some(why), Some(_)) => Err(ChainError::Pose(why)),
            (Some(_), None) => Ok(()),
        }
    }
}

/// The half-sizes of a cell of the base polygon's `nx` x `ny` grid, m.
fn half_cell(robot: &Robot, nx: usize, ny: usize) -> (f64, f64) {
    let b = &robot.params.base;
    (0.5 * b.width_m / nx as f64, 0.5 * b.height_m / ny as f64)
}

/// The chain's map on an `nx` x `ny` grid of the base polygon at orientation `phi` (`Some` exactly
/// where the pose takes one, [`Chain::rest_orientation`]), with the robot's tension bounds; `None`
/// for a robot without a chain.
pub fn chain_sew_map(
    robot: &Robot,
    phi: Option<f64>,
    nx: usize,
    ny: usize,
) -> Option<Result<ChainSewMap, ChainError>> {
    let chain = match robot.chain()? {
        Ok(c) => c,
        Err(e) => return Some(Err(e)),
    };
    if let Err(e) = chain.check_orientation(phi) {
        return Some(Err(e));
    }
    let b = robot.params.limits;
    let (hx, hy) = half_cell(robot, nx, ny);
    let (mut points, mut q_rad) = (Vec::with_capacity(nx * ny), Vec::with_capacity(nx * ny));
    for (x, y) in base_grid(robot, nx, ny) {
        let rest = chain.classify_at_rest(chain.cell_point(x, y, hx, hy), phi, b.min_n(), b.max_n());
        points.push(SewPoint {
            x_m: x,
            y_m: y,
            class: rest.class,
            tension_n: rest.tension_n,
        });
        q_rad.push(rest.q_rad);
    }
    Some(Ok(ChainSewMap {
        map: SewMap { nx, ny, points },
        q_rad,
        orientation_rad: phi,
    }))
}

/// The total-orientation map of a chain whose pose takes an orientation
/// ([`RestOrientation::Given`]) over `orientations_rad`; `None` for a robot without a chain.
pub fn chain_orientation_map(
    robot: &Robot,
    orientations_rad: &[f64],
    nx: usize,
    ny: usize,
) -> Option<Result<OrientationMap, ChainError>> {
    let chain = match robot.chain()? {
        Ok(c) => c,
        Err(e) => return Some(Err(e)),
    };
    if let Some(why) = chain.no_orientation_reason() {
        return Some(Err(ChainError::Pose(why)));
    }
    let b = robot.params.limits;
    let (hx, hy) = half_cell(robot, nx, ny);
    let points = base_grid(robot, nx, ny)
        .map(|(x, y)| {
            orientation_point(x, y, orientations_rad, |phi| {
                chain
                    .classify_at_rest(chain.cell_point(x, y, hx, hy), Some(phi), b.min_n(), b.max_n())
                    .class
            })
        })
        .collect();
    Some(Ok(OrientationMap {
        nx,
        ny,
        orientations_rad: orientations_rad.to_vec(),
        points,
    }))
}

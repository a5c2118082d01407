//! Pose paths `q(s) = (x(s), y(s), phi(s))` of a rigid-body payload: a planar path of
//! [`PathSpec`] with an orientation profile along it, and their derivatives `q'(s)`, `q''(s)`.
//!
//! # The path coordinate
//!
//! A rotation at a fixed point has no arc length, so the position's own coordinate cannot time
//! it. The pose path's coordinate `s` is the arc length of the curve `z = (x, y, rho phi)` in
//! three dimensions,
//!
//! `ds^2 = dx^2 + dy^2 + (rho dphi)^2`  (m),
//!
//! with a stated length `rho` (m) that turns radians into metres. It is the position's arc length
//! where the orientation is constant, `rho |dphi|` for a pure rotation, and in between the
//! length of both. The planner takes `rho` as the body's radius of gyration `sqrt(I_G / M)` (see
//! `body_plan.rs`): then `M ds^2 = M |dx_G|^2 + I_G dphi^2` for a body moving with its centre of
//! mass at the origin, so `M sd^2 / 2` is its kinetic energy and a speed limit on `s` (m/s) bounds
//! it. An arc's coordinate is therefore metres too (not its swept angle, as for a point payload).
//!
//! # Orientation profiles ([`Orientation`])
//!
//! * `constant`: `phi = phi_rad` everywhere.
//! * `linear`: `phi` linear in the position's own path coordinate from `start_rad` to `end_rad`
//!   (on a line or an arc linear in `s` too; on waypoints and splines it sets the orientation at
//!   each waypoint in proportion to the position's path coordinate there).
//! * `waypoints`: one orientation per waypoint (waypoints and splines only).
//!
//! The orientation is interpolated with the positions' smoothness: on a line or a polyline
//! segment `z` is a straight line (each segment timed rest to rest, as for a point payload); on
//! an arc `phi` is linear in the swept angle, so `ds/dsigma = sqrt(R^2 + rho^2 (dphi/dsigma)^2)`
//! is constant; a spline is the natural C2 cubic spline of `cubic.rs` through the points
//! `z_j = (x_j, y_j, rho phi_j)` on their cumulative chord lengths (as the position spline, whose
//! path coordinate it equals when the orientation is constant).

use crate::cubic;
use crate::path::{Arc, Path};
use crate::path_spec::PathSpec;
use crate::waypoints::MIN_POINT_SPACING_M;
use nalgebra::{Vector2, Vector3};
use serde::{Deserialize, Serialize};
use taut_robot::FieldError;

/// How the orientation changes along a path.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "lowercase", deny_unknown_fields)]
pub enum Orientation {
    /// `phi = phi_rad` along the whole path.
    Constant { phi_rad: f64 },
    /// From `start_rad` to `end_rad`, linear in the position's path coordinate.
    Linear { start_rad: f64, end_rad: f64 },
    /// One orientation per waypoint (waypoints and splines).
    Waypoints { phi_rad: Vec<f64> },
}

/// A pose and its first two derivatives in the path coordinate.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PosePoint {
    /// `q = (x, y, phi)` (m, m, rad).
    pub q: Vector3<f64>,
    /// `q'(s)`.
    pub dq: Vector3<f64>,
    /// `q''(s)`.
    pub ddq: Vector3<f64>,
}

#[derive(Debug, Clone, PartialEq)]
enum Kind {
    /// Straight segments of `z`, at rest at each corner: `z_k` and the cumulative length.
    Polyline {
        z: Vec<Vector3<f64>>,
        cumulative: Vec<f64>,
    },
    /// An arc of the position with `phi = phi0 + rate sigma`, `s = scale sigma`.
    Arc {
        arc: Arc,
        phi0: f64,
        rate: f64,
        scale: f64,
    },
    /// The natural cubic spline of `z` on chord-length knots.
    Spline {
        z: Vec<Vector3<f64>>,
        knots: Vec<f64>,
        second: Vec<Vector3<f64>>,
    },
}

/// A pose path with its path coordinate `s in [0, length]` (m, see the module documentation).
#[derive(Debug, Clone, PartialEq)]
pub struct PosePath {
    kind: Kind,
    rho_m: f64,
}

fn finite(key: &str, v: f64) -> Result<(), FieldError> {
    if v.is_finite() {
        Ok(())
    } else {
        Err(FieldError::new(key, v, "must be a finite number (rad)"))
    }
}

/// The orientation at each of `n` waypoints whose position path coordinates are `c`.
fn waypoint_orientations(o: &Orientation, c: &[f64]) -> Result<Vec<f64>, FieldError> {
    let n = c.len();
    let total = c[n - 1];
    let phi: Vec<f64> = match o {
        Orientation::Constant { phi_rad } => {
            finite("path.orientation.phi_rad", *phi_rad)?;
            vec![*phi_rad; n]
        }
        Orientation::Linear { start_rad, end_rad } => {
            finite("path.orientation.start_rad", *start_rad)?;
            finite("path.orientation.end_rad", *end_rad)?;
            c.iter()
                .map(|ck| start_rad + (end_rad - start_rad) * ck / total)
                .collect()
        }
        Orientation::Waypoints { phi_rad } => {
            if phi_rad.len() != n {
                return Err(FieldError::new(
                    "path.orientation.phi_rad",
                    format!("{} value(s)", phi_rad.len()),
                    format!("needs one orientation (rad) per waypoint: {n}"),
                ));
            }
            for (k, p) in phi_rad.iter().enumerate() {
                finite(&format!("path.orientation.phi_rad[{k}]"), *p)?;
            }
            phi_rad.clone()
        }
    };
    Ok(phi)
}

/// The scaled poses `z = (x, y, rho phi)` of waypoints.
fn scaled(points: &[[f64; 2]], phi: &[f64], rho: f64) -> Vec<Vector3<f64>> {
    points
        .iter()
        .zip(phi)
        .map(|(p, f)| Vector3::new(p[0], p[1], rho * f))
        .collect()
}

/// Cumulative lengths of the polyline through `z`; consecutive poses must differ.
fn cumulative(z: &[Vector3<f64>]) -> Result<Vec<f64>, FieldError> {
    let mut c = vec![0.0];
    for k in 1..z.len() {
        let d = (z[k] - z[k - 1]).norm();
        if d.is_nan() || d < MIN_POINT_SPACING_M {
            return Err(FieldError::new(
                format!("path.points_m[{k}]"),
                format!("[{}, {}]", z[k].x, z[k].y),
                format!(
                    "the pose equals the one before (position and orientation): consecutive poses must differ by at least {MIN_POINT_SPACING_M} m in ds^2 = dx^2 + (rho dphi)^2"
                ),
            ));
        }
        c.push(c[k - 1] + d);
    }
    Ok(c)
}

/// The position path coordinate at each waypoint.
fn position_cumulative(points: &[[f64; 2]]) -> Vec<f64> {
    let mut c = vec![0.0];
    for k in 1..points.len() {
        let d = (Vector2::from(points[k]) - Vector2::from(points[k - 1])).norm();
        c.push(c[k - 1] + d);
    }
    c
}

impl PosePath {
    /// `path` with the orientation profile `orientation`, with the length `rho_m` (m) of the path
    /// coordinate's orientation term. A line may start and end at the same point if the
    /// orientation changes (a rotation at a fixed point).
    pub fn new(path: &PathSpec, orientation: &Orientation, rho_m: f64) -> Result<Self, FieldError> {
        FieldError::positive("path.rotation_length_m", rho_m)?;
        let kind = match path {
            PathSpec::Line(l) => {
                let pts = [l.start_m, l.end_m];
                if pts.iter().flatten().any(|c| !c.is_finite()) {
                    return Err(FieldError::new(
                        "path.start_m",
                        format!("{:?} to {:?}", l.start_m, l.end_m),
                        "coordinates must be finite",
                    ));
                }
                if matches!(orientation, Orientation::Waypoints { .. }) {
                    return Err(Self::no_waypoints("line"));
                }
                // the line's coordinate runs over the pose (0 to 1 if it is a pure rotation)
                let c = position_cumulative(&pts);
                let c = if c[1] > 0.0 { c } else { vec![0.0, 1.0] };
                let z = scaled(&pts, &waypoint_orientations(orientation, &c)?, rho_m);
                Kind::Polyline {
                    cumulative: cumulative(&z)?,
                    z,
                }
            }
            PathSpec::Arc(a) => {
                path.validate()?;
                let sweep = a.sweep_rad.abs();
                let (phi0, phi1) = match orientation {
                    Orientation::Constant { phi_rad } => {
                        finite("path.orientation.phi_rad", *phi_rad)?;
                        (*phi_rad, *phi_rad)
                    }
                    Orientation::Linear { start_rad, end_rad } => {
                        finite("path.orientation.start_rad", *start_rad)?;
                        finite("path.orientation.end_rad", *end_rad)?;
                        (*start_rad, *end_rad)
                    }
                    Orientation::Waypoints { .. } => return Err(Self::no_waypoints("arc")),
                };
                let rate = (phi1 - phi0) / sweep;
                let scale = (a.radius_m * a.radius_m + rho_m * rho_m * rate * rate).sqrt();
                Kind::Arc {
                    arc: *a,
                    phi0,
                    rate,
                    scale,
                }
            }
            PathSpec::Waypoints(w) => {
                let phi = waypoint_orientations(orientation, w.cumulative_m())?;
                let z = scaled(w.points_m(), &phi, rho_m);
                Kind::Polyline {
                    cumulative: cumulative(&z)?,
                    z,
                }
            }
            PathSpec::Spline(sp) => {
                let phi = waypoint_orientations(orientation, sp.knots())?;
                let z = scaled(sp.points_m(), &phi, rho_m);
                let knots = cumulative(&z)?;
                let second = cubic::natural_second_derivatives(&knots, &z);
                Kind::Spline { z, knots, second }
            }
        };
        Ok(PosePath { kind, rho_m })
    }

    /// A rotation at the fixed point `at_m` from `start_rad` to `end_rad`.
    pub fn rotation(at_m: [f64; 2], start_rad: f64, end_rad: f64, rho_m: f64) -> Result<Self, FieldError> {
        let line = crate::path::Line {
            start_m: at_m,
            end_m: at_m,
        };
        PosePath::new(
            &PathSpec::Line(line),
            &Orientation::Linear { start_rad, end_rad },
            rho_m,
        )
    }

    fn no_waypoints(kind: &str) -> FieldError {
        FieldError::new(
            "path.orientation.kind",
            "waypoints",
            format!("a {kind} has no waypoints: use kind = \"constant\" or \"linear\""),
        )
    }

    /// `rho`, m.
    pub fn rho_m(&self) -> f64 {
        self.rho_m
    }

    /// The range of the path coordinate, m.
    pub fn length(&self) -> f64 {
        match &self.kind {
            Kind::Polyline { cumulative, .. } => *cumulative.last().unwrap_or(&0.0),
            Kind::Arc { arc, scale, .. } => scale * arc.sweep_rad.abs(),
            Kind::Spline { knots, .. } => *knots.last().unwrap_or(&0.0),
        }
    }

    /// A scaled pose `z` and its derivatives as a [`PosePoint`].
    fn unscale(&self, [z, dz, ddz]: [Vector3<f64>; 3]) -> PosePoint {
        let r = self.rho_m;
        PosePoint {
            q: Vector3::new(z.x, z.y, z.z / r),
            dq: Vector3::new(dz.x, dz.y, dz.z / r),
            ddq: Vector3::new(ddz.x, ddz.y, ddz.z / r),
        }
    }

    /// Segment `k` of a polyline at `local` from its start: `z = z_k + local t_k`.
    fn segment_at(&self, z: &[Vector3<f64>], k: usize, local: f64) -> PosePoint {
        let d = z[k + 1] - z[k];
        let t = d / d.norm();
        self.unscale([z[k] + local * t, t, Vector3::zeros()])
    }

    /// `q(s)`, `q'(s)`, `q''(s)` (at a polyline's corner: the later segment's).
    pub fn at(&self, s: f64) -> PosePoint {
        match &self.kind {
            Kind::Polyline { z, cumulative } => {
                let k = cubic::span_of(cumulative, s);
                self.segment_at(z, k, s - cumulative[k])
            }
            Kind::Arc {
                arc,
                phi0,
                rate,
                scale,
            } => {
                let sigma = s / scale;
                let p = arc.at(sigma);
                PosePoint {
                    q: Vector3::new(p.x.x, p.x.y, phi0 + rate * sigma),
                    dq: Vector3::new(p.dx.x / scale, p.dx.y / scale, rate / scale),
                    ddq: Vector3::new(p.ddx.x, p.ddx.y, 0.0) / (scale * scale),
                }
            }
            Kind::Spline { z, knots, second } => {
                let s = s.clamp(0.0, self.length());
                self.unscale(cubic::eval_span(knots, z, second, cubic::span_of(knots, s), s))
            }
        }
    }

    /// The pose on piece `piece` at `local_s` from its start (a polyline's segment; `s` on the
    /// whole path otherwise).
    pub fn at_piece(&self, piece: usize, local_s: f64, s: f64) -> PosePoint {
        match &self.kind {
            Kind::Polyline { z, .. } if piece + 1 < z.len() => self.segment_at(z, piece, local_s),
            _ => self.at(s),
        }
    }

    /// The pieces timed one after the other, each rest to rest: a polyline's segments, else the
    /// path itself.
    pub fn pieces(&self) -> Vec<PosePath> {
        match &self.kind {
            Kind::Polyline { z, .. } if z.len() > 2 => z
                .windows(2)
                .map(|w| PosePath {
                    kind: Kind::Polyline {
                        z: w.to_vec(),
                        cumulative: vec![0.0, (w[1] - w[0]).norm()],
                    },
                    rho_m: self.rho_m,
                })
                .collect(),
            _ => vec![self.clone()],
        }
    }

    /// Interior path coordinates where `q'''` jumps (a spline's knots, a polyline's corners).
    pub fn breakpoints(&self) -> Vec<f64> {
        match &self.kind {
            Kind::Polyline { cumulative: k, .. } | Kind::Spline { knots: k, .. } => {
                k[1..k.len() - 1].to_vec()
            }
            Kind::Arc { .. } => Vec::new(),
        }
    }
}

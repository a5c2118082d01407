//! Paths through waypoints: a polyline with rest at every waypoint, and a C2 cubic spline.
//!
//! Both are validated when built (and when deserialised): every coordinate finite, at least two
//! points, consecutive points distinct. Errors name the key (`path.points_m[k]`).

use crate::cubic;
use crate::path::{Line, Path, PathPoint};
use nalgebra::Vector2;
use serde::{Deserialize, Serialize};
use taut_robot::FieldError;

/// Smallest admissible distance between consecutive points, m.
pub const MIN_POINT_SPACING_M: f64 = 1e-9;

/// Check `points`: >= 2, finite, consecutive points at least [`MIN_POINT_SPACING_M`] apart.
fn check_points(points: &[[f64; 2]]) -> Result<(), FieldError> {
    if points.len() < 2 {
        return Err(FieldError::new(
            "path.points_m",
            format!("{} point(s)", points.len()),
            "needs at least 2 points [[x, y], ...] in metres",
        ));
    }
    for (k, p) in points.iter().enumerate() {
        if !(p[0].is_finite() && p[1].is_finite()) {
            return Err(FieldError::new(
                format!("path.points_m[{k}]"),
                format!("[{}, {}]", p[0], p[1]),
                "coordinates must be finite numbers (m)",
            ));
        }
        if k > 0 {
            let q = points[k - 1];
            let d = ((p[0] - q[0]).powi(2) + (p[1] - q[1]).powi(2)).sqrt();
            if d < MIN_POINT_SPACING_M {
                return Err(FieldError::new(
                    format!("path.points_m[{k}]"),
                    format!("[{}, {}]", p[0], p[1]),
                    format!(
                        "coincides with path.points_m[{}]: consecutive points must be distinct",
                        k - 1
                    ),
                ));
            }
        }
    }
    Ok(())
}

/// The `kind = "waypoints"` table as written.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct WaypointsSpec {
    /// `[[x, y], ...]`, m.
    pub points_m: Vec<[f64; 2]>,
    /// Rest at every waypoint (the only mode: a polyline's corners can only be passed at rest).
    #[serde(default = "yes")]
    pub rest: bool,
}

fn yes() -> bool {
    true
}

/// A polyline through waypoints, at rest at each one: each straight segment is timed rest to rest
/// and the plan is their concatenation in time. The path coordinate is arc length (m).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(try_from = "WaypointsSpec", into = "WaypointsSpec")]
pub struct Waypoints {
    points: Vec<[f64; 2]>,
    /// Arc length at each waypoint.
    cumulative: Vec<f64>,
}

impl TryFrom<WaypointsSpec> for Waypoints {
    type Error = FieldError;
    fn try_from(spec: WaypointsSpec) -> Result<Self, FieldError> {
        if !spec.rest {
            return Err(FieldError::new(
                "path.rest",
                "false",
                "a polyline's corners can only be passed at rest; use rest = true, or kind = \"spline\" \
                 for a smooth path through the points",
            ));
        }
        Waypoints::new(spec.points_m)
    }
}

impl From<Waypoints> for WaypointsSpec {
    fn from(w: Waypoints) -> Self {
        WaypointsSpec {
            points_m: w.points,
            rest: true,
        }
    }
}

impl Waypoints {
    /// A polyline through `points` (m), validated.
    pub fn new(points: Vec<[f64; 2]>) -> Result<Self, FieldError> {
        check_points(&points)?;
        let mut cumulative = Vec::with_capacity(points.len());
        cumulative.push(0.0);
        for k in 1..points.len() {
            let d = (Vector2::from(points[k]) - Vector2::from(points[k - 1])).norm();
            cumulative.push(cumulative[k - 1] + d);
        }
        Ok(Waypoints { points, cumulative })
    }

    /// The waypoints, m.
    pub fn points_m(&self) -> &[[f64; 2]] {
        &self.points
    }

    /// Arc length at each waypoint, m.
    pub fn cumulative_m(&self) -> &[f64] {
        &self.cumulative
    }

    /// The straight segments.
    pub fn segments(&self) -> Vec<Line> {
        self.points
            .windows(2)
            .map(|w| Line {
                start_m: w[0],
                end_m: w[1],
            })
            .collect()
    }

    fn segment(&self, k: usize) -> Line {
        Line {
            start_m: self.points[k],
            end_m: self.points[k + 1],
        }
    }

    /// The segment containing `s` (the later one at a waypoint).
    fn segment_of(&self, s: f64) -> usize {
        let n = self.points.len();
        self.cumulative
            .partition_point(|&c| c <= s)
            .saturating_sub(1)
            .min(n - 2)
    }
}

impl Path for Waypoints {
    fn length(&self) -> f64 {
        *self.cumulative.last().unwrap_or(&0.0)
    }
    /// On segment `k` (with `c_k <= s < c_{k+1}`): `x = p_k + (s - c_k) t_k`, `x' = t_k`, `x'' = 0`.
    fn at(&self, s: f64) -> PathPoint {
        let k = self.segment_of(s);
        self.segment(k).at(s - self.cumulative[k])
    }
    fn unit(&self) -> &'static str {
        "m"
    }
    fn arc_length_m(&self) -> f64 {
        self.length()
    }
    fn at_piece(&self, piece: usize, local_s: f64, s: f64) -> PathPoint {
        if piece + 1 < self.points.len() {
            self.segment(piece).at(local_s)
        } else {
            self.at(s)
        }
    }
    /// The corners (each segment is planned on its own grid).
    fn breakpoints(&self) -> Vec<f64> {
        let n = self.cumulative.len();
        self.cumulative[1..n - 1].to_vec()
    }
}

/// The `kind = "spline"` table as written.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SplineSpec {
    /// `[[x, y], ...]`, m: the spline passes through every point.
    pub points_m: Vec<[f64; 2]>,
}

/// A natural C2 cubic spline through points, parameterised by cumulative chord length `s` (m):
/// knots `s_0 = 0`, `s_{j+1} = s_j + |p_{j+1} - p_j|`, so `|x'(s)|` is close to (not exactly) 1.
/// The spline's formulas: `cubic.rs`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(try_from = "SplineSpec", into = "SplineSpec")]
pub struct Spline {
    points: Vec<[f64; 2]>,
    /// The points as vectors.
    p: Vec<Vector2<f64>>,
    knots: Vec<f64>,
    second: Vec<Vector2<f64>>,
    arc_length_m: f64,
}

impl TryFrom<SplineSpec> for Spline {
    type Error = FieldError;
    fn try_from(spec: SplineSpec) -> Result<Self, FieldError> {
        Spline::new(spec.points_m)
    }
}

impl From<Spline> for SplineSpec {
    fn from(s: Spline) -> Self {
        SplineSpec { points_m: s.points }
    }
}

impl Spline {
    /// The natural cubic spline through `points` (m), validated.
    pub fn new(points: Vec<[f64; 2]>) -> Result<Self, FieldError> {
        check_points(&points)?;
        let n = points.len();
        let p: Vec<Vector2<f64>> = points.iter().map(|q| Vector2::from(*q)).collect();
        let mut knots = Vec::with_capacity(n);
        knots.push(0.0);
        for j in 1..n {
            knots.push(knots[j - 1] + (p[j] - p[j - 1]).norm());
        }
        let second = cubic::natural_second_derivatives(&knots, &p);
        let mut s = Spline {
            points,
            p,
            knots,
            second,
            arc_length_m: 0.0,
        };
        s.arc_length_m = s.integrate_speed();
        Ok(s)
    }

    /// The points, m.
    pub fn points_m(&self) -> &[[f64; 2]] {
        &self.points
    }

    /// The knots `s_j` (cumulative chord length), m.
    pub fn knots(&self) -> &[f64] {
        &self.knots
    }

    /// `int |x'(s)| ds`: 5-point Gauss-Legendre on 8 sub-intervals of each span.
    fn integrate_speed(&self) -> f64 {
        const X: [f64; 5] = [
            0.0,
            -0.538_469_310_105_683,
            0.538_469_310_105_683,
            -0.906_179_845_938_664,
            0.906_179_845_938_664,
        ];
        const W: [f64; 5] = [
            0.568_888_888_888_889,
            0.478_628_670_499_366,
            0.478_628_670_499_366,
            0.236_926_885_056_189,
            0.236_926_885_056_189,
        ];
        let mut total = 0.0;
        for j in 0..self.knots.len() - 1 {
            let (a, b) = (self.knots[j], self.knots[j + 1]);
            let sub = 8;
            for q in 0..sub {
                let (sa, sb) = (
                    a + (b - a) * q as f64 / sub as f64,
                    a + (b - a) * (q + 1) as f64 / sub as f64,
                );
                let (mid, half) = (0.5 * (sa + sb), 0.5 * (sb - sa));
                for i in 0..5 {
                    total += W[i] * half * self.eval_span(j, mid + half * X[i]).dx.norm();
                }
            }
        }
        total
    }

    fn eval_span(&self, j: usize, s: f64) -> PathPoint {
        let [x, dx, ddx] = cubic::eval_span(&self.knots, &self.p, &self.second, j, s);
        PathPoint { x, dx, ddx }
    }
}

impl Path for Spline {
    fn length(&self) -> f64 {
        *self.knots.last().unwrap_or(&0.0)
    }
    fn at(&self, s: f64) -> PathPoint {
        let s = s.clamp(0.0, self.length());
        self.eval_span(cubic::span_of(&self.knots, s), s)
    }
    /// Cumulative chord length, m.
    fn unit(&self) -> &'static str {
        "m"
    }
    fn arc_length_m(&self) -> f64 {
        self.arc_length_m
    }
    /// The interior knots (`x'''` jumps there).
    fn breakpoints(&self) -> Vec<f64> {
        let n = self.knots.len();
        self.knots[1..n - 1].to_vec()
    }
}

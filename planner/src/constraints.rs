//! Tension constraints along a path (docs/model.md section 3).
//!
//! Along any path `x(s)` the tensions are `tau = a sdd + b sd^2 + d` with `a = B x'` and
//! `b = B x'' - C (J_S^-1 x')^2`. In the paper's notation `p = a` and `c = -b` (on a line `b = -c`;
//! on a circle `b = -c*`), so eq. 7-8 become, with `d' = d - tau_min` and `T = tau_max - tau_min`:
//!
//! `u_i = c_i ld_lim^2 - d'_i` if `c_i > 0`, else `-d'_i`;
//! `s_i = c_i ld_lim^2 - d'_i + T` if `c_i < 0`, else `-d'_i + T`;
//!
//! and `u_i <= p_i ldd <= s_i` bounds the path acceleration at every grid point.

use crate::actuation::{cable_rates, CableRates};
use crate::error::PlanError;
use crate::path::Path;
use nalgebra::Vector2;
use taut_robot::{FieldError, PathCoefficients, Robot, TensionBounds};

/// One point of the planning grid with its model coefficients.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct GridPoint {
    /// Path coordinate.
    pub l: f64,
    pub x: Vector2<f64>,
    /// `tau = a ldd + b ld^2 + d`.
    pub coeff: PathCoefficients,
}

impl GridPoint {
    /// The paper's `c_i = -b_i`.
    pub fn c(&self) -> Vector2<f64> {
        -self.coeff.b
    }
}

/// The acceleration envelope at one grid point.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct EnvelopePoint {
    pub l: f64,
    /// `u_i` (eq. 7), N.
    pub u: [f64; 2],
    /// `s_i` (eq. 8), N.
    pub s: [f64; 2],
    /// `ldd_inf(l) = max_i a_inf_i`.
    pub ldd_inf: f64,
    /// `ldd_sup(l) = min_i a_sup_i`.
    pub ldd_sup: f64,
}

/// Constraint envelopes on the planning grid for one speed limit.
#[derive(Debug, Clone, PartialEq)]
pub struct Envelope {
    pub ld_lim: f64,
    pub points: Vec<EnvelopePoint>,
}

/// Evaluate the model on `n` points `l_k = k L/(n-1)` (evenly spaced, except that the point nearest
/// to each of the path's [`Path::breakpoints`] is moved onto it); every point must be reachable,
/// regular and inside the static equilibrium workspace.
pub fn grid<P: Path + ?Sized>(
    robot: &Robot,
    path: &P,
    n: usize,
    bounds: TensionBounds,
) -> Result<Vec<GridPoint>, PlanError> {
    Ok(grid_with_rates(robot, path, n, bounds)?.0)
}

/// [`grid`] plus the cable-length rates `l_i'`, `l_i''` at each point (for the motor torques),
/// from the same single evaluation of the model per point.
pub fn grid_with_rates<P: Path + ?Sized>(
    robot: &Robot,
    path: &P,
    n: usize,
    bounds: TensionBounds,
) -> Result<(Vec<GridPoint>, Vec<CableRates>), PlanError> {
    if n < 3 {
        return Err(FieldError::new("planner.grid_points", n, "needs at least 3 points").into());
    }
    let len = path.length();
    let mut points = Vec::with_capacity(n);
    let mut rates = Vec::with_capacity(n);
    let ls = grid_coordinates(len, n, &path.breakpoints());
    for &l in &ls {
        let (pp, terms) = dynamics_at(robot, path, l)?;
        for i in 0..2 {
            let d = terms.d[i];
            if d <= bounds.min_n() || d >= bounds.max_n() || !d.is_finite() {
                return Err(PlanError::OutsideSew {
                    l,
                    unit: path.unit(),
                    point: pp.x,
                    cable: i + 1,
                    tension_n: d,
                    min_n: bounds.min_n(),
                    max_n: bounds.max_n(),
                });
            }
        }
        points.push(GridPoint {
            l,
            x: pp.x,
            coeff: terms.path_coefficients(pp.dx, pp.ddx),
        });
        rates.push(cable_rates(&terms.cables, pp.dx, pp.ddx));
    }
    Ok((points, rates))
}

/// `n` path coordinates from 0 to `len`, evenly spaced but for the points moved onto breakpoints
/// (each breakpoint takes the nearest interior point not already taken; the result is strictly
/// increasing).
pub fn grid_coordinates(len: f64, n: usize, breakpoints: &[f64]) -> Vec<f64> {
    let step = len / (n - 1) as f64;
    let mut ls: Vec<f64> = (0..n)
        .map(|k| if k == n - 1 { len } else { step * k as f64 })
        .collect();
    let mut taken = vec![false; n];
    for &b in breakpoints {
        if !(b > 0.0 && b < len) {
            continue;
        }
        let k = ((b / step).round() as usize).clamp(1, n - 2);
        if taken[k] {
            continue;
        }
        // keep the order with the neighbours
        let lo = if taken[k - 1] {
            ls[k - 1]
        } else {
            step * (k - 1) as f64
        };
        let hi = if taken[k + 1] {
            ls[k + 1]
        } else {
            step * (k + 1) as f64
        };
        if b > lo && b < hi {
            ls[k] = b;
            taken[k] = true;
        }
    }
    ls
}

/// Where the largest admissible speed limit is decided.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SpeedBound {
    /// The supremum of the `ld_lim` values for which `u_i < 0` and `s_i > 0` hold everywhere.
    pub ld_sup: f64,
    /// Grid index and cable (0-based) that decide it.
    pub index: usize,
    pub cable: usize,
    /// `true` when it is the lower tension bound (`u_i < 0`), `false` for the upper (`s_i > 0`).
    pub from_lower: bool,
}

/// The largest path speed limit allowed by eq. 7-8: `c_i ld^2 < d'_i` where `c_i > 0` and
/// `-c_i ld^2 < T - d'_i` where `c_i < 0`.
pub fn speed_bound(grid: &[GridPoint], bounds: TensionBounds) -> SpeedBound {
    let mut best = SpeedBound {
        ld_sup: f64::INFINITY,
        index: 0,
        cable: 0,
        from_lower: true,
    };
    for (k, g) in grid.iter().enumerate() {
        let c = g.c();
        for i in 0..2 {
            let d = g.coeff.d[i];
            let (v2, lower) = if c[i] > 0.0 {
                ((d - bounds.min_n()) / c[i], true)
            } else if c[i] < 0.0 {
                ((bounds.max_n() - d) / -c[i], false)
            } else {
                continue;
            };
            let v = v2.max(0.0).sqrt();
            if v < best.ld_sup {
                best = SpeedBound {
                    ld_sup: v,
                    index: k,
                    cable: i,
                    from_lower: lower,
                };
            }
        }
    }
    best
}

/// Eq. 7-8 and the acceleration table at every grid point for the speed limit `ld_lim`.
pub fn envelope<P: Path + ?Sized>(
    grid: &[GridPoint],
    ld_lim: f64,
    bounds: TensionBounds,
    path: &P,
) -> Result<Envelope, PlanError> {
    let sb = speed_bound(grid, bounds);
    if ld_lim >= sb.ld_sup {
        let g = &grid[sb.index];
        return Err(PlanError::SpeedLimit {
            ld_lim,
            unit: path.unit(),
            l: g.l,
            point: g.x,
            cable: sb.cable + 1,
            what: if sb.from_lower {
                "would go slack at full speed (u_i >= 0)"
            } else {
                "would exceed tension_max at full speed (s_i <= 0)"
            },
            largest: sb.ld_sup,
        });
    }
    let t_span = bounds.span_n();
    let v2 = ld_lim * ld_lim;
    let points = grid
        .iter()
        .map(|g| {
            let (p, c) = (g.coeff.a, g.c());
            let mut e = EnvelopePoint {
                l: g.l,
                u: [0.0; 2],
                s: [0.0; 2],
                ldd_inf: f64::NEG_INFINITY,
                ldd_sup: f64::INFINITY,
            };
            for i in 0..2 {
                let d = g.coeff.d[i] - bounds.min_n();
                let u = if c[i] > 0.0 { c[i] * v2 - d } else { -d };
                let s = if c[i] < 0.0 {
                    c[i] * v2 - d + t_span
                } else {
                    -d + t_span
                };
                e.u[i] = u;
                e.s[i] = s;
                let scale = p.norm().max(1e-300);
                if p[i].abs() <= 1e-12 * scale {
                    continue; // this cable does not feel the path acceleration here
                }
                let (lo, hi) = if p[i] > 0.0 {
                    (u / p[i], s / p[i])
                } else {
                    (s / p[i], u / p[i])
                };
                e.ldd_inf = e.ldd_inf.max(lo);
                e.ldd_sup = e.ldd_sup.min(hi);
            }
            e
        })
        .collect();
    Ok(Envelope { ld_lim, points })
}

/// The quintic's acceleration bound and where it is decided.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CriticalAcceleration {
    /// `ldd_max = min( min ldd_sup on [0, L/2], |max ldd_inf on [L/2, L]| )`, > 0.
    pub ldd_max: f64,
    /// Path coordinate of the binding bound.
    pub l: f64,
    /// The binding bound, signed (`ldd_sup > 0` in the first half or `ldd_inf < 0` in the second).
    pub ldd: f64,
}

/// Eq. 9's choice of `ldd_max` for a symmetric rest-to-rest profile.
pub fn quintic_acceleration_bound(env: &Envelope, length: f64) -> CriticalAcceleration {
    let mut best = CriticalAcceleration {
        ldd_max: f64::INFINITY,
        l: 0.0,
        ldd: f64::INFINITY,
    };
    let half = length / 2.0;
    for e in &env.points {
        if e.l <= half + 1e-12 * length && e.ldd_sup < best.ldd_max {
            best = CriticalAcceleration {
                ldd_max: e.ldd_sup,
                l: e.l,
                ldd: e.ldd_sup,
            };
        }
        if e.l >= half - 1e-12 * length && -e.ldd_inf < best.ldd_max {
            best = CriticalAcceleration {
                ldd_max: -e.ldd_inf,
                l: e.l,
                ldd: e.ldd_inf,
            };
        }
    }
    best
}

/// The path point at `l` and the model's terms there (eq. 2-4); an undefined model (unreachable,
/// singular, parallel cables) is reported with the path coordinate.
pub(crate) fn dynamics_at<P: Path + ?Sized>(
    robot: &Robot,
    path: &P,
    l: f64,
) -> Result<(crate::path::PathPoint, taut_robot::DynamicTerms), PlanError> {
    let pp = path.at(l);
    let terms = robot.dynamics(pp.x).map_err(|source| PlanError::Model {
        l,
        unit: path.unit(),
        point: pp.x,
        source,
    })?;
    Ok((pp, terms))
}

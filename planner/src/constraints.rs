//! Tension constraints along a path (docs/model.md section 3).
//!
//! Along any path `x(s)` the tensions are `tau = a sdd + b sd^2 + d` with `a = B x'` and
//! `b = B x'' - C (J_S^-1 x')^2`. When the cables span exactly the payload's freedom these are
//! the rows `tau_min <= a_i sdd + b_i sd^2 + d_i <= tau_max`, one per cable; with more cables the
//! tensions are not unique, and the rows are the facets of the wrench zonotope
//! (`taut_robot::wrench`): `lo_j <= a_j sdd + b_j sd^2 + c_j <= hi_j`, one per cable direction, the
//! exact projection of the tensions onto `(sdd, sd^2)`. Every timing takes these rows
//! ([`TensionRow`]). In the paper's notation `p = a` and `c = -b` (on a line `b = -c`; on a circle
//! `b = -c*`), so eq. 7-8 become, with `d' = d - lo` and `T = hi - lo` (`lo = tau_min`,
//! `hi = tau_max` for a cable's row):
//!
//! `u_i = c_i ld_lim^2 - d'_i` if `c_i > 0`, else `-d'_i`;
//! `s_i = c_i ld_lim^2 - d'_i + T` if `c_i < 0`, else `-d'_i + T`;
//!
//! and `u_i <= p_i ldd <= s_i` bounds the path acceleration at every grid point.

use crate::actuation::{cable_rates, CableRates};
use crate::error::PlanError;
use crate::path::Path;
use nalgebra::Vector2;
use taut_robot::{DynamicTerms, FieldError, PathCoefficients, Robot, TensionBounds};

/// The tension and torque bounds of the planning problems are tightened by this fraction of their
/// range: the interpolation scheme meets every bound at both ends of each grid interval, and
/// inside an interval a tension can pass the chord between its ends by a second-order amount
/// (about `|tau''| ds^2 / 8`, below 1e-7 N at 1000 grid points on the reference paths).
pub const GRID_MARGIN: f64 = 1e-6;

/// One tension constraint at a grid point: `lo <= a sdd + b sd^2 + c <= hi`, N.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TensionRow {
    pub a: f64,
    pub b: f64,
    pub c: f64,
    pub lo: f64,
    pub hi: f64,
    /// The cable (0-based) whose tension the row bounds, or for a facet row the cable whose
    /// direction the facet is parallel to (`m` for the extra slab of a point where all cables are
    /// parallel).
    pub cable: usize,
}

impl TensionRow {
    /// `a sdd + b sd^2 + c`.
    #[inline]
    pub fn value(&self, sdd: f64, sd2: f64) -> f64 {
        self.a * sdd + self.b * sd2 + self.c
    }
}

/// One point of the planning grid with its model coefficients.
#[derive(Debug, Clone, PartialEq)]
pub struct GridPoint {
    /// Path coordinate.
    pub l: f64,
    pub x: Vector2<f64>,
    /// Each cable's tension `tau = a ldd + b ld^2 + d` (with more cables than degrees of freedom:
    /// the minimum-norm tensions about the middle of the bounds, which the exact distribution
    /// equals wherever no cable is at a bound).
    pub coeff: PathCoefficients,
    /// The tension constraints: one per cable, or the wrench zonotope's facets when the robot
    /// is redundant ([`GridPoint::facets`]).
    pub rows: Vec<TensionRow>,
    /// Are [`GridPoint::rows`] facets of the wrench zonotope (more cables than degrees of freedom)?
    pub facets: bool,
}

impl GridPoint {
    /// The paper's `c_i = -b_i` of each row.
    pub fn c(&self, i: usize) -> f64 {
        -self.rows[i].b
    }

    /// Is every row satisfied at rest (`lo < c < hi`): inside the static equilibrium workspace?
    /// The first row that is not, if any.
    pub fn outside_at_rest(&self) -> Option<usize> {
        self.rows.iter().position(|r| !(r.c > r.lo && r.c < r.hi))
    }
}

/// The tension rows of a grid point for a path with derivatives `dx`, `ddx` at `x`: each
/// cable's tension within the bounds when unique, the wrench zonotope's facets otherwise.
pub fn tension_rows(
    robot: &Robot,
    terms: &DynamicTerms,
    coeff: &PathCoefficients,
    dx: Vector2<f64>,
    ddx: Vector2<f64>,
    bounds: TensionBounds,
) -> Vec<TensionRow> {
    if !terms.redundant {
        return (0..coeff.d.len())
            .map(|i| TensionRow {
                a: coeff.a[i],
                b: coeff.b[i],
                c: coeff.d[i],
                lo: bounds.min_n(),
                hi: bounds.max_n(),
                cable: i,
            })
            .collect();
    }
    let pw = terms.path_wrench(dx, ddx);
    robot
        .with_bounds(bounds)
        .wrench_rows(terms.x, &pw)
        .into_iter()
        .map(|w| TensionRow {
            a: w.a,
            b: w.b,
            c: w.c,
            lo: w.lo,
            hi: w.hi,
            cable: w.cable,
        })
        .collect()
}

/// The acceleration envelope at one grid point.
#[derive(Debug, Clone, PartialEq)]
pub struct EnvelopePoint {
    pub l: f64,
    /// `u_i` (eq. 7) of each row, N.
    pub u: Vec<f64>,
    /// `s_i` (eq. 8) of each row, N.
    pub s: Vec<f64>,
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
/// to each of the path's [`Path::breakpoints`] is moved onto it); every point must be reachable and
/// regular, and the path's ends (where the payload rests) inside the static equilibrium
/// workspace. Points in between may leave it: a timing decides whether the motion can pass there.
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
    for (k, &l) in ls.iter().enumerate() {
        let (pp, terms) = dynamics_at(robot, path, l)?;
        let coeff = terms.path_coefficients(pp.dx, pp.ddx);
        let rows = tension_rows(robot, &terms, &coeff, pp.dx, pp.ddx, bounds);
        let g = GridPoint {
            l,
            x: pp.x,
            coeff,
            rows,
            facets: terms.redundant,
        };
        if k == 0 || k + 1 == ls.len() {
            check_at_rest(&g, path.unit(), bounds)?;
        }
        rates.push(cable_rates(&terms.cables, pp.dx, pp.ddx));
        points.push(g);
    }
    Ok((points, rates))
}

/// The payload must be able to rest at `g`: every tension row satisfied at rest (inside the
/// static equilibrium workspace), else [`PlanError::OutsideSew`] naming the cable.
pub fn check_at_rest(g: &GridPoint, unit: &'static str, bounds: TensionBounds) -> Result<(), PlanError> {
    match g.outside_at_rest() {
        None => Ok(()),
        Some(i) => Err(PlanError::OutsideSew {
            l: g.l,
            unit,
            point: g.x,
            cable: g.rows[i].cable.min(g.coeff.d.len().saturating_sub(1)) + 1,
            tension_n: g.rows[i].c,
            facet: g.facets,
            interior: false,
            min_n: if g.facets { g.rows[i].lo } else { bounds.min_n() },
            max_n: if g.facets { g.rows[i].hi } else { bounds.max_n() },
        }),
    }
}

/// Every grid point inside the static equilibrium workspace (what eq. 7-10 assume)?
pub fn check_inside_sew(
    grid: &[GridPoint],
    unit: &'static str,
    bounds: TensionBounds,
) -> Result<(), PlanError> {
    let last = grid.len().saturating_sub(1);
    grid.iter().enumerate().try_for_each(|(k, g)| {
        check_at_rest(g, unit, bounds).map_err(|e| match e {
            PlanError::OutsideSew { .. } if k == 0 || k == last => e,
            PlanError::OutsideSew {
                l,
                unit,
                point,
                cable,
                tension_n,
                facet,
                min_n,
                max_n,
                ..
            } => PlanError::OutsideSew {
                l,
                unit,
                point,
                cable,
                tension_n,
                facet,
                interior: true,
                min_n,
                max_n,
            },
            other => other,
        })
    })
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
/// `-c_i ld^2 < T - d'_i` where `c_i < 0`, for every row.
pub fn speed_bound(grid: &[GridPoint]) -> SpeedBound {
    let mut best = SpeedBound {
        ld_sup: f64::INFINITY,
        index: 0,
        cable: 0,
        from_lower: true,
    };
    for (k, g) in grid.iter().enumerate() {
        for (i, row) in g.rows.iter().enumerate() {
            let (c, d) = (g.c(i), row.c);
            let (v2, lower) = if c > 0.0 {
                ((d - row.lo) / c, true)
            } else if c < 0.0 {
                ((row.hi - d) / -c, false)
            } else {
                continue;
            };
            let v = v2.max(0.0).sqrt();
            if v < best.ld_sup {
                best = SpeedBound {
                    ld_sup: v,
                    index: k,
                    cable: row.cable,
                    from_lower: lower,
                };
            }
        }
    }
    best
}

/// Eq. 7-8 and the acceleration table at every grid point for the speed limit `ld_lim`.
pub fn envelope<P: Path + ?Sized>(grid: &[GridPoint], ld_lim: f64, path: &P) -> Result<Envelope, PlanError> {
    let sb = speed_bound(grid);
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
    Ok(envelope_unchecked(grid, ld_lim))
}

/// Eq. 7-8 at every grid point for `ld_lim`, without asking whether eq. 7-8 admit that limit
/// (the reference envelope of a path that leaves the static equilibrium workspace).
pub fn envelope_unchecked(grid: &[GridPoint], ld_lim: f64) -> Envelope {
    let v2 = ld_lim * ld_lim;
    let points = grid
        .iter()
        .map(|g| {
            let m = g.rows.len();
            let mut e = EnvelopePoint {
                l: g.l,
                u: vec![0.0; m],
                s: vec![0.0; m],
                ldd_inf: f64::NEG_INFINITY,
                ldd_sup: f64::INFINITY,
            };
            // the scale of the rows' acceleration coefficients (the 2-norm over the rows)
            let scale = g.rows.iter().map(|r| r.a * r.a).sum::<f64>().sqrt().max(1e-300);
            for (i, row) in g.rows.iter().enumerate() {
                let (p, c) = (row.a, g.c(i));
                let t_span = row.hi - row.lo;
                let d = row.c - row.lo;
                let u = if c > 0.0 { c * v2 - d } else { -d };
                let s = if c < 0.0 { c * v2 - d + t_span } else { -d + t_span };
                e.u[i] = u;
                e.s[i] = s;
                if p.abs() <= 1e-12 * scale {
                    continue; // this row does not feel the path acceleration here
                }
                let (lo, hi) = if p > 0.0 { (u / p, s / p) } else { (s / p, u / p) };
                e.ldd_inf = e.ldd_inf.max(lo);
                e.ldd_sup = e.ldd_sup.min(hi);
            }
            e
        })
        .collect();
    Envelope { ld_lim, points }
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

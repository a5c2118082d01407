//! Rate-limited timing: minimum time with every cable's tension rate bounded, `|dT_i/dt| <= R`,
//! besides the tension bounds, the motor torque bounds, the speed and acceleration limits.
//!
//! Along the path, with `a = sd^2`, `b = sdd` and `c = sddd / sd`, the tensions are affine in
//! `(a, b)` (eq. 4 along the path, [`crate::constraints`]): `T_i = m_i(s) b + n_i(s) a + g_i(s)`,
//! and their time derivative is
//!
//! `dT_i/dt = sd dT_i/ds = sqrt(a) (n_i' a + (m_i' + 2 n_i) b + m_i c + g_i')`
//!
//! (using `da/ds = 2 b`, `db/ds = c`): the third-order row form
//! `sqrt(a) (j_a a + j_b b + j_c c + j_d) <= j_max` of `copp`'s TOPP3 (Wang et al., IJMTM 215,
//! 2026). The problem is solved by `copp`'s TOPP3-LP (Clarabel interior point, rows scaled,
//! equilibration on, no iterative refinement, one thread): the rate rows are linearised around a
//! reference `a(s)` (an inner approximation: the tangent of the convex `1/sqrt(a)` lies below it),
//! first the solution on a coarser grid (or the TOPP2, rigid time-optimal, profile), then the last
//! TOPP3 solution, until the duration changes by less than [`RateOptions::tolerance`]; after the
//! first solve only the windows where rate rows are nearly active are solved again, and rows far
//! from their bounds are left out and checked afterwards ([`solve_topp3`]). With a speed limit
//! the middle Bezier control point of `a(s)` on each interval is bounded too, so that the speed
//! holds between the stations. The rest points at both ends (`a = b = 0`, where `c` is
//! undefined) are copp's stationary intervals (constant `sddd`, `num_stationary = (1, 1)`, as
//! copp recommends); the grid is refined geometrically towards both ends (first and last interval
//! [`RateOptions::end_fraction`] of the path length) so that these intervals cost no time.
//!
//! `m_i' , n_i', g_i'` are central differences of the model over `+-1e-6` of the path length at
//! each grid point (one-sided at the ends). The motor torques use the viscous envelope of the
//! time-optimal timing ([`crate::optimal`]).

use crate::actuation::{cable_rates, Drive, TorqueCoefficients};
use crate::constraints::{grid_coordinates, tension_rows, TensionRow};
use crate::error::PlanError;
use crate::fastmodel::FastModel;
use crate::jerk_profile::JerkProfile;
use crate::optimal::OptimalLimits;
use crate::path::Path;
use crate::profile::{Cursor, Profile};
use crate::rate_rows::{limit_rows, push_torque_rows};
use crate::settings::TensionRateLimit;
use crate::smooth::natural_period;
use crate::toppra::{LinearConstraint, Projector};
use crate::verify::sample_with;
use nalgebra::Vector2;
use serde::Serialize;
use taut_robot::{PathCoefficients, Robot, TensionBounds};

pub use crate::topp3::{
    duration_of_a, solve_topp3, RateOptions, SecondOrderRow, ThirdOrderRow, Topp3Failure, Topp3Rows,
    Topp3Solution, Topp3Solver,
};

/// Default points of the third-order grid in the planner (`planner.rate_grid_points`).
pub const DEFAULT_RATE_GRID_POINTS: usize = 200;

/// The rate bound is planned this fraction inside `R` (the rows hold at the grid points; between
/// them the rate follows the interval's closed form, see [`RATE_TOLERANCE`]).
pub const RATE_MARGIN: f64 = 2e-3;

/// The tension rows of the third-order problem are tightened by this fraction of the tension
/// range: they hold at the stations, and between them the tension passes the chord by a
/// second-order amount (measured: 0.023 N on T2 at 200 points, 2e-4 N on T1 at 1000).
pub const TENSION_MARGIN: f64 = 5e-4;

/// The dense check of the tension rate accepts `R (1 + RATE_TOLERANCE)`.
pub const RATE_TOLERANCE: f64 = 1e-2;

/// The rate-limited solution.
#[derive(Debug, Clone, PartialEq)]
pub struct RateLimitedTiming {
    pub profile: JerkProfile,
    /// The bound planned with, N/s.
    pub rate_n_per_s: f64,
    /// The third-order grid and the solution `a = sd^2`, `b = sdd` on it.
    pub s: Vec<f64>,
    pub a: Vec<f64>,
    pub b: Vec<f64>,
    /// The duration after each TOPP3-LP solve, s.
    pub durations_s: Vec<f64>,
    /// The TOPP2 (rigid time-optimal) duration on the same grid, s.
    pub topp2_duration_s: f64,
}

/// `R = "auto"`: the full tension span `tension_max - tension_min` once per longest natural
/// period `T_n` of the payload on its elastic cables along the path
/// ([`natural_period`]): `R = (tension_max - tension_min) / T_n`, N/s. A tension swing across the
/// whole range then lasts at least one period, like the smooth timing's averaging window.
pub fn auto_rate<P: Path + ?Sized>(robot: &Robot, path: &P, bounds: TensionBounds) -> Option<f64> {
    natural_period(robot, path).map(|t| bounds.span_n() / t)
}

/// The bound in N/s for a setting.
pub fn rate_value<P: Path + ?Sized>(
    robot: &Robot,
    path: &P,
    bounds: TensionBounds,
    limit: TensionRateLimit,
) -> Result<f64, PlanError> {
    match limit {
        TensionRateLimit::Value(v) => Ok(v),
        TensionRateLimit::Auto => auto_rate(robot, path, bounds).ok_or_else(|| PlanError::Infeasible {
            reason: "tension_rate_max_n_per_s = \"auto\": the cables' natural period is undefined on this \
                     path; give a number of N/s"
                .into(),
        }),
    }
}

/// The third-order grid: `grid_points` evenly spaced (breakpoints moved onto, as the planning
/// grid), plus points halving the first and the last interval down to `end_fraction` of the length.
pub fn rate_grid(len: f64, grid_points: usize, breakpoints: &[f64], end_fraction: f64) -> Vec<f64> {
    let base = grid_coordinates(len, grid_points.max(3), breakpoints);
    let n = base.len();
    let h0 = base[1] - base[0];
    let h1 = base[n - 1] - base[n - 2];
    let floor = end_fraction * len;
    let mut head = Vec::new();
    let mut d = h0 / 2.0;
    while d >= floor {
        head.push(d);
        d /= 2.0;
    }
    let mut tail = Vec::new();
    let mut d = h1 / 2.0;
    while d >= floor {
        tail.push(len - d);
        d /= 2.0;
    }
    let mut s = Vec::with_capacity(n + head.len() + tail.len());
    s.push(base[0]);
    s.extend(head.iter().rev());
    s.extend(&base[1..n - 1]);
    s.extend(tail.iter());
    s.push(base[n - 1]);
    s
}

/// The model at one path point.
struct Point {
    x: Vector2<f64>,
    coeff: PathCoefficients,
    /// The tension rows (one per cable, or the wrench facets of a redundant robot).
    rows: Vec<TensionRow>,
    torque: Vec<TorqueCoefficients>,
}

fn point<P: Path + ?Sized>(
    robot: &Robot,
    drives: &[Drive],
    path: &P,
    l: f64,
    bounds: TensionBounds,
) -> Result<Point, PlanError> {
    let (pp, terms) = crate::constraints::dynamics_at(robot, path, l)?;
    let coeff = terms.path_coefficients(pp.dx, pp.ddx);
    let rows = tension_rows(robot, &terms, &coeff, pp.dx, pp.ddx, bounds);
    let rates = cable_rates(&terms.cables, pp.dx, pp.ddx);
    let torque = drives
        .iter()
        .enumerate()
        .map(|(i, d)| TorqueCoefficients::new(d, &coeff, &rates, i))
        .collect();
    Ok(Point {
        x: pp.x,
        coeff,
        rows,
        torque,
    })
}

/// Solve the rate-limited problem on `path` with the limits of the time-optimal timing
/// (`limits.drives` for the torques) and the tension rate bound `rate_n_per_s`.
pub fn rate_limited<P: Path + ?Sized>(
    robot: &Robot,
    path: &P,
    limits: &OptimalLimits,
    rate_n_per_s: f64,
    opts: &RateOptions,
) -> Result<RateLimitedTiming, PlanError> {
    let len = path.length();
    let s = rate_grid(len, opts.grid_points, &path.breakpoints(), opts.end_fraction);
    let n = s.len();
    let drives = limits.drives.clone().unwrap_or_else(|| Drive::of(robot));
    let x_speed = limits.speed_limit.map(|v| v * v).unwrap_or(f64::INFINITY);
    let r = rate_n_per_s * (1.0 - RATE_MARGIN);
    let h = 1e-6 * len;
    let mut a_max = vec![0.0; n];
    let m_cables = robot.cable_count();
    let mut tension: Vec<SecondOrderRow> = Vec::new();
    let mut torque_hi: Vec<SecondOrderRow> = vec![Default::default(); m_cables];
    let mut torque_lo: Vec<SecondOrderRow> = vec![Default::default(); m_cables];
    let mut rate: Vec<ThirdOrderRow> = vec![Default::default(); m_cables];
    let mut proj = Projector::default();
    for (k, &l) in s.iter().enumerate() {
        let p = point(robot, &drives, path, l, limits.bounds)?;
        // the payload rests at both ends: there the static tensions must be within the bounds
        if k == 0 || k + 1 == n {
            let g = crate::constraints::GridPoint {
                l,
                x: p.x,
                coeff: p.coeff.clone(),
                rows: p.rows.clone(),
                facets: robot.is_redundant(),
            };
            crate::constraints::check_at_rest(&g, path.unit(), limits.bounds)?;
        }
        // derivatives along s by central differences (one-sided at the ends)
        let (la, lb) = ((l - h).max(0.0), (l + h).min(len));
        let (pa, pb) = (
            point(robot, &drives, path, la, limits.bounds)?,
            point(robot, &drives, path, lb, limits.bounds)?,
        );
        let w = 1.0 / (lb - la);
        let rows: Vec<LinearConstraint> = p
            .rows
            .iter()
            .enumerate()
            .map(|(i, row)| {
                let margin = TENSION_MARGIN * (row.hi - row.lo);
                LinearConstraint {
                    a: row.a,
                    b: row.b,
                    c: row.c,
                    lo: row.lo + margin,
                    hi: row.hi - margin,
                    tag: i as u32,
                }
            })
            .collect();
        let mvc = proj.max_x(&rows, x_speed).unwrap_or(0.0).min(x_speed);
        let x_m = if mvc.is_finite() { mvc } else { 1e8 };
        a_max[k] = x_m.max(1e-12);
        if tension.is_empty() {
            tension = vec![Default::default(); rows.len()];
        }
        for (t, row) in tension.iter_mut().zip(&rows) {
            // tension row: lo <= n A + m B + g <= hi
            t.a.push(row.b);
            t.b.push(row.a);
            t.lo.push(row.lo - row.c);
            t.hi.push(row.hi - row.c);
        }
        for i in 0..m_cables {
            let (m, nn) = (p.coeff.a[i], p.coeff.b[i]);
            // torque with the viscous envelope on [0, x_m]
            push_torque_rows(
                &mut torque_hi[i],
                &mut torque_lo[i],
                &p.torque[i],
                &drives[i],
                x_m,
            );
            // rate: sqrt(A) (n' A + (m' + 2 n) B + m C + g') within +-R
            let z = &mut rate[i];
            z.a.push((pb.coeff.b[i] - pa.coeff.b[i]) * w);
            z.b.push((pb.coeff.a[i] - pa.coeff.a[i]) * w + 2.0 * nn);
            z.c.push(m);
            z.d.push((pb.coeff.d[i] - pa.coeff.d[i]) * w);
            z.lo.push(-r);
            z.hi.push(r);
        }
    }
    let mut second: Vec<SecondOrderRow> = tension;
    if limits.drives.is_some() {
        second.extend(torque_hi);
        second.extend(torque_lo);
    }
    second.extend(limit_rows(&s, limits.speed_limit, limits.acceleration_limit));
    let problem = Topp3Rows {
        s: s.clone(),
        a_max,
        second,
        third: rate,
    };
    let sol = solve_topp3(&problem, opts).map_err(|e| match e {
        Topp3Failure::Solver(m) => PlanError::Infeasible {
            reason: format!(
                "rate-limited timing: {m}; with tension_rate_max_n_per_s = {rate_n_per_s} N/s (a larger \
                 bound, a finer or coarser planner.rate_grid_points, or timing = \"smooth\" may work)"
            ),
        },
        Topp3Failure::Stall { index } => PlanError::NoTiming {
            l: s[index],
            unit: path.unit(),
            point: path.at(s[index]).x,
            what: "the third-order solution stalls here (zero speed inside the path)".into(),
            suggestion: "raise limits.tension_rate_max_n_per_s or relax the binding limits near this point"
                .into(),
        },
    })?;
    Ok(RateLimitedTiming {
        profile: sol.profile,
        rate_n_per_s,
        s,
        a: sol.a,
        b: sol.b,
        durations_s: sol.durations_s,
        topp2_duration_s: sol.topp2_duration_s,
    })
}

/// The dense check of the tension rates: finite differences of the tensions recomputed from the
/// model ([`FastModel`]) at evenly spaced times, `(T(t_{j+1}) - T(t_j)) / dt` against `R`.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct RateCheck {
    pub samples: usize,
    /// The bound checked against, N/s.
    pub rate_max_n_per_s: f64,
    /// Largest `|dT_i/dt|` per cable, N/s, with its time and path coordinate.
    pub rate_abs_max_n_per_s: Vec<f64>,
    pub time_of_max_s: Vec<f64>,
    pub l_of_max: Vec<f64>,
    /// Every difference within `R (1 + RATE_TOLERANCE)`?
    pub ok: bool,
}

impl RateCheck {
    /// The largest rate over the cables, N/s, and its cable (0-based; the first of equals; a NaN
    /// rate is passed over, as `f64::max` does).
    pub fn worst(&self) -> (f64, usize) {
        self.rate_abs_max_n_per_s
            .iter()
            .enumerate()
            .fold(
                (f64::NEG_INFINITY, 0),
                |(w, wi), (i, &r)| if r > w { (r, i) } else { (w, wi) },
            )
    }
}

/// [`RateCheck`] of a profile on `samples` evenly spaced times.
pub fn check_rate<P: Path + ?Sized>(
    model: &FastModel,
    path: &P,
    profile: &Profile,
    samples: usize,
    rate_max_n_per_s: f64,
    bounds: TensionBounds,
) -> RateCheck {
    let n = samples.max(2);
    let tf = profile.duration();
    let dt = tf / (n - 1) as f64;
    let m = model.cable_count();
    let mut c = RateCheck {
        samples: n,
        rate_max_n_per_s,
        rate_abs_max_n_per_s: vec![0.0; m],
        time_of_max_s: vec![0.0; m],
        l_of_max: vec![0.0; m],
        ok: true,
    };
    let mut cursor = Cursor::default();
    let mut prev: Option<Vec<f64>> = None;
    let mut loads = model.loads_buffer();
    for k in 0..n {
        let t = if k == n - 1 { tf } else { dt * k as f64 };
        let p = sample_with(path, profile, t, &mut cursor);
        if model.loads_into(p.x, p.xd, p.xdd, bounds, &mut loads).is_err() {
            c.ok = false;
            break;
        }
        if let Some(pt) = &prev {
            for (i, before) in pt.iter().enumerate() {
                let rate = ((loads.tension_n[i] - before) / dt).abs();
                if rate > c.rate_abs_max_n_per_s[i] {
                    c.rate_abs_max_n_per_s[i] = rate;
                    c.time_of_max_s[i] = t - dt / 2.0;
                    c.l_of_max[i] = p.l;
                }
            }
        }
        match &mut prev {
            Some(pt) => pt.copy_from_slice(&loads.tension_n),
            None => prev = Some(loads.tension_n.clone()),
        }
    }
    let lim = rate_max_n_per_s * (1.0 + RATE_TOLERANCE);
    if c.rate_abs_max_n_per_s.iter().any(|r| r.is_nan() || *r > lim) {
        c.ok = false;
    }
    c
}

/// Slow `raw` down until its dense rate check passes: `lambda = max |dT/dt| / R` per round (a
/// tension `T = g(s) + T_dyn` has `dT/dt = g' sd / lambda + (dT_dyn/dt) / lambda^3` after slowing
/// down by `lambda`, so one round nearly always does; at most 8). Returns the profile and the
/// total scale.
pub fn rate_repair<P: Path + ?Sized>(
    model: &FastModel,
    path: &P,
    raw: Profile,
    samples: usize,
    rate_max_n_per_s: f64,
    bounds: TensionBounds,
) -> (Profile, f64) {
    let mut p = raw;
    let mut scale = 1.0;
    for _ in 0..8 {
        let c = check_rate(model, path, &p, samples, rate_max_n_per_s, bounds);
        let worst = c.worst().0;
        if c.ok || !worst.is_finite() {
            break;
        }
        let lambda = worst / rate_max_n_per_s * (1.0 + 1e-6);
        p = p.time_scaled(lambda);
        scale *= lambda;
    }
    (p, scale)
}

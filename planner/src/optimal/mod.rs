//! Time-optimal timing of a path for the robot (TOPP-RA on the planning grid, see [`crate::toppra`]).
//!
//! At each grid point, with `x = sd^2` and `u = sdd`:
//!
//! * tensions (eq. 4 along the path): the grid point's tension rows ([`crate::constraints::TensionRow`]):
//!   `tension_min <= a_i u + b_i x + d_i <= tension_max` per cable, or the wrench zonotope's facets
//!   for a robot with more cables than degrees of freedom;
//! * motor torques (rigid-cable pulley model, [`crate::actuation`]):
//!   `|A_i u + B_i x + C_i + k_i sd| <= motor_torque_max_nm` (with more cables than degrees of
//!   freedom, for the minimum-norm tensions about the middle of the bounds, which the exact
//!   distribution equals wherever no cable is at a bound; the dense verification checks the torques
//!   of the exact distribution). The viscous term `k_i sd = k_i sqrt(x)`
//!   is not linear in `x`; it is replaced by sound linear bounds valid on `0 <= x <= x_m` (chord
//!   below, tangent above, [`TorqueCoefficients::viscous_envelope`]), where `x_m` is the tension-only
//!   maximum velocity curve at that point (capped by the speed limit): every feasible profile has
//!   `x <= x_m`, and `x <= x_m` is also imposed explicitly, so the linear constraint implies the true
//!   one (conservative by at most `|k_i| sqrt(x_m) / 2`, about 2e-3 N m on the reference robot);
//! * optional `x <= ld_lim^2` and `|u| <= acceleration_limit`.
//!
//! Between grid points: with `u` constant on an interval of length `h`, a tension or torque
//! `f(s) = a(s) u + b(s) x(s) + c(s)` (with `x` linear in `s`) is nearly quadratic, so it stays
//! above `min(f_k, f_{k+1}) - max(0, f'') h^2 / 8` and below `max(..) + max(0, -f'') h^2 / 8`, with
//! `f'' = a'' u + b'' x_mid + 4 b' u + c''` linear in `(u, x)`. After solving, every interval where
//! this correction at the solution's `(u_k, x_k)` exceeds [`GRID_MARGIN`] gets the rows
//! `f_end - f'' h^2 / 8` within the bounds at both of its ends (curvatures from second differences
//! of the grid coefficients, never across a path breakpoint), which with the plain rows implies the
//! bound inside to second order, and the problem is solved again (a few rounds at most; none on
//! fine grids, where the corrections are far below the margin).

mod diagnose;

use crate::actuation::{CableRates, Drive, TorqueCoefficients};
use crate::constraints::GridPoint;
use crate::curvature::Curvature;
use crate::drive_rows::torque_rows;
use crate::error::PlanError;
use crate::profile::TableProfile;
use crate::quintic::Binding;
use crate::settings::{PlanRequest, SpeedLimit};
use crate::toppra::{self, Discretization, LinearConstraint, Problem, Solution};
use diagnose::diagnose;
use serde::Serialize;
use taut_robot::{Robot, TensionBounds};

/// A row's tag is `kind | index`: the kind in the bits above [`TAG_INDEX_BITS`].
pub const TAG_INDEX_BITS: u32 = 24;
/// Tag of the tension row of cable `i` is `TAG_TENSION + i`.
pub const TAG_TENSION: u32 = 0;
/// Tag of the torque rows of motor `i` is `TAG_TORQUE + i`.
pub const TAG_TORQUE: u32 = 1 << TAG_INDEX_BITS;
/// Tag of the path acceleration row.
pub const TAG_ACCELERATION: u32 = 2 << TAG_INDEX_BITS;
/// Tag of the wrench-facet row of cable `j` (a robot with more cables than degrees of freedom) is
/// `TAG_FACET + j`.
pub const TAG_FACET: u32 = 3 << TAG_INDEX_BITS;

/// The tag of tension row `row` of a grid point.
pub fn tension_tag(row: &crate::constraints::TensionRow, facets: bool) -> u32 {
    if facets {
        TAG_FACET + row.cable as u32
    } else {
        TAG_TENSION + row.cable as u32
    }
}

/// The fraction of their range by which the grid's rows are tightened.
pub use crate::constraints::GRID_MARGIN;

/// A limit of the time-optimal problem.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Serialize)]
#[serde(tag = "limit", rename_all = "snake_case")]
pub enum Limit {
    /// `tau_i = tension_min` (cable 1-based).
    TensionMin { cable: usize },
    /// `tau_i = tension_max`.
    TensionMax { cable: usize },
    /// `u_i = +motor_torque_max_nm` (motor 1-based).
    TorqueMax { motor: usize },
    /// `u_i = -motor_torque_max_nm`.
    TorqueMin { motor: usize },
    /// `ld = ld_lim`.
    Speed,
    /// `ldd = +acceleration_limit`.
    AccelerationMax,
    /// `ldd = -acceleration_limit`.
    AccelerationMin,
    /// The wrench reaches the lower side of the zonotope facet parallel to cable `cable`
    /// (1-based; the other cables at their bounds).
    FacetLow { cable: usize },
    /// The upper side of that facet.
    FacetHigh { cable: usize },
}

impl Limit {
    /// The coarse class reported as a plan's `binding`.
    pub fn binding(&self) -> Binding {
        match self {
            Limit::TensionMin { .. }
            | Limit::TensionMax { .. }
            | Limit::FacetLow { .. }
            | Limit::FacetHigh { .. } => Binding::Tension,
            Limit::TorqueMax { .. } | Limit::TorqueMin { .. } => Binding::Torque,
            Limit::Speed => Binding::Velocity,
            Limit::AccelerationMax | Limit::AccelerationMin => Binding::Acceleration,
        }
    }

    fn from_tag(tag: u32, at_hi: bool) -> Option<Limit> {
        let kind = tag & !((1 << TAG_INDEX_BITS) - 1);
        let index = (tag & ((1 << TAG_INDEX_BITS) - 1)) as usize + 1;
        Some(match (kind, at_hi) {
            (TAG_TENSION, false) => Limit::TensionMin { cable: index },
            (TAG_TENSION, true) => Limit::TensionMax { cable: index },
            (TAG_TORQUE, true) => Limit::TorqueMax { motor: index },
            (TAG_TORQUE, false) => Limit::TorqueMin { motor: index },
            (TAG_ACCELERATION, true) => Limit::AccelerationMax,
            (TAG_ACCELERATION, false) => Limit::AccelerationMin,
            (TAG_FACET, false) => Limit::FacetLow { cable: index },
            (TAG_FACET, true) => Limit::FacetHigh { cable: index },
            _ => return None,
        })
    }
}

impl std::fmt::Display for Limit {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Limit::TensionMin { cable } => write!(f, "cable {cable} at tension_min"),
            Limit::TensionMax { cable } => write!(f, "cable {cable} at tension_max"),
            Limit::TorqueMax { motor } => write!(f, "motor {motor} at +motor_torque_max"),
            Limit::TorqueMin { motor } => write!(f, "motor {motor} at -motor_torque_max"),
            Limit::Speed => f.write_str("speed limit"),
            Limit::AccelerationMax => f.write_str("+acceleration_limit"),
            Limit::AccelerationMin => f.write_str("-acceleration_limit"),
            Limit::FacetLow { cable } | Limit::FacetHigh { cable } => write!(
                f,
                "the wrench facet parallel to cable {cable} (the other cables at their tension bounds)"
            ),
        }
    }
}

/// A stretch of the path where a limit is active in the time-optimal profile.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct ActiveLimit {
    #[serde(flatten)]
    pub limit: Limit,
    /// Path coordinates where it starts and ends being active.
    pub l_from: f64,
    pub l_to: f64,
}

/// What the time-optimal problem includes.
#[derive(Debug, Clone, PartialEq)]
pub struct OptimalLimits {
    pub bounds: TensionBounds,
    /// `ld <= ld_lim` (path units/s), if any.
    pub speed_limit: Option<f64>,
    /// `|ldd| <= acceleration_limit` (path units/s^2), if any.
    pub acceleration_limit: Option<f64>,
    /// Motor torque limits, if included.
    pub drives: Option<Vec<Drive>>,
}

/// The limits of the time-optimal problem for a request.
pub fn optimal_limits(robot: &Robot, req: &PlanRequest) -> OptimalLimits {
    OptimalLimits {
        bounds: req.bounds,
        speed_limit: match req.speed_limit {
            SpeedLimit::Value(v) => Some(v),
            SpeedLimit::Auto => None,
        },
        acceleration_limit: req.settings.acceleration_limit,
        drives: req.settings.motor_torque_limits.then(|| Drive::of(robot)),
    }
}

/// The time-optimal profile and what decides it.
#[derive(Debug, Clone, PartialEq)]
pub struct Optimal {
    pub solution: Solution,
    pub profile: TableProfile,
    /// The limit class active over the longest time.
    pub binding: Binding,
    pub active: Vec<ActiveLimit>,
}

/// The constraints of the robot at the grid points as a [`Problem`] (without the curvature rows,
/// which [`time_optimal`] adds where its solution needs them).
pub fn build_problem(grid: &[GridPoint], rates: &[CableRates], limits: &OptimalLimits) -> Problem {
    let m = grid.first().map_or(0, |g| g.coeff.d.len());
    let n_rows = grid.first().map_or(0, |g| g.rows.len());
    let rows = n_rows
        + if limits.drives.is_some() { 2 * m } else { 0 }
        + usize::from(limits.acceleration_limit.is_some());
    let mut p = Problem::with_capacity(grid.len(), rows, Discretization::Interpolation);
    let x_speed = limits.speed_limit.map(|v| v * v).unwrap_or(f64::INFINITY);
    let mut proj = toppra::Projector::default();
    let mut tension: Vec<LinearConstraint> = Vec::with_capacity(n_rows + 1);
    for (g, r) in grid.iter().zip(rates) {
        tension.clear();
        tension.extend(g.rows.iter().map(|row| tightened(row, g.facets)));
        // the tension-only maximum velocity curve bounds x for the viscous envelope
        let mut x_max = x_speed;
        if let Some(drives) = &limits.drives {
            let mvc = proj.max_x(&tension, x_speed).unwrap_or(0.0);
            let mut x_m = mvc.min(x_speed);
            if !x_m.is_finite() {
                // nothing bounds the speed here: cap it (sound, since imposed explicitly)
                x_m = 1e8;
            }
            x_max = x_m;
            p.push_point(g.l, x_max);
            for t in &tension {
                p.push_constraint(*t);
            }
            let coeffs: Vec<TorqueCoefficients> = drives
                .iter()
                .enumerate()
                .map(|(i, d)| TorqueCoefficients::new(d, &g.coeff, r, i))
                .collect();
            for row in torque_rows(&coeffs, drives, x_m, TAG_TORQUE) {
                p.push_constraint(row);
            }
        } else {
            p.push_point(g.l, x_max);
            for t in &tension {
                p.push_constraint(*t);
            }
        }
        if let Some(acc) = limits.acceleration_limit {
            p.push_constraint(LinearConstraint::acceleration(acc, TAG_ACCELERATION));
        }
    }
    p
}

/// A tension row as a constraint of the problem, tightened by [`GRID_MARGIN`] of its range.
fn tightened(row: &crate::constraints::TensionRow, facets: bool) -> LinearConstraint {
    let margin = GRID_MARGIN * (row.hi - row.lo);
    LinearConstraint {
        a: row.a,
        b: row.b,
        c: row.c,
        lo: row.lo + margin,
        hi: row.hi - margin,
        tag: tension_tag(row, facets),
    }
}

/// Time-optimal, rest-to-rest timing of the grid's path.
pub fn time_optimal(
    grid: &[GridPoint],
    rates: &[CableRates],
    limits: &OptimalLimits,
    breakpoints: &[f64],
    unit: &'static str,
) -> Result<Optimal, PlanError> {
    let mut problem = build_problem(grid, rates, limits);
    let mut sol = toppra::solve(&problem, 0.0, 0.0).map_err(|e| diagnose(&problem, grid, limits, unit, e))?;
    // between grid points: add the curvature-corrected rows where the solution needs them, re-solve
    let curvature = Curvature::new(grid, rates, limits.drives.as_deref(), problem.s(), breakpoints);
    // the margin and bounds of each quantity of the curvature rows (tension rows, then torques) on
    // the interval starting at grid point k (the facet rows' bounds change along the path)
    let quantity_bounds = |k: usize| -> (Vec<f64>, Vec<(f64, f64, u32)>) {
        let g = &grid[k];
        let mut margins = Vec::new();
        let mut bounds = Vec::new();
        for row in &g.rows {
            let c = tightened(row, g.facets);
            margins.push(GRID_MARGIN * (row.hi - row.lo));
            bounds.push((c.lo, c.hi, c.tag));
        }
        for (i, d) in limits.drives.iter().flatten().enumerate() {
            let tq = d.torque_max_nm * (1.0 - GRID_MARGIN);
            margins.push(GRID_MARGIN * d.torque_max_nm);
            bounds.push((-tq, tq, TAG_TORQUE + i as u32));
        }
        (margins, bounds)
    };
    let mut with_rows = vec![false; sol.u.len()];
    let s = problem.s().to_vec();
    for _ in 0..4 {
        let mut highest = None;
        for k in 0..sol.u.len() {
            let h = s[k + 1] - s[k];
            if with_rows[k] {
                continue;
            }
            let (margins, bounds) = quantity_bounds(k);
            if curvature.needed(k, h, sol.u[k], sol.x[k], &margins) {
                curvature.add_rows(&mut problem, k, h, &bounds);
                with_rows[k] = true;
                highest = Some(k);
            }
        }
        let Some(from) = highest else {
            break;
        };
        // only the controllable sets at and below the highest changed interval change
        let mut sets = std::mem::take(&mut sol.controllable);
        toppra::update_controllable_sets(&problem, &mut sets, from)
            .map_err(|e| diagnose(&problem, grid, limits, unit, e))?;
        sol = toppra::forward_pass(&problem, &sets, 0.0)
            .map_err(|e| diagnose(&problem, grid, limits, unit, e))?;
    }
    // a stall (two consecutive zero speeds inside the path) cannot be timed
    for (k, g) in grid.iter().enumerate().take(sol.u.len()) {
        if sol.x[k] + sol.x[k + 1] <= 0.0 {
            return Err(PlanError::NoTiming {
                l: g.l,
                unit,
                point: g.x,
                what: "the path cannot be traversed at a positive speed here".into(),
                suggestion: "relax the binding limits near this point".into(),
            });
        }
    }
    let ld: Vec<f64> = sol.x.iter().map(|x| x.max(0.0).sqrt()).collect();
    let profile = TableProfile::from_speeds(problem.s().to_vec(), ld);
    let (binding, active) = active_limits(&problem, &sol, &profile, limits);
    Ok(Optimal {
        solution: sol,
        profile,
        binding,
        active,
    })
}

/// Runs of active limits along the path and the class active over the longest time.
fn active_limits(
    problem: &Problem,
    sol: &Solution,
    profile: &TableProfile,
    limits: &OptimalLimits,
) -> (Binding, Vec<ActiveLimit>) {
    let s = problem.s();
    let x_speed = limits.speed_limit.map(|v| v * v).unwrap_or(f64::INFINITY);
    let mut runs: Vec<ActiveLimit> = Vec::new();
    // time with each binding class active: velocity, acceleration, tension, torque
    let mut time = [0.0f64; 4];
    let mut open: Vec<Limit> = Vec::new();
    let mut now: Vec<Limit> = Vec::new();
    let mut buf = Vec::new();
    for k in 0..sol.u.len() {
        buf.clear();
        toppra::active_constraints(problem, sol, k, 1e-7, &mut buf);
        now.clear();
        now.extend(buf.iter().filter_map(|&(tag, hi)| Limit::from_tag(tag, hi)));
        if sol.x[k].max(sol.x[k + 1]) >= x_speed * (1.0 - 1e-9) {
            now.push(Limit::Speed);
        }
        now.sort();
        now.dedup();
        let dt = profile.time_s[k + 1] - profile.time_s[k];
        for c in [
            Binding::Velocity,
            Binding::Acceleration,
            Binding::Tension,
            Binding::Torque,
        ] {
            if now.iter().any(|l| l.binding() == c) {
                time[c as usize] += dt;
            }
        }
        for l in &now {
            if open.contains(l) {
                if let Some(r) = runs.iter_mut().rev().find(|r| r.limit == *l) {
                    r.l_to = s[k + 1];
                }
            } else {
                runs.push(ActiveLimit {
                    limit: *l,
                    l_from: s[k],
                    l_to: s[k + 1],
                });
            }
        }
        std::mem::swap(&mut open, &mut now);
    }
    runs.sort_by(|a, b| a.l_from.total_cmp(&b.l_from));
    let classes = [
        Binding::Velocity,
        Binding::Acceleration,
        Binding::Tension,
        Binding::Torque,
    ];
    let mut best = Binding::Tension;
    let mut best_t = -1.0;
    for c in classes {
        if time[c as usize] > best_t {
            best_t = time[c as usize];
            best = c;
        }
    }
    (best, runs)
}

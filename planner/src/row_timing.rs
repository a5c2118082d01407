//! The timings of a payload on one pose path piece, rest to rest, from its rows at the grid
//! points (a rigid body's wrench facets, a chain's tension rows, each motor's torque) as
//! [`LinearConstraint`]s in `(sdd, sd^2)`: TOPP-RA ([`crate::toppra`]) for the time-optimal
//! timing, or the closed-form shortest quintic on the same rows ([`crate::quintic_rows`]), and
//! the limits active along them. The payload gives the rows and names its own limits
//! ([`RunLimit`]); the coordinates here are the piece's.

use crate::actuation::{Drive, TorqueCoefficients};
use crate::constraints::GRID_MARGIN;
use crate::drive_rows::{torque_rows, viscous_range, TAG_TORQUE};
use crate::pose_limits::{push_run, LimitRun, PoseLimits, RunLimit};
use crate::profile::{Profile, TableProfile};
use crate::quintic_rows::{shortest_quintic, QuinticDecider, QuinticFailure};
use crate::toppra::{self, Discretization, LinearConstraint, Problem, Projector};

/// The tag of the acceleration row (the payload's rows carry tags below [`TAG_TORQUE`]).
pub(crate) const TAG_ACCELERATION: u32 = u32::MAX;

/// Why a piece cannot be timed: where (m, on the piece) and what.
pub(crate) type TimingFailure = (f64, String);

/// A piece's timing and the limits active along it (on the piece's coordinate), or why not.
pub(crate) type Timed<L, E = TimingFailure> = Result<(Profile, Vec<LimitRun<L>>), E>;

/// The rows of one piece at its grid points (the payload's tightened by [`GRID_MARGIN`] of their
/// ranges, [`tightened`]), with the drives' torque rows if given, and the bound on `sd^2` each
/// point needs (infinite without drives: their viscous term's envelope holds below it).
pub(crate) struct RowGrid {
    pub s: Vec<f64>,
    pub rows: Vec<Vec<LinearConstraint>>,
    pub x_max: Vec<f64>,
    /// Whether the rows include the drives' torques.
    pub drives: bool,
}

/// A row tightened by [`GRID_MARGIN`] of its range at each side.
pub(crate) fn tightened(r: LinearConstraint) -> LinearConstraint {
    let margin = GRID_MARGIN * (r.hi - r.lo);
    LinearConstraint {
        lo: r.lo + margin,
        hi: r.hi - margin,
        ..r
    }
}

/// A grid point's rows and, with the drives, their torque coefficients.
pub(crate) type PointRows = (Vec<LinearConstraint>, Option<Vec<TorqueCoefficients>>);

/// The grid at the coordinates `s`: `point(s_k)` gives the payload's (tightened) rows there
/// and, with `drives`, the drives' torque coefficients; their torque rows hold up to the point's
/// tension-only maximum velocity curve, which the point's speed is then held below, as is
/// `sd <= speed_limit`.
pub(crate) fn row_grid<E>(
    s: Vec<f64>,
    drives: Option<&[Drive]>,
    speed_limit: Option<f64>,
    mut point: impl FnMut(f64) -> Result<PointRows, E>,
) -> Result<RowGrid, E> {
    let x_speed = speed_limit.map_or(f64::INFINITY, |v| v * v);
    let mut proj = Projector::default();
    let mut rows = Vec::with_capacity(s.len());
    let mut x_max = Vec::with_capacity(s.len());
    for &sk in &s {
        let (mut here, coeffs) = point(sk)?;
        let mut x_here = f64::INFINITY;
        if let (Some(drives), Some(coeffs)) = (drives, coeffs) {
            // the viscous envelope holds on 0 <= sd^2 <= x_m, which is imposed
            x_here = viscous_range(&mut proj, &here, &coeffs, drives, x_speed);
            here.extend(torque_rows(&coeffs, drives, x_here, TAG_TORQUE));
        }
        rows.push(here);
        x_max.push(x_here);
    }
    Ok(RowGrid {
        s,
        rows,
        x_max,
        drives: drives.is_some(),
    })
}

/// The limit of the row tagged `tag` at grid point `k`: the acceleration, a motor's torque, or
/// the payload's own (`row_limit`).
fn limit_of<L: RunLimit>(row_limit: &impl Fn(usize, u32, bool) -> L, k: usize, tag: u32, upper: bool) -> L {
    if tag == TAG_ACCELERATION {
        L::acceleration()
    } else if tag >= TAG_TORQUE {
        L::torque((tag - TAG_TORQUE) as usize, upper)
    } else {
        row_limit(k, tag, upper)
    }
}

/// The time-optimal rest-to-rest profile of one piece on `grid` and the limits active along it
/// (`row_limit` names the payload's rows); `empty` says why a point admits no speed at all.
pub(crate) fn time_optimal<L: RunLimit>(
    grid: &RowGrid,
    limits: &PoseLimits,
    empty: &str,
    row_limit: impl Fn(usize, u32, bool) -> L,
) -> Timed<L> {
    let x_max = limits.speed_limit.map_or(f64::INFINITY, |v| v * v);
    let mut p = Problem::with_capacity(
        grid.s.len(),
        grid.rows[0].len() + 1,
        Discretization::Interpolation,
    );
    for (k, &sk) in grid.s.iter().enumerate() {
        p.push_point(sk, x_max.min(grid.x_max[k]));
        for r in &grid.rows[k] {
            p.push_constraint(*r);
        }
        if let Some(acc) = limits.acceleration_limit {
            p.push_constraint(LinearConstraint::acceleration(acc, TAG_ACCELERATION));
        }
    }
    let sol = toppra::solve(&p, 0.0, 0.0).map_err(|e| {
        let at = |k: usize| grid.s[k.min(grid.s.len() - 1)];
        match e {
            toppra::Infeasibility::Empty { index } => (at(index), empty.to_string()),
            toppra::Infeasibility::Unbounded { index } => (
                at(index),
                "nothing bounds the path acceleration here (set an acceleration limit)".to_string(),
            ),
            other => (0.0, format!("time-optimal timing failed: {other:?}")),
        }
    })?;
    for k in 0..sol.u.len() {
        if sol.x[k] + sol.x[k + 1] <= 0.0 {
            return Err((
                grid.s[k],
                "the path cannot be traversed at a positive speed here".into(),
            ));
        }
    }
    let ld: Vec<f64> = sol.x.iter().map(|x| x.max(0.0).sqrt()).collect();
    let profile = TableProfile::from_speeds(grid.s.clone(), ld);
    let mut runs = Vec::new();
    let mut buf = Vec::new();
    for k in 0..sol.u.len() {
        buf.clear();
        toppra::active_constraints(&p, &sol, k, 1e-7, &mut buf);
        buf.sort();
        buf.dedup();
        for &(tag, upper) in &buf {
            push_run(
                &mut runs,
                limit_of(&row_limit, k, tag, upper),
                grid.s[k],
                grid.s[k + 1],
            );
        }
        if sol.x[k].max(sol.x[k + 1]) >= x_max * (1.0 - 1e-9) {
            push_run(&mut runs, L::speed(), grid.s[k], grid.s[k + 1]);
        }
    }
    Ok((Profile::Table(profile), runs))
}

/// The shortest rest-to-rest quintic `s = L sigma(t / tf)` of one piece meeting every row at
/// every grid point, the speed and the acceleration limit (every row is
/// `c + mu (a L sigma'' + b L^2 sigma'^2)` with `mu = 1 / tf^2`, so the largest admissible `mu`
/// is in closed form), and what decides its duration; `at_rest` says why a point cannot be held
/// at rest.
pub(crate) fn quintic<L: RunLimit>(
    grid: &RowGrid,
    limits: &PoseLimits,
    at_rest: &str,
    row_limit: impl Fn(usize, u32, bool) -> L,
) -> Timed<L> {
    let (q, decided) = shortest_quintic(&grid.s, &grid.rows, limits.speed_limit, limits.acceleration_limit)
        .map_err(|f| match f {
            QuinticFailure::AtRest { point } => (grid.s[point], at_rest.to_string()),
            QuinticFailure::Unbounded { point } => (
                grid.s[point],
                "the quintic's duration is unbounded (nothing limits the motion) or zero: set a speed or acceleration limit"
                    .into(),
            ),
        })?;
    let (limit, at) = match decided {
        QuinticDecider::Speed => (L::speed(), 0.0),
        QuinticDecider::Acceleration => (L::acceleration(), 0.0),
        QuinticDecider::Row { point, tag, upper } => (limit_of(&row_limit, point, tag, upper), grid.s[point]),
    };
    let binding = LimitRun {
        limit,
        s_from: at,
        s_to: at,
    };
    Ok((Profile::Quintic(q), vec![binding]))
}

//! The timings of a rigid body on one pose path piece, rest to rest: the wrench facets at the
//! grid points as [`LinearConstraint`]s in `(sdd, sd^2)`, then TOPP-RA ([`crate::toppra`]) for
//! the time-optimal timing, or the closed-form shortest quintic on the same rows.
//!
//! At a grid point with pose `q(s)`, `q'`, `q''` the wrench is `w = a sdd + b sd^2 + c`
//! ([`Body::path_wrench`]) and each facet of the wrench zonotope with normal `nu` is one row
//! `lo <= (nu . a) sdd + (nu . b) sd^2 + nu . c <= hi` ([`Body::wrench_rows`]), tightened by
//! [`GRID_MARGIN`] of its range as the point payload's rows are. With the drives, each motor's
//! torque is two more rows ([`crate::body_drives`]), valid up to the point's tension-only maximum
//! velocity curve, which the point's speed is then held below.
//!
//! The quintic `s = L sigma(tau)`, `tau = t / tf`, has `sd = L sigma'(tau) / tf` and
//! `sdd = L sigma''(tau) / tf^2` at the grid point where `sigma(tau_k) = s_k / L`: each row is
//! `c + mu (a L sigma'' + b L^2 sigma'^2)` with `mu = 1 / tf^2`, linear in `mu`, so the shortest
//! `tf` that meets every row at every grid point is in closed form (the largest admissible `mu`).

use crate::actuation::Drive;
use crate::body_drives::{torque_coefficients, torque_rows, viscous_range, TAG_TORQUE};
use crate::constraints::grid_coordinates;
use crate::optimal::GRID_MARGIN;
use crate::pose_path::PosePath;
use crate::profile::{Profile, TableProfile};
use crate::quintic_rows::{shortest_quintic, QuinticDecider, QuinticFailure};
use crate::toppra::{self, Discretization, LinearConstraint, Problem, Projector};
use nalgebra::Vector3;
use serde::Serialize;
use taut_robot::body::{Body, BodyError};

/// What limits a body's timing.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
#[serde(tag = "kind", rename_all = "lowercase")]
pub enum BodyLimit {
    /// A facet of the wrench zonotope: parallel to the generators of `cables` (0-based), normal
    /// `normal` (force, force, moment components), at its upper (`upper`) or lower side.
    Facet {
        cables: [usize; 2],
        normal: [f64; 3],
        upper: bool,
    },
    /// The speed limit on the path coordinate.
    Speed,
    /// The acceleration limit on the path coordinate.
    Acceleration,
    /// The torque limit of the drive of cable `motor` (0-based), `+motor_torque_max_nm`
    /// (`upper`) or `-motor_torque_max_nm`.
    Torque { motor: usize, upper: bool },
    /// The tension rate bound (the rate-limited timing: over the whole piece).
    TensionRate,
}

/// A limit active over `[s_from, s_to]` (m, on the piece).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct BodyBinding {
    pub limit: BodyLimit,
    pub s_from: f64,
    pub s_to: f64,
}

/// The limits of a body's timing besides the tensions.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BodyLimits {
    /// `|sd| <= speed_limit` (m/s in the pose coordinate), if any.
    pub speed_limit: Option<f64>,
    /// `|sdd| <= acceleration_limit` (m/s^2), if any.
    pub acceleration_limit: Option<f64>,
    /// Grid points per piece (>= 3).
    pub grid_points: usize,
}

/// The tag of the acceleration row; facet rows carry `i * m + j` for cables `i < j`.
const TAG_ACCELERATION: u32 = u32::MAX;

/// The grid points: their coordinates, rows (with the facets' normals, for reporting) and the
/// bound on `sd^2` each needs (infinite without drives).
pub(crate) struct BodyGrid {
    pub s: Vec<f64>,
    pub rows: Vec<Vec<LinearConstraint>>,
    pub normals: Vec<Vec<Vector3<f64>>>,
    pub x_max: Vec<f64>,
    /// Whether the rows include the drives' torques.
    pub drives: bool,
}

/// The wrench rows at the grid points of `path` (tightened), with the torque rows of `drives`
/// if given, for `sd <= speed_limit`; or where the cables do not span the freedom or cannot hold
/// the body at rest at an end.
pub(crate) fn body_grid(
    body: &Body,
    path: &PosePath,
    n: usize,
    drives: Option<&[Drive]>,
    speed_limit: Option<f64>,
) -> Result<BodyGrid, (f64, BodyError)> {
    let x_speed = speed_limit.map_or(f64::INFINITY, |v| v * v);
    let mut proj = Projector::default();
    let m = body.cable_count() as u32;
    let s = grid_coordinates(path.length(), n.max(3), &path.breakpoints());
    let mut rows = Vec::with_capacity(s.len());
    let mut normals = Vec::with_capacity(s.len());
    let mut x_max = Vec::with_capacity(s.len());
    for &sk in &s {
        let p = path.at(sk);
        let pw = body.path_wrench(p.q, p.dq, p.ddq);
        let facet_rows = body.wrench_rows(p.q, &pw).map_err(|e| (sk, e))?;
        // the body rests at both ends: the static wrench must be feasible there (inside, the
        // rows' acceleration term could hide that at a grid end)
        let at_end = sk == s[0] || sk == s[s.len() - 1];
        if at_end && facet_rows.iter().any(|r| !(r.c >= r.lo && r.c <= r.hi)) {
            let b = body.robot.limits;
            return Err((
                sk,
                BodyError::Infeasible {
                    pose: p.q,
                    wrench: pw.c.map(|v| if v.abs() < 1e-12 { 0.0 } else { v }),
                    min_n: b.min_n(),
                    max_n: b.max_n(),
                },
            ));
        }
        let mut here = Vec::with_capacity(facet_rows.len());
        let mut nus = Vec::with_capacity(facet_rows.len());
        for r in facet_rows {
            let margin = GRID_MARGIN * (r.hi - r.lo);
            here.push(LinearConstraint {
                a: r.a,
                b: r.b,
                c: r.c,
                lo: r.lo + margin,
                hi: r.hi - margin,
                tag: r.cables[0] as u32 * m + r.cables[1] as u32,
            });
            nus.push(r.normal);
        }
        let mut x_here = f64::INFINITY;
        if let Some(drives) = drives {
            // the viscous envelope holds on 0 <= sd^2 <= x_m, which is imposed
            let coeffs = torque_coefficients(body, drives, (p.q, p.dq, p.ddq), &pw)
                .ok_or_else(|| (sk, singular(body, p.q)))?;
            let x_m = viscous_range(&mut proj, &here, &coeffs, drives, x_speed);
            x_here = x_m;
            let torque = torque_rows(&coeffs, drives, x_m);
            nus.extend(torque.iter().map(|_| Vector3::zeros()));
            here.extend(torque);
        }
        rows.push(here);
        normals.push(nus);
        x_max.push(x_here);
    }
    Ok(BodyGrid {
        s,
        rows,
        normals,
        x_max,
        drives: drives.is_some(),
    })
}

/// The error of a pose where the cables do not span the freedom.
fn singular(body: &Body, q: Vector3<f64>) -> BodyError {
    body.spanning_structure_matrix(q)
        .err()
        .unwrap_or(BodyError::Singular {
            pose: q,
            sigma_min: 0.0,
        })
}

impl BodyGrid {
    fn limit(&self, k: usize, tag: u32, upper: bool, m: usize) -> BodyLimit {
        if tag == TAG_ACCELERATION {
            return BodyLimit::Acceleration;
        }
        if tag >= TAG_TORQUE {
            return BodyLimit::Torque {
                motor: (tag - TAG_TORQUE) as usize,
                upper,
            };
        }
        let (i, j) = ((tag as usize) / m, (tag as usize) % m);
        let nu = self.rows[k]
            .iter()
            .zip(&self.normals[k])
            .find(|(r, _)| r.tag == tag)
            .map_or(Vector3::zeros(), |(_, n)| *n);
        BodyLimit::Facet {
            cables: [i, j],
            normal: [nu.x, nu.y, nu.z],
            upper,
        }
    }
}

/// Append `limit` over `[a, b]` to `runs`, extending a run of the same limit that ends at `a`.
fn push_run(runs: &mut Vec<BodyBinding>, limit: BodyLimit, a: f64, b: f64) {
    let same = |l: &BodyLimit| match (l, &limit) {
        (
            BodyLimit::Facet {
                cables: c1,
                upper: u1,
                ..
            },
            BodyLimit::Facet {
                cables: c2,
                upper: u2,
                ..
            },
        ) => c1 == c2 && u1 == u2,
        (BodyLimit::Torque { motor: m1, upper: u1 }, BodyLimit::Torque { motor: m2, upper: u2 }) => {
            m1 == m2 && u1 == u2
        }
        (x, y) => std::mem::discriminant(x) == std::mem::discriminant(y),
    };
    if let Some(r) = runs.iter_mut().rev().find(|r| same(&r.limit) && r.s_to == a) {
        r.s_to = b;
    } else {
        runs.push(BodyBinding {
            limit,
            s_from: a,
            s_to: b,
        });
    }
}

/// Why a piece cannot be timed: where and what.
pub(crate) type TimingFailure = (f64, String);

/// The time-optimal rest-to-rest profile of one piece and the limits active along it.
pub(crate) fn time_optimal(
    body: &Body,
    grid: &BodyGrid,
    limits: &BodyLimits,
) -> Result<(Profile, Vec<BodyBinding>), TimingFailure> {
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
            toppra::Infeasibility::Empty { index } => (
                at(index),
                if grid.drives {
                    "no tensions within the bounds and motor torques within motor_torque_max_nm hold the body here at any speed (the static wrench is outside the wrench-feasible set, or its static torques beyond the drives' limits)".to_string()
                } else {
                    "no tensions within the bounds hold the body here at any speed (the static wrench is outside the wrench-feasible set)".to_string()
                },
            ),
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
    let m = body.cable_count();
    let mut runs = Vec::new();
    let mut buf = Vec::new();
    for k in 0..sol.u.len() {
        buf.clear();
        toppra::active_constraints(&p, &sol, k, 1e-7, &mut buf);
        buf.sort();
        buf.dedup();
        for &(tag, upper) in &buf {
            push_run(&mut runs, grid.limit(k, tag, upper, m), grid.s[k], grid.s[k + 1]);
        }
        if sol.x[k].max(sol.x[k + 1]) >= x_max * (1.0 - 1e-9) {
            push_run(&mut runs, BodyLimit::Speed, grid.s[k], grid.s[k + 1]);
        }
    }
    Ok((Profile::Table(profile), runs))
}

/// The shortest rest-to-rest quintic of one piece meeting every row at every grid point, the
/// speed and the acceleration limit, and what decides its duration.
pub(crate) fn quintic(
    grid: &BodyGrid,
    body: &Body,
    limits: &BodyLimits,
) -> Result<(Profile, Vec<BodyBinding>), TimingFailure> {
    let m = body.cable_count();
    let (q, decided) = shortest_quintic(&grid.s, &grid.rows, limits.speed_limit, limits.acceleration_limit)
        .map_err(|f| match f {
            QuinticFailure::AtRest { point } => (
                grid.s[point],
                "no tensions within the bounds (and motor torques within their limits) hold the body here at rest"
                    .into(),
            ),
            QuinticFailure::Unbounded { point } => (
                grid.s[point],
                "the quintic's duration is unbounded (nothing limits the motion) or zero: set a speed or acceleration limit"
                    .into(),
            ),
        })?;
    let (limit, at) = match decided {
        QuinticDecider::Speed => (BodyLimit::Speed, 0.0),
        QuinticDecider::Acceleration => (BodyLimit::Acceleration, 0.0),
        QuinticDecider::Row { point, tag, upper } => (grid.limit(point, tag, upper, m), grid.s[point]),
    };
    let binding = BodyBinding {
        limit,
        s_from: at,
        s_to: at,
    };
    Ok((Profile::Quintic(q), vec![binding]))
}

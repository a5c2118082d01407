//! The timings of a rigid body on one pose path piece, rest to rest: the wrench facets at the
//! grid points as [`LinearConstraint`]s in `(sdd, sd^2)`, then TOPP-RA ([`crate::toppra`]) for
//! the time-optimal timing, or the closed-form shortest quintic on the same rows
//! ([`crate::row_timing`], any payload's).
//!
//! At a grid point with pose `q(s)`, `q'`, `q''` the wrench is `w = a sdd + b sd^2 + c`
//! ([`Body::path_wrench`]) and each facet of the wrench zonotope with normal `nu` is one row
//! `lo <= (nu . a) sdd + (nu . b) sd^2 + nu . c <= hi` ([`Body::wrench_rows`]), tightened by
//! [`crate::optimal::GRID_MARGIN`] of its range as the point payload's rows are. With the drives, each motor's
//! torque is two more rows ([`crate::body_drives`]), valid up to the point's tension-only maximum
//! velocity curve, which the point's speed is then held below.
//!
//! The quintic `s = L sigma(tau)`, `tau = t / tf`, has `sd = L sigma'(tau) / tf` and
//! `sdd = L sigma''(tau) / tf^2` at the grid point where `sigma(tau_k) = s_k / L`: each row is
//! `c + mu (a L sigma'' + b L^2 sigma'^2)` with `mu = 1 / tf^2`, linear in `mu`, so the shortest
//! `tf` that meets every row at every grid point is in closed form (the largest admissible `mu`).

use crate::actuation::Drive;
use crate::body_drives::torque_coefficients;
use crate::constraints::grid_coordinates;
use crate::pose_limits::{LimitRun, PoseLimits, RunLimit};
use crate::pose_path::PosePath;
use crate::row_timing::{self, row_grid, RowGrid, Timed};
use crate::toppra::LinearConstraint;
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

impl RunLimit for BodyLimit {
    fn speed() -> Self {
        BodyLimit::Speed
    }
    fn acceleration() -> Self {
        BodyLimit::Acceleration
    }
    fn torque(motor: usize, upper: bool) -> Self {
        BodyLimit::Torque { motor, upper }
    }
    fn tension_rate() -> Self {
        BodyLimit::TensionRate
    }
    /// A facet continues a run of the same cables and side whatever its normal.
    fn same_run(&self, other: &Self) -> bool {
        match (self, other) {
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
        }
    }
}

/// A limit active over `[s_from, s_to]` (m).
pub type BodyBinding = LimitRun<BodyLimit>;

/// The limits of a body's timing besides the tensions.
pub type BodyLimits = PoseLimits;

/// The grid points: their rows ([`RowGrid`]; facet rows carry `i * m + j` for cables `i < j`)
/// with the facets' normals, for reporting.
pub(crate) struct BodyGrid {
    pub rows: RowGrid,
    pub normals: Vec<Vec<Vector3<f64>>>,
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
    let m = body.cable_count() as u32;
    let s = grid_coordinates(path.length(), n.max(3), &path.breakpoints());
    let (first, last) = (s[0], s[s.len() - 1]);
    let mut normals = Vec::with_capacity(s.len());
    let rows = row_grid(s, drives, speed_limit, |sk| {
        let p = path.at(sk);
        let pw = body.path_wrench(p.q, p.dq, p.ddq);
        let facet_rows = body.wrench_rows(p.q, &pw).map_err(|e| (sk, e))?;
        // the body rests at both ends: the static wrench must be feasible there (inside, the
        // rows' acceleration term could hide that at a grid end)
        let at_end = sk == first || sk == last;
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
            here.push(row_timing::tightened(LinearConstraint {
                a: r.a,
                b: r.b,
                c: r.c,
                lo: r.lo,
                hi: r.hi,
                tag: r.cables[0] as u32 * m + r.cables[1] as u32,
            }));
            nus.push(r.normal);
        }
        let coeffs = match drives {
            Some(drives) => {
                let c = torque_coefficients(body, drives, (p.q, p.dq, p.ddq), &pw)
                    .ok_or_else(|| (sk, singular(body, p.q)))?;
                // two torque rows per drive, without a normal
                nus.extend((0..2 * drives.len()).map(|_| Vector3::zeros()));
                Some(c)
            }
            None => None,
        };
        normals.push(nus);
        Ok((here, coeffs))
    })?;
    Ok(BodyGrid { rows, normals })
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
    /// The facet of the row tagged `tag` at grid point `k`, of a body with `m` cables.
    fn facet(&self, k: usize, tag: u32, upper: bool, m: usize) -> BodyLimit {
        let (i, j) = ((tag as usize) / m, (tag as usize) % m);
        let nu = self.rows.rows[k]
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

/// The time-optimal rest-to-rest profile of one piece and the limits active along it.
pub(crate) fn time_optimal(body: &Body, grid: &BodyGrid, limits: &PoseLimits) -> Timed<BodyLimit> {
    let m = body.cable_count();
    let empty = if grid.rows.drives {
        "no tensions within the bounds and motor torques within motor_torque_max_nm hold the body here at any speed (the static wrench is outside the wrench-feasible set, or its static torques beyond the drives' limits)"
    } else {
        "no tensions within the bounds hold the body here at any speed (the static wrench is outside the wrench-feasible set)"
    };
    row_timing::time_optimal(&grid.rows, limits, empty, |k, tag, upper| {
        grid.facet(k, tag, upper, m)
    })
}

/// The shortest rest-to-rest quintic of one piece meeting every row at every grid point, the
/// speed and the acceleration limit, and what decides its duration.
pub(crate) fn quintic(grid: &BodyGrid, body: &Body, limits: &PoseLimits) -> Timed<BodyLimit> {
    let m = body.cable_count();
    row_timing::quintic(
        &grid.rows,
        limits,
        "no tensions within the bounds (and motor torques within their limits) hold the body here at rest",
        |k, tag, upper| grid.facet(k, tag, upper, m),
    )
}

//! The planning grid and the wrench rows along a path: the facet rows
//! `lo_j <= m (n_j . x') sdd + m (n_j . x'') sd^2 - m n_j . g <= hi_j` at every grid point,
//! tightened by the margin and checked at rest, as a TOPP-RA [`Problem`].

use super::error::PlanarPlanError;
use super::settings::{check_settings, PlanarSettings};
use crate::path::Path;
use crate::toppra::{Discretization, Infeasibility, LinearConstraint, Problem};
use taut_robot::planar::{PlanarRobot, WrenchRow};

/// The planning grid: `n` uniform points on `[0, L]` and the path's breakpoints.
pub fn planar_grid<P: Path + ?Sized>(path: &P, n: usize) -> Vec<f64> {
    let len = path.length();
    let mut s: Vec<f64> = (0..n).map(|k| len * k as f64 / (n - 1) as f64).collect();
    s.extend(path.breakpoints().into_iter().filter(|b| *b > 0.0 && *b < len));
    s.sort_by(f64::total_cmp);
    s.dedup_by(|a, b| (*a - *b).abs() <= 1e-12 * len.max(1.0));
    s
}

/// The wrench along a path of a free point payload: `M (x' sdd + x'' sd^2 - g)`.
pub(super) fn point_mass_wrench(
    robot: &PlanarRobot,
    dx: nalgebra::Vector2<f64>,
    ddx: nalgebra::Vector2<f64>,
) -> taut_robot::PathWrench {
    let m = robot.params.payload.mass_kg;
    taut_robot::PathWrench {
        a: m * dx,
        b: m * ddx,
        c: -m * robot.gravity(),
    }
}

/// Breakpoints where the tangent `x'` jumps (corners).
pub(super) fn corners<P: Path + ?Sized>(path: &P) -> Vec<f64> {
    let len = path.length();
    let eps = 1e-9 * len.max(1.0);
    path.breakpoints()
        .into_iter()
        .filter(|&b| {
            (path.at(b - eps).dx - path.at(b + eps).dx).norm() > 1e-6 * path.at(b).dx.norm().max(1e-12)
        })
        .collect()
}

/// The wrench rows of every grid point, tightened by the margin, checked at rest.
pub(super) fn grid_rows<P: Path + ?Sized>(
    robot: &PlanarRobot,
    path: &P,
    grid: &[f64],
    margin: f64,
) -> Result<Vec<Vec<WrenchRow>>, PlanarPlanError> {
    let b = robot.params.limits;
    let shrink = margin * b.span_n();
    let mut out = Vec::with_capacity(grid.len());
    let corner = corners(path);
    let eps = 1e-9 * path.length().max(1.0);
    for &s in grid {
        let p = path.at(s);
        if robot.is_degenerate(p.x) {
            return Err(PlanarPlanError::Degenerate { s, point: p.x });
        }
        let mut rows = robot.wrench_rows(p.x, &point_mass_wrench(robot, p.dx, p.ddx));
        if corner.iter().any(|c| (c - s).abs() <= eps) {
            // at a corner (at rest) the arriving motion has the earlier piece's tangent: its rows too
            let before = path.at(s - eps);
            rows.extend(robot.wrench_rows(p.x, &point_mass_wrench(robot, before.dx, before.ddx)));
        }
        // the slabs of the zonotope of the tightened bounds [t_min + d, t_max - d]: same centre,
        // half-width (r - d) sum |n . u_i| = half-width x (1 - d / r)
        let keep = (1.0 - shrink / (0.5 * b.span_n())).max(0.0);
        for r in rows.iter_mut() {
            let (centre, half) = (0.5 * (r.lo + r.hi), 0.5 * (r.hi - r.lo));
            r.lo = centre - half * keep;
            r.hi = centre + half * keep;
        }
        // at rest: c within every slab
        if let Some((cable, excess_n)) = rows
            .iter()
            .map(|r| (r.cable, r.excess(r.c)))
            .filter(|(_, e)| *e > 0.0)
            .max_by(|a, b| a.1.total_cmp(&b.1))
        {
            return Err(PlanarPlanError::OutsideWorkspace {
                s,
                point: p.x,
                cable: cable.min(robot.cable_count() - 1),
                excess_n,
                min_n: b.min_n(),
                max_n: b.max_n(),
            });
        }
        out.push(rows);
    }
    Ok(out)
}

/// The TOPP-RA problem of a path for a planar robot: at every grid point `s_k` the wrench rows
/// (tag = cable), `sd^2 <= speed_limit^2`, and rest (`sd = 0`) at corners.
pub fn wrench_problem<P: Path + ?Sized>(
    robot: &PlanarRobot,
    path: &P,
    settings: &PlanarSettings,
) -> Result<Problem, PlanarPlanError> {
    check_settings(settings)?;
    let grid = planar_grid(path, settings.grid_points);
    let rows = grid_rows(robot, path, &grid, settings.margin)?;
    let corner = corners(path);
    let x_speed = settings.speed_limit.map(|v| v * v).unwrap_or(f64::INFINITY);
    let mut p = Problem::with_capacity(grid.len(), robot.cable_count() + 1, Discretization::Interpolation);
    for (&s, rows) in grid.iter().zip(&rows) {
        let at_corner = corner
            .iter()
            .any(|c| (c - s).abs() <= 1e-9 * path.length().max(1.0));
        p.push_point(s, if at_corner { 0.0 } else { x_speed });
        for r in rows {
            p.push_constraint(LinearConstraint {
                a: r.a,
                b: r.b,
                c: r.c,
                lo: r.lo,
                hi: r.hi,
                tag: r.cable as u32,
            });
        }
    }
    Ok(p)
}

/// A TOPP-RA failure in words, with the grid point and its `s`.
pub(super) fn describe(e: Infeasibility, s: &[f64]) -> String {
    match e {
        Infeasibility::Malformed { index } => format!(
            "malformed problem at grid point {index} (s = {:.4})",
            s[index.min(s.len() - 1)]
        ),
        Infeasibility::Empty { index } => format!(
            "no speed is controllable at grid point {index} (s = {:.4})",
            s[index]
        ),
        Infeasibility::Start { x_start, lo, hi } => format!("start speed^2 {x_start} outside [{lo}, {hi}]"),
        Infeasibility::End { x_end, x_max } => format!("end speed^2 {x_end} above {x_max}"),
        Infeasibility::Unbounded { index } => {
            format!(
                "nothing bounds the path acceleration at grid point {index} (s = {:.4}): set a speed limit",
                s[index]
            )
        }
    }
}

//! Why the time-optimal problem has no solution: where, which cable or motor, which bound, and
//! what would work (the [`PlanError::NoTiming`] of [`super::time_optimal`]).

use super::{Limit, OptimalLimits, GRID_MARGIN};
use crate::constraints::GridPoint;
use crate::error::PlanError;
use crate::toppra::{Infeasibility, Problem};

/// Explain an infeasible problem: where, which cable or motor, which bound, what would work.
pub(super) fn diagnose(
    problem: &Problem,
    grid: &[GridPoint],
    limits: &OptimalLimits,
    unit: &'static str,
    e: Infeasibility,
) -> PlanError {
    let k = match e {
        Infeasibility::Empty { index } => index,
        Infeasibility::Malformed { index } | Infeasibility::Unbounded { index } => index,
        Infeasibility::Start { .. } => 0,
        Infeasibility::End { .. } => grid.len() - 1,
    };
    // a motor that cannot even hold the payload at rest somewhere: name the first such point and
    // the torque that would do along the whole path
    if let Some(drives) = &limits.drives {
        for (i, d) in drives.iter().enumerate() {
            let t_max = d.torque_max_nm * (1.0 - GRID_MARGIN);
            let mut first = None;
            let mut worst = (0.0f64, 0usize);
            for (j, g) in grid.iter().enumerate() {
                let c = (d.radius_m * g.coeff.d[i]).abs();
                if c >= t_max && first.is_none() {
                    first = Some(j);
                }
                if c > worst.0 {
                    worst = (c, j);
                }
            }
            if let Some(j) = first {
                let g = &grid[j];
                return PlanError::NoTiming {
                    l: g.l,
                    unit,
                    point: g.x,
                    what: format!(
                        "motor {m} cannot hold the payload at rest: static torque r_{m} d_{m} = {:.4} N m \
                         (static tension of cable {m} {:.3} N) exceeds motor_torque_max_nm = {} N m",
                        d.radius_m * g.coeff.d[i],
                        g.coeff.d[i],
                        d.torque_max_nm,
                        m = i + 1
                    ),
                    suggestion: format!(
                        "raise cables[{i}].motor_torque_max_nm above {:.4} N m (the largest static torque on \
                         this path, at l = {:.4} {unit}), or keep the path where the static tension of cable {} \
                         stays below {:.3} N",
                        worst.0,
                        grid[worst.1].l,
                        i + 1,
                        t_max / d.radius_m
                    ),
                };
            }
        }
    }
    let g = &grid[k.min(grid.len() - 1)];
    let (what, suggestion) = match e {
        Infeasibility::Start { x_start, lo, hi } => (
            format!(
                "the start speed {:.4} {unit}/s is outside the controllable speeds [{:.4}, {:.4}] {unit}/s",
                x_start.sqrt(),
                lo.sqrt(),
                hi.sqrt()
            ),
            "start from a speed inside that range".to_string(),
        ),
        Infeasibility::End { x_end, x_max } => (
            format!(
                "the end speed {:.4} {unit}/s exceeds the largest admissible {:.4} {unit}/s",
                x_end.sqrt(),
                x_max.sqrt()
            ),
            "end at a lower speed".to_string(),
        ),
        Infeasibility::Unbounded { .. } => (
            "nothing bounds the path acceleration here".to_string(),
            "set planner.acceleration_limit or a path speed limit".to_string(),
        ),
        Infeasibility::Malformed { .. } => (
            "the model gave non-finite coefficients here".to_string(),
            "move the path away from this point".to_string(),
        ),
        Infeasibility::Empty { .. } => {
            let rows = problem.constraints(k.min(problem.len() - 1));
            let worst = rows
                .iter()
                .filter_map(|r| {
                    let v = r.c;
                    let over = (v - r.hi).max(r.lo - v);
                    Limit::from_tag(r.tag, v > r.hi).map(|l| (l, over))
                })
                .max_by(|a, b| a.1.total_cmp(&b.1));
            (
                format!(
                    "no speed profile can pass this point (the controllable set is empty); the tightest \
                     limit here is {}",
                    worst.map(|w| w.0.to_string()).unwrap_or_else(|| "unknown".into())
                ),
                "relax that limit near this point or refine planner.grid_points".to_string(),
            )
        }
    };
    PlanError::NoTiming {
        l: g.l,
        unit,
        point: g.x,
        what,
        suggestion,
    }
}

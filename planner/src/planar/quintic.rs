//! The rest-to-rest quintic's smallest admissible time in closed form: every row is
//! `lo - c <= lambda (a U_k + b X_k) <= hi - c` in `lambda = 1 / tf^2`, so
//! `tf = 1 / sqrt(lambda_max)` (see [`crate::planar`]).

use super::error::PlanarPlanError;
use super::problem::{corners, grid_rows, planar_grid};
use super::settings::{check_settings, PlanarSettings};
use crate::path::Path;
use taut_robot::planar::PlanarRobot;

/// `p(tau) = 10 tau^3 - 15 tau^4 + 6 tau^5` and its first two derivatives.
fn quintic_shape(tau: f64) -> (f64, f64, f64) {
    let (t2, t3) = (tau * tau, tau * tau * tau);
    (
        10.0 * t3 - 15.0 * t3 * tau + 6.0 * t3 * t2,
        30.0 * t2 - 60.0 * t3 + 30.0 * t2 * t2,
        60.0 * tau - 180.0 * t2 + 120.0 * t3,
    )
}

/// `tau` in `[0, 1]` with `p(tau) = q` (`p` increasing): bisection to machine precision.
fn quintic_tau(q: f64) -> f64 {
    let (mut lo, mut hi) = (0.0f64, 1.0f64);
    for _ in 0..60 {
        let mid = 0.5 * (lo + hi);
        if quintic_shape(mid).0 < q {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    0.5 * (lo + hi)
}

/// The smallest `tf` of the rest-to-rest quintic whose `(sdd, sd^2)` keeps every wrench row and
/// the speed limit at every grid point: `tf = 1 / sqrt(lambda_max)` (see the module doc of [`crate::planar`]), and the
/// bounds on `lambda = 1/tf^2` of each row.
pub fn quintic_min_time<P: Path + ?Sized>(
    robot: &PlanarRobot,
    path: &P,
    settings: &PlanarSettings,
) -> Result<f64, PlanarPlanError> {
    check_settings(settings)?;
    if let Some(&s) = corners(path).first() {
        return Err(PlanarPlanError::Corner { s });
    }
    let len = path.length();
    let grid = planar_grid(path, settings.grid_points);
    let rows = grid_rows(robot, path, &grid, settings.margin)?;
    let mut lambda_max = f64::INFINITY;
    for (&s, rows) in grid.iter().zip(&rows) {
        let (_, dp, ddp) = quintic_shape(quintic_tau(s / len));
        let (uu, xx) = (len * ddp, (len * dp).powi(2));
        for r in rows {
            let d = r.a * uu + r.b * xx;
            if d > 0.0 {
                lambda_max = lambda_max.min((r.hi - r.c) / d);
            } else if d < 0.0 {
                lambda_max = lambda_max.min((r.lo - r.c) / d);
            }
        }
    }
    // the speed limit on the quintic's peak speed 15 L / (8 tf) (at tf / 2, maybe between grid points)
    if let Some(v) = settings.speed_limit {
        lambda_max = lambda_max.min((8.0 * v / (15.0 * len)).powi(2));
    }
    if !lambda_max.is_finite() {
        return Err(PlanarPlanError::Toppra {
            what: "nothing bounds the quintic's time: set a speed limit".into(),
        });
    }
    Ok(1.0 / lambda_max.sqrt())
}

//! Tensions from a wrench, for the world's static start and the controller's command: the unique
//! tensions of eq. 4 for a robot with as many cables as degrees of freedom, the exact tension
//! distribution (the robot crate's `distribute_exact`, the planner's too) for a redundant one.

use crate::error::SimError;
use nalgebra::{DMatrix, DVector, Vector2};
use taut_robot::Robot;

/// The wrench the cables must supply for the motion `(x, xd, xdd)`, N: `M (xdd - g)` for a free
/// payload ([`Robot::payload_wrench`]), `M_x xdd - N_S (J^-1 xd)^2 + w_0` with the arm
/// ([`taut_robot::DynamicTerms::required_wrench`]).
pub fn required_wrench(
    robot: &Robot,
    x: Vector2<f64>,
    xd: Vector2<f64>,
    xdd: Vector2<f64>,
) -> Result<Vector2<f64>, SimError> {
    Ok(match robot.arm() {
        None => robot.payload_wrench(xdd),
        Some(_) => robot.dynamics(x)?.required_wrench(xd, xdd),
    })
}

/// The tensions that hold the payload at rest at `x0`, N: `d` of eq. 4 (`robot.static_tensions`)
/// when the tensions are unique, the exact distribution of the static wrench within the bounds
/// when the robot is redundant. An error naming the point where no taut cables can hold it.
pub fn static_tensions(robot: &Robot, x0: Vector2<f64>) -> Result<Vec<f64>, SimError> {
    let outside = |why: String| {
        SimError::Reference(format!(
            "start point ({:.4}, {:.4}) m is outside the static equilibrium workspace: {why}",
            x0.x, x0.y
        ))
    };
    if robot.is_redundant() {
        let w = required_wrench(robot, x0, Vector2::zeros(), Vector2::zeros())?;
        let t = robot
            .distribute_exact(x0, w)
            .map_err(|e| outside(e.to_string()))?;
        return Ok(t.iter().copied().collect());
    }
    let d = robot.static_tensions(x0)?;
    if d.iter().any(|&t| t < 0.0) {
        let list: Vec<String> = d.iter().map(|t| format!("{t:.3}")).collect();
        return Err(outside(format!(
            "static tensions ({}) N, so no taut cables can hold it at rest",
            list.join(", ")
        )));
    }
    Ok(d.iter().copied().collect())
}

/// Tensions for the wrench `w` at `x` on a redundant robot, written to `out`: the exact
/// distribution (the QP `min |T - T_mid|` on `W T = w` within the bounds,
/// [`Robot::distribute_exact`]) floored at `floor`, or, where no tensions within the bounds give
/// `w` (a reference too fast for the cables), the minimum-norm `T_mid + W^+ (w - W T_mid)`
/// clamped to `[max(t_min, floor), t_max]` (the cables that would have to push go slack).
/// Returns whether that fallback was used.
pub fn distribute(robot: &Robot, x: Vector2<f64>, w: Vector2<f64>, floor: f64, out: &mut [f64]) -> bool {
    match robot.distribute_exact(x, w) {
        Ok(t) => {
            for (o, v) in out.iter_mut().zip(t.iter()) {
                *o = v.max(floor);
            }
            false
        }
        Err(_) => {
            let b = robot.params.limits;
            let (lo, hi) = (b.min_n().max(floor), b.max_n());
            let mid = 0.5 * (b.min_n() + b.max_n());
            let wm: DMatrix<f64> = robot.structure_matrix(x);
            let tm = DVector::from_element(wm.ncols(), mid);
            let t = match (&wm * wm.transpose()).try_inverse() {
                Some(inv) => {
                    let r = DVector::from_column_slice(w.as_slice()) - &wm * &tm;
                    &tm + wm.transpose() * (inv * r)
                }
                None => tm,
            };
            for (o, v) in out.iter_mut().zip(t.iter()) {
                *o = v.clamp(lo, hi.max(lo));
            }
            true
        }
    }
}

//! Smooth timing: continuous acceleration and bounded jerk, close to the time-optimal profile.
//!
//! The smooth profile is [`SmoothProfile`] (with the other profiles): the causal moving average,
//! over a window `w`, of the time-optimal table profile. This file chooses `w` ([`window_for`]; by
//! default the cables' longest natural period along the path, [`natural_period`]).

use crate::path::Path;
use crate::profile::{SmoothProfile, TableProfile};
use nalgebra::Matrix2;
use taut_robot::Robot;

/// Fallback averaging window as a fraction of the time-optimal duration, when the cables' natural
/// period cannot be computed.
pub const DEFAULT_WINDOW_FRACTION: f64 = 0.1;

/// Points along the path where the natural period is evaluated.
const PERIOD_SAMPLES: usize = 33;

/// The longest natural period of the payload on its elastic cables along the path, s: at each of
/// 33 evenly spaced points the slowest mode of `K v = omega^2 M v`, with the stiffness
/// `K = sum_i k_i e_i e_i^T` over the cables, `k_i = E A_i / (l_i + l_route_i)` (drive pulleys
/// held still; the pretension's geometric stiffness left out) and the
/// payload's apparent mass `M = M_payload I - I_S` (eq. 2, the arm's inertia felt at the tip).
/// `None` if the model is undefined somewhere.
pub fn natural_period<P: Path + ?Sized>(robot: &Robot, path: &P) -> Option<f64> {
    let mut longest = 0.0f64;
    for k in 0..PERIOD_SAMPLES {
        let s = path.length() * k as f64 / (PERIOD_SAMPLES - 1) as f64;
        let t = robot.dynamics(path.at(s).x).ok()?;
        let mass = Matrix2::identity() * robot.params.payload.mass_kg - t.i_s;
        let mut stiff = Matrix2::zeros();
        for i in 0..robot.cable_count() {
            let c = &robot.params.cables[i];
            let ki = c.axial_rigidity_n() / (t.cables.length_m[i] + c.route_length_m);
            stiff += t.cables.unit[i] * t.cables.unit[i].transpose() * ki;
        }
        // omega^2 are the eigenvalues of M^-1 K (real, positive: both matrices are SPD)
        let m = mass.try_inverse()? * stiff;
        let (tr, det) = (m.trace(), m.determinant());
        let w2_min = tr / 2.0 - (tr * tr / 4.0 - det).max(0.0).sqrt();
        if !(w2_min > 0.0 && w2_min.is_finite()) {
            return None;
        }
        longest = longest.max(2.0 * std::f64::consts::PI / w2_min.sqrt());
    }
    Some(longest)
}

/// The averaging window: `smooth_window_s` if set; else `(max ldd* - min ldd*) / jerk_limit` (the
/// range including the rest outside, 0), which bounds the jerk by `jerk_limit`; else the longest
/// natural period of the cables (`period`), so that every acceleration step of the time-optimal
/// profile becomes a ramp lasting one period, which leaves no residual vibration in that mode
/// (input shaping); else [`DEFAULT_WINDOW_FRACTION`] of the base duration.
pub fn window_for(
    base: &TableProfile,
    window_s: Option<f64>,
    jerk_limit: Option<f64>,
    period: Option<f64>,
) -> f64 {
    if let Some(w) = window_s {
        return w;
    }
    if let Some(j) = jerk_limit {
        let hi = base.ldd.iter().fold(0.0f64, |m, a| m.max(*a));
        let lo = base.ldd.iter().fold(0.0f64, |m, a| m.min(*a));
        return ((hi - lo) / j).max(1e-9 * base.duration());
    }
    match period {
        Some(p) => p,
        None => DEFAULT_WINDOW_FRACTION * base.duration(),
    }
}

/// The smooth timing: the moving average of the time-optimal profile `base` over the window of
/// [`window_for`] (then verified and repaired by the planner like every timing).
pub fn smooth_timing<P: Path + ?Sized>(
    robot: &Robot,
    path: &P,
    base: TableProfile,
    window_s: Option<f64>,
    jerk_limit: Option<f64>,
) -> SmoothProfile {
    let period = if window_s.is_none() && jerk_limit.is_none() {
        natural_period(robot, path)
    } else {
        None
    };
    let w = window_for(&base, window_s, jerk_limit, period);
    SmoothProfile::new(base, w)
}

//! Smooth timing: continuous acceleration and bounded jerk, close to the time-optimal profile.
//!
//! The smooth profile is the causal moving average, over a window `w`, of a rest-to-rest table
//! profile `l*(t)` (piecewise-constant acceleration, duration `T`), held at rest outside `[0, T]`:
//!
//! `l(t) = (1/w) int_{t-w}^{t} l*(tau) dtau = (P(t) - P(t - w)) / w`, with `P' = l*`,
//! `ld(t) = (l*(t) - l*(t - w)) / w`, `ldd(t) = (ld*(t) - ld*(t - w)) / w`,
//! `l'''(t) = (ldd*(t) - ldd*(t - w)) / w`,
//!
//! for `t` in `[0, T + w]`. All four are exact closed forms (`P` is piecewise cubic). `ldd` is
//! continuous (a difference of the continuous `ld*`), it starts and ends at 0, and the jerk is
//! piecewise constant, bounded by `(max ldd* - min ldd*) / w`. Averaging preserves constant bounds:
//! `0 <= ld <= max ld*` and `min ldd* <= ldd <= max ldd*`. Tensions are not preserved exactly (they
//! depend on where the payload is), which is what the planner's verification and repair handle.

use crate::actuation::CableRates;
use crate::constraints::GridPoint;
use crate::error::PlanError;
use crate::fastmodel::FastModel;
use crate::optimal::{Optimal, OptimalLimits};
use crate::path::Path;
use crate::plan::PlanRequest;
use crate::profile::{Profile, TableProfile};
use crate::verify::VerifyOptions;
use nalgebra::Matrix2;
use taut_robot::Robot;

/// Fallback averaging window as a fraction of the time-optimal duration, when the cables' natural
/// period cannot be computed.
pub const DEFAULT_WINDOW_FRACTION: f64 = 0.1;

/// Points along the path where the natural period is evaluated.
const PERIOD_SAMPLES: usize = 33;

/// A moving average of a rest-to-rest table profile (see the module documentation).
#[derive(Debug, Clone, PartialEq)]
pub struct SmoothProfile {
    /// The profile being averaged, rest to rest.
    pub base: TableProfile,
    /// The averaging window `w`, s (> 0).
    pub window_s: f64,
    /// `int_0^{t_k} l*` at the knots of `base`.
    prefix: Vec<f64>,
}

impl SmoothProfile {
    /// Average `base` (which must start and end at rest) over `window_s > 0`.
    pub fn new(base: TableProfile, window_s: f64) -> Self {
        let prefix = base.prefix_integrals();
        SmoothProfile {
            base,
            window_s,
            prefix,
        }
    }

    /// `T + w`, s.
    pub fn duration(&self) -> f64 {
        self.base.duration() + self.window_s
    }

    /// `(l, ld, ldd)` at `t`: at rest before 0 and after the end (and for NaN).
    pub fn eval(&self, t: f64) -> (f64, f64, f64) {
        self.eval_with(t, &mut 0, &mut 0)
    }

    /// [`SmoothProfile::eval`] with interval hints for `t` and `t - w`.
    pub(crate) fn eval_with(&self, t: f64, h1: &mut usize, h0: &mut usize) -> (f64, f64, f64) {
        let n = self.base.l.len();
        if n == 0 {
            return (0.0, 0.0, 0.0);
        }
        if t.is_nan() || t <= 0.0 {
            return (self.base.l[0], 0.0, 0.0);
        }
        if t >= self.duration() {
            return (self.base.l[n - 1], 0.0, 0.0);
        }
        let w = self.window_s;
        let (l1, v1, _) = self.base.eval_hint(t, h1);
        let (l0, v0, _) = self.base.eval_hint(t - w, h0);
        let p1 = self.base.integral(&self.prefix, t, h1);
        let p0 = self.base.integral(&self.prefix, t - w, h0);
        ((p1 - p0) / w, (l1 - l0) / w, (v1 - v0) / w)
    }

    /// `l'''(t) = (ldd*(t) - ldd*(t - w)) / w` (right-continuous).
    pub fn jerk(&self, t: f64) -> f64 {
        if t.is_nan() || t < 0.0 || t >= self.duration() {
            return 0.0;
        }
        (self.base.eval(t).2 - self.base.eval(t - self.window_s).2) / self.window_s
    }

    /// The largest `|l'''|`: the jerk is constant between consecutive breakpoints `t_k` and
    /// `t_k + w`, so it is evaluated at the midpoint of each such piece.
    pub fn jerk_max(&self) -> f64 {
        let w = self.window_s;
        let mut b: Vec<f64> = self.base.time_s.iter().flat_map(|&t| [t, t + w]).collect();
        b.sort_by(f64::total_cmp);
        b.windows(2)
            .filter(|p| p[1] > p[0])
            .map(|p| self.jerk(0.5 * (p[0] + p[1])).abs())
            .fold(0.0, f64::max)
    }

    /// The same motion `lambda` times slower.
    pub fn time_scaled(&self, lambda: f64) -> SmoothProfile {
        SmoothProfile::new(self.base.time_scaled(lambda), self.window_s * lambda)
    }
}

/// The longest natural period of the payload on its elastic cables along the path, s: at each of
/// 33 evenly spaced points the slowest mode of `K v = omega^2 M v`, with the stiffness
/// `K = sum_i k_i e_i e_i^T`, `k_i = E A_i / (l_i + l_route_i)` (drive pulleys held still) and the
/// payload's apparent mass `M = M_payload I - I_S` (eq. 2, the arm's inertia felt at the tip).
/// `None` if the model is undefined somewhere.
pub fn natural_period<P: Path + ?Sized>(robot: &Robot, path: &P) -> Option<f64> {
    let mut longest = 0.0f64;
    for k in 0..PERIOD_SAMPLES {
        let s = path.length() * k as f64 / (PERIOD_SAMPLES - 1) as f64;
        let t = robot.dynamics(path.at(s).x).ok()?;
        let mass = Matrix2::identity() * robot.params.payload.mass_kg - t.i_s;
        let mut stiff = Matrix2::zeros();
        for i in 0..2 {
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

/// The smooth timing: the moving average of the time-optimal profile (then verified and repaired
/// by the planner like every timing).
#[allow(clippy::too_many_arguments)]
pub fn smooth_timing<P: Path + ?Sized>(
    robot: &Robot,
    model: &FastModel,
    path: &P,
    grid: &[GridPoint],
    rates: &[CableRates],
    limits: &OptimalLimits,
    opt: &Optimal,
    req: &PlanRequest,
    opts: &VerifyOptions,
) -> Result<Profile, PlanError> {
    let _ = (model, grid, rates, limits, opts);
    let base = opt.profile.clone();
    let period = if req.settings.smooth_window_s.is_none() && req.settings.jerk_limit.is_none() {
        natural_period(robot, path)
    } else {
        None
    };
    let w = window_for(
        &base,
        req.settings.smooth_window_s,
        req.settings.jerk_limit,
        period,
    );
    Ok(Profile::Smooth(SmoothProfile::new(base, w)))
}

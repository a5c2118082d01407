//! Rest-to-rest quintic timing (docs/model.md section 4, eq. 9-10):
//! `l(t) = b3 t^3 + b4 t^4 + b5 t^5`, `b3 = 10 L/tf^3`, `b4 = -15 L/tf^4`, `b5 = 6 L/tf^5`,
//! and the search for the speed limit that minimises its time ([`auto_speed_limit`]).

use crate::constraints::{self, CriticalAcceleration, Envelope, GridPoint};
use crate::error::PlanError;
use crate::path::Path;
use crate::settings::{PlanRequest, SpeedLimit};

/// A quintic profile covering `length` in `tf_s`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Quintic {
    pub length: f64,
    pub tf_s: f64,
}

impl Quintic {
    /// `(l, ld, ldd)` at time `t` (clamped to `[0, tf]`: at rest outside).
    pub fn eval(&self, t: f64) -> (f64, f64, f64) {
        let tf = self.tf_s;
        let l = self.length;
        if t <= 0.0 {
            return (0.0, 0.0, 0.0);
        }
        if t >= tf {
            return (l, 0.0, 0.0);
        }
        let tau = t / tf;
        let (t2, t3) = (tau * tau, tau * tau * tau);
        let pos = l * (10.0 * t3 - 15.0 * t3 * tau + 6.0 * t3 * t2);
        let vel = l / tf * (30.0 * t2 - 60.0 * t3 + 30.0 * t2 * t2);
        let acc = l / (tf * tf) * (60.0 * tau - 180.0 * t2 + 120.0 * t3);
        (pos, vel, acc)
    }

    /// Jerk `l'''(t)`.
    pub fn jerk(&self, t: f64) -> f64 {
        if t <= 0.0 || t >= self.tf_s {
            return 0.0;
        }
        let tau = t / self.tf_s;
        self.length / self.tf_s.powi(3) * (60.0 - 360.0 * tau + 360.0 * tau * tau)
    }

    /// Peak speed `15 L / (8 tf)`, at `tf/2`.
    pub fn peak_speed(&self) -> f64 {
        15.0 * self.length / (8.0 * self.tf_s)
    }

    /// Peak acceleration magnitude `10 L / (sqrt(3) tf^2)`.
    pub fn peak_acceleration(&self) -> f64 {
        10.0 * self.length / (3f64.sqrt() * self.tf_s * self.tf_s)
    }

    /// Eq. 10: `tf = max( sqrt(10 L / (sqrt(3) ldd_max)), 15 L / (8 ld_lim) )`, and which term decides.
    pub fn min_time(length: f64, ldd_max: f64, ld_lim: f64) -> (f64, Binding) {
        let t_acc = (10.0 * length / (3f64.sqrt() * ldd_max)).sqrt();
        let t_vel = 15.0 * length / (8.0 * ld_lim);
        if t_acc >= t_vel {
            (t_acc, Binding::Acceleration)
        } else {
            (t_vel, Binding::Velocity)
        }
    }
}

/// Which bound decides the minimum time.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize)]
#[serde(rename_all = "lowercase")]
pub enum Binding {
    Velocity,
    Acceleration,
    /// A tension constraint of the time-optimal method.
    Tension,
    /// A motor torque constraint of the time-optimal method.
    Torque,
    /// The rate-limited timing (the tension rate bound with the tension bounds; listed last, the
    /// time-optimal timing indexes the first four).
    TensionRate,
}

impl std::fmt::Display for Binding {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(match self {
            Binding::Velocity => "velocity",
            Binding::Acceleration => "acceleration",
            Binding::Tension => "tension",
            Binding::TensionRate => "tension-rate",
            Binding::Torque => "torque",
        })
    }
}

/// The quintic's acceleration bound after an optional `acceleration_limit`.
fn effective_ldd(crit: &CriticalAcceleration, req: &PlanRequest) -> f64 {
    match req.settings.acceleration_limit {
        Some(a) => crit.ldd_max.min(a),
        None => crit.ldd_max,
    }
}

/// The quintic's minimum time (eq. 10) and its deciding terms for one speed limit: the envelope
/// of eq. 7-8, the acceleration bound of eq. 9, `tf` and what decides it.
pub(crate) fn quintic_for(
    grid: &[GridPoint],
    req: &PlanRequest,
    ld_lim: f64,
) -> Result<(Envelope, CriticalAcceleration, f64, Binding), PlanError> {
    let env = constraints::envelope(grid, ld_lim, req.bounds, &req.path)?;
    let length = req.path.length();
    let crit = constraints::quintic_acceleration_bound(&env, length);
    let (tf, binding) = Quintic::min_time(length, effective_ldd(&crit, req), ld_lim);
    Ok((env, crit, tf, binding))
}

/// The speed limit minimising the quintic's time: `tf(v) = max(t_acc(v), t_vel(v))` with `t_acc`
/// non-decreasing and `t_vel` decreasing in `v`, so the optimum is where they meet (bisection),
/// or just below the largest admissible limit.
pub fn auto_speed_limit(grid: &[GridPoint], req: &PlanRequest) -> Result<f64, PlanError> {
    let sup = constraints::speed_bound(grid, req.bounds).ld_sup;
    let length = req.path.length();
    // An unbounded speed limit: only acceleration matters, cap at a generous value.
    let hi0 = if sup.is_finite() {
        sup * (1.0 - 1e-9)
    } else {
        1e3 * length
    };
    let gap = |v: f64| -> Result<f64, PlanError> {
        let (_, crit, _, _) = quintic_for(grid, req, v)?;
        let t_acc = (10.0 * length / (3f64.sqrt() * effective_ldd(&crit, req))).sqrt();
        Ok(t_acc - 15.0 * length / (8.0 * v))
    };
    if gap(hi0)? <= 0.0 {
        return Ok(hi0);
    }
    let (mut lo, mut hi) = (hi0 * 1e-6, hi0);
    for _ in 0..100 {
        let mid = 0.5 * (lo + hi);
        if gap(mid)? > 0.0 {
            hi = mid;
        } else {
            lo = mid;
        }
        if hi - lo < 1e-12 * hi {
            break;
        }
    }
    Ok(lo)
}

/// The quintic's envelope used as a reference by the other timings: at the requested speed limit
/// if eq. 7-8 admit it, else just below the largest admissible one; at the quintic's automatic
/// limit for `SpeedLimit::Auto`.
pub(crate) fn reference_envelope(
    grid: &[GridPoint],
    req: &PlanRequest,
) -> Result<(Envelope, CriticalAcceleration), PlanError> {
    let sup = constraints::speed_bound(grid, req.bounds).ld_sup;
    let ld = match req.speed_limit {
        SpeedLimit::Value(v) if v < sup => v,
        SpeedLimit::Value(v) if !sup.is_finite() => v,
        SpeedLimit::Value(_) => sup * (1.0 - 1e-9),
        SpeedLimit::Auto => auto_speed_limit(grid, req)?,
    };
    let env = constraints::envelope(grid, ld, req.bounds, &req.path)?;
    let crit = constraints::quintic_acceleration_bound(&env, req.path.length());
    Ok((env, crit))
}

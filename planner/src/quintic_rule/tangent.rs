//! The tangent rule: the quintic's acceleration within the envelope of eq. 7-8 at every station.

use super::{shape, tau_at, QuinticRule, RuleBinding, Touched};
use crate::constraints::{self, Envelope, GridPoint};
use crate::error::PlanError;
use crate::path::Path;
use crate::quintic::Binding;
use crate::settings::PlanRequest;

/// The tangent rule on one envelope: the smallest `tf` with `ldd_inf(l_k) <= L P''(tau_k) / tf^2
/// <= ldd_sup(l_k)` at every station, the speed limit `15 L / (8 tf) <= ld_lim` and
/// `10 L / (sqrt(3) tf^2) <= acceleration_limit`; what decides it and where (without the cable).
pub fn tangent_time(
    env: &Envelope,
    length: f64,
    acc_limit: Option<f64>,
) -> Result<(f64, Binding, RuleBinding), PlanError> {
    // the largest tf^2 the stations ask for, and where
    let mut worst: Option<(f64, f64, f64, Touched, f64)> = None; // (tf^2, l, tau, touched, bound)
    for e in &env.points {
        let tau = tau_at(e.l / length);
        let pp = length * shape(tau).2;
        let (bound, touched) = if pp > 0.0 {
            (e.ldd_sup, Touched::LddSup)
        } else if pp < 0.0 {
            (e.ldd_inf, Touched::LddInf)
        } else {
            continue;
        };
        if bound.is_infinite() {
            continue;
        }
        let tf2 = pp / bound;
        if !(tf2 > 0.0 && tf2.is_finite()) {
            return Err(PlanError::Infeasible {
                reason: format!(
                    "the acceleration envelope excludes {} at l = {:.4}: ldd_inf = {}, ldd_sup = {}",
                    if pp > 0.0 { "accelerating" } else { "decelerating" },
                    e.l,
                    e.ldd_inf,
                    e.ldd_sup
                ),
            });
        }
        if worst.is_none_or(|w| tf2 > w.0) {
            worst = Some((tf2, e.l, tau, touched, bound));
        }
    }
    let t_vel = 15.0 * length / (8.0 * env.ld_lim);
    let t_lim = acc_limit.map_or(0.0, |a| (10.0 * length / (3f64.sqrt() * a)).sqrt());
    let t_env = worst.map_or(0.0, |w| w.0.sqrt());
    let mut p = RuleBinding {
        rule: QuinticRule::Tangent,
        tf_s: t_vel,
        touched: Touched::SpeedLimit,
        bound: env.ld_lim,
        l: length / 2.0,
        time_s: t_vel / 2.0,
        cable: None,
    };
    let tf = t_env.max(t_lim).max(t_vel);
    if !tf.is_finite() || tf <= 0.0 {
        return Err(PlanError::Infeasible {
            reason: "nothing bounds the quintic's time: set a speed limit".into(),
        });
    }
    p.tf_s = tf;
    if tf == t_vel && t_env < tf && t_lim < tf {
        p.time_s = tf / 2.0;
        return Ok((tf, Binding::Velocity, p));
    }
    if t_lim > t_env {
        let tau = 0.5 - 3f64.sqrt() / 6.0;
        p.touched = Touched::AccelerationLimit;
        p.bound = acc_limit.unwrap_or(f64::INFINITY);
        (p.l, p.time_s) = (length * shape(tau).0, tf * tau);
    } else if let Some((_, l, tau, touched, bound)) = worst {
        (p.touched, p.bound, p.l, p.time_s) = (touched, bound, l, tf * tau);
    }
    Ok((tf, Binding::Acceleration, p))
}

/// The speed limit minimising the tangent rule's time: its acceleration term does not decrease
/// with the limit (the envelope of eq. 7-8 shrinks), the speed term `15 L / (8 v)` decreases, so
/// the optimum is where they meet (bisection), or just below the largest admissible limit.
pub(super) fn tangent_auto_speed_limit(grid: &[GridPoint], req: &PlanRequest) -> Result<f64, PlanError> {
    let sup = constraints::speed_bound(grid).ld_sup;
    let length = req.path.length();
    let hi0 = if sup.is_finite() {
        sup * (1.0 - 1e-9)
    } else {
        1e3 * length
    };
    let gap = |v: f64| -> Result<f64, PlanError> {
        let env = constraints::envelope(grid, v, &req.path)?;
        let (tf, binding, _) = tangent_time(&env, length, req.settings.acceleration_limit)?;
        let t_vel = 15.0 * length / (8.0 * v);
        Ok(if binding == Binding::Velocity {
            -t_vel
        } else {
            tf - t_vel
        })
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

//! The exact rule: the smallest time whose quintic passes the dense verification.

use super::{shape, QuinticRule, RuleBinding, Touched};
use crate::error::PlanError;
use crate::fastmodel::FastModel;
use crate::path::Path;
use crate::profile::Profile;
use crate::quintic::{Binding, Quintic};
use crate::verify::{self, Verification, VerifyOptions};

/// The exact rule: the smallest `tf >= guess * 2^-k` whose quintic passes the dense verification
/// `opts` (samples and between-samples bounds), the acceleration limit and the speed limit of
/// `opts` (both in closed form, `10 L / (sqrt(3) tf^2)` and `15 L / (8 tf)`); what decides it and
/// where (the sampled load nearest its bound at that `tf`).
pub fn exact_time<P: Path + ?Sized>(
    model: &FastModel,
    path: &P,
    opts: &VerifyOptions,
    guess: f64,
    acc_limit: Option<f64>,
) -> Result<(f64, Binding, RuleBinding), PlanError> {
    let length = path.length();
    let quintic = |tf: f64| Profile::Quintic(Quintic { length, tf_s: tf });
    let check = |tf: f64| verify::verify_with(model, path, &quintic(tf), opts);
    let passes = |v: &Verification| v.ok && v.between_ok();
    // a failing time: the closed-form scale of its samples is their exact minimum
    let mut lo = if guess.is_finite() && guess > 0.0 {
        guess
    } else {
        1.0
    };
    let mut v = check(lo);
    let mut halvings = 0;
    while passes(&v) {
        halvings += 1;
        if halvings > 60 {
            return Err(PlanError::Infeasible {
                reason: "no tension, torque or speed bound limits the quintic's time".into(),
            });
        }
        lo /= 2.0;
        v = check(lo);
    }
    let scale = v
        .min_time_scale
        .filter(|s| s.is_finite())
        .ok_or_else(|| PlanError::Infeasible {
            reason: format!(
                "no time makes the quintic pass the dense verification{}",
                v.model_error
                    .as_ref()
                    .map(|e| format!(" ({e})"))
                    .unwrap_or_default()
            ),
        })?;
    let mut hi = lo * scale * (1.0 + 1e-9);
    let mut vh = check(hi);
    // the between-samples bounds (or round-off) may ask for a little more: grow, then bisect
    let mut step = 1e-6;
    while !passes(&vh) {
        lo = hi;
        hi *= 1.0 + step;
        step *= 2.0;
        if step > 1e3 {
            return Err(PlanError::Infeasible {
                reason: "the quintic does not pass the dense verification at any time".into(),
            });
        }
        vh = check(hi);
    }
    while hi - lo > 1e-9 * hi {
        let mid = 0.5 * (lo + hi);
        let vm = check(mid);
        if passes(&vm) {
            (hi, vh) = (mid, vm);
        } else {
            lo = mid;
        }
    }
    // the closed forms of the quintic's peaks: the samples may miss the peak speed at tf / 2
    let t_lim = acc_limit.map_or(0.0, |a| (10.0 * length / (3f64.sqrt() * a)).sqrt());
    let t_vel = opts.speed_limit.map_or(0.0, |v| 15.0 * length / (8.0 * v));
    if t_lim.max(t_vel) >= hi {
        let inf = f64::INFINITY;
        let (tf, binding, touched, bound, tau) = if t_vel >= t_lim {
            let v = opts.speed_limit.unwrap_or(inf);
            (t_vel, Binding::Velocity, Touched::SpeedLimit, v, 0.5)
        } else {
            let a = acc_limit.unwrap_or(inf);
            let tau = 0.5 - 3f64.sqrt() / 6.0;
            (t_lim, Binding::Acceleration, Touched::AccelerationLimit, a, tau)
        };
        let p = RuleBinding {
            rule: QuinticRule::Exact,
            tf_s: tf,
            touched,
            bound,
            l: length * shape(tau).0,
            time_s: tf * tau,
            cable: None,
        };
        return Ok((tf, binding, p));
    }
    let (binding, p) = tightest(&vh, hi);
    Ok((hi, binding, p))
}

/// The sampled load nearest its bound (relative to the bound's scale): tension, speed or torque.
fn tightest(v: &Verification, tf_s: f64) -> (Binding, RuleBinding) {
    let span = (v.bound_max_n - v.bound_min_n).max(f64::MIN_POSITIVE);
    let at = |touched, bound, l, time_s, cable| RuleBinding {
        rule: QuinticRule::Exact,
        tf_s,
        touched,
        bound,
        l,
        time_s,
        cable,
    };
    // (relative slack, what decides, where)
    let mut cands: Vec<(f64, Binding, RuleBinding)> = Vec::new();
    for (i, (&lo, &hi)) in v.tension_min_n.iter().zip(v.tension_max_n.iter()).enumerate() {
        let (b, c) = (v.bound_min_n, Some(i + 1));
        let p = at(Touched::TensionMin, b, v.l_of_min[i], v.time_of_min_s[i], c);
        cands.push(((lo - b) / span, Binding::Tension, p));
        let b = v.bound_max_n;
        let p = at(Touched::TensionMax, b, v.l_of_max[i], v.time_of_max_s[i], c);
        cands.push(((b - hi) / span, Binding::Tension, p));
        if v.torque_checked {
            let lim = v.torque_limit_nm[i];
            let p = at(
                Touched::TorqueMax,
                lim,
                v.l_of_torque_max[i],
                v.time_of_torque_max_s[i],
                c,
            );
            cands.push(((lim - v.torque_max_abs_nm[i]) / lim, Binding::Torque, p));
        }
    }
    if let Some(lim) = v.speed_limit {
        let p = at(
            Touched::SpeedLimit,
            lim,
            v.l_of_speed_max,
            v.time_of_speed_max_s,
            None,
        );
        cands.push(((lim - v.speed_max) / lim, Binding::Velocity, p));
    }
    let (_, binding, p) = cands
        .into_iter()
        .min_by(|a, b| a.0.total_cmp(&b.0))
        .expect("a verification has at least one cable");
    (binding, p)
}

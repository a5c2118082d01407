//! Which rest-to-rest quintic (MODEL.md section 4): three rules for its time `tf`, each a quintic
//! `l = L P(t / tf)`, `P(tau) = 10 tau^3 - 15 tau^4 + 6 tau^5`, so the acceleration at the path
//! point `l` is `L P''(tau(l)) / tf^2` with `tau(l) = P^-1(l / L)` independent of `tf`.
//!
//! * `eq10`: eq. 10 as printed, the peak acceleration `10 L / (sqrt(3) tf^2)` against the smallest
//!   `ldd_sup` on `[0, L/2]` and the largest `ldd_inf` on `[L/2, L]` ([`crate::quintic`]).
//! * `tangent`: the quintic's own acceleration against the envelope of eq. 7-8 at every station,
//!   `ldd_inf(l) <= L P''(tau(l)) / tf^2 <= ldd_sup(l)`, i.e. `tf^2 >= L P''(tau_k) / bound_k`; the
//!   largest right-hand side is where the planned acceleration touches the envelope. It uses only
//!   the envelope and the speed limit. On a constant envelope it touches at the quintic's peak
//!   points `tau = 1/2 -+ sqrt(3)/6` (`l/L = 0.0670`, `0.9330`) and equals eq. 10.
//! * `exact`: the smallest `tf` whose quintic passes the dense verification (every tension at the
//!   quintic's actual speed and acceleration within the bounds, the explicit speed limit, the motor
//!   torques when checked). The verification samples `tau_j = j / (n - 1)` whatever `tf` is, and the
//!   dynamic part of each sampled load scales with `1 / tf^2` (the viscous torque with `1 / tf`),
//!   so its closed-form time scale gives the minimum on the samples; bisection on `tf` then makes
//!   the between-samples bounds pass too.
//!
//! All three are followed by the same dense verification (and repair) as every timing.

use crate::constraints::{self, CriticalAcceleration, Envelope, EnvelopePoint, GridPoint};
use crate::error::PlanError;
use crate::fastmodel::FastModel;
use crate::path::Path;
use crate::quintic::{auto_speed_limit, quintic_for, reference_envelope, Binding, Quintic};
use crate::settings::{PlanRequest, SpeedLimit};
use crate::verify::{self, Verification, VerifyOptions};
use serde::{Deserialize, Serialize};

/// How the quintic timing chooses its time (`planner.quintic_rule`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum QuinticRule {
    /// Eq. 10 as printed: the peak acceleration against the envelope's extremes on each half.
    #[default]
    Eq10,
    /// The quintic's acceleration within the envelope of eq. 7-8 at every station.
    Tangent,
    /// The quintic's tensions at its actual speed and acceleration within the bounds (dense
    /// verification).
    Exact,
}

impl QuinticRule {
    /// All three, from the most conservative.
    pub const ALL: [QuinticRule; 3] = [QuinticRule::Eq10, QuinticRule::Tangent, QuinticRule::Exact];
}

impl std::fmt::Display for QuinticRule {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(match self {
            QuinticRule::Eq10 => "eq10",
            QuinticRule::Tangent => "tangent",
            QuinticRule::Exact => "exact",
        })
    }
}

/// The bound that a quintic rule's time makes the plan touch.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Touched {
    /// The envelope's lower bound `ldd_inf(l)` (eq. 7-8).
    LddInf,
    /// The envelope's upper bound `ldd_sup(l)`.
    LddSup,
    /// `planner.acceleration_limit`.
    AccelerationLimit,
    /// The speed limit `ld_lim`.
    SpeedLimit,
    /// A cable's lower tension bound.
    TensionMin,
    /// A cable's upper tension bound.
    TensionMax,
    /// A motor's torque limit.
    TorqueMax,
}

/// Where a quintic rule's time is decided.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct RuleBinding {
    pub rule: QuinticRule,
    /// The rule's time before the dense verification, s.
    pub tf_s: f64,
    /// The bound touched there.
    pub touched: Touched,
    /// Its value: path units/s^2 (`ldd_inf`, `ldd_sup`, acceleration limit), path units/s (speed
    /// limit), N (tension bounds) or N m (torque limit).
    pub bound: f64,
    /// The touching point: path coordinate and time.
    pub l: f64,
    pub time_s: f64,
    /// The cable (1-based) whose bound it is, if a cable's.
    pub cable: Option<usize>,
}

impl RuleBinding {
    /// `rule: bound = value at l = .. (t = .. s), cable i`, in the path's unit.
    pub fn describe(&self, unit: &str) -> String {
        let what = match self.touched {
            Touched::LddInf => format!("ldd_inf = {:.4} {unit}/s^2", self.bound),
            Touched::LddSup => format!("ldd_sup = {:.4} {unit}/s^2", self.bound),
            Touched::AccelerationLimit => format!("acceleration_limit = {} {unit}/s^2", self.bound),
            Touched::SpeedLimit => format!("speed limit = {:.4} {unit}/s", self.bound),
            Touched::TensionMin => format!("tension_min = {} N", self.bound),
            Touched::TensionMax => format!("tension_max = {} N", self.bound),
            Touched::TorqueMax => format!("motor_torque_max = {} N m", self.bound),
        };
        let cable = self.cable.map(|c| format!(", cable {c}")).unwrap_or_default();
        format!(
            "{}: {what} at l = {:.4} {unit} (t = {:.4} s){cable}",
            self.rule, self.l, self.time_s
        )
    }

    /// The same point on a path piece starting at `l0` and time `t0` (waypoint plans).
    pub fn shifted(self, t0: f64, l0: f64) -> Self {
        RuleBinding {
            l: self.l + l0,
            time_s: self.time_s + t0,
            ..self
        }
    }
}

/// `P(tau)`, `P'(tau)`, `P''(tau)` of the unit quintic.
fn shape(tau: f64) -> (f64, f64, f64) {
    let (t2, t3) = (tau * tau, tau * tau * tau);
    (
        10.0 * t3 - 15.0 * t3 * tau + 6.0 * t3 * t2,
        30.0 * t2 - 60.0 * t3 + 30.0 * t2 * t2,
        60.0 * tau - 180.0 * t2 + 120.0 * t3,
    )
}

/// `tau` in `[0, 1]` with `P(tau) = q` (`P` increasing; bisection to round-off).
pub fn tau_at(q: f64) -> f64 {
    let (mut lo, mut hi) = (0.0f64, 1.0f64);
    for _ in 0..64 {
        let mid = 0.5 * (lo + hi);
        if shape(mid).0 < q {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    0.5 * (lo + hi)
}

/// The quintic's time, what decides it and where, with the envelope and eq. 10's bound of the
/// plan (for the exact rule: the quintic's reference envelope).
#[derive(Debug, Clone)]
pub(crate) struct QuinticTiming {
    pub ld_lim: f64,
    pub envelope: Envelope,
    pub critical: CriticalAcceleration,
    pub tf_s: f64,
    pub binding: Binding,
    pub point: RuleBinding,
}

/// The quintic timing of `req` by its `planner.quintic_rule`; `opts` is the plan's dense
/// verification (the exact rule's criterion).
pub(crate) fn quintic_timing(
    grid: &[GridPoint],
    req: &PlanRequest,
    model: &FastModel,
    opts: &VerifyOptions,
) -> Result<QuinticTiming, PlanError> {
    let length = req.path.length();
    let acc_limit = req.settings.acceleration_limit;
    match req.settings.quintic_rule {
        QuinticRule::Eq10 => {
            let ld_lim = match req.speed_limit {
                SpeedLimit::Value(v) => v,
                SpeedLimit::Auto => auto_speed_limit(grid, req)?,
            };
            let (envelope, critical, tf_s, binding) = quintic_for(grid, req, ld_lim)?;
            let point = eq10_point(grid, &envelope, &critical, length, tf_s, binding, acc_limit);
            Ok(QuinticTiming {
                ld_lim,
                envelope,
                critical,
                tf_s,
                binding,
                point,
            })
        }
        QuinticRule::Tangent => {
            let ld_lim = match req.speed_limit {
                SpeedLimit::Value(v) => v,
                SpeedLimit::Auto => tangent_auto_speed_limit(grid, req)?,
            };
            let envelope = constraints::envelope(grid, ld_lim, req.bounds, &req.path)?;
            let critical = constraints::quintic_acceleration_bound(&envelope, length);
            let (tf_s, binding, mut point) = tangent_time(&envelope, length, acc_limit)?;
            if let (Some(k), Touched::LddInf | Touched::LddSup) = (station(&envelope, point.l), point.touched) {
                point.cable = envelope_cable(&grid[k], &envelope.points[k], point.touched == Touched::LddInf);
            }
            Ok(QuinticTiming {
                ld_lim,
                envelope,
                critical,
                tf_s,
                binding,
                point,
            })
        }
        QuinticRule::Exact => {
            let (envelope, critical) = reference_envelope(grid, req)?;
            let guess = (10.0 * length / (3f64.sqrt() * critical.ldd_max)).sqrt();
            let (tf_s, binding, point) = exact_time(model, &req.path, opts, guess, acc_limit)?;
            let ld_lim = match req.speed_limit {
                SpeedLimit::Value(v) => v,
                SpeedLimit::Auto => 15.0 * length / (8.0 * tf_s),
            };
            Ok(QuinticTiming {
                ld_lim,
                envelope,
                critical,
                tf_s,
                binding,
                point,
            })
        }
    }
}

/// The grid station at path coordinate `l`, if there is one.
fn station(env: &Envelope, l: f64) -> Option<usize> {
    env.points.iter().position(|e| e.l == l)
}

/// The cable whose row of the acceleration table (eq. 7-8, `u_i <= p_i ldd <= s_i`) gives the
/// envelope's lower (`lower`) or upper bound at a station: the one place that reads the rows per
/// cable, for the report only.
fn envelope_cable(g: &GridPoint, e: &EnvelopePoint, lower: bool) -> Option<usize> {
    let target = if lower { e.ldd_inf } else { e.ldd_sup };
    g.coeff
        .a
        .iter()
        .zip(e.u.iter().zip(e.s.iter()))
        .enumerate()
        .filter(|(_, (p, _))| **p != 0.0)
        .map(|(i, (&p, (&u, &s)))| {
            let (lo, hi) = if p > 0.0 { (u / p, s / p) } else { (s / p, u / p) };
            (i, ((if lower { lo } else { hi }) - target).abs())
        })
        .min_by(|a, b| a.1.total_cmp(&b.1))
        .map(|(i, _)| i + 1)
}

/// Where eq. 10's time is decided: the envelope's extreme of eq. 9 (at the time the quintic
/// passes it), the acceleration limit at the first peak, or the speed limit at `tf / 2`.
fn eq10_point(
    grid: &[GridPoint],
    env: &Envelope,
    crit: &CriticalAcceleration,
    length: f64,
    tf_s: f64,
    binding: Binding,
    acc_limit: Option<f64>,
) -> RuleBinding {
    let mut p = RuleBinding {
        rule: QuinticRule::Eq10,
        tf_s,
        touched: Touched::SpeedLimit,
        bound: env.ld_lim,
        l: length / 2.0,
        time_s: tf_s / 2.0,
        cable: None,
    };
    if binding == Binding::Velocity {
        return p;
    }
    if let Some(a) = acc_limit.filter(|a| *a < crit.ldd_max) {
        let tau = 0.5 - 3f64.sqrt() / 6.0;
        p.touched = Touched::AccelerationLimit;
        p.bound = a;
        p.l = length * shape(tau).0;
        p.time_s = tf_s * tau;
        return p;
    }
    let lower = crit.ldd < 0.0;
    p.touched = if lower { Touched::LddInf } else { Touched::LddSup };
    p.bound = crit.ldd;
    p.l = crit.l;
    p.time_s = tf_s * tau_at(crit.l / length);
    p.cable = station(env, crit.l).and_then(|k| envelope_cable(&grid[k], &env.points[k], lower));
    p
}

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
fn tangent_auto_speed_limit(grid: &[GridPoint], req: &PlanRequest) -> Result<f64, PlanError> {
    let sup = constraints::speed_bound(grid, req.bounds).ld_sup;
    let length = req.path.length();
    let hi0 = if sup.is_finite() {
        sup * (1.0 - 1e-9)
    } else {
        1e3 * length
    };
    let gap = |v: f64| -> Result<f64, PlanError> {
        let env = constraints::envelope(grid, v, req.bounds, &req.path)?;
        let (tf, binding, _) = tangent_time(&env, length, req.settings.acceleration_limit)?;
        let t_vel = 15.0 * length / (8.0 * v);
        Ok(if binding == Binding::Velocity { -t_vel } else { tf - t_vel })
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

/// The exact rule: the smallest `tf >= guess * 2^-k` whose quintic passes the dense verification
/// `opts` (samples and between-samples bounds) and the acceleration limit; what decides it and
/// where (the sampled load nearest its bound at that `tf`).
pub fn exact_time<P: Path + ?Sized>(
    model: &FastModel,
    path: &P,
    opts: &VerifyOptions,
    guess: f64,
    acc_limit: Option<f64>,
) -> Result<(f64, Binding, RuleBinding), PlanError> {
    let length = path.length();
    let quintic = |tf: f64| crate::profile::Profile::Quintic(Quintic { length, tf_s: tf });
    let check = |tf: f64| verify::verify_with(model, path, &quintic(tf), opts);
    let passes = |v: &Verification| v.ok && v.between_ok();
    // a failing time: the closed-form scale of its samples is their exact minimum
    let mut lo = if guess.is_finite() && guess > 0.0 { guess } else { 1.0 };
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
    let scale = v.min_time_scale.filter(|s| s.is_finite()).ok_or_else(|| PlanError::Infeasible {
        reason: format!(
            "no time makes the quintic pass the dense verification{}",
            v.model_error.as_ref().map(|e| format!(" ({e})")).unwrap_or_default()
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
    let t_lim = acc_limit.map_or(0.0, |a| (10.0 * length / (3f64.sqrt() * a)).sqrt());
    if t_lim > hi {
        let tau = 0.5 - 3f64.sqrt() / 6.0;
        let p = RuleBinding {
            rule: QuinticRule::Exact,
            tf_s: t_lim,
            touched: Touched::AccelerationLimit,
            bound: acc_limit.unwrap_or(f64::INFINITY),
            l: length * shape(tau).0,
            time_s: t_lim * tau,
            cable: None,
        };
        return Ok((t_lim, Binding::Acceleration, p));
    }
    let (binding, p) = tightest(&vh, hi);
    Ok((hi, binding, p))
}

/// The sampled load nearest its bound (relative to the bound's scale): tension, speed or torque.
fn tightest(v: &Verification, tf_s: f64) -> (Binding, RuleBinding) {
    let span = (v.bound_max_n - v.bound_min_n).max(f64::MIN_POSITIVE);
    // (relative slack, binding, touched, bound, l, t, cable)
    let mut cands: Vec<(f64, Binding, Touched, f64, f64, f64, Option<usize>)> = Vec::new();
    for (i, (&lo, &hi)) in v.tension_min_n.iter().zip(v.tension_max_n.iter()).enumerate() {
        let (b, t) = (v.bound_min_n, Touched::TensionMin);
        cands.push(((lo - b) / span, Binding::Tension, t, b, v.l_of_min[i], v.time_of_min_s[i], Some(i + 1)));
        let (b, t) = (v.bound_max_n, Touched::TensionMax);
        cands.push(((b - hi) / span, Binding::Tension, t, b, v.l_of_max[i], v.time_of_max_s[i], Some(i + 1)));
        if v.torque_checked {
            let lim = v.torque_limit_nm[i];
            cands.push((
                (lim - v.torque_max_abs_nm[i]) / lim,
                Binding::Torque,
                Touched::TorqueMax,
                lim,
                v.l_of_torque_max[i],
                v.time_of_torque_max_s[i],
                Some(i + 1),
            ));
        }
    }
    if let Some(lim) = v.speed_limit {
        cands.push((
            (lim - v.speed_max) / lim,
            Binding::Velocity,
            Touched::SpeedLimit,
            lim,
            v.l_of_speed_max,
            v.time_of_speed_max_s,
            None,
        ));
    }
    let c = cands
        .into_iter()
        .min_by(|a, b| a.0.total_cmp(&b.0))
        .expect("a verification has at least one cable");
    let p = RuleBinding {
        rule: QuinticRule::Exact,
        tf_s,
        touched: c.2,
        bound: c.3,
        l: c.4,
        time_s: c.5,
        cable: c.6,
    };
    (c.1, p)
}

//! Which rest-to-rest quintic (docs/model.md section 4): three rules for its time `tf`, each a quintic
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

mod exact;
mod tangent;

pub use exact::exact_time;
pub use tangent::tangent_time;

use crate::constraints::{self, CriticalAcceleration, Envelope, EnvelopePoint, GridPoint};
use crate::error::PlanError;
use crate::fastmodel::FastModel;
use crate::path::Path;
use crate::quintic::{auto_speed_limit, quintic_for, reference_envelope, Binding};
pub use crate::settings::QuinticRule;
use crate::settings::{PlanRequest, SpeedLimit};
use crate::verify::VerifyOptions;
use serde::Serialize;
use tangent::tangent_auto_speed_limit;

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
pub(crate) fn shape(tau: f64) -> (f64, f64, f64) {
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
            let envelope = constraints::envelope(grid, ld_lim, &req.path)?;
            let critical = constraints::quintic_acceleration_bound(&envelope, length);
            let (tf_s, binding, mut point) = tangent_time(&envelope, length, acc_limit)?;
            if let (Some(k), Touched::LddInf | Touched::LddSup) = (station(&envelope, point.l), point.touched)
            {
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
    // the tension row (one per cable, or a wrench facet named by its cable) whose bound is the
    // envelope's there
    g.rows
        .iter()
        .zip(e.u.iter().zip(e.s.iter()))
        .filter(|(row, _)| row.a != 0.0)
        .map(|(row, (&u, &s))| {
            let p = row.a;
            let (lo, hi) = if p > 0.0 { (u / p, s / p) } else { (s / p, u / p) };
            (row.cable, ((if lower { lo } else { hi }) - target).abs())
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

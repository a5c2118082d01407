//! From a path and limits to a timed, verified plan.
//!
//! Every plan goes through the same end: the raw timing (quintic, time-optimal or smooth) is
//! verified densely ([`crate::verify`]); if a bound fails (between grid points, or after smoothing)
//! it is slowed down by the smallest time scale `lambda` with which the verification's samples pass
//! (closed form per sample, then re-verified; bisection as a fallback) and, for timings whose
//! tensions are continuous in time (quintic, smooth), with which the verification's
//! between-samples bounds stay inside too. `tf_min_s` is the verified minimum. A plan that still
//! fails is an error unless `allow_violation` is set.

use crate::actuation::Drive;
use crate::constraints::{self, CriticalAcceleration, Envelope, GridPoint, TensionBounds};
use crate::error::PlanError;
use crate::fastmodel::FastModel;
use crate::optimal::{self, ActiveLimit, OptimalLimits};
use crate::path::{Path, PathSpec};
use crate::profile::{Piece, Profile, SegmentedProfile};
use crate::quintic::{Binding, Quintic};
use crate::smooth;
use crate::verify::{self, TrajectoryPoint, Verification, VerifyOptions};
use crate::waypoints::Waypoints;
use serde::{Deserialize, Serialize};
use taut_robot::Robot;

/// How the path is timed.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum TimingMethod {
    /// The paper's rest-to-rest quintic at the minimum time of eq. 10.
    #[default]
    Quintic,
    /// Minimum time by reachability analysis (TOPP-RA).
    TimeOptimal,
    /// Continuous acceleration, bounded jerk, close to the time-optimal profile.
    Smooth,
}

impl TimingMethod {
    /// All three, in the order quintic, time-optimal, smooth.
    pub const ALL: [TimingMethod; 3] = [
        TimingMethod::Quintic,
        TimingMethod::TimeOptimal,
        TimingMethod::Smooth,
    ];
}

impl std::fmt::Display for TimingMethod {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(match self {
            TimingMethod::Quintic => "quintic",
            TimingMethod::TimeOptimal => "time-optimal",
            TimingMethod::Smooth => "smooth",
        })
    }
}

fn default_grid_points() -> usize {
    1000
}
fn default_dense_factor() -> usize {
    10
}
fn default_time_scale() -> f64 {
    1.0
}
fn yes() -> bool {
    true
}

/// Planner settings (the `[planner]` table of a scenario).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PlannerSettings {
    /// `"quintic"` (default), `"time-optimal"` or `"smooth"`.
    #[serde(default)]
    pub timing: TimingMethod,
    /// Points of the planning grid along the path (default 1000; per segment on waypoints).
    #[serde(default = "default_grid_points")]
    pub grid_points: usize,
    /// The dense verification uses `dense_factor x grid_points` time samples (default 10, at least 10).
    #[serde(default = "default_dense_factor")]
    pub dense_factor: usize,
    /// `lambda`: the plan lasts `lambda tf_min` (default 1; below 1 is faster than allowed).
    #[serde(default = "default_time_scale")]
    pub time_scale: f64,
    /// Return a plan that fails the dense verification instead of an error (to study slack).
    #[serde(default)]
    pub allow_violation: bool,
    /// `|ldd| <= acceleration_limit`, path units/s^2 (m/s^2 on a line, rad/s^2 on an arc); all timings.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub acceleration_limit: Option<f64>,
    /// `|l'''| <= jerk_limit` for the smooth timing, path units/s^3: sets the averaging window
    /// (see [`smooth::window_for`]). Without it (and without `smooth_window_s`) the window is the
    /// longest natural period of the payload on its elastic cables along the path.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub jerk_limit: Option<f64>,
    /// The smooth timing's averaging window, s (overrides `jerk_limit`).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub smooth_window_s: Option<f64>,
    /// Respect the motors' `|u_i| <= motor_torque_max_nm` (rigid-cable pulley model): a constraint of
    /// the time-optimal and smooth timings, and checked by the verification of every timing
    /// (default true).
    #[serde(default = "yes")]
    pub motor_torque_limits: bool,
    /// The smooth timing keeps every tension at least this far inside `[tension_min, tension_max]`,
    /// N (default 2; valid `[0, (tension_max - tension_min)/2)`): with elastic cables a plan that
    /// touches a bound exactly goes slack (measured: T1 smooth at 0 N margin slacks 10 times, at
    /// 2 N never). Quintic and time-optimal timings use the bounds as given.
    #[serde(default = "default_smooth_margin")]
    pub smooth_tension_margin_n: f64,
}

fn default_smooth_margin() -> f64 {
    2.0
}

impl Default for PlannerSettings {
    fn default() -> Self {
        PlannerSettings {
            timing: TimingMethod::Quintic,
            grid_points: default_grid_points(),
            dense_factor: default_dense_factor(),
            time_scale: default_time_scale(),
            allow_violation: false,
            acceleration_limit: None,
            jerk_limit: None,
            smooth_window_s: None,
            motor_torque_limits: true,
            smooth_tension_margin_n: default_smooth_margin(),
        }
    }
}

/// The speed limit on the path coordinate.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum SpeedLimit {
    /// `ld_lim` in m/s on a line (and waypoints, and a spline's chord-length coordinate), rad/s on
    /// an arc.
    Value(f64),
    /// Quintic: the value that minimises the quintic's `tf` while eq. 7-8 hold. Time-optimal and
    /// smooth: no explicit limit (the tension and torque limits bound the speed by themselves).
    Auto,
}

/// Everything the planner needs.
#[derive(Debug, Clone, PartialEq)]
pub struct PlanRequest {
    pub path: PathSpec,
    pub speed_limit: SpeedLimit,
    pub bounds: TensionBounds,
    pub settings: PlannerSettings,
}

/// A timed, verified trajectory and how it was decided.
#[derive(Debug, Clone, PartialEq)]
pub struct Plan {
    pub request: PlanRequest,
    /// Path length in the path coordinate (m or rad), and in metres.
    pub length: f64,
    pub length_m: f64,
    /// The speed limit used (time-optimal and smooth with `SpeedLimit::Auto`: the plan's peak
    /// speed, as no explicit limit applies).
    pub ld_lim: f64,
    /// Minimum (verified) time before scaling, and the plan's duration (`time_scale x tf_min_s`), s.
    pub tf_min_s: f64,
    pub tf_s: f64,
    /// What decides `tf_min_s`.
    pub binding: Binding,
    /// The binding acceleration bound of the quintic method (for the other timings: of the
    /// quintic reference at the same, or the largest admissible, speed limit).
    pub critical: CriticalAcceleration,
    /// The model on the planning grid.
    pub grid: Vec<GridPoint>,
    /// Acceleration envelopes of eq. 7-8 on the planning grid.
    pub envelope: Envelope,
    /// The timing law.
    pub profile: Profile,
    /// The dense verification of the returned timing.
    pub verification: Verification,
    /// Where limits are active in the time-optimal profile (time-optimal and smooth timings; for
    /// smooth, those of the time-optimal profile it was made from; empty for quintic).
    pub active_limits: Vec<ActiveLimit>,
    /// The time scale the repair applied to the raw timing to pass the verification (1 if none).
    pub repair_time_scale: f64,
}

impl Plan {
    /// The trajectory at time `t` (at rest before 0 and after `tf`).
    pub fn sample(&self, time_s: f64) -> TrajectoryPoint {
        verify::sample(&self.request.path, &self.profile, time_s)
    }

    /// Samples at `rate_hz` from 0 to `tf` inclusive.
    pub fn sample_at_rate(&self, rate_hz: f64) -> Vec<TrajectoryPoint> {
        if !(rate_hz.is_finite() && rate_hz > 0.0) {
            return vec![self.sample(0.0), self.sample(self.tf_s)];
        }
        let n = (self.tf_s * rate_hz).ceil() as usize;
        (0..=n)
            .map(|k| self.sample((k as f64 / rate_hz).min(self.tf_s)))
            .collect()
    }

    /// Largest `|l'''|` of the timing, path units/s^3 (infinite for the bang-bang time-optimal).
    pub fn jerk_max(&self) -> f64 {
        self.profile.jerk_max()
    }
}

fn check_settings(req: &PlanRequest) -> Result<(), PlanError> {
    let s = &req.settings;
    let bad = |key: &str, value: String, reason: &str| PlanError::Setting {
        key: key.into(),
        value,
        reason: reason.into(),
    };
    if !(s.time_scale.is_finite() && s.time_scale > 0.0) {
        return Err(bad(
            "planner.time_scale",
            s.time_scale.to_string(),
            "must be a finite number > 0",
        ));
    }
    if s.dense_factor < 10 {
        return Err(bad(
            "planner.dense_factor",
            s.dense_factor.to_string(),
            "the verification must be at least 10x denser than the planning grid",
        ));
    }
    if s.grid_points < 3 || s.grid_points > 10_000_000 {
        return Err(bad(
            "planner.grid_points",
            s.grid_points.to_string(),
            "must be between 3 and 10000000",
        ));
    }
    if s.grid_points.saturating_mul(s.dense_factor) > 100_000_000 {
        return Err(bad(
            "planner.dense_factor",
            s.dense_factor.to_string(),
            "grid_points x dense_factor must not exceed 100000000 samples",
        ));
    }
    for (key, v) in [
        ("planner.acceleration_limit", s.acceleration_limit),
        ("planner.jerk_limit", s.jerk_limit),
        ("planner.smooth_window_s", s.smooth_window_s),
    ] {
        if let Some(v) = v {
            if !(v.is_finite() && v > 0.0) {
                return Err(bad(
                    key,
                    v.to_string(),
                    "must be a finite number > 0 (path units/s^n)",
                ));
            }
        }
    }
    if let SpeedLimit::Value(v) = req.speed_limit {
        if !(v.is_finite() && v > 0.0) {
            return Err(bad(
                "limits speed limit",
                v.to_string(),
                "must be a finite number > 0",
            ));
        }
    }
    let b = req.bounds;
    if !(b.min_n.is_finite() && b.max_n.is_finite() && b.max_n > b.min_n) {
        return Err(bad(
            "limits.tension_max_n",
            format!("[{}, {}]", b.min_n, b.max_n),
            "tension bounds must be finite with tension_max_n > tension_min_n",
        ));
    }
    req.path.validate()?;
    let len = req.path.length();
    if !(len.is_finite() && len > 0.0) {
        return Err(bad(
            "path",
            format!("length {len}"),
            "the path must have a positive, finite length",
        ));
    }
    Ok(())
}

/// The quintic's acceleration bound after an optional `acceleration_limit`.
fn effective_ldd(crit: &CriticalAcceleration, req: &PlanRequest) -> f64 {
    match req.settings.acceleration_limit {
        Some(a) => crit.ldd_max.min(a),
        None => crit.ldd_max,
    }
}

/// The quintic's minimum time and its deciding terms for one speed limit.
fn quintic_for(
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
fn reference_envelope(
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

/// The limits of the time-optimal problem for a request.
pub fn optimal_limits(robot: &Robot, req: &PlanRequest) -> OptimalLimits {
    OptimalLimits {
        bounds: req.bounds,
        speed_limit: match req.speed_limit {
            SpeedLimit::Value(v) => Some(v),
            SpeedLimit::Auto => None,
        },
        acceleration_limit: req.settings.acceleration_limit,
        drives: req.settings.motor_torque_limits.then(|| Drive::of(robot)),
    }
}

fn verify_options(req: &PlanRequest) -> VerifyOptions {
    VerifyOptions {
        samples: req.settings.grid_points * req.settings.dense_factor,
        bounds: req.bounds,
        torque: req.settings.motor_torque_limits,
        margin_n: 0.0,
    }
}

/// Plan with the requested timing, then verify densely (and repair if needed).
pub fn plan(robot: &Robot, req: &PlanRequest) -> Result<Plan, PlanError> {
    check_settings(req)?;
    let m = req.settings.smooth_tension_margin_n;
    let span = req.bounds.max_n - req.bounds.min_n;
    if !(m.is_finite() && m >= 0.0 && m < span / 2.0) {
        return Err(PlanError::Setting {
            key: "planner.smooth_tension_margin_n".into(),
            value: m.to_string(),
            reason: format!("must be in [0, {}) N: half the tension range", span / 2.0),
        });
    }
    if req.settings.timing == TimingMethod::Smooth && m > 0.0 {
        // plan and verify inside the narrowed bounds: the returned plan's request says so
        let mut narrowed = req.clone();
        narrowed.bounds.min_n += m;
        narrowed.bounds.max_n -= m;
        narrowed.settings.smooth_tension_margin_n = 0.0;
        let mut p = plan(robot, &narrowed).map_err(|e| match e {
            PlanError::OutsideSew { l, unit, point, cable, tension_n, min_n, max_n, .. } => PlanError::Setting {
                key: "planner.smooth_tension_margin_n".into(),
                value: m.to_string(),
                reason: format!(
                    "the smooth timing plans inside [{min_n}, {max_n}] N, but at l = {l:.4} {unit}, ({:.4}, {:.4}) m \
                     the static tension of cable {cable} is {tension_n:.3} N; lower the margin below {:.3} N",
                    point.x,
                    point.y,
                    (tension_n - req.bounds.min_n).min(req.bounds.max_n - tension_n).max(0.0)
                ),
            },
            other => other,
        })?;
        p.request.settings.smooth_tension_margin_n = m;
        return Ok(p);
    }
    match &req.path {
        PathSpec::Waypoints(w) => plan_waypoints(robot, req, w),
        _ => plan_single(robot, req),
    }
}

/// Plan a single-piece path.
fn plan_single(robot: &Robot, req: &PlanRequest) -> Result<Plan, PlanError> {
    let (grid, rates) = constraints::grid_with_rates(robot, &req.path, req.settings.grid_points, req.bounds)?;
    let model = FastModel::new(robot);
    let length = req.path.length();
    match req.settings.timing {
        TimingMethod::Quintic => {
            let ld_lim = match req.speed_limit {
                SpeedLimit::Value(v) => v,
                SpeedLimit::Auto => auto_speed_limit(&grid, req)?,
            };
            let (envelope, critical, tf_min, binding) = quintic_for(&grid, req, ld_lim)?;
            let raw = Profile::Quintic(Quintic { length, tf_s: tf_min });
            finish(
                &model,
                req,
                Parts {
                    grid,
                    envelope,
                    critical,
                    ld_lim,
                    binding,
                    active_limits: Vec::new(),
                },
                raw,
            )
        }
        TimingMethod::TimeOptimal | TimingMethod::Smooth => {
            let (envelope, critical) = reference_envelope(&grid, req)?;
            let limits = optimal_limits(robot, req);
            let unit = req.path.unit();
            let opt = optimal::time_optimal(&grid, &rates, &limits, &req.path.breakpoints(), unit)?;
            let ld_lim = match req.speed_limit {
                SpeedLimit::Value(v) => v,
                SpeedLimit::Auto => opt.profile.ld.iter().fold(0.0, |m: f64, v| m.max(*v)),
            };
            let raw = if req.settings.timing == TimingMethod::Smooth {
                smooth::smooth_timing(
                    robot,
                    &model,
                    &req.path,
                    &grid,
                    &rates,
                    &limits,
                    &opt,
                    req,
                    &verify_options(req),
                )?
            } else {
                Profile::Table(opt.profile.clone())
            };
            finish(
                &model,
                req,
                Parts {
                    grid,
                    envelope,
                    critical,
                    ld_lim,
                    binding: opt.binding,
                    active_limits: opt.active,
                },
                raw,
            )
        }
    }
}

/// What a plan is made of besides its timing.
struct Parts {
    grid: Vec<GridPoint>,
    envelope: Envelope,
    critical: CriticalAcceleration,
    ld_lim: f64,
    binding: Binding,
    active_limits: Vec<ActiveLimit>,
}

/// Is the profile's tension continuous in time (so that the between-samples bounds of the
/// verification apply)? The time-optimal table jumps in acceleration at its knots.
fn continuous_tension(profile: &Profile) -> bool {
    match profile {
        Profile::Quintic(_) | Profile::Smooth(_) => true,
        Profile::Table(_) => false,
        Profile::Segments(s) => s.pieces.iter().all(|p| continuous_tension(&p.profile)),
    }
}

/// The raw profile slowed down by the smallest time scale that passes the dense verification:
/// `(profile, lambda, verification)`. For profiles with continuous tensions the samples must also
/// keep the between-samples bounds inside the tension bounds: the scale then aims that far inside.
/// If nothing passes the raw profile comes back with its failing verification.
pub fn repair<P: Path + ?Sized>(
    model: &FastModel,
    path: &P,
    raw: &Profile,
    opts: &VerifyOptions,
) -> (Profile, f64, Verification) {
    const MAX_SCALE: f64 = 1e3;
    let continuous = continuous_tension(raw);
    let passes = |v: &Verification| v.ok && (!continuous || v.between_ok());
    let v0 = verify::verify_with(model, path, raw, opts);
    if passes(&v0) {
        return (raw.clone(), 1.0, v0);
    }
    // closed form from the samples, re-verified; a repaired profile's worst sample sits on a
    // bound, so later rounds aim inside by the between-samples allowance of the crossing intervals
    let mut lambda = 1.0;
    let mut v = v0.clone();
    let mut margin = 0.0f64;
    for _ in 0..6 {
        let l = if v.ok {
            margin = margin.max(1.25 * v.between_excursion_n);
            let aim = VerifyOptions {
                margin_n: margin,
                ..*opts
            };
            verify::verify_with(model, path, &raw.time_scaled(lambda), &aim).min_time_scale
        } else {
            v.min_time_scale
        };
        match l {
            Some(l) if l.is_finite() && lambda * l <= MAX_SCALE => {
                lambda *= l.max(1.0) * (1.0 + 1e-9);
                let p = raw.time_scaled(lambda);
                v = verify::verify_with(model, path, &p, opts);
                if passes(&v) {
                    return (p, lambda, v);
                }
            }
            _ => break,
        }
    }
    // fallback: double until it passes, then bisect
    let (mut lo, mut hi) = (lambda, lambda);
    let mut passing = None;
    while hi < MAX_SCALE {
        hi *= 2.0;
        let p = raw.time_scaled(hi);
        let vh = verify::verify_with(model, path, &p, opts);
        if passes(&vh) {
            passing = Some((p, vh));
            break;
        }
        lo = hi;
    }
    let Some(mut best) = passing else {
        return (raw.clone(), 1.0, v0);
    };
    for _ in 0..40 {
        if hi - lo <= 1e-9 * hi {
            break;
        }
        let mid = 0.5 * (lo + hi);
        let p = raw.time_scaled(mid);
        let vm = verify::verify_with(model, path, &p, opts);
        if passes(&vm) {
            hi = mid;
            best = (p, vm);
        } else {
            lo = mid;
        }
    }
    (best.0, hi, best.1)
}

fn finish(model: &FastModel, req: &PlanRequest, parts: Parts, raw: Profile) -> Result<Plan, PlanError> {
    let opts = verify_options(req);
    let (min_profile, repair_time_scale, v_min) = repair(model, &req.path, &raw, &opts);
    let tf_min_s = min_profile.duration();
    let ts = req.settings.time_scale;
    let (profile, verification) = if ts == 1.0 {
        (min_profile, v_min)
    } else {
        let p = min_profile.time_scaled(ts);
        let v = verify::verify_with(model, &req.path, &p, &opts);
        (p, v)
    };
    let plan = Plan {
        request: req.clone(),
        length: req.path.length(),
        length_m: req.path.arc_length_m(),
        ld_lim: parts.ld_lim,
        tf_min_s,
        tf_s: profile.duration(),
        binding: parts.binding,
        critical: parts.critical,
        grid: parts.grid,
        envelope: parts.envelope,
        profile,
        verification,
        active_limits: parts.active_limits,
        repair_time_scale,
    };
    if !plan.verification.ok && !req.settings.allow_violation {
        return Err(violation(&plan));
    }
    Ok(plan)
}

/// Plan a polyline through waypoints: every segment rest to rest with the request's timing and
/// settings (`grid_points` per segment), concatenated in time.
fn plan_waypoints(robot: &Robot, req: &PlanRequest, w: &Waypoints) -> Result<Plan, PlanError> {
    let offsets = w.cumulative_m();
    let mut parts: Vec<Plan> = Vec::new();
    for (k, seg) in w.segments().into_iter().enumerate() {
        let sub = PlanRequest {
            path: PathSpec::Line(seg),
            ..req.clone()
        };
        let p = plan_single(robot, &sub).map_err(|e| e.shifted(offsets[k]))?;
        parts.push(p);
    }
    let mut grid = Vec::new();
    let mut env_points = Vec::new();
    let mut pieces = Vec::new();
    let mut active = Vec::new();
    let mut critical = CriticalAcceleration {
        ldd_max: f64::INFINITY,
        l: 0.0,
        ldd: f64::INFINITY,
    };
    let (mut t0, mut tf_min, mut ld_lim, mut repair) = (0.0, 0.0, f64::INFINITY, 1.0f64);
    let mut longest = (0.0, Binding::Tension);
    let mut ver: Option<Verification> = None;
    for (k, p) in parts.iter().enumerate() {
        let l0 = offsets[k];
        grid.extend(p.grid.iter().map(|g| GridPoint { l: g.l + l0, ..*g }));
        env_points.extend(
            p.envelope
                .points
                .iter()
                .map(|e| crate::constraints::EnvelopePoint { l: e.l + l0, ..*e }),
        );
        active.extend(p.active_limits.iter().map(|a| ActiveLimit {
            l_from: a.l_from + l0,
            l_to: a.l_to + l0,
            ..*a
        }));
        if p.critical.ldd_max < critical.ldd_max {
            critical = CriticalAcceleration {
                l: p.critical.l + l0,
                ..p.critical
            };
        }
        if p.tf_s > longest.0 {
            longest = (p.tf_s, p.binding);
        }
        ld_lim = ld_lim.min(p.ld_lim);
        repair = repair.max(p.repair_time_scale);
        tf_min += p.tf_min_s;
        ver = Some(match ver {
            None => shift_verification(&p.verification, t0, l0),
            Some(v) => merge_verification(v, &shift_verification(&p.verification, t0, l0)),
        });
        pieces.push(Piece {
            start_s: t0,
            l0,
            profile: p.profile.clone(),
        });
        t0 += p.tf_s;
    }
    let verification = ver.ok_or_else(|| PlanError::Setting {
        key: "path.points_m".into(),
        value: "(none)".into(),
        reason: "needs at least 2 points".into(),
    })?;
    let profile = Profile::Segments(SegmentedProfile { pieces });
    Ok(Plan {
        request: req.clone(),
        length: req.path.length(),
        length_m: req.path.arc_length_m(),
        ld_lim,
        tf_min_s: tf_min,
        tf_s: profile.duration(),
        binding: longest.1,
        critical,
        grid,
        envelope: Envelope {
            ld_lim,
            points: env_points,
        },
        profile,
        verification,
        active_limits: active,
        repair_time_scale: repair,
    })
}

fn shift_verification(v: &Verification, t0: f64, l0: f64) -> Verification {
    let add = |a: [f64; 2], d: f64| [a[0] + d, a[1] + d];
    Verification {
        time_of_min_s: add(v.time_of_min_s, t0),
        time_of_max_s: add(v.time_of_max_s, t0),
        time_of_torque_max_s: add(v.time_of_torque_max_s, t0),
        l_of_min: add(v.l_of_min, l0),
        l_of_max: add(v.l_of_max, l0),
        l_of_torque_max: add(v.l_of_torque_max, l0),
        ..v.clone()
    }
}

/// Extremes over two verifications of consecutive pieces.
fn merge_verification(mut a: Verification, b: &Verification) -> Verification {
    a.samples += b.samples;
    for i in 0..2 {
        if b.tension_min_n[i] < a.tension_min_n[i] {
            a.tension_min_n[i] = b.tension_min_n[i];
            a.time_of_min_s[i] = b.time_of_min_s[i];
            a.l_of_min[i] = b.l_of_min[i];
        }
        if b.tension_max_n[i] > a.tension_max_n[i] {
            a.tension_max_n[i] = b.tension_max_n[i];
            a.time_of_max_s[i] = b.time_of_max_s[i];
            a.l_of_max[i] = b.l_of_max[i];
        }
        if b.torque_max_abs_nm[i] > a.torque_max_abs_nm[i] {
            a.torque_max_abs_nm[i] = b.torque_max_abs_nm[i];
            a.time_of_torque_max_s[i] = b.time_of_torque_max_s[i];
            a.l_of_torque_max[i] = b.l_of_torque_max[i];
        }
    }
    a.ok &= b.ok;
    if a.model_error.is_none() {
        a.model_error = b.model_error.clone();
    }
    a.min_time_scale = match (a.min_time_scale, b.min_time_scale) {
        (Some(x), Some(y)) => Some(x.max(y)),
        _ => None,
    };
    a
}

/// The error describing a plan whose dense verification failed.
pub fn violation(plan: &Plan) -> PlanError {
    let v = &plan.verification;
    if let Some(e) = &v.model_error {
        return PlanError::Infeasible { reason: e.clone() };
    }
    let hint = if plan.request.settings.time_scale < 1.0 {
        format!(
            "planner.time_scale = {} is faster than the minimum time {:.4} s; use time_scale >= 1",
            plan.request.settings.time_scale, plan.tf_min_s
        )
    } else {
        match v.min_time_scale {
            Some(l) => format!(
                "slowing down by {l:.4}x would pass; refine planner.grid_points or lower the speed limit"
            ),
            None => "no slowing down helps: the load at rest already breaks the bound there (plan with \
                     timing = \"time-optimal\" for where and what would work)"
                .to_string(),
        }
    };
    // the worst tension violation over both cables and both bounds
    let mut worst = (0usize, 0.0f64, 0.0, 0.0, f64::NEG_INFINITY);
    for i in 0..2 {
        let below = v.bound_min_n - v.tension_min_n[i];
        if below > worst.4 {
            worst = (i, v.tension_min_n[i], v.time_of_min_s[i], v.l_of_min[i], below);
        }
        let above = v.tension_max_n[i] - v.bound_max_n;
        if above > worst.4 {
            worst = (i, v.tension_max_n[i], v.time_of_max_s[i], v.l_of_max[i], above);
        }
    }
    let tol = 1e-9 * v.bound_max_n.abs().max(1.0);
    if worst.4 <= tol && v.torque_checked {
        // the tensions pass: a motor torque does not
        let i = if v.torque_max_abs_nm[0] - v.torque_limit_nm[0]
            >= v.torque_max_abs_nm[1] - v.torque_limit_nm[1]
        {
            0
        } else {
            1
        };
        return PlanError::TorqueViolation {
            motor: i + 1,
            torque_nm: v.torque_max_abs_nm[i],
            limit_nm: v.torque_limit_nm[i],
            time_s: v.time_of_torque_max_s[i],
            l: v.l_of_torque_max[i],
            hint,
        };
    }
    PlanError::Violation {
        cable: worst.0 + 1,
        tension_n: worst.1,
        time_s: worst.2,
        l: worst.3,
        min_n: v.bound_min_n,
        max_n: v.bound_max_n,
        hint,
    }
}

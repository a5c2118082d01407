//! From a path and limits to a timed, verified plan.
//!
//! Every plan goes through the same end: the raw timing (quintic, time-optimal or smooth) is
//! verified densely (`verify.rs`); if a bound fails (between grid points, or after smoothing) it is
//! slowed down by the smallest time scale with which it passes (`repair.rs`). `tf_min_s` is the
//! verified minimum. A plan that still fails is an error (`violation.rs`) unless `allow_violation`
//! is set. A polyline is planned segment by segment (`waypoint_plan.rs`).

use crate::constraints::{self, CriticalAcceleration, Envelope, GridPoint};
use crate::error::{BodyPlanError, PlanError};
use crate::fastmodel::FastModel;
use crate::optimal::{self, optimal_limits, ActiveLimit};
use crate::path::Path;
use crate::path_spec::PathSpec;
use crate::plan::Plan;
use crate::profile::{JerkProfile, Profile};
use crate::quintic::{reference_envelope, Binding, Quintic};
use crate::quintic_rule::{quintic_timing, QuinticRule, RuleBinding};
use crate::rate_limited::{self, RateOptions, DEFAULT_RATE_GRID_POINTS};
use crate::repair::repair;
use crate::settings::{PlanRequest, SpeedLimit, TensionRateLimit, TimingMethod};
use crate::smooth::smooth_timing;
use crate::verify::{self, VerifyOptions};
use crate::violation::violation;
use crate::waypoint_plan::plan_waypoints;
use taut_robot::{FieldError, Robot, TensionBounds};

/// Plan with the requested timing, then verify densely (and repair if needed). A robot whose
/// payload is a rigid body is refused ([`BodyPlanError::NotAPoint`]): its pose path, with an
/// orientation the request does not carry, is timed by [`crate::body_plan::plan_body`].
pub fn plan(robot: &Robot, req: &PlanRequest) -> Result<Plan, PlanError> {
    if robot.body().is_some() {
        return Err(PlanError::Body(Box::new(BodyPlanError::NotAPoint)));
    }
    req.validate()?;
    let m = req.settings.smooth_tension_margin_n;
    let narrowed_timing = matches!(
        req.settings.timing,
        TimingMethod::Smooth | TimingMethod::RateLimited
    );
    if narrowed_timing && m > 0.0 {
        // plan and verify inside the narrowed bounds: the returned plan's request says so
        let (min_n, max_n) = (req.bounds.min_n(), req.bounds.max_n());
        let margin_error = |reason: String| FieldError::new("planner.smooth_tension_margin_n", m, reason);
        let mut narrowed = req.clone();
        narrowed.bounds = TensionBounds::new(min_n + m, max_n - m).map_err(|_| {
            margin_error(format!(
                "must be in [0, {}) N: half the tension range",
                req.bounds.span_n() / 2.0
            ))
        })?;
        narrowed.settings.smooth_tension_margin_n = 0.0;
        let mut p = plan_valid(robot, &narrowed).map_err(|e| match e {
            PlanError::OutsideSew {
                l,
                unit,
                point,
                cable,
                tension_n,
                min_n: lo,
                max_n: hi,
                ..
            } => PlanError::Field(margin_error(format!(
                "the {} timing plans inside [{lo}, {hi}] N, but at l = {l:.4} {unit}, ({:.4}, {:.4}) m \
                     the static tension of cable {cable} is {tension_n:.3} N; lower the margin below {:.3} N",
                req.settings.timing,
                point.x,
                point.y,
                (tension_n - min_n).min(max_n - tension_n).max(0.0)
            ))),
            other => other,
        })?;
        p.request.settings.smooth_tension_margin_n = m;
        return Ok(p);
    }
    plan_valid(robot, req)
}

/// [`plan`] for a validated request.
fn plan_valid(robot: &Robot, req: &PlanRequest) -> Result<Plan, PlanError> {
    match &req.path {
        PathSpec::Waypoints(w) => plan_waypoints(req, w, |segment| plan_single(robot, segment)),
        _ => plan_single(robot, req),
    }
}

/// Plan a single-piece path.
fn plan_single(robot: &Robot, req: &PlanRequest) -> Result<Plan, PlanError> {
    let (grid, rates) = constraints::grid_with_rates(robot, &req.path, req.settings.grid_points, req.bounds)?;
    let (raw, parts) = match req.settings.timing {
        TimingMethod::Quintic => {
            // eq. 7-10 assume every point can be held at rest (the exact rule checks the tensions
            // themselves)
            if req.settings.quintic_rule != QuinticRule::Exact {
                constraints::check_inside_sew(&grid, req.path.unit(), req.bounds)?;
            }
            let q = quintic_timing(&grid, req, &FastModel::new(robot), &verify_options(req))?;
            let raw = Profile::Quintic(Quintic {
                length: req.path.length(),
                tf_s: q.tf_s,
            });
            let parts = Parts {
                grid,
                envelope: q.envelope,
                critical: q.critical,
                ld_lim: q.ld_lim,
                binding: q.binding,
                active_limits: Vec::new(),
                quintic_rule: Some(q.point),
            };
            (raw, parts)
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
            let s = &req.settings;
            let raw = if s.timing == TimingMethod::Smooth {
                Profile::Smooth(smooth_timing(
                    robot,
                    &req.path,
                    opt.profile,
                    s.smooth_window_s,
                    s.jerk_limit,
                ))
            } else {
                Profile::Table(opt.profile)
            };
            let parts = Parts {
                grid,
                envelope,
                critical,
                ld_lim,
                binding: opt.binding,
                active_limits: opt.active,
                quintic_rule: None,
            };
            (raw, parts)
        }
        TimingMethod::RateLimited => {
            // the rigid time-optimal problem first: its diagnostics when nothing is feasible, and
            // the reference of the plan's envelope, speed limit and active limits
            let (envelope, critical) = reference_envelope(&grid, req)?;
            let limits = optimal_limits(robot, req);
            let unit = req.path.unit();
            let opt = optimal::time_optimal(&grid, &rates, &limits, &req.path.breakpoints(), unit)?;
            let rate = rate_limited::rate_value(
                robot,
                &req.path,
                req.bounds,
                rate_setting(req).unwrap_or(TensionRateLimit::Auto),
            )?;
            let opts = RateOptions {
                grid_points: req
                    .settings
                    .rate_grid_points
                    .unwrap_or(req.settings.grid_points.min(DEFAULT_RATE_GRID_POINTS)),
                ..Default::default()
            };
            let mut timing = rate_limited::rate_limited(robot, &req.path, &limits, rate, &opts)?;
            // between the stations the rate can pass R (coarse grids): once, plan again with the
            // bound lowered by the overshoot, and keep that if it is faster than slowing down
            let samples = req.settings.grid_points * req.settings.dense_factor;
            let model = FastModel::new(robot);
            let check = |p: &JerkProfile| {
                let c = rate_limited::check_rate(
                    &model,
                    &req.path,
                    &Profile::Jerk(p.clone()),
                    samples,
                    rate,
                    req.bounds,
                );
                c.worst().0
            };
            let worst = check(&timing.profile);
            if worst > rate * (1.0 + 1e-3) {
                let lowered = rate * rate / worst;
                if let Ok(again) = rate_limited::rate_limited(robot, &req.path, &limits, lowered, &opts) {
                    let scaled = timing.profile.duration() * worst / rate;
                    let w2 = check(&again.profile);
                    let again_t = again.profile.duration() * (w2 / rate).max(1.0);
                    if again_t < scaled {
                        timing = again;
                        timing.rate_n_per_s = rate;
                    }
                }
            }
            let raw = Profile::Jerk(timing.profile);
            let ld_lim = match req.speed_limit {
                SpeedLimit::Value(v) => v,
                SpeedLimit::Auto => timing.a.iter().fold(0.0, |m: f64, a| m.max(a.max(0.0).sqrt())),
            };
            let parts = Parts {
                grid,
                envelope,
                critical,
                ld_lim,
                binding: Binding::TensionRate,
                active_limits: opt.active,
                quintic_rule: None,
            };
            (raw, parts)
        }
    };
    finish(robot, &FastModel::new(robot), req, parts, raw)
}

/// The tension rate bound of a request: the setting, or `"auto"` for the rate-limited timing.
fn rate_setting(req: &PlanRequest) -> Option<TensionRateLimit> {
    match (req.settings.tension_rate_max_n_per_s, req.settings.timing) {
        (Some(r), _) => Some(r),
        (None, TimingMethod::RateLimited) => Some(TensionRateLimit::Auto),
        (None, _) => None,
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
    quintic_rule: Option<RuleBinding>,
}

/// The dense verification of a request: `grid_points x dense_factor` samples, the request's bounds.
fn verify_options(req: &PlanRequest) -> VerifyOptions {
    VerifyOptions {
        samples: req.settings.grid_points * req.settings.dense_factor,
        bounds: req.bounds,
        torque: req.settings.motor_torque_limits,
        margin_n: 0.0,
        // an explicit limit only: "auto" is the quintic's own choice, and no limit otherwise
        speed_limit: match req.speed_limit {
            SpeedLimit::Value(v) => Some(v),
            SpeedLimit::Auto => None,
        },
    }
}

/// Verify and repair the raw timing, apply `time_scale`, and return the plan if it passes (or if
/// `allow_violation` is set).
fn finish(
    robot: &Robot,
    model: &FastModel,
    req: &PlanRequest,
    parts: Parts,
    raw: Profile,
) -> Result<Plan, PlanError> {
    let opts = verify_options(req);
    // the rate-limited timing: first slow down until the dense rate check passes (between the
    // grid points the rate can pass R slightly), see `rate_limited::rate_repair`
    let (raw, rate_scale) = match (req.settings.timing, req.settings.tension_rate_max_n_per_s) {
        (TimingMethod::RateLimited, Some(limit)) => {
            let rate = rate_limited::rate_value(robot, &req.path, req.bounds, limit)?;
            rate_limited::rate_repair(model, &req.path, raw, opts.samples, rate, opts.bounds)
        }
        _ => (raw, 1.0),
    };
    let (min_profile, repair_time_scale, v_min) = repair(model, &req.path, &raw, &opts);
    let repair_time_scale = repair_time_scale * rate_scale;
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
        quintic_rule: parts.quintic_rule,
        repair_time_scale,
        rate_check: None,
    };
    if !plan.verification.ok && !req.settings.allow_violation {
        return Err(violation(&plan));
    }
    let mut plan = plan;
    if let Some(limit) = rate_setting(req) {
        let rate = rate_limited::rate_value(robot, &req.path, req.bounds, limit)?;
        let check =
            rate_limited::check_rate(model, &req.path, &plan.profile, opts.samples, rate, opts.bounds);
        if !check.ok && !req.settings.allow_violation {
            let i = check.worst().1;
            return Err(PlanError::RateViolation {
                cable: i + 1,
                rate_n_per_s: check.rate_abs_max_n_per_s[i],
                limit_n_per_s: rate,
                time_s: check.time_of_max_s[i],
                l: check.l_of_max[i],
                hint: if req.settings.timing == TimingMethod::RateLimited {
                    "refine planner.grid_points, or set planner.allow_violation to study it".into()
                } else {
                    "use timing = \"rate-limited\", or a planner.time_scale above 1".into()
                },
            });
        }
        plan.rate_check = Some(check);
    }
    Ok(plan)
}

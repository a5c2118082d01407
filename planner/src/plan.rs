//! From a path and limits to a timed, verified plan.

use crate::constraints::{self, CriticalAcceleration, Envelope, GridPoint, TensionBounds};
use crate::error::PlanError;
use crate::path::{Path, PathSpec};
use crate::profile::Profile;
use crate::quintic::{Binding, Quintic};
use crate::verify::{self, TrajectoryPoint, Verification};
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

/// Planner settings (the `[planner]` table of a scenario).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PlannerSettings {
    /// `"quintic"` (default), `"time-optimal"` or `"smooth"`.
    #[serde(default)]
    pub timing: TimingMethod,
    /// Points of the planning grid along the path (default 1000).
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
}

impl Default for PlannerSettings {
    fn default() -> Self {
        PlannerSettings {
            timing: TimingMethod::Quintic,
            grid_points: default_grid_points(),
            dense_factor: default_dense_factor(),
            time_scale: default_time_scale(),
            allow_violation: false,
        }
    }
}

/// The speed limit on the path coordinate.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum SpeedLimit {
    /// `ld_lim` in m/s on a line, rad/s on an arc.
    Value(f64),
    /// The value that minimises the quintic's `tf` while eq. 7-8 hold.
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
    /// The speed limit used.
    pub ld_lim: f64,
    /// Minimum time before scaling, and the plan's duration (`time_scale x tf_min_s`), s.
    pub tf_min_s: f64,
    pub tf_s: f64,
    /// What decides `tf_min_s`.
    pub binding: Binding,
    /// The binding acceleration bound of the quintic method.
    pub critical: CriticalAcceleration,
    /// The model on the planning grid.
    pub grid: Vec<GridPoint>,
    /// Acceleration envelopes on the planning grid.
    pub envelope: Envelope,
    /// The timing law.
    pub profile: Profile,
    /// The dense verification of the returned timing.
    pub verification: Verification,
}

impl Plan {
    /// The trajectory at time `t` (at rest before 0 and after `tf`).
    pub fn sample(&self, time_s: f64) -> TrajectoryPoint {
        verify::sample(&self.request.path, &self.profile, time_s)
    }

    /// Samples at `rate_hz` from 0 to `tf` inclusive.
    pub fn sample_at_rate(&self, rate_hz: f64) -> Vec<TrajectoryPoint> {
        let n = (self.tf_s * rate_hz).ceil() as usize;
        (0..=n)
            .map(|k| self.sample((k as f64 / rate_hz).min(self.tf_s)))
            .collect()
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
    if let SpeedLimit::Value(v) = req.speed_limit {
        if !(v.is_finite() && v > 0.0) {
            return Err(bad(
                "limits speed limit",
                v.to_string(),
                "must be a finite number > 0",
            ));
        }
    }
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

/// The quintic's minimum time and its deciding terms for one speed limit.
fn quintic_for(
    grid: &[GridPoint],
    req: &PlanRequest,
    ld_lim: f64,
) -> Result<(Envelope, CriticalAcceleration, f64, Binding), PlanError> {
    let env = constraints::envelope(grid, ld_lim, req.bounds, &req.path)?;
    let length = req.path.length();
    let crit = constraints::quintic_acceleration_bound(&env, length);
    let (tf, binding) = Quintic::min_time(length, crit.ldd_max, ld_lim);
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
        let t_acc = (10.0 * length / (3f64.sqrt() * crit.ldd_max)).sqrt();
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

/// Plan with the quintic method (the paper's), then verify densely.
pub fn plan(robot: &Robot, req: &PlanRequest) -> Result<Plan, PlanError> {
    check_settings(req)?;
    let grid = constraints::grid(robot, &req.path, req.settings.grid_points, req.bounds)?;
    let ld_lim = match req.speed_limit {
        SpeedLimit::Value(v) => v,
        SpeedLimit::Auto => auto_speed_limit(&grid, req)?,
    };
    let (envelope, critical, tf_min, binding) = quintic_for(&grid, req, ld_lim)?;
    let length = req.path.length();
    let profile = match req.settings.timing {
        TimingMethod::Quintic => Profile::Quintic(Quintic {
            length,
            tf_s: tf_min * req.settings.time_scale,
        }),
        other => {
            return Err(PlanError::Setting {
                key: "planner.timing".into(),
                value: other.to_string(),
                reason: "not available in this build; use \"quintic\"".into(),
            })
        }
    };
    finish(
        robot, req, grid, envelope, critical, ld_lim, tf_min, binding, profile,
    )
}

#[allow(clippy::too_many_arguments)]
fn finish(
    robot: &Robot,
    req: &PlanRequest,
    grid: Vec<GridPoint>,
    envelope: Envelope,
    critical: CriticalAcceleration,
    ld_lim: f64,
    tf_min_s: f64,
    binding: Binding,
    profile: Profile,
) -> Result<Plan, PlanError> {
    let samples = req.settings.grid_points * req.settings.dense_factor;
    let verification = verify::verify(
        robot,
        &req.path,
        &profile,
        samples,
        req.bounds.min_n,
        req.bounds.max_n,
    );
    let plan = Plan {
        request: req.clone(),
        length: req.path.length(),
        length_m: req.path.arc_length_m(),
        ld_lim,
        tf_min_s,
        tf_s: profile.duration(),
        binding,
        critical,
        grid,
        envelope,
        profile,
        verification,
    };
    if !plan.verification.ok && !req.settings.allow_violation {
        return Err(violation(&plan));
    }
    Ok(plan)
}

/// The error describing a plan whose dense verification failed.
pub fn violation(plan: &Plan) -> PlanError {
    let v = &plan.verification;
    if let Some(e) = &v.model_error {
        return PlanError::Infeasible { reason: e.clone() };
    }
    // the worst violation over both cables and both bounds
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
    let hint = if plan.request.settings.time_scale < 1.0 {
        format!(
            "planner.time_scale = {} is faster than the minimum time {:.4} s; use time_scale >= 1",
            plan.request.settings.time_scale, plan.tf_min_s
        )
    } else {
        "refine planner.grid_points or lower the speed limit".to_string()
    };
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

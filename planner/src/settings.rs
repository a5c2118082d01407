//! What the planner is asked: the path, the speed limit, the tension bounds and the `[planner]`
//! settings of a scenario, with their defaults and their validation (once, in [`PlanRequest::validate`]).

use crate::path::Path;
use crate::path_spec::PathSpec;
use serde::{Deserialize, Serialize};
use taut_robot::{FieldError, TensionBounds};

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
    /// Minimum time with each cable's tension rate bounded, `|dT_i/dt| <= R` (third-order
    /// TOPP3-LP, [`crate::rate_limited`]).
    RateLimited,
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
            TimingMethod::RateLimited => "rate-limited",
        })
    }
}

/// The bound `R` on every cable's tension rate, `|dT_i/dt| <= R` (scenario value: a number in
/// N/s or `"auto"`).
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum TensionRateLimit {
    /// `R` in N/s (finite, > 0).
    Value(f64),
    /// Derived from the cables' natural period ([`crate::rate_limited::auto_rate`]).
    Auto,
}

impl Serialize for TensionRateLimit {
    fn serialize<S: serde::Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        match self {
            TensionRateLimit::Value(v) => s.serialize_f64(*v),
            TensionRateLimit::Auto => s.serialize_str("auto"),
        }
    }
}

impl<'de> Deserialize<'de> for TensionRateLimit {
    fn deserialize<D: serde::Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        #[derive(Deserialize)]
        #[serde(untagged)]
        enum Raw {
            Number(f64),
            Text(String),
        }
        match Raw::deserialize(d)? {
            Raw::Number(v) => Ok(TensionRateLimit::Value(v)),
            Raw::Text(t) if t == "auto" => Ok(TensionRateLimit::Auto),
            Raw::Text(t) => Err(serde::de::Error::custom(format!(
                "tension rate bound {t:?}: expected a number of N/s or \"auto\""
            ))),
        }
    }
}

impl TensionRateLimit {
    /// Check the value: a finite number > 0, or `Auto`.
    pub fn validate(&self, key: &str) -> Result<(), FieldError> {
        match *self {
            TensionRateLimit::Value(v) if !(v.is_finite() && v > 0.0) => Err(FieldError::new(
                key,
                v,
                "must be a finite number > 0 (N/s) or \"auto\"",
            )),
            _ => Ok(()),
        }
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

/// Planner settings (the `[planner]` table of a scenario).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PlannerSettings {
    /// `"quintic"` (default), `"time-optimal"` or `"smooth"`.
    #[serde(default)]
    pub timing: TimingMethod,
    /// The quintic timing's rule for its time: `"eq10"` (default), `"tangent"` or `"exact"`
    /// ([`QuinticRule`]); only with `timing = "quintic"`.
    #[serde(default)]
    pub quintic_rule: QuinticRule,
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
    /// (see [`crate::smooth::window_for`]). Without it (and without `smooth_window_s`) the window is the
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
    /// 2 N never). The rate-limited timing keeps it too. Quintic and time-optimal timings use the
    /// bounds as given.
    #[serde(default = "default_smooth_margin")]
    pub smooth_tension_margin_n: f64,
    /// The rate-limited timing's bound `|dT_i/dt| <= R` on every cable (N/s or `"auto"`; the CLI
    /// maps `limits.tension_rate_max_n_per_s` here). Required by `timing = "rate-limited"` (which
    /// defaults to `"auto"` without it); when set, the dense verification checks the tension rate
    /// of every timing. The rate-limited timing also keeps the smooth timing's tension margin.
    /// Not a `[planner]` key: its one home in a scenario is `limits.tension_rate_max_n_per_s`.
    #[serde(skip)]
    pub tension_rate_max_n_per_s: Option<TensionRateLimit>,
    /// Points of the rate-limited timing's third-order grid (before its refinement towards the
    /// rest ends); default `min(grid_points, 200)` (TOPP3-LP costs about 1 ms per point and
    /// linearisation; 1000 points change T1's duration by 0.3 %).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub rate_grid_points: Option<usize>,
}

fn default_smooth_margin() -> f64 {
    2.0
}

impl Default for PlannerSettings {
    fn default() -> Self {
        PlannerSettings {
            timing: TimingMethod::Quintic,
            quintic_rule: QuinticRule::Eq10,
            grid_points: default_grid_points(),
            dense_factor: default_dense_factor(),
            time_scale: default_time_scale(),
            allow_violation: false,
            acceleration_limit: None,
            jerk_limit: None,
            smooth_window_s: None,
            motor_torque_limits: true,
            smooth_tension_margin_n: default_smooth_margin(),
            tension_rate_max_n_per_s: None,
            rate_grid_points: None,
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

impl PlannerSettings {
    /// Check the settings on their own: each error names the key, the value and what is valid.
    pub fn validate(&self) -> Result<(), FieldError> {
        if !(self.time_scale.is_finite() && self.time_scale > 0.0) {
            return Err(FieldError::new(
                "planner.time_scale",
                self.time_scale,
                "must be a finite number > 0",
            ));
        }
        if self.dense_factor < 10 {
            return Err(FieldError::new(
                "planner.dense_factor",
                self.dense_factor,
                "the verification must be at least 10x denser than the planning grid",
            ));
        }
        if self.grid_points < 3 || self.grid_points > 1_000_000 {
            return Err(FieldError::new(
                "planner.grid_points",
                self.grid_points,
                "must be between 3 and 1000000 (planning takes up to about 1.4 kB and 20 us per grid point: \
                 1000000 took 1.3 GB and 11-16 s on 2 cores with the time-optimal and smooth timings)",
            ));
        }
        if self.grid_points.saturating_mul(self.dense_factor) > 100_000_000 {
            return Err(FieldError::new(
                "planner.dense_factor",
                self.dense_factor,
                "grid_points x dense_factor must not exceed 100000000 samples",
            ));
        }
        if self.quintic_rule != QuinticRule::Eq10 && self.timing != TimingMethod::Quintic {
            return Err(FieldError::new(
                "planner.quintic_rule",
                format!("{:?}", self.quintic_rule.to_string()),
                format!(
                    "chooses the time of the quintic timing only, and timing is {:?}: remove it or use timing = \"quintic\"",
                    self.timing.to_string()
                ),
            ));
        }
        if let Some(n) = self.rate_grid_points {
            if !(10..=20_000).contains(&n) {
                return Err(FieldError::new(
                    "planner.rate_grid_points",
                    n,
                    "must be between 10 and 20000 (20000 points take about 220 MB and 5 s; memory and time grow \
                     faster than the points)",
                ));
            }
        }
        if let Some(r) = &self.tension_rate_max_n_per_s {
            r.validate("limits.tension_rate_max_n_per_s")?;
        }
        for (key, v) in [
            ("planner.acceleration_limit", self.acceleration_limit),
            ("planner.jerk_limit", self.jerk_limit),
            ("planner.smooth_window_s", self.smooth_window_s),
        ] {
            if let Some(v) = v {
                if !(v.is_finite() && v > 0.0) {
                    return Err(FieldError::new(
                        key,
                        v,
                        "must be a finite number > 0 (path units/s^n)",
                    ));
                }
            }
        }
        Ok(())
    }
}

impl PlanRequest {
    /// Check everything [`crate::plan()`] relies on: the settings, the speed limit, the path
    /// ([`PathSpec::validate`], and a positive, finite length) and the smooth timing's tension
    /// margin against the bounds (which are valid by construction).
    pub fn validate(&self) -> Result<(), FieldError> {
        self.settings.validate()?;
        if let SpeedLimit::Value(v) = self.speed_limit {
            if !(v.is_finite() && v > 0.0) {
                return Err(FieldError::new(
                    "limits speed limit",
                    v,
                    "must be a finite number > 0",
                ));
            }
        }
        self.path.validate()?;
        let len = self.path.length();
        if !(len.is_finite() && len > 0.0) {
            return Err(FieldError::new(
                "path",
                format!("length {len}"),
                "the path must have a positive, finite length",
            ));
        }
        let m = self.settings.smooth_tension_margin_n;
        let span = self.bounds.span_n();
        if !(m.is_finite() && m >= 0.0 && m < span / 2.0) {
            return Err(FieldError::new(
                "planner.smooth_tension_margin_n",
                m,
                format!("must be in [0, {}) N: half the tension range", span / 2.0),
            ));
        }
        Ok(())
    }
}

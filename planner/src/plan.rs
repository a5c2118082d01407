//! The planner's answer: a timed, verified trajectory and how it was decided.

use crate::constraints::{CriticalAcceleration, Envelope, GridPoint};
use crate::optimal::ActiveLimit;
use crate::profile::Profile;
use crate::quintic::Binding;
use crate::quintic_rule::RuleBinding;
use crate::rate_limited::RateCheck;
use crate::settings::PlanRequest;
use crate::verify::{self, TrajectoryPoint, Verification};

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
    /// The quintic timing's rule and where its time is decided (quintic timing only; on
    /// waypoints, the longest segment's).
    pub quintic_rule: Option<RuleBinding>,
    /// The time scale the repair applied to the raw timing to pass the verification (1 if none).
    pub repair_time_scale: f64,
    /// The dense check of the tension rates against `tension_rate_max_n_per_s` (when set).
    pub rate_check: Option<RateCheck>,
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

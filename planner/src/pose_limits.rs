//! What the timing of a payload on a pose path ([`crate::pose_path`]: a rigid body's, a
//! chain's) is held to besides the tensions, its timing laws, and the runs of the limits that
//! bind it. The body's and the chain's planners name these types in their own words
//! ([`crate::body_plan`], [`crate::chain_plan`]); each payload's limits are its own type
//! ([`RunLimit`]).

use serde::Serialize;

/// The limits of a pose path's timing besides the tensions.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PoseLimits {
    /// `|sd| <= speed_limit` (m/s in the pose coordinate), if any.
    pub speed_limit: Option<f64>,
    /// `|sdd| <= acceleration_limit` (m/s^2), if any.
    pub acceleration_limit: Option<f64>,
    /// Grid points per piece (>= 3).
    pub grid_points: usize,
}

/// The tension rate bound of a pose path's rate-limited timing.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PoseRate {
    /// `R`, N/s.
    pub rate_n_per_s: f64,
    /// Points of the third-order grid per piece.
    pub grid_points: usize,
}

impl PoseRate {
    /// Whether the bound is finite and positive on at least 3 grid points.
    pub(crate) fn is_valid(&self) -> bool {
        self.rate_n_per_s.is_finite() && self.rate_n_per_s > 0.0 && self.grid_points >= 3
    }
}

/// The timing law of a pose path's plan.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum PoseTiming {
    /// Minimum time with every tension row (a body's wrench facets, a chain's rows; TOPP-RA).
    TimeOptimal,
    /// The shortest rest-to-rest quintic meeting every row at every grid point.
    Quintic,
    /// The time-optimal profile averaged over the payload's longest natural period on its
    /// elastic cables (continuous tensions, bounded jerk: a timing the cables and drives can
    /// follow), slowed down until the dense verification passes.
    Smooth,
    /// Minimum time with every cable's tension rate bounded ([`crate::tension_rate`]).
    RateLimited,
}

/// A limit active over `[s_from, s_to]` (m).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct LimitRun<L> {
    pub limit: L,
    pub s_from: f64,
    pub s_to: f64,
}

/// What limits a payload's timing: the limits every payload has, and when two are one run.
pub(crate) trait RunLimit: Sized {
    fn speed() -> Self;
    fn acceleration() -> Self;
    /// The torque limit of the drive of cable `motor` (0-based), `+motor_torque_max_nm`
    /// (`upper`) or `-motor_torque_max_nm`.
    fn torque(motor: usize, upper: bool) -> Self;
    /// The tension rate bound (the rate-limited timing: over the whole piece).
    fn tension_rate() -> Self;
    /// Whether `self` continues a run of `other`.
    fn same_run(&self, other: &Self) -> bool;
}

/// Append `limit` over `[a, b]` to `runs`, extending a run of the same limit that ends at `a`.
pub(crate) fn push_run<L: RunLimit>(runs: &mut Vec<LimitRun<L>>, limit: L, a: f64, b: f64) {
    if let Some(r) = runs
        .iter_mut()
        .rev()
        .find(|r| r.limit.same_run(&limit) && r.s_to == a)
    {
        r.s_to = b;
    } else {
        runs.push(LimitRun {
            limit,
            s_from: a,
            s_to: b,
        });
    }
}

//! [`RunResult`]: the summary of one run, what the run loop returns and a recorder receives last.

use serde::Serialize;

/// A slack interval of one cable.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct SlackEvent {
    /// The cable, 1-based (the robot file's order).
    pub cable: usize,
    /// Start of the interval, s.
    pub start_s: f64,
    /// Length of the interval, s (up to the end of the run if it was still slack then).
    pub duration_s: f64,
}

/// Summary of one run. Everything except `wall_s`, `real_time_factor` and `us_per_step` is
/// deterministic (see [`RunResult::without_timing`]). The per-cable fields have one entry per
/// cable.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct RunResult {
    /// Physics steps and control ticks taken.
    pub steps: u64,
    pub control_ticks: u64,
    /// Simulated time (motion + settle, rounded up to whole control periods), s.
    pub sim_time_s: f64,
    /// Duration of the reference's motion, s.
    pub motion_duration_s: f64,
    /// Wall-clock time of the loop, s; simulated seconds per wall second; microseconds per physics step.
    pub wall_s: f64,
    pub real_time_factor: f64,
    pub us_per_step: f64,
    /// `|x_planned(t) - x(t)|` of the true payload over motion and settle time, sampled at every
    /// control tick: maximum and RMS, m; time of the maximum, s.
    pub tracking_error_max_m: f64,
    pub tracking_error_rms_m: f64,
    pub time_of_max_error_s: f64,
    /// The same for the payload from the encoders alone (the link encoders with an arm: what the
    /// paper judges; the motor encoders without), m.
    pub encoder_tracking_error_max_m: f64,
    pub encoder_tracking_error_rms_m: f64,
    /// True payload error at the end of the run, m.
    pub final_error_m: f64,
    /// Extremes of the true tensions over every physics step, N, and their times, s.
    pub tension_min_n: Vec<f64>,
    pub tension_max_n: Vec<f64>,
    pub time_of_tension_min_s: Vec<f64>,
    pub time_of_tension_max_s: Vec<f64>,
    /// Slack intervals, in order of their start.
    pub slack_events: Vec<SlackEvent>,
    /// Largest applied motor torque magnitude, N m.
    pub torque_max_nm: Vec<f64>,
    /// Control ticks at which a motor torque was saturated.
    pub saturated_ticks: u64,
    /// Control ticks at which the tension distribution found no tensions within the bounds for
    /// the commanded wrench (redundant robots; always 0 for unique tensions).
    pub distribution_failed_ticks: u64,
    /// The drives' tension estimates ([`crate::rig_estimate`]) over every control tick: minimum,
    /// N, and its time, s; and the largest `|estimate - true tension|` at the ticks, N.
    pub estimated_tension_min_n: Vec<f64>,
    pub time_of_estimated_tension_min_s: Vec<f64>,
    pub estimated_tension_error_max_n: Vec<f64>,
    /// A rigid body's orientation error `|phi_planned(t) - phi(t)|` at the control ticks:
    /// maximum and RMS, rad, and the time of the maximum, s (absent for a point payload).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub orientation_error_max_rad: Option<f64>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub orientation_error_rms_rad: Option<f64>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub time_of_max_orientation_error_s: Option<f64>,
    /// A passive chain's largest joint error `|q_planned,k(t) - q_k(t)|` over its coordinates
    /// and the control ticks, rad (absent without a chain).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub joint_error_max_rad: Option<f64>,
}

impl RunResult {
    /// The deterministic part: the wall-clock fields set to zero.
    pub fn without_timing(&self) -> RunResult {
        RunResult {
            wall_s: 0.0,
            real_time_factor: 0.0,
            us_per_step: 0.0,
            ..self.clone()
        }
    }
}

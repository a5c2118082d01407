//! The `[sensors]` table: the encoders' noise and quantisation, and the filter of the tension a
//! rig estimates from its drives ([`crate::rig_estimate`]).

use super::{in_range, Quantise};
use serde::{Deserialize, Serialize};
use taut_robot::FieldError;

/// Sensor settings (`[sensors]`).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct SensorConfig {
    /// Standard deviation of Gaussian noise on the link encoders, counts (default 0; valid [0, 1e6]).
    pub link_noise_counts: f64,
    /// Standard deviation of Gaussian noise on the motor encoders, counts (default 0; valid [0, 1e6]).
    pub motor_noise_counts: f64,
    /// Seed of the noise generator (default 1).
    pub seed: u64,
    /// How readings are quantised (default `true`, today's rounding to the nearest count):
    /// `true` round, `false` ideal encoders (exact angles plus the configured noise, for numerical
    /// studies: quantisation makes the closed loop discontinuous, so runs with different steps
    /// cross counts at different times), `"edges"` edge-counting encoders with a seeded line phase
    /// ([`crate::encoder`]), the way a real incremental encoder counts.
    pub quantise: Quantise,
    /// Cutoff of each of the two first-order low-pass sections that filter the drive-torque
    /// tension estimate ([`crate::rig_estimate`]), Hz (default 50; valid (0, control_rate_hz / 2]).
    /// An output only: the controller never sees the estimate.
    pub estimate_filter_hz: f64,
}

impl Default for SensorConfig {
    fn default() -> Self {
        SensorConfig {
            link_noise_counts: 0.0,
            motor_noise_counts: 0.0,
            seed: 1,
            quantise: Quantise::Round,
            estimate_filter_hz: 50.0,
        }
    }
}

impl SensorConfig {
    /// Check every key; the filter's cutoff must lie below the Nyquist frequency of the control
    /// rate `rate_hz` at which the estimate is computed.
    pub(super) fn check(&self, rate_hz: f64) -> Result<(), FieldError> {
        in_range(
            "sensors.link_noise_counts",
            self.link_noise_counts,
            0.0,
            1e6,
            false,
        )?;
        in_range(
            "sensors.motor_noise_counts",
            self.motor_noise_counts,
            0.0,
            1e6,
            false,
        )?;
        in_range(
            "sensors.estimate_filter_hz",
            self.estimate_filter_hz,
            0.0,
            0.5 * rate_hz,
            true,
        )
    }
}

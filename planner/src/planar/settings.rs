//! The settings of a planar plan ([`PlanarSettings`], [`PlanarTiming`]) and their ranges.

use super::error::PlanarPlanError;

/// The settings of a planar plan.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PlanarSettings {
    /// Points of the planning grid along the path (>= 2; path breakpoints are added).
    pub grid_points: usize,
    /// `sd <= speed_limit` in path units/s (m/s on a line), if any.
    pub speed_limit: Option<f64>,
    /// Time samples of the dense verification (>= 2).
    pub dense_samples: usize,
    /// The rows' bounds are tightened by this fraction of `t_max - t_min` (room for the wrench
    /// between grid points).
    pub margin: f64,
}

impl Default for PlanarSettings {
    fn default() -> Self {
        PlanarSettings {
            grid_points: 1000,
            speed_limit: None,
            dense_samples: 10_000,
            margin: 1e-5,
        }
    }
}

/// How a planar plan is timed.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum PlanarTiming {
    /// The rest-to-rest quintic at its smallest admissible `tf`.
    Quintic,
    /// Minimum time by TOPP-RA on the wrench rows.
    TimeOptimal,
}

/// Every setting in its range, else the key, the value and what is valid.
pub(super) fn check_settings(settings: &PlanarSettings) -> Result<(), PlanarPlanError> {
    let bad = |key, value: String, reason| Err(PlanarPlanError::Setting { key, value, reason });
    if settings.grid_points < 2 {
        return bad(
            "grid_points",
            settings.grid_points.to_string(),
            "must be at least 2",
        );
    }
    if settings.dense_samples < 2 {
        return bad(
            "dense_samples",
            settings.dense_samples.to_string(),
            "must be at least 2",
        );
    }
    if let Some(v) = settings.speed_limit {
        if !(v.is_finite() && v > 0.0) {
            return bad(
                "speed_limit",
                v.to_string(),
                "must be a finite number > 0 (path units/s)",
            );
        }
    }
    if !(settings.margin.is_finite() && (0.0..0.5).contains(&settings.margin)) {
        return bad(
            "margin",
            settings.margin.to_string(),
            "must be in [0, 0.5) (a fraction of t_max - t_min)",
        );
    }
    Ok(())
}

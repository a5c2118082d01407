//! Admissible cable tensions (docs/model.md eq. 5: `tension_min <= tau_i <= tension_max`).
//!
//! One type for the bounds everywhere: the robot file's `[limits]`, a scenario's `[limits]`
//! (applied to the robot like `[overrides]`), the planner and its verification, the static
//! equilibrium workspace, figures and telemetry. It can only be built through [`TensionBounds::new`],
//! so a value of it is always valid: finite, `0 <= min < max`.

use crate::field::FieldError;
use serde::{Deserialize, Serialize};

/// Tension bounds `[min_n, max_n]`, N, with `0 <= min_n < max_n`, both finite.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(try_from = "RawBounds", into = "RawBounds")]
pub struct TensionBounds {
    min_n: f64,
    max_n: f64,
}

/// The `[limits]` table as written in a robot file (`tension_min_n` defaults to 0).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct RawBounds {
    #[serde(default)]
    tension_min_n: f64,
    tension_max_n: f64,
}

impl TensionBounds {
    /// The bounds, checked under the keys `limits.tension_min_n` / `limits.tension_max_n`.
    pub fn new(min_n: f64, max_n: f64) -> Result<Self, FieldError> {
        Self::with_keys(min_n, max_n, "limits.tension_min_n", "limits.tension_max_n")
    }

    /// The bounds, with the keys to name in an error: `min_n` finite and `>= 0`, `max_n` finite,
    /// `> 0` and `> min_n`.
    pub fn with_keys(min_n: f64, max_n: f64, min_key: &str, max_key: &str) -> Result<Self, FieldError> {
        FieldError::non_negative(min_key, min_n)?;
        FieldError::positive(max_key, max_n)?;
        if max_n <= min_n {
            return Err(FieldError::new(
                max_key,
                max_n,
                format!("must exceed {min_key} = {min_n}"),
            ));
        }
        Ok(TensionBounds { min_n, max_n })
    }

    /// The same bounds with a new lower bound (checked, errors under the `limits.` keys).
    pub fn with_min_n(self, min_n: f64) -> Result<Self, FieldError> {
        Self::new(min_n, self.max_n)
    }

    /// The same bounds with a new upper bound (checked, errors under the `limits.` keys).
    pub fn with_max_n(self, max_n: f64) -> Result<Self, FieldError> {
        Self::new(self.min_n, max_n)
    }

    /// Lower bound, N.
    pub fn min_n(&self) -> f64 {
        self.min_n
    }

    /// Upper bound, N.
    pub fn max_n(&self) -> f64 {
        self.max_n
    }

    /// Width `max - min`, N.
    pub fn span_n(&self) -> f64 {
        self.max_n - self.min_n
    }

    /// Whether `tension_n` lies in `[min, max]`.
    pub fn contains(&self, tension_n: f64) -> bool {
        tension_n >= self.min_n && tension_n <= self.max_n
    }
}

impl TryFrom<RawBounds> for TensionBounds {
    type Error = FieldError;
    fn try_from(r: RawBounds) -> Result<Self, FieldError> {
        TensionBounds::new(r.tension_min_n, r.tension_max_n)
    }
}

impl From<TensionBounds> for RawBounds {
    fn from(b: TensionBounds) -> Self {
        RawBounds {
            tension_min_n: b.min_n,
            tension_max_n: b.max_n,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn only_valid_bounds_can_be_built() {
        assert!(TensionBounds::new(0.0, 200.0).is_ok());
        assert!(TensionBounds::new(-1.0, 200.0).is_err());
        assert!(TensionBounds::new(10.0, 10.0).is_err());
        assert!(TensionBounds::new(0.0, f64::INFINITY).is_err());
        assert!(TensionBounds::new(f64::NAN, 1.0).is_err());
        let e = TensionBounds::new(5.0, 2.0).unwrap_err();
        assert_eq!(e.key, "limits.tension_max_n");
        assert_eq!(e.reason, "must exceed limits.tension_min_n = 5");
        let e = TensionBounds::new(0.0, -3.0).unwrap_err();
        assert_eq!(e.reason, "must be a finite number > 0");
    }

    #[test]
    fn deserialises_through_the_checked_constructor() {
        let b: TensionBounds = toml::from_str("tension_max_n = 150.0").unwrap();
        assert_eq!((b.min_n(), b.max_n()), (0.0, 150.0));
        assert!(toml::from_str::<TensionBounds>("tension_min_n = 9.0\ntension_max_n = 3.0").is_err());
        assert!(toml::from_str::<TensionBounds>("tension_max_n = 1.0\nextra = 2").is_err());
    }
}

//! `[sensors] quantise`: `true`, `false` or `"edges"`.

use serde::{Deserialize, Serialize};

/// How the encoders quantise (`[sensors] quantise`): `true`, `false` or `"edges"`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(try_from = "QuantiseRepr", into = "QuantiseRepr")]
pub enum Quantise {
    /// `false`: ideal encoders (exact angles plus the configured noise).
    Off,
    /// `true` (default): round to the nearest count from the homing pose.
    #[default]
    Round,
    /// `"edges"`: edge counting with a seeded line phase per encoder.
    Edges,
}

/// The TOML spelling of [`Quantise`].
#[derive(Debug, Clone, Serialize, Deserialize)]
#[serde(untagged)]
pub enum QuantiseRepr {
    Bool(bool),
    Name(String),
}

impl TryFrom<QuantiseRepr> for Quantise {
    type Error = String;
    fn try_from(r: QuantiseRepr) -> Result<Self, String> {
        match r {
            QuantiseRepr::Bool(true) => Ok(Quantise::Round),
            QuantiseRepr::Bool(false) => Ok(Quantise::Off),
            QuantiseRepr::Name(n) if n == "edges" => Ok(Quantise::Edges),
            QuantiseRepr::Name(n) => Err(format!(
                "sensors.quantise = \"{n}\": must be true (round to the nearest count), false (ideal) or \"edges\""
            )),
        }
    }
}

impl From<Quantise> for QuantiseRepr {
    fn from(q: Quantise) -> Self {
        match q {
            Quantise::Off => QuantiseRepr::Bool(false),
            Quantise::Round => QuantiseRepr::Bool(true),
            Quantise::Edges => QuantiseRepr::Name("edges".into()),
        }
    }
}

//! The robot file of a planar cable robot of the family (issue 14): a payload at point `P` pulled
//! by `m >= 2` cables whose exits lie anywhere in the plane, each cable with its own drive, and
//! (later) an optional passive chain. Selected by `kind = "point_mass"` at the top of the file; a
//! file without `kind` is the Padova machine ([`crate::RobotParams`]), unchanged.
//!
//! ```toml
//! name = "point_mass_3cable"
//! kind = "point_mass"
//! gravity_mps2 = 9.81
//! [base]                # the rectangle the workspace is mapped over, centred at the origin
//! width_m = 1.0
//! height_m = 1.108
//! [payload]
//! mass_kg = 2.0
//! disk_radius_m = 0.03
//! [limits]
//! tension_min_n = 0.0
//! tension_max_n = 200.0
//! [[cables]]            # the same keys as the Padova file's cables, m >= 2 of them
//! ...
//! ```

use crate::bounds::{RawBounds, TensionBounds};
use crate::error::{Result, RobotError};
use crate::field::FieldError;
use crate::params::{check_cable, positive, read_robot_file, BaseParams, CableParams, PayloadParams};
use serde::{Deserialize, Serialize};
use std::path::Path;

/// The topology named by a robot file's `kind`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum PlanarKind {
    /// A point-mass payload on `m >= 2` cables, no arm.
    PointMass,
}

/// Which model a robot file's text describes: `kind` absent is the Padova machine.
pub fn kind_of(text: &str) -> Option<String> {
    let v: toml::Value = toml::from_str(text).ok()?;
    v.get("kind").and_then(|k| k.as_str()).map(str::to_string)
}

/// Every parameter of a planar robot file of the family. `L` as in [`crate::RobotParams`].
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PlanarParams<L = TensionBounds> {
    pub name: String,
    pub kind: PlanarKind,
    /// g, m/s^2, along -Y.
    pub gravity_mps2: f64,
    /// The rectangle (centred at the origin) over which the workspace is mapped.
    pub base: BaseParams,
    pub payload: PayloadParams,
    /// The admissible tensions, the same for every cable.
    pub limits: L,
    /// `m >= 2` cables.
    pub cables: Vec<CableParams>,
}

fn bad(key: &str, value: impl std::fmt::Display, reason: impl Into<String>) -> FieldError {
    FieldError::new(key, value, reason)
}

impl PlanarParams<RawBounds> {
    fn checked(self) -> std::result::Result<PlanarParams, FieldError> {
        Ok(PlanarParams {
            limits: self.limits.bounds()?,
            name: self.name,
            kind: self.kind,
            gravity_mps2: self.gravity_mps2,
            base: self.base,
            payload: self.payload,
            cables: self.cables,
        })
    }
}

impl PlanarParams {
    /// Parse and validate a planar robot file's text; `file` names it in errors.
    pub fn from_toml_str(text: &str, file: &str) -> Result<Self> {
        let raw: PlanarParams<RawBounds> = toml::from_str(text).map_err(|e| RobotError::Syntax {
            file: file.to_string(),
            message: e.to_string(),
        })?;
        let params = raw.checked().map_err(|f| RobotError::param(file, f))?;
        params.check().map_err(|f| RobotError::param(file, f))?;
        Ok(params)
    }

    /// Read and validate a planar robot file.
    pub fn load(path: &Path) -> Result<Self> {
        let (text, file) = read_robot_file(path)?;
        Self::from_toml_str(&text, &file)
    }

    /// Every physical constraint but the tension bounds (valid by construction).
    pub fn check(&self) -> std::result::Result<(), FieldError> {
        positive("gravity_mps2", self.gravity_mps2)?;
        positive("base.width_m", self.base.width_m)?;
        positive("base.height_m", self.base.height_m)?;
        positive("payload.mass_kg", self.payload.mass_kg)?;
        positive("payload.disk_radius_m", self.payload.disk_radius_m)?;
        // a planar payload has 2 translational degrees of freedom: fewer than 2 cables cannot
        // balance gravity anywhere but on the vertical below a single exit
        if self.cables.len() < 2 {
            return Err(bad(
                "cables",
                format!("{} entries", self.cables.len()),
                "a planar point-mass payload needs at least two [[cables]] tables (2 translational degrees of freedom)",
            ));
        }
        for (i, c) in self.cables.iter().enumerate() {
            check_cable(i, c)?;
        }
        for j in 1..self.cables.len() {
            for i in 0..j {
                let (p, q) = (self.cables[i].exit_point_m, self.cables[j].exit_point_m);
                if ((p[0] - q[0]).powi(2) + (p[1] - q[1]).powi(2)).sqrt() < 1e-6 {
                    return Err(bad(
                        &format!("cables[{j}].exit_point_m"),
                        format!("[{}, {}]", q[0], q[1]),
                        format!(
                            "coincides with cables[{i}].exit_point_m: cable exits must be distinct points"
                        ),
                    ));
                }
            }
        }
        Ok(())
    }
}

//! Robot parameters as written in a robot TOML file (every key carries its unit), and their
//! validation. One format for every robot: a payload, an optional passive arm (`[arm]`, the
//! paper's two-link chain) and `m` cables, each with its exit, its elastic properties and its
//! drive. See `assets/robots/padova_2cable.toml` (the paper's machine) and
//! `assets/robots/point_mass_*.toml` (no arm) and `docs/scenarios.md`.

mod arm;
mod cable;
mod chain;
mod keys;
mod payload;
mod read;

pub use crate::elbow::ElbowBranch;
pub use arm::ArmParams;
pub use cable::CableParams;
pub use chain::joint_word;
pub use payload::{BodyParams, PayloadKind, PayloadParams, RawPayload, BODY_MAX_CABLES, OUTLINE_MAX_POINTS};

use crate::bounds::TensionBounds;
use crate::error::{Result, RobotError};
use crate::field::FieldError;
use serde::{Deserialize, Serialize};
use std::path::Path;

/// The rectangular base polygon, centred at the origin: where the workspace is mapped and, with
/// an arm, where its base joint lies.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct BaseParams {
    /// `L_B`, extent along X, m.
    pub width_m: f64,
    /// `L_A`, extent along Y, m.
    pub height_m: f64,
}

/// Gravity in the plane of the robot, m/s^2: written as a number `g` (along -Y, a vertical robot)
/// or as a vector `[g_x, g_y]` (`[0.0, 0.0]`: a horizontal robot, gravity out of the plane).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(from = "GravitySpec", into = "GravitySpec")]
pub struct Gravity(pub [f64; 2]);

#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(untagged)]
enum GravitySpec {
    Down(f64),
    Vector([f64; 2]),
}

impl From<GravitySpec> for Gravity {
    fn from(g: GravitySpec) -> Self {
        match g {
            GravitySpec::Down(g) => Gravity([0.0, -g]),
            GravitySpec::Vector(v) => Gravity(v),
        }
    }
}

impl From<Gravity> for GravitySpec {
    fn from(g: Gravity) -> Self {
        GravitySpec::Vector(g.0)
    }
}

impl Gravity {
    /// The vector, m/s^2.
    pub fn vector(&self) -> nalgebra::Vector2<f64> {
        nalgebra::Vector2::from(self.0)
    }
    /// Its magnitude, m/s^2.
    pub fn magnitude(&self) -> f64 {
        self.vector().norm()
    }
}

/// Every parameter of a robot file (read by `read.rs`, the one place that knows the file's keys;
/// serialised back with the same keys).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct RobotParams {
    pub name: String,
    /// Gravity in the plane, m/s^2 (a number: along -Y).
    pub gravity_mps2: Gravity,
    pub base: BaseParams,
    /// The passive two-link arm carrying the payload, if any.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub arm: Option<ArmParams>,
    /// The passive serial chain of 1-3 links carrying the payload, if any (`[chain]`): its links,
    /// base joint and how the payload sits at its end, with the payload's own values taken from
    /// `[payload]` and each cable's `attachment_body_m` (built once, when the file is read).
    #[serde(
        default,
        skip_serializing_if = "Option::is_none",
        serialize_with = "chain::serialize"
    )]
    pub chain: Option<crate::chain::params::ChainParams>,
    /// The payload: a point, or a rigid body (`kind = "body"`).
    pub payload: PayloadParams,
    /// The admissible tensions (docs/model.md eq. 5), the same for every cable.
    pub limits: TensionBounds,
    /// `m >= dof` cables (at least the payload's degrees of freedom).
    pub cables: Vec<CableParams>,
}

pub(crate) fn bad(key: &str, value: impl std::fmt::Display, reason: impl Into<String>) -> FieldError {
    FieldError::new(key, value, reason)
}

pub(crate) fn finite_point(key: &str, p: [f64; 2]) -> std::result::Result<(), FieldError> {
    if !p[0].is_finite() || !p[1].is_finite() {
        return Err(bad(
            key,
            format!("[{}, {}]", p[0], p[1]),
            "coordinates must be finite numbers",
        ));
    }
    Ok(())
}

/// A robot file's text and its name for messages. Only a regular file of at most 1 MiB is read
/// (a robot file is a few kilobytes): a device such as `/dev/zero`, a FIFO or a huge file is
/// refused before reading, never read until memory runs out or waited on.
pub(crate) fn read_robot_file(path: &Path) -> Result<(String, String)> {
    use std::io::Read;
    const MAX_BYTES: u64 = 1 << 20;
    let file = path.display().to_string();
    let io = |reason: String| RobotError::Io {
        file: file.clone(),
        reason,
    };
    let check = |m: &std::fs::Metadata| {
        if m.is_dir() {
            Err(io("it is a folder".into()))
        } else if !m.is_file() {
            Err(io("it is not a regular file (a device, FIFO or socket)".into()))
        } else if m.len() > MAX_BYTES {
            Err(io(format!(
                "it is {} bytes, more than the {MAX_BYTES} bytes a robot file may have",
                m.len()
            )))
        } else {
            Ok(())
        }
    };
    // the path's metadata first, so that a FIFO is never opened (which would wait for a writer)
    check(&std::fs::metadata(path).map_err(|e| io(e.to_string()))?)?;
    let f = std::fs::File::open(path).map_err(|e| io(e.to_string()))?;
    check(&f.metadata().map_err(|e| io(e.to_string()))?)?;
    let mut bytes = Vec::new();
    f.take(MAX_BYTES + 1)
        .read_to_end(&mut bytes)
        .map_err(|e| io(e.to_string()))?;
    if bytes.len() as u64 > MAX_BYTES {
        return Err(io(format!("it grew beyond {MAX_BYTES} bytes while it was read")));
    }
    let text = String::from_utf8(bytes).map_err(|_| io("it is not UTF-8 text".into()))?;
    Ok((text, file))
}

/// Largest `|g|` a robot file may give, m/s^2.
pub const GRAVITY_MAX_MPS2: f64 = 1000.0;

impl RobotParams {
    /// Parse a robot file's text; `file` names it in error messages.
    /// Every mistake of the file is reported at once ([`RobotError::Fields`]).
    pub fn from_toml_str(text: &str, file: &str) -> Result<Self> {
        read::read(text, file)
    }

    /// Read and validate a robot file.
    pub fn load(path: &Path) -> Result<Self> {
        let (text, file) = read_robot_file(path)?;
        Self::from_toml_str(&text, &file)
    }

    /// Check every physical constraint; the error names the file and, for each value that
    /// breaks one, the key, the value and what is valid. (The tension bounds are valid by
    /// construction.)
    pub fn validate(&self, file: &str) -> Result<()> {
        let p = self.problems();
        if p.is_empty() {
            Ok(())
        } else {
            Err(RobotError::params(file, p))
        }
    }

    /// The keys of a `[[cables]]` table, in the order of the file format.
    pub fn cable_keys() -> Vec<&'static str> {
        read::cable_keys()
    }

    /// The keys of a `[chain]` table and of one `[[chain.links]]` table, in the order of the file
    /// format.
    pub fn chain_keys() -> (Vec<&'static str>, Vec<&'static str>) {
        chain::chain_keys()
    }

    /// The degrees of freedom of the payload the cables must control: 2 (a point in the plane,
    /// free or carried by the passive arm), 3 (a rigid body: position and orientation) or, with a
    /// `[chain]`, the chain's (its joint angles and a pivoted body's orientation).
    pub fn dof(&self) -> usize {
        if let Some(chain) = &self.chain {
            return chain.freedom();
        }
        match self.payload.kind() {
            PayloadKind::Point => 2,
            PayloadKind::Body => 3,
        }
    }

    /// The first value that breaks a physical constraint ([`RobotParams::problems`]).
    pub fn check(&self) -> std::result::Result<(), FieldError> {
        match self.problems().into_iter().next() {
            Some(e) => Err(e),
            None => Ok(()),
        }
    }

    /// Every value that breaks a physical constraint (but the tension bounds, valid by
    /// construction), in the order of the file; a rule between two keys is checked only when
    /// both keys are valid on their own.
    pub fn problems(&self) -> Vec<FieldError> {
        let mut out = Vec::new();
        let g = self.gravity_mps2.0;
        if let Err(e) = finite_point("gravity_mps2", g) {
            out.push(e);
        } else if self.gravity_mps2.magnitude() > GRAVITY_MAX_MPS2 {
            out.push(bad(
                "gravity_mps2",
                format!("[{}, {}]", g[0], g[1]),
                format!("|g| must not exceed {GRAVITY_MAX_MPS2} m/s^2"),
            ));
        }
        let before = out.len();
        out.extend(FieldError::positive("base.width_m", self.base.width_m).err());
        out.extend(FieldError::positive("base.height_m", self.base.height_m).err());
        let base_ok = out.len() == before;
        if let Some(arm) = &self.arm {
            arm.problems(&self.base, base_ok, &mut out);
        }
        if let Some(c) = &self.chain {
            chain::problems(self, c, base_ok, &mut out);
        }
        for r in [
            FieldError::positive("payload.mass_kg", self.payload.mass_kg),
            FieldError::positive("payload.disk_radius_m", self.payload.disk_radius_m),
        ] {
            out.extend(r.err());
        }
        if let Some(body) = &self.payload.body {
            out.extend(FieldError::positive("payload.inertia_kgm2", body.inertia_kgm2).err());
            out.extend(finite_point("payload.com_body_m", body.com_body_m).err());
        }
        out.extend(
            payload::check_attachments(
                &self.payload,
                self.arm.is_some(),
                self.chain.is_some(),
                &self.cables,
            )
            .err(),
        );
        let n = self.dof();
        if self.cables.len() < n {
            let what = match (&self.chain, &self.payload.body) {
                (Some(c), _) => format!(
                    "the joint angles of its {} links{}",
                    c.link_count(),
                    if n > c.link_count() {
                        " and the pivoted body's orientation"
                    } else {
                        ""
                    }
                ),
                (None, Some(_)) => "a rigid body in the plane".to_string(),
                (None, None) if self.arm.is_some() => {
                    "a point in the plane, carried by a passive arm".to_string()
                }
                (None, None) => "a point in the plane".to_string(),
            };
            out.push(bad(
                "cables",
                format!("{} entries", self.cables.len()),
                format!(
                    "the payload has {n} degrees of freedom ({what}): at least {n} [[cables]] tables are needed \
                     to control them"
                ),
            ));
        }
        for (i, c) in self.cables.iter().enumerate() {
            cable::problems(i, c, &mut out);
        }
        for j in 1..self.cables.len() {
            for i in 0..j {
                let (p, q) = (self.cables[i].exit_point_m, self.cables[j].exit_point_m);
                if ((p[0] - q[0]).powi(2) + (p[1] - q[1]).powi(2)).sqrt() < 1e-6 {
                    out.push(bad(
                        &format!("cables[{j}].exit_point_m"),
                        format!("[{}, {}]", q[0], q[1]),
                        format!(
                            "coincides with cables[{i}].exit_point_m: cable exits must be distinct points"
                        ),
                    ));
                }
            }
        }
        if let (Some(c), true) = (&self.chain, out.is_empty()) {
            out.extend(chain::determinacy(self, c));
        }
        out
    }
}

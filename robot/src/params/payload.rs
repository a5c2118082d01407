//! The `[payload]` table: a point mass (`kind = "point"`, the default) or a rigid body
//! (`kind = "body"`) with its inertia, centre of mass and outline; a body's cables are attached at
//! points of it (`cables[i].attachment_body_m`).

use super::{bad, finite_point, CableParams};
use crate::field::FieldError;
use serde::{Deserialize, Serialize};

/// What the cables carry.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum PayloadKind {
    /// A point mass at the tool centre point: two degrees of freedom (drawn as a disk).
    #[default]
    Point,
    /// A rigid body in the plane: three degrees of freedom (position of the body frame's origin
    /// and orientation).
    Body,
}

/// The `[payload]` table as written: every key of either kind, checked into [`PayloadParams`].
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RawPayload {
    #[serde(default, skip_serializing_if = "is_point")]
    pub kind: PayloadKind,
    pub mass_kg: f64,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub disk_radius_m: Option<f64>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub inertia_kgm2: Option<f64>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub com_body_m: Option<[f64; 2]>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub outline_body_m: Option<Vec<[f64; 2]>>,
}

fn is_point(k: &PayloadKind) -> bool {
    *k == PayloadKind::Point
}

/// A rigid-body payload: everything a point lacks. Lengths in the body frame, whose origin is the
/// point the pose `(x, y, phi)` places (and the paths move); `phi` turns it from the world frame.
#[derive(Debug, Clone, PartialEq)]
pub struct BodyParams {
    /// `I_G`, rotational inertia about the centre of mass, kg m^2.
    pub inertia_kgm2: f64,
    /// `c`, the centre of mass in the body frame, m.
    pub com_body_m: [f64; 2],
    /// The outline (a closed polygon, body frame), m: drawing only.
    pub outline_body_m: Vec<[f64; 2]>,
}

/// The validated payload.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(into = "RawPayload", try_from = "RawPayload")]
pub struct PayloadParams {
    /// `M`, kg.
    pub mass_kg: f64,
    /// A point: the disk radius, m (drawing and spin inertia only). A body: the radius of the
    /// smallest circle about the body origin holding its outline (derived, not a key).
    pub disk_radius_m: f64,
    /// The rigid body, if the payload is one (`kind = "body"`).
    pub body: Option<BodyParams>,
}

/// Most vertices an outline may have.
pub const OUTLINE_MAX_POINTS: usize = 256;

impl PayloadParams {
    /// The payload's kind.
    pub fn kind(&self) -> PayloadKind {
        if self.body.is_some() {
            PayloadKind::Body
        } else {
            PayloadKind::Point
        }
    }
}

impl From<PayloadParams> for RawPayload {
    fn from(p: PayloadParams) -> Self {
        match p.body {
            None => RawPayload {
                kind: PayloadKind::Point,
                mass_kg: p.mass_kg,
                disk_radius_m: Some(p.disk_radius_m),
                inertia_kgm2: None,
                com_body_m: None,
                outline_body_m: None,
            },
            Some(b) => RawPayload {
                kind: PayloadKind::Body,
                mass_kg: p.mass_kg,
                disk_radius_m: None,
                inertia_kgm2: Some(b.inertia_kgm2),
                com_body_m: Some(b.com_body_m),
                outline_body_m: Some(b.outline_body_m),
            },
        }
    }
}

impl TryFrom<RawPayload> for PayloadParams {
    type Error = FieldError;
    fn try_from(raw: RawPayload) -> Result<Self, FieldError> {
        raw.checked()
    }
}

impl RawPayload {
    /// The table checked into a [`PayloadParams`]: each kind's keys present and valid, the other
    /// kind's keys refused with the reason.
    pub fn checked(self) -> Result<PayloadParams, FieldError> {
        FieldError::positive("payload.mass_kg", self.mass_kg)?;
        match self.kind {
            PayloadKind::Point => {
                let refuse = |key: &str, v: String| {
                    Err(bad(
                        &format!("payload.{key}"),
                        v,
                        "a key of a rigid-body payload, and this payload is a point (kind = \"point\", \
                         the default); remove it, or set kind = \"body\"",
                    ))
                };
                if let Some(v) = self.inertia_kgm2 {
                    return refuse("inertia_kgm2", v.to_string());
                }
                if let Some(c) = self.com_body_m {
                    return refuse("com_body_m", format!("[{}, {}]", c[0], c[1]));
                }
                if let Some(o) = &self.outline_body_m {
                    return refuse("outline_body_m", format!("{} points", o.len()));
                }
                let Some(r) = self.disk_radius_m else {
                    return Err(bad(
                        "payload.disk_radius_m",
                        "missing",
                        "a point payload needs its disk radius (m, finite > 0; drawing and spin inertia)",
                    ));
                };
                FieldError::positive("payload.disk_radius_m", r)?;
                Ok(PayloadParams {
                    mass_kg: self.mass_kg,
                    disk_radius_m: r,
                    body: None,
                })
            }
            PayloadKind::Body => {
                if let Some(r) = self.disk_radius_m {
                    return Err(bad(
                        "payload.disk_radius_m",
                        r,
                        "a rigid-body payload is drawn by its outline_body_m, not a disk; remove the key",
                    ));
                }
                let missing = |key: &str, what: &str| {
                    bad(
                        &format!("payload.{key}"),
                        "missing",
                        format!("a rigid-body payload (kind = \"body\") needs {what}"),
                    )
                };
                let inertia = self.inertia_kgm2.ok_or_else(|| {
                    missing(
                        "inertia_kgm2",
                        "its rotational inertia about the centre of mass (kg m^2, finite > 0)",
                    )
                })?;
                FieldError::positive("payload.inertia_kgm2", inertia)?;
                let com = self.com_body_m.ok_or_else(|| {
                    missing(
                        "com_body_m",
                        "its centre of mass in the body frame ([x, y] m, finite)",
                    )
                })?;
                finite_point("payload.com_body_m", com)?;
                let outline = self.outline_body_m.ok_or_else(|| {
                    missing(
                        "outline_body_m",
                        "an outline to draw ([[x, y], ...] m in the body frame, 3 or more points)",
                    )
                })?;
                check_outline(&outline)?;
                let radius = outline.iter().map(|p| p[0].hypot(p[1])).fold(0.0, f64::max);
                Ok(PayloadParams {
                    mass_kg: self.mass_kg,
                    disk_radius_m: radius,
                    body: Some(BodyParams {
                        inertia_kgm2: inertia,
                        com_body_m: com,
                        outline_body_m: outline,
                    }),
                })
            }
        }
    }
}

/// An outline: 3 to [`OUTLINE_MAX_POINTS`] finite points, enclosing a nonzero area.
fn check_outline(outline: &[[f64; 2]]) -> Result<(), FieldError> {
    let key = "payload.outline_body_m";
    if outline.len() < 3 || outline.len() > OUTLINE_MAX_POINTS {
        return Err(bad(
            key,
            format!("{} points", outline.len()),
            format!("an outline is a polygon of 3 to {OUTLINE_MAX_POINTS} points [x, y] (m, body frame)"),
        ));
    }
    for (i, p) in outline.iter().enumerate() {
        finite_point(&format!("{key}[{i}]"), *p)?;
    }
    // shoelace area
    let n = outline.len();
    let area2: f64 = (0..n)
        .map(|i| {
            let (p, q) = (outline[i], outline[(i + 1) % n]);
            p[0] * q[1] - p[1] * q[0]
        })
        .sum();
    let extent = outline.iter().map(|p| p[0].hypot(p[1])).fold(0.0, f64::max);
    if area2.abs() <= 1e-9 * extent * extent.max(1e-12) {
        return Err(bad(
            key,
            format!("{n} points"),
            "the outline encloses no area (its points are on one line); give the platform's polygon",
        ));
    }
    Ok(())
}

/// Most cables a rigid-body payload may have: its exact tension distribution enumerates the
/// active sets (`3^m` solves).
pub const BODY_MAX_CABLES: usize = crate::distribution::active_set::ENUMERATION_MAX_CABLES;

/// The payload's demands on the cables: a body's cables each carry `attachment_body_m` (3 to
/// [`BODY_MAX_CABLES`] of them, no `[arm]`; on a `[chain]`, 1 to [`BODY_MAX_CABLES`]: the
/// chain's determinacy says how many), a point's carry none.
pub(crate) fn check_attachments(
    payload: &PayloadParams,
    has_arm: bool,
    has_chain: bool,
    cables: &[CableParams],
) -> Result<(), FieldError> {
    match payload.body {
        None => {
            for (i, c) in cables.iter().enumerate() {
                if let Some(b) = c.attachment_body_m {
                    return Err(bad(
                        &format!("cables[{i}].attachment_body_m"),
                        format!("[{}, {}]", b[0], b[1]),
                        "the payload is a point, where every cable meets: an attachment point means \
                         something only for a rigid-body payload ([payload] kind = \"body\"); remove it",
                    ));
                }
            }
        }
        Some(_) => {
            if has_arm {
                return Err(bad(
                    "payload.kind",
                    "\"body\"",
                    "a rigid-body payload on the passive [arm] is not supported yet (the arm carries a \
                     point payload); remove the [arm] table for a free platform, or use kind = \"point\"",
                ));
            }
            if has_chain && cables.len() > BODY_MAX_CABLES {
                return Err(bad(
                    "cables",
                    format!("{} entries", cables.len()),
                    format!(
                        "the tensions of a rigid body on a chain are distributed by enumerating active sets: at \
                         most {BODY_MAX_CABLES} [[cables]] tables"
                    ),
                ));
            }
            if !has_chain && (cables.len() < 3 || cables.len() > BODY_MAX_CABLES) {
                return Err(bad(
                    "cables",
                    format!("{} entries", cables.len()),
                    format!(
                        "a rigid-body payload has 3 degrees of freedom (x, y, orientation): it needs 3 to \
                         {BODY_MAX_CABLES} [[cables]] tables"
                    ),
                ));
            }
            for (i, c) in cables.iter().enumerate() {
                let key = format!("cables[{i}].attachment_body_m");
                let Some(b) = c.attachment_body_m else {
                    return Err(bad(
                        &key,
                        "missing",
                        "each cable of a rigid-body payload needs its attachment point [x, y] (m, body frame)",
                    ));
                };
                finite_point(&key, b)?;
            }
        }
    }
    Ok(())
}

//! The data of a passive serial chain: its links and how the payload sits at its end.

use crate::elbow::ElbowBranch;
use crate::field::FieldError;

/// One revolute link. Its frame has its origin at the link's proximal joint and its X axis along
/// the link (towards the distal joint), its Y axis 90 degrees counter-clockwise of it.
#[derive(Debug, Clone, PartialEq)]
pub struct LinkParams {
    /// Joint-to-joint length, m.
    pub length_m: f64,
    /// Mass, kg.
    pub mass_kg: f64,
    /// The centre of mass in the link frame: along the link from its proximal joint and off it
    /// (counter-clockwise positive), m.
    pub com_m: [f64; 2],
    /// Rotational inertia about the centre of mass, kg m^2.
    pub inertia_kgm2: f64,
    /// Counts per revolution of the encoder on this link's proximal joint (the first link's
    /// angle from +X, every other link's angle relative to the link before), if it has one.
    pub encoder_counts_per_rev: Option<u32>,
}

/// A rigid body carried by the chain. Its frame has its origin at the chain's end (the last
/// link's distal joint).
#[derive(Debug, Clone, PartialEq)]
pub struct ChainBody {
    /// Mass, kg.
    pub mass_kg: f64,
    /// Rotational inertia about the centre of mass, kg m^2.
    pub inertia_kgm2: f64,
    /// The centre of mass in the body frame, m.
    pub com_m: [f64; 2],
    /// One attachment per cable in the body frame, m.
    pub attachments_m: Vec<[f64; 2]>,
}

/// How the payload sits at the chain's end.
#[derive(Debug, Clone, PartialEq)]
pub enum ChainPayload {
    /// A point mass at the end, pivoting freely (its spin carries no moment and is not a
    /// coordinate); every cable is attached at the end.
    PivotPoint { mass_kg: f64 },
    /// A body pivoting freely about the end: its orientation from +X is one more coordinate.
    PivotBody(ChainBody),
    /// A body fixed to the last link: its orientation is the last link's angle plus `angle_rad`.
    Welded { body: ChainBody, angle_rad: f64 },
}

impl ChainPayload {
    /// The body, if the payload is one.
    pub fn body(&self) -> Option<&ChainBody> {
        match self {
            ChainPayload::PivotPoint { .. } => None,
            ChainPayload::PivotBody(b) | ChainPayload::Welded { body: b, .. } => Some(b),
        }
    }
}

/// A passive serial chain of 1 to 3 revolute links and its payload.
#[derive(Debug, Clone, PartialEq)]
pub struct ChainParams {
    /// The base joint, m.
    pub base_joint_m: [f64; 2],
    /// The links from the base outwards.
    pub links: Vec<LinkParams>,
    /// The branch of the two-link inverse kinematics of links 1 and 2 (a two- or three-link
    /// chain; a one-link chain has one solution).
    pub elbow_branch: ElbowBranch,
    pub payload: ChainPayload,
}

/// The largest number of links.
pub const MAX_LINKS: usize = 3;

fn finite(key: &str, v: f64) -> Option<FieldError> {
    (!v.is_finite()).then(|| FieldError::new(key, v, "must be a finite number"))
}

fn point(p: [f64; 2]) -> String {
    format!("[{}, {}]", p[0], p[1])
}

impl ChainParams {
    /// The number of links `n`.
    pub fn link_count(&self) -> usize {
        self.links.len()
    }

    /// The degrees of freedom: the `n` joint angles, plus the orientation of a pivoted body.
    pub fn freedom(&self) -> usize {
        self.links.len() + usize::from(matches!(self.payload, ChainPayload::PivotBody(_)))
    }

    /// Every value that breaks a physical constraint, for a chain carried by `cables` cables
    /// (keys under `chain.`).
    pub fn problems(&self, cables: usize) -> Vec<FieldError> {
        let mut out = Vec::new();
        let n = self.links.len();
        if n == 0 || n > MAX_LINKS {
            out.push(FieldError::new(
                "chain.links",
                format!("{n} links"),
                format!("a chain has 1 to {MAX_LINKS} links"),
            ));
        }
        if !(self.base_joint_m[0].is_finite() && self.base_joint_m[1].is_finite()) {
            out.push(FieldError::new(
                "chain.base_joint_m",
                point(self.base_joint_m),
                "must be two finite numbers [x, y]",
            ));
        }
        for (k, l) in self.links.iter().enumerate() {
            let key = |f: &str| format!("chain.links[{k}].{f}");
            out.extend(FieldError::positive(&key("length_m"), l.length_m).err());
            out.extend(FieldError::positive(&key("mass_kg"), l.mass_kg).err());
            out.extend(FieldError::non_negative(&key("inertia_kgm2"), l.inertia_kgm2).err());
            if !(l.com_m[0].is_finite() && l.com_m[1].is_finite()) {
                out.push(FieldError::new(
                    key("com_m"),
                    point(l.com_m),
                    "must be two finite numbers [along, off] m in the link frame",
                ));
            }
            if l.encoder_counts_per_rev == Some(0) {
                out.push(FieldError::new(
                    key("encoder_counts_per_rev"),
                    0,
                    "must be >= 1 (or absent: no encoder)",
                ));
            }
        }
        match &self.payload {
            ChainPayload::PivotPoint { mass_kg } => {
                out.extend(FieldError::positive("chain.payload.mass_kg", *mass_kg).err());
            }
            ChainPayload::PivotBody(body) => body_problems(body, cables, true, &mut out),
            ChainPayload::Welded { body, angle_rad } => {
                out.extend(finite("chain.payload.angle_rad", *angle_rad));
                body_problems(body, cables, false, &mut out);
            }
        }
        out
    }

    /// The first problem, if any ([`ChainParams::problems`]).
    pub fn check(&self, cables: usize) -> Result<(), FieldError> {
        match self.problems(cables).into_iter().next() {
            Some(e) => Err(e),
            None => Ok(()),
        }
    }
}

fn body_problems(body: &ChainBody, cables: usize, pivot: bool, out: &mut Vec<FieldError>) {
    out.extend(FieldError::positive("chain.payload.mass_kg", body.mass_kg).err());
    // a pivoted body's inertia is the only inertia of its coordinate: it must be positive
    let inertia = "chain.payload.inertia_kgm2";
    if pivot {
        out.extend(FieldError::positive(inertia, body.inertia_kgm2).err());
    } else {
        out.extend(FieldError::non_negative(inertia, body.inertia_kgm2).err());
    }
    if !(body.com_m[0].is_finite() && body.com_m[1].is_finite()) {
        out.push(FieldError::new(
            "chain.payload.com_m",
            point(body.com_m),
            "must be two finite numbers [x, y] m in the body frame",
        ));
    }
    if body.attachments_m.len() != cables {
        out.push(FieldError::new(
            "chain.payload.attachments_m",
            format!("{} attachments", body.attachments_m.len()),
            format!("one attachment per cable: the robot has {cables} cables"),
        ));
    }
    for (i, a) in body.attachments_m.iter().enumerate() {
        if !(a[0].is_finite() && a[1].is_finite()) {
            out.push(FieldError::new(
                format!("chain.payload.attachments_m[{i}]"),
                point(*a),
                "must be two finite numbers [x, y] m in the body frame",
            ));
        }
    }
}

//! The `[chain]` table: a passive serial chain of 1 to 3 revolute links carrying the payload
//! (docs/model.md section "Passive chains"). The table holds the chain's own values (its base
//! joint, elbow branch, how the payload sits at its end and its `[[chain.links]]`); the payload's
//! values stay in `[payload]` and each cable's `attachment_body_m`, and are assembled into the
//! [`ChainParams`] once, when the file is read.

use super::keys::{shown, Keys, Mistakes};
use super::{bad, BaseParams, ElbowBranch, RobotParams};
use crate::chain::params::{ChainBody, ChainParams, ChainPayload, LinkParams};
use crate::chain::{Chain, ChainError};
use crate::field::FieldError;
use serde::{Serialize, Serializer};

/// How the payload sits at the chain's end (`payload_joint`).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum Joint {
    Pivot,
    Welded,
}

/// The `[chain]` table as read, before the payload is assembled into it.
#[derive(Debug, Clone)]
pub(crate) struct RawChain {
    base_joint_m: [f64; 2],
    elbow_branch: ElbowBranch,
    joint: Option<Joint>,
    welded_angle_rad: f64,
    links: Vec<LinkParams>,
}

const BRANCH_WHY: &str =
    "must be \"positive\" (the elbow clockwise of the line from the base joint to the end of \
     link 2) or \"negative\"";

/// Read `[chain]` key by key (every mistake of form, unknown keys with the nearest valid key).
pub(crate) fn read_chain(t: toml::Table) -> (RawChain, Mistakes) {
    let mut k = Keys::new(t, "chain", "[chain]");
    let raw = chain_from(&mut k);
    (raw, k.finish(&|_| None))
}

/// The keys of `[chain]` and of one `[[chain.links]]` table, in the order they are read.
pub(crate) fn chain_keys() -> (Vec<&'static str>, Vec<&'static str>) {
    let mut k = Keys::new(toml::Table::new(), "chain", "[chain]").quiet();
    chain_from(&mut k);
    let mut l = Keys::new(toml::Table::new(), "", "").quiet();
    link_from(&mut l);
    (k.known().to_vec(), l.known().to_vec())
}

fn link_from(l: &mut Keys) -> LinkParams {
    LinkParams {
        length_m: l.float("length_m", "joint to joint, m"),
        mass_kg: l.float("mass_kg", "kg"),
        com_m: l.point(
            "com_m",
            "the centre of mass [along, off] in the link frame (from the proximal joint), m",
        ),
        inertia_kgm2: l.float("inertia_kgm2", "about the centre of mass, kg m^2"),
        encoder_counts_per_rev: match l.value("encoder_counts_per_rev", "") {
            None => None,
            Some(toml::Value::Integer(c)) if (1..=u32::MAX as i64).contains(&c) => Some(c as u32),
            Some(v) => {
                l.mistake(
                    "encoder_counts_per_rev",
                    shown(&v),
                    format!(
                        "must be a whole number from 1 to {} (counts per revolution), or absent: no encoder",
                        u32::MAX
                    ),
                );
                None
            }
        },
    }
}

fn chain_from(k: &mut Keys) -> RawChain {
    let base_joint_m = k.point("base_joint_m", "O, the chain's base joint, m");
    let branch = k.value("elbow_branch", "");
    let joint = match k.value(
        "payload_joint",
        "\"pivot\" (the payload turns freely about the chain's end) or \"welded\" (fixed to the last link)",
    ) {
        Some(toml::Value::String(s)) if s == "pivot" => Some(Joint::Pivot),
        Some(toml::Value::String(s)) if s == "welded" => Some(Joint::Welded),
        Some(v) => {
            k.mistake(
                "payload_joint",
                shown(&v),
                "must be \"pivot\" (the payload turns freely about the chain's end) or \"welded\" (fixed to the last link)",
            );
            None
        }
        None => None,
    };
    let angle = k.value("welded_angle_rad", "");
    let welded_angle_rad = match (&angle, joint) {
        (None, _) => 0.0,
        (Some(v), Some(Joint::Pivot)) => {
            k.mistake(
                "welded_angle_rad",
                shown(v),
                "means something only for a welded payload (payload_joint = \"welded\"): a pivoted payload \
                 turns freely; remove it",
            );
            0.0
        }
        (Some(v), _) => match v {
            toml::Value::Float(x) => *x,
            toml::Value::Integer(i) => *i as f64,
            _ => {
                k.mistake(
                    "welded_angle_rad",
                    shown(v),
                    "must be a number: the body's orientation from the last link, rad",
                );
                0.0
            }
        },
    };
    let mut links = Vec::new();
    match k.value("links", "one [[chain.links]] table per link, 1 to 3") {
        Some(toml::Value::Array(items)) => {
            for (i, item) in items.into_iter().enumerate() {
                let toml::Value::Table(t) = item else {
                    k.mistake(
                        &format!("links[{i}]"),
                        shown(&item),
                        "must be a table: write each link as a [[chain.links]] table",
                    );
                    continue;
                };
                let mut l = Keys::new(t, &format!("chain.links[{i}]"), "[[chain.links]]");
                links.push(link_from(&mut l));
                let m = l.finish(&|_| None);
                for e in m {
                    k.mistake(&e.key.replacen("chain.", "", 1), e.value, e.reason);
                }
            }
        }
        Some(v) => k.mistake(
            "links",
            shown(&v),
            "must be an array of tables: write each link as a [[chain.links]] table",
        ),
        None => {}
    }
    let n = links.len();
    let elbow_branch = match branch {
        Some(v) if n == 1 => {
            k.mistake(
                "elbow_branch",
                shown(&v),
                "a one-link chain has one solution: the branch chooses between the two solutions of links 1 \
                 and 2; remove it",
            );
            ElbowBranch::Positive
        }
        Some(toml::Value::String(s)) if s == "positive" => ElbowBranch::Positive,
        Some(toml::Value::String(s)) if s == "negative" => ElbowBranch::Negative,
        Some(v) => {
            k.mistake("elbow_branch", shown(&v), BRANCH_WHY);
            ElbowBranch::Positive
        }
        None => {
            if n >= 2 {
                k.mistake(
                    "elbow_branch",
                    "(missing)",
                    format!("missing: a chain of two or three links needs its branch; {BRANCH_WHY}"),
                );
            }
            ElbowBranch::Positive
        }
    };
    RawChain {
        base_joint_m,
        elbow_branch,
        joint,
        welded_angle_rad,
        links,
    }
}

/// The payload at the chain's end, from `[payload]` and the cables' attachments.
fn chain_payload(joint: Joint, angle_rad: f64, p: &RobotParams) -> Result<ChainPayload, FieldError> {
    let body = p.payload.body.as_ref().map(|b| ChainBody {
        mass_kg: p.payload.mass_kg,
        inertia_kgm2: b.inertia_kgm2,
        com_m: b.com_body_m,
        attachments_m: p
            .cables
            .iter()
            .map(|c| c.attachment_body_m.unwrap_or([f64::NAN; 2]))
            .collect(),
    });
    match (joint, body) {
        (Joint::Pivot, None) => Ok(ChainPayload::PivotPoint {
            mass_kg: p.payload.mass_kg,
        }),
        (Joint::Pivot, Some(b)) => Ok(ChainPayload::PivotBody(b)),
        (Joint::Welded, Some(body)) => Ok(ChainPayload::Welded { body, angle_rad }),
        (Joint::Welded, None) => Err(bad(
            "chain.payload_joint",
            "\"welded\"",
            "the payload is a point, which has no orientation to fix to the last link: write payload_joint = \
             \"pivot\", or make the payload a rigid body ([payload] kind = \"body\")",
        )),
    }
}

/// Assemble the chain of `raw` with the payload of `p` (a mistake if it cannot be; then, and
/// where `payload_joint` was not read, a pivot stands in, so that the links are still checked).
pub(crate) fn assemble(raw: RawChain, p: &RobotParams, mistakes: &mut Mistakes) -> ChainParams {
    let joint = raw.joint.unwrap_or(Joint::Pivot);
    let payload = chain_payload(joint, raw.welded_angle_rad, p).unwrap_or_else(|e| {
        mistakes.push(e);
        chain_payload(Joint::Pivot, 0.0, p).expect("a pivot takes every payload")
    });
    ChainParams {
        base_joint_m: raw.base_joint_m,
        links: raw.links,
        elbow_branch: raw.elbow_branch,
        payload,
    }
}

impl ChainParams {
    /// The same chain with the payload's values taken again from `p` (its `[payload]` and its
    /// cables' attachments, after one of them was changed), its joint kept.
    pub fn with_payload_of(&self, p: &RobotParams) -> ChainParams {
        let (joint, angle) = match &self.payload {
            ChainPayload::Welded { angle_rad, .. } => (Joint::Welded, *angle_rad),
            _ => (Joint::Pivot, 0.0),
        };
        let mut out = self.clone();
        if let Ok(payload) = chain_payload(joint, angle, p) {
            out.payload = payload;
        }
        out
    }
}

/// A key of [`ChainParams::problems`] as the file spells it; `None` for the payload's values,
/// which `[payload]` and the cables' checks report.
fn file_key(key: &str) -> Option<String> {
    if key == "chain.payload.angle_rad" {
        return Some("chain.welded_angle_rad".into());
    }
    (!key.starts_with("chain.payload.")).then(|| key.to_string())
}

/// Every value of the chain that breaks a physical constraint, into `out`: the `[arm]` beside it,
/// the links, the base joint outside the base polygon, and (when the robot has no other mistake)
/// the cables that cannot determine its motion, on key `chain`.
pub(crate) fn problems(p: &RobotParams, c: &ChainParams, base_ok: bool, out: &mut Vec<FieldError>) {
    if p.arm.is_some() {
        out.push(bad(
            "chain",
            "(a table)",
            "a robot has one passive chain, and this file has [arm] and [chain]: [arm] is the paper's two-link \
             chain in its own form, [chain] the general one (1 to 3 links); write one of them",
        ));
    }
    for e in c.problems(p.cables.len()) {
        if let Some(key) = file_key(&e.key) {
            out.push(e.with_key(key));
        }
    }
    let [x, y] = c.base_joint_m;
    if base_ok && x.is_finite() && y.is_finite() {
        let BaseParams { width_m, height_m } = p.base;
        let (hw, hh) = (width_m / 2.0, height_m / 2.0);
        if x.abs() > hw * (1.0 + 1e-9) || y.abs() > hh * (1.0 + 1e-9) {
            out.push(bad(
                "chain.base_joint_m",
                format!("[{x}, {y}]"),
                format!("the base joint must lie on or inside the base polygon |x| <= {hw}, |y| <= {hh}"),
            ));
        }
    }
}

/// The cables' determinacy of the chain, on key `chain` (run once every other value is valid).
pub(crate) fn determinacy(p: &RobotParams, c: &ChainParams) -> Option<FieldError> {
    let exits = p
        .cables
        .iter()
        .map(|k| nalgebra::Vector2::from(k.exit_point_m))
        .collect();
    match Chain::new(c.clone(), p.gravity_mps2.vector(), exits) {
        Err(ChainError::Undetermined {
            freedom,
            rank,
            reason,
            ..
        }) => Some(bad(
            "chain",
            format!(
                "{} links, {} payload, {} cables",
                c.link_count(),
                joint_word(c),
                p.cables.len()
            ),
            format!("the cables cannot determine the chain's motion (rank {rank} of {freedom}): {reason}"),
        )),
        Err(ChainError::Fields(f)) => f.into_iter().next(),
        Err(e) => Some(bad("chain", "(a table)", e.to_string())),
        Ok(_) => None,
    }
}

/// `pivot point`, `pivot body` or `welded body`.
pub fn joint_word(c: &ChainParams) -> &'static str {
    match c.payload {
        ChainPayload::PivotPoint { .. } => "pivoted point",
        ChainPayload::PivotBody(_) => "pivoted body",
        ChainPayload::Welded { .. } => "welded body",
    }
}

#[derive(Serialize)]
struct LinkTable {
    length_m: f64,
    mass_kg: f64,
    com_m: [f64; 2],
    inertia_kgm2: f64,
    #[serde(skip_serializing_if = "Option::is_none")]
    encoder_counts_per_rev: Option<u32>,
}

#[derive(Serialize)]
struct ChainTable {
    base_joint_m: [f64; 2],
    #[serde(skip_serializing_if = "Option::is_none")]
    elbow_branch: Option<ElbowBranch>,
    payload_joint: &'static str,
    #[serde(skip_serializing_if = "Option::is_none")]
    welded_angle_rad: Option<f64>,
    links: Vec<LinkTable>,
}

/// `[chain]` written back with the file's keys (the payload's values are in `[payload]`).
pub(crate) fn serialize<S: Serializer>(c: &Option<ChainParams>, s: S) -> Result<S::Ok, S::Error> {
    c.as_ref()
        .map(|c| ChainTable {
            base_joint_m: c.base_joint_m,
            elbow_branch: (c.link_count() >= 2).then_some(c.elbow_branch),
            payload_joint: match c.payload {
                ChainPayload::Welded { .. } => "welded",
                _ => "pivot",
            },
            welded_angle_rad: match c.payload {
                ChainPayload::Welded { angle_rad, .. } => Some(angle_rad),
                _ => None,
            },
            links: c
                .links
                .iter()
                .map(|l| LinkTable {
                    length_m: l.length_m,
                    mass_kg: l.mass_kg,
                    com_m: l.com_m,
                    inertia_kgm2: l.inertia_kgm2,
                    encoder_counts_per_rev: l.encoder_counts_per_rev,
                })
                .collect(),
        })
        .serialize(s)
}

//! Forward and inverse kinematics of a chain, the payload's Jacobian and the joint encoders.
//!
//! The payload pose is the chain's end `p` (the body frame's origin for a body) and, for a body,
//! its orientation `phi` (`q_n + angle_rad` welded, the last coordinate pivoted). Inverse
//! kinematics exists where the pose fixes the coordinates: one link, the angle of `p - O` (`p` on
//! the circle of radius `l_1`); two links, the two elbow branches of the paper's arm; three links
//! with a welded body, `q_3 = phi - angle_rad`, the wrist `p - l_3 (cos q_3, sin q_3)` and the
//! two-link solution for it; a pivoted body adds `phi` as its own coordinate.

use super::{Chain, ChainError, ChainPayload};
use crate::elbow::ElbowBranch;
use nalgebra::{DMatrix, DVector, Vector2};

/// The positions of a chain at one configuration.
#[derive(Debug, Clone, PartialEq)]
pub struct ChainPose {
    /// The base joint, every joint between links, and the chain's end, m (`n + 1` points).
    pub joints: Vec<Vector2<f64>>,
    /// The chain's end: the payload point, or the body frame's origin, m.
    pub end: Vector2<f64>,
    /// The body's orientation from +X, rad (none for a point payload).
    pub phi: Option<f64>,
    /// Each cable's attachment point in the world, m.
    pub attachments: Vec<Vector2<f64>>,
}

/// Tolerance on the distance from the circle a one-link chain's end moves on, m per m of link.
pub const CIRCLE_TOL: f64 = 1e-9;

fn unit(a: f64) -> Vector2<f64> {
    Vector2::new(a.cos(), a.sin())
}

/// The two-link inverse kinematics of the paper's arm (the same arithmetic): absolute angles
/// `(phi1, phi2)` putting the end of links `z1`, `z2` from `o` at `p` on the branch `sign`.
pub fn two_link_ik(
    o: Vector2<f64>,
    p: Vector2<f64>,
    z1: f64,
    z2: f64,
    sign: f64,
) -> Result<(f64, f64), ChainError> {
    let d = p - o;
    let r = d.norm();
    let (rmin, rmax) = ((z1 - z2).abs(), z1 + z2);
    if !r.is_finite() || r > rmax || r < rmin {
        return Err(ChainError::Unreachable {
            point: p,
            reason: format!(
                "distance {r:.4} m from the joint at ({:.4}, {:.4}) m, reachable annulus [{rmin:.4}, {rmax:.4}] m",
                o.x, o.y
            ),
        });
    }
    let cos2r = ((r * r - z1 * z1 - z2 * z2) / (2.0 * z1 * z2)).clamp(-1.0, 1.0);
    let phi2r = sign * cos2r.acos();
    let phi1 = d.y.atan2(d.x) - (z2 * phi2r.sin()).atan2(z1 + z2 * phi2r.cos());
    Ok((phi1, phi1 + phi2r))
}

impl Chain {
    /// Forward kinematics: every joint, the end, the body's orientation and the attachments.
    pub fn fk(&self, q: &DVector<f64>) -> ChainPose {
        let joints: Vec<_> = self.joints.iter().map(|a| self.at(q, a)).collect();
        ChainPose {
            end: joints[self.link_count()],
            joints,
            phi: self.payload_phi(q),
            attachments: self.attachments.iter().map(|a| self.at(q, a)).collect(),
        }
    }

    /// The body's orientation at `q` (none for a point payload).
    pub fn payload_phi(&self, q: &DVector<f64>) -> Option<f64> {
        let n = self.link_count();
        match &self.params.payload {
            ChainPayload::PivotPoint { .. } => None,
            ChainPayload::PivotBody(_) => Some(q[n]),
            ChainPayload::Welded { angle_rad, .. } => Some(q[n - 1] + angle_rad),
        }
    }

    /// The task coordinates a path gives the payload: its position, and its orientation where
    /// the pose takes one ([`super::RestOrientation::Given`]: a body pivoting, or welded to three
    /// links), 2 or 3. A body welded to one or two links has the orientation its joints give it:
    /// an output of the path, not a coordinate of it.
    pub fn task_dim(&self) -> usize {
        2 + usize::from(self.rest_orientation() == super::RestOrientation::Given)
    }

    /// The Jacobian of the payload pose w.r.t. `q`: `(x, y)` of the end (2 x f) for a point,
    /// `(x, y, phi)` (3 x f) for a body.
    pub fn payload_jacobian(&self, q: &DVector<f64>) -> DMatrix<f64> {
        let jp = self.anchor_jacobian(q, &self.joints[self.link_count()]);
        let n = self.link_count();
        let k = match self.params.payload {
            ChainPayload::PivotPoint { .. } => return jp,
            ChainPayload::PivotBody(_) => n,
            ChainPayload::Welded { .. } => n - 1,
        };
        let mut out = jp.insert_row(2, 0.0);
        out[(2, k)] = 1.0;
        out
    }

    /// `Jd qd` of the payload pose (the pose's acceleration at `qdd = 0`).
    pub fn payload_jd_qd(&self, q: &DVector<f64>, qd: &DVector<f64>) -> DVector<f64> {
        let a = self.anchor_jd_qd(q, qd, &self.joints[self.link_count()]);
        match self.params.payload {
            ChainPayload::PivotPoint { .. } => DVector::from_column_slice(a.as_slice()),
            _ => DVector::from_column_slice(&[a.x, a.y, 0.0]),
        }
    }

    /// Both elbow branches `[positive, negative]` of a two-link chain with a point payload at `p`.
    pub fn ik_branches(&self, p: Vector2<f64>) -> Result<[DVector<f64>; 2], ChainError> {
        let l = &self.params.links;
        if l.len() != 2 || !matches!(self.params.payload, ChainPayload::PivotPoint { .. }) {
            return Err(ChainError::Pose(
                "elbow branches are those of a two-link chain with a point payload".into(),
            ));
        }
        let o = self.base_joint();
        let solve = |b: ElbowBranch| {
            two_link_ik(o, p, l[0].length_m, l[1].length_m, b.sign())
                .map(|(a, b)| DVector::from_column_slice(&[a, b]))
        };
        Ok([solve(ElbowBranch::Positive)?, solve(ElbowBranch::Negative)?])
    }

    /// Inverse kinematics on the configured elbow branch: the coordinates that put the chain's
    /// end at `p` with the body at `phi`. `phi` is required where it is a coordinate of its own
    /// (a pivoted body) or fixes the last link (three links, welded), and refused where the
    /// joints imply it.
    pub fn ik(&self, p: Vector2<f64>, phi: Option<f64>) -> Result<DVector<f64>, ChainError> {
        let n = self.link_count();
        let l = &self.params.links;
        let o = self.base_joint();
        let pivot_body = matches!(self.params.payload, ChainPayload::PivotBody(_));
        let needs_phi = pivot_body || (n == 3 && matches!(self.params.payload, ChainPayload::Welded { .. }));
        let phi = match (needs_phi, phi) {
            (true, Some(v)) if v.is_finite() => Some(v),
            (true, _) => {
                return Err(ChainError::Pose(
                    "this chain's payload pose needs a finite orientation phi (rad)".into(),
                ))
            }
            (false, Some(_)) => {
                return Err(ChainError::Pose(
                    "this chain's joints fix the payload's orientation: give the position alone".into(),
                ))
            }
            (false, None) => None,
        };
        let sign = self.params.elbow_branch.sign();
        let mut q: Vec<f64> = match n {
            1 => {
                let d = p - o;
                let (r, len) = (d.norm(), l[0].length_m);
                if !r.is_finite() || (r - len).abs() > CIRCLE_TOL * len.max(1.0) {
                    return Err(ChainError::Unreachable {
                        point: p,
                        reason: format!(
                            "a one-link chain's end moves on the circle of radius {len:.4} m about ({:.4}, {:.4}) m; this point is {r:.4} m from it",
                            o.x, o.y
                        ),
                    });
                }
                vec![d.y.atan2(d.x)]
            }
            2 => {
                let (a, b) = two_link_ik(o, p, l[0].length_m, l[1].length_m, sign)?;
                vec![a, b]
            }
            _ => {
                let ChainPayload::Welded { angle_rad, .. } = self.params.payload else {
                    return Err(ChainError::Pose(
                        "a three-link chain has an inverse kinematics only with a welded body".into(),
                    ));
                };
                let q3 = phi.unwrap_or(0.0) - angle_rad;
                let wrist = p - l[2].length_m * unit(q3);
                let (a, b) = two_link_ik(o, wrist, l[0].length_m, l[1].length_m, sign)?;
                vec![a, b, q3]
            }
        };
        if pivot_body {
            q.extend(phi);
        }
        Ok(DVector::from_vec(q))
    }

    /// The encoder counts at `q`: on each link's proximal joint, the first link's angle and every
    /// other link's angle relative to the link before, `floor(angle / res)` with
    /// `res = 2 pi / counts_per_rev`. Errors when a link has no encoder.
    pub fn encoder_counts(&self, q: &DVector<f64>) -> Result<Vec<i64>, ChainError> {
        (0..self.link_count())
            .map(|k| {
                let res = self.encoder_resolution(k)?;
                let rel = if k == 0 { q[0] } else { q[k] - q[k - 1] };
                Ok((rel / res).floor() as i64)
            })
            .collect()
    }

    /// The chain's sensor: the joint angles `q_1 .. q_n` (absolute) from the encoder counts, each
    /// relative angle read at the middle of its count, `(count + 1/2) res` (error at most
    /// `res / 2` per joint). A pivoted body's orientation has no link encoder and is not returned.
    pub fn joints_from_encoders(&self, counts: &[i64]) -> Result<DVector<f64>, ChainError> {
        if counts.len() != self.link_count() {
            return Err(ChainError::Encoder(format!(
                "{} counts for {} links",
                counts.len(),
                self.link_count()
            )));
        }
        let mut q = Vec::with_capacity(counts.len());
        let mut prev = 0.0;
        for (k, &c) in counts.iter().enumerate() {
            let a = prev + (c as f64 + 0.5) * self.encoder_resolution(k)?;
            q.push(a);
            prev = a;
        }
        Ok(DVector::from_vec(q))
    }

    /// Forward kinematics from the encoder counts (a chain whose coordinates are all joints).
    pub fn fk_from_encoders(&self, counts: &[i64]) -> Result<ChainPose, ChainError> {
        if self.freedom() != self.link_count() {
            return Err(ChainError::Encoder(
                "a pivoted body's orientation is not measured by the link encoders".into(),
            ));
        }
        Ok(self.fk(&self.joints_from_encoders(counts)?))
    }

    fn encoder_resolution(&self, k: usize) -> Result<f64, ChainError> {
        match self.params.links[k].encoder_counts_per_rev {
            Some(c) if c > 0 => Ok(std::f64::consts::TAU / c as f64),
            _ => Err(ChainError::Encoder(format!("link {k} has no encoder"))),
        }
    }
}

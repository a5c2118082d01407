//! Which chains the cables can drive. The freedom `f` is the chain's `n` joint angles, plus one
//! for a body pivoting at the end (its orientation). The tensions reach the coordinates through
//! the `f x m` structure matrix `W = -J_c^T`; the motion is determined when `W` has rank `f`:
//! then `W T = Q` has a solution for every generalised force `Q`, unique when `m = f` and a
//! family (`m - f` free tensions, the redundancy) when `m > f`.
//!
//! Cables that all pull at one point (a point payload) give that point a force in the plane:
//! rank at most 2, so a point payload determines at most two joints. A pivoted body's
//! orientation is reached only through the moments of cables attached at different points of the
//! body; cables attached at the pivot alone leave it free (rank deficient, refused). A welded
//! body's cables give a force and a moment: rank at most 3, so three links with a welded body on
//! three cables is the largest determinate chain (a 3-dof hybrid).

use super::{Chain, ChainError, ChainPayload};
use nalgebra::{DMatrix, DVector};

/// Below this ratio to the largest singular value a singular value of `W` counts as zero.
pub const RANK_RATIO: f64 = 1e-9;

/// How the cables determine a chain's motion at one configuration.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Determinacy {
    /// Degrees of freedom `f`.
    pub freedom: usize,
    /// Cables `m`.
    pub cables: usize,
    /// Rank of `W` (equal to `f`: the chain was accepted).
    pub rank: usize,
}

impl Determinacy {
    /// More cables than degrees of freedom: the tensions are not unique.
    pub fn redundant(&self) -> bool {
        self.cables > self.freedom
    }
}

/// The numerical rank of `w` and its smallest and largest singular values.
pub(crate) fn rank(w: &DMatrix<f64>) -> (usize, f64, f64) {
    if w.is_empty() {
        return (0, 0.0, 0.0);
    }
    let s = w.clone().svd(false, false).singular_values;
    let max = s.max();
    let r = s.iter().filter(|&&v| v > RANK_RATIO * max && v > 0.0).count();
    (r, s.min(), max)
}

impl Chain {
    /// The largest rank `W` can have for this payload, whatever the pose, and why.
    pub fn rank_bound(&self) -> (usize, &'static str) {
        let m = self.cable_count();
        match self.params.payload {
            ChainPayload::PivotPoint { .. } => (
                m.min(2),
                "every cable pulls at the one point of the payload, a force in the plane: at most 2 generalised forces",
            ),
            _ => (
                m.min(3),
                "the cables give the body a force in the plane and a moment: at most 3 generalised forces",
            ),
        }
    }

    /// Whether the cables determine the motion at `q`: an error with the freedom, the cable
    /// count, the rank of `W(q)` and the reason when they do not.
    pub fn determinacy(&self, q: &DVector<f64>) -> Result<Determinacy, ChainError> {
        let (f, m) = (self.freedom(), self.cable_count());
        let (r, _, _) = rank(&self.structure_matrix(q));
        let (bound, why) = self.rank_bound();
        let refuse = |reason: String| ChainError::Undetermined {
            freedom: f,
            cables: m,
            rank: r,
            q: Chain::q_vec(q),
            reason,
        };
        if m < f {
            return Err(refuse(format!(
                "fewer cables than degrees of freedom (at least {f} cables are needed)"
            )));
        }
        if bound < f {
            return Err(refuse(format!("{why}, fewer than the {f} degrees of freedom")));
        }
        if r < f {
            return Err(refuse(format!(
                "at this configuration the cables' generalised forces span only {r} of the {f} degrees of freedom (parallel cables, or a pivoted body's cables all through its pivot)"
            )));
        }
        Ok(Determinacy {
            freedom: f,
            cables: m,
            rank: r,
        })
    }
}

//! The branch of a two-link inverse kinematics: which of its two solutions the paper's arm, and a
//! chain's links 1 and 2, take (`elbow_branch` of `[arm]` and of `[chain]`).

use serde::{Deserialize, Serialize};

/// Which of the two inverse-kinematics solutions the passive arm takes.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum ElbowBranch {
    /// `phi2r = phi2 - phi1 = +acos(...) > 0`: the elbow lies clockwise of the line O->P
    /// (on the -X side when P is below O).
    Positive,
    /// `phi2r < 0`: the mirror branch.
    Negative,
}

impl ElbowBranch {
    /// `+1` or `-1`, the sign of `phi2r`.
    pub fn sign(self) -> f64 {
        match self {
            ElbowBranch::Positive => 1.0,
            ElbowBranch::Negative => -1.0,
        }
    }
}

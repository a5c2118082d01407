//! Smooth timing of a payload on a passive chain: the time-optimal profile of each piece averaged
//! over the chain's longest natural period on its elastic cables ([`SmoothProfile`], as the point
//! payload's and the rigid body's smooth timings), so that every step of the path acceleration
//! becomes a ramp lasting one period (continuous tensions, bounded jerk). The average is not
//! inside the tension rows in general: the planner verifies it densely and slows it down until it
//! passes, aiming inside the bounds by [`SMOOTH_MARGIN`] of their range.

use crate::chain_rows::joint_point;
use crate::pose_path::PosePath;
pub use crate::pose_plan::SMOOTH_MARGIN;
use crate::profile::{SmoothProfile, TableProfile};
use crate::smooth::DEFAULT_WINDOW_FRACTION;
use nalgebra::{DMatrix, DVector};
use taut_robot::chain::Chain;
use taut_robot::params::CableParams;

/// Points along a piece where the natural period is evaluated.
const PERIOD_SAMPLES: usize = 33;

/// The cables' stiffness in the chain's coordinates at `q`, `K = W diag(k_i) W^T` (N m/rad or
/// N/m per coordinate), `k_i = E A_i / (l_i + l_route_i)` with the drive pulleys held still and
/// the pretension's geometric stiffness and gravity's left out.
pub fn cable_stiffness(chain: &Chain, cables: &[CableParams], q: &DVector<f64>) -> DMatrix<f64> {
    let w = chain.structure_matrix(q);
    let lengths = chain.cable_lengths(q);
    let k = DVector::from_iterator(
        cables.len(),
        cables
            .iter()
            .zip(&lengths)
            .map(|(c, l)| c.axial_rigidity_n() / (l + c.route_length_m)),
    );
    &w * DMatrix::from_diagonal(&k) * w.transpose()
}

/// The longest natural period of the chain on its elastic cables along `path`, s: at each of 33
/// evenly spaced points the slowest mode of `K v = omega^2 M(q) v` ([`cable_stiffness`]).
/// `None` if the pose is out of reach or the cables do not make `K` positive definite somewhere.
pub fn chain_natural_period(chain: &Chain, cables: &[CableParams], path: &PosePath) -> Option<f64> {
    let mut longest = 0.0f64;
    let mut near: Option<DVector<f64>> = None;
    for k in 0..PERIOD_SAMPLES {
        let s = path.length() * k as f64 / (PERIOD_SAMPLES - 1) as f64;
        let jp = joint_point(chain, &path.at(s), near.as_ref()).ok()?;
        let stiff = cable_stiffness(chain, cables, &jp.q);
        // omega^2 are the eigenvalues of L^-1 K L^-T with M = L L^T (symmetric)
        let l = chain.mass_matrix(&jp.q).cholesky()?.l();
        let li = l.try_inverse()?;
        let sym = &li * stiff * li.transpose();
        let w2_min = sym.symmetric_eigen().eigenvalues.min();
        if !(w2_min > 0.0 && w2_min.is_finite()) {
            return None;
        }
        longest = longest.max(2.0 * std::f64::consts::PI / w2_min.sqrt());
        near = Some(jp.q);
    }
    Some(longest)
}

/// The smooth profile of one piece: `base` (its time-optimal profile) averaged over the chain's
/// longest natural period along the piece, or [`DEFAULT_WINDOW_FRACTION`] of its duration if the
/// period is undefined.
pub(crate) fn smooth_piece(
    chain: &Chain,
    cables: &[CableParams],
    piece: &PosePath,
    base: TableProfile,
) -> SmoothProfile {
    let w = chain_natural_period(chain, cables, piece).unwrap_or(DEFAULT_WINDOW_FRACTION * base.duration());
    SmoothProfile::new(base, w)
}

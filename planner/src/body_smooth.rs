//! Smooth timing of a rigid body: the time-optimal profile of each piece averaged over the
//! longest natural period of the body on its elastic cables ([`SmoothProfile`], as the point
//! payload's smooth timing), so that every step of the path acceleration becomes a ramp lasting
//! one period (continuous tensions, bounded jerk, no residual vibration in that mode). The
//! average is not inside the wrench facets in general: the planner verifies it densely and slows
//! it down until it passes, aiming inside the bounds by [`SMOOTH_MARGIN`] of their range so that
//! the tensions between the samples stay within them too.

use crate::pose_path::PosePath;
pub use crate::pose_plan::SMOOTH_MARGIN;
use crate::profile::{SmoothProfile, TableProfile};
use crate::smooth::DEFAULT_WINDOW_FRACTION;
use nalgebra::{Cholesky, Matrix3};
use taut_robot::body::Body;

/// Points along a piece where the natural period is evaluated.
const PERIOD_SAMPLES: usize = 33;

/// The longest natural period of the body on its elastic cables along `path`, s: at each of 33
/// evenly spaced points the slowest mode of `K v = omega^2 M(phi) v` in the pose coordinates,
/// with `K = W diag(k_i) W^T` (`W` the structure matrix, `k_i = E A_i / (l_i + l_route_i)`, the
/// drive pulleys held still, the pretension's geometric stiffness left out). `None` if the
/// cables do not make `K` positive definite somewhere.
pub fn body_natural_period(body: &Body, path: &PosePath) -> Option<f64> {
    let mut longest = 0.0f64;
    for k in 0..PERIOD_SAMPLES {
        let s = path.length() * k as f64 / (PERIOD_SAMPLES - 1) as f64;
        let q = path.at(s).q;
        let cables = body.cables(q);
        let wm = cables.structure_matrix();
        let mut stiff = Matrix3::zeros();
        for (i, c) in body.robot.cables.iter().enumerate() {
            let ki = c.axial_rigidity_n() / (cables.length_m[i] + c.route_length_m);
            let col = wm.fixed_view::<3, 1>(0, i);
            stiff += col * col.transpose() * ki;
        }
        // omega^2 are the eigenvalues of L^-1 K L^-T with M = L L^T (symmetric)
        let l = Cholesky::new(body.mass_matrix(q.z))?.l();
        let li = l.try_inverse()?;
        let sym = li * stiff * li.transpose();
        let w2_min = sym.symmetric_eigen().eigenvalues.min();
        if !(w2_min > 0.0 && w2_min.is_finite()) {
            return None;
        }
        longest = longest.max(2.0 * std::f64::consts::PI / w2_min.sqrt());
    }
    Some(longest)
}

/// The smooth profile of one piece: `base` (its time-optimal profile) averaged over the body's
/// longest natural period along the piece, or [`DEFAULT_WINDOW_FRACTION`] of its duration if
/// the period is undefined.
pub(crate) fn smooth_piece(body: &Body, piece: &PosePath, base: TableProfile) -> SmoothProfile {
    let w = body_natural_period(body, piece).unwrap_or(DEFAULT_WINDOW_FRACTION * base.duration());
    SmoothProfile::new(base, w)
}

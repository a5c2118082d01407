//! The drives of a chain's cables: the motor torque along a pose path as rows of the timing,
//! and the torque of a timed motion for the dense verification: the construction every payload
//! shares ([`crate::drive_rows`]) on the chain's tensions and cable lengths.
//!
//! Along the joint path `q(s)` the generalised force is `Q = a sdd + b sd^2 + c`
//! ([`taut_robot::chain::JointPathForm`]) and the tensions of the distribution nearest the middle
//! of the bounds `T = P Q + t0` (`W^-1 Q`, unique, when the cables equal the freedom): `T_i =
//! (P a)_i sdd + (P b)_i sd^2 + (P c + t0)_i`. The cable lengths' path derivatives are `l_i' =
//! u_i . v_i'` and `l_i'' = (|v_i'|^2 - (u_i . v_i')^2) / l_i + u_i . v_i''` of the attachment's
//! motion by the joint path ([`Chain::cable_length_rates`]); with rigid cables `beta_i = -l_i /
//! r_i`, so the motor torque `u_i = r_i T_i + J_i betadd_i + cv_i betad_i` is the row
//! `A sdd + B sd^2 + C + K sd` of [`TorqueCoefficients`].

use crate::actuation::{CableRates, Drive, TorqueCoefficients};
use crate::chain_rows::JointPoint;
use crate::drive_rows::{affine_tensions_of, drive_coefficients, torques_of};
use nalgebra::{DMatrix, DVector};
use taut_robot::chain::{Chain, JointPathForm};
use taut_robot::PathCoefficients;

/// The cable lengths' first and second derivatives along the motion `(q, dq, ddq)` (by the path
/// coordinate or by time).
pub fn chain_cable_rates(
    chain: &Chain,
    q: &DVector<f64>,
    dq: &DVector<f64>,
    ddq: &DVector<f64>,
) -> CableRates {
    let (dl, ddl) = chain.cable_length_rates(q, dq, ddq);
    CableRates { dl, ddl }
}

/// The affine tensions `T = P Q + t0` at `q` for the bounds `[lo, hi]`, `None` where the cables
/// do not span the freedom.
pub(crate) fn chain_affine_tensions(
    chain: &Chain,
    q: &DVector<f64>,
    lo: f64,
    hi: f64,
) -> Option<(DMatrix<f64>, DVector<f64>)> {
    let w = chain.structure_matrix(q);
    let r = w.clone().svd(false, false).singular_values;
    let spans = w.ncols() >= w.nrows() && r.min() > 1e-12 * r.max().max(1e-300);
    if !spans {
        return None;
    }
    affine_tensions_of(&w, lo, hi)
}

/// The tensions along the path at a joint point, `T_i = a_i sdd + b_i sd^2 + d_i`.
pub fn chain_tension_coefficients(
    chain: &Chain,
    jp: &JointPoint,
    form: &JointPathForm,
    lo: f64,
    hi: f64,
) -> Option<PathCoefficients> {
    let (p, t0) = chain_affine_tensions(chain, &jp.q, lo, hi)?;
    Some(PathCoefficients {
        a: &p * &form.a,
        b: &p * &form.b,
        d: &p * &form.c + t0,
    })
}

/// The torque coefficients of every drive at a joint point of the path with the generalised
/// force's path form `form` (the tensions of the bounds `[lo, hi]`).
pub fn chain_torque_coefficients(
    chain: &Chain,
    drives: &[Drive],
    jp: &JointPoint,
    form: &JointPathForm,
    lo: f64,
    hi: f64,
) -> Option<Vec<TorqueCoefficients>> {
    let tensions = chain_tension_coefficients(chain, jp, form, lo, hi)?;
    let rates = chain_cable_rates(chain, &jp.q, &jp.dq, &jp.ddq);
    Some(drive_coefficients(drives, &tensions, &rates))
}

/// The motor torques `u_i = r_i T_i - J_i ldd_i / r_i - cv_i ld_i / r_i` of the chain's motion
/// `(q, qd, qdd)` (time derivatives) with the cable tensions `tensions`, N m.
pub fn chain_drive_torques(
    chain: &Chain,
    drives: &[Drive],
    (q, qd, qdd): (&DVector<f64>, &DVector<f64>, &DVector<f64>),
    tensions: &[f64],
) -> Vec<f64> {
    torques_of(drives, &chain_cable_rates(chain, q, qd, qdd), tensions)
}

//! The drives of any payload on a pose path (a rigid body's, a chain's): the motor torque
//! `u_i = r_i T_i + J_i betadd_i + cv_i betad_i` with tensions affine in the path's rates,
//! `T_i = a_i sdd + b_i sd^2 + d_i` (the distribution nearest the middle of the tension bounds,
//! [`affine_tensions_of`]), is a row `A sdd + B sd^2 + C + K sd` ([`TorqueCoefficients`], the
//! point payload's form in [`crate::actuation`]); its rows of the timing (the viscous term by its
//! linear envelope), and the torques of a timed motion for the dense verification. The payload
//! gives its structure matrix and its cable lengths' derivatives ([`crate::body_drives`],
//! [`crate::chain_drives`]).

use crate::actuation::{CableRates, Drive, TorqueCoefficients};
use crate::constraints::GRID_MARGIN;
use crate::toppra::{LinearConstraint, Projector};
use nalgebra::{DMatrix, DVector};
use taut_robot::PathCoefficients;

/// The tag of the torque rows of motor `i` is `TAG_TORQUE + i` (facet rows have tags below).
pub(crate) const TAG_TORQUE: u32 = 1 << 24;

/// The distribution nearest the middle of `[lo, hi]` of the generalised force `w` on the
/// structure matrix `wm` (f x m, of rank f): `T = P w + t0`, `P = W^+`, `t0 = t_mid 1 - W^+ W
/// t_mid 1` (`P = W^-1`, `t0 = 0` when the cables equal the freedom). Any payload's: a body's
/// wrench, a chain's generalised force.
pub(crate) fn affine_tensions_of(
    wm: &DMatrix<f64>,
    lo: f64,
    hi: f64,
) -> Option<(DMatrix<f64>, DVector<f64>)> {
    let p = wm.clone().pseudo_inverse(1e-12).ok()?;
    let mid = DVector::from_element(wm.ncols(), 0.5 * (lo + hi));
    let t0 = &mid - &p * (wm * &mid);
    Some((p, t0))
}

/// The torque coefficients of every drive from the tensions along the path `T_i = a_i sdd +
/// b_i sd^2 + d_i` (`tensions`) and the cable lengths' path derivatives `rates`, any payload's.
pub(crate) fn drive_coefficients(
    drives: &[Drive],
    tensions: &PathCoefficients,
    rates: &CableRates,
) -> Vec<TorqueCoefficients> {
    drives
        .iter()
        .enumerate()
        .map(|(i, d)| TorqueCoefficients::new(d, tensions, rates, i))
        .collect()
}

/// The largest `sd^2` on which the viscous envelope of the torque rows is taken at a grid
/// point, which the point's speed is then held below: the maximum velocity curve of `rows`
/// (the tensions'), or four times that of the tensions and the torques without their (small)
/// viscous term if lower (along a straight line the tensions may not depend on the speed at
/// all, while the pulleys' inertia does); `1e8` where nothing bounds it.
pub(crate) fn viscous_range(
    proj: &mut Projector,
    rows: &[LinearConstraint],
    coeffs: &[TorqueCoefficients],
    drives: &[Drive],
    x_speed: f64,
) -> f64 {
    let rigid: Vec<_> = coeffs
        .iter()
        .map(|c| TorqueCoefficients { k: 0.0, ..*c })
        .collect();
    let mut with_rigid = rows.to_vec();
    with_rigid.extend(torque_rows(&rigid, drives, 0.0, TAG_TORQUE));
    let x_rigid = proj.max_x(&with_rigid, x_speed).unwrap_or(0.0);
    let x_m = proj
        .max_x(rows, x_speed)
        .unwrap_or(0.0)
        .min(x_speed)
        .min(4.0 * x_rigid);
    if x_m.is_finite() {
        x_m
    } else {
        1e8
    }
}

/// The torque rows of every drive at one grid point, for `0 <= sd^2 <= x_m` (the viscous term
/// by its linear envelope on that range), tightened by [`GRID_MARGIN`] of the limit; motor `i`'s
/// tagged `first_tag + i` ([`TAG_TORQUE`] for a pose path's rows).
pub(crate) fn torque_rows(
    coeffs: &[TorqueCoefficients],
    drives: &[Drive],
    x_m: f64,
    first_tag: u32,
) -> Vec<LinearConstraint> {
    let mut rows = Vec::with_capacity(2 * drives.len());
    for (i, (tc, d)) in coeffs.iter().zip(drives).enumerate() {
        let ((bl, cl), (bu, cu)) = tc.viscous_envelope(x_m).unwrap_or(((0.0, 0.0), (0.0, 0.0)));
        let tag = first_tag + i as u32;
        let t_max = d.torque_max_nm * (1.0 - GRID_MARGIN);
        rows.push(LinearConstraint {
            a: tc.a,
            b: tc.b + bu,
            c: tc.c + cu,
            lo: f64::NEG_INFINITY,
            hi: t_max,
            tag,
        });
        rows.push(LinearConstraint {
            a: tc.a,
            b: tc.b + bl,
            c: tc.c + cl,
            lo: -t_max,
            hi: f64::INFINITY,
            tag,
        });
    }
    rows
}

/// The motor torques `u_i = r_i T_i - J_i ldd_i / r_i - cv_i ld_i / r_i` of the cable lengths'
/// time derivatives `rates` (`ld`, `ldd`) and the tensions, N m, any payload's.
pub fn torques_of(drives: &[Drive], rates: &CableRates, tensions: &[f64]) -> Vec<f64> {
    drives
        .iter()
        .enumerate()
        .map(|(i, d)| {
            let r = d.radius_m;
            r * tensions[i] - d.inertia_kgm2 * rates.ddl[i] / r - d.damping_nms * rates.dl[i] / r
        })
        .collect()
}

//! The drives of a rigid body's cables: the motor torque along a pose path as rows of the
//! timing, and the torque of a timed motion for the dense verification.
//!
//! Cable `i` runs from the attachment `x + r_i` (`r_i = R(phi) b_i`) to the exit `a_i`:
//! `v_i = a_i - x - r_i`, `l_i = |v_i|`, `u_i = v_i / l_i`. Along any parameter (the path
//! coordinate, or time), with `perp(r) = (-r_y, r_x)`,
//!
//! `v' = -x' - phi' perp(r_i)`, `v'' = -x'' - phi'' perp(r_i) + phi'^2 r_i`,
//!
//! `l_i' = u_i . v'`, `l_i'' = (|v'|^2 - (u_i . v')^2) / l_i + u_i . v''`.
//!
//! With rigid cables the pulley turns by `beta_i = -l_i / r_i + const`, so `betad_i = -l_i' sd /
//! r_i`, `betadd_i = -(l_i' sdd + l_i'' sd^2) / r_i`, and the motor torque `u_i = r_i T_i + J_i
//! betadd_i + cv_i betad_i` is, with tensions affine in the wrench `w = a sdd + b sd^2 + c`,
//! `T = P w + t0`, a row `A sdd + B sd^2 + C + K sd` ([`TorqueCoefficients`], the point payload's
//! form in [`crate::actuation`]). `P` and `t0` are those of the distribution nearest the middle
//! of the tension bounds, `T = t_mid 1 + W^+ (w - W t_mid 1)` (`W^-1 w`, unique, when the cables
//! equal the freedom), which the exact distribution equals wherever no cable is at a bound; the
//! dense verification checks the torques of the exact distribution.

use crate::actuation::{CableRates, Drive, TorqueCoefficients};
use crate::optimal::GRID_MARGIN;
use crate::toppra::{LinearConstraint, Projector};
use nalgebra::{DMatrix, DVector, Vector2, Vector3};
use taut_robot::body::{Body, BodyPathWrench};
use taut_robot::PathCoefficients;

/// The tag of the torque rows of motor `i` is `TAG_TORQUE + i` (facet rows have tags below).
pub(crate) const TAG_TORQUE: u32 = 1 << 24;

/// `perp(r) = (-r_y, r_x)`.
fn perp(r: Vector2<f64>) -> Vector2<f64> {
    Vector2::new(-r.y, r.x)
}

/// The drives of a body's cables, in cable order (the robot file's pulley radius, inertia,
/// damping and motor torque limit of each cable).
pub fn body_drives(body: &Body) -> Vec<Drive> {
    body.robot
        .cables
        .iter()
        .map(|c| Drive {
            radius_m: c.pulley_radius_m,
            inertia_kgm2: c.pulley_inertia_kgm2,
            damping_nms: c.pulley_damping_nms,
            torque_max_nm: c.motor_torque_max_nm,
        })
        .collect()
}

/// The first and second derivatives of every cable length along a motion `(q, dq, ddq)` (by
/// the path coordinate or by time).
pub fn body_cable_rates(body: &Body, q: Vector3<f64>, dq: Vector3<f64>, ddq: Vector3<f64>) -> CableRates {
    let cables = body.cables(q);
    let m = body.cable_count();
    let mut out = CableRates {
        dl: vec![0.0; m],
        ddl: vec![0.0; m],
    };
    for i in 0..m {
        let (u, r, l) = (cables.unit[i], cables.arm_m[i], cables.length_m[i]);
        let dv = -dq.xy() - dq.z * perp(r);
        let ddv = -ddq.xy() - ddq.z * perp(r) + dq.z * dq.z * r;
        let ud = u.dot(&dv);
        out.dl[i] = ud;
        out.ddl[i] = (dv.norm_squared() - ud * ud) / l + u.dot(&ddv);
    }
    out
}

/// The affine tensions `T = P w + t0` at `q` (see the module doc), `None` where the cables do
/// not span the freedom.
pub(crate) fn affine_tensions(body: &Body, q: Vector3<f64>) -> Option<(DMatrix<f64>, DVector<f64>)> {
    let w = body.spanning_structure_matrix(q).ok()?;
    let b = body.robot.limits;
    affine_tensions_of(&w, b.min_n(), b.max_n())
}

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

/// The torque coefficients of every drive at a path point with pose `q`, pose derivatives
/// `dq`, `ddq` and wrench `pw`.
pub(crate) fn torque_coefficients(
    body: &Body,
    drives: &[Drive],
    (q, dq, ddq): (Vector3<f64>, Vector3<f64>, Vector3<f64>),
    pw: &BodyPathWrench,
) -> Option<Vec<TorqueCoefficients>> {
    let (p, t0) = affine_tensions(body, q)?;
    let col = |v: Vector3<f64>| &p * DVector::from_column_slice(v.as_slice());
    let (ta, tb, tc) = (col(pw.a), col(pw.b), col(pw.c) + t0);
    let coeff = PathCoefficients { a: ta, b: tb, d: tc };
    let rates = body_cable_rates(body, q, dq, ddq);
    Some(drive_coefficients(drives, &coeff, &rates))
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
    with_rigid.extend(torque_rows(&rigid, drives, 0.0));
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
/// by its linear envelope on that range), tightened by [`GRID_MARGIN`] of the limit.
pub(crate) fn torque_rows(
    coeffs: &[TorqueCoefficients],
    drives: &[Drive],
    x_m: f64,
) -> Vec<LinearConstraint> {
    let mut rows = Vec::with_capacity(2 * drives.len());
    for (i, (tc, d)) in coeffs.iter().zip(drives).enumerate() {
        let ((bl, cl), (bu, cu)) = tc.viscous_envelope(x_m).unwrap_or(((0.0, 0.0), (0.0, 0.0)));
        let tag = TAG_TORQUE + i as u32;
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

/// The motor torques `u_i = r_i T_i + J_i betadd_i + cv_i betad_i` of the motion `(q, qd, qdd)`
/// (time derivatives) with cable tensions `tensions`, N m.
pub fn drive_torques(
    body: &Body,
    drives: &[Drive],
    (q, qd, qdd): (Vector3<f64>, Vector3<f64>, Vector3<f64>),
    tensions: &[f64],
) -> Vec<f64> {
    torques_of(drives, &body_cable_rates(body, q, qd, qdd), tensions)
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

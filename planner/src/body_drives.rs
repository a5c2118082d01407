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
use crate::drive_rows::{affine_tensions_of, drive_coefficients, torques_of};
use nalgebra::{DMatrix, DVector, Vector2, Vector3};
use taut_robot::body::{Body, BodyPathWrench};
use taut_robot::PathCoefficients;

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

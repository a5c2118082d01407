//! Dense verification of a chain's timed pose path: at evenly spaced time samples (not the
//! planner's grid) the joint motion `(q, qd, qdd)` from the inverse kinematics, the path and the
//! profile, the generalised force from the equations of motion
//! (`M(q) qdd + h(q, qd) + g(q)`, [`Chain::generalised_force`], not the planner's rows), and the
//! tensions that give it: `W^-1 Q` when the cables equal the freedom (unique), else the exact
//! distribution within the bounds ([`Chain::tensions_for`]). Where no tensions within the bounds
//! exist the violation is the smallest widening `delta` of the bounds, `[lo - delta, hi + delta]`,
//! for which they do (by bisection), so every failure is measured in newtons.
//!
//! Besides pass/fail it gives the smallest time scale `lambda >= 1` at which the same samples
//! would pass, in closed form from the rows: slowing down by `lambda` turns
//! `a sdd + b sd^2 + c` into `c + (a sdd + b sd^2) / lambda^2`.
//!
//! With the drives it checks every motor torque `u_i = r_i T_i - J_i ldd_i / r_i - cv_i ld_i /
//! r_i` of those tensions against `motor_torque_max_nm`, the cable lengths' time derivatives
//! from the timed joint motion by the chain's kinematics ([`crate::chain_drives`], not the
//! rows); where one is exceeded the time scale that brings it back is found by bisection on the
//! slowed-down motion `(q, qd / lambda, qdd / lambda^2)` (the viscous term makes it no closed
//! form).

use crate::actuation::Drive;
use crate::body_verify::{largest_passing_rate, record_torques, TorqueExcess};
use crate::chain_drives::chain_drive_torques;
use crate::chain_plan::state_at;
use crate::chain_rows::{joint_point, path_form, tension_rows};
use crate::pose_path::PosePath;
use crate::profile::{Cursor, Profile};
use crate::widening::{largest_rate, smallest_widening};
use nalgebra::DVector;
use serde::Serialize;
use taut_robot::chain::{Chain, ChainError};

/// What the dense verification of a chain's plan found.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ChainVerification {
    pub samples: usize,
    /// Extremes of each cable's tension over the samples, N.
    pub tension_min_n: Vec<f64>,
    pub tension_max_n: Vec<f64>,
    pub bound_min_n: f64,
    pub bound_max_n: f64,
    /// The largest violation, N, with its time and path coordinate.
    pub worst_violation_n: f64,
    pub time_of_worst_s: f64,
    pub s_of_worst_m: f64,
    pub speed_limit: Option<f64>,
    pub speed_max: f64,
    pub ok: bool,
    /// A sample where the model was undefined (out of reach, singular), if any.
    pub model_error: Option<String>,
    /// The smallest `lambda >= 1` with which these samples would pass, if slowing down can help.
    pub min_time_scale: Option<f64>,
    /// The largest `|u_i|` of each drive over the samples, N m (empty when the drives are not
    /// checked).
    pub torque_abs_max_nm: Vec<f64>,
    /// The drives' limits `motor_torque_max_nm`, N m (empty when not checked).
    pub torque_limit_nm: Vec<f64>,
    /// The sample where a torque exceeds its limit the most, if any.
    pub torque_worst: Option<TorqueExcess>,
}

/// Violations up to this fraction of the bound range count as round-off (the body's).
pub use crate::body_verify::VIOLATION_TOLERANCE;

/// The tensions for the generalised force `force` at `q` and by how much they break `[lo, hi]`.
pub fn tensions_and_violation(
    chain: &Chain,
    q: &DVector<f64>,
    force: &DVector<f64>,
    lo: f64,
    hi: f64,
) -> Result<(DVector<f64>, f64), ChainError> {
    if chain.cable_count() == chain.freedom() {
        let t = chain.tensions_for(q, force, lo, hi)?;
        let v = t.iter().map(|&ti| (lo - ti).max(ti - hi)).fold(0.0, f64::max);
        return Ok((t, v));
    }
    match chain.tensions_for(q, force, lo, hi) {
        Ok(t) => Ok((t, 0.0)),
        Err(ChainError::Infeasible { .. }) => {
            smallest_widening(lo, hi, |a, b| chain.tensions_for(q, force, a, b).ok()).ok_or(
                ChainError::Infeasible {
                    q: q.iter().copied().collect(),
                    force: force.iter().copied().collect(),
                    min_n: lo,
                    max_n: hi,
                },
            )
        }
        Err(e) => Err(e),
    }
}

/// The largest `mu in (0, 1]` (`mu = 1 / lambda^2`) at which the motion `(q, qd sqrt(mu),
/// qdd mu)` keeps every motor torque within its limit (the tensions of `[lo, hi]`), `None` if
/// even at rest it does not.
fn torque_rate(
    chain: &Chain,
    drives: &[Drive],
    (q, qd, qdd): (&DVector<f64>, &DVector<f64>, &DVector<f64>),
    lo: f64,
    hi: f64,
) -> Option<f64> {
    largest_passing_rate(|mu: f64| {
        let (qd, qdd) = (qd * mu.sqrt(), qdd * mu);
        let force = chain.generalised_force(q, &qd, &qdd);
        match tensions_and_violation(chain, q, &force, lo, hi) {
            Ok((t, _)) => chain_drive_torques(chain, drives, (q, &qd, &qdd), t.as_slice())
                .iter()
                .zip(drives)
                .all(|(u, d)| u.abs() <= d.torque_max_nm),
            Err(_) => false,
        }
    })
}

/// Verify `profile` on `path` at `samples` evenly spaced times (both ends included) against the
/// tension bounds `[lo, hi]`, the torque limits of `drives` if given (the torques of those
/// tensions), and `|sd| <= speed_limit` if given.
pub fn verify_chain(
    chain: &Chain,
    (lo, hi): (f64, f64),
    path: &PosePath,
    profile: &Profile,
    samples: usize,
    speed_limit: Option<f64>,
    drives: Option<&[Drive]>,
) -> ChainVerification {
    let m = chain.cable_count();
    let mut v = ChainVerification {
        samples,
        tension_min_n: vec![f64::INFINITY; m],
        tension_max_n: vec![f64::NEG_INFINITY; m],
        bound_min_n: lo,
        bound_max_n: hi,
        worst_violation_n: 0.0,
        time_of_worst_s: 0.0,
        s_of_worst_m: 0.0,
        speed_limit,
        speed_max: 0.0,
        ok: true,
        model_error: None,
        min_time_scale: Some(1.0),
        torque_abs_max_nm: drives.map_or(Vec::new(), |d| vec![0.0; d.len()]),
        torque_limit_nm: drives.map_or(Vec::new(), |d| d.iter().map(|d| d.torque_max_nm).collect()),
        torque_worst: None,
    };
    let tol = VIOLATION_TOLERANCE * (hi - lo).max(1.0);
    let n = samples.max(2);
    let tf = profile.duration();
    let mut cursor = Cursor::default();
    let (mut mu_min, mut hopeless) = (1.0f64, false);
    let mut near: Option<DVector<f64>> = None;
    for k in 0..n {
        let t = if k == n - 1 {
            tf
        } else {
            tf * k as f64 / (n - 1) as f64
        };
        let st = match state_at(chain, path, profile, t, &mut cursor, near.as_ref()) {
            Ok(s) => s,
            Err(e) => {
                v.ok = false;
                v.model_error = Some(format!("t = {t:.4} s: {e}"));
                hopeless = true;
                break;
            }
        };
        v.speed_max = v.speed_max.max(st.sd.abs());
        if let Some(lim) = speed_limit {
            if st.sd.abs() > lim * (1.0 + 1e-9) {
                v.ok = false;
                mu_min = mu_min.min((lim / st.sd).powi(2));
            }
        }
        let force = chain.generalised_force(&st.q, &st.qd, &st.qdd);
        let (tn, viol) = match tensions_and_violation(chain, &st.q, &force, lo, hi) {
            Ok(r) => r,
            Err(e) => {
                v.ok = false;
                v.model_error = Some(format!("t = {t:.4} s, s = {:.4} m: {e}", st.s_m));
                hopeless = true;
                break;
            }
        };
        for i in 0..m {
            v.tension_min_n[i] = v.tension_min_n[i].min(tn[i]);
            v.tension_max_n[i] = v.tension_max_n[i].max(tn[i]);
        }
        if let Some(drives) = drives {
            let motion = (&st.q, &st.qd, &st.qdd);
            let u = chain_drive_torques(chain, drives, motion, tn.as_slice());
            let over = record_torques(
                &mut v.torque_abs_max_nm,
                &mut v.torque_worst,
                drives,
                &u,
                t,
                st.s_m,
            );
            if over {
                v.ok = false;
                match torque_rate(chain, drives, motion, lo, hi) {
                    Some(mu) => mu_min = mu_min.min(mu),
                    None => hopeless = true,
                }
            }
        }
        if viol > v.worst_violation_n {
            v.worst_violation_n = viol;
            v.time_of_worst_s = t;
            v.s_of_worst_m = st.s_m;
        }
        if viol > tol {
            v.ok = false;
            let e = profile.eval_piece_with(t, &mut Cursor::default());
            let p = path.at_piece(e.piece, e.local_l, e.l);
            let rows = joint_point(chain, &p, Some(&st.q))
                .and_then(|jp| tension_rows(chain, &jp.q, &path_form(chain, &jp), lo, hi));
            match rows {
                Ok(rows) => {
                    for r in rows {
                        match largest_rate(r.c, r.a * st.sdd + r.b * st.sd * st.sd, r.lo, r.hi) {
                            Some(mu) => mu_min = mu_min.min(mu),
                            None => hopeless = true,
                        }
                    }
                }
                Err(_) => hopeless = true,
            }
        }
        near = Some(st.q);
    }
    v.min_time_scale = if hopeless { None } else { Some(1.0 / mu_min.sqrt()) };
    v
}

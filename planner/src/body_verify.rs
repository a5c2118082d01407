//! Dense verification of a rigid body's timed pose path: at evenly spaced time samples the
//! motion `(q, qd, qdd)` from the path and the profile, the wrench the cables must supply from
//! the equations of motion ([`Body::required_wrench`], not the planner's rows), and the tensions
//! that give it: `W^-1 w` when the cables equal the freedom (unique), else the exact distribution
//! within the bounds ([`Body::distribute`]). Where no tensions within the bounds exist the
//! violation is the smallest widening `delta` of the bounds, `[lo - delta, hi + delta]`, for
//! which they do (in closed form from the wrench facets, whose slabs widening scales about their
//! centres; by bisection if that fails numerically), so every failure is measured in newtons.
//!
//! Besides pass/fail it gives the smallest time scale `lambda >= 1` at which the same samples
//! would pass, in closed form from the wrench facets: slowing down by `lambda` turns the wrench
//! `a sdd + b sd^2 + c` into `c + (a sdd + b sd^2) / lambda^2`.
//!
//! With the drives it checks every motor torque `u_i = r_i T_i + J_i betadd_i + cv_i betad_i`
//! of those tensions against `motor_torque_max_nm` ([`crate::body_drives::drive_torques`]);
//! where one is exceeded the time scale that brings it back is found by bisection on the
//! slowed-down motion `(q, qd / lambda, qdd / lambda^2)` (the viscous term makes it no closed
//! form).

use crate::actuation::Drive;
use crate::body_drives::{body_drives, drive_torques};
use crate::pose_path::PosePath;
use crate::profile::{Cursor, Profile};
use crate::widening::{largest_rate, smallest_widening};
use nalgebra::{DVector, Vector3};
use serde::Serialize;
use taut_robot::body::{zonotope_facets, Body, BodyError};

/// What the dense verification of a body's plan found.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct BodyVerification {
    /// Number of time samples.
    pub samples: usize,
    /// Extremes of each cable's tension over the samples, N.
    pub tension_min_n: Vec<f64>,
    pub tension_max_n: Vec<f64>,
    /// The bounds checked against, N.
    pub bound_min_n: f64,
    pub bound_max_n: f64,
    /// The largest violation over the samples, N (0 if the tensions exist within the bounds
    /// everywhere), with its time and path coordinate.
    pub worst_violation_n: f64,
    pub time_of_worst_s: f64,
    pub s_of_worst_m: f64,
    /// The speed limit on the path coordinate checked against (m/s), if any, and the largest speed.
    pub speed_limit: Option<f64>,
    pub speed_max: f64,
    /// Did every sample pass?
    pub ok: bool,
    /// A sample where the model was undefined (cables not spanning the freedom), if any.
    pub model_error: Option<String>,
    /// The smallest `lambda >= 1` with which these samples would pass, `None` if slowing down
    /// cannot help (a static load outside the wrench-feasible set, or a model error).
    pub min_time_scale: Option<f64>,
    /// The largest `|u_i|` of each drive over the samples, N m (empty when the drives are not
    /// checked).
    pub torque_abs_max_nm: Vec<f64>,
    /// The drives' limits `motor_torque_max_nm`, N m (empty when not checked).
    pub torque_limit_nm: Vec<f64>,
    /// The sample where a torque exceeds its limit the most, if any.
    pub torque_worst: Option<TorqueExcess>,
}

/// A motor torque beyond its limit.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct TorqueExcess {
    /// The drive (0-based, the cable's index).
    pub motor: usize,
    pub torque_nm: f64,
    pub limit_nm: f64,
    pub time_s: f64,
    pub s_m: f64,
}

/// Violations up to this fraction of the bound range count as round-off.
pub const VIOLATION_TOLERANCE: f64 = 1e-9;

/// Record the motor torques `u` of one sample (at `time_s`, path coordinate `s_m`) against the
/// `drives`' limits: each drive's largest magnitude in `abs_max_nm`, the largest excess in
/// `worst`; whether some torque breaks its limit (beyond round-off).
pub(crate) fn record_torques(
    abs_max_nm: &mut [f64],
    worst: &mut Option<TorqueExcess>,
    drives: &[Drive],
    u: &[f64],
    time_s: f64,
    s_m: f64,
) -> bool {
    let mut over = false;
    for (i, (ui, d)) in u.iter().zip(drives).enumerate() {
        abs_max_nm[i] = abs_max_nm[i].max(ui.abs());
        let excess = ui.abs() - d.torque_max_nm;
        if excess > VIOLATION_TOLERANCE * d.torque_max_nm.max(1.0) {
            over = true;
            let largest = worst.map_or(0.0, |w| w.torque_nm.abs() - w.limit_nm);
            if excess > largest {
                *worst = Some(TorqueExcess {
                    motor: i,
                    torque_nm: *ui,
                    limit_nm: d.torque_max_nm,
                    time_s,
                    s_m,
                });
            }
        }
    }
    over
}

/// The tensions for the wrench `w` at `q` and by how much they break `[lo, hi]` (N).
fn tensions(
    body: &Body,
    q: Vector3<f64>,
    w: Vector3<f64>,
    lo: f64,
    hi: f64,
) -> Result<(DVector<f64>, f64), BodyError> {
    if body.cable_count() == 3 {
        let wm = body.spanning_structure_matrix(q)?;
        let t = wm
            .lu()
            .solve(&DVector::from_column_slice(w.as_slice()))
            .ok_or(BodyError::Singular {
                pose: q,
                sigma_min: 0.0,
            })?;
        let v = t.iter().map(|&ti| (lo - ti).max(ti - hi)).fold(0.0, f64::max);
        return Ok((t, v));
    }
    match body.distribute(q, w, lo, hi) {
        Ok(t) => Ok((t, 0.0)),
        Err(BodyError::Infeasible { .. }) => {
            // widening every bound by delta widens each facet's slab about its centre by the
            // factor 1 + 2 delta / (hi - lo), the generators unchanged: the smallest delta is in
            // closed form from the facets' excesses
            let wm = body.spanning_structure_matrix(q)?;
            let delta = zonotope_facets(&wm, lo, hi)
                .iter()
                .map(|f| {
                    let v = f.normal[0] * w.x + f.normal[1] * w.y + f.normal[2] * w.z;
                    let excess = (f.lo - v).max(v - f.hi).max(0.0);
                    if excess == 0.0 {
                        0.0
                    } else if f.hi > f.lo {
                        (hi - lo) * excess / (f.hi - f.lo)
                    } else {
                        f64::INFINITY
                    }
                })
                .fold(0.0, f64::max);
            if delta.is_finite() {
                let wide = delta * (1.0 + 1e-9) + 1e-12 * (hi - lo).max(1.0);
                if let Ok(t) = body.distribute(q, w, lo - wide, hi + wide) {
                    return Ok((t, delta));
                }
            }
            // widen until feasible, then bisect
            smallest_widening(lo, hi, |a, b| body.distribute(q, w, a, b).ok()).ok_or(BodyError::Infeasible {
                pose: q,
                wrench: w,
                min_n: lo,
                max_n: hi,
            })
        }
        Err(e) => Err(e),
    }
}

/// Verify `profile` on `path` at `samples` evenly spaced times (both ends included) against
/// the robot's tension bounds, its drives' torque limits, and `|sd| <= speed_limit` if given.
pub fn verify_body(
    body: &Body,
    path: &PosePath,
    profile: &Profile,
    samples: usize,
    speed_limit: Option<f64>,
) -> BodyVerification {
    let drives = body_drives(body);
    verify_body_within(body, path, profile, samples, (speed_limit, Some(&drives)), 0.0)
}

/// The largest `mu in (0, 1]` (`mu = 1 / lambda^2`) at which the motion `(q, qd sqrt(mu),
/// qdd mu)` keeps every motor torque within its limit (bisection), `None` if even at rest it
/// does not.
fn torque_rate(
    body: &Body,
    drives: &[Drive],
    q: Vector3<f64>,
    qd: Vector3<f64>,
    qdd: Vector3<f64>,
) -> Option<f64> {
    let b = body.robot.limits;
    let ok = |mu: f64| {
        let (qd, qdd) = (qd * mu.sqrt(), qdd * mu);
        let w = body.required_wrench(q, qd, qdd);
        match tensions(body, q, w, b.min_n(), b.max_n()) {
            Ok((t, _)) => drive_torques(body, drives, (q, qd, qdd), t.as_slice())
                .iter()
                .zip(drives)
                .all(|(u, d)| u.abs() <= d.torque_max_nm),
            Err(_) => false,
        }
    };
    largest_passing_rate(ok)
}

/// The largest `mu in (0, 1]` (within `2^-40`) at which `ok(mu)` holds, by bisection (`ok`
/// assumed to hold below a threshold); `None` if even `ok(0)` does not.
pub(crate) fn largest_passing_rate(ok: impl Fn(f64) -> bool) -> Option<f64> {
    if !ok(0.0) {
        return None;
    }
    let (mut good, mut bad) = (0.0, 1.0);
    for _ in 0..40 {
        let mid = 0.5 * (good + bad);
        if ok(mid) {
            good = mid;
        } else {
            bad = mid;
        }
    }
    (good > 0.0).then_some(good)
}

/// [`verify_body`] against the tension bounds narrowed by `margin` of their range at each side
/// (the wrench facets by the same fraction of theirs: narrowing every tension bound by `delta`
/// moves a facet by `delta` times the sum of its other generators, the fraction `delta / range`
/// of its own range); its time scale then aims that far inside.
pub(crate) fn verify_body_within(
    body: &Body,
    path: &PosePath,
    profile: &Profile,
    samples: usize,
    (speed_limit, drives): (Option<f64>, Option<&[Drive]>),
    margin: f64,
) -> BodyVerification {
    let b = body.robot.limits;
    let delta = margin * (b.max_n() - b.min_n());
    let (lo, hi) = (b.min_n() + delta, b.max_n() - delta);
    let m = body.cable_count();
    let mut v = BodyVerification {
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
    let mut mu_min = 1.0f64;
    let mut hopeless = false;
    for k in 0..n {
        let t = if k == n - 1 {
            tf
        } else {
            tf * k as f64 / (n - 1) as f64
        };
        let e = profile.eval_piece_with(t, &mut cursor);
        let pp = path.at_piece(e.piece, e.local_l, e.l);
        let qd = pp.dq * e.ld;
        let qdd = pp.dq * e.ldd + pp.ddq * (e.ld * e.ld);
        v.speed_max = v.speed_max.max(e.ld.abs());
        if let Some(lim) = speed_limit {
            if e.ld.abs() > lim * (1.0 + 1e-9) {
                v.ok = false;
                mu_min = mu_min.min((lim / e.ld).powi(2));
            }
        }
        let w = body.required_wrench(pp.q, qd, qdd);
        let (tn, viol) = match tensions(body, pp.q, w, lo, hi) {
            Ok(r) => r,
            Err(err) => {
                v.ok = false;
                v.model_error = Some(format!("t = {t:.4} s, s = {:.4} m: {err}", e.l));
                hopeless = true;
                break;
            }
        };
        for i in 0..m {
            v.tension_min_n[i] = v.tension_min_n[i].min(tn[i]);
            v.tension_max_n[i] = v.tension_max_n[i].max(tn[i]);
        }
        if let Some(drives) = drives {
            let u = drive_torques(body, drives, (pp.q, qd, qdd), tn.as_slice());
            let over = record_torques(&mut v.torque_abs_max_nm, &mut v.torque_worst, drives, &u, t, e.l);
            if over {
                v.ok = false;
                match torque_rate(body, drives, pp.q, qd, qdd) {
                    Some(mu) => mu_min = mu_min.min(mu),
                    None => hopeless = true,
                }
            }
        }
        if viol > v.worst_violation_n {
            v.worst_violation_n = viol;
            v.time_of_worst_s = t;
            v.s_of_worst_m = e.l;
        }
        if viol > tol {
            v.ok = false;
            let pw = body.path_wrench(pp.q, pp.dq, pp.ddq);
            match body.wrench_rows(pp.q, &pw) {
                Ok(rows) => {
                    for r in rows {
                        let d = r.a * e.ldd + r.b * e.ld * e.ld;
                        let shrink = margin * (r.hi - r.lo);
                        match largest_rate(r.c, d, r.lo + shrink, r.hi - shrink) {
                            Some(mu) => mu_min = mu_min.min(mu),
                            None => hopeless = true,
                        }
                    }
                }
                Err(_) => hopeless = true,
            }
        }
    }
    v.min_time_scale = if hopeless { None } else { Some(1.0 / mu_min.sqrt()) };
    v
}

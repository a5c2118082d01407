//! Dense verification of a payload's timed pose path (a rigid body's, a chain's), the loop every
//! payload shares: at evenly spaced time samples (both ends included, not the planner's grid)
//! the payload's motion, the path speed against its limit, the tensions the equations of motion
//! need (and by how much no tensions within the bounds exist, in newtons), the drives' torques
//! against `motor_torque_max_nm`, and the smallest time scale `lambda >= 1` at which the same
//! samples would pass: slowing down by `lambda` turns each row `a sdd + b sd^2 + c` into
//! `c + (a sdd + b sd^2) / lambda^2` (closed form, [`largest_rate`]); a torque's time scale is
//! found by bisection ([`largest_passing_rate`]: the viscous term makes it no closed form). The
//! payload gives the model ([`SampledPayload`]: [`crate::body_verify`], [`crate::chain_verify`]).

use crate::actuation::Drive;
use crate::widening::largest_rate;
use nalgebra::DVector;
use serde::Serialize;

/// What the dense verification of a pose path's plan found.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct PoseVerification {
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
    /// A sample where the model was undefined (out of reach, cables not spanning the freedom),
    /// if any.
    pub model_error: Option<String>,
    /// The smallest `lambda >= 1` with which these samples would pass, `None` if slowing down
    /// cannot help (a static load outside the feasible set, or a model error).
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

/// The motion of a payload at one sample: the path coordinate and its rates, and the payload's
/// own coordinates.
pub(crate) struct Sample<M> {
    pub s_m: f64,
    pub sd: f64,
    pub sdd: f64,
    pub motion: M,
}

/// A payload's model as the dense verification asks it, at increasing sample times.
pub(crate) trait SampledPayload {
    /// The payload's motion at one time (its coordinates and their time derivatives).
    type Motion;
    /// The number of cables.
    fn cable_count(&self) -> usize;
    /// The motion at time `t`, or why the model is undefined there (the whole message).
    fn sample(&mut self, t: f64) -> Result<Sample<Self::Motion>, String>;
    /// The tensions the motion needs within `[lo, hi]`, and by how much they break the bounds
    /// (N: the smallest widening for which they exist), or why there are none.
    fn tensions(&self, motion: &Self::Motion, lo: f64, hi: f64) -> Result<(DVector<f64>, f64), String>;
    /// The motor torques of the motion with `tensions`, N m.
    fn torques(&self, drives: &[Drive], motion: &Self::Motion, tensions: &[f64]) -> Vec<f64>;
    /// The largest `mu in (0, 1]` (`mu = 1 / lambda^2`) at which the motion slowed down to
    /// `(q, qd sqrt(mu), qdd mu)` keeps every motor torque within its limit, `None` if even at
    /// rest it does not.
    fn torque_rate(&self, drives: &[Drive], motion: &Self::Motion) -> Option<f64>;
    /// The rows `(c, a sdd + b sd^2, lo, hi)` of the sample at time `t` that slowing down must
    /// bring within `[lo, hi]`, or `None` where the model has none.
    fn rows(&self, t: f64, at: &Sample<Self::Motion>) -> Option<Vec<[f64; 4]>>;
}

/// Record the motor torques `u` of one sample (at `time_s`, path coordinate `s_m`) against the
/// `drives`' limits: each drive's largest magnitude in `abs_max_nm`, the largest excess in
/// `worst`; whether some torque breaks its limit (beyond round-off).
fn record_torques(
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

/// Whether every motor torque `u` is within its drive's limit.
pub(crate) fn within_limits(u: &[f64], drives: &[Drive]) -> bool {
    u.iter().zip(drives).all(|(u, d)| u.abs() <= d.torque_max_nm)
}

/// Verify the timed motion of `payload` (`duration_s` long) at `samples` evenly spaced times
/// against the tension bounds `[lo, hi]`, the torque limits of `drives` if given, and
/// `|sd| <= speed_limit` if given.
pub(crate) fn verify_samples<P: SampledPayload>(
    payload: &mut P,
    duration_s: f64,
    samples: usize,
    (lo, hi): (f64, f64),
    speed_limit: Option<f64>,
    drives: Option<&[Drive]>,
) -> PoseVerification {
    let m = payload.cable_count();
    let mut v = PoseVerification {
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
    let tf = duration_s;
    let (mut mu_min, mut hopeless) = (1.0f64, false);
    for k in 0..n {
        let t = if k == n - 1 {
            tf
        } else {
            tf * k as f64 / (n - 1) as f64
        };
        let st = match payload.sample(t) {
            Ok(s) => s,
            Err(e) => {
                v.ok = false;
                v.model_error = Some(e);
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
        let (tn, viol) = match payload.tensions(&st.motion, lo, hi) {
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
            let u = payload.torques(drives, &st.motion, tn.as_slice());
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
                match payload.torque_rate(drives, &st.motion) {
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
            match payload.rows(t, &st) {
                Some(rows) => {
                    for [c, d, r_lo, r_hi] in rows {
                        match largest_rate(c, d, r_lo, r_hi) {
                            Some(mu) => mu_min = mu_min.min(mu),
                            None => hopeless = true,
                        }
                    }
                }
                None => hopeless = true,
            }
        }
    }
    v.min_time_scale = if hopeless { None } else { Some(1.0 / mu_min.sqrt()) };
    v
}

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
//! The sample loop is every payload's ([`crate::pose_verification`]). With the drives it checks
//! every motor torque `u_i = r_i T_i + J_i betadd_i + cv_i betad_i`
//! of those tensions against `motor_torque_max_nm` ([`crate::body_drives::drive_torques`]);
//! where one is exceeded the time scale that brings it back is found by bisection on the
//! slowed-down motion `(q, qd / lambda, qdd / lambda^2)` (the viscous term makes it no closed
//! form).

use crate::actuation::Drive;
use crate::body_drives::{body_drives, drive_torques};
use crate::pose_path::PosePath;
use crate::pose_verification::{
    largest_passing_rate, verify_samples, within_limits, PoseVerification, Sample, SampledPayload,
};
use crate::profile::{Cursor, Profile};
use crate::widening::smallest_widening;
use nalgebra::{DVector, Vector3};
use taut_robot::body::{zonotope_facets, Body, BodyError};

pub use crate::pose_verification::{TorqueExcess, VIOLATION_TOLERANCE};

/// What the dense verification of a body's plan found.
pub type BodyVerification = PoseVerification;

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
            Ok((t, _)) => within_limits(&drive_torques(body, drives, (q, qd, qdd), t.as_slice()), drives),
            Err(_) => false,
        }
    };
    largest_passing_rate(ok)
}

/// A body's motion at one sample: the pose, its path derivatives (`dq`, `ddq`) and its time
/// derivatives (`qd`, `qdd`).
struct BodyMotion {
    q: Vector3<f64>,
    dq: Vector3<f64>,
    ddq: Vector3<f64>,
    qd: Vector3<f64>,
    qdd: Vector3<f64>,
}

/// A body's timed pose path, its rows narrowed by `margin` of their range.
struct BodySamples<'a> {
    body: &'a Body<'a>,
    path: &'a PosePath,
    profile: &'a Profile,
    cursor: Cursor,
    margin: f64,
}

impl SampledPayload for BodySamples<'_> {
    type Motion = BodyMotion;
    fn cable_count(&self) -> usize {
        self.body.cable_count()
    }
    fn sample(&mut self, t: f64) -> Result<Sample<BodyMotion>, String> {
        let e = self.profile.eval_piece_with(t, &mut self.cursor);
        let pp = self.path.at_piece(e.piece, e.local_l, e.l);
        let qd = pp.dq * e.ld;
        let qdd = pp.dq * e.ldd + pp.ddq * (e.ld * e.ld);
        Ok(Sample {
            s_m: e.l,
            sd: e.ld,
            sdd: e.ldd,
            motion: BodyMotion {
                q: pp.q,
                dq: pp.dq,
                ddq: pp.ddq,
                qd,
                qdd,
            },
        })
    }
    fn tensions(&self, m: &BodyMotion, lo: f64, hi: f64) -> Result<(DVector<f64>, f64), String> {
        let w = self.body.required_wrench(m.q, m.qd, m.qdd);
        tensions(self.body, m.q, w, lo, hi).map_err(|e| e.to_string())
    }
    fn torques(&self, drives: &[Drive], m: &BodyMotion, tensions: &[f64]) -> Vec<f64> {
        drive_torques(self.body, drives, (m.q, m.qd, m.qdd), tensions)
    }
    fn torque_rate(&self, drives: &[Drive], m: &BodyMotion) -> Option<f64> {
        torque_rate(self.body, drives, m.q, m.qd, m.qdd)
    }
    fn rows(&self, _t: f64, at: &Sample<BodyMotion>) -> Option<Vec<[f64; 4]>> {
        let m = &at.motion;
        let pw = self.body.path_wrench(m.q, m.dq, m.ddq);
        let rows = self.body.wrench_rows(m.q, &pw).ok()?;
        Some(
            rows.into_iter()
                .map(|r| {
                    let d = r.a * at.sdd + r.b * at.sd * at.sd;
                    let shrink = self.margin * (r.hi - r.lo);
                    [r.c, d, r.lo + shrink, r.hi - shrink]
                })
                .collect(),
        )
    }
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
    let mut samples_of = BodySamples {
        body,
        path,
        profile,
        cursor: Cursor::default(),
        margin,
    };
    verify_samples(
        &mut samples_of,
        profile.duration(),
        samples,
        (lo, hi),
        speed_limit,
        drives,
    )
}

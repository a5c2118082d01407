//! The tension-rate-limited timing of a rigid body: minimum time with every cable's tension
//! rate bounded, `|dT_i/dt| <= R`, on the rows every payload shares ([`crate::tension_rate`]),
//! and its dense check.
//!
//! The rows need tensions affine in `(A, B) = (sd^2, sdd)`: the distribution nearest the middle
//! of the bounds, `T = t_mid 1 + W^+ (w - W t_mid 1)` (`W^-1 w` for three cables) of the wrench
//! `w = a B + b A + c` ([`crate::body_drives`]), `T_i = m_i B + n_i A + g_i`. With more cables
//! than the freedom the rows are a subset of the wrench-feasible set (the facets let a cable rest
//! at a bound; these rows do not).
//!
//! The dense check ([`check_body_rate`]): the exact tensions of the equations of motion's wrench
//! at evenly spaced times, their differences over the spacing against the bound.

use crate::actuation::{Drive, TorqueCoefficients};
use crate::body_drives::{affine_tensions, torque_coefficients};
use crate::pose_limits::PoseLimits;
use crate::pose_path::PosePath;
use crate::profile::{Cursor, Profile};
use crate::row_timing::TimingFailure;
use crate::tension_rate::{check_rate, rate_limited_rows, AffineTensionPath};
use crate::topp3::RateOptions;
use nalgebra::{DVector, Vector3};
use taut_robot::body::Body;

pub use crate::tension_rate::PoseRateCheck;

/// The dense check of a body's tension rates.
pub type BodyRateCheck = PoseRateCheck;

/// A rigid body on a pose path.
struct BodyOnPath<'a> {
    body: &'a Body<'a>,
    path: &'a PosePath,
}

impl AffineTensionPath for BodyOnPath<'_> {
    fn what(&self) -> &'static str {
        "body"
    }
    fn bounds(&self) -> (f64, f64) {
        let b = self.body.robot.limits;
        (b.min_n(), b.max_n())
    }
    fn cable_count(&self) -> usize {
        self.body.cable_count()
    }
    fn coefficients(&self, s: f64) -> Result<[DVector<f64>; 3], TimingFailure> {
        let p = self.path.at(s);
        let pw = self.body.path_wrench(p.q, p.dq, p.ddq);
        let (pm, t0) = affine_tensions(self.body, p.q).ok_or_else(|| {
            (
                s,
                "the cables do not span the body's three degrees of freedom here".to_string(),
            )
        })?;
        let col = |v: Vector3<f64>| &pm * DVector::from_column_slice(v.as_slice());
        Ok([col(pw.a), col(pw.b), col(pw.c) + t0])
    }
    fn torque_coefficients(
        &self,
        s: f64,
        drives: &[Drive],
    ) -> Result<Vec<TorqueCoefficients>, TimingFailure> {
        let p = self.path.at(s);
        let pw = self.body.path_wrench(p.q, p.dq, p.ddq);
        torque_coefficients(self.body, drives, (p.q, p.dq, p.ddq), &pw)
            .ok_or_else(|| (s, "the cables do not span the body's freedom here".to_string()))
    }
}

/// The rate-limited rest-to-rest profile of one piece with the bound `rate_n_per_s`, N/s.
pub(crate) fn rate_limited_piece(
    body: &Body,
    path: &PosePath,
    limits: &PoseLimits,
    drives: Option<&[Drive]>,
    rate_n_per_s: f64,
    opts: &RateOptions,
) -> Result<Profile, TimingFailure> {
    rate_limited_rows(
        &BodyOnPath { body, path },
        path,
        limits,
        drives,
        rate_n_per_s,
        opts,
    )
}

/// The tensions of the equations of motion's wrench at `samples` evenly spaced times (unique
/// for three cables, else the exact distribution within the bounds), their differences over
/// the spacing against `rate_n_per_s`. `None` where no tensions within the bounds exist.
pub fn check_body_rate(
    body: &Body,
    path: &PosePath,
    profile: &Profile,
    samples: usize,
    rate_n_per_s: f64,
) -> Option<BodyRateCheck> {
    let mut cursor = Cursor::default();
    check_rate(profile, samples, rate_n_per_s, body.cable_count(), |t| {
        let e = profile.eval_piece_with(t, &mut cursor);
        let p = path.at_piece(e.piece, e.local_l, e.l);
        let (qd, qdd) = (p.dq * e.ld, p.dq * e.ldd + p.ddq * (e.ld * e.ld));
        body.motion_tensions(p.q, qd, qdd).ok()
    })
}

/// `R = "auto"` for a body: the full tension span once per longest natural period of the body
/// on its elastic cables along `path` ([`crate::body_smooth::body_natural_period`]), N/s, as for
/// a point payload ([`crate::rate_limited::auto_rate`]).
pub fn body_auto_rate(body: &Body, path: &PosePath) -> Option<f64> {
    let b = body.robot.limits;
    crate::body_smooth::body_natural_period(body, path).map(|t| (b.max_n() - b.min_n()) / t)
}

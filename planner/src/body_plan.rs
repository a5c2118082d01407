//! Timed, verified plans of a rigid-body payload along a pose path ([`crate::pose_path`]):
//! time-optimal (TOPP-RA on the wrench facets), the shortest rest-to-rest quintic on the same
//! rows (`body_timing.rs`) or the time-optimal profile smoothed over the body's natural period
//! (`body_smooth.rs`), each piece of a polyline rest to rest, then the dense verification of
//! `body_verify.rs`; with the drives (by default) every motor's torque limit is a row of the
//! timing and a check of the verification (`body_drives.rs`). A timing whose samples break a
//! bound is slowed down by the closed-form time scale that makes them pass and verified again (a
//! few rounds); a plan that still fails is refused (the steps every payload shares,
//! `pose_plan.rs`).

use crate::actuation::Drive;
use crate::body_drives::body_drives;
use crate::body_rate::{check_body_rate, rate_limited_piece};
use crate::body_smooth::smooth_piece;
use crate::body_timing;
use crate::body_verify::verify_body_within;
use crate::error::PoseFailure;
use crate::pose_limits::{PoseRate, PoseTiming};
use crate::pose_path::PosePath;
use crate::pose_plan::{check_rate_setting, plan_pieces, rate_run, PosePayload, PosePlan};
use crate::pose_verification::PoseVerification;
use crate::profile::Profile;
use crate::row_timing::Timed;
use crate::tension_rate::PoseRateCheck;
use crate::topp3::RateOptions;
use taut_robot::body::Body;
use taut_robot::Robot;

pub use crate::body_rate::BodyRateCheck;
pub use crate::body_timing::{BodyBinding, BodyLimit, BodyLimits};
pub use crate::body_verify::BodyVerification;
pub use crate::error::BodyPlanError;

/// The timing law of a body's plan: minimum time with every wrench facet (TOPP-RA), the
/// shortest rest-to-rest quintic meeting every facet at every grid point, the time-optimal
/// profile averaged over the body's longest natural period on its elastic cables, or minimum
/// time with every cable's tension rate bounded (`body_rate.rs`, [`plan_body_rate_limited`]).
pub type BodyTiming = PoseTiming;

/// The tension rate bound of a body's rate-limited timing.
pub type BodyRate = PoseRate;

/// A body's plan: the profile of the pose coordinate, what limits it, its verification.
pub type BodyPlan = PosePlan<BodyLimit>;

/// The body's radius of gyration `sqrt(I_G / M)`, m: the natural `rho` of a pose path
/// (`M ds^2 = M dx_G^2 + I_G dphi^2`, twice the kinetic energy per unit time squared).
pub fn gyration_radius_m(body: &Body) -> f64 {
    (body.params.inertia_kgm2 / body.mass_kg()).sqrt()
}

/// Time `path` for the robot's body with `timing` and `limits`, its drives' torque limits
/// included, and verify it on `dense_factor x grid_points` samples per piece (at least 10 per
/// grid point).
pub fn plan_body(
    robot: &Robot,
    path: &PosePath,
    timing: BodyTiming,
    limits: &BodyLimits,
    dense_factor: usize,
) -> Result<BodyPlan, BodyPlanError> {
    let body = robot.body().ok_or(BodyPlanError::NotABody)?;
    plan_body_with(
        robot,
        path,
        timing,
        limits,
        dense_factor,
        Some(&body_drives(&body)),
    )
}

/// [`plan_body`] with the motor torque limits of `drives` (the cables' drives, in cable order),
/// or without any (`None`: the tensions alone limit the timing).
pub fn plan_body_with(
    robot: &Robot,
    path: &PosePath,
    timing: BodyTiming,
    limits: &BodyLimits,
    dense_factor: usize,
    drives: Option<&[Drive]>,
) -> Result<BodyPlan, BodyPlanError> {
    if timing == BodyTiming::RateLimited {
        return Err(BodyPlanError::RateNeeded);
    }
    let body = robot.body().ok_or(BodyPlanError::NotABody)?;
    let payload = BodyPayload {
        body: &body,
        path,
        limits,
        drives,
    };
    plan_pieces(&payload, path, timing, (limits, dense_factor), drives, None)
}

/// The rate-limited timing of `path` ([`BodyTiming::RateLimited`]) with the bound `rate`, the
/// torque limits of `drives` if given; verified as the other timings and by the dense check of
/// the tension rates (finite differences of the exact tensions), slowed down if that fails.
pub fn plan_body_rate_limited(
    robot: &Robot,
    path: &PosePath,
    limits: &BodyLimits,
    dense_factor: usize,
    drives: Option<&[Drive]>,
    rate: &BodyRate,
) -> Result<BodyPlan, BodyPlanError> {
    check_rate_setting(rate)?;
    let body = robot.body().ok_or(BodyPlanError::NotABody)?;
    let payload = BodyPayload {
        body: &body,
        path,
        limits,
        drives,
    };
    plan_pieces(
        &payload,
        path,
        BodyTiming::RateLimited,
        (limits, dense_factor),
        drives,
        Some(rate),
    )
}

/// A body on its pose path with the limits of its timing and the drives if given.
struct BodyPayload<'a> {
    body: &'a Body<'a>,
    path: &'a PosePath,
    limits: &'a BodyLimits,
    drives: Option<&'a [Drive]>,
}

impl PosePayload for BodyPayload<'_> {
    type Limit = BodyLimit;
    type Error = BodyPlanError;
    fn cable_count(&self) -> usize {
        self.body.cable_count()
    }
    /// Every timing starts from the wrench rows' grid (which says where the body cannot rest
    /// at an end or the cables do not span its freedom).
    fn time_piece(
        &self,
        piece: &PosePath,
        l0: f64,
        timing: BodyTiming,
        rate: Option<&BodyRate>,
    ) -> Timed<BodyLimit, BodyPlanError> {
        let (body, limits, drives) = (self.body, self.limits, self.drives);
        let grid = body_timing::body_grid(body, piece, limits.grid_points, drives, limits.speed_limit)
            .map_err(|(s, e)| BodyPlanError::NoTiming {
                s_m: l0 + s,
                what: e.to_string(),
            })?;
        let fail = |(s, what): (f64, String)| BodyPlanError::NoTiming { s_m: l0 + s, what };
        Ok(match timing {
            BodyTiming::TimeOptimal => body_timing::time_optimal(body, &grid, limits).map_err(fail)?,
            BodyTiming::Quintic => body_timing::quintic(&grid, body, limits).map_err(fail)?,
            BodyTiming::Smooth => match body_timing::time_optimal(body, &grid, limits).map_err(fail)? {
                (Profile::Table(t), runs) => (Profile::Smooth(smooth_piece(body, piece, t)), runs),
                other => other,
            },
            BodyTiming::RateLimited => {
                let r = rate.ok_or(PoseFailure::RateNeeded)?;
                let opts = RateOptions {
                    grid_points: r.grid_points,
                    ..Default::default()
                };
                let p =
                    rate_limited_piece(body, piece, limits, drives, r.rate_n_per_s, &opts).map_err(fail)?;
                (p, rate_run(piece.length()))
            }
        })
    }
    fn verify(&self, profile: &Profile, samples: usize, margin: f64) -> PoseVerification {
        verify_body_within(
            self.body,
            self.path,
            profile,
            samples,
            (self.limits.speed_limit, self.drives),
            margin,
        )
    }
    fn check_rate(&self, profile: &Profile, samples: usize, rate_n_per_s: f64) -> Option<PoseRateCheck> {
        check_body_rate(self.body, self.path, profile, samples, rate_n_per_s)
    }
    /// Any violation is the tensions'.
    fn round_off_n(&self) -> f64 {
        0.0
    }
}

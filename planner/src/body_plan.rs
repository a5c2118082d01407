//! Timed, verified plans of a rigid-body payload along a pose path ([`crate::pose_path`]):
//! time-optimal (TOPP-RA on the wrench facets), the shortest rest-to-rest quintic on the same
//! rows (`body_timing.rs`) or the time-optimal profile smoothed over the body's natural period
//! (`body_smooth.rs`), each piece of a polyline rest to rest, then the dense verification of
//! `body_verify.rs`; with the drives (by default) every motor's torque limit is a row of the
//! timing and a check of the verification (`body_drives.rs`). A timing whose samples break a bound is slowed down by the closed-form time
//! scale that makes them pass and verified again (a few rounds); a plan that still fails is
//! refused.

use crate::actuation::Drive;
use crate::body_drives::body_drives;
use crate::body_rate::{check_body_rate, rate_limited_piece, slow_to_rate, BodyRateCheck};
use crate::body_smooth::{smooth_piece, SMOOTH_MARGIN};
use crate::body_timing;
use crate::body_verify::{verify_body_within, BodyVerification};
use crate::pose_path::PosePath;
use crate::profile::{Piece, Profile, SegmentedProfile};
use crate::topp3::RateOptions;
use serde::Serialize;
use taut_robot::body::Body;
use taut_robot::Robot;

pub use crate::body_timing::{BodyBinding, BodyLimit, BodyLimits};
pub use crate::error::BodyPlanError;

/// The timing law of a body's plan.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum BodyTiming {
    /// Minimum time with every wrench facet (TOPP-RA).
    TimeOptimal,
    /// The shortest rest-to-rest quintic meeting every facet at every grid point.
    Quintic,
    /// The time-optimal profile averaged over the body's longest natural period on its elastic
    /// cables (continuous tensions, bounded jerk: a timing the cables and drives can follow),
    /// slowed down until the dense verification passes.
    Smooth,
    /// Minimum time with every cable's tension rate bounded (`body_rate.rs`,
    /// [`plan_body_rate_limited`]).
    RateLimited,
}

/// The tension rate bound of a body's rate-limited timing.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BodyRate {
    /// `R`, N/s.
    pub rate_n_per_s: f64,
    /// Points of the third-order grid per piece.
    pub grid_points: usize,
}

/// A body's plan: the profile of the pose coordinate, what limits it, its verification.
#[derive(Debug, Clone, PartialEq)]
pub struct BodyPlan {
    /// The pose path the profile times.
    pub path: PosePath,
    pub timing: BodyTiming,
    pub profile: Profile,
    pub duration_s: f64,
    /// The limits active along the path (on the whole path's coordinate, m); for the quintic
    /// the one that decides its duration.
    pub binding: Vec<BodyBinding>,
    /// The time scale applied after the first verification (1 if it passed).
    pub time_scale: f64,
    pub verification: BodyVerification,
    /// The dense check of the tension rates (the rate-limited timing).
    pub rate_check: Option<BodyRateCheck>,
}

/// Rounds of slowing down by the verification's closed-form time scale (the samples move along
/// the path when the profile is scaled, so one round can fall just short).
const SCALE_ROUNDS: usize = 6;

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
    plan_pieces(robot, path, timing, limits, dense_factor, drives, None)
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
    if !(rate.rate_n_per_s.is_finite() && rate.rate_n_per_s > 0.0) || rate.grid_points < 3 {
        return Err(BodyPlanError::RateSetting {
            rate_n_per_s: rate.rate_n_per_s,
            grid_points: rate.grid_points,
        });
    }
    plan_pieces(
        robot,
        path,
        BodyTiming::RateLimited,
        limits,
        dense_factor,
        drives,
        Some(rate),
    )
}

fn plan_pieces(
    robot: &Robot,
    path: &PosePath,
    timing: BodyTiming,
    limits: &BodyLimits,
    dense_factor: usize,
    drives: Option<&[Drive]>,
    rate: Option<&BodyRate>,
) -> Result<BodyPlan, BodyPlanError> {
    let body = robot.body().ok_or(BodyPlanError::NotABody)?;
    if drives.is_some_and(|d| d.len() != body.cable_count()) {
        return Err(BodyPlanError::Drives {
            drives: drives.map_or(0, <[Drive]>::len),
            cables: body.cable_count(),
        });
    }
    if limits.grid_points < 3 {
        return Err(BodyPlanError::Grid(limits.grid_points));
    }
    let pieces = path.pieces();
    let mut timed: Vec<Piece> = Vec::with_capacity(pieces.len());
    let mut binding = Vec::new();
    let (mut start_s, mut l0) = (0.0, 0.0);
    for piece in &pieces {
        let grid = body_timing::body_grid(&body, piece, limits.grid_points, drives, limits.speed_limit)
            .map_err(|(s, e)| BodyPlanError::NoTiming {
                s_m: l0 + s,
                what: e.to_string(),
            })?;
        let fail = |(s, what): (f64, String)| BodyPlanError::NoTiming { s_m: l0 + s, what };
        let (profile, runs) = match timing {
            BodyTiming::TimeOptimal => body_timing::time_optimal(&body, &grid, limits).map_err(fail)?,
            BodyTiming::Quintic => body_timing::quintic(&grid, &body, limits).map_err(fail)?,
            BodyTiming::Smooth => match body_timing::time_optimal(&body, &grid, limits).map_err(fail)? {
                (Profile::Table(t), runs) => (Profile::Smooth(smooth_piece(&body, piece, t)), runs),
                other => other,
            },
            BodyTiming::RateLimited => {
                let r = rate.ok_or(BodyPlanError::RateNeeded)?;
                let opts = RateOptions {
                    grid_points: r.grid_points,
                    ..Default::default()
                };
                let p =
                    rate_limited_piece(&body, piece, limits, drives, r.rate_n_per_s, &opts).map_err(fail)?;
                let whole = BodyBinding {
                    limit: BodyLimit::TensionRate,
                    s_from: 0.0,
                    s_to: piece.length(),
                };
                (p, vec![whole])
            }
        };
        binding.extend(runs.into_iter().map(|r| BodyBinding {
            s_from: r.s_from + l0,
            s_to: r.s_to + l0,
            ..r
        }));
        let d = profile.duration();
        timed.push(Piece { start_s, l0, profile });
        start_s += d;
        l0 += piece.length();
    }
    let profile = if timed.len() == 1 {
        timed
            .pop()
            .map(|p| p.profile)
            .unwrap_or(Profile::Segments(SegmentedProfile { pieces: vec![] }))
    } else {
        Profile::Segments(SegmentedProfile { pieces: timed })
    };
    let samples = dense_factor.max(10) * limits.grid_points * pieces.len();
    // the smooth timing's tensions are continuous: its samples aim inside by a margin so that
    // the tensions between them stay within the bounds
    let margin = if timing == BodyTiming::Smooth {
        SMOOTH_MARGIN
    } else {
        0.0
    };
    let (raw, mut time_scale) = match rate {
        Some(r) => slow_to_rate(profile, r.rate_n_per_s, |p| {
            check_body_rate(&body, path, p, samples, r.rate_n_per_s)
        }),
        None => (profile, 1.0),
    };
    let mut profile = raw.clone();
    let rate_scale = time_scale;
    for _ in 0..SCALE_ROUNDS {
        let aim = verify_body_within(
            &body,
            path,
            &profile,
            samples,
            (limits.speed_limit, drives),
            margin,
        );
        if aim.ok {
            break;
        }
        let Some(lambda) = aim.min_time_scale.filter(|l| l.is_finite()) else {
            break;
        };
        time_scale *= lambda.max(1.0) * (1.0 + 1e-6);
        profile = raw.time_scaled(time_scale / rate_scale);
    }
    let verification = verify_body_within(&body, path, &profile, samples, (limits.speed_limit, drives), 0.0);
    if let (false, Some(w)) = (verification.ok, verification.torque_worst) {
        if verification.worst_violation_n == 0.0 && verification.model_error.is_none() {
            return Err(BodyPlanError::TorqueVerification {
                motor: w.motor + 1,
                torque_nm: w.torque_nm,
                limit_nm: w.limit_nm,
                time_s: w.time_s,
                s_m: w.s_m,
                scaled: time_scale != 1.0,
            });
        }
    }
    if !verification.ok {
        return Err(BodyPlanError::Verification {
            worst_n: verification.worst_violation_n,
            time_s: verification.time_of_worst_s,
            s_m: verification.s_of_worst_m,
            scaled: time_scale != 1.0,
            model: verification.model_error.clone(),
        });
    }
    let rate_check = match rate {
        Some(r) => {
            let c = check_body_rate(&body, path, &profile, samples, r.rate_n_per_s);
            match c {
                Some(c) if c.ok => Some(c),
                other => {
                    return Err(BodyPlanError::RateVerification {
                        rate_n_per_s: other.as_ref().map_or(f64::NAN, BodyRateCheck::worst),
                        limit_n_per_s: r.rate_n_per_s,
                        time_s: other.as_ref().map_or(f64::NAN, |c| c.time_of_max_s),
                    })
                }
            }
        }
        None => None,
    };
    Ok(BodyPlan {
        rate_check,
        path: path.clone(),
        timing,
        duration_s: profile.duration(),
        profile,
        binding,
        time_scale,
        verification,
    })
}

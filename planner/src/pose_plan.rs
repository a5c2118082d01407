//! Timed, verified plans of a payload along a pose path ([`crate::pose_path`]), the steps every
//! payload shares (a rigid body's, [`crate::body_plan`]; a chain's, [`crate::chain_plan`]): each
//! piece of a polyline timed rest to rest by the payload ([`PosePayload`]), the pieces one after
//! the other, the rate-limited timing slowed down until its dense rate check passes, then the
//! dense verification (at `dense_factor x grid_points` samples per piece, at least 10 per grid
//! point); a timing whose samples break a bound is slowed down by the closed-form time scale
//! that makes them pass and verified again (a few rounds); a plan that still fails is refused.

use crate::actuation::Drive;
use crate::error::PoseFailure;
use crate::pose_limits::{LimitRun, PoseLimits, PoseRate, PoseTiming, RunLimit};
use crate::pose_path::PosePath;
use crate::pose_verification::PoseVerification;
use crate::profile::{Piece, Profile, SegmentedProfile};
use crate::row_timing::Timed;
use crate::tension_rate::{slow_to_rate, PoseRateCheck};

/// The fraction of the tension range the smooth timing's samples keep from the bounds (the
/// tensions are continuous but kink where the averaged acceleration does, so between two
/// samples they can pass the samples' extremes by about their rate times half the spacing).
pub const SMOOTH_MARGIN: f64 = 1e-3;

/// Rounds of slowing down by the verification's closed-form time scale (the samples move along
/// the path when the profile is scaled, so one round can fall just short).
const SCALE_ROUNDS: usize = 6;

/// A payload's plan: the profile of the pose path's coordinate, what limits it, its
/// verification.
#[derive(Debug, Clone, PartialEq)]
pub struct PosePlan<L> {
    /// The pose path the profile times.
    pub path: PosePath,
    pub timing: PoseTiming,
    pub profile: Profile,
    pub duration_s: f64,
    /// The limits active along the path (on the whole path's coordinate, m); for the quintic
    /// the one that decides its duration.
    pub binding: Vec<LimitRun<L>>,
    /// The time scale applied after the first verification (1 if it passed).
    pub time_scale: f64,
    pub verification: PoseVerification,
    /// The dense check of the tension rates (the rate-limited timing).
    pub rate_check: Option<PoseRateCheck>,
}

/// A payload as its plan asks it: the timing of one piece and the dense checks of a timed path.
pub(crate) trait PosePayload {
    /// What limits its timing.
    type Limit: RunLimit;
    /// Why it cannot be planned.
    type Error: From<PoseFailure>;
    fn cable_count(&self) -> usize;
    /// The timing `timing` of one piece starting at `l0` on the whole path (the rate-limited
    /// timing with the bound `rate`), and the limits active along it (on the piece's coordinate).
    fn time_piece(
        &self,
        piece: &PosePath,
        l0: f64,
        timing: PoseTiming,
        rate: Option<&PoseRate>,
    ) -> Timed<Self::Limit, Self::Error>;
    /// The dense verification of `profile` on the whole path at `samples` times, against the
    /// tension bounds narrowed by `margin` of their range at each side.
    fn verify(&self, profile: &Profile, samples: usize, margin: f64) -> PoseVerification;
    /// The dense check of the tension rates of `profile` against `rate_n_per_s`.
    fn check_rate(&self, profile: &Profile, samples: usize, rate_n_per_s: f64) -> Option<PoseRateCheck>;
    /// The tension violation (N) below which a failed verification is the torques' alone.
    fn round_off_n(&self) -> f64;
}

/// Whether `rate` can time a path: a finite bound > 0 on at least 3 points.
pub(crate) fn check_rate_setting(rate: &PoseRate) -> Result<(), PoseFailure> {
    if rate.is_valid() {
        Ok(())
    } else {
        Err(PoseFailure::RateSetting {
            rate_n_per_s: rate.rate_n_per_s,
            grid_points: rate.grid_points,
        })
    }
}

/// Time `path` for `payload` with `timing` (the rate-limited one with `rate`) and verify it
/// densely (`dense_factor` samples per grid point of each piece, at least 10).
pub(crate) fn plan_pieces<P: PosePayload>(
    payload: &P,
    path: &PosePath,
    timing: PoseTiming,
    (limits, dense_factor): (&PoseLimits, usize),
    drives: Option<&[Drive]>,
    rate: Option<&PoseRate>,
) -> Result<PosePlan<P::Limit>, P::Error> {
    let cables = payload.cable_count();
    if drives.is_some_and(|d| d.len() != cables) {
        return Err(PoseFailure::Drives {
            drives: drives.map_or(0, <[Drive]>::len),
            cables,
        }
        .into());
    }
    if limits.grid_points < 3 {
        return Err(PoseFailure::Grid(limits.grid_points).into());
    }
    let pieces = path.pieces();
    let mut timed: Vec<Piece> = Vec::with_capacity(pieces.len());
    let mut binding = Vec::new();
    let (mut start_s, mut l0) = (0.0, 0.0);
    for piece in &pieces {
        let (profile, runs) = payload.time_piece(piece, l0, timing, rate)?;
        binding.extend(runs.into_iter().map(|r| LimitRun {
            s_from: r.s_from + l0,
            s_to: r.s_to + l0,
            ..r
        }));
        let d = profile.duration();
        timed.push(Piece { start_s, l0, profile });
        start_s += d;
        l0 += piece.length();
    }
    let raw = if timed.len() == 1 {
        timed
            .pop()
            .map(|p| p.profile)
            .unwrap_or(Profile::Segments(SegmentedProfile { pieces: vec![] }))
    } else {
        Profile::Segments(SegmentedProfile { pieces: timed })
    };
    let samples = dense_factor.max(10) * limits.grid_points * pieces.len();
    let (raw, mut time_scale) = match rate {
        Some(r) => slow_to_rate(raw, r.rate_n_per_s, |p| {
            payload.check_rate(p, samples, r.rate_n_per_s)
        }),
        None => (raw, 1.0),
    };
    let rate_scale = time_scale;
    // the smooth timing's tensions are continuous: its samples aim inside by a margin so that
    // the tensions between them stay within the bounds
    let margin = if timing == PoseTiming::Smooth {
        SMOOTH_MARGIN
    } else {
        0.0
    };
    let mut profile = raw.clone();
    let mut verification = payload.verify(&profile, samples, margin);
    for _ in 0..SCALE_ROUNDS {
        if verification.ok {
            break;
        }
        let Some(lambda) = verification.min_time_scale.filter(|l| l.is_finite()) else {
            break;
        };
        time_scale *= lambda.max(1.0) * (1.0 + 1e-6);
        profile = raw.time_scaled(time_scale / rate_scale);
        verification = payload.verify(&profile, samples, margin);
    }
    if margin > 0.0 {
        verification = payload.verify(&profile, samples, 0.0);
    }
    if let (false, Some(w)) = (verification.ok, verification.torque_worst) {
        if verification.worst_violation_n <= payload.round_off_n() && verification.model_error.is_none() {
            return Err(PoseFailure::TorqueVerification {
                motor: w.motor + 1,
                torque_nm: w.torque_nm,
                limit_nm: w.limit_nm,
                time_s: w.time_s,
                s_m: w.s_m,
                scaled: time_scale != 1.0,
            }
            .into());
        }
    }
    if !verification.ok {
        return Err(PoseFailure::Verification {
            worst_n: verification.worst_violation_n,
            time_s: verification.time_of_worst_s,
            s_m: verification.s_of_worst_m,
            scaled: time_scale != 1.0,
            model: verification.model_error.clone(),
        }
        .into());
    }
    let rate_check = match rate {
        Some(r) => match payload.check_rate(&profile, samples, r.rate_n_per_s) {
            Some(c) if c.ok => Some(c),
            other => {
                return Err(PoseFailure::RateVerification {
                    rate_n_per_s: other.as_ref().map_or(f64::NAN, PoseRateCheck::worst),
                    limit_n_per_s: r.rate_n_per_s,
                    time_s: other.as_ref().map_or(f64::NAN, |c| c.time_of_max_s),
                }
                .into())
            }
        },
        None => None,
    };
    Ok(PosePlan {
        path: path.clone(),
        timing,
        duration_s: profile.duration(),
        profile,
        binding,
        time_scale,
        verification,
        rate_check,
    })
}

/// The whole piece of length `length` as the run of the tension rate bound (the rate-limited
/// timing's limit).
pub(crate) fn rate_run<L: RunLimit>(length: f64) -> Vec<LimitRun<L>> {
    vec![LimitRun {
        limit: L::tension_rate(),
        s_from: 0.0,
        s_to: length,
    }]
}

//! Timed, verified plans of a payload on a passive chain along a pose path: the joint path and
//! its tension rows at the grid points (`chain_rows.rs`), time-optimal (TOPP-RA on the rows), the
//! time-optimal profile smoothed over the chain's natural period on its cables
//! (`chain_smooth.rs`), the shortest rest-to-rest quintic meeting the rows, or minimum time with
//! every tension rate bounded (`chain_rate.rs`), each piece of a polyline rest to rest, then
//! the dense verification of `chain_verify.rs` at times that are not the grid's; with the drives
//! (by default) every motor's torque limit is a row of the timing and a check of the
//! verification (`chain_drives.rs`). A timing whose samples break a bound is slowed down by the
//! closed-form time scale that makes them pass and verified again (a few rounds); a plan that
//! still fails is refused (the steps every payload shares, `pose_plan.rs`).

use crate::actuation::Drive;
use crate::chain_drives::chain_torque_coefficients;
use crate::chain_rate::{check_chain_rate, rate_limited_chain_piece};
use crate::chain_rows::{facet_cables, joint_point, path_form, tension_rows, unplannable, JointPoint};
use crate::chain_smooth::smooth_piece;
use crate::chain_state::state_at;
use crate::chain_verify::verify_chain;
use crate::constraints::grid_coordinates;
use crate::error::PoseFailure;
use crate::pose_limits::{LimitRun, PoseLimits, PoseRate, PoseTiming, RunLimit};
use crate::pose_path::PosePath;
use crate::pose_plan::{check_rate_setting, plan_pieces, rate_run, PosePayload, PosePlan};
use crate::pose_verification::{PoseVerification, VIOLATION_TOLERANCE};
use crate::profile::{Cursor, Profile};
use crate::row_timing::{self, row_grid, tightened, RowGrid, Timed, TimingFailure};
use crate::tension_rate::PoseRateCheck;
use nalgebra::DVector;
use serde::Serialize;
use taut_robot::chain::Chain;
use taut_robot::Robot;

pub use crate::chain_state::ChainState;
pub use crate::chain_verify::ChainVerification;
pub use crate::error::ChainPlanError;

/// The timing law of a chain's plan: minimum time with every tension row (TOPP-RA), the
/// shortest rest-to-rest quintic meeting every row at every grid point, the time-optimal profile
/// averaged over the chain's longest natural period on its cables, or minimum time with every
/// cable's tension rate bounded (`chain_rate.rs`, [`plan_chain_rate_limited`]).
pub type ChainTiming = PoseTiming;

/// What limits a chain's timing.
#[derive(Debug, Clone, PartialEq, Serialize)]
#[serde(tag = "kind", rename_all = "lowercase")]
pub enum ChainLimit {
    /// A cable's tension bound (as many cables as degrees of freedom), 0-based.
    Cable {
        cable: usize,
        upper: bool,
    },
    /// A facet of the wrench zonotope, parallel to the generators of `cables` (0-based).
    Facet {
        cables: Vec<usize>,
        upper: bool,
    },
    Speed,
    Acceleration,
    /// The torque limit of the drive of cable `motor` (0-based), `+motor_torque_max_nm`
    /// (`upper`) or `-motor_torque_max_nm`.
    Torque {
        motor: usize,
        upper: bool,
    },
    /// The tension rate bound (the rate-limited timing: over the whole piece).
    TensionRate,
}

impl RunLimit for ChainLimit {
    fn speed() -> Self {
        ChainLimit::Speed
    }
    fn acceleration() -> Self {
        ChainLimit::Acceleration
    }
    fn torque(motor: usize, upper: bool) -> Self {
        ChainLimit::Torque { motor, upper }
    }
    fn tension_rate() -> Self {
        ChainLimit::TensionRate
    }
    fn same_run(&self, other: &Self) -> bool {
        self == other
    }
}

/// A limit active over `[s_from, s_to]` (m).
pub type ChainBinding = LimitRun<ChainLimit>;

/// A chain's plan: the profile of the pose path's coordinate, what limits it, its verification.
pub type ChainPlan = PosePlan<ChainLimit>;

/// The chain of `robot`, or why it has none that can be planned.
pub fn chain_of(robot: &Robot) -> Result<Chain, ChainPlanError> {
    let chain = robot
        .chain()
        .ok_or_else(|| ChainPlanError::NotAChain("the robot has no [chain]".into()))?
        .map_err(|e| ChainPlanError::NotAChain(e.to_string()))?;
    match unplannable(&chain) {
        Some(why) => Err(ChainPlanError::NotAChain(why)),
        None => Ok(chain),
    }
}

/// The tension rows of `chain` at the grid points of `piece` (starting at `l0` on the whole
/// path) for the bounds `[lo, hi]`, with the drives' torque rows if given.
fn grid(
    chain: &Chain,
    (piece, l0): (&PosePath, f64),
    (lo, hi): (f64, f64),
    limits: &PoseLimits,
    drives: Option<&[Drive]>,
) -> Result<RowGrid, ChainPlanError> {
    let s = grid_coordinates(piece.length(), limits.grid_points, &piece.breakpoints());
    let (first, last) = (s[0], s[s.len() - 1]);
    let mut near: Option<DVector<f64>> = None;
    row_grid(s, drives, limits.speed_limit, |sk| {
        let p = piece.at(sk);
        let pose_err = |reason: String| ChainPlanError::Pose {
            s_m: l0 + sk,
            x_m: p.q.x,
            y_m: p.q.y,
            reason,
        };
        let jp: JointPoint = joint_point(chain, &p, near.as_ref()).map_err(pose_err)?;
        let form = path_form(chain, &jp);
        let here = tension_rows(chain, &jp.q, &form, lo, hi).map_err(pose_err)?;
        let at_end = sk == first || sk == last;
        if at_end && here.iter().any(|r| !(r.c >= r.lo && r.c <= r.hi)) {
            return Err(ChainPlanError::NoTiming {
                s_m: l0 + sk,
                what: format!(
                    "no tensions in [{lo}, {hi}] N hold the chain at rest here (the path must start and end where \
                     it can rest)"
                ),
            });
        }
        let here: Vec<_> = here.into_iter().map(tightened).collect();
        let coeffs = match drives {
            Some(drives) => Some(
                chain_torque_coefficients(chain, drives, &jp, &form, lo, hi).ok_or_else(|| {
                    pose_err("the cables' generalised forces do not span the chain's freedom here".into())
                })?,
            ),
            None => None,
        };
        near = Some(jp.q);
        Ok((here, coeffs))
    })
}

/// The limit of the tension row tagged `tag`: a cable's bound (as many cables as the freedom)
/// or a facet of the wrench zonotope.
fn row_limit(chain: &Chain, tag: u32, upper: bool) -> ChainLimit {
    let (f, m) = (chain.freedom(), chain.cable_count());
    if m == f {
        ChainLimit::Cable {
            cable: tag as usize,
            upper,
        }
    } else {
        ChainLimit::Facet {
            cables: facet_cables(m, f, tag),
            upper,
        }
    }
}

/// Time `path` for the robot's chain with `timing` and `limits`, its drives' torque limits
/// included, and verify it on `dense_factor x grid_points` samples per piece (at least 10 per
/// grid point).
pub fn plan_chain(
    robot: &Robot,
    path: &PosePath,
    timing: ChainTiming,
    limits: &PoseLimits,
    dense_factor: usize,
) -> Result<ChainPlan, ChainPlanError> {
    plan_chain_with(robot, path, timing, limits, dense_factor, Some(&Drive::of(robot)))
}

/// [`plan_chain`] with the motor torque limits of `drives` (the cables' drives, in cable order),
/// or without any (`None`: the tensions alone limit the timing).
pub fn plan_chain_with(
    robot: &Robot,
    path: &PosePath,
    timing: ChainTiming,
    limits: &PoseLimits,
    dense_factor: usize,
    drives: Option<&[Drive]>,
) -> Result<ChainPlan, ChainPlanError> {
    if timing == ChainTiming::RateLimited {
        return Err(ChainPlanError::RateNeeded);
    }
    let chain = chain_of(robot)?;
    let payload = ChainPayload::new(robot, &chain, path, limits, drives);
    plan_pieces(&payload, path, timing, (limits, dense_factor), drives, None)
}

/// The rate-limited timing of `path` ([`ChainTiming::RateLimited`]) with the bound `rate`, the
/// torque limits of `drives` if given; verified as the other timings and by the dense check of
/// the tension rates (finite differences of the exact tensions), slowed down if that fails.
pub fn plan_chain_rate_limited(
    robot: &Robot,
    path: &PosePath,
    limits: &PoseLimits,
    dense_factor: usize,
    drives: Option<&[Drive]>,
    rate: &PoseRate,
) -> Result<ChainPlan, ChainPlanError> {
    check_rate_setting(rate)?;
    let chain = chain_of(robot)?;
    let payload = ChainPayload::new(robot, &chain, path, limits, drives);
    plan_pieces(
        &payload,
        path,
        ChainTiming::RateLimited,
        (limits, dense_factor),
        drives,
        Some(rate),
    )
}

/// A chain on its pose path with the tension bounds, the limits of its timing and the drives if
/// given.
struct ChainPayload<'a> {
    robot: &'a Robot,
    chain: &'a Chain,
    path: &'a PosePath,
    bounds: (f64, f64),
    limits: &'a PoseLimits,
    drives: Option<&'a [Drive]>,
}

impl<'a> ChainPayload<'a> {
    fn new(
        robot: &'a Robot,
        chain: &'a Chain,
        path: &'a PosePath,
        limits: &'a PoseLimits,
        drives: Option<&'a [Drive]>,
    ) -> Self {
        let bounds = (robot.params.limits.min_n(), robot.params.limits.max_n());
        ChainPayload {
            robot,
            chain,
            path,
            bounds,
            limits,
            drives,
        }
    }
}

impl PosePayload for ChainPayload<'_> {
    type Limit = ChainLimit;
    type Error = ChainPlanError;
    fn cable_count(&self) -> usize {
        self.chain.cable_count()
    }
    fn time_piece(
        &self,
        piece: &PosePath,
        l0: f64,
        timing: ChainTiming,
        rate: Option<&PoseRate>,
    ) -> Timed<ChainLimit, ChainPlanError> {
        let (chain, limits, drives) = (self.chain, self.limits, self.drives);
        let fail = |(s, what): TimingFailure| ChainPlanError::NoTiming { s_m: l0 + s, what };
        if timing == ChainTiming::RateLimited {
            let r = rate.ok_or(PoseFailure::RateNeeded)?;
            let p = rate_limited_chain_piece(chain, piece, self.bounds, limits, drives, r).map_err(fail)?;
            return Ok((p, rate_run(piece.length())));
        }
        let g = grid(chain, (piece, l0), self.bounds, limits, drives)?;
        let label = |_: usize, tag: u32, upper: bool| row_limit(chain, tag, upper);
        let time_optimal = || {
            let empty = if g.drives {
                "no tensions within the bounds and motor torques within motor_torque_max_nm hold the chain here \
                 at any speed"
            } else {
                "no tensions within the bounds hold the chain here at any speed"
            };
            row_timing::time_optimal(&g, limits, empty, label).map_err(fail)
        };
        Ok(match timing {
            ChainTiming::Quintic => row_timing::quintic(
                &g,
                limits,
                "no tensions within the bounds hold the chain here at rest",
                label,
            )
            .map_err(fail)?,
            ChainTiming::Smooth => match time_optimal()? {
                (Profile::Table(t), runs) => (
                    Profile::Smooth(smooth_piece(chain, &self.robot.params.cables, piece, t)),
                    runs,
                ),
                other => other,
            },
            _ => time_optimal()?,
        })
    }
    fn verify(&self, profile: &Profile, samples: usize, margin: f64) -> PoseVerification {
        let (lo, hi) = self.bounds;
        let m = margin * (hi - lo);
        verify_chain(
            self.chain,
            (lo + m, hi - m),
            self.path,
            profile,
            samples,
            self.limits.speed_limit,
            self.drives,
        )
    }
    fn check_rate(&self, profile: &Profile, samples: usize, rate_n_per_s: f64) -> Option<PoseRateCheck> {
        check_chain_rate(self.chain, self.path, profile, samples, rate_n_per_s, self.bounds)
    }
    /// Violations within round-off of the bounds' range.
    fn round_off_n(&self) -> f64 {
        let (lo, hi) = self.bounds;
        VIOLATION_TOLERANCE * (hi - lo).max(1.0)
    }
}

impl ChainPlan {
    /// The motion at time `t` (`near`: the joint angles of a nearby time, to which each angle is
    /// unwrapped; `cursor` speeds up evaluations at increasing times).
    pub fn state_at(
        &self,
        chain: &Chain,
        t: f64,
        cursor: &mut Cursor,
        near: Option<&DVector<f64>>,
    ) -> Result<ChainState, String> {
        state_at(chain, &self.path, &self.profile, t, cursor, near)
    }
}

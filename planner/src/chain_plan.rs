//! Timed, verified plans of a payload on a passive chain along a pose path: the joint path and
//! its tension rows at the grid points (`chain_rows.rs`), time-optimal (TOPP-RA on the rows), the
//! time-optimal profile smoothed over the chain's natural period on its cables
//! (`chain_smooth.rs`), the shortest rest-to-rest quintic meeting the rows, or minimum time with
//! every tension rate bounded (`chain_rate.rs`), each piece of a polyline rest to rest, then
//! the dense verification of `chain_verify.rs` at times that are not the grid's; with the drives
//! (by default) every motor's torque limit is a row of the timing and a check of the
//! verification (`chain_drives.rs`). A timing whose samples break a bound is slowed down by the
//! closed-form time scale that makes them pass and verified again (a few rounds); a plan that
//! still fails is refused.

use crate::actuation::Drive;
use crate::body_drives::{torque_rows, viscous_range, TAG_TORQUE};
use crate::body_plan::{BodyLimits, BodyRate};
use crate::body_rate::{slow_to_rate, BodyRateCheck};
use crate::chain_drives::chain_torque_coefficients;
use crate::chain_rate::{check_chain_rate, rate_limited_chain_piece};
use crate::chain_rows::{facet_cables, joint_point, path_form, tension_rows, unplannable, JointPoint};
use crate::chain_smooth::{smooth_piece, SMOOTH_MARGIN};
use crate::chain_verify::{verify_chain, ChainVerification, VIOLATION_TOLERANCE};
use crate::constraints::grid_coordinates;
use crate::optimal::GRID_MARGIN;
use crate::pose_path::PosePath;
use crate::profile::{Cursor, Piece, Profile, SegmentedProfile, TableProfile};
use crate::quintic_rows::{shortest_quintic, QuinticDecider, QuinticFailure};
use crate::toppra::{self, Discretization, LinearConstraint, Problem, Projector};
use nalgebra::DVector;
use serde::Serialize;
use taut_robot::chain::Chain;
use taut_robot::Robot;
use thiserror::Error;

/// The timing law of a chain's plan.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum ChainTiming {
    /// Minimum time with every tension row (TOPP-RA).
    TimeOptimal,
    /// The shortest rest-to-rest quintic meeting every row at every grid point.
    Quintic,
    /// The time-optimal profile averaged over the chain's longest natural period on its cables.
    Smooth,
    /// Minimum time with every cable's tension rate bounded (`chain_rate.rs`,
    /// [`plan_chain_rate_limited`]).
    RateLimited,
}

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

/// A limit active over `[s_from, s_to]` (m).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ChainBinding {
    pub limit: ChainLimit,
    pub s_from: f64,
    pub s_to: f64,
}

/// A chain's plan: the profile of the pose path's coordinate, what limits it, its verification.
#[derive(Debug, Clone, PartialEq)]
pub struct ChainPlan {
    pub path: PosePath,
    pub timing: ChainTiming,
    pub profile: Profile,
    pub duration_s: f64,
    pub binding: Vec<ChainBinding>,
    /// The time scale applied after the first verification (1 if it passed).
    pub time_scale: f64,
    pub verification: ChainVerification,
    /// The dense check of the tension rates (the rate-limited timing).
    pub rate_check: Option<BodyRateCheck>,
}

/// Why a chain cannot be planned.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum ChainPlanError {
    #[error("{0}")]
    NotAChain(String),
    #[error("grid_points = {0}: needs at least 3")]
    Grid(usize),
    #[error("s = {s_m:.4} m, the payload at ({x_m:.4}, {y_m:.4}) m: {reason}")]
    Pose {
        s_m: f64,
        x_m: f64,
        y_m: f64,
        reason: String,
    },
    #[error("s = {s_m:.4} m: {what}")]
    NoTiming { s_m: f64, what: String },
    #[error("the dense verification fails{}: worst violation {worst_n:.3e} N at t = {time_s:.4} s (s = {s_m:.4} m){}", if *.scaled { " after slowing down" } else { "" }, model.as_ref().map(|m| format!("; {m}")).unwrap_or_default())]
    Verification {
        worst_n: f64,
        time_s: f64,
        s_m: f64,
        scaled: bool,
        model: Option<String>,
    },
    #[error("drives: {drives} given for {cables} cables (one per cable, in cable order)")]
    Drives { drives: usize, cables: usize },
    #[error("the dense verification fails{}: motor {motor} needs {torque_nm:.4} N m, beyond its limit motor_torque_max_nm = {limit_nm} N m, at t = {time_s:.4} s (s = {s_m:.4} m)", if *.scaled { " after slowing down" } else { "" })]
    TorqueVerification {
        motor: usize,
        torque_nm: f64,
        limit_nm: f64,
        time_s: f64,
        s_m: f64,
        scaled: bool,
    },
    #[error("the rate-limited timing needs a tension rate bound > 0 N/s (limits.tension_rate_max_n_per_s, got {rate_n_per_s}) and at least 3 third-order grid points (planner.rate_grid_points, got {grid_points})")]
    RateSetting { rate_n_per_s: f64, grid_points: usize },
    #[error("the rate-limited timing needs its tension rate bound: plan it with plan_chain_rate_limited")]
    RateNeeded,
    #[error("the dense check of the tension rates fails: {rate_n_per_s:.4} N/s against the bound {limit_n_per_s} N/s at t = {time_s:.4} s")]
    RateVerification {
        rate_n_per_s: f64,
        limit_n_per_s: f64,
        time_s: f64,
    },
}

/// The motion at one time of a plan.
#[derive(Debug, Clone, PartialEq)]
pub struct ChainState {
    pub time_s: f64,
    /// The path coordinate and its rates.
    pub s_m: f64,
    pub sd: f64,
    pub sdd: f64,
    /// The joint angles, rates and accelerations.
    pub q: DVector<f64>,
    pub qd: DVector<f64>,
    pub qdd: DVector<f64>,
}

const SCALE_ROUNDS: usize = 6;
/// The tag of the acceleration row.
const TAG_ACCELERATION: u32 = u32::MAX;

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

/// The rows of one piece at its grid points (tightened by [`GRID_MARGIN`] of their ranges), with
/// the drives' torque rows if given, and the bound on `sd^2` each point needs (infinite without
/// drives: their viscous term's envelope holds below it).
struct Grid {
    s: Vec<f64>,
    rows: Vec<Vec<LinearConstraint>>,
    x_max: Vec<f64>,
    /// Whether the rows include the drives' torques.
    drives: bool,
}

/// Where a grid is taken: the piece, its start on the whole path (m), the tension bounds.
struct GridOf<'a> {
    piece: &'a PosePath,
    l0: f64,
    lo: f64,
    hi: f64,
}

fn grid(
    chain: &Chain,
    on: &GridOf,
    n: usize,
    drives: Option<&[Drive]>,
    speed_limit: Option<f64>,
) -> Result<Grid, ChainPlanError> {
    let GridOf { piece, l0, lo, hi } = *on;
    let x_speed = speed_limit.map_or(f64::INFINITY, |v| v * v);
    let mut proj = Projector::default();
    let s = grid_coordinates(piece.length(), n, &piece.breakpoints());
    let mut rows = Vec::with_capacity(s.len());
    let mut x_max = Vec::with_capacity(s.len());
    let mut near: Option<DVector<f64>> = None;
    for &sk in &s {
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
        let at_end = sk == s[0] || sk == s[s.len() - 1];
        if at_end && here.iter().any(|r| !(r.c >= r.lo && r.c <= r.hi)) {
            return Err(ChainPlanError::NoTiming {
                s_m: l0 + sk,
                what: format!(
                    "no tensions in [{lo}, {hi}] N hold the chain at rest here (the path must start and end where \
                     it can rest)"
                ),
            });
        }
        let mut here: Vec<LinearConstraint> = here
            .into_iter()
            .map(|r| {
                let margin = GRID_MARGIN * (r.hi - r.lo);
                LinearConstraint {
                    lo: r.lo + margin,
                    hi: r.hi - margin,
                    ..r
                }
            })
            .collect();
        let mut x_here = f64::INFINITY;
        if let Some(drives) = drives {
            let coeffs = chain_torque_coefficients(chain, drives, &jp, &form, lo, hi).ok_or_else(|| {
                pose_err("the cables' generalised forces do not span the chain's freedom here".into())
            })?;
            x_here = viscous_range(&mut proj, &here, &coeffs, drives, x_speed);
            here.extend(torque_rows(&coeffs, drives, x_here));
        }
        rows.push(here);
        x_max.push(x_here);
        near = Some(jp.q);
    }
    Ok(Grid {
        s,
        rows,
        x_max,
        drives: drives.is_some(),
    })
}

fn limit_of(chain: &Chain, tag: u32, upper: bool) -> ChainLimit {
    let (f, m) = (chain.freedom(), chain.cable_count());
    if tag == TAG_ACCELERATION {
        ChainLimit::Acceleration
    } else if tag >= TAG_TORQUE {
        ChainLimit::Torque {
            motor: (tag - TAG_TORQUE) as usize,
            upper,
        }
    } else if m == f {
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

fn push_run(runs: &mut Vec<ChainBinding>, limit: ChainLimit, a: f64, b: f64) {
    if let Some(r) = runs.iter_mut().rev().find(|r| r.limit == limit && r.s_to == a) {
        r.s_to = b;
    } else {
        runs.push(ChainBinding {
            limit,
            s_from: a,
            s_to: b,
        });
    }
}

type Timed = Result<(Profile, Vec<ChainBinding>), ChainPlanError>;

fn time_optimal(chain: &Chain, g: &Grid, limits: &BodyLimits, l0: f64) -> Timed {
    let x_max = limits.speed_limit.map_or(f64::INFINITY, |v| v * v);
    let mut p = Problem::with_capacity(g.s.len(), g.rows[0].len() + 1, Discretization::Interpolation);
    for (k, &sk) in g.s.iter().enumerate() {
        p.push_point(sk, x_max.min(g.x_max[k]));
        for r in &g.rows[k] {
            p.push_constraint(*r);
        }
        if let Some(acc) = limits.acceleration_limit {
            p.push_constraint(LinearConstraint::acceleration(acc, TAG_ACCELERATION));
        }
    }
    let at = |k: usize| l0 + g.s[k.min(g.s.len() - 1)];
    let sol = toppra::solve(&p, 0.0, 0.0).map_err(|e| match e {
        toppra::Infeasibility::Empty { index } => ChainPlanError::NoTiming {
            s_m: at(index),
            what: if g.drives {
                "no tensions within the bounds and motor torques within motor_torque_max_nm hold the chain here \
                 at any speed"
            } else {
                "no tensions within the bounds hold the chain here at any speed"
            }
            .into(),
        },
        toppra::Infeasibility::Unbounded { index } => ChainPlanError::NoTiming {
            s_m: at(index),
            what: "nothing bounds the path acceleration here (set an acceleration limit)".into(),
        },
        other => ChainPlanError::NoTiming {
            s_m: l0,
            what: format!("time-optimal timing failed: {other:?}"),
        },
    })?;
    for k in 0..sol.u.len() {
        if sol.x[k] + sol.x[k + 1] <= 0.0 {
            return Err(ChainPlanError::NoTiming {
                s_m: at(k),
                what: "the path cannot be traversed at a positive speed here".into(),
            });
        }
    }
    let ld: Vec<f64> = sol.x.iter().map(|x| x.max(0.0).sqrt()).collect();
    let mut runs = Vec::new();
    let mut buf = Vec::new();
    for k in 0..sol.u.len() {
        buf.clear();
        toppra::active_constraints(&p, &sol, k, 1e-7, &mut buf);
        buf.sort();
        buf.dedup();
        for &(tag, upper) in &buf {
            push_run(&mut runs, limit_of(chain, tag, upper), at(k), at(k + 1));
        }
        if sol.x[k].max(sol.x[k + 1]) >= x_max * (1.0 - 1e-9) {
            push_run(&mut runs, ChainLimit::Speed, at(k), at(k + 1));
        }
    }
    Ok((Profile::Table(TableProfile::from_speeds(g.s.clone(), ld)), runs))
}

/// The shortest rest-to-rest quintic `s = L sigma(t / tf)`: every row is
/// `c + mu (a L sigma'' + b L^2 sigma'^2)` with `mu = 1 / tf^2`, so the largest admissible `mu`
/// is in closed form.
fn quintic(chain: &Chain, g: &Grid, limits: &BodyLimits, l0: f64) -> Timed {
    let (q, decided) = shortest_quintic(&g.s, &g.rows, limits.speed_limit, limits.acceleration_limit)
        .map_err(|f| match f {
            QuinticFailure::AtRest { point } => ChainPlanError::NoTiming {
                s_m: l0 + g.s[point],
                what: "no tensions within the bounds hold the chain here at rest".into(),
            },
            QuinticFailure::Unbounded { point } => ChainPlanError::NoTiming {
                s_m: l0 + g.s[point],
                what:
                    "the quintic's duration is unbounded (nothing limits the motion) or zero: set a speed or \
                       acceleration limit"
                        .into(),
            },
        })?;
    let (limit, at) = match decided {
        QuinticDecider::Speed => (ChainLimit::Speed, 0.0),
        QuinticDecider::Acceleration => (ChainLimit::Acceleration, 0.0),
        QuinticDecider::Row { point, tag, upper } => (limit_of(chain, tag, upper), g.s[point]),
    };
    let binding = ChainBinding {
        limit,
        s_from: l0 + at,
        s_to: l0 + at,
    };
    Ok((Profile::Quintic(q), vec![binding]))
}

/// Time `path` for the robot's chain with `timing` and `limits`, its drives' torque limits
/// included, and verify it on `dense_factor x grid_points` samples per piece (at least 10 per
/// grid point).
pub fn plan_chain(
    robot: &Robot,
    path: &PosePath,
    timing: ChainTiming,
    limits: &BodyLimits,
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
    limits: &BodyLimits,
    dense_factor: usize,
    drives: Option<&[Drive]>,
) -> Result<ChainPlan, ChainPlanError> {
    if timing == ChainTiming::RateLimited {
        return Err(ChainPlanError::RateNeeded);
    }
    plan_pieces(robot, path, timing, limits, dense_factor, drives, None)
}

/// The rate-limited timing of `path` ([`ChainTiming::RateLimited`]) with the bound `rate`, the
/// torque limits of `drives` if given; verified as the other timings and by the dense check of
/// the tension rates (finite differences of the exact tensions), slowed down if that fails.
pub fn plan_chain_rate_limited(
    robot: &Robot,
    path: &PosePath,
    limits: &BodyLimits,
    dense_factor: usize,
    drives: Option<&[Drive]>,
    rate: &BodyRate,
) -> Result<ChainPlan, ChainPlanError> {
    if !(rate.rate_n_per_s.is_finite() && rate.rate_n_per_s > 0.0) || rate.grid_points < 3 {
        return Err(ChainPlanError::RateSetting {
            rate_n_per_s: rate.rate_n_per_s,
            grid_points: rate.grid_points,
        });
    }
    plan_pieces(
        robot,
        path,
        ChainTiming::RateLimited,
        limits,
        dense_factor,
        drives,
        Some(rate),
    )
}

fn plan_pieces(
    robot: &Robot,
    path: &PosePath,
    timing: ChainTiming,
    limits: &BodyLimits,
    dense_factor: usize,
    drives: Option<&[Drive]>,
    rate: Option<&BodyRate>,
) -> Result<ChainPlan, ChainPlanError> {
    let chain = chain_of(robot)?;
    if drives.is_some_and(|d| d.len() != chain.cable_count()) {
        return Err(ChainPlanError::Drives {
            drives: drives.map_or(0, <[Drive]>::len),
            cables: chain.cable_count(),
        });
    }
    if limits.grid_points < 3 {
        return Err(ChainPlanError::Grid(limits.grid_points));
    }
    let (lo, hi) = (robot.params.limits.min_n(), robot.params.limits.max_n());
    let pieces = path.pieces();
    let mut timed: Vec<Piece> = Vec::with_capacity(pieces.len());
    let mut binding = Vec::new();
    let (mut start_s, mut l0) = (0.0, 0.0);
    for piece in &pieces {
        let on = GridOf { piece, l0, lo, hi };
        let (profile, runs) = match timing {
            ChainTiming::RateLimited => {
                let r = rate.ok_or(ChainPlanError::RateNeeded)?;
                let p = rate_limited_chain_piece(&chain, piece, (lo, hi), limits, drives, r)
                    .map_err(|(s, what)| ChainPlanError::NoTiming { s_m: l0 + s, what })?;
                let whole = ChainBinding {
                    limit: ChainLimit::TensionRate,
                    s_from: l0,
                    s_to: l0 + piece.length(),
                };
                (p, vec![whole])
            }
            _ => {
                let g = grid(&chain, &on, limits.grid_points, drives, limits.speed_limit)?;
                match timing {
                    ChainTiming::Quintic => quintic(&chain, &g, limits, l0)?,
                    ChainTiming::Smooth => match time_optimal(&chain, &g, limits, l0)? {
                        (Profile::Table(t), runs) => (
                            Profile::Smooth(smooth_piece(&chain, &robot.params.cables, piece, t)),
                            runs,
                        ),
                        other => other,
                    },
                    _ => time_optimal(&chain, &g, limits, l0)?,
                }
            }
        };
        binding.extend(runs);
        let d = profile.duration();
        timed.push(Piece { start_s, l0, profile });
        start_s += d;
        l0 += piece.length();
    }
    let raw = if timed.len() == 1 {
        timed.pop().map(|p| p.profile).expect("one piece")
    } else {
        Profile::Segments(SegmentedProfile { pieces: timed })
    };
    let samples = dense_factor.max(10) * limits.grid_points * pieces.len();
    let (raw, mut time_scale) = match rate {
        Some(r) => slow_to_rate(raw, r.rate_n_per_s, |p| {
            check_chain_rate(&chain, path, p, samples, r.rate_n_per_s, (lo, hi))
        }),
        None => (raw, 1.0),
    };
    let rate_scale = time_scale;
    // the smooth timing's tensions are continuous: its samples aim inside by a margin so that
    // the tensions between them stay within the bounds
    let margin = if timing == ChainTiming::Smooth {
        SMOOTH_MARGIN * (hi - lo)
    } else {
        0.0
    };
    let mut profile = raw.clone();
    let aim = |p: &Profile| {
        verify_chain(
            &chain,
            (lo + margin, hi - margin),
            path,
            p,
            samples,
            limits.speed_limit,
            drives,
        )
    };
    let mut verification = aim(&profile);
    for _ in 0..SCALE_ROUNDS {
        if verification.ok {
            break;
        }
        let Some(lambda) = verification.min_time_scale.filter(|l| l.is_finite()) else {
            break;
        };
        time_scale *= lambda.max(1.0) * (1.0 + 1e-6);
        profile = raw.time_scaled(time_scale / rate_scale);
        verification = aim(&profile);
    }
    if margin > 0.0 {
        verification = verify_chain(
            &chain,
            (lo, hi),
            path,
            &profile,
            samples,
            limits.speed_limit,
            drives,
        );
    }
    if let (false, Some(w)) = (verification.ok, verification.torque_worst) {
        if verification.worst_violation_n <= VIOLATION_TOLERANCE * (hi - lo).max(1.0)
            && verification.model_error.is_none()
        {
            return Err(ChainPlanError::TorqueVerification {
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
        return Err(ChainPlanError::Verification {
            worst_n: verification.worst_violation_n,
            time_s: verification.time_of_worst_s,
            s_m: verification.s_of_worst_m,
            scaled: time_scale != 1.0,
            model: verification.model_error.clone(),
        });
    }
    let rate_check = match rate {
        Some(r) => match check_chain_rate(&chain, path, &profile, samples, r.rate_n_per_s, (lo, hi)) {
            Some(c) if c.ok => Some(c),
            other => {
                return Err(ChainPlanError::RateVerification {
                    rate_n_per_s: other.as_ref().map_or(f64::NAN, BodyRateCheck::worst),
                    limit_n_per_s: r.rate_n_per_s,
                    time_s: other.as_ref().map_or(f64::NAN, |c| c.time_of_max_s),
                })
            }
        },
        None => None,
    };
    Ok(ChainPlan {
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

/// The motion of `profile` on `path` at time `t` ([`ChainPlan::state_at`]).
pub(crate) fn state_at(
    chain: &Chain,
    path: &PosePath,
    profile: &Profile,
    t: f64,
    cursor: &mut Cursor,
    near: Option<&DVector<f64>>,
) -> Result<ChainState, String> {
    let e = profile.eval_piece_with(t, cursor);
    let p = path.at_piece(e.piece, e.local_l, e.l);
    let jp = joint_point(chain, &p, near)?;
    let qd = &jp.dq * e.ld;
    let qdd = &jp.dq * e.ldd + &jp.ddq * (e.ld * e.ld);
    Ok(ChainState {
        time_s: t,
        s_m: e.l,
        sd: e.ld,
        sdd: e.ldd,
        q: jp.q,
        qd,
        qdd,
    })
}

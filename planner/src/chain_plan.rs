//! Timed, verified plans of a payload on a passive chain along a pose path: the joint path and
//! its tension rows at the grid points (`chain_rows.rs`), time-optimal (TOPP-RA on the rows), the
//! time-optimal profile smoothed over the chain's natural period on its cables
//! (`chain_smooth.rs`) or the shortest rest-to-rest quintic meeting the rows, each piece of a
//! polyline rest to rest, then
//! the dense verification of `chain_verify.rs` at times that are not the grid's. A timing whose
//! samples break a bound is slowed down by the closed-form time scale that makes them pass and
//! verified again (a few rounds); a plan that still fails is refused.

use crate::body_plan::BodyLimits;
use crate::chain_rows::{facet_cables, joint_point, path_form, tension_rows, unplannable, JointPoint};
use crate::chain_smooth::{smooth_piece, SMOOTH_MARGIN};
use crate::chain_verify::{verify_chain, ChainVerification};
use crate::constraints::grid_coordinates;
use crate::optimal::GRID_MARGIN;
use crate::pose_path::PosePath;
use crate::profile::{Cursor, Piece, Profile, SegmentedProfile, TableProfile};
use crate::quintic_rows::{shortest_quintic, QuinticDecider, QuinticFailure};
use crate::toppra::{self, Discretization, LinearConstraint, Problem};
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

/// The rows of one piece at its grid points (tightened by [`GRID_MARGIN`] of their ranges).
struct Grid {
    s: Vec<f64>,
    rows: Vec<Vec<LinearConstraint>>,
}

fn grid(
    chain: &Chain,
    piece: &PosePath,
    n: usize,
    lo: f64,
    hi: f64,
    l0: f64,
) -> Result<Grid, ChainPlanError> {
    let s = grid_coordinates(piece.length(), n, &piece.breakpoints());
    let mut rows = Vec::with_capacity(s.len());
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
        rows.push(
            here.into_iter()
                .map(|r| {
                    let margin = GRID_MARGIN * (r.hi - r.lo);
                    LinearConstraint {
                        lo: r.lo + margin,
                        hi: r.hi - margin,
                        ..r
                    }
                })
                .collect(),
        );
        near = Some(jp.q);
    }
    Ok(Grid { s, rows })
}

fn limit_of(chain: &Chain, tag: u32, upper: bool) -> ChainLimit {
    let (f, m) = (chain.freedom(), chain.cable_count());
    if tag == TAG_ACCELERATION {
        ChainLimit::Acceleration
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
        p.push_point(sk, x_max);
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
            what: "no tensions within the bounds hold the chain here at any speed".into(),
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

/// Time `path` for the robot's chain with `timing` and `limits` and verify it on
/// `dense_factor x grid_points` samples per piece (at least 10 per grid point).
pub fn plan_chain(
    robot: &Robot,
    path: &PosePath,
    timing: ChainTiming,
    limits: &BodyLimits,
    dense_factor: usize,
) -> Result<ChainPlan, ChainPlanError> {
    let chain = chain_of(robot)?;
    if limits.grid_points < 3 {
        return Err(ChainPlanError::Grid(limits.grid_points));
    }
    let (lo, hi) = (robot.params.limits.min_n(), robot.params.limits.max_n());
    let pieces = path.pieces();
    let mut timed: Vec<Piece> = Vec::with_capacity(pieces.len());
    let mut binding = Vec::new();
    let (mut start_s, mut l0) = (0.0, 0.0);
    for piece in &pieces {
        let g = grid(&chain, piece, limits.grid_points, lo, hi, l0)?;
        let (profile, runs) = match timing {
            ChainTiming::TimeOptimal => time_optimal(&chain, &g, limits, l0)?,
            ChainTiming::Quintic => quintic(&chain, &g, limits, l0)?,
            ChainTiming::Smooth => match time_optimal(&chain, &g, limits, l0)? {
                (Profile::Table(t), runs) => (
                    Profile::Smooth(smooth_piece(&chain, &robot.params.cables, piece, t)),
                    runs,
                ),
                other => other,
            },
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
    // the smooth timing's tensions are continuous: its samples aim inside by a margin so that
    // the tensions between them stay within the bounds
    let margin = if timing == ChainTiming::Smooth {
        SMOOTH_MARGIN * (hi - lo)
    } else {
        0.0
    };
    let mut profile = raw.clone();
    let mut time_scale = 1.0;
    let aim = |p: &Profile| {
        verify_chain(
            &chain,
            lo + margin,
            hi - margin,
            path,
            p,
            samples,
            limits.speed_limit,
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
        profile = raw.time_scaled(time_scale);
        verification = aim(&profile);
    }
    if margin > 0.0 {
        verification = verify_chain(&chain, lo, hi, path, &profile, samples, limits.speed_limit);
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
    Ok(ChainPlan {
        path: path.clone(),
        timing,
        duration_s: profile.duration(),
        profile,
        binding,
        time_scale,
        verification,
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

//! The motion of a chain along a timed pose path: at a time of the profile, the path coordinate
//! and its rates and the joint angles, rates and accelerations by the chain's inverse kinematics
//! (`qd = q' sd`, `qdd = q' sdd + q'' sd^2`, [`crate::chain_rows::joint_point`]).

use crate::chain_rows::joint_point;
use crate::pose_path::PosePath;
use crate::profile::{Cursor, Profile};
use nalgebra::DVector;
use taut_robot::chain::Chain;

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

/// The motion of `profile` on `path` at time `t` (`near`: the joint angles of a nearby time, to
/// which each angle is unwrapped; `cursor` speeds up evaluations at increasing times).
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

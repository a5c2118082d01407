//! Dense verification of a chain's timed pose path: at evenly spaced time samples (not the
//! planner's grid) the joint motion `(q, qd, qdd)` from the inverse kinematics, the path and the
//! profile, the generalised force from the equations of motion
//! (`M(q) qdd + h(q, qd) + g(q)`, [`Chain::generalised_force`], not the planner's rows), and the
//! tensions that give it: `W^-1 Q` when the cables equal the freedom (unique), else the exact
//! distribution within the bounds ([`Chain::tensions_for`]). Where no tensions within the bounds
//! exist the violation is the smallest widening `delta` of the bounds, `[lo - delta, hi + delta]`,
//! for which they do (by bisection), so every failure is measured in newtons.
//!
//! Besides pass/fail it gives the smallest time scale `lambda >= 1` at which the same samples
//! would pass, in closed form from the rows: slowing down by `lambda` turns
//! `a sdd + b sd^2 + c` into `c + (a sdd + b sd^2) / lambda^2`.
//!
//! The sample loop is every payload's ([`crate::pose_verification`]). With the drives it checks
//! every motor torque `u_i = r_i T_i - J_i ldd_i / r_i - cv_i ld_i /
//! r_i` of those tensions against `motor_torque_max_nm`, the cable lengths' time derivatives
//! from the timed joint motion by the chain's kinematics ([`crate::chain_drives`], not the
//! rows); where one is exceeded the time scale that brings it back is found by bisection on the
//! slowed-down motion `(q, qd / lambda, qdd / lambda^2)` (the viscous term makes it no closed
//! form).

use crate::actuation::Drive;
use crate::chain_drives::chain_drive_torques;
use crate::chain_rows::{joint_point, path_form, tension_rows};
use crate::chain_state::{state_at, ChainState};
use crate::pose_path::PosePath;
use crate::pose_verification::{
    largest_passing_rate, verify_samples, within_limits, PoseVerification, Sample, SampledPayload,
};
use crate::profile::{Cursor, Profile};
use crate::widening::smallest_widening;
use nalgebra::DVector;
use taut_robot::chain::{Chain, ChainError};

/// What the dense verification of a chain's plan found.
pub type ChainVerification = PoseVerification;

/// Violations up to this fraction of the bound range count as round-off (the body's).
pub use crate::pose_verification::VIOLATION_TOLERANCE;

/// The tensions for the generalised force `force` at `q` and by how much they break `[lo, hi]`.
pub fn tensions_and_violation(
    chain: &Chain,
    q: &DVector<f64>,
    force: &DVector<f64>,
    lo: f64,
    hi: f64,
) -> Result<(DVector<f64>, f64), ChainError> {
    if chain.cable_count() == chain.freedom() {
        let t = chain.tensions_for(q, force, lo, hi)?;
        let v = t.iter().map(|&ti| (lo - ti).max(ti - hi)).fold(0.0, f64::max);
        return Ok((t, v));
    }
    match chain.tensions_for(q, force, lo, hi) {
        Ok(t) => Ok((t, 0.0)),
        Err(ChainError::Infeasible { .. }) => {
            smallest_widening(lo, hi, |a, b| chain.tensions_for(q, force, a, b).ok()).ok_or(
                ChainError::Infeasible {
                    q: q.iter().copied().collect(),
                    force: force.iter().copied().collect(),
                    min_n: lo,
                    max_n: hi,
                },
            )
        }
        Err(e) => Err(e),
    }
}

/// The largest `mu in (0, 1]` (`mu = 1 / lambda^2`) at which the motion `(q, qd sqrt(mu),
/// qdd mu)` keeps every motor torque within its limit (the tensions of `[lo, hi]`), `None` if
/// even at rest it does not.
fn torque_rate(
    chain: &Chain,
    drives: &[Drive],
    (q, qd, qdd): (&DVector<f64>, &DVector<f64>, &DVector<f64>),
    lo: f64,
    hi: f64,
) -> Option<f64> {
    largest_passing_rate(|mu: f64| {
        let (qd, qdd) = (qd * mu.sqrt(), qdd * mu);
        let force = chain.generalised_force(q, &qd, &qdd);
        match tensions_and_violation(chain, q, &force, lo, hi) {
            Ok((t, _)) => within_limits(
                &chain_drive_torques(chain, drives, (q, &qd, &qdd), t.as_slice()),
                drives,
            ),
            Err(_) => false,
        }
    })
}

/// A chain's timed pose path, with the tension bounds `[lo, hi]`.
struct ChainSamples<'a> {
    chain: &'a Chain,
    path: &'a PosePath,
    profile: &'a Profile,
    cursor: Cursor,
    /// The joint angles of the last sample, to which the next one's are unwrapped.
    near: Option<DVector<f64>>,
    lo: f64,
    hi: f64,
}

impl SampledPayload for ChainSamples<'_> {
    type Motion = ChainState;
    fn cable_count(&self) -> usize {
        self.chain.cable_count()
    }
    fn sample(&mut self, t: f64) -> Result<Sample<ChainState>, String> {
        let st = state_at(
            self.chain,
            self.path,
            self.profile,
            t,
            &mut self.cursor,
            self.near.as_ref(),
        )
        .map_err(|e| format!("t = {t:.4} s: {e}"))?;
        self.near = Some(st.q.clone());
        Ok(Sample {
            s_m: st.s_m,
            sd: st.sd,
            sdd: st.sdd,
            motion: st,
        })
    }
    fn tensions(&self, st: &ChainState, lo: f64, hi: f64) -> Result<(DVector<f64>, f64), String> {
        let force = self.chain.generalised_force(&st.q, &st.qd, &st.qdd);
        tensions_and_violation(self.chain, &st.q, &force, lo, hi).map_err(|e| e.to_string())
    }
    fn torques(&self, drives: &[Drive], st: &ChainState, tensions: &[f64]) -> Vec<f64> {
        chain_drive_torques(self.chain, drives, (&st.q, &st.qd, &st.qdd), tensions)
    }
    fn torque_rate(&self, drives: &[Drive], st: &ChainState) -> Option<f64> {
        torque_rate(self.chain, drives, (&st.q, &st.qd, &st.qdd), self.lo, self.hi)
    }
    fn rows(&self, t: f64, at: &Sample<ChainState>) -> Option<Vec<[f64; 4]>> {
        let e = self.profile.eval_piece_with(t, &mut Cursor::default());
        let p = self.path.at_piece(e.piece, e.local_l, e.l);
        let (chain, q) = (self.chain, &at.motion.q);
        let rows = joint_point(chain, &p, Some(q))
            .and_then(|jp| tension_rows(chain, &jp.q, &path_form(chain, &jp), self.lo, self.hi))
            .ok()?;
        Some(
            rows.into_iter()
                .map(|r| [r.c, r.a * at.sdd + r.b * at.sd * at.sd, r.lo, r.hi])
                .collect(),
        )
    }
}

/// Verify `profile` on `path` at `samples` evenly spaced times (both ends included) against the
/// tension bounds `[lo, hi]`, the torque limits of `drives` if given (the torques of those
/// tensions), and `|sd| <= speed_limit` if given.
pub fn verify_chain(
    chain: &Chain,
    (lo, hi): (f64, f64),
    path: &PosePath,
    profile: &Profile,
    samples: usize,
    speed_limit: Option<f64>,
    drives: Option<&[Drive]>,
) -> ChainVerification {
    let mut samples_of = ChainSamples {
        chain,
        path,
        profile,
        cursor: Cursor::default(),
        near: None,
        lo,
        hi,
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

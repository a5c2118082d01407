//! The tension-rate-limited timing of a payload on a passive chain: minimum time with every
//! cable's tension rate bounded, `|dT_i/dt| <= R`, on the rows every payload shares of the
//! third-order solver ([`crate::tension_rate`], [`crate::topp3`]), and its dense check.
//!
//! Along the joint path the chain's generalised force is `Q = a sdd + b sd^2 + c` and its
//! tensions of the distribution nearest the middle of the bounds `T = P Q + t0` (`W^-1 Q`,
//! unique, when the cables equal the freedom; [`crate::chain_drives`]): `T_i = m_i B + n_i A +
//! g_i` in `(A, B) = (sd^2, sdd)`, the form the shared rows take. Its second-order rows are each
//! cable's tension within the bounds (tightened by the point payload's margin), the rate rows
//! `sqrt(A) (n_i' A + (m_i' + 2 n_i) B + m_i C + g_i')` within `+-R` (`C = sddd / sd`, the
//! derivatives along `s` by central differences), the drives' torque rows as in the other
//! timings. With more cables than the freedom this is a subset of the feasible set (the facets
//! let a cable rest at a bound; these rows do not).
//!
//! The dense check ([`check_chain_rate`]): the exact tensions of the equations of motion
//! (`M(q) qdd + h + g = W T` of the timed joint motion) at evenly spaced times, their
//! differences over the spacing against `R (1 + RATE_TOLERANCE)`.

use crate::actuation::{Drive, TorqueCoefficients};
use crate::chain_drives::{chain_tension_coefficients, chain_torque_coefficients};
use crate::chain_rows::{joint_point, path_form, JointPoint};
use crate::chain_smooth::chain_natural_period;
use crate::chain_state::state_at;
use crate::chain_verify::tensions_and_violation;
use crate::pose_limits::{PoseLimits, PoseRate};
use crate::pose_path::PosePath;
use crate::profile::{Cursor, Profile};
use crate::row_timing::TimingFailure;
use crate::tension_rate::{check_rate, rate_limited_rows, AffineTensionPath, PoseRateCheck};
use crate::topp3::RateOptions;
use nalgebra::DVector;
use taut_robot::chain::{Chain, JointPathForm};
use taut_robot::params::CableParams;

/// A chain on one piece of a pose path, with the tension bounds.
struct ChainOnPath<'a> {
    chain: &'a Chain,
    path: &'a PosePath,
    lo: f64,
    hi: f64,
}

impl ChainOnPath<'_> {
    fn point(&self, s: f64) -> Result<(JointPoint, JointPathForm), TimingFailure> {
        let jp = joint_point(self.chain, &self.path.at(s), None).map_err(|e| (s, e))?;
        let form = path_form(self.chain, &jp);
        Ok((jp, form))
    }
}

impl AffineTensionPath for ChainOnPath<'_> {
    fn what(&self) -> &'static str {
        "chain"
    }
    fn bounds(&self) -> (f64, f64) {
        (self.lo, self.hi)
    }
    fn cable_count(&self) -> usize {
        self.chain.cable_count()
    }
    fn coefficients(&self, s: f64) -> Result<[DVector<f64>; 3], TimingFailure> {
        let (jp, form) = self.point(s)?;
        let c = chain_tension_coefficients(self.chain, &jp, &form, self.lo, self.hi).ok_or_else(|| {
            (
                s,
                "the cables' generalised forces do not span the chain's freedom here".to_string(),
            )
        })?;
        Ok([c.a, c.b, c.d])
    }
    fn torque_coefficients(
        &self,
        s: f64,
        drives: &[Drive],
    ) -> Result<Vec<TorqueCoefficients>, TimingFailure> {
        let (jp, form) = self.point(s)?;
        chain_torque_coefficients(self.chain, drives, &jp, &form, self.lo, self.hi).ok_or_else(|| {
            (
                s,
                "the cables' generalised forces do not span the chain's freedom here".to_string(),
            )
        })
    }
}

/// The rate-limited rest-to-rest profile of one piece with the bound `rate` and the tension
/// bounds `(lo, hi)`.
pub(crate) fn rate_limited_chain_piece(
    chain: &Chain,
    piece: &PosePath,
    (lo, hi): (f64, f64),
    limits: &PoseLimits,
    drives: Option<&[Drive]>,
    rate: &PoseRate,
) -> Result<Profile, TimingFailure> {
    let opts = RateOptions {
        grid_points: rate.grid_points,
        ..Default::default()
    };
    let model = ChainOnPath {
        chain,
        path: piece,
        lo,
        hi,
    };
    rate_limited_rows(&model, piece, limits, drives, rate.rate_n_per_s, &opts)
}

/// The exact tensions of the timed joint motion of `profile` on `path` at `samples` evenly
/// spaced times (unique when the cables equal the freedom, else the exact distribution within
/// `[lo, hi]`), their differences over the spacing against `rate_n_per_s`. `None` where the
/// model is undefined (out of reach, singular) or no tensions exist.
pub fn check_chain_rate(
    chain: &Chain,
    path: &PosePath,
    profile: &Profile,
    samples: usize,
    rate_n_per_s: f64,
    (lo, hi): (f64, f64),
) -> Option<PoseRateCheck> {
    let mut cursor = Cursor::default();
    let mut near: Option<DVector<f64>> = None;
    check_rate(profile, samples, rate_n_per_s, chain.cable_count(), |t| {
        let st = state_at(chain, path, profile, t, &mut cursor, near.as_ref()).ok()?;
        let force = chain.generalised_force(&st.q, &st.qd, &st.qdd);
        let (tn, _) = tensions_and_violation(chain, &st.q, &force, lo, hi).ok()?;
        near = Some(st.q);
        Some(tn)
    })
}

/// `R = "auto"` for a chain: the full tension span `hi - lo` once per longest natural period of
/// the chain on its elastic cables along `path` ([`chain_natural_period`]), N/s, as for a point
/// payload and a body.
pub fn chain_auto_rate(
    chain: &Chain,
    cables: &[CableParams],
    path: &PosePath,
    (lo, hi): (f64, f64),
) -> Option<f64> {
    chain_natural_period(chain, cables, path).map(|t| (hi - lo) / t)
}

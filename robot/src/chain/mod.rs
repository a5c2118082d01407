//! A passive serial chain of 1 to 3 revolute links carrying the payload on `m` cables
//! (docs/model.md section "Passive chains"): the data ([`params`]), which combinations the cables
//! determine ([`determinacy`]), forward and inverse kinematics and the joint encoders
//! ([`kinematics`]) and the dynamics `M(q) qdd + h(q, qd) + g(q) = W(q) T`, `W = -J_c^T`
//! ([`dynamics`]), split by the payload's mass and inertia for identification ([`regressor`]). No
//! physics engine.
//!
//! The generalised coordinates are absolute angles from +X (Y up): `q_k` the angle of link `k`,
//! and, for a body pivoting at the chain's end, one more: the body's orientation. Every point of
//! the mechanism is then `p = O + sum_j R(q_j) v_j` with vectors `v_j` fixed in the frame of
//! coordinate `j` (zero for the coordinates the point does not hang on), so its Jacobian column
//! `j` is `perp(R(q_j) v_j)` and `Jd qd = -sum_j R(q_j) v_j qd_j^2`.

mod cable_rates;
pub mod determinacy;
pub mod dynamics;
pub mod kinematics;
pub mod params;
pub mod regressor;
pub mod workspace;

pub use determinacy::Determinacy;
pub use dynamics::JointPathForm;
pub use kinematics::ChainPose;
pub use params::{ChainBody, ChainParams, ChainPayload, LinkParams, MAX_LINKS};
pub use regressor::PayloadRegressor;
pub use workspace::{chain_orientation_map, chain_sew_map, ChainRest, ChainSewMap, RestOrientation};

use crate::field::FieldError;
use crate::plane::perp;
use nalgebra::{DMatrix, DVector, Vector2};
use thiserror::Error;

/// A chain the model cannot build, or a pose or motion it cannot handle.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum ChainError {
    /// Values that break a physical constraint, each on its own line.
    #[error("{} mistakes in the chain:{}", .0.len(), .0.iter().map(|f| format!("\n  {f}")).collect::<String>())]
    Fields(Vec<FieldError>),
    /// The cables cannot determine the chain's motion.
    #[error("the cables cannot determine the chain's motion: {freedom} degrees of freedom, {cables} cables, the map from tensions to generalised forces has rank {rank} at q = {q:?} rad: {reason}")]
    Undetermined {
        freedom: usize,
        cables: usize,
        rank: usize,
        q: Vec<f64>,
        reason: String,
    },
    /// A payload position the chain cannot reach.
    #[error("point ({x:.4}, {y:.4}) m is out of the chain's reach: {reason}", x = point.x, y = point.y)]
    Unreachable { point: Vector2<f64>, reason: String },
    /// A pose given with the wrong coordinates for this chain.
    #[error("{0}")]
    Pose(String),
    /// A configuration where a map the computation needs is singular.
    #[error("q = {q:?} rad: {what} is singular (smallest singular value {sigma_min:.2e})")]
    Singular {
        q: Vec<f64>,
        what: &'static str,
        sigma_min: f64,
    },
    /// No tensions within the bounds give the generalised force.
    #[error("q = {q:?} rad: no tensions in [{min_n}, {max_n}] N give the generalised force {force:?}")]
    Infeasible {
        q: Vec<f64>,
        force: Vec<f64>,
        min_n: f64,
        max_n: f64,
    },
    /// Encoder readings that the chain cannot use.
    #[error("joint encoders: {0}")]
    Encoder(String),
}

/// A point of the mechanism: `O + sum_j R(q_j) v_j`.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct Anchor(pub Vec<Vector2<f64>>);

/// A mass of the mechanism: a link, or the payload.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct MassTerm {
    pub mass_kg: f64,
    pub inertia_kgm2: f64,
    /// The coordinate whose rate is this mass's angular velocity (none for a point).
    pub angle: Option<usize>,
    pub com: Anchor,
}

/// A validated chain with the robot's gravity and cable exits.
#[derive(Debug, Clone, PartialEq)]
pub struct Chain {
    pub params: ChainParams,
    /// Gravity, m/s^2.
    pub gravity: Vector2<f64>,
    /// Cable exit points `a_i`, m.
    pub exits: Vec<Vector2<f64>>,
    pub(crate) masses: Vec<MassTerm>,
    /// The joints from the base (index 0) to the chain's end (index `n`).
    pub(crate) joints: Vec<Anchor>,
    /// Each cable's attachment.
    pub(crate) attachments: Vec<Anchor>,
}

#[inline]
pub(crate) fn rot(angle: f64, v: Vector2<f64>) -> Vector2<f64> {
    let (s, c) = angle.sin_cos();
    Vector2::new(c * v.x - s * v.y, s * v.x + c * v.y)
}

impl Chain {
    /// Validate the parameters for `exits.len()` cables, build the chain and check that its cables
    /// determine its motion ([`Chain::determinacy`] at [`Chain::reference_configuration`], and
    /// where the rank is lost there, at two other configurations: refused when it is lost at all
    /// three, with the reference configuration's rank).
    pub fn new(
        params: ChainParams,
        gravity: Vector2<f64>,
        exits: Vec<Vector2<f64>>,
    ) -> Result<Chain, ChainError> {
        let mut problems = params.problems(exits.len());
        if exits.is_empty() {
            problems.push(FieldError::new(
                "cables",
                "0 cables",
                "a chain needs at least 1 cable",
            ));
        }
        for (i, a) in exits.iter().enumerate() {
            if !(a.x.is_finite() && a.y.is_finite()) {
                problems.push(FieldError::new(
                    format!("cables[{i}].exit_point_m"),
                    format!("[{}, {}]", a.x, a.y),
                    "must be two finite numbers [x, y]",
                ));
            }
        }
        if !(gravity.x.is_finite() && gravity.y.is_finite()) {
            problems.push(FieldError::new(
                "gravity_mps2",
                format!("[{}, {}]", gravity.x, gravity.y),
                "must be finite",
            ));
        }
        if !problems.is_empty() {
            return Err(ChainError::Fields(problems));
        }
        let n = params.links.len();
        let f = n + usize::from(matches!(params.payload, ChainPayload::PivotBody(_)));
        let along = |k: usize| Vector2::new(params.links[k].length_m, 0.0);
        // the joints: joint k hangs on links 0..k
        let joints: Vec<Anchor> = (0..=n)
            .map(|k| {
                Anchor(
                    (0..f)
                        .map(|j| if j < k { along(j) } else { Vector2::zeros() })
                        .collect(),
                )
            })
            .collect();
        let mut masses: Vec<MassTerm> = params
            .links
            .iter()
            .enumerate()
            .map(|(k, l)| {
                let mut v = joints[k].0.clone();
                v[k] = Vector2::from(l.com_m);
                MassTerm {
                    mass_kg: l.mass_kg,
                    inertia_kgm2: l.inertia_kgm2,
                    angle: Some(k),
                    com: Anchor(v),
                }
            })
            .collect();
        // a point of the payload body, `b` in the body frame
        let body_point = |b: [f64; 2]| -> Anchor {
            let mut v = joints[n].0.clone();
            match &params.payload {
                ChainPayload::PivotBody(_) => v[n] = Vector2::from(b),
                ChainPayload::Welded { angle_rad, .. } => v[n - 1] += rot(*angle_rad, Vector2::from(b)),
                ChainPayload::PivotPoint { .. } => {}
            }
            Anchor(v)
        };
        let attachments = match &params.payload {
            ChainPayload::PivotPoint { mass_kg } => {
                masses.push(MassTerm {
                    mass_kg: *mass_kg,
                    inertia_kgm2: 0.0,
                    angle: None,
                    com: joints[n].clone(),
                });
                vec![joints[n].clone(); exits.len()]
            }
            ChainPayload::PivotBody(body) | ChainPayload::Welded { body, .. } => {
                masses.push(MassTerm {
                    mass_kg: body.mass_kg,
                    inertia_kgm2: body.inertia_kgm2,
                    angle: Some(if f > n { n } else { n - 1 }),
                    com: body_point(body.com_m),
                });
                body.attachments_m.iter().map(|&b| body_point(b)).collect()
            }
        };
        let chain = Chain {
            params,
            gravity,
            exits,
            masses,
            joints,
            attachments,
        };
        // a rank lost at the reference configuration by a coincidence of the geometry is not
        // a refusal: the chain is refused when two other configurations lose it too
        let first = chain.determinacy(&chain.reference_configuration());
        if first.is_err() {
            let f = chain.freedom();
            let others = [[0.7, -2.1, 2.6, -0.4], [2.3, 1.1, -1.9, 2.8]];
            if !others
                .iter()
                .any(|q| chain.determinacy(&DVector::from_column_slice(&q[..f])).is_ok())
            {
                first?;
            }
        }
        Ok(chain)
    }

    /// The number of links `n`.
    pub fn link_count(&self) -> usize {
        self.params.links.len()
    }

    /// The number of cables `m`.
    pub fn cable_count(&self) -> usize {
        self.exits.len()
    }

    /// The degrees of freedom: the `n` joint angles, plus the orientation of a pivoted body.
    pub fn freedom(&self) -> usize {
        self.joints[0].0.len()
    }

    /// The base joint O, m.
    pub fn base_joint(&self) -> Vector2<f64> {
        Vector2::from(self.params.base_joint_m)
    }

    /// A configuration with no special geometry (the links at -69, -29, +17 degrees, a pivoted
    /// body at +57 degrees), where the chain is checked on construction.
    pub fn reference_configuration(&self) -> DVector<f64> {
        DVector::from_iterator(
            self.freedom(),
            [-1.2, -0.5, 0.3, 1.0].into_iter().take(self.freedom()),
        )
    }

    pub(crate) fn at(&self, q: &DVector<f64>, a: &Anchor) -> Vector2<f64> {
        a.0.iter()
            .enumerate()
            .fold(self.base_joint(), |p, (j, v)| p + rot(q[j], *v))
    }

    /// The Jacobian (2 x f) of the point `a`.
    pub(crate) fn anchor_jacobian(&self, q: &DVector<f64>, a: &Anchor) -> DMatrix<f64> {
        let mut out = DMatrix::zeros(2, self.freedom());
        for (j, v) in a.0.iter().enumerate() {
            let c = perp(rot(q[j], *v));
            out[(0, j)] = c.x;
            out[(1, j)] = c.y;
        }
        out
    }

    /// `Jd qd` of the point `a`: `-sum_j R(q_j) v_j qd_j^2`.
    pub(crate) fn anchor_jd_qd(&self, q: &DVector<f64>, qd: &DVector<f64>, a: &Anchor) -> Vector2<f64> {
        a.0.iter()
            .enumerate()
            .fold(Vector2::zeros(), |s, (j, v)| s - rot(q[j], *v) * (qd[j] * qd[j]))
    }

    pub(crate) fn q_vec(q: &DVector<f64>) -> Vec<f64> {
        q.iter().copied().collect()
    }
}

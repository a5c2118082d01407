//! A rigid-body payload on `m` cables (docs/model.md section "Rigid-body payloads"): its
//! kinematics, statics and dynamics. No physics engine.
//!
//! The pose is `q = (x, y, phi)`: the body frame's origin `x` in the world and its orientation.
//! Cable `i` runs from its attachment `b_i` (body frame) to its exit `a_i`:
//!
//! `l_i = a_i - (x + R(phi) b_i)`,  `u_i = l_i / |l_i|`,  `r_i = R(phi) b_i`.
//!
//! Tensions `T` give the body the generalised force `W(q) T` with the structure matrix
//! `W = [w_1 .. w_m]`, `w_i = (u_i, r_i x u_i)`: the force and its moment about the body origin
//! (N, N m). By virtual work `W = -(dl/dq)^T` (`dl/dq` the derivative of the cable lengths
//! `|l_i|`). The motion obeys
//!
//! `W(q) T = M(q) qdd + h(q, qd) - g(q)`
//!
//! with `c = R(phi) c_b` the centre of mass from the origin, `M = [[M I, M perp(c)], [M perp(c)^T,
//! I_G + M |c|^2]]`, `h = (-M phid^2 c, 0)` and `g = (M g, M c x g)` (gravity `g` in the plane; zero
//! for a horizontal robot).

mod fk;
mod workspace;
mod wrench;

pub use fk::FkSolution;
pub use workspace::{body_sew_map, orientation_map, orientations, OrientationMap, OrientationPoint};
pub(crate) use workspace::{grid as base_grid, orientation_point};
pub use wrench::{zonotope_facets, BodyPathWrench, BodyWrenchRow, Facet};

use crate::distribution::active_set::{exact_by_active_sets, MatrixColumns};
use crate::model::{perp, Robot};
use crate::params::{BodyParams, RobotParams};
use nalgebra::{DMatrix, DVector, Matrix2, Matrix3, Vector2, Vector3};
use thiserror::Error;

/// A pose, a wrench or a motion of a rigid body that the model cannot handle.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum BodyError {
    /// The cables' wrenches do not span the three degrees of freedom (rank of `W < 3`).
    #[error("pose ({x:.4} m, {y:.4} m, {phi:.4} rad): the cables do not span the body's three degrees of freedom (smallest singular value of W {sigma_min:.2e})", x = pose.x, y = pose.y, phi = pose.z)]
    Singular { pose: Vector3<f64>, sigma_min: f64 },
    /// No tensions within the bounds give the wrench.
    #[error("pose ({x:.4} m, {y:.4} m, {phi:.4} rad): no tensions in [{min_n}, {max_n}] N give the wrench ({fx:.3} N, {fy:.3} N, {mz:.3} N m)", x = pose.x, y = pose.y, phi = pose.z, fx = wrench.x, fy = wrench.y, mz = wrench.z)]
    Infeasible {
        pose: Vector3<f64>,
        wrench: Vector3<f64>,
        min_n: f64,
        max_n: f64,
    },
    /// Cable lengths that no forward kinematics can use.
    #[error("forward kinematics: {0}")]
    Lengths(String),
    /// The least-squares forward kinematics did not reach the lengths.
    #[error("forward kinematics did not converge: after {iterations} iterations the cable lengths are off by {residual_m:.3e} m (rms), more than {tol_m:.1e} m; start from a pose nearer the platform's")]
    NotConverged {
        iterations: usize,
        residual_m: f64,
        tol_m: f64,
    },
}

/// Below this ratio of its smallest to its largest singular value `W` counts as singular.
pub const SINGULAR_RATIO: f64 = 1e-9;

/// The cables of a rigid body at one pose.
#[derive(Debug, Clone, PartialEq)]
pub struct BodyCables {
    /// `|l_i|`, m.
    pub length_m: Vec<f64>,
    /// `u_i`, unit vectors from the attachment towards the exit.
    pub unit: Vec<Vector2<f64>>,
    /// `r_i = R(phi) b_i`, the attachment from the body origin in world axes, m.
    pub arm_m: Vec<Vector2<f64>>,
}

impl BodyCables {
    /// The moment arm of cable `i` about the body origin, `r_i x u_i`, m (its moment per N).
    pub fn moment_arm_m(&self, i: usize) -> f64 {
        cross(self.arm_m[i], self.unit[i])
    }
    /// The structure matrix `W` (3 x m): column `i` is `(u_i, r_i x u_i)`.
    pub fn structure_matrix(&self) -> DMatrix<f64> {
        DMatrix::from_fn(3, self.unit.len(), |r, i| match r {
            0 => self.unit[i].x,
            1 => self.unit[i].y,
            _ => self.moment_arm_m(i),
        })
    }
}

/// `a x b = a_x b_y - a_y b_x`.
#[inline]
pub fn cross(a: Vector2<f64>, b: Vector2<f64>) -> f64 {
    a.x * b.y - a.y * b.x
}

/// `R(phi)`.
#[inline]
pub fn rotation(phi: f64) -> Matrix2<f64> {
    let (s, c) = phi.sin_cos();
    Matrix2::new(c, -s, s, c)
}

/// A robot's rigid-body payload and its cables: a view of the robot's parameters.
#[derive(Debug, Clone, Copy)]
pub struct Body<'a> {
    pub robot: &'a RobotParams,
    pub params: &'a BodyParams,
}

impl Robot {
    /// The free rigid-body payload, if the robot carries one (a body on a `[chain]` is the
    /// chain's: [`Robot::chain`]).
    pub fn body(&self) -> Option<Body<'_>> {
        if self.params.chain.is_some() {
            return None;
        }
        self.params.payload.body.as_ref().map(|params| Body {
            robot: &self.params,
            params,
        })
    }
}

impl Body<'_> {
    /// The number of cables `m`.
    pub fn cable_count(&self) -> usize {
        self.robot.cables.len()
    }
    /// `M`, kg.
    pub fn mass_kg(&self) -> f64 {
        self.robot.payload.mass_kg
    }
    /// Gravity in the plane, m/s^2.
    pub fn gravity(&self) -> Vector2<f64> {
        self.robot.gravity_mps2.vector()
    }
    /// The exit `a_i`, m.
    pub fn exit(&self, i: usize) -> Vector2<f64> {
        Vector2::from(self.robot.cables[i].exit_point_m)
    }
    /// The attachment `b_i` in the body frame, m.
    pub fn attachment(&self, i: usize) -> Vector2<f64> {
        // validated: every cable of a body has one
        Vector2::from(self.robot.cables[i].attachment_body_m.unwrap_or([0.0, 0.0]))
    }
    /// The attachment `x + R(phi) b_i` in the world, m.
    pub fn attachment_world(&self, q: Vector3<f64>, i: usize) -> Vector2<f64> {
        q.xy() + rotation(q.z) * self.attachment(i)
    }
    /// The centre of mass from the body origin in world axes, `c = R(phi) c_b`, m.
    pub fn com_offset(&self, phi: f64) -> Vector2<f64> {
        rotation(phi) * Vector2::from(self.params.com_body_m)
    }

    /// The cables at pose `q`: lengths, directions and attachment arms.
    pub fn cables(&self, q: Vector3<f64>) -> BodyCables {
        let rot = rotation(q.z);
        let m = self.cable_count();
        let mut out = BodyCables {
            length_m: Vec::with_capacity(m),
            unit: Vec::with_capacity(m),
            arm_m: Vec::with_capacity(m),
        };
        for i in 0..m {
            let r = rot * self.attachment(i);
            let v = self.exit(i) - (q.xy() + r);
            let l = v.norm();
            out.length_m.push(l);
            out.unit.push(v / l);
            out.arm_m.push(r);
        }
        out
    }

    /// Inverse kinematics: the cable lengths `|a_i - (x + R(phi) b_i)|` at pose `q`, m.
    pub fn lengths(&self, q: Vector3<f64>) -> Vec<f64> {
        self.cables(q).length_m
    }

    /// The structure matrix `W(q)` (3 x m).
    pub fn structure_matrix(&self, q: Vector3<f64>) -> DMatrix<f64> {
        self.cables(q).structure_matrix()
    }

    /// `W(q)` checked to span the three degrees of freedom.
    pub fn spanning_structure_matrix(&self, q: Vector3<f64>) -> Result<DMatrix<f64>, BodyError> {
        let w = self.structure_matrix(q);
        let sv = w.clone().svd(false, false).singular_values;
        let (max, min) = (sv.max(), sv.min());
        if !(min.is_finite() && max.is_finite()) || w.ncols() < 3 || min <= SINGULAR_RATIO * max {
            return Err(BodyError::Singular {
                pose: q,
                sigma_min: min,
            });
        }
        Ok(w)
    }

    /// The mass matrix `M(phi)` of the pose coordinates (x, y, phi).
    pub fn mass_matrix(&self, phi: f64) -> Matrix3<f64> {
        let m = self.mass_kg();
        let c = self.com_offset(phi);
        let p = perp(c);
        Matrix3::new(
            m,
            0.0,
            m * p.x,
            0.0,
            m,
            m * p.y,
            m * p.x,
            m * p.y,
            self.params.inertia_kgm2 + m * c.norm_squared(),
        )
    }

    /// The velocity terms `h = (-M phid^2 c, 0)`.
    pub fn velocity_terms(&self, phi: f64, phid: f64) -> Vector3<f64> {
        let f = -self.mass_kg() * phid * phid * self.com_offset(phi);
        Vector3::new(f.x, f.y, 0.0)
    }

    /// The generalised force of gravity `g = (M g, M c x g)`.
    pub fn gravity_wrench(&self, phi: f64) -> Vector3<f64> {
        let mg = self.mass_kg() * self.gravity();
        Vector3::new(mg.x, mg.y, cross(self.com_offset(phi), mg))
    }

    /// The wrench the cables must supply for the motion `(q, qd, qdd)`,
    /// `M(q) qdd + h(q, qd) - g(q)` (N, N, N m).
    pub fn required_wrench(&self, q: Vector3<f64>, qd: Vector3<f64>, qdd: Vector3<f64>) -> Vector3<f64> {
        self.mass_matrix(q.z) * qdd + self.velocity_terms(q.z, qd.z) - self.gravity_wrench(q.z)
    }

    /// The wrench along a path `q(s)` with `q' = dq/ds`, `q'' = d2q/ds2`:
    /// `w = a sdd + b sd^2 + c`, `a = M q'`, `b = M q'' + h(q, q')`, `c = -g(q)`.
    pub fn path_wrench(&self, q: Vector3<f64>, dq: Vector3<f64>, ddq: Vector3<f64>) -> BodyPathWrench {
        let mm = self.mass_matrix(q.z);
        BodyPathWrench {
            a: mm * dq,
            b: mm * ddq + self.velocity_terms(q.z, dq.z),
            c: -self.gravity_wrench(q.z),
        }
    }

    /// Tensions in `[lo, hi]` with `W(q) T = w` nearest the middle of the bounds: the exact QP
    /// of [`crate::distribution`], by the same active-set enumeration as a point payload's, on
    /// the 3 x m structure matrix.
    pub fn distribute(
        &self,
        q: Vector3<f64>,
        w: Vector3<f64>,
        lo: f64,
        hi: f64,
    ) -> Result<DVector<f64>, BodyError> {
        let wm = self.spanning_structure_matrix(q)?;
        let target = DVector::from_column_slice(w.as_slice());
        exact_by_active_sets(&MatrixColumns(&wm), &target, lo, hi)
            .map(DVector::from_vec)
            .ok_or(BodyError::Infeasible {
                pose: q,
                wrench: w,
                min_n: lo,
                max_n: hi,
            })
    }

    /// The tensions that move the body along `(q, qd, qdd)`: `W^-1 w` when the cables equal the
    /// freedom (`m = 3`, unique, whatever the bounds), else the exact distribution within the
    /// robot's tension bounds.
    pub fn motion_tensions(
        &self,
        q: Vector3<f64>,
        qd: Vector3<f64>,
        qdd: Vector3<f64>,
    ) -> Result<DVector<f64>, BodyError> {
        let w = self.required_wrench(q, qd, qdd);
        if self.cable_count() == 3 {
            let wm = self.spanning_structure_matrix(q)?;
            let lu = wm.lu();
            return lu
                .solve(&DVector::from_column_slice(w.as_slice()))
                .ok_or(BodyError::Singular {
                    pose: q,
                    sigma_min: 0.0,
                });
        }
        let b = self.robot.limits;
        self.distribute(q, w, b.min_n(), b.max_n())
    }

    /// The static tensions at `q` (`qd = qdd = 0`).
    pub fn static_tensions(&self, q: Vector3<f64>) -> Result<DVector<f64>, BodyError> {
        self.motion_tensions(q, Vector3::zeros(), Vector3::zeros())
    }
}

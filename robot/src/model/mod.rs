//! The robot model (docs/model.md sections 1-3): one type for every robot of the family, a point
//! payload on `m` cables, carried by the passive two-link arm ([`arm`]) or free. Y is up.
//!
//! With the cables' unit vectors `u_i = (A_i - x) / |A_i - x|` (the columns of the structure
//! matrix `W = [u_1 .. u_m]`), the tensions `T` move the payload when
//!
//! `W(x) T = w,  w = M_x xdd - N_x (J^-1 xd)^2 + w_0`                                  (eq. 3)
//!
//! the wrench the cables must supply: `M_x = M I - I_S` the payload's mass with the arm's inertia
//! felt at the tip, `N_x (J^-1 xd)^2` the arm's velocity terms felt there, `w_0 = -(p_S + p_E)` the
//! weight of the payload and the arm at rest (eq. 2; without an arm `I_S = N_S = p_S = 0`,
//! `J = I`). When the cables span exactly the payload's freedom (`m = 2`) the tensions are
//! unique, `T = W^-1 w = B xdd - C (J^-1 xd)^2 + d` (eq. 4); with more cables they are not, and
//! [`DynamicTerms`] keeps the minimum-norm tensions about the middle of the bounds,
//! `T = T_mid + W^+ (w - W T_mid)`, in the same form (`crate::distribution` gives the exact QP
//! distribution within the bounds).

pub mod arm;

pub use crate::plane::perp;
pub use arm::{Arm, SINGULAR_SIN_PHI2R};

use crate::chain::{Chain, ChainError};
use crate::error::{Result, RobotError};
use crate::params::RobotParams;
use arm::sq;
use nalgebra::{DVector, Matrix2, MatrixXx2, Vector2};

/// Geometry of every cable at one payload position.
#[derive(Debug, Clone, PartialEq)]
pub struct CableGeometry {
    /// `l_i = |A_i - P|`, m.
    pub length_m: Vec<f64>,
    /// `u_i = (A_i - P)/|A_i - P|`, unit vectors from P towards `A_i`; the columns of `W`.
    pub unit: Vec<Vector2<f64>>,
}

impl CableGeometry {
    /// The number of cables.
    pub fn len(&self) -> usize {
        self.unit.len()
    }
    /// Whether there are none.
    pub fn is_empty(&self) -> bool {
        self.unit.is_empty()
    }
    /// The structure matrix `W = [u_1 .. u_m]`: cable forces on the payload are `W T`.
    pub fn structure_matrix(&self) -> nalgebra::Matrix2xX<f64> {
        nalgebra::Matrix2xX::from_columns(&self.unit)
    }
}

/// Everything the inverse dynamics needs at one payload position (eq. 2-4). `Default` is empty
/// (no cables), to be filled by [`Robot::dynamics_into`].
#[derive(Debug, Clone, PartialEq)]
pub struct DynamicTerms {
    /// Payload position, m.
    pub x: Vector2<f64>,
    /// The configuration: the arm's absolute angles `(phi1, phi2)`, rad (the position itself,
    /// m, without an arm).
    pub q: Vector2<f64>,
    /// `J` with `xd = J qd` (the arm's `J_S`; the identity without an arm).
    pub j: Matrix2<f64>,
    /// `J^-1`.
    pub j_inv: Matrix2<f64>,
    /// Cable geometry at `x`.
    pub cables: CableGeometry,
    /// `I_S` of eq. 2 (negative definite: the arm resists acceleration; zero without an arm).
    pub i_s: Matrix2<f64>,
    /// `N_S` of eq. 2, acting on `(J^-1 xd)^2`.
    pub n_s: Matrix2<f64>,
    /// `p_S` of eq. 2: the arm's weight as felt at the tip.
    pub p_s: Vector2<f64>,
    /// `M_x = M I - I_S`, kg.
    pub inertia: Matrix2<f64>,
    /// `w_0 = -(p_S + p_E)`: the wrench the cables supply at rest, N.
    pub weight: Vector2<f64>,
    /// `B = W^+ M_x` (`W^-1` when unique), 1/(m/s^2) N: one row per cable.
    pub b: MatrixXx2<f64>,
    /// `C = W^+ N_S`.
    pub c: MatrixXx2<f64>,
    /// `d`: the static tensions (`W^-1 w_0`; with more cables `T_mid + W^+ (w_0 - W T_mid)`), N.
    pub d: DVector<f64>,
    /// More cables than degrees of freedom: `B`, `C`, `d` are the minimum-norm tensions.
    pub redundant: bool,
}

/// Coefficients of the tensions along a path `x(s)`: `T = a sdd + b sd^2 + d`, with
/// `a = B x'`, `b = B x'' - C (J^-1 x')^2` (one entry per cable).
#[derive(Debug, Clone, PartialEq)]
pub struct PathCoefficients {
    pub a: DVector<f64>,
    pub b: DVector<f64>,
    pub d: DVector<f64>,
}

/// The wrench the cables must supply along a path: `w = a sdd + b sd^2 + c`, with
/// `a = M_x x'`, `b = M_x x'' - N_S (J^-1 x')^2`, `c = w_0` (N per unit of `sdd`, `sd^2`).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PathWrench {
    pub a: Vector2<f64>,
    pub b: Vector2<f64>,
    pub c: Vector2<f64>,
}

impl Default for DynamicTerms {
    fn default() -> Self {
        DynamicTerms {
            x: Vector2::zeros(),
            q: Vector2::zeros(),
            j: Matrix2::identity(),
            j_inv: Matrix2::identity(),
            cables: CableGeometry {
                length_m: Vec::new(),
                unit: Vec::new(),
            },
            i_s: Matrix2::zeros(),
            n_s: Matrix2::zeros(),
            p_s: Vector2::zeros(),
            inertia: Matrix2::zeros(),
            weight: Vector2::zeros(),
            b: MatrixXx2::zeros(0),
            c: MatrixXx2::zeros(0),
            d: DVector::zeros(0),
            redundant: false,
        }
    }
}

impl DynamicTerms {
    /// The cable tensions of eq. 4, `T = B xdd - C (J^-1 xd)^2 + d`, N (with more cables than
    /// degrees of freedom: the minimum-norm tensions about the middle of the bounds).
    pub fn tensions(&self, xd: Vector2<f64>, xdd: Vector2<f64>) -> DVector<f64> {
        &self.b * xdd - &self.c * sq(self.j_inv * xd) + &self.d
    }

    /// The wrench the cables must supply, `w = M_x xdd - N_S (J^-1 xd)^2 + w_0`, N.
    pub fn required_wrench(&self, xd: Vector2<f64>, xdd: Vector2<f64>) -> Vector2<f64> {
        self.inertia * xdd - self.n_s * sq(self.j_inv * xd) + self.weight
    }

    /// Tension coefficients for a path with derivatives `x' = dx/ds`, `x'' = d2x/ds2`.
    pub fn path_coefficients(&self, dx: Vector2<f64>, ddx: Vector2<f64>) -> PathCoefficients {
        PathCoefficients {
            a: &self.b * dx,
            b: &self.b * ddx - &self.c * sq(self.j_inv * dx),
            d: self.d.clone(),
        }
    }

    /// The required wrench along a path with derivatives `x'`, `x''`.
    pub fn path_wrench(&self, dx: Vector2<f64>, ddx: Vector2<f64>) -> PathWrench {
        PathWrench {
            a: self.inertia * dx,
            b: self.inertia * ddx - self.n_s * sq(self.j_inv * dx),
            c: self.weight,
        }
    }

    /// Joint rates `qd = J^-1 xd`.
    pub fn joint_rates(&self, xd: Vector2<f64>) -> Vector2<f64> {
        self.j_inv * xd
    }
}

/// A robot: validated parameters plus the model's functions.
#[derive(Debug, Clone, PartialEq)]
pub struct Robot {
    pub params: RobotParams,
}

/// `|u_i x u_j|` (unit vectors) at or below this for every pair: the cables are parallel.
pub const PARALLEL_SIN: f64 = 1e-9;

impl Robot {
    /// Wrap validated parameters.
    pub fn new(params: RobotParams) -> Self {
        Robot { params }
    }

    /// The same robot with another payload mass (for a controller's model mismatch).
    pub fn with_payload_mass(&self, mass_kg: f64) -> Self {
        let mut params = self.params.clone();
        params.payload.mass_kg = mass_kg;
        params.chain = params.chain.as_ref().map(|c| c.with_payload_of(&params));
        Robot { params }
    }

    /// The number of cables `m`.
    pub fn cable_count(&self) -> usize {
        self.params.cables.len()
    }

    /// The payload's degrees of freedom (2: a point in the plane).
    pub fn dof(&self) -> usize {
        self.params.dof()
    }

    /// More cables than degrees of freedom (the tensions are not unique)?
    pub fn is_redundant(&self) -> bool {
        self.cable_count() > self.dof()
    }

    /// Gravity, m/s^2.
    pub fn gravity(&self) -> Vector2<f64> {
        self.params.gravity_mps2.vector()
    }

    /// The passive arm, if the robot has one.
    pub fn arm(&self) -> Option<Arm<'_>> {
        self.params.arm.as_ref().map(|params| Arm {
            params,
            gravity: self.gravity(),
        })
    }

    /// The passive chain carrying the payload, if the robot has one (`[chain]`), built on the
    /// robot's gravity and cable exits. Its parameters were checked when the file was read, so
    /// an error here means parameters assembled in code that no file would pass.
    pub fn chain(&self) -> Option<std::result::Result<Chain, ChainError>> {
        self.params.chain.as_ref().map(|c| {
            let exits = (0..self.cable_count()).map(|i| self.exit_point(i)).collect();
            Chain::new(c.clone(), self.gravity(), exits)
        })
    }

    /// Cable exit point `A_i`, m.
    pub fn exit_point(&self, i: usize) -> Vector2<f64> {
        Vector2::from(self.params.cables[i].exit_point_m)
    }

    /// The cable names of the robot file, in order.
    pub fn cable_names(&self) -> Vec<&str> {
        self.params.cables.iter().map(|c| c.name.as_str()).collect()
    }

    /// Is `p` inside the (closed) base polygon?
    pub fn in_base_polygon(&self, p: Vector2<f64>) -> bool {
        let b = &self.params.base;
        p.x.abs() <= b.width_m / 2.0 + 1e-12 && p.y.abs() <= b.height_m / 2.0 + 1e-12
    }

    /// Cable lengths and unit vectors at payload position `p`.
    pub fn cables(&self, p: Vector2<f64>) -> CableGeometry {
        let m = self.cable_count();
        let mut g = CableGeometry {
            length_m: Vec::with_capacity(m),
            unit: Vec::with_capacity(m),
        };
        self.cables_into(p, &mut g);
        g
    }

    /// [`Robot::cables`] into `out`, reusing its storage.
    pub fn cables_into(&self, p: Vector2<f64>, out: &mut CableGeometry) {
        out.length_m.clear();
        out.unit.clear();
        for i in 0..self.cable_count() {
            let v = self.exit_point(i) - p;
            let l = v.norm();
            out.length_m.push(l);
            out.unit.push(v / l);
        }
    }

    /// The cable lengths `|A_i - x|`, m.
    pub fn lengths(&self, x: Vector2<f64>) -> Vec<f64> {
        self.cables(x).length_m
    }

    /// The configuration of the payload at `x`: the arm's inverse kinematics, or `x` itself.
    pub fn configuration(&self, x: Vector2<f64>) -> Result<Vector2<f64>> {
        match self.arm() {
            Some(arm) => arm.ik(x),
            None => Ok(x),
        }
    }

    /// The payload position of a configuration: the arm's forward kinematics, or `q` itself.
    pub fn position(&self, q: Vector2<f64>) -> Vector2<f64> {
        match self.arm() {
            Some(arm) => arm.fk(q),
            None => q,
        }
    }

    /// Inverse-dynamics terms at `x` (eq. 2-4). The arm exerts
    /// `f_S = -J_S^-T (M_arm qdd + n + g)` on the payload, with `qdd = J_S^-1 (xdd - Jd_S qd)`, so
    /// `I_S = -J_S^-T M_arm J_S^-1`, `N_S = J_S^-T (M_arm J_S^-1 H - N')`, `p_S = -J_S^-T g(q)`.
    /// Errors: a point the arm cannot reach or where it is singular, and cables that do not span
    /// the plane (`det S ~ 0` for two cables, all parallel for more).
    pub fn dynamics(&self, x: Vector2<f64>) -> Result<DynamicTerms> {
        let mut out = DynamicTerms::default();
        self.dynamics_into(x, &mut out)?;
        Ok(out)
    }

    /// [`Robot::dynamics`] into `out`, reusing its storage: no allocation once `out` holds terms
    /// of this robot, where the tensions are unique (for a control loop). After an error `out`
    /// holds no meaningful terms.
    pub fn dynamics_into(&self, x: Vector2<f64>, out: &mut DynamicTerms) -> Result<()> {
        let m = self.params.payload.mass_kg;
        let p_e = m * self.gravity();
        let (q, j, j_inv, i_s, n_s, p_s) = match self.arm() {
            Some(arm) => {
                let q = arm.ik(x)?;
                let sin2r = (q.y - q.x).sin();
                let singular = RobotError::Singular {
                    point: x,
                    sin_phi2r: sin2r,
                };
                if sin2r.abs() < SINGULAR_SIN_PHI2R {
                    return Err(singular);
                }
                let j = arm.jacobian(q);
                let j_inv = j.try_inverse().ok_or(singular)?;
                let j_inv_t = j_inv.transpose();
                let m_arm = arm.mass_matrix(q);
                let i_s = -j_inv_t * m_arm * j_inv;
                let n_s = j_inv_t * (m_arm * j_inv * arm.jd_matrix(q) - arm.velocity_matrix(q));
                let p_s = -j_inv_t * arm.gravity_torques(q);
                (q, j, j_inv, i_s, n_s, p_s)
            }
            None => (
                x,
                Matrix2::identity(),
                Matrix2::identity(),
                Matrix2::zeros(),
                Matrix2::zeros(),
                Vector2::zeros(),
            ),
        };
        self.cables_into(x, &mut out.cables);
        let cables = &out.cables;
        let inertia = Matrix2::identity() * m - i_s;
        let weight = -(p_s + p_e);
        if cables.len() == 2 {
            let s = Matrix2::from_columns(&cables.unit);
            let det = s.determinant();
            if det.abs() < 1e-9 || !det.is_finite() {
                return Err(RobotError::CablesParallel { point: x, det });
            }
            let s_inv = s
                .try_inverse()
                .ok_or(RobotError::CablesParallel { point: x, det })?;
            let b = s_inv * inertia;
            let c = s_inv * n_s;
            let d = -s_inv * (p_s + p_e);
            if out.d.len() != 2 {
                out.b = MatrixXx2::zeros(2);
                out.c = MatrixXx2::zeros(2);
                out.d = DVector::zeros(2);
            }
            out.b.copy_from_slice(b.as_slice());
            out.c.copy_from_slice(c.as_slice());
            out.d.copy_from_slice(d.as_slice());
            out.redundant = false;
        } else {
            // W^+ = W^T (W W^T)^-1; det(W W^T) = sum_{i<j} (u_i x u_j)^2 (Cauchy-Binet)
            let w = cables.structure_matrix();
            let gram = &w * w.transpose();
            let det: f64 = (0..cables.len())
                .flat_map(|i| (0..i).map(move |j| (i, j)))
                .map(|(i, j)| {
                    let (a, b) = (cables.unit[i], cables.unit[j]);
                    (a.x * b.y - a.y * b.x).powi(2)
                })
                .sum();
            if det < PARALLEL_SIN * PARALLEL_SIN || !det.is_finite() {
                return Err(RobotError::CablesParallel { point: x, det });
            }
            let gram_inv = gram
                .try_inverse()
                .ok_or(RobotError::CablesParallel { point: x, det })?;
            let pinv = w.transpose() * gram_inv;
            let bounds = self.params.limits;
            let mid = 0.5 * (bounds.min_n() + bounds.max_n());
            let t_mid = DVector::from_element(cables.len(), mid);
            out.d = &t_mid + &pinv * (weight - &w * &t_mid);
            out.b = &pinv * inertia;
            out.c = &pinv * n_s;
            out.redundant = true;
        }
        out.x = x;
        out.q = q;
        out.j = j;
        out.j_inv = j_inv;
        out.i_s = i_s;
        out.n_s = n_s;
        out.p_s = p_s;
        out.inertia = inertia;
        out.weight = weight;
        Ok(())
    }

    /// Eq. 3-4: cable tensions that produce the motion `(x, xd, xdd)`, N (the minimum-norm ones
    /// when the robot is redundant; see [`crate::distribution`] for tensions within the bounds).
    pub fn tensions(&self, x: Vector2<f64>, xd: Vector2<f64>, xdd: Vector2<f64>) -> Result<DVector<f64>> {
        Ok(self.dynamics(x)?.tensions(xd, xdd))
    }

    /// Static tensions `d` at `x`, N.
    pub fn static_tensions(&self, x: Vector2<f64>) -> Result<DVector<f64>> {
        Ok(self.dynamics(x)?.d)
    }
}

impl Robot {
    /// The wrench that accelerates the payload alone by `xdd`, `M (xdd - g)`, N (a robot without
    /// an arm; with one, [`DynamicTerms::required_wrench`] adds the arm's share).
    pub fn payload_wrench(&self, xdd: Vector2<f64>) -> Vector2<f64> {
        self.params.payload.mass_kg * (xdd - self.gravity())
    }
}

//! The robot model: kinematics of the passive arm, cable geometry and inverse dynamics
//! (docs/model.md sections 1-3). Angles are absolute (`q = (phi1, phi2)`, from +X), Y is up.

use crate::error::{Result, RobotError};
use crate::params::RobotParams;
use nalgebra::{Matrix2, Vector2};

/// Below this `|sin(phi2r)|` the arm is treated as singular (stretched or folded).
pub const SINGULAR_SIN_PHI2R: f64 = 1e-3;

/// The rotation of `v` by +90 degrees: `(-v.y, v.x)`.
#[inline]
pub fn perp(v: Vector2<f64>) -> Vector2<f64> {
    Vector2::new(-v.y, v.x)
}

#[inline]
fn unit(angle: f64) -> Vector2<f64> {
    Vector2::new(angle.cos(), angle.sin())
}

#[inline]
fn sq(v: Vector2<f64>) -> Vector2<f64> {
    v.component_mul(&v)
}

/// Geometry of both cables at one payload position.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CableGeometry {
    /// `l_i = |A_i - P|`, m.
    pub length_m: [f64; 2],
    /// `e_i = (A_i - P)/|A_i - P|`, unit vectors from P towards `A_i`.
    pub unit: [Vector2<f64>; 2],
    /// `S = [e_1 e_2]`: cable forces on the payload are `S tau`.
    pub s: Matrix2<f64>,
}

/// Everything the inverse dynamics needs at one payload position (eq. 2-4).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DynamicTerms {
    /// Payload position, m.
    pub x: Vector2<f64>,
    /// Absolute arm angles `(phi1, phi2)`, rad.
    pub q: Vector2<f64>,
    /// Arm Jacobian `J_S` (`xd = J_S qd`).
    pub j: Matrix2<f64>,
    /// `J_S^-1`.
    pub j_inv: Matrix2<f64>,
    /// Cable geometry at `x`.
    pub cables: CableGeometry,
    /// `I_S` of eq. 2 (negative definite: the arm resists acceleration).
    pub i_s: Matrix2<f64>,
    /// `N_S` of eq. 2, acting on `(J_S^-1 xd)^2`.
    pub n_s: Matrix2<f64>,
    /// `p_S` of eq. 2: the arm's weight as felt at the tip.
    pub p_s: Vector2<f64>,
    /// `B = S^-1 (M - I_S)`.
    pub b: Matrix2<f64>,
    /// `C = S^-1 N_S`.
    pub c: Matrix2<f64>,
    /// `d = -S^-1 (p_S + p_E)`: the static tensions, N.
    pub d: Vector2<f64>,
}

/// Coefficients of eq. 6 for one direction of motion: `tau = p a_t + (q/gamma - c) v^2 + d`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DirectionCoefficients {
    /// `p = B t`.
    pub p: Vector2<f64>,
    /// `q = B n`.
    pub q: Vector2<f64>,
    /// `c = C (J_S^-1 t)^2`.
    pub c: Vector2<f64>,
    /// `d`, static tensions.
    pub d: Vector2<f64>,
}

/// Coefficients along a general path `x(s)`: `tau = a sdd + b sd^2 + d`, with
/// `a = B x'`, `b = B x'' - C (J_S^-1 x')^2`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PathCoefficients {
    pub a: Vector2<f64>,
    pub b: Vector2<f64>,
    pub d: Vector2<f64>,
}

impl DynamicTerms {
    /// Eq. 4: `tau = B xdd - C (J_S^-1 xd)^2 + d`, N.
    pub fn tensions(&self, xd: Vector2<f64>, xdd: Vector2<f64>) -> Vector2<f64> {
        self.b * xdd - self.c * sq(self.j_inv * xd) + self.d
    }

    /// Eq. 6 coefficients for the unit tangent `t` (normal `n = perp(t)`).
    pub fn direction_coefficients(&self, t: Vector2<f64>) -> DirectionCoefficients {
        let n = perp(t);
        DirectionCoefficients {
            p: self.b * t,
            q: self.b * n,
            c: self.c * sq(self.j_inv * t),
            d: self.d,
        }
    }

    /// Coefficients for a path with derivatives `x' = dx/ds`, `x'' = d2x/ds2`.
    pub fn path_coefficients(&self, dx: Vector2<f64>, ddx: Vector2<f64>) -> PathCoefficients {
        PathCoefficients {
            a: self.b * dx,
            b: self.b * ddx - self.c * sq(self.j_inv * dx),
            d: self.d,
        }
    }

    /// Absolute arm rates `qd = J_S^-1 xd`, rad/s.
    pub fn joint_rates(&self, xd: Vector2<f64>) -> Vector2<f64> {
        self.j_inv * xd
    }
}

/// A robot: validated parameters plus the model's functions.
#[derive(Debug, Clone, PartialEq)]
pub struct Robot {
    pub params: RobotParams,
}

impl Robot {
    /// Wrap validated parameters.
    pub fn new(params: RobotParams) -> Self {
        Robot { params }
    }

    /// The same robot with another payload mass (for a controller's model mismatch).
    pub fn with_payload_mass(&self, mass_kg: f64) -> Self {
        let mut params = self.params.clone();
        params.payload.mass_kg = mass_kg;
        Robot { params }
    }

    /// Base joint O, m.
    pub fn base_joint(&self) -> Vector2<f64> {
        Vector2::from(self.params.arm.base_joint_m)
    }

    /// Cable exit point `A_i`, m (`i` = 0 or 1).
    pub fn exit_point(&self, i: usize) -> Vector2<f64> {
        Vector2::from(self.params.cables[i].exit_point_m)
    }

    /// Is `p` inside the (closed) base polygon?
    pub fn in_base_polygon(&self, p: Vector2<f64>) -> bool {
        let b = &self.params.base;
        p.x.abs() <= b.width_m / 2.0 + 1e-12 && p.y.abs() <= b.height_m / 2.0 + 1e-12
    }

    /// Inverse kinematics on the configured elbow branch: absolute angles `(phi1, phi2)`.
    ///
    /// `cos(phi2r) = (r^2 - z1^2 - z2^2) / (2 z1 z2)`, `phi2r = sign * acos(...)`,
    /// `phi1 = atan2(P - O) - atan2(z2 sin phi2r, z1 + z2 cos phi2r)`, `phi2 = phi1 + phi2r`.
    pub fn ik(&self, p: Vector2<f64>) -> Result<Vector2<f64>> {
        let a = &self.params.arm;
        let (z1, z2) = (a.link1_length_m, a.link2_length_m);
        let d = p - self.base_joint();
        let r = d.norm();
        let (rmin, rmax) = ((z1 - z2).abs(), z1 + z2);
        if !r.is_finite() || r > rmax || r < rmin {
            return Err(RobotError::Unreachable {
                point: p,
                distance_m: r,
                min_m: rmin,
                max_m: rmax,
            });
        }
        let cos2r = ((r * r - z1 * z1 - z2 * z2) / (2.0 * z1 * z2)).clamp(-1.0, 1.0);
        let phi2r = a.elbow_branch.sign() * cos2r.acos();
        let phi1 = d.y.atan2(d.x) - (z2 * phi2r.sin()).atan2(z1 + z2 * phi2r.cos());
        Ok(Vector2::new(phi1, phi1 + phi2r))
    }

    /// Forward kinematics: `P = O + z1 (cos phi1, sin phi1) + z2 (cos phi2, sin phi2)`.
    pub fn fk(&self, q: Vector2<f64>) -> Vector2<f64> {
        let a = &self.params.arm;
        self.base_joint() + a.link1_length_m * unit(q.x) + a.link2_length_m * unit(q.y)
    }

    /// Elbow E = `O + z1 (cos phi1, sin phi1)`.
    pub fn elbow(&self, q: Vector2<f64>) -> Vector2<f64> {
        self.base_joint() + self.params.arm.link1_length_m * unit(q.x)
    }

    /// Jacobian `J_S = [z1 perp(u1), z2 perp(u2)]` with `u_k = (cos phi_k, sin phi_k)`.
    pub fn jacobian(&self, q: Vector2<f64>) -> Matrix2<f64> {
        let a = &self.params.arm;
        let c1 = a.link1_length_m * perp(unit(q.x));
        let c2 = a.link2_length_m * perp(unit(q.y));
        Matrix2::from_columns(&[c1, c2])
    }

    /// `Jd_S qd = -(z1 u1 phi1d^2 + z2 u2 phi2d^2)`: only squares of the rates appear.
    pub fn jd_qd(&self, q: Vector2<f64>, qd: Vector2<f64>) -> Vector2<f64> {
        self.jd_matrix(q) * sq(qd)
    }

    /// `H` with `Jd_S qd = H qd^2`: columns `-z1 u1`, `-z2 u2`.
    fn jd_matrix(&self, q: Vector2<f64>) -> Matrix2<f64> {
        let a = &self.params.arm;
        Matrix2::from_columns(&[-a.link1_length_m * unit(q.x), -a.link2_length_m * unit(q.y)])
    }

    /// Arm mass matrix in absolute angles:
    /// `M11 = I1_O + (m_enc2 + m2) z1^2`, `M22 = I2_G2 + m2 zG2^2`, `M12 = m2 z1 zG2 cos(phi1 - phi2)`.
    pub fn arm_mass_matrix(&self, q: Vector2<f64>) -> Matrix2<f64> {
        let a = &self.params.arm;
        let z1 = a.link1_length_m;
        let m11 = a.link1_inertia_o_kgm2 + (a.elbow_encoder_mass_kg + a.link2_mass_kg) * z1 * z1;
        let m22 = a.link2_inertia_g_kgm2 + a.link2_mass_kg * a.link2_cog_m * a.link2_cog_m;
        let m12 = a.link2_mass_kg * z1 * a.link2_cog_m * (q.x - q.y).cos();
        Matrix2::new(m11, m12, m12, m22)
    }

    /// `N'` with velocity terms `n = N' qd^2 = m2 z1 zG2 sin(phi1 - phi2) (phi2d^2, -phi1d^2)`.
    fn arm_velocity_matrix(&self, q: Vector2<f64>) -> Matrix2<f64> {
        let a = &self.params.arm;
        let k = a.link2_mass_kg * a.link1_length_m * a.link2_cog_m * (q.x - q.y).sin();
        Matrix2::new(0.0, k, -k, 0.0)
    }

    /// Velocity (centripetal) torques of the arm, N m.
    pub fn arm_velocity_torques(&self, q: Vector2<f64>, qd: Vector2<f64>) -> Vector2<f64> {
        self.arm_velocity_matrix(q) * sq(qd)
    }

    /// Gravity torques `g ((m1 zG1 + (m_enc2 + m2) z1) cos phi1, m2 zG2 cos phi2)`, N m.
    pub fn arm_gravity_torques(&self, q: Vector2<f64>) -> Vector2<f64> {
        let a = &self.params.arm;
        let g = self.params.gravity_mps2;
        Vector2::new(
            g * (a.link1_mass_kg * a.link1_cog_m
                + (a.elbow_encoder_mass_kg + a.link2_mass_kg) * a.link1_length_m)
                * q.x.cos(),
            g * a.link2_mass_kg * a.link2_cog_m * q.y.cos(),
        )
    }

    /// Cable lengths, unit vectors and `S` at payload position `p`.
    pub fn cables(&self, p: Vector2<f64>) -> CableGeometry {
        let mut length_m = [0.0; 2];
        let mut unit = [Vector2::zeros(); 2];
        for i in 0..2 {
            let v = self.exit_point(i) - p;
            length_m[i] = v.norm();
            unit[i] = v / length_m[i];
        }
        CableGeometry {
            length_m,
            unit,
            s: Matrix2::from_columns(&unit),
        }
    }

    /// Inverse-dynamics terms at `x` (eq. 2-4). The arm exerts
    /// `f_S = -J_S^-T (M_arm qdd + n + g)` on the payload, with `qdd = J_S^-1 (xdd - Jd_S qd)`, so
    /// `I_S = -J_S^-T M_arm J_S^-1`, `N_S = J_S^-T (M_arm J_S^-1 H - N')`, `p_S = -J_S^-T g(q)`.
    pub fn dynamics(&self, x: Vector2<f64>) -> Result<DynamicTerms> {
        let q = self.ik(x)?;
        let sin2r = (q.y - q.x).sin();
        if sin2r.abs() < SINGULAR_SIN_PHI2R {
            return Err(RobotError::Singular {
                point: x,
                sin_phi2r: sin2r,
            });
        }
        let j = self.jacobian(q);
        let j_inv = j.try_inverse().ok_or(RobotError::Singular {
            point: x,
            sin_phi2r: sin2r,
        })?;
        let cables = self.cables(x);
        let det = cables.s.determinant();
        if det.abs() < 1e-9 || !det.is_finite() {
            return Err(RobotError::CablesParallel { point: x, det });
        }
        let s_inv = cables
            .s
            .try_inverse()
            .ok_or(RobotError::CablesParallel { point: x, det })?;
        let j_inv_t = j_inv.transpose();
        let m_arm = self.arm_mass_matrix(q);
        let i_s = -j_inv_t * m_arm * j_inv;
        let n_s = j_inv_t * (m_arm * j_inv * self.jd_matrix(q) - self.arm_velocity_matrix(q));
        let p_s = -j_inv_t * self.arm_gravity_torques(q);
        let m = self.params.payload.mass_kg;
        let p_e = Vector2::new(0.0, -m * self.params.gravity_mps2);
        let b = s_inv * (Matrix2::identity() * m - i_s);
        let c = s_inv * n_s;
        let d = -s_inv * (p_s + p_e);
        Ok(DynamicTerms {
            x,
            q,
            j,
            j_inv,
            cables,
            i_s,
            n_s,
            p_s,
            b,
            c,
            d,
        })
    }

    /// Eq. 3-4: cable tensions that produce the motion `(x, xd, xdd)`, N.
    pub fn tensions(&self, x: Vector2<f64>, xd: Vector2<f64>, xdd: Vector2<f64>) -> Result<Vector2<f64>> {
        Ok(self.dynamics(x)?.tensions(xd, xdd))
    }

    /// Static tensions `d` at `x`, N.
    pub fn static_tensions(&self, x: Vector2<f64>) -> Result<Vector2<f64>> {
        Ok(self.dynamics(x)?.d)
    }
}

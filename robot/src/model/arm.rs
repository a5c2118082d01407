//! The passive two-link arm (docs/model.md section 1): inverse and forward kinematics on the
//! configured elbow branch, the Jacobian, and the arm's own dynamics in absolute angles
//! `q = (phi1, phi2)` (from +X, Y up). [`Arm`] is a view of a robot's `[arm]` table with the
//! robot's gravity.

use crate::error::{Result, RobotError};
use crate::params::ArmParams;
use crate::plane::perp;
use nalgebra::{Matrix2, Vector2};

#[inline]
fn unit(angle: f64) -> Vector2<f64> {
    Vector2::new(angle.cos(), angle.sin())
}

#[inline]
pub(crate) fn sq(v: Vector2<f64>) -> Vector2<f64> {
    v.component_mul(&v)
}

/// Below this `|sin(phi2r)|` the arm is treated as singular (stretched or folded).
pub const SINGULAR_SIN_PHI2R: f64 = 1e-3;

/// The passive arm of a robot: its parameters and the gravity vector it hangs in.
#[derive(Debug, Clone, Copy)]
pub struct Arm<'a> {
    pub params: &'a ArmParams,
    /// Gravity, m/s^2.
    pub gravity: Vector2<f64>,
}

impl Arm<'_> {
    /// Base joint O, m.
    pub fn base_joint(&self) -> Vector2<f64> {
        Vector2::from(self.params.base_joint_m)
    }

    /// Inverse kinematics on the configured elbow branch: absolute angles `(phi1, phi2)`.
    ///
    /// `cos(phi2r) = (r^2 - z1^2 - z2^2) / (2 z1 z2)`, `phi2r = sign * acos(...)`,
    /// `phi1 = atan2(P - O) - atan2(z2 sin phi2r, z1 + z2 cos phi2r)`, `phi2 = phi1 + phi2r`.
    pub fn ik(&self, p: Vector2<f64>) -> Result<Vector2<f64>> {
        let a = self.params;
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
        let a = self.params;
        self.base_joint() + a.link1_length_m * unit(q.x) + a.link2_length_m * unit(q.y)
    }

    /// Elbow E = `O + z1 (cos phi1, sin phi1)`.
    pub fn elbow(&self, q: Vector2<f64>) -> Vector2<f64> {
        self.base_joint() + self.params.link1_length_m * unit(q.x)
    }

    /// Jacobian `J_S = [z1 perp(u1), z2 perp(u2)]` with `u_k = (cos phi_k, sin phi_k)`.
    pub fn jacobian(&self, q: Vector2<f64>) -> Matrix2<f64> {
        let a = self.params;
        let c1 = a.link1_length_m * perp(unit(q.x));
        let c2 = a.link2_length_m * perp(unit(q.y));
        Matrix2::from_columns(&[c1, c2])
    }

    /// `Jd_S qd = -(z1 u1 phi1d^2 + z2 u2 phi2d^2)`: only squares of the rates appear.
    pub fn jd_qd(&self, q: Vector2<f64>, qd: Vector2<f64>) -> Vector2<f64> {
        self.jd_matrix(q) * sq(qd)
    }

    /// `H` with `Jd_S qd = H qd^2`: columns `-z1 u1`, `-z2 u2`.
    pub(crate) fn jd_matrix(&self, q: Vector2<f64>) -> Matrix2<f64> {
        let a = self.params;
        Matrix2::from_columns(&[-a.link1_length_m * unit(q.x), -a.link2_length_m * unit(q.y)])
    }

    /// Arm mass matrix in absolute angles:
    /// `M11 = I1_O + (m_enc2 + m2) z1^2`, `M22 = I2_G2 + m2 zG2^2`, `M12 = m2 z1 zG2 cos(phi1 - phi2)`.
    pub fn mass_matrix(&self, q: Vector2<f64>) -> Matrix2<f64> {
        let a = self.params;
        let z1 = a.link1_length_m;
        let m11 = a.link1_inertia_o_kgm2 + (a.elbow_encoder_mass_kg + a.link2_mass_kg) * z1 * z1;
        let m22 = a.link2_inertia_g_kgm2 + a.link2_mass_kg * a.link2_cog_m * a.link2_cog_m;
        let m12 = a.link2_mass_kg * z1 * a.link2_cog_m * (q.x - q.y).cos();
        Matrix2::new(m11, m12, m12, m22)
    }

    /// `N'` with velocity terms `n = N' qd^2 = m2 z1 zG2 sin(phi1 - phi2) (phi2d^2, -phi1d^2)`.
    pub(crate) fn velocity_matrix(&self, q: Vector2<f64>) -> Matrix2<f64> {
        let a = self.params;
        let k = a.link2_mass_kg * a.link1_length_m * a.link2_cog_m * (q.x - q.y).sin();
        Matrix2::new(0.0, k, -k, 0.0)
    }

    /// Velocity (centripetal) torques of the arm, N m.
    pub fn velocity_torques(&self, q: Vector2<f64>, qd: Vector2<f64>) -> Vector2<f64> {
        self.velocity_matrix(q) * sq(qd)
    }

    /// The first moments `(m1 zG1 + (m_enc2 + m2) z1, m2 zG2)` of the links about their proximal
    /// joints, kg m.
    pub fn first_moments(&self) -> Vector2<f64> {
        let a = self.params;
        Vector2::new(
            a.link1_mass_kg * a.link1_cog_m + (a.elbow_encoder_mass_kg + a.link2_mass_kg) * a.link1_length_m,
            a.link2_mass_kg * a.link2_cog_m,
        )
    }

    /// Gravity torques `g_k = K_k (g_x sin phi_k - g_y cos phi_k)` with the first moments `K_k`
    /// ([`Arm::first_moments`]), N m: `K_k g cos phi_k` for gravity `(0, -g)`.
    pub fn gravity_torques(&self, q: Vector2<f64>) -> Vector2<f64> {
        let a = self.params;
        let k1 = self.first_moments().x;
        let (gx, gy) = (self.gravity.x, self.gravity.y);
        // the products in the order `g m2 zG2 cos phi2` (not `(m2 zG2) g`): the same bits as the
        // formula for gravity along -Y the simulator's pinned runs were made with
        Vector2::new(
            -gy * k1 * q.x.cos() + gx * k1 * q.x.sin(),
            -gy * a.link2_mass_kg * a.link2_cog_m * q.y.cos()
                + gx * a.link2_mass_kg * a.link2_cog_m * q.y.sin(),
        )
    }
}

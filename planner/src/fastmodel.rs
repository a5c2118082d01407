//! An independent, trigonometry-free evaluation of the inverse dynamics (docs/model.md eq. 3-4) and of
//! the rigid-cable pulley model, used by the dense verification.
//!
//! It does not reuse the planner's path coefficients nor the robot crate's matrices: from the
//! payload state `(x, xd, xdd)` it rebuilds the arm's link directions by circle intersection,
//! then
//!
//! `qd = J_S^-1 xd`, `qdd = J_S^-1 (xdd - Jd_S qd)`, `tau_arm = M_arm qdd + n(q, qd) + g(q)`,
//! `S tau = M xdd + J_S^-T tau_arm - p_E` (eq. 1-3 with `f_S = -J_S^-T tau_arm`),
//!
//! and the motor torques `u_i = J_i betadd_i + cv_i betad_i + r_i tau_i` with
//! `betad_i = -ldot_i / r_i`, `betadd_i = -lddot_i / r_i`,
//! `ldot_i = -e_i . xd`, `lddot_i = (|xd|^2 - (e_i . xd)^2) / l_i - e_i . xdd`.
//!
//! The same validity checks as [`Robot::dynamics`] apply (reach, `|sin phi2r| >= 1e-3`,
//! `|det S| >= 1e-9`), with the same errors. Agreement with [`Robot::tensions`] is tested.

use crate::actuation::Drive;
use nalgebra::Vector2;
use taut_robot::model::SINGULAR_SIN_PHI2R;
use taut_robot::{Robot, RobotError};

/// Tensions and motor torques at one state.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Loads {
    /// `tau_i`, N.
    pub tension_n: [f64; 2],
    /// Static tensions `d_i` (the tensions at rest at the same point), N.
    pub static_n: [f64; 2],
    /// `u_i`, N m.
    pub torque_nm: [f64; 2],
    /// Motor torque split for time scaling: `u_i = r_i d_i + visc_i + rest_i` where `visc_i` is the
    /// viscous part (scales as `1/lambda`) and `rest_i` the part scaling as `1/lambda^2`.
    pub torque_viscous_nm: [f64; 2],
}

/// Precomputed constants of the model.
#[derive(Debug, Clone, PartialEq)]
pub struct FastModel {
    o: Vector2<f64>,
    z1: f64,
    z2: f64,
    sign: f64,
    m11: f64,
    m22: f64,
    k12: f64,
    g1: f64,
    g2: f64,
    mass: f64,
    gravity: f64,
    exits: [Vector2<f64>; 2],
    drives: [Drive; 2],
    inv_2z1z2: f64,
    /// `J_i / r_i` and `cv_i / r_i`.
    j_over_r: [f64; 2],
    cv_over_r: [f64; 2],
}

#[inline]
fn cross(a: Vector2<f64>, b: Vector2<f64>) -> f64 {
    a.x * b.y - a.y * b.x
}

impl FastModel {
    /// Constants from the robot's parameters.
    pub fn new(robot: &Robot) -> Self {
        let p = &robot.params;
        let a = &p.arm;
        let z1 = a.link1_length_m;
        let g = p.gravity_mps2;
        let drives = Drive::of(robot);
        FastModel {
            o: Vector2::from(a.base_joint_m),
            z1,
            z2: a.link2_length_m,
            sign: a.elbow_branch.sign(),
            m11: a.link1_inertia_o_kgm2 + (a.elbow_encoder_mass_kg + a.link2_mass_kg) * z1 * z1,
            m22: a.link2_inertia_g_kgm2 + a.link2_mass_kg * a.link2_cog_m * a.link2_cog_m,
            k12: a.link2_mass_kg * z1 * a.link2_cog_m,
            g1: g * (a.link1_mass_kg * a.link1_cog_m + (a.elbow_encoder_mass_kg + a.link2_mass_kg) * z1),
            g2: g * a.link2_mass_kg * a.link2_cog_m,
            mass: p.payload.mass_kg,
            gravity: g,
            exits: [robot.exit_point(0), robot.exit_point(1)],
            drives,
            inv_2z1z2: 1.0 / (2.0 * z1 * a.link2_length_m),
            j_over_r: [0, 1].map(|i| drives[i].inertia_kgm2 / drives[i].radius_m),
            cv_over_r: [0, 1].map(|i| drives[i].damping_nms / drives[i].radius_m),
        }
    }

    /// The drives used for the motor torques.
    pub fn drives(&self) -> &[Drive; 2] {
        &self.drives
    }

    /// Tensions (eq. 3) and motor torques at the state `(x, xd, xdd)`.
    pub fn loads(&self, x: Vector2<f64>, xd: Vector2<f64>, xdd: Vector2<f64>) -> Result<Loads, RobotError> {
        self.loads_fast(x, xd, xdd).map_err(|f| self.error(x, f))
    }

    /// The robot crate's error for a fault at `x`.
    fn error(&self, x: Vector2<f64>, f: Fault) -> RobotError {
        let (z1, z2) = (self.z1, self.z2);
        match f {
            Fault::Unreachable(r) => RobotError::Unreachable {
                point: x,
                distance_m: r,
                min_m: (z1 - z2).abs(),
                max_m: z1 + z2,
            },
            Fault::Singular(s) => RobotError::Singular {
                point: x,
                sin_phi2r: s,
            },
            Fault::Parallel(det) => RobotError::CablesParallel { point: x, det },
        }
    }

    /// [`FastModel::loads`] with a compact error.
    #[inline]
    pub(crate) fn loads_fast(
        &self,
        x: Vector2<f64>,
        xd: Vector2<f64>,
        xdd: Vector2<f64>,
    ) -> Result<Loads, Fault> {
        let (z1, z2) = (self.z1, self.z2);
        let dv = x - self.o;
        let r2 = dv.norm_squared();
        let r = r2.sqrt();
        if !r.is_finite() || r > z1 + z2 || r < (z1 - z2).abs() {
            return Err(Fault::Unreachable(r));
        }
        // elbow angle: cos(phi2r) from the law of cosines, sin(phi2r) with the branch's sign
        let c2r = ((r2 - z1 * z1 - z2 * z2) * self.inv_2z1z2).clamp(-1.0, 1.0);
        let s2r = self.sign * (1.0 - c2r * c2r).max(0.0).sqrt();
        if s2r.abs() < SINGULAR_SIN_PHI2R {
            return Err(Fault::Singular(s2r));
        }
        // link 1 direction: the direction of O->P rotated by -gamma,
        // cos gamma = (z1 + z2 cos phi2r)/r, sin gamma = z2 sin phi2r / r
        let inv_r2 = 1.0 / r2;
        let (cg, sg) = ((z1 + z2 * c2r) * inv_r2, z2 * s2r * inv_r2); // divided by r twice: dv/r too
        let u1 = Vector2::new(cg * dv.x + sg * dv.y, -sg * dv.x + cg * dv.y);
        // link 2 direction: u1 rotated by phi2r
        let u2 = Vector2::new(c2r * u1.x - s2r * u1.y, s2r * u1.x + c2r * u1.y);
        // J_S = [z1 perp(u1), z2 perp(u2)], det = z1 z2 (u1 x u2)
        let (j1, j2) = (Vector2::new(-u1.y, u1.x) * z1, Vector2::new(-u2.y, u2.x) * z2);
        let inv_det_j = 1.0 / cross(j1, j2);
        // J^-1 v = (cross(v, j2), cross(j1, v)) / det
        let j_inv = |v: Vector2<f64>| Vector2::new(cross(v, j2), cross(j1, v)) * inv_det_j;
        let qd = j_inv(xd);
        let qd2 = qd.component_mul(&qd);
        // Jd_S qd = -(z1 u1 phi1d^2 + z2 u2 phi2d^2)
        let jdqd = -(u1 * (z1 * qd2.x) + u2 * (z2 * qd2.y));
        let m12 = self.k12 * u1.dot(&u2); // m2 z1 zG2 cos(phi1 - phi2)
        let kv = self.k12 * cross(u2, u1); // m2 z1 zG2 sin(phi1 - phi2)
        let qdd = j_inv(xdd - jdqd);
        let grav = Vector2::new(self.g1 * u1.x, self.g2 * u2.x);
        let t_dyn = Vector2::new(
            self.m11 * qdd.x + m12 * qdd.y + kv * qd2.y,
            m12 * qdd.x + self.m22 * qdd.y - kv * qd2.x,
        ) + grav;
        // J^-T t: solve J^T f = t, i.e. (j1 . f, j2 . f) = t
        let j_inv_t =
            |t: Vector2<f64>| Vector2::new(t.x * j2.y - t.y * j1.y, -t.x * j2.x + t.y * j1.x) * inv_det_j;
        let p_e = Vector2::new(0.0, -self.mass * self.gravity);
        let rhs_static = j_inv_t(grav) - p_e;
        let rhs_dyn = self.mass * xdd + j_inv_t(t_dyn) - p_e;
        // cables
        let mut e = [Vector2::zeros(); 2];
        let mut inv_len = [0.0; 2];
        for i in 0..2 {
            let v = self.exits[i] - x;
            inv_len[i] = 1.0 / v.norm();
            e[i] = v * inv_len[i];
        }
        let det_s = cross(e[0], e[1]);
        if det_s.abs() < 1e-9 || !det_s.is_finite() {
            return Err(Fault::Parallel(det_s));
        }
        let inv_det_s = 1.0 / det_s;
        // S tau = rhs with S = [e1 e2]
        let solve = |b: Vector2<f64>| [cross(b, e[1]) * inv_det_s, cross(e[0], b) * inv_det_s];
        let tension_n = solve(rhs_dyn);
        let static_n = solve(rhs_static);
        let mut torque_nm = [0.0; 2];
        let mut torque_viscous_nm = [0.0; 2];
        let v2 = xd.norm_squared();
        for i in 0..2 {
            let ex = e[i].dot(&xd);
            let ldot = -ex;
            let lddot = (v2 - ex * ex) * inv_len[i] - e[i].dot(&xdd);
            // u = J betadd + cv betad + r tau, betad = -ldot / r, betadd = -lddot / r
            let visc = -self.cv_over_r[i] * ldot;
            torque_viscous_nm[i] = visc;
            torque_nm[i] = -self.j_over_r[i] * lddot + visc + self.drives[i].radius_m * tension_n[i];
        }
        Ok(Loads {
            tension_n,
            static_n,
            torque_nm,
            torque_viscous_nm,
        })
    }
}

/// Why the model is undefined at a point (compact; see [`FastModel::loads`] for the full error).
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) enum Fault {
    Unreachable(f64),
    Singular(f64),
    Parallel(f64),
}

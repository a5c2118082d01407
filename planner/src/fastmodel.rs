//! An independent, trigonometry-free evaluation of the inverse dynamics (docs/model.md eq. 3-4)
//! and of the rigid-cable pulley model, used by the dense verification.
//!
//! It does not reuse the planner's path coefficients nor the robot crate's matrices: from the
//! payload state `(x, xd, xdd)` it rebuilds the arm's link directions by circle intersection
//! (a robot with an arm), then
//!
//! `qd = J_S^-1 xd`, `qdd = J_S^-1 (xdd - Jd_S qd)`, `tau_arm = M_arm qdd + n(q, qd) + g(q)`,
//! `W tau = M xdd + J_S^-T tau_arm - p_E` (eq. 1-3 with `f_S = -J_S^-T tau_arm`; without an arm
//! `W tau = M xdd - p_E`),
//!
//! the tensions from the wrench (two cables: Cramer's rule; more: the exact distribution of
//! `taut_robot::distribution` within the bounds, or where none exist the minimum-norm tensions
//! about the middle of the bounds, which then leave them), and the motor torques
//! `u_i = J_i betadd_i + cv_i betad_i + r_i tau_i` with
//! `betad_i = -ldot_i / r_i`, `betadd_i = -lddot_i / r_i`,
//! `ldot_i = -e_i . xd`, `lddot_i = (|xd|^2 - (e_i . xd)^2) / l_i - e_i . xdd`.
//!
//! The same validity checks as [`Robot::dynamics`] apply (reach, `|sin phi2r| >= 1e-3`,
//! `|det S| >= 1e-9` for two cables, cables spanning the plane for more), with the same errors.
//! Agreement with [`Robot::tensions`] is tested.

use crate::actuation::Drive;
use nalgebra::Vector2;
use taut_robot::model::SINGULAR_SIN_PHI2R;
use taut_robot::{Robot, RobotError, TensionBounds};

/// Tensions and motor torques at one state, one entry per cable.
#[derive(Debug, Clone, PartialEq)]
pub struct Loads {
    /// `tau_i`, N.
    pub tension_n: Vec<f64>,
    /// Static tensions `d_i` (the tensions at rest at the same point), N.
    pub static_n: Vec<f64>,
    /// `u_i`, N m.
    pub torque_nm: Vec<f64>,
    /// Motor torque split for time scaling: `u_i = r_i d_i + visc_i + rest_i` where `visc_i` is the
    /// viscous part (scales as `1/lambda`) and `rest_i` the part scaling as `1/lambda^2`.
    pub torque_viscous_nm: Vec<f64>,
    /// The wrench the cables supply, N, and its static part (at rest at the same point).
    pub wrench_n: Vector2<f64>,
    pub static_wrench_n: Vector2<f64>,
    /// The cables' unit vectors `e_i` (the columns of `W`).
    pub unit: Vec<Vector2<f64>>,
}

impl Loads {
    /// Zeros for `m` cables.
    pub fn zeros(m: usize) -> Self {
        Loads {
            tension_n: vec![0.0; m],
            static_n: vec![0.0; m],
            torque_nm: vec![0.0; m],
            torque_viscous_nm: vec![0.0; m],
            wrench_n: Vector2::zeros(),
            static_wrench_n: Vector2::zeros(),
            unit: vec![Vector2::zeros(); m],
        }
    }

    /// The largest `mu = 1/lambda` in `(0, 1]` up to which the wrench stays inside the zonotope of
    /// tensions in `[lo, hi]` when the motion is slowed down by `lambda` (the static part stays,
    /// the rest scales by `mu^2`), by the facet test: each facet normal `n_j = perp(e_j)` bounds
    /// `n_j . w` between `-h(-n_j)` and `h(n_j)`, `h(n) = sum_i (n . e_i) mid + r |n . e_i|`. `None`
    /// if the static wrench alone leaves it.
    pub fn facet_rate(&self, lo: f64, hi: f64) -> Option<f64> {
        let (mid, r) = (0.5 * (lo + hi), 0.5 * (hi - lo));
        let dynamic = self.wrench_n - self.static_wrench_n;
        let mut mu = 1.0f64;
        for ej in &self.unit {
            let n = Vector2::new(-ej.y, ej.x);
            let (mut centre, mut half) = (0.0, 0.0);
            for ei in &self.unit {
                let d = n.dot(ei);
                centre += d * mid;
                half += r * d.abs();
            }
            let (s, v) = (n.dot(&self.static_wrench_n), n.dot(&dynamic));
            let (a, b) = (centre - half, centre + half);
            if !(s >= a && s <= b) {
                return None;
            }
            // s + v mu^2 within [a, b]
            if v > 0.0 && s + v > b {
                mu = mu.min(((b - s) / v).sqrt());
            } else if v < 0.0 && s + v < a {
                mu = mu.min(((a - s) / v).sqrt());
            }
        }
        Some(mu)
    }
}

/// The arm's constants (a robot with an arm).
#[derive(Debug, Clone, PartialEq)]
struct ArmConstants {
    o: Vector2<f64>,
    z1: f64,
    z2: f64,
    sign: f64,
    m11: f64,
    m22: f64,
    k12: f64,
    /// Gravity torques `g_k = gc_k cos(phi_k) + gs_k sin(phi_k)`.
    g1c: f64,
    g1s: f64,
    g2c: f64,
    g2s: f64,
    inv_2z1z2: f64,
}

/// Precomputed constants of the model.
#[derive(Debug, Clone, PartialEq)]
pub struct FastModel {
    arm: Option<ArmConstants>,
    mass: f64,
    gravity: Vector2<f64>,
    exits: Vec<Vector2<f64>>,
    drives: Vec<Drive>,
    /// `J_i / r_i` and `cv_i / r_i`.
    j_over_r: Vec<f64>,
    cv_over_r: Vec<f64>,
    /// The robot, for the tension distribution of more than two cables.
    robot: Robot,
}

#[inline]
fn cross(a: Vector2<f64>, b: Vector2<f64>) -> f64 {
    a.x * b.y - a.y * b.x
}

impl FastModel {
    /// Constants from the robot's parameters.
    pub fn new(robot: &Robot) -> Self {
        let p = &robot.params;
        let gravity = robot.gravity();
        let arm = robot.params.arm.as_ref().map(|a| {
            let z1 = a.link1_length_m;
            let k1 = a.link1_mass_kg * a.link1_cog_m + (a.elbow_encoder_mass_kg + a.link2_mass_kg) * z1;
            // g_k = K_k (g_x sin phi_k - g_y cos phi_k)
            ArmConstants {
                o: Vector2::from(a.base_joint_m),
                z1,
                z2: a.link2_length_m,
                sign: a.elbow_branch.sign(),
                m11: a.link1_inertia_o_kgm2 + (a.elbow_encoder_mass_kg + a.link2_mass_kg) * z1 * z1,
                m22: a.link2_inertia_g_kgm2 + a.link2_mass_kg * a.link2_cog_m * a.link2_cog_m,
                k12: a.link2_mass_kg * z1 * a.link2_cog_m,
                g1c: -gravity.y * k1,
                g1s: gravity.x * k1,
                // (g m2) zG2, in the order of the earlier `g m2 zG2` (the verification's bits)
                g2c: -gravity.y * a.link2_mass_kg * a.link2_cog_m,
                g2s: gravity.x * a.link2_mass_kg * a.link2_cog_m,
                inv_2z1z2: 1.0 / (2.0 * z1 * a.link2_length_m),
            }
        });
        let drives = Drive::of(robot);
        FastModel {
            arm,
            mass: p.payload.mass_kg,
            gravity,
            exits: (0..robot.cable_count()).map(|i| robot.exit_point(i)).collect(),
            j_over_r: drives.iter().map(|d| d.inertia_kgm2 / d.radius_m).collect(),
            cv_over_r: drives.iter().map(|d| d.damping_nms / d.radius_m).collect(),
            drives,
            robot: robot.clone(),
        }
    }

    /// The drives used for the motor torques.
    pub fn drives(&self) -> &[Drive] {
        &self.drives
    }

    /// The number of cables.
    pub fn cable_count(&self) -> usize {
        self.exits.len()
    }

    /// More cables than the payload's degrees of freedom (the tensions are distributed)?
    pub fn is_redundant(&self) -> bool {
        self.robot.is_redundant()
    }

    /// A buffer for [`FastModel::loads_into`].
    pub fn loads_buffer(&self) -> Loads {
        Loads::zeros(self.cable_count())
    }

    /// Tensions (eq. 3) and motor torques at the state `(x, xd, xdd)` (with more than two
    /// cables: distributed within the robot's tension bounds).
    pub fn loads(&self, x: Vector2<f64>, xd: Vector2<f64>, xdd: Vector2<f64>) -> Result<Loads, RobotError> {
        let mut out = self.loads_buffer();
        self.loads_into(x, xd, xdd, self.robot.params.limits, &mut out)?;
        Ok(out)
    }

    /// [`FastModel::loads`] into a reused buffer, distributing within `bounds` (more than two
    /// cables).
    pub fn loads_into(
        &self,
        x: Vector2<f64>,
        xd: Vector2<f64>,
        xdd: Vector2<f64>,
        bounds: TensionBounds,
        out: &mut Loads,
    ) -> Result<(), RobotError> {
        self.loads_fast(x, xd, xdd, bounds, out)
            .map_err(|f| self.error(x, f))
    }

    /// The robot crate's error for a fault at `x`.
    fn error(&self, x: Vector2<f64>, f: Fault) -> RobotError {
        match f {
            Fault::Unreachable(r) => {
                let (z1, z2) = self.arm.as_ref().map_or((0.0, 0.0), |a| (a.z1, a.z2));
                RobotError::Unreachable {
                    point: x,
                    distance_m: r,
                    min_m: (z1 - z2).abs(),
                    max_m: z1 + z2,
                }
            }
            Fault::Singular(s) => RobotError::Singular {
                point: x,
                sin_phi2r: s,
            },
            Fault::Parallel(det) => RobotError::CablesParallel { point: x, det },
        }
    }

    /// The wrench the cables must supply at `(x, xd, xdd)` and at rest there: the arm's share
    /// (eq. 1-3) plus the payload's.
    #[inline]
    fn wrenches(
        &self,
        x: Vector2<f64>,
        xd: Vector2<f64>,
        xdd: Vector2<f64>,
    ) -> Result<(Vector2<f64>, Vector2<f64>), Fault> {
        let p_e = self.mass * self.gravity;
        let Some(a) = &self.arm else {
            return Ok((self.mass * xdd - p_e, -p_e));
        };
        let (z1, z2) = (a.z1, a.z2);
        let dv = x - a.o;
        let r2 = dv.norm_squared();
        let r = r2.sqrt();
        if !r.is_finite() || r > z1 + z2 || r < (z1 - z2).abs() {
            return Err(Fault::Unreachable(r));
        }
        // elbow angle: cos(phi2r) from the law of cosines, sin(phi2r) with the branch's sign
        let c2r = ((r2 - z1 * z1 - z2 * z2) * a.inv_2z1z2).clamp(-1.0, 1.0);
        let s2r = a.sign * (1.0 - c2r * c2r).max(0.0).sqrt();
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
        let m12 = a.k12 * u1.dot(&u2); // m2 z1 zG2 cos(phi1 - phi2)
        let kv = a.k12 * cross(u2, u1); // m2 z1 zG2 sin(phi1 - phi2)
        let qdd = j_inv(xdd - jdqd);
        let grav = Vector2::new(a.g1c * u1.x + a.g1s * u1.y, a.g2c * u2.x + a.g2s * u2.y);
        let t_dyn = Vector2::new(
            a.m11 * qdd.x + m12 * qdd.y + kv * qd2.y,
            m12 * qdd.x + a.m22 * qdd.y - kv * qd2.x,
        ) + grav;
        // J^-T t: solve J^T f = t, i.e. (j1 . f, j2 . f) = t
        let j_inv_t =
            |t: Vector2<f64>| Vector2::new(t.x * j2.y - t.y * j1.y, -t.x * j2.x + t.y * j1.x) * inv_det_j;
        let rhs_static = j_inv_t(grav) - p_e;
        let rhs_dyn = self.mass * xdd + j_inv_t(t_dyn) - p_e;
        Ok((rhs_dyn, rhs_static))
    }

    /// [`FastModel::loads_into`] with a compact error.
    #[inline]
    pub(crate) fn loads_fast(
        &self,
        x: Vector2<f64>,
        xd: Vector2<f64>,
        xdd: Vector2<f64>,
        bounds: TensionBounds,
        out: &mut Loads,
    ) -> Result<(), Fault> {
        let (rhs_dyn, rhs_static) = self.wrenches(x, xd, xdd)?;
        out.wrench_n = rhs_dyn;
        out.static_wrench_n = rhs_static;
        let m = self.exits.len();
        // cables: unit vectors and inverse lengths (on the stack for up to 8 cables)
        let mut e_buf = [Vector2::zeros(); 8];
        let mut inv_buf = [0.0f64; 8];
        let mut e_vec = Vec::new();
        let mut inv_vec = Vec::new();
        let (e, inv_len): (&mut [Vector2<f64>], &mut [f64]) = if m <= 8 {
            (&mut e_buf[..m], &mut inv_buf[..m])
        } else {
            e_vec.resize(m, Vector2::zeros());
            inv_vec.resize(m, 0.0);
            (&mut e_vec[..], &mut inv_vec[..])
        };
        for i in 0..m {
            let v = self.exits[i] - x;
            inv_len[i] = 1.0 / v.norm();
            e[i] = v * inv_len[i];
            out.unit[i] = e[i];
        }
        if !self.robot.is_redundant() {
            let det_s = cross(e[0], e[1]);
            if det_s.abs() < 1e-9 || !det_s.is_finite() {
                return Err(Fault::Parallel(det_s));
            }
            let inv_det_s = 1.0 / det_s;
            // S tau = rhs with S = [e1 e2]
            let solve = |b: Vector2<f64>| [cross(b, e[1]) * inv_det_s, cross(e[0], b) * inv_det_s];
            let t = solve(rhs_dyn);
            let d = solve(rhs_static);
            out.tension_n[..2].copy_from_slice(&t);
            out.static_n[..2].copy_from_slice(&d);
        } else {
            self.distribute(x, e, rhs_dyn, bounds, &mut out.tension_n)?;
            self.distribute(x, e, rhs_static, bounds, &mut out.static_n)?;
        }
        let v2 = xd.norm_squared();
        for i in 0..m {
            let ex = e[i].dot(&xd);
            let ldot = -ex;
            let lddot = (v2 - ex * ex) * inv_len[i] - e[i].dot(&xdd);
            // u = J betadd + cv betad + r tau, betad = -ldot / r, betadd = -lddot / r
            let visc = -self.cv_over_r[i] * ldot;
            out.torque_viscous_nm[i] = visc;
            out.torque_nm[i] = -self.j_over_r[i] * lddot + visc + self.drives[i].radius_m * out.tension_n[i];
        }
        Ok(())
    }

    /// Tensions within `bounds` giving the wrench `w` at `x` (exact distribution), or where none
    /// exist the minimum-norm ones about the middle of the bounds, `T_mid + W^+ (w - W T_mid)`.
    fn distribute(
        &self,
        x: Vector2<f64>,
        e: &[Vector2<f64>],
        w: Vector2<f64>,
        bounds: TensionBounds,
        out: &mut [f64],
    ) -> Result<(), Fault> {
        match self
            .robot
            .distribute_exact_within(x, w, bounds.min_n(), bounds.max_n())
        {
            Ok(t) => {
                out.copy_from_slice(t.as_slice());
                Ok(())
            }
            Err(taut_robot::DistributionError::Degenerate { .. }) => Err(Fault::Parallel(0.0)),
            Err(taut_robot::DistributionError::Infeasible { .. }) => {
                let mid = 0.5 * (bounds.min_n() + bounds.max_n());
                // G = W W^T, nu = G^-1 (w - mid sum u_i), T_i = mid + u_i . nu
                let (mut g00, mut g01, mut g11) = (0.0, 0.0, 0.0);
                let mut su = Vector2::zeros();
                for u in e {
                    g00 += u.x * u.x;
                    g01 += u.x * u.y;
                    g11 += u.y * u.y;
                    su += u;
                }
                let det = g00 * g11 - g01 * g01;
                if det.abs() <= 1e-18 || det.is_nan() {
                    return Err(Fault::Parallel(det));
                }
                let r = w - mid * su;
                let nu = Vector2::new(g11 * r.x - g01 * r.y, g00 * r.y - g01 * r.x) / det;
                for (o, u) in out.iter_mut().zip(e) {
                    *o = mid + u.dot(&nu);
                }
                Ok(())
            }
        }
    }
}

/// Why the model is undefined at a point (compact; see [`FastModel::loads`] for the full error).
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) enum Fault {
    Unreachable(f64),
    Singular(f64),
    Parallel(f64),
}

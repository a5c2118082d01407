//! The chain's dynamics by Lagrange, in the absolute angles `q` (f coordinates):
//!
//! `M(q) qdd + h(q, qd) + g(q) = W(q) T`,  `W = -J_c^T`
//!
//! with, over the masses `b` (each link, the payload) with their centres of mass `p_b(q)`,
//! Jacobians `J_b = dp_b/dq` and angular-velocity coordinate `k_b`:
//! `M = sum_b m_b J_b^T J_b + I_b e_kb e_kb^T`, `h = sum_b m_b J_b^T (Jd_b qd)` (only squares of
//! the rates appear: `Jd_b qd = -sum_j R(q_j) v_j qd_j^2`), `g = -sum_b m_b J_b^T g_vec`, and
//! `J_c = dl/dq` (m x f) the derivative of the cable lengths `l_i = |a_i - p_i(q)|` from the exits
//! `a_i` to the attachments `p_i`: row `i` is `-u_i^T J_pi`, `u_i` the unit vector towards the
//! exit. A cable shortens as it pulls, so the tensions' virtual work is `-T^T J_c dq`.

use super::determinacy::rank;
use super::{Chain, ChainError};
use crate::distribution::active_set::{exact_by_active_sets, MatrixColumns};
use nalgebra::{DMatrix, DVector};

/// The generalised force the cables must supply along a path `q(s)`:
/// `Q = a sdd + b sd^2 + c`, `a = M q'`, `b = M q'' + h(q, q')`, `c = g(q)`.
#[derive(Debug, Clone, PartialEq)]
pub struct JointPathForm {
    pub a: DVector<f64>,
    pub b: DVector<f64>,
    pub c: DVector<f64>,
}

impl JointPathForm {
    /// `Q` at the path speed `sd` and acceleration `sdd`.
    pub fn value(&self, sdd: f64, sd2: f64) -> DVector<f64> {
        &self.a * sdd + &self.b * sd2 + &self.c
    }
}

impl Chain {
    /// The mass matrix `M(q)` (f x f), kg m^2.
    pub fn mass_matrix(&self, q: &DVector<f64>) -> DMatrix<f64> {
        let f = self.freedom();
        let mut m = DMatrix::zeros(f, f);
        for b in &self.masses {
            let j = self.anchor_jacobian(q, &b.com);
            m += b.mass_kg * j.transpose() * j;
            if let Some(k) = b.angle {
                m[(k, k)] += b.inertia_kgm2;
            }
        }
        m
    }

    /// The velocity terms `h(q, qd)`, N m.
    pub fn velocity_terms(&self, q: &DVector<f64>, qd: &DVector<f64>) -> DVector<f64> {
        let mut h = DVector::zeros(self.freedom());
        for b in &self.masses {
            let a = self.anchor_jd_qd(q, qd, &b.com);
            h += b.mass_kg
                * self
                    .anchor_jacobian(q, &b.com)
                    .tr_mul(&DVector::from_column_slice(a.as_slice()));
        }
        h
    }

    /// The gravity terms `g(q) = dV/dq`, N m.
    pub fn gravity_terms(&self, q: &DVector<f64>) -> DVector<f64> {
        let g = DVector::from_column_slice(self.gravity.as_slice());
        let mut out = DVector::zeros(self.freedom());
        for b in &self.masses {
            out -= b.mass_kg * self.anchor_jacobian(q, &b.com).tr_mul(&g);
        }
        out
    }

    /// The potential energy `V = -sum_b m_b g_vec . p_b`, J (zero at the base joint's height).
    pub fn potential_energy(&self, q: &DVector<f64>) -> f64 {
        let o = self.base_joint();
        self.masses
            .iter()
            .map(|b| -b.mass_kg * self.gravity.dot(&(self.at(q, &b.com) - o)))
            .sum()
    }

    /// The cable lengths `|a_i - p_i(q)|`, m.
    pub fn cable_lengths(&self, q: &DVector<f64>) -> Vec<f64> {
        self.exits
            .iter()
            .zip(&self.attachments)
            .map(|(e, a)| (e - self.at(q, a)).norm())
            .collect()
    }

    /// `J_c = dl/dq` (m x f), m per rad.
    pub fn cable_jacobian(&self, q: &DVector<f64>) -> DMatrix<f64> {
        let mut out = DMatrix::zeros(self.cable_count(), self.freedom());
        for (i, (e, a)) in self.exits.iter().zip(&self.attachments).enumerate() {
            let d = e - self.at(q, a);
            let u = d / d.norm();
            let row = -self
                .anchor_jacobian(q, a)
                .tr_mul(&DVector::from_column_slice(u.as_slice()));
            out.row_mut(i).copy_from(&row.transpose());
        }
        out
    }

    /// The structure matrix `W = -J_c^T` (f x m): the generalised force of the tensions is `W T`.
    pub fn structure_matrix(&self, q: &DVector<f64>) -> DMatrix<f64> {
        -self.cable_jacobian(q).transpose()
    }

    /// The generalised force the cables must supply, `Q = M qdd + h + g`.
    pub fn generalised_force(&self, q: &DVector<f64>, qd: &DVector<f64>, qdd: &DVector<f64>) -> DVector<f64> {
        self.mass_matrix(q) * qdd + self.velocity_terms(q, qd) + self.gravity_terms(q)
    }

    /// Forward dynamics: `qdd = M^-1 (W T - h - g)` under the tensions `t`.
    pub fn acceleration(&self, q: &DVector<f64>, qd: &DVector<f64>, t: &DVector<f64>) -> DVector<f64> {
        let rhs = self.structure_matrix(q) * t - self.velocity_terms(q, qd) - self.gravity_terms(q);
        let m = self.mass_matrix(q);
        // M is symmetric positive definite for positive masses
        match m.clone().cholesky() {
            Some(c) => c.solve(&rhs),
            None => m
                .lu()
                .solve(&rhs)
                .unwrap_or_else(|| DVector::from_element(self.freedom(), f64::NAN)),
        }
    }

    /// Tensions that produce the motion: `W^-1 Q`, unique when the cables equal the freedom
    /// (whatever the bounds), else the exact distribution within `[lo, hi]` nearest their middle
    /// (the active-set solution of [`crate::distribution`]).
    pub fn inverse_dynamics(
        &self,
        q: &DVector<f64>,
        qd: &DVector<f64>,
        qdd: &DVector<f64>,
        lo: f64,
        hi: f64,
    ) -> Result<DVector<f64>, ChainError> {
        self.tensions_for(q, &self.generalised_force(q, qd, qdd), lo, hi)
    }

    /// Tensions with `W(q) T = force` ([`Chain::inverse_dynamics`]).
    pub fn tensions_for(
        &self,
        q: &DVector<f64>,
        force: &DVector<f64>,
        lo: f64,
        hi: f64,
    ) -> Result<DVector<f64>, ChainError> {
        let w = self.structure_matrix(q);
        let (r, sigma_min, _) = rank(&w);
        if r < self.freedom() {
            return Err(ChainError::Singular {
                q: Chain::q_vec(q),
                what: "the structure matrix W",
                sigma_min,
            });
        }
        if self.cable_count() == self.freedom() {
            return w.lu().solve(force).ok_or(ChainError::Singular {
                q: Chain::q_vec(q),
                what: "the structure matrix W",
                sigma_min,
            });
        }
        exact_by_active_sets(&MatrixColumns(&w), force, lo, hi)
            .map(DVector::from_vec)
            .ok_or(ChainError::Infeasible {
                q: Chain::q_vec(q),
                force: force.iter().copied().collect(),
                min_n: lo,
                max_n: hi,
            })
    }

    /// The coordinates' path derivatives `(q', q'')` for a payload path with pose derivatives
    /// `x' = dx/ds`, `x'' = d2x/ds2` in the task coordinates ([`Chain::task_dim`]: (x, y), and
    /// phi where the pose takes it), `J` the payload Jacobian's rows of them: `q' = J^+ x'`, `q'' = J^+ (x'' - Jd(q, q') q')`, exact when the path stays where the chain
    /// can go (`J` of full column rank).
    pub fn joint_path(
        &self,
        q: &DVector<f64>,
        dx: &DVector<f64>,
        ddx: &DVector<f64>,
    ) -> Result<(DVector<f64>, DVector<f64>), ChainError> {
        let d = self.task_dim();
        let j = self.payload_jacobian(q).rows(0, d).into_owned();
        if dx.len() != d || ddx.len() != d {
            return Err(ChainError::Pose(format!(
                "this chain's payload pose has {d} task coordinates, the path derivatives {} and {}",
                dx.len(),
                ddx.len()
            )));
        }
        let (r, sigma_min, _) = rank(&j);
        let singular = ChainError::Singular {
            q: Chain::q_vec(q),
            what: "the payload Jacobian",
            sigma_min,
        };
        if r < self.freedom() {
            return Err(singular);
        }
        let svd = j.svd(true, true);
        let dq = svd.solve(dx, 0.0).map_err(|_| singular.clone())?;
        let rest = ddx - self.payload_jd_qd(q, &dq).rows(0, d);
        let ddq = svd.solve(&rest, 0.0).map_err(|_| singular)?;
        Ok((dq, ddq))
    }

    /// The path form of the required generalised force along `q(s)` with derivatives `q'`, `q''`.
    pub fn path_form(&self, q: &DVector<f64>, dq: &DVector<f64>, ddq: &DVector<f64>) -> JointPathForm {
        let m = self.mass_matrix(q);
        JointPathForm {
            a: &m * dq,
            b: &m * ddq + self.velocity_terms(q, dq),
            c: self.gravity_terms(q),
        }
    }
}

//! Forward kinematics of a free rigid body: the pose whose cable lengths best match `m` measured
//! lengths, `min_q sum_i (|l_i(q)| - L_i)^2`, by Levenberg-Marquardt from a starting pose. The
//! Jacobian of the lengths is `dl/dq = -W(q)^T` (virtual work, [`super`]), so each step solves
//! `(J^T J + lambda diag(J^T J)) dq = -J^T r` (3 x 3) with `J = -W^T`, `r = l(q) - L`.
//!
//! Lengths do not determine the pose everywhere: three cables admit several assembly modes, and a
//! starting pose far from the platform's may end in a local minimum. The solution is accepted only
//! when the lengths it gives match to `tol_m` (rms) at a pose where `W` has full rank; otherwise
//! the error says by how much it missed.

use super::{Body, BodyError};
use nalgebra::{DVector, Matrix3, Vector3};

/// A forward-kinematics solution.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FkSolution {
    /// The pose `(x, y, phi)`, m and rad.
    pub pose: nalgebra::Vector3<f64>,
    /// The rms of `|l_i(pose)| - L_i`, m.
    pub residual_m: f64,
    /// Levenberg-Marquardt iterations taken.
    pub iterations: usize,
}

/// Most iterations before the forward kinematics gives up.
pub const FK_MAX_ITERATIONS: usize = 200;

impl Body<'_> {
    /// The pose whose cable lengths match `lengths_m` (one per cable, m) in the least-squares
    /// sense, from the starting pose `guess`; accepted when the rms mismatch is at most `tol_m`.
    pub fn forward_kinematics(
        &self,
        lengths_m: &[f64],
        guess: Vector3<f64>,
        tol_m: f64,
    ) -> Result<FkSolution, BodyError> {
        let m = self.cable_count();
        if lengths_m.len() != m {
            return Err(BodyError::Lengths(format!(
                "{} lengths given, the robot has {m} cables",
                lengths_m.len()
            )));
        }
        if let Some((i, l)) = lengths_m
            .iter()
            .enumerate()
            .find(|(_, l)| !(l.is_finite() && **l >= 0.0))
        {
            return Err(BodyError::Lengths(format!(
                "cable {i}'s length is {l} m: lengths must be finite and >= 0"
            )));
        }
        if tol_m.is_nan() || tol_m < 0.0 {
            return Err(BodyError::Lengths(format!(
                "the tolerance is {tol_m} m: it must be >= 0"
            )));
        }
        if !guess.iter().all(|v| v.is_finite()) {
            return Err(BodyError::Lengths("the starting pose must be finite".into()));
        }
        let residual = |q: Vector3<f64>| -> Vec<f64> {
            self.lengths(q)
                .iter()
                .zip(lengths_m)
                .map(|(l, target)| l - target)
                .collect()
        };
        let cost = |r: &[f64]| r.iter().map(|v| v * v).sum::<f64>();
        let mut q = guess;
        let mut r = residual(q);
        let mut c = cost(&r);
        let mut lambda = 1e-3;
        let mut iterations = 0;
        while iterations < FK_MAX_ITERATIONS {
            iterations += 1;
            let w = self.structure_matrix(q);
            // J = -W^T: J^T J = W W^T, J^T r = -W r
            let jtj = Matrix3::from_fn(|i, j| w.row(i).dot(&w.row(j)));
            let wr = &w * DVector::from_column_slice(&r);
            let jtr = -Vector3::new(wr[0], wr[1], wr[2]);
            if jtr.norm() <= 1e-15 * (1.0 + c.sqrt()) || c.sqrt() <= 1e-14 {
                break;
            }
            let mut improved = false;
            while lambda < 1e12 {
                let mut a = jtj;
                for k in 0..3 {
                    a[(k, k)] += lambda * jtj[(k, k)].max(1e-12);
                }
                let Some(step) = a.cholesky().map(|ch| ch.solve(&(-jtr))) else {
                    lambda *= 4.0;
                    continue;
                };
                let next = q + step;
                let rn = residual(next);
                let cn = cost(&rn);
                if cn.is_finite() && cn < c {
                    let small = step.norm() <= 1e-14 * (1.0 + q.norm());
                    q = next;
                    r = rn;
                    c = cn;
                    lambda = (lambda / 3.0).max(1e-12);
                    improved = !small;
                    break;
                }
                lambda *= 4.0;
            }
            if !improved {
                break;
            }
        }
        let residual_m = (c / m as f64).sqrt();
        if residual_m.is_nan() || residual_m > tol_m {
            return Err(BodyError::NotConverged {
                iterations,
                residual_m,
                tol_m,
            });
        }
        self.spanning_structure_matrix(q)?;
        Ok(FkSolution {
            pose: q,
            residual_m,
            iterations,
        })
    }
}

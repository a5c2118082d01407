//! The model of a point-mass payload on `m` cables in the vertical plane.
//!
//! Cable `i` leaves its exit `A_i` and is attached at the payload `P = x`; its unit vector from the
//! payload towards the exit is `u_i = (A_i - x) / |A_i - x|`. With tensions `T` the payload obeys
//! `m xdd = sum_i T_i u_i + m g` (`g = (0, -g)`), i.e. the wrench balance
//! `W(x) T = w`, `W = [u_1 ... u_m]` (2 x m), `w = m (xdd - g)`.
//! For `m = 2` the tensions are unique, `T = W^-1 w`; for `m > 2` they are not and a tension
//! distribution picks them in `[t_min, t_max]` ([`PlanarRobot::distribute`]).

use super::params::PlanarParams;
use nalgebra::{DMatrix, DVector, Vector2};

/// A planar point-mass cable robot (a validated [`PlanarParams`]).
#[derive(Debug, Clone, PartialEq)]
pub struct PlanarRobot {
    pub params: PlanarParams,
}

/// Why no tensions within the bounds balance a wrench.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum DistributionError {
    /// The structure matrix does not span the plane (all cables parallel at this point).
    #[error("point ({x:.4}, {y:.4}) m: the cables do not span the plane (rank of W < 2)", x = point.x, y = point.y)]
    Degenerate { point: Vector2<f64> },
    /// No tensions in `[t_min, t_max]` balance the wrench (the method's verdict).
    #[error("point ({x:.4}, {y:.4}) m: no tensions in [{min_n}, {max_n}] N balance the wrench ({wx:.3}, {wy:.3}) N", x = point.x, y = point.y, wx = wrench.x, wy = wrench.y)]
    Infeasible {
        point: Vector2<f64>,
        wrench: Vector2<f64>,
        min_n: f64,
        max_n: f64,
    },
}

impl PlanarRobot {
    pub fn new(params: PlanarParams) -> Self {
        PlanarRobot { params }
    }

    /// Read, validate and wrap a planar robot file.
    pub fn load(path: &std::path::Path) -> crate::Result<Self> {
        Ok(PlanarRobot::new(PlanarParams::load(path)?))
    }

    /// The number of cables `m`.
    pub fn cable_count(&self) -> usize {
        self.params.cables.len()
    }

    /// The exit `A_i`.
    pub fn exit_point(&self, i: usize) -> Vector2<f64> {
        Vector2::from(self.params.cables[i].exit_point_m)
    }

    /// Gravity as a vector, `(0, -g)`, m/s^2.
    pub fn gravity(&self) -> Vector2<f64> {
        Vector2::new(0.0, -self.params.gravity_mps2)
    }

    /// The cable lengths `|A_i - x|`, m.
    pub fn lengths(&self, x: Vector2<f64>) -> Vec<f64> {
        (0..self.cable_count())
            .map(|i| (self.exit_point(i) - x).norm())
            .collect()
    }

    /// The structure matrix `W(x) = [u_1 ... u_m]`, `u_i = (A_i - x) / |A_i - x|` (2 x m).
    pub fn structure_matrix(&self, x: Vector2<f64>) -> DMatrix<f64> {
        let m = self.cable_count();
        DMatrix::from_fn(2, m, |r, i| {
            let d = self.exit_point(i) - x;
            d[r] / d.norm()
        })
    }

    /// The wrench the cables must supply for the acceleration `xdd`: `w = m (xdd - g)`, N.
    pub fn required_wrench(&self, xdd: Vector2<f64>) -> Vector2<f64> {
        self.params.payload.mass_kg * (xdd - self.gravity())
    }

    /// Tensions `T` in `[t_min, t_max]` with `W(x) T = w`: the improved closed-form method (Pott,
    /// Bruckmann, Mikelsons, "Closed-form force distribution for parallel wire robots",
    /// Computational Kinematics 2009): `T = T_m + W^+ (w - W T_m)` with `T_m` the middle of the
    /// bounds and `W^+ = W^T (W W^T)^-1` (the tensions nearest to the middle in the 2-norm); a
    /// tension outside the bounds is fixed at the bound it violates most, its force moved to `w`,
    /// and the rest re-solved, until all are within or fewer than 2 cables are free. Exact for
    /// `m = 2` (`T = W^-1 w`); for `m > 2` it can fail where a solution exists.
    pub fn distribute(&self, x: Vector2<f64>, w: Vector2<f64>) -> Result<DVector<f64>, DistributionError> {
        let wm = self.structure_matrix(x);
        let m = wm.ncols();
        let b = self.params.limits;
        let (lo, hi) = (b.min_n(), b.max_n());
        let mid = 0.5 * (lo + hi);
        let mut t = DVector::from_element(m, mid);
        let mut free: Vec<usize> = (0..m).collect();
        let tol = 1e-9 * hi;
        loop {
            // wrench left for the free cables
            let mut rest = w;
            for i in (0..m).filter(|i| !free.contains(i)) {
                rest -= wm.column(i) * t[i];
            }
            let wf = DMatrix::from_fn(2, free.len(), |r, k| wm[(r, free[k])]);
            let gram = &wf * wf.transpose();
            let inv = gram.try_inverse().filter(|g| g.iter().all(|v| v.is_finite()));
            let Some(inv) = inv.filter(|_| free.len() >= 2) else {
                return Err(if free.len() == m {
                    DistributionError::Degenerate { point: x }
                } else {
                    DistributionError::Infeasible {
                        point: x,
                        wrench: w,
                        min_n: lo,
                        max_n: hi,
                    }
                });
            };
            let tm = DVector::from_element(free.len(), mid);
            let r = DVector::from_column_slice(rest.as_slice()) - &wf * &tm;
            let tf = tm + wf.transpose() * (inv * r);
            // the worst violation among the free cables
            let worst = (0..free.len())
                .map(|k| (k, (lo - tf[k]).max(tf[k] - hi)))
                .filter(|&(_, v)| v > tol)
                .max_by(|a, b| a.1.total_cmp(&b.1));
            match worst {
                None => {
                    for (k, &i) in free.iter().enumerate() {
                        t[i] = tf[k].clamp(lo, hi);
                    }
                    return Ok(t);
                }
                Some((k, _)) => {
                    t[free[k]] = if tf[k] < lo { lo } else { hi };
                    free.remove(k);
                }
            }
        }
    }
}

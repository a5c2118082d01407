//! Tension distribution: tensions within the bounds that give a wrench, for any number of cables.
//! The exact distribution solves the quadratic programme
//!
//! `min |T - T_mid|^2  s.t.  W(x) T = w,  t_min <= T_i <= t_max`            (QP)
//!
//! (`T_mid` the middle of the bounds), solved exactly by its active sets. Every cable is free,
//! at `t_min` or at `t_max`; for a choice `S` of the fixed ones the free tensions solve the
//! equality-constrained problem in closed form,
//!
//! `T_F = T_mid + W_F^T (W_F W_F^T)^-1 (w - W_S T_S - W_F T_mid)`           (rank W_F = 2)
//!
//! (the rank-1 case, all free cables parallel, likewise in closed form). The optimum `T*` of (QP) is
//! the candidate of its own active set (the problem restricted to that face is strictly convex and
//! `T*` is interior to the box in the free cables), and every candidate within the bounds is
//! feasible for (QP), so the feasible candidate of least cost is `T*`; if no candidate is within
//! the bounds, (QP) is infeasible. With bounds common to all cables each fixed cable costs exactly
//! `r^2`, `r = (t_max - t_min) / 2`, so a choice with `|S| r^2 >=` the best cost so far is skipped:
//! when the plain minimum-norm solution (`S` empty, the first candidate) is within the bounds it is
//! returned after one 2 x 2 solve. The cost is at most `3^m` such solves (81 for `m = 4`).
//!
//! The enumeration is written once for a structure matrix of any number of rows ([`active_set`]):
//! a point payload's unit vectors with the planar closed form above, a rigid body's 3 x m matrix
//! ([`crate::body`]) with each active set solved by the pseudo-inverse.
//!
//! Why not an interior-point solver (`clarabel`): this is exact (no iteration tolerance), needs no
//! setup per call, and for `m <= 4` costs about a microsecond, which the controller can afford at
//! every 1 kHz tick. Its cost grows as `3^m`, so above [`ENUMERATION_MAX_CABLES`] cables the same
//! QP is solved through its dual ([`Robot::distribute_dual`]): `T(nu) = clamp(T_mid + W^T nu)` for
//! the multipliers `nu` of `W T = w`, which minimise the convex, piecewise quadratic
//! `phi(nu) = sum_i h(T_mid + u_i . nu) - w . nu` (`h' = clamp`); a semismooth Newton step on
//! `grad phi = W T(nu) - w` (Jacobian `sum_free u_i u_i^T`) with a backtracking line search on `phi`,
//! a few steps of `O(m)` each. Whether any tensions exist is decided first by the zonotope's facet
//! test ([`Robot::wrench_feasible`], `O(m^2)`).

pub(crate) mod active_set;
pub mod cone;

use crate::model::Robot;
use active_set::Generators;
pub use active_set::ENUMERATION_MAX_CABLES;
use nalgebra::{DMatrix, DVector, Vector2};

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

/// `|a x b|` below this (unit vectors) counts as parallel.
const PARALLEL: f64 = 1e-12;

/// The free tensions of one active set: `T_F` minimising `sum_F (T_i - mid)^2` subject to
/// `sum_F T_i u_i = rest`, written into `out` (indexed like `free`); `None` if no tensions of the
/// free cables give `rest` (to `tol`, in N).
///
/// * rank 2: `T_i = mid + u_i . G^-1 (rest - mid sum_F u_i)`, `G = sum_F u_i u_i^T`;
/// * rank 1 (all free `u_i = s_i d`, `s_i = +-1`): `rest` must be along `d`, and
///   `T_i = mid + s_i (d . rest - mid sum_F s_j) / |F|`;
/// * no free cable: `rest` must vanish.
fn free_tensions(
    u: &[Vector2<f64>],
    free: &[usize],
    rest: Vector2<f64>,
    mid: f64,
    tol: f64,
    out: &mut [f64],
) -> bool {
    if free.is_empty() {
        return rest.norm() <= tol;
    }
    let cross = |a: Vector2<f64>, b: Vector2<f64>| a.x * b.y - a.y * b.x;
    if free.len() == 2 {
        // unique: Cramer's rule with cross products (accurate for nearly parallel cables)
        let (ua, ub) = (u[free[0]], u[free[1]]);
        let det = cross(ua, ub);
        if det.abs() > PARALLEL.sqrt() * 1e-3 {
            out[0] = cross(rest, ub) / det;
            out[1] = cross(ua, rest) / det;
            return true;
        }
    }
    let (mut g00, mut g01, mut g11) = (0.0, 0.0, 0.0);
    let mut su = Vector2::zeros();
    // det G = sum_{i<j} (u_i x u_j)^2 (Cauchy-Binet), free of the cancellation of g00 g11 - g01^2
    let mut det = 0.0;
    for (k, &i) in free.iter().enumerate() {
        let v = u[i];
        g00 += v.x * v.x;
        g01 += v.x * v.y;
        g11 += v.y * v.y;
        su += v;
        for &j in &free[..k] {
            det += cross(u[j], v).powi(2);
        }
    }
    if det > PARALLEL * (g00 + g11).powi(2).max(1.0) {
        let solve = |e: Vector2<f64>| Vector2::new(g11 * e.x - g01 * e.y, g00 * e.y - g01 * e.x) / det;
        let nu = solve(rest - mid * su);
        let mut back = Vector2::zeros();
        for (k, &i) in free.iter().enumerate() {
            out[k] = mid + u[i].dot(&nu);
            back += u[i] * out[k];
        }
        // one step of iterative refinement of W_F T_F = rest (minimum-norm correction)
        let dnu = solve(rest - back);
        for (k, &i) in free.iter().enumerate() {
            out[k] += u[i].dot(&dnu);
        }
        return true;
    }
    let d = u[free[0]];
    if (d.x * rest.y - d.y * rest.x).abs() > tol {
        return false;
    }
    let ssum: f64 = free.iter().map(|&i| u[i].dot(&d).signum()).sum();
    let shift = (d.dot(&rest) - mid * ssum) / free.len() as f64;
    for (k, &i) in free.iter().enumerate() {
        out[k] = mid + u[i].dot(&d).signum() * shift;
    }
    true
}

/// A point payload's columns: its unit vectors, each active set solved in closed form in the
/// plane ([`free_tensions`]).
impl Generators for [Vector2<f64>] {
    type Wrench = Vector2<f64>;
    fn count(&self) -> usize {
        self.len()
    }
    fn take(&self, rest: &mut Vector2<f64>, i: usize, t: f64) {
        *rest -= self[i] * t;
    }
    fn free_tensions(
        &self,
        free: &[usize],
        rest: &Vector2<f64>,
        mid: f64,
        tol: f64,
        out: &mut [f64],
    ) -> bool {
        free_tensions(self, free, *rest, mid, tol, out)
    }
}

impl Robot {
    /// The unit vectors `u_i(x)` (the columns of [`Robot::structure_matrix`]).
    pub fn unit_vectors(&self, x: Vector2<f64>) -> Vec<Vector2<f64>> {
        (0..self.cable_count())
            .map(|i| (self.exit_point(i) - x).normalize())
            .collect()
    }

    /// Do the cables fail to span the plane at `x` (all `u_i` parallel, or the payload on an
    /// exit)?
    pub fn is_degenerate(&self, x: Vector2<f64>) -> bool {
        let u = self.unit_vectors(x);
        if u.iter().any(|v| !v.iter().all(|c| c.is_finite())) {
            return true;
        }
        !u.iter()
            .any(|v| (u[0].x * v.y - u[0].y * v.x).abs() > PARALLEL.sqrt())
    }

    /// Tensions in `[t_min, t_max]` with `W(x) T = w` closest to the middle of the bounds: the
    /// exact solution of the QP `min |T - T_mid|^2 s.t. W T = w, t_min <= T <= t_max` by its
    /// active sets (see the module [`crate::distribution`]). Finds tensions wherever any
    /// exist; [`DistributionError::Infeasible`] means none do (to 1e-9 of `t_max`).
    pub fn distribute_exact(
        &self,
        x: Vector2<f64>,
        w: Vector2<f64>,
    ) -> Result<DVector<f64>, DistributionError> {
        let b = self.params.limits;
        self.distribute_exact_within(x, w, b.min_n(), b.max_n())
    }

    /// [`Robot::distribute_exact`] with other bounds `lo <= T_i <= hi` (`lo <= hi`).
    pub fn distribute_exact_within(
        &self,
        x: Vector2<f64>,
        w: Vector2<f64>,
        lo: f64,
        hi: f64,
    ) -> Result<DVector<f64>, DistributionError> {
        if self.is_degenerate(x) {
            return Err(DistributionError::Degenerate { point: x });
        }
        if self.cable_count() > ENUMERATION_MAX_CABLES {
            return self.distribute_dual(x, w, lo, hi);
        }
        let u = self.unit_vectors(x);
        match active_set::exact_by_active_sets(u.as_slice(), &w, lo, hi) {
            Some(t) => Ok(DVector::from_vec(t)),
            None => Err(DistributionError::Infeasible {
                point: x,
                wrench: w,
                min_n: lo,
                max_n: hi,
            }),
        }
    }

    /// The structure matrix `W(x) = [u_1 ... u_m]`, `u_i = (A_i - x) / |A_i - x|` (2 x m).
    pub fn structure_matrix(&self, x: Vector2<f64>) -> DMatrix<f64> {
        let m = self.cable_count();
        DMatrix::from_fn(2, m, |r, i| {
            let d = self.exit_point(i) - x;
            d[r] / d.norm()
        })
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

impl Robot {
    /// The tensions that move the payload along `(x, xd, xdd)`: the unique ones of eq. 4 when
    /// the cables span exactly the payload's freedom, else the exact distribution of the required
    /// wrench within `bounds` (`Ok(None)` where no tensions within the bounds give it). Errors: the
    /// model undefined at `x`.
    pub fn motion_tensions(
        &self,
        x: Vector2<f64>,
        xd: Vector2<f64>,
        xdd: Vector2<f64>,
        bounds: crate::TensionBounds,
    ) -> crate::Result<Option<DVector<f64>>> {
        let terms = self.dynamics(x)?;
        if !terms.redundant {
            return Ok(Some(terms.tensions(xd, xdd)));
        }
        let w = terms.required_wrench(xd, xdd);
        Ok(self
            .distribute_exact_within(x, w, bounds.min_n(), bounds.max_n())
            .ok())
    }
}

/// `h(z)` with `h' = clamp(z, lo, hi)`: `z^2 / 2` inside, continued linearly outside.
#[inline]
fn clamp_potential(z: f64, lo: f64, hi: f64) -> f64 {
    if z < lo {
        lo * z - 0.5 * lo * lo
    } else if z > hi {
        hi * z - 0.5 * hi * hi
    } else {
        0.5 * z * z
    }
}

impl Robot {
    /// The exact distribution of [`Robot::distribute_exact_within`] through the QP's dual, for any
    /// number of cables (see the module [`crate::distribution`]): `T = clamp(T_mid + W^T nu)`
    /// with `W T = w` to `1e-9` of the bounds. The facet test decides feasibility first.
    pub fn distribute_dual(
        &self,
        x: Vector2<f64>,
        w: Vector2<f64>,
        lo: f64,
        hi: f64,
    ) -> Result<DVector<f64>, DistributionError> {
        if self.is_degenerate(x) {
            return Err(DistributionError::Degenerate { point: x });
        }
        let infeasible = DistributionError::Infeasible {
            point: x,
            wrench: w,
            min_n: lo,
            max_n: hi,
        };
        if self.with_bounds_n(lo, hi).wrench_feasible(x, w, 0.0).is_err() {
            return Err(infeasible);
        }
        let u = self.unit_vectors(x);
        let mid = 0.5 * (lo + hi);
        let tol = 1e-9 * lo.abs().max(hi.abs()).max(1.0);
        let phi = |nu: Vector2<f64>| -> f64 {
            u.iter()
                .map(|ui| clamp_potential(mid + ui.dot(&nu), lo, hi))
                .sum::<f64>()
                - w.dot(&nu)
        };
        let residual = |nu: Vector2<f64>| -> Vector2<f64> {
            u.iter()
                .fold(-w, |acc, ui| acc + ui * (mid + ui.dot(&nu)).clamp(lo, hi))
        };
        // start from the unconstrained minimum-norm multipliers
        let (mut g00, mut g01, mut g11) = (0.0, 0.0, 0.0);
        let mut su = Vector2::zeros();
        for ui in &u {
            g00 += ui.x * ui.x;
            g01 += ui.x * ui.y;
            g11 += ui.y * ui.y;
            su += ui;
        }
        let det = g00 * g11 - g01 * g01;
        let r0 = w - mid * su;
        let mut nu = Vector2::new(g11 * r0.x - g01 * r0.y, g00 * r0.y - g01 * r0.x) / det;
        let scale = (hi - lo).max(1.0);
        for _ in 0..200 {
            let f = residual(nu);
            if f.norm() <= tol {
                break;
            }
            // Newton direction on the free cables (regularised), else steepest descent
            let (mut a, mut b, mut c) = (0.0, 0.0, 0.0);
            for ui in &u {
                let z = mid + ui.dot(&nu);
                if z > lo && z < hi {
                    a += ui.x * ui.x;
                    b += ui.x * ui.y;
                    c += ui.y * ui.y;
                }
            }
            let eps = 1e-12 * (a + c).max(1.0) + 1e-14;
            let (a, c) = (a + eps, c + eps);
            let det = a * c - b * b;
            let dir = if det > 1e-18 {
                -Vector2::new(c * f.x - b * f.y, a * f.y - b * f.x) / det
            } else {
                -f / scale
            };
            // backtracking on phi (convex and C1, so this descends)
            let (p0, slope) = (phi(nu), f.dot(&dir));
            let mut t = 1.0;
            let mut next = nu + dir;
            for _ in 0..60 {
                next = nu + t * dir;
                if phi(next) <= p0 + 1e-4 * t * slope {
                    break;
                }
                t *= 0.5;
            }
            nu = next;
        }
        let t: Vec<f64> = u.iter().map(|ui| (mid + ui.dot(&nu)).clamp(lo, hi)).collect();
        let back = u.iter().zip(&t).fold(-w, |acc, (ui, ti)| acc + ui * *ti);
        // on the zonotope's boundary the multipliers run off to infinity: accept the tensions when
        // they give the wrench to a relative 1e-7
        if back.norm() <= 1e-7 * scale.max(w.norm()) {
            Ok(DVector::from_vec(t))
        } else {
            Err(infeasible)
        }
    }

    /// The same robot with tension bounds `[lo, hi]` (for tests of a distribution's bounds).
    fn with_bounds_n(&self, lo: f64, hi: f64) -> Robot {
        match crate::TensionBounds::new(lo, hi) {
            Ok(b) => self.with_bounds(b),
            Err(_) => self.clone(),
        }
    }
}

//! The exact tension distribution by active sets, for a structure matrix of any size: `n` rows
//! (the payload's degrees of freedom: 2 for a point, 3 for a rigid body) and `m` columns (the
//! cables). The enumeration is written once ([`exact_by_active_sets`]); what a payload supplies is
//! its columns and the closed-form solve of one active set ([`Generators`]).

use nalgebra::{DMatrix, DVector};

/// Up to this many cables the exact distribution enumerates active sets (at most `3^m` solves,
/// 729 for 6 cables); above, a point payload's distribution solves the dual
/// (`Robot::distribute_dual`) and a rigid body is refused.
pub const ENUMERATION_MAX_CABLES: usize = 6;

/// The columns `w_i` of a structure matrix, as the enumeration needs them.
pub(crate) trait Generators {
    /// A wrench (`n` components).
    type Wrench: Clone;
    /// The number of cables `m`.
    fn count(&self) -> usize;
    /// `rest -= t w_i`.
    fn take(&self, rest: &mut Self::Wrench, i: usize, t: f64);
    /// The free tensions of one active set: `T_F` minimising `sum_F (T_i - mid)^2` subject to
    /// `sum_F T_i w_i = rest`, written into `out` (indexed like `free`); `false` if no tensions of
    /// the free cables give `rest` (to `tol`).
    fn free_tensions(&self, free: &[usize], rest: &Self::Wrench, mid: f64, tol: f64, out: &mut [f64])
        -> bool;
}

/// The exact solution of `min |T - T_mid|^2 s.t. W T = w, lo <= T_i <= hi` by its active sets
/// (the module [`crate::distribution`] gives the argument): every cable free, at `lo` or at
/// `hi`, at most `3^m` closed-form solves, a choice skipped when its fixed cables alone cost more
/// than the best so far. `None`: no tensions within the bounds give `w`.
pub(crate) fn exact_by_active_sets<G: Generators + ?Sized>(
    g: &G,
    w: &G::Wrench,
    lo: f64,
    hi: f64,
) -> Option<Vec<f64>> {
    let m = g.count();
    let mid = 0.5 * (lo + hi);
    let r2 = (0.5 * (hi - lo)).powi(2);
    let tol = 1e-9 * lo.abs().max(hi.abs()).max(1.0);
    let mut best = vec![0.0; m];
    let mut best_cost = f64::INFINITY;
    let mut state = vec![0u8; m]; // 0 free, 1 at lo, 2 at hi
    let mut free = Vec::with_capacity(m);
    let mut tf = vec![0.0; m];
    let mut rest = w.clone();
    let total = 3usize.pow(m as u32);
    for code in 0..total {
        let mut c = code;
        let mut fixed = 0usize;
        for s in state.iter_mut() {
            *s = (c % 3) as u8;
            c /= 3;
            fixed += usize::from(*s != 0);
        }
        if fixed as f64 * r2 >= best_cost {
            continue;
        }
        free.clear();
        rest.clone_from(w);
        for (i, &s) in state.iter().enumerate() {
            match s {
                0 => free.push(i),
                1 => g.take(&mut rest, i, lo),
                _ => g.take(&mut rest, i, hi),
            }
        }
        if !g.free_tensions(&free, &rest, mid, tol, &mut tf) {
            continue;
        }
        let tf = &tf[..free.len()];
        if tf.iter().any(|&t| t < lo - tol || t > hi + tol) {
            continue;
        }
        let cost = fixed as f64 * r2 + tf.iter().map(|t| (t - mid).powi(2)).sum::<f64>();
        if cost < best_cost {
            best_cost = cost;
            for (i, &s) in state.iter().enumerate() {
                best[i] = match s {
                    1 => lo,
                    2 => hi,
                    _ => 0.0,
                };
            }
            for (k, &i) in free.iter().enumerate() {
                best[i] = tf[k].clamp(lo, hi);
            }
        }
    }
    best_cost.is_finite().then_some(best)
}

/// The columns of an `n x m` structure matrix held as a matrix: the free tensions of an active set
/// are `T_F = mid + W_F^+ (rest - W_F mid)` (`W_F^+` the pseudo-inverse by the SVD, so a free set of
/// any rank is solved), accepted when `W_F T_F = rest` to `tol`.
pub(crate) struct MatrixColumns<'a>(pub &'a DMatrix<f64>);

impl Generators for MatrixColumns<'_> {
    type Wrench = DVector<f64>;

    fn count(&self) -> usize {
        self.0.ncols()
    }

    fn take(&self, rest: &mut DVector<f64>, i: usize, t: f64) {
        rest.axpy(-t, &self.0.column(i), 1.0);
    }

    fn free_tensions(
        &self,
        free: &[usize],
        rest: &DVector<f64>,
        mid: f64,
        tol: f64,
        out: &mut [f64],
    ) -> bool {
        if free.is_empty() {
            return rest.norm() <= tol;
        }
        let wf = self.0.select_columns(free);
        let b = rest - &wf * DVector::from_element(free.len(), mid);
        let svd = wf.clone().svd(true, true);
        let eps = 1e-12 * svd.singular_values.max().max(f64::MIN_POSITIVE);
        let Ok(y) = svd.solve(&b, eps) else {
            return false;
        };
        for (k, v) in y.iter().enumerate() {
            out[k] = mid + v;
        }
        let t = DVector::from_column_slice(&out[..free.len()]);
        (&wf * t - rest).norm() <= tol
    }
}

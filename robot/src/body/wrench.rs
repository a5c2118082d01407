//! The wrench-feasible set of `m` cables as the facets of a zonotope in `n` dimensions (`n = 3`
//! for a rigid body: force and moment; `n = 2` gives a point payload's slabs of
//! [`crate::wrench`]).
//!
//! `Z = { W T : T in [t_min, t_max]^m } = W T_mid + sum_i [-r, r] w_i`, `r = (t_max - t_min) / 2`.
//! Each facet of `Z` is parallel to `n - 1` of its generators (pairs of columns `w_i, w_j` in 3-D),
//! with the normal `nu` their generalised cross product (in 3-D `w_i x w_j`; in 2-D `perp(w_j)` up
//! to sign), and the support `h(nu) = nu . W T_mid + r sum_k |nu . w_k|`, so that
//!
//! `w in Z  <=>  -h(-nu) <= nu . w <= h(nu)` for every facet normal `nu`
//!
//! when the generators span the space. Along a path the required wrench is `w = a sdd + b sd^2 + c`
//! ([`BodyPathWrench`]), so each facet is one row `lo <= (nu . a) sdd + (nu . b) sd^2 + nu . c <= hi`.

use super::{Body, BodyError};
use nalgebra::{DMatrix, DVector, Vector3};

/// One facet pair (a slab) of the zonotope: `lo <= normal . w <= hi`.
#[derive(Debug, Clone, PartialEq)]
pub struct Facet {
    /// The unit normal (`n` components).
    pub normal: DVector<f64>,
    /// The `n - 1` generators (cables) the facet is parallel to.
    pub cables: Vec<usize>,
    /// `-h(-normal)` and `h(normal)`.
    pub lo: f64,
    pub hi: f64,
}

/// Two normals closer than this to (anti)parallel give the same slab.
const SAME_NORMAL: f64 = 1e-12;

/// The `n - 1` column subsets of `m` columns, in lexicographic order.
fn subsets(m: usize, k: usize) -> Vec<Vec<usize>> {
    let mut out = Vec::new();
    let mut idx: Vec<usize> = (0..k).collect();
    if k > m {
        return out;
    }
    loop {
        out.push(idx.clone());
        let Some(p) = (0..k).rev().find(|&p| idx[p] < m - k + p) else {
            return out;
        };
        idx[p] += 1;
        for q in p + 1..k {
            idx[q] = idx[q - 1] + 1;
        }
    }
}

/// The generalised cross product of the `n - 1` columns `cols` of `w` (`n` rows): component `k`
/// is `(-1)^k` times the determinant of the columns without row `k`.
fn cofactor_normal(w: &DMatrix<f64>, cols: &[usize]) -> DVector<f64> {
    let n = w.nrows();
    let sub = w.select_columns(cols);
    DVector::from_fn(n, |k, _| {
        let minor = sub.clone().remove_row(k);
        let det = if minor.nrows() == 0 {
            1.0
        } else {
            minor.determinant()
        };
        if k % 2 == 0 {
            det
        } else {
            -det
        }
    })
}

/// The slabs of the zonotope of the columns of `w` (`n x m`, `n >= 2`) with every tension in
/// `[lo, hi]`: one per distinct facet normal. Sets of `n - 1` columns that do not span a
/// hyperplane give none.
pub fn zonotope_facets(w: &DMatrix<f64>, lo: f64, hi: f64) -> Vec<Facet> {
    let (n, m) = w.shape();
    let (mid, r) = (0.5 * (lo + hi), 0.5 * (hi - lo));
    let mut out: Vec<Facet> = Vec::new();
    if n < 2 {
        return out;
    }
    for cols in subsets(m, n - 1) {
        let raw = cofactor_normal(w, &cols);
        let scale: f64 = cols.iter().map(|&i| w.column(i).norm()).product();
        let len = raw.norm();
        if len.is_nan() || len <= 1e-9 * scale {
            continue;
        }
        let normal = raw / len;
        if out
            .iter()
            .any(|f| (f.normal.dot(&normal).abs() - 1.0).abs() <= SAME_NORMAL)
        {
            continue;
        }
        let (mut centre, mut half) = (0.0, 0.0);
        for k in 0..m {
            let d = normal.dot(&w.column(k));
            centre += d * mid;
            half += r * d.abs();
        }
        out.push(Facet {
            normal,
            cables: cols,
            lo: centre - half,
            hi: centre + half,
        });
    }
    out
}

/// The wrench a rigid body needs along a path: `w = a sdd + b sd^2 + c` (N, N, N m per unit).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BodyPathWrench {
    pub a: Vector3<f64>,
    pub b: Vector3<f64>,
    pub c: Vector3<f64>,
}

/// One facet row along a path: `lo <= a sdd + b sd^2 + c <= hi`.
#[derive(Debug, Clone, PartialEq)]
pub struct BodyWrenchRow {
    /// The facet's unit normal `nu` (force and moment components).
    pub normal: Vector3<f64>,
    /// The two cables whose generators the facet is parallel to.
    pub cables: [usize; 2],
    pub a: f64,
    pub b: f64,
    pub c: f64,
    pub lo: f64,
    pub hi: f64,
}

impl BodyWrenchRow {
    /// `a sdd + b sd^2 + c`.
    pub fn value(&self, sdd: f64, sd2: f64) -> f64 {
        self.a * sdd + self.b * sd2 + self.c
    }
    /// By how much `value` leaves `[lo, hi]` (<= 0 inside).
    pub fn excess(&self, value: f64) -> f64 {
        (self.lo - value).max(value - self.hi)
    }
}

impl Body<'_> {
    /// The facet rows of the wrench-feasible set at `q` for a path whose wrench is `pw`, with the
    /// robot's tension bounds. Errors where the cables do not span the three degrees of freedom.
    pub fn wrench_rows(&self, q: Vector3<f64>, pw: &BodyPathWrench) -> Result<Vec<BodyWrenchRow>, BodyError> {
        let w = self.spanning_structure_matrix(q)?;
        let b = self.robot.limits;
        Ok(zonotope_facets(&w, b.min_n(), b.max_n())
            .into_iter()
            .map(|f| {
                let n = Vector3::new(f.normal[0], f.normal[1], f.normal[2]);
                BodyWrenchRow {
                    normal: n,
                    cables: [f.cables[0], f.cables[1]],
                    a: n.dot(&pw.a),
                    b: n.dot(&pw.b),
                    c: n.dot(&pw.c),
                    lo: f.lo,
                    hi: f.hi,
                }
            })
            .collect())
    }

    /// Is `w` in the wrench-feasible set at `q` (to `tol`)? `Err` names the most violated
    /// facet's cables and its excess.
    pub fn wrench_feasible(
        &self,
        q: Vector3<f64>,
        w: Vector3<f64>,
        tol: f64,
    ) -> Result<Result<(), ([usize; 2], f64)>, BodyError> {
        let zero = BodyPathWrench {
            a: Vector3::zeros(),
            b: Vector3::zeros(),
            c: w,
        };
        let worst = self
            .wrench_rows(q, &zero)?
            .iter()
            .map(|row| (row.cables, row.excess(row.c)))
            .filter(|&(_, e)| e > tol)
            .max_by(|a, b| a.1.total_cmp(&b.1));
        Ok(match worst {
            None => Ok(()),
            Some(v) => Err(v),
        })
    }
}

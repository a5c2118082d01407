//! copp's constraints of a [`Topp3Rows`] (all its rows, or only the kept stations of each), and
//! how far a row is from its bounds at a state (the slacks that decide which rows are kept).

use super::rows::{fail, SecondOrderRow, ThirdOrderRow, Topp3Failure, Topp3Rows};
use copp::constraints::Constraints;
use nalgebra035::DMatrix;

/// Which rows of a [`Topp3Rows`] to keep, station by station (second-, third-order kinds).
pub(super) type Keep = (Vec<Vec<bool>>, Vec<Vec<bool>>);

fn matrix(rows: &[&[f64]], n: usize) -> DMatrix<f64> {
    DMatrix::from_fn(rows.len(), n, |r, k| rows[r][k])
}

/// The runs `[r0, r1)` of `true` in `mask` (the whole grid without a mask).
fn runs(mask: Option<&[bool]>, n: usize) -> Vec<(usize, usize)> {
    let Some(m) = mask else { return vec![(0, n)] };
    let mut out = Vec::new();
    let mut start = None;
    for (k, &on) in m.iter().enumerate() {
        match (on, start) {
            (true, None) => start = Some(k),
            (false, Some(r0)) => {
                out.push((r0, k));
                start = None;
            }
            _ => {}
        }
    }
    if let Some(r0) = start {
        out.push((r0, n));
    }
    out
}

/// copp's constraints of `rows` (only the kept stations of each row with `keep`).
pub(super) fn constraints(rows: &Topp3Rows, keep: Option<&Keep>) -> Result<Constraints, Topp3Failure> {
    let s = &rows.s;
    let n = s.len();
    let mut cons = Constraints::with_capacity(1, n);
    cons.with_s(s.as_slice()).map_err(|e| fail("grid", e))?;
    cons.with_constraint_1order(rows.a_max.as_slice(), 0)
        .map_err(|e| fail("speed rows", e))?;
    // a side that is infinite everywhere is left out; a side infinite at some stations only is
    // made large there
    let side = |v: &[f64], big: f64| -> Option<Vec<f64>> {
        v.iter()
            .any(|x| x.is_finite())
            .then(|| v.iter().map(|x| if x.is_finite() { *x } else { big }).collect())
    };
    for (i, r) in rows.second.iter().enumerate() {
        for (bound, neg) in [(side(&r.hi, 1e12), false), (side(&r.lo, -1e12), true)] {
            let Some(bound) = bound else { continue };
            for (r0, r1) in runs(keep.map(|k| k.0[i].as_slice()), n) {
                let len = r1 - r0;
                let (a, b) = (matrix(&[&r.a[r0..r1]], len), matrix(&[&r.b[r0..r1]], len));
                let m = matrix(&[&bound[r0..r1]], len);
                cons.with_constraint_2order(&a.as_view(), &b.as_view(), &m.as_view(), r0, neg)
                    .map_err(|e| fail("second-order rows", e))?;
            }
        }
    }
    for (i, r) in rows.third.iter().enumerate() {
        for (bound, neg) in [(&r.hi, false), (&r.lo, true)] {
            for (r0, r1) in runs(keep.map(|k| k.1[i].as_slice()), n) {
                let len = r1 - r0;
                let (a, b, c, d) = (
                    matrix(&[&r.a[r0..r1]], len),
                    matrix(&[&r.b[r0..r1]], len),
                    matrix(&[&r.c[r0..r1]], len),
                    matrix(&[&r.d[r0..r1]], len),
                );
                let m = matrix(&[&bound[r0..r1]], len);
                cons.with_constraint_3order(
                    &a.as_view(),
                    &b.as_view(),
                    &c.as_view(),
                    &d.as_view(),
                    &m.as_view(),
                    r0,
                    neg,
                )
                .map_err(|e| fail("third-order rows", e))?;
            }
        }
    }
    Ok(cons)
}

/// How close to its bounds a row is at the state `(a, b)` of station `k`, as the smallest
/// fraction of its (scaled, O(1)) bound left: the second-order rows as they are, the third-order
/// ones in their nonlinear form with both stencils of `c`.
pub(super) fn slack2(r: &SecondOrderRow, k: usize, a: &[f64], b: &[f64]) -> f64 {
    let v = r.a[k] * a[k] + r.b[k] * b[k];
    let mut m = f64::INFINITY;
    if r.hi[k].is_finite() {
        m = m.min(r.hi[k] - v);
    }
    if r.lo[k].is_finite() {
        m = m.min(v - r.lo[k]);
    }
    m
}

pub(super) fn slack3(r: &ThirdOrderRow, k: usize, s: &[f64], a: &[f64], b: &[f64]) -> f64 {
    let n = s.len();
    let mut m = f64::INFINITY;
    for (ok, c) in [
        (
            k + 1 < n,
            if k + 1 < n {
                (b[k + 1] - b[k]) / (s[k + 1] - s[k])
            } else {
                0.0
            },
        ),
        (
            k > 0,
            if k > 0 {
                (b[k] - b[k - 1]) / (s[k] - s[k - 1])
            } else {
                0.0
            },
        ),
    ] {
        if !ok {
            continue;
        }
        let v = a[k].max(0.0).sqrt() * (r.a[k] * a[k] + r.b[k] * b[k] + r.c[k] * c + r.d[k]);
        m = m.min(r.hi[k] - v).min(v - r.lo[k]);
    }
    m
}

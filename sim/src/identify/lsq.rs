//! Linear least squares with standard errors and a rank test: `min |A theta - b|`.
//!
//! The columns are scaled to unit norm (`A = A_s D`), `A_s = U S V^T` (from the eigenvectors and
//! eigenvalues `s_k^2` of `A_s^T A_s`, well conditioned after the scaling). Singular values
//! below `RANK_TOL s_max` are dropped: the log cannot tell those combinations of parameters
//! apart. A parameter with a share above `NULL_SHARE` of its scaled coordinate in the dropped
//! directions (`sum_null V_jk^2`) is collinear with others and gets no estimate. The rest:
//! `theta = D^-1 sum_kept v_k (v_k . A_s^T b) / s_k^2`, `sigma^2 = |b - A theta|^2 / (rows - rank)`,
//! `cov = sigma^2 D^-1 (sum_kept v_k v_k^T / s_k^2) D^-1` (the `sigma^2 (A^T A)^-1` of the full
//! rank case), standard error `sqrt(cov_jj)`.

use nalgebra::{DMatrix, DVector};

/// Relative singular value below which a direction is not identifiable.
pub const RANK_TOL: f64 = 1e-6;
/// Share of a parameter in the dropped directions above which it is collinear.
pub const NULL_SHARE: f64 = 1e-2;

/// The solution.
#[derive(Debug, Clone, PartialEq)]
pub struct Solution {
    /// Estimates (`NaN` for a collinear parameter).
    pub theta: Vec<f64>,
    /// Standard errors (`NaN` for a collinear parameter).
    pub se: Vec<f64>,
    /// Collinear (in the dropped directions)?
    pub collinear: Vec<bool>,
    /// The numerical rank.
    pub rank: usize,
    /// `s_max / s_min` of the scaled columns over the kept directions.
    pub condition: f64,
    /// Root mean square residual.
    pub residual_rms: f64,
    /// The covariance `sigma^2 (A^T A)^-1` over the kept directions (`se` is the root of its
    /// diagonal; rows and columns of collinear parameters are not meaningful).
    pub cov: DMatrix<f64>,
}

/// Solve; `a` has more rows than columns (checked by the caller).
pub fn solve(a: &DMatrix<f64>, b: &DVector<f64>) -> Solution {
    let (rows, p) = a.shape();
    let d: Vec<f64> = (0..p)
        .map(|j| a.column(j).norm().max(f64::MIN_POSITIVE))
        .collect();
    let mut a_s = a.clone();
    for (j, dj) in d.iter().enumerate() {
        a_s.column_mut(j).scale_mut(1.0 / dj);
    }
    // the eigenvectors of A_s^T A_s are the right singular vectors, its eigenvalues s_k^2 (the
    // small Gram matrix: nalgebra's SVD of a tall rank-deficient matrix lost accuracy here)
    let eig = a_s.tr_mul(&a_s).symmetric_eigen();
    let s: Vec<f64> = eig.eigenvalues.iter().map(|&l| l.max(0.0).sqrt()).collect();
    let v = &eig.eigenvectors;
    let s_max = s.iter().copied().fold(0.0, f64::max);
    let kept: Vec<usize> = (0..s.len()).filter(|&k| s[k] > RANK_TOL * s_max).collect();
    let null_share: Vec<f64> = (0..p)
        .map(|j| {
            (0..s.len())
                .filter(|k| !kept.contains(k))
                .map(|k| v[(j, k)].powi(2))
                .sum()
        })
        .collect();
    // the pseudo-inverse over the kept directions, with two steps of iterative refinement on the
    // residual (the Gram matrix squares the condition number; refinement recovers the digits)
    let pinv = |rhs: &DVector<f64>| {
        let atr = a_s.tr_mul(rhs);
        let mut t = DVector::zeros(p);
        for &k in &kept {
            t += v.column(k) * (v.column(k).dot(&atr) / (s[k] * s[k]));
        }
        t
    };
    let mut theta_s = pinv(b);
    for _ in 0..2 {
        let r = b - &a_s * &theta_s;
        theta_s += pinv(&r);
    }
    let theta: Vec<f64> = (0..p).map(|j| theta_s[j] / d[j]).collect();
    let r = b - a * DVector::from_column_slice(&theta);
    let dof = rows.saturating_sub(kept.len()).max(1);
    let sigma2 = r.norm_squared() / dof as f64;
    let se: Vec<f64> = (0..p)
        .map(|j| {
            let w: f64 = kept.iter().map(|&k| (v[(j, k)] / s[k]).powi(2)).sum();
            (sigma2 * w).sqrt() / d[j]
        })
        .collect();
    let cov = DMatrix::from_fn(p, p, |i, j| {
        let w: f64 = kept.iter().map(|&k| v[(i, k)] * v[(j, k)] / (s[k] * s[k])).sum();
        sigma2 * w / (d[i] * d[j])
    });
    let collinear: Vec<bool> = null_share.iter().map(|&x| x > NULL_SHARE).collect();
    let nan_if = |v: &[f64]| -> Vec<f64> {
        v.iter()
            .zip(&collinear)
            .map(|(&x, &c)| if c { f64::NAN } else { x })
            .collect()
    };
    let s_min = kept.iter().map(|&k| s[k]).fold(f64::INFINITY, f64::min);
    Solution {
        theta: nan_if(&theta),
        se: nan_if(&se),
        collinear,
        rank: kept.len(),
        condition: s_max / s_min,
        residual_rms: (r.norm_squared() / rows.max(1) as f64).sqrt(),
        cov,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn exact_data_are_recovered_and_a_duplicate_column_is_collinear() {
        let rows = 50;
        let a = DMatrix::from_fn(rows, 3, |i, j| {
            let x = i as f64 / 7.0;
            [1.0, x.sin(), 2.0][j]
        });
        // columns 0 and 2 are parallel: only their sum is identifiable
        let b = DVector::from_fn(rows, |i, _| 3.0 * (i as f64 / 7.0).sin() + 1.0);
        let s = solve(&a, &b);
        assert_eq!(s.rank, 2);
        assert!(s.collinear[0] && s.collinear[2] && !s.collinear[1]);
        assert!((s.theta[1] - 3.0).abs() < 1e-12, "{:?}", s.theta);
        // full rank: the classic (A^T A)^-1 A^T b and its standard errors
        let a = DMatrix::from_fn(rows, 2, |i, j| [1.0, i as f64][j]);
        let b = DVector::from_fn(rows, |i, _| {
            2.0 + 0.5 * i as f64 + if i % 2 == 0 { 0.1 } else { -0.1 }
        });
        let s = solve(&a, &b);
        let ata_inv = (a.transpose() * &a).try_inverse().unwrap();
        let th = &ata_inv * a.transpose() * &b;
        let r = &b - &a * &th;
        let sig2 = r.norm_squared() / (rows - 2) as f64;
        for j in 0..2 {
            assert!((s.theta[j] - th[j]).abs() < 1e-10);
            assert!((s.se[j] - (sig2 * ata_inv[(j, j)]).sqrt()).abs() < 1e-10 * s.se[j].max(1e-3));
            for k in 0..2 {
                let want = sig2 * ata_inv[(j, k)];
                assert!(
                    (s.cov[(j, k)] - want).abs() < 1e-9 * (sig2 * ata_inv[(j, j)]).abs(),
                    "{j} {k}"
                );
            }
        }
    }
}

//! The natural C2 cubic spline through points of any dimension `D` on given knots: the
//! algorithm behind [`crate::waypoints::Spline`] (positions, `D = 2`) and the pose spline of
//! [`crate::pose_path`] (position and scaled orientation, `D = 3`).
//!
//! On `[s_j, s_{j+1}]`, with `h = s_{j+1} - s_j`, `A = s_{j+1} - s`, `B = s - s_j` and `M_j = x''(s_j)`:
//!
//! `x = M_j A^3/(6h) + M_{j+1} B^3/(6h) + (p_j/h - M_j h/6) A + (p_{j+1}/h - M_{j+1} h/6) B`,
//! `x' = -M_j A^2/(2h) + M_{j+1} B^2/(2h) - (p_j/h - M_j h/6) + (p_{j+1}/h - M_{j+1} h/6)`,
//! `x'' = (M_j A + M_{j+1} B)/h`,
//!
//! where `M_0 = M_n = 0` (natural ends) and, inside,
//! `h_{j-1} M_{j-1} + 2 (h_{j-1} + h_j) M_j + h_j M_{j+1} = 6 ((p_{j+1} - p_j)/h_j - (p_j - p_{j-1})/h_{j-1})`.

use nalgebra::SVector;

/// The second derivatives `M_j` at the knots (Thomas algorithm on the interior unknowns).
/// `knots` strictly increasing, one per point.
pub(crate) fn natural_second_derivatives<const D: usize>(
    knots: &[f64],
    p: &[SVector<f64, D>],
) -> Vec<SVector<f64, D>> {
    let n = p.len();
    let h: Vec<f64> = knots.windows(2).map(|w| w[1] - w[0]).collect();
    let mut second = vec![SVector::<f64, D>::zeros(); n];
    if n > 2 {
        let m = n - 2;
        let mut diag = vec![0.0; m];
        let mut upper = vec![0.0; m];
        let mut rhs = vec![SVector::<f64, D>::zeros(); m];
        for i in 0..m {
            let j = i + 1;
            diag[i] = 2.0 * (h[j - 1] + h[j]);
            upper[i] = h[j];
            rhs[i] = 6.0 * ((p[j + 1] - p[j]) / h[j] - (p[j] - p[j - 1]) / h[j - 1]);
        }
        for i in 1..m {
            let lower = h[i]; // coefficient of M_i in row i+1 (j = i + 1): h_{j-1} = h_i
            let f = lower / diag[i - 1];
            diag[i] -= f * upper[i - 1];
            let r = rhs[i - 1];
            rhs[i] -= r * f;
        }
        let mut sol = vec![SVector::<f64, D>::zeros(); m];
        sol[m - 1] = rhs[m - 1] / diag[m - 1];
        for i in (0..m - 1).rev() {
            sol[i] = (rhs[i] - sol[i + 1] * upper[i]) / diag[i];
        }
        second[1..(m + 1)].copy_from_slice(&sol);
    }
    second
}

/// `(x, x', x'')` at `s` on span `j`.
pub(crate) fn eval_span<const D: usize>(
    knots: &[f64],
    p: &[SVector<f64, D>],
    second: &[SVector<f64, D>],
    j: usize,
    s: f64,
) -> [SVector<f64, D>; 3] {
    let (s0, s1) = (knots[j], knots[j + 1]);
    let h = s1 - s0;
    let (a, b) = (s1 - s, s - s0);
    let (m0, m1) = (second[j], second[j + 1]);
    let c0 = p[j] / h - m0 * (h / 6.0);
    let c1 = p[j + 1] / h - m1 * (h / 6.0);
    [
        m0 * (a * a * a / (6.0 * h)) + m1 * (b * b * b / (6.0 * h)) + c0 * a + c1 * b,
        -m0 * (a * a / (2.0 * h)) + m1 * (b * b / (2.0 * h)) - c0 + c1,
        (m0 * a + m1 * b) / h,
    ]
}

/// The span containing `s` (clamped to the knots; the later span at a knot).
pub(crate) fn span_of(knots: &[f64], s: f64) -> usize {
    let n = knots.len();
    knots.partition_point(|&k| k <= s).saturating_sub(1).min(n - 2)
}

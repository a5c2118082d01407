//! The time-optimal problem between grid points (see `optimal.rs`): with `u` constant on an
//! interval of length `h`, a tension or torque `f(s) = a(s) u + b(s) x(s) + c(s)` (with `x` linear
//! in `s`) is nearly quadratic, so it passes the chord between its ends by at most `|f''| h^2 / 8`,
//! with `f'' = a'' u + b'' x_mid + 4 b' u + c''` linear in `(u, x)`. This file estimates `f''` from
//! second differences of the grid coefficients (never across a path breakpoint) and adds the
//! corrected rows `f_end - f'' h^2 / 8` within the bounds where an interval needs them.

use crate::actuation::{CableRates, Drive, TorqueCoefficients};
use crate::constraints::GridPoint;
use crate::toppra::{LinearConstraint, Problem};

/// The second-order behaviour of every constrained quantity on every interval: with `u` constant
/// on interval `k`, `f'' = A u + B x_k + C` (see the module documentation), and the quantity's
/// coefficients `(a, b, c)` at each point. Quantities: the tension rows in order, then the motor
/// torques in order.
pub(crate) struct Curvature {
    /// `(a, b, c)` per point and quantity.
    coef: Vec<Vec<[f64; 3]>>,
    /// `(A, B, C)` per interval and quantity, `None` where no stencil avoids a breakpoint.
    second: Vec<Option<Vec<[f64; 3]>>>,
}

impl Curvature {
    pub(crate) fn new(
        grid: &[GridPoint],
        rates: &[CableRates],
        drives: Option<&[Drive]>,
        s: &[f64],
        breakpoints: &[f64],
    ) -> Self {
        let n = grid.len();
        let coef: Vec<Vec<[f64; 3]>> = grid
            .iter()
            .zip(rates)
            .map(|(g, r)| {
                let mut q: Vec<[f64; 3]> = g.rows.iter().map(|row| [row.a, row.b, row.c]).collect();
                if let Some(drives) = drives {
                    for (i, d) in drives.iter().enumerate() {
                        let tc = TorqueCoefficients::new(d, &g.coeff, r, i);
                        q.push([tc.a, tc.b, tc.c]);
                    }
                }
                q
            })
            .collect();
        let quantities = coef.first().map_or(0, Vec::len);
        let is_break = |j: usize| breakpoints.contains(&s[j]);
        // second derivative estimates at interior points
        let d2: Vec<Option<Vec<[f64; 3]>>> = (0..n)
            .map(|j| {
                if j == 0 || j + 1 >= n || is_break(j) {
                    return None;
                }
                let (h0, h1) = (s[j] - s[j - 1], s[j + 1] - s[j]);
                let w = 2.0 / (h0 + h1);
                let mut out = vec![[0.0; 3]; quantities];
                for (q, o) in out.iter_mut().enumerate() {
                    for m in 0..3 {
                        let (f0, f1, f2) = (coef[j - 1][q][m], coef[j][q][m], coef[j + 1][q][m]);
                        o[m] = w * ((f2 - f1) / h1 - (f1 - f0) / h0);
                    }
                }
                Some(out)
            })
            .collect();
        let second = (0..n.saturating_sub(1))
            .map(|k| {
                let f2 = match (&d2[k], &d2[k + 1]) {
                    (Some(a), Some(b)) => a
                        .iter()
                        .zip(b)
                        .map(|(a, b)| std::array::from_fn(|c| 0.5 * (a[c] + b[c])))
                        .collect::<Vec<[f64; 3]>>(),
                    (Some(a), None) | (None, Some(a)) => a.clone(),
                    (None, None) => return None,
                };
                let h = s[k + 1] - s[k];
                let out = (0..quantities)
                    .map(|q| {
                        // f'' = a2 u + b2 (x + h u) + 4 b' u + c2
                        let db = (coef[k + 1][q][1] - coef[k][q][1]) / h;
                        [f2[q][0] + 4.0 * db + f2[q][1] * h, f2[q][1], f2[q][2]]
                    })
                    .collect();
                Some(out)
            })
            .collect();
        Curvature { coef, second }
    }

    /// `|f''| h^2 / 8` of each quantity on interval `k` at `(u, x)`, beyond its `margin`?
    pub(crate) fn needed(&self, k: usize, h: f64, u: f64, x: f64, margins: &[f64]) -> bool {
        let Some(f2) = &self.second[k] else {
            return false;
        };
        f2.iter()
            .zip(margins)
            .any(|(f, m)| (f[0] * u + f[1] * x + f[2]).abs() * h * h / 8.0 > *m)
    }

    /// The rows `f_end - f'' h^2 / 8 within the bounds` at both ends of interval `k`
    /// (`bounds[q]` of quantity `q` at the interval's start point, `(lo, hi, tag)`).
    pub(crate) fn add_rows(&self, p: &mut Problem, k: usize, h: f64, bounds: &[(f64, f64, u32)]) {
        let Some(f2) = &self.second[k] else {
            return;
        };
        let w = h * h / 8.0;
        for (q, &(lo, hi, tag)) in bounds.iter().enumerate().take(f2.len()) {
            let [a0, b0, c0] = self.coef[k][q];
            let [a1, b1, c1] = self.coef[k + 1][q];
            for (a, b, c) in [(a0, b0, c0), (a1 + 2.0 * h * b1, b1, c1)] {
                let row = LinearConstraint {
                    a: a - w * f2[q][0],
                    b: b - w * f2[q][1],
                    c: c - w * f2[q][2],
                    lo,
                    hi,
                    tag,
                };
                if row.a.is_finite() && row.b.is_finite() && row.c.is_finite() {
                    p.push_interval_constraint(k, row);
                }
            }
        }
    }
}

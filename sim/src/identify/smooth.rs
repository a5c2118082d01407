//! Smoothed differentiation: a local polynomial least-squares fit of degree [`DEGREE`]
//! (Savitzky-Golay on the samples' own times, so an uneven log is handled). At sample `k`,
//! `y(t) ~ sum_p c_p (t - t_k)^p` is fitted to the `2h + 1` samples `k - h ..= k + h`; the value is
//! `c_0`, the rate `c_1`, the second derivative `2 c_2`. A polynomial of degree [`DEGREE`] is
//! reproduced exactly: a quintic rest-to-rest segment's acceleration is then biased only by its
//! sixth derivative (zero) and the window's overlap with the next segment. Degree 4 rather than
//! 2 lets the window be wide (low noise) without the `0.07 h^2 y''''` bias a quadratic fit puts on
//! the second derivative.

use nalgebra::{SMatrix, SVector};

/// The degree of the local polynomial.
pub const DEGREE: usize = 4;
const P: usize = DEGREE + 1;

/// `(value, rate, second derivative)` of `y` at `t_eval` from the samples `(t[j], y[j])`,
/// `j` in `lo..=hi` (at least [`DEGREE`] + 1 distinct times).
pub fn local_fit(t: &[f64], y: &[f64], lo: usize, hi: usize, t_eval: f64) -> [f64; 3] {
    // scaled time keeps the normal equations well conditioned
    let span = (0.5 * (t[hi] - t[lo])).max(f64::MIN_POSITIVE);
    let mut n = SMatrix::<f64, P, P>::zeros();
    let mut r = SVector::<f64, P>::zeros();
    for j in lo..=hi {
        let s = (t[j] - t_eval) / span;
        let mut phi = SVector::<f64, P>::zeros();
        let mut pw = 1.0;
        for p in 0..P {
            phi[p] = pw;
            pw *= s;
        }
        n += phi * phi.transpose();
        r += phi * y[j];
    }
    let c = n.lu().solve(&r).unwrap_or_default();
    [c[0], c[1] / span, 2.0 * c[2] / (span * span)]
}

/// [`local_fit`] at the time `t[k]` over the samples `k - h ..= k + h` taken at `t_sample`
/// (which may differ from `t`: a torque held over an interval is placed at its middle).
pub fn at(t: &[f64], t_sample: &[f64], y: &[f64], k: usize, h: usize) -> [f64; 3] {
    local_fit(t_sample, y, k - h, k + h, t[k])
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_quartic_is_reproduced_on_uneven_times() {
        let t: Vec<f64> = (0..40)
            .map(|i| 0.001 * i as f64 + 1e-4 * (i as f64 * 1.7).sin())
            .collect();
        let f = |t: f64| 0.3 - 2.0 * t + 7.5 * t * t - 40.0 * t.powi(3) + 900.0 * t.powi(4);
        let y: Vec<f64> = t.iter().map(|&t| f(t)).collect();
        let [v, d, dd] = at(&t, &t, &y, 20, 10);
        let x = t[20];
        assert!((v - f(x)).abs() < 1e-12);
        assert!((d - (-2.0 + 15.0 * x - 120.0 * x * x + 3600.0 * x.powi(3))).abs() < 1e-8);
        assert!((dd - (15.0 - 240.0 * x + 10800.0 * x * x)).abs() < 1e-5, "{dd}");
    }
}

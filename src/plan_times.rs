//! The times at which a timed plan of duration `tf_s` is sampled for its reports: evenly spaced
//! with both ends, or at a rate with the end (a rigid body's and a chain's plans alike).

/// Most samples of a timed plan a report takes.
pub const MAX_SAMPLES: usize = 10_000_000;

/// `n >= 2` evenly spaced times over `[0, tf_s]`, both ends included.
pub fn even_times(tf_s: f64, n: usize) -> impl Iterator<Item = f64> {
    let n = n.max(2);
    (0..n).map(move |k| {
        if k + 1 == n {
            tf_s
        } else {
            tf_s * k as f64 / (n - 1) as f64
        }
    })
}

/// The times `k / rate_hz` in `[0, tf_s]`, and `tf_s` itself (at most [`MAX_SAMPLES`] of them
/// before it).
pub fn rate_times(tf_s: f64, rate_hz: f64) -> Vec<f64> {
    let n = ((tf_s * rate_hz).floor() as usize).min(MAX_SAMPLES);
    let mut t: Vec<f64> = (0..=n)
        .map(|k| k as f64 / rate_hz)
        .filter(|&t| t <= tf_s)
        .collect();
    if t.last().is_none_or(|&l| l < tf_s - 1e-12) {
        t.push(tf_s);
    }
    t
}

//! Measuring a failed tension solve in newtons: the smallest widening `delta` of the bounds,
//! `[lo - delta, hi + delta]`, for which a solver finds admissible tensions (widened by factors
//! of 4 until it does, then bisected), and the largest step along a row that stays within its
//! bounds. Both know nothing of the robot: the rigid body's and the chain's verifications use them.

/// The smallest `delta` (within `2^-40` of the bracket) for which `solve(lo - delta, hi + delta)`
/// succeeds, with its solution; `None` if no widening up to `1e6 (hi - lo)` helps.
pub fn smallest_widening<T>(
    lo: f64,
    hi: f64,
    mut solve: impl FnMut(f64, f64) -> Option<T>,
) -> Option<(T, f64)> {
    let range = (hi - lo).max(1.0);
    let (mut bad, mut good) = (0.0, 1e-6 * range);
    let mut found = None;
    while good < 1e6 * range {
        if let Some(t) = solve(lo - good, hi + good) {
            found = Some(t);
            break;
        }
        bad = good;
        good *= 4.0;
    }
    let mut t = found?;
    for _ in 0..40 {
        let mid = 0.5 * (bad + good);
        match solve(lo - mid, hi + mid) {
            Some(tm) => {
                good = mid;
                t = tm;
            }
            None => bad = mid,
        }
    }
    Some((t, good))
}

/// The largest `mu in (0, 1]` with `lo <= c + mu d <= hi` for all smaller `mu` (`None` if `c`
/// itself is outside).
pub fn largest_rate(c: f64, d: f64, lo: f64, hi: f64) -> Option<f64> {
    if !(c >= lo && c <= hi) {
        return None;
    }
    let mut mu = 1.0f64;
    if d > 0.0 && c + d > hi {
        mu = mu.min((hi - c) / d);
    }
    if d < 0.0 && c + d < lo {
        mu = mu.min((lo - c) / d);
    }
    Some(mu)
}

//! An incremental encoder that counts edges, the way a real one does: its lines sit at fixed
//! angles, and the count changes exactly when the shaft crosses a line, not by rounding the
//! angle to the nearest count.
//!
//! With resolution `res = 2 pi / counts_per_rev`, homing angle `q_home` (where the counter is
//! zeroed) and a fixed phase `phi in [0, 1)` (where the lines sit relative to the homing pose, in
//! counts), the lines are at `q_home + res (k - phi)`, `k` integer, and
//!
//! * `count(q) = floor((q - q_home) / res + phi)`, so `count(q_home) = 0`;
//! * the reading the controller gets is `q_hat = q_home + res count` (it does not know `phi`);
//! * error: `q_hat - q = res (count - x)` with `x = (q - q_home) / res`, and
//!   `count <= x + phi < count + 1` gives `q_hat - q in (res (phi - 1), res phi]`: bounded by one
//!   count, biased by `res (phi - 1/2)` on average (a real machine's homing offset).
//!
//! No hysteresis: the count is a function of the angle alone, so crossings in either direction
//! happen at the same lines. The phases come from the run's seed through their own SplitMix64
//! stream ([`encoder_phases`]), so adding them changes no noise sample of [`crate::sensors`].

use crate::rng::Rng;

/// Xor-ed into the run's seed for the phase stream ("encoders" in ASCII).
const PHASE_STREAM: u64 = 0x656E_636F_6465_7273;

/// One edge-counting encoder.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct EdgeEncoder {
    resolution_rad: f64,
    home_rad: f64,
    phase_counts: f64,
}

impl EdgeEncoder {
    /// `counts_per_rev > 0` (a validated robot-file value), homed at `home_rad`, with the lines
    /// offset by `phase_counts` in `[0, 1)` (values outside are wrapped into it).
    pub fn new(counts_per_rev: u32, home_rad: f64, phase_counts: f64) -> Self {
        EdgeEncoder {
            resolution_rad: std::f64::consts::TAU / counts_per_rev.max(1) as f64,
            home_rad,
            phase_counts: phase_counts.rem_euclid(1.0),
        }
    }

    /// `res`, rad per count.
    pub fn resolution_rad(&self) -> f64 {
        self.resolution_rad
    }

    /// `phi`, counts.
    pub fn phase_counts(&self) -> f64 {
        self.phase_counts
    }

    /// The angle of line `k`: `q_home + res (k - phi)`; the count becomes `k` there.
    pub fn line_rad(&self, k: i64) -> f64 {
        self.home_rad + self.resolution_rad * (k as f64 - self.phase_counts)
    }

    /// `count(q) = floor((q - q_home) / res + phi)`.
    pub fn count(&self, angle_rad: f64) -> i64 {
        ((angle_rad - self.home_rad) / self.resolution_rad + self.phase_counts).floor() as i64
    }

    /// The reading `q_home + res count(q)`, rad.
    pub fn read(&self, angle_rad: f64) -> f64 {
        self.home_rad + self.resolution_rad * self.count(angle_rad) as f64
    }
}

/// `n` encoder phases in `[0, 1)` drawn from `seed` (reproducible, independent of the noise
/// stream; the first `k` of `n + 1` phases are the `k` of `n`).
pub fn encoder_phases(seed: u64, n: usize) -> Vec<f64> {
    let mut rng = Rng::new(seed ^ PHASE_STREAM);
    (0..n)
        .map(|_| (rng.next_u64() >> 11) as f64 * (1.0 / (1u64 << 53) as f64))
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    fn enc(phase: f64) -> EdgeEncoder {
        EdgeEncoder::new(8192, 0.7, phase)
    }

    #[test]
    fn counts_change_exactly_at_the_lines() {
        for phase in [0.0, 0.25, 0.73, 0.999] {
            let e = enc(phase);
            let res = e.resolution_rad();
            // lines by a second route: line k sits k - phi counts from home
            for k in [-40i64, -1, 0, 1, 2, 17, 4096] {
                let line = 0.7 + (k as f64 - phase) * std::f64::consts::TAU / 8192.0;
                assert!((line - e.line_rad(k)).abs() < 1e-14);
                assert_eq!(e.count(line + 1e-9 * res), k, "just past line {k}, phase {phase}");
                assert_eq!(e.count(line - 1e-9 * res), k - 1, "just before line {k}");
            }
            assert_eq!(e.count(0.7), 0); // zero at homing
        }
    }

    #[test]
    fn monotone_sweep_counts_every_line_once_and_no_hysteresis() {
        let e = enc(0.37);
        let res = e.resolution_rad();
        // sweep up 25.3 counts in small steps, counting crossings by comparing with the lines
        let n = 25_300;
        // (the start is offset so that no sample falls on a line to rounding)
        let qs: Vec<f64> = (0..=n)
            .map(|i| 0.7 - 3.123_456_7 * res + i as f64 * 1e-3 * res)
            .collect();
        let mut lines_crossed = 0;
        let mut k_next = e.count(qs[0]) + 1;
        for w in qs.windows(2) {
            let c = e.count(w[1]);
            assert!(
                c - e.count(w[0]) <= 1 && c >= e.count(w[0]),
                "monotone, one line at a time"
            );
            while w[1] >= 0.7 + (k_next as f64 - 0.37) * res {
                lines_crossed += 1;
                k_next += 1;
            }
            assert_eq!(c - e.count(qs[0]), lines_crossed);
        }
        // floor-like: between two lines the count is constant, and it equals the number of lines
        // at or below the angle (k - phi <= x); coming back down gives the same count at every
        // angle (no hysteresis)
        let up: Vec<i64> = qs.iter().map(|&q| e.count(q)).collect();
        for (i, &q) in qs.iter().enumerate().rev() {
            assert_eq!(e.count(q), up[i]);
        }
        let x_end = (qs[n] - 0.7) / res;
        assert_eq!(up[n], (x_end + 0.37).floor() as i64);
        assert_eq!(up[n] - up[0], 25);
    }

    #[test]
    fn error_is_bounded_by_one_count() {
        let e = enc(0.81);
        let res = e.resolution_rad();
        let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
        for i in 0..100_000 {
            let q = 0.7 + (i as f64 * 0.618_033_988_7).sin() * 2.0;
            let err = (e.read(q) - q) / res;
            lo = lo.min(err);
            hi = hi.max(err);
        }
        // (phi - 1, phi], and the full range is (nearly) covered
        assert!(lo > 0.81 - 1.0 - 1e-9 && hi <= 0.81 + 1e-9, "[{lo}, {hi}]");
        assert!(hi - lo > 0.99);
    }

    #[test]
    fn phases_are_reproducible_from_the_seed() {
        let a = encoder_phases(42, 4);
        assert_eq!(a, encoder_phases(42, 4));
        assert_eq!(a[..3], encoder_phases(42, 3)[..]);
        assert_ne!(a, encoder_phases(43, 4));
        assert!(a.iter().all(|&p| (0.0..1.0).contains(&p)));
        // the first phase by a second route: SplitMix64's first output for seed ^ stream
        let z = Rng::new(42 ^ PHASE_STREAM).next_u64();
        assert_eq!(a[0], (z >> 11) as f64 / 9_007_199_254_740_992.0);
        // distinct encoders get distinct phases
        assert!(a.windows(2).all(|w| w[0] != w[1]));
    }
}

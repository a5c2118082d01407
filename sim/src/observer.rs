//! Velocity estimation: a discrete model-based alpha-beta observer, driven by the acceleration the
//! controller expects (its commanded acceleration) and corrected by a quantised position.
//!
//! Per axis, every period `T`:
//! predict `x- = x + T v + T^2/2 a`, `v- = v + T a`; correct with the innovation `r = y - x-`:
//! `x = x- + alpha r`, `v = v- + (beta / T) r`.
//! The error dynamics have the characteristic polynomial `z^2 - (2 - alpha - beta) z + (1 - alpha)`;
//! a double pole at `p = exp(-w T)` (bandwidth `w`) gives `alpha = 1 - p^2`, `beta = (1 - p)^2`.

/// An alpha-beta observer for `N` independent axes.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Observer<const N: usize> {
    alpha: f64,
    beta: f64,
    period_s: f64,
    /// Estimated position (same unit as the measurement).
    pub position: [f64; N],
    /// Estimated rate.
    pub rate: [f64; N],
}

impl<const N: usize> Observer<N> {
    /// An observer with bandwidth `bandwidth_rad_per_s` at period `period_s`, at rest at `position`.
    pub fn new(bandwidth_rad_per_s: f64, period_s: f64, position: [f64; N]) -> Self {
        let p = (-bandwidth_rad_per_s * period_s).exp();
        Observer {
            alpha: 1.0 - p * p,
            beta: (1.0 - p) * (1.0 - p),
            period_s,
            position,
            rate: [0.0; N],
        }
    }

    /// Propagate one period with the acceleration `accel` that acted during it, then correct with `measured`.
    #[inline]
    pub fn update(&mut self, accel: [f64; N], measured: [f64; N]) {
        let t = self.period_s;
        for i in 0..N {
            let xp = self.position[i] + t * self.rate[i] + 0.5 * t * t * accel[i];
            let vp = self.rate[i] + t * accel[i];
            let r = measured[i] - xp;
            self.position[i] = xp + self.alpha * r;
            self.rate[i] = vp + self.beta / t * r;
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn tracks_a_ramp_without_lag_and_converges_from_an_offset() {
        let t = 1e-3;
        let mut o = Observer::<1>::new(100.0, t, [0.01]);
        for k in 1..2000 {
            let y = 0.5 * k as f64 * t; // 0.5 m/s ramp, observer told a = 0
            o.update([0.0], [y]);
        }
        assert!((o.rate[0] - 0.5).abs() < 1e-9, "{}", o.rate[0]);
        assert!((o.position[0] - 0.5 * 1999.0 * t).abs() < 1e-9);
    }

    #[test]
    fn constant_acceleration_with_known_input_is_exact() {
        let t = 1e-3;
        let a = 3.0;
        let mut o = Observer::<1>::new(50.0, t, [0.0]);
        for k in 1..500 {
            let tk = k as f64 * t;
            o.update([a], [0.5 * a * tk * tk]);
        }
        assert!((o.rate[0] - a * 499.0 * t).abs() < 1e-9);
    }
}

//! Timing profiles `l(t)`: how the path coordinate advances in time.

use crate::quintic::Quintic;

/// A timing law for the path coordinate.
#[derive(Debug, Clone, PartialEq)]
pub enum Profile {
    /// Rest-to-rest quintic polynomial (the paper's method).
    Quintic(Quintic),
    /// A tabulated profile: piecewise-constant path acceleration between grid points
    /// (time-optimal), or a smoothed version of it.
    Table(TableProfile),
}

impl Profile {
    /// Duration, s.
    pub fn duration(&self) -> f64 {
        match self {
            Profile::Quintic(q) => q.tf_s,
            Profile::Table(t) => t.duration(),
        }
    }
    /// `(l, ld, ldd)` at `t`; at rest before 0 and after the end.
    pub fn eval(&self, t: f64) -> (f64, f64, f64) {
        match self {
            Profile::Quintic(q) => q.eval(t),
            Profile::Table(p) => p.eval(t),
        }
    }
}

/// Knots `(t_k, l_k, ld_k)` with constant acceleration on each interval:
/// `ldd_k = (ld_{k+1} - ld_k) / (t_{k+1} - t_k)`.
#[derive(Debug, Clone, PartialEq)]
pub struct TableProfile {
    pub time_s: Vec<f64>,
    pub l: Vec<f64>,
    pub ld: Vec<f64>,
    /// Acceleration on each interval (one fewer than knots).
    pub ldd: Vec<f64>,
}

impl TableProfile {
    /// Build from knots of `l` and `ld` with constant acceleration in between:
    /// `dt = 2 dl / (ld_k + ld_{k+1})`, `ldd = (ld_{k+1}^2 - ld_k^2) / (2 dl)`.
    pub fn from_speeds(l: Vec<f64>, ld: Vec<f64>) -> Self {
        let n = l.len();
        let mut time_s = Vec::with_capacity(n);
        let mut ldd = Vec::with_capacity(n.saturating_sub(1));
        time_s.push(0.0);
        for k in 0..n - 1 {
            let dl = l[k + 1] - l[k];
            let vs = ld[k] + ld[k + 1];
            let dt = if vs > 0.0 { 2.0 * dl / vs } else { 0.0 };
            time_s.push(time_s[k] + dt);
            ldd.push(if dl > 0.0 {
                (ld[k + 1] * ld[k + 1] - ld[k] * ld[k]) / (2.0 * dl)
            } else {
                0.0
            });
        }
        TableProfile { time_s, l, ld, ldd }
    }

    pub fn duration(&self) -> f64 {
        *self.time_s.last().unwrap_or(&0.0)
    }

    pub fn eval(&self, t: f64) -> (f64, f64, f64) {
        let n = self.time_s.len();
        if t <= 0.0 || n < 2 {
            return (self.l[0], self.ld[0], 0.0);
        }
        if t >= self.duration() {
            return (self.l[n - 1], self.ld[n - 1], 0.0);
        }
        let k = match self.time_s.binary_search_by(|x| x.partial_cmp(&t).unwrap()) {
            Ok(k) => k.min(n - 2),
            Err(k) => k - 1,
        };
        let dt = t - self.time_s[k];
        let a = self.ldd[k];
        (
            self.l[k] + self.ld[k] * dt + 0.5 * a * dt * dt,
            self.ld[k] + a * dt,
            a,
        )
    }
}

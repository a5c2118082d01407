//! The extent of a plot's data over its x axis (time, or the path coordinate), kept while the run
//! streams in constant memory: the minimum and maximum of every series in at most [`BUCKETS`]
//! buckets of equal width, the width doubling (neighbours merged) whenever the data outgrows them.
//! The blueprint reads it to fit each plot's y axis and to put its legend in the corner the data
//! leaves free.

/// Buckets an extent holds at most.
pub(crate) const BUCKETS: usize = 512;

/// Minimum and maximum of a plot's values per bucket of its x axis.
#[derive(Debug, Clone)]
pub(crate) struct Extent {
    x0: Option<f64>,
    /// Bucket width, in x units.
    width: f64,
    lo: Vec<f64>,
    hi: Vec<f64>,
    x_max: f64,
}

impl Default for Extent {
    fn default() -> Self {
        Extent::new(1e-3)
    }
}

impl Extent {
    /// An empty extent whose buckets start `width` wide.
    pub(crate) fn new(width: f64) -> Self {
        Extent {
            x0: None,
            width: if width.is_finite() && width > 0.0 {
                width
            } else {
                1e-3
            },
            lo: Vec::new(),
            hi: Vec::new(),
            x_max: f64::NEG_INFINITY,
        }
    }

    /// Add the values at `x` (non-finite values and x are skipped).
    pub(crate) fn push(&mut self, x: f64, values: impl IntoIterator<Item = f64>) {
        if !x.is_finite() {
            return;
        }
        let x0 = *self.x0.get_or_insert(x);
        let mut k = ((x - x0) / self.width).floor().max(0.0) as usize;
        while k >= BUCKETS {
            self.merge();
            k = ((x - x0) / self.width).floor().max(0.0) as usize;
        }
        if self.lo.len() <= k {
            self.lo.resize(k + 1, f64::INFINITY);
            self.hi.resize(k + 1, f64::NEG_INFINITY);
        }
        for v in values.into_iter().filter(|v| v.is_finite()) {
            self.lo[k] = self.lo[k].min(v);
            self.hi[k] = self.hi[k].max(v);
        }
        self.x_max = self.x_max.max(x);
    }

    /// Halve the number of buckets: neighbours merged, the width doubled.
    fn merge(&mut self) {
        let pair = |v: &[f64], f: fn(f64, f64) -> f64| -> Vec<f64> {
            v.chunks(2).map(|c| c.iter().copied().fold(c[0], f)).collect()
        };
        self.lo = pair(&self.lo, f64::min);
        self.hi = pair(&self.hi, f64::max);
        self.width *= 2.0;
    }

    /// The x axis covered: first and last x pushed.
    pub(crate) fn x_span(&self) -> Option<(f64, f64)> {
        self.x0.map(|a| (a, self.x_max.max(a)))
    }

    /// Minimum and maximum of every value, if any was finite.
    pub(crate) fn range(&self) -> Option<(f64, f64)> {
        self.window(f64::NEG_INFINITY, f64::INFINITY)
    }

    /// Minimum and maximum of the values of the buckets that overlap `[a, b]` (a superset of the
    /// values at `a <= x <= b`: never smaller than the truth).
    pub(crate) fn window(&self, a: f64, b: f64) -> Option<(f64, f64)> {
        let x0 = self.x0?;
        let mut out: Option<(f64, f64)> = None;
        for (k, (lo, hi)) in self.lo.iter().zip(&self.hi).enumerate() {
            let (ba, bb) = (x0 + k as f64 * self.width, x0 + (k + 1) as f64 * self.width);
            if bb < a || ba > b || lo > hi {
                continue;
            }
            out = Some(match out {
                None => (*lo, *hi),
                Some((l, h)) => (l.min(*lo), h.max(*hi)),
            });
        }
        out
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn windows_hold_every_value_after_merging() {
        // a sine over 10 000 ticks: far more than BUCKETS, so the buckets merge several times
        let mut e = Extent::new(1e-3);
        let f = |t: f64| (2.0 * std::f64::consts::PI * t).sin();
        let n = 10_000;
        for k in 0..=n {
            let t = k as f64 * 1e-3;
            e.push(t, [f(t), -0.5 * f(t)]);
        }
        assert_eq!(e.x_span(), Some((0.0, 10.0)));
        assert!(e.lo.len() <= BUCKETS);
        let (lo, hi) = e.range().unwrap();
        assert!((lo + 1.0).abs() < 1e-6 && (hi - 1.0).abs() < 1e-6, "{lo} {hi}");
        // the window [0.1, 0.2] s: sin rises from 0.588 to 0.951; the window never reports less
        let (wl, wh) = e.window(0.1, 0.2).unwrap();
        let (tl, th) = (0..=100)
            .map(|k| 0.1 + k as f64 * 1e-3)
            .flat_map(|t| [f(t), -0.5 * f(t)])
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), v| {
                (a.min(v), b.max(v))
            });
        assert!(wl <= tl && wh >= th, "{wl} {wh} vs {tl} {th}");
        // and not much more: buckets are 10 s / 512 * 2 wide at most
        assert!(wh <= 1.0 && wl >= -0.5 - 0.1, "{wl} {wh}");
    }

    #[test]
    fn empty_and_non_finite() {
        let mut e = Extent::default();
        assert_eq!(e.range(), None);
        e.push(f64::NAN, [1.0]);
        e.push(0.0, [f64::NAN]);
        assert_eq!(e.range(), None);
        e.push(0.5, [2.0]);
        e.push(0.7, [-1.0]);
        assert_eq!(e.range(), Some((-1.0, 2.0)));
    }
}

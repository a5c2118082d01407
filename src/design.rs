//! The runs of `taut sweep`: `--vary key=a..b:n` ranges (parsed strictly), the design (a grid or
//! Monte Carlo draws) computed from a run's index, and `--shard K/N` slices.

use crate::edit::check_key;
use taut_sim::rng::splitmix64 as splitmix;

/// Most runs of a grid.
pub const MAX_GRID_RUNS: usize = 1_000_000;
/// Most Monte Carlo samples.
pub const MAX_SAMPLES: usize = 10_000_000;

/// One `--vary key=a..b:n`.
#[derive(Debug, Clone, PartialEq)]
pub struct Vary {
    /// Dotted key in the scenario file, e.g. `overrides.payload_mass_kg`.
    pub key: String,
    pub from: f64,
    pub to: f64,
    /// Grid points (ignored in Monte Carlo mode).
    pub n: usize,
}

/// A number of a range, written as a number alone (no stray dots, no `inf`, no `nan`).
fn range_number(x: &str) -> Option<f64> {
    let x = x.trim();
    let ok = !x.is_empty()
        && !x.starts_with('.')
        && !x.ends_with('.')
        && x.chars().all(|c| c.is_ascii_digit() || "+-.eE".contains(c));
    x.parse::<f64>().ok().filter(|v| ok && v.is_finite())
}

impl std::str::FromStr for Vary {
    type Err = String;
    /// `key=a..b:n` (grid of n points from a to b; n = 1 means a) or `key=a..b` (n = 2: a and b).
    /// Monte Carlo ignores n and samples uniformly in [a, b]. Exactly one `..` separates a and b,
    /// and each is a number by itself: `300...400` is refused, not read as 300 and 0.4.
    fn from_str(s: &str) -> Result<Self, String> {
        let usage = "expected key=a..b:n, e.g. overrides.payload_mass_kg=1.5..2.5:5";
        let shown: String = s.chars().take(80).collect();
        let (key, range) = s
            .split_once('=')
            .ok_or_else(|| format!("--vary {shown:?}: {usage}"))?;
        let key = key.trim().to_string();
        check_key("--vary", &key, "controller.kp_per_s2")?;
        let (range, n) = match range.split_once(':') {
            Some((r, n)) => (
                r,
                n.trim().parse::<usize>().map_err(|_| {
                    format!("--vary {key}: n = {:?} is not a whole number; {usage}", n.trim())
                })?,
            ),
            None => (range, 2),
        };
        let parts: Vec<&str> = range.split("..").collect();
        let (from, to) = match parts.as_slice() {
            [a, b] => match (range_number(a), range_number(b)) {
                (Some(a), Some(b)) => (a, b),
                _ => {
                    return Err(format!(
                        "--vary {key}={range}: a and b must be finite numbers (such as 1.5, -2, 3e-4) around one `..`; {usage}"
                    ))
                }
            },
            _ => {
                return Err(format!(
                    "--vary {key}={range}: give the range as a..b with exactly one `..`; {usage}"
                ))
            }
        };
        if n == 0 || n > 100_000 {
            return Err(format!("--vary {key}: n = {n} must be between 1 and 100000"));
        }
        Ok(Vary { key, from, to, n })
    }
}

impl Vary {
    /// The `k`-th of its `n` grid values: `from` and `to` exactly at the ends.
    pub fn grid_value(&self, k: usize) -> f64 {
        match k {
            0 => self.from,
            k if k + 1 >= self.n => self.to,
            k => self.from + (self.to - self.from) * k as f64 / (self.n - 1) as f64,
        }
    }
}

/// `K/N`: run only the K-th (1-based) of N contiguous slices.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Shard {
    pub k: usize,
    pub n: usize,
}

impl std::str::FromStr for Shard {
    type Err = String;
    fn from_str(s: &str) -> Result<Self, String> {
        let err = || format!("--shard {s:?}: expected K/N with 1 <= K <= N, e.g. 2/8");
        let (k, n) = s.split_once('/').ok_or_else(err)?;
        let (k, n) = (
            k.trim().parse::<usize>().map_err(|_| err())?,
            n.trim().parse::<usize>().map_err(|_| err())?,
        );
        if k == 0 || n == 0 || k > n || n > MAX_SAMPLES {
            return Err(err());
        }
        Ok(Shard { k, n })
    }
}

impl Shard {
    /// The index range of this slice of `total` runs.
    pub fn range(&self, total: usize) -> std::ops::Range<usize> {
        (self.k - 1) * total / self.n..self.k * total / self.n
    }
}

/// The parameter values of every run, computed from the run's index: a grid (row-major, last key
/// fastest) or `samples` uniform draws.
#[derive(Debug, Clone, PartialEq)]
pub struct Design {
    pub vary: Vec<Vary>,
    pub samples: Option<usize>,
    pub seed: u64,
}

impl Design {
    /// Number of runs.
    pub fn len(&self) -> usize {
        match self.samples {
            Some(n) => n,
            None => self.vary.iter().map(|v| v.n).product(),
        }
    }

    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// The values of run `i`.
    pub fn values(&self, i: usize) -> Vec<f64> {
        match self.samples {
            Some(_) => self
                .vary
                .iter()
                .enumerate()
                .map(|(j, v)| {
                    let r = splitmix(self.seed ^ splitmix((i as u64) << 8 | j as u64));
                    let u = (r >> 11) as f64 / (1u64 << 53) as f64;
                    v.from + u * (v.to - v.from)
                })
                .collect(),
            None => {
                let mut rest = i;
                let mut out = vec![0.0; self.vary.len()];
                for (j, v) in self.vary.iter().enumerate().rev() {
                    out[j] = v.grid_value(rest % v.n);
                    rest /= v.n;
                }
                out
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn ranges_parse_strictly() {
        let v: Vary = "controller.kp_per_s2=300..400:2".parse().unwrap();
        assert_eq!((v.from, v.to, v.n), (300.0, 400.0, 2));
        let v: Vary = "a.b=-1e-3..-2E-3".parse().unwrap();
        assert_eq!((v.from, v.to, v.n), (-1e-3, -2e-3, 2));
        for bad in [
            "controller.kp_per_s2=300...400:2",
            "controller.kp_per_s2=300....400",
            "controller.kp_per_s2=300.. .5",
            "controller.kp_per_s2=1..2..3",
            "controller.kp_per_s2=inf..2",
            "controller.kp_per_s2=0x10..2",
        ] {
            assert!(bad.parse::<Vary>().is_err(), "{bad}");
        }
    }

    #[test]
    fn the_design_is_the_grid_computed_from_the_index() {
        let vary: Vec<Vary> = ["a.x=0..1:3", "a.y=10..20:2"]
            .iter()
            .map(|s| s.parse().unwrap())
            .collect();
        let d = Design {
            vary,
            samples: None,
            seed: 1,
        };
        assert_eq!(d.len(), 6);
        let all: Vec<Vec<f64>> = (0..6).map(|i| d.values(i)).collect();
        assert_eq!(
            all,
            [
                [0.0, 10.0],
                [0.0, 20.0],
                [0.5, 10.0],
                [0.5, 20.0],
                [1.0, 10.0],
                [1.0, 20.0]
            ]
        );
        // the end of a range is its value exactly, whatever the rounding of the steps
        let v: Vary = "a.x=0.1..0.7:7".parse().unwrap();
        assert_eq!(v.grid_value(6), 0.7);
    }
}

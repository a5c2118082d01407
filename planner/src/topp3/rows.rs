//! The plain rows of the third-order problem, its solution and failure, the station-by-station
//! scaling of the rows, and the duration of a speed profile.

use crate::jerk_profile::JerkProfile;

/// One kind of second-order row over all stations: `lo_k <= a_k A + b_k B <= hi_k` in
/// `A = sd^2`, `B = sdd` (either side may be infinite).
#[derive(Debug, Clone, PartialEq, Default)]
pub struct SecondOrderRow {
    pub a: Vec<f64>,
    pub b: Vec<f64>,
    pub lo: Vec<f64>,
    pub hi: Vec<f64>,
}

/// One kind of third-order row over all stations:
/// `lo_k <= sqrt(A) (a_k A + b_k B + c_k C + d_k) <= hi_k` with `C = sddd / sd` (`lo < 0 < hi`).
#[derive(Debug, Clone, PartialEq, Default)]
pub struct ThirdOrderRow {
    pub a: Vec<f64>,
    pub b: Vec<f64>,
    pub c: Vec<f64>,
    pub d: Vec<f64>,
    pub lo: Vec<f64>,
    pub hi: Vec<f64>,
}

/// A rest-to-rest third-order problem on stations `s`: `sd^2 <= a_max`, second- and third-order
/// rows.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Topp3Rows {
    pub s: Vec<f64>,
    pub a_max: Vec<f64>,
    pub second: Vec<SecondOrderRow>,
    pub third: Vec<ThirdOrderRow>,
}

/// The minimum-time solution of [`Topp3Rows`].
#[derive(Debug, Clone, PartialEq)]
pub struct Topp3Solution {
    pub profile: JerkProfile,
    /// `a = sd^2`, `b = sdd` at the stations.
    pub a: Vec<f64>,
    pub b: Vec<f64>,
    /// Duration after each TOPP3-LP solve, s (the coarse stages' first, see [`solve_topp3`](super::solve_topp3)).
    pub durations_s: Vec<f64>,
    /// The TOPP2 (second-order rows only) duration, s.
    pub topp2_duration_s: f64,
}

/// Why [`solve_topp3`](super::solve_topp3) failed.
#[derive(Debug, Clone, PartialEq)]
pub enum Topp3Failure {
    /// copp or Clarabel refused: the message.
    Solver(String),
    /// The solution stalls at this station (no motion can be made of it).
    Stall { index: usize },
}

/// The rows divided, station by station, by their largest finite bound `max(|lo_k|, |hi_k|)` (the
/// same feasible set): every right-hand side of the LP is then O(1), so that Clarabel's
/// feasibility tolerance, relative to the largest right-hand side, means the same for tension rows
/// in N and rate rows in N/s whatever `R` is.
pub(super) fn scaled_rows(rows: &Topp3Rows) -> Topp3Rows {
    let scale = |lo: f64, hi: f64| {
        let m = [lo, hi]
            .iter()
            .filter(|v| v.is_finite())
            .fold(0.0f64, |m, v| m.max(v.abs()));
        if m > 0.0 && m.is_finite() {
            1.0 / m
        } else {
            1.0
        }
    };
    let mut out = rows.clone();
    for r in &mut out.second {
        for k in 0..r.a.len() {
            let w = scale(r.lo[k], r.hi[k]);
            r.a[k] *= w;
            r.b[k] *= w;
            r.lo[k] *= w;
            r.hi[k] *= w;
        }
    }
    for r in &mut out.third {
        for k in 0..r.a.len() {
            let w = scale(r.lo[k], r.hi[k]);
            r.a[k] *= w;
            r.b[k] *= w;
            r.c[k] *= w;
            r.d[k] *= w;
            r.lo[k] *= w;
            r.hi[k] *= w;
        }
    }
    out
}

pub(super) fn fail(what: &str, e: impl std::fmt::Display) -> Topp3Failure {
    Topp3Failure::Solver(format!("{what}: {e}"))
}

impl Topp3Rows {
    /// The same problem on the stations `idx` only.
    pub(super) fn subset(&self, idx: &[usize]) -> Topp3Rows {
        let pick = |v: &[f64]| idx.iter().map(|&k| v[k]).collect::<Vec<f64>>();
        Topp3Rows {
            s: pick(&self.s),
            a_max: pick(&self.a_max),
            second: self
                .second
                .iter()
                .map(|r| SecondOrderRow {
                    a: pick(&r.a),
                    b: pick(&r.b),
                    lo: pick(&r.lo),
                    hi: pick(&r.hi),
                })
                .collect(),
            third: self
                .third
                .iter()
                .map(|r| ThirdOrderRow {
                    a: pick(&r.a),
                    b: pick(&r.b),
                    c: pick(&r.c),
                    d: pick(&r.d),
                    lo: pick(&r.lo),
                    hi: pick(&r.hi),
                })
                .collect(),
        }
    }
}

/// `sum 2 ds / (sd_k + sd_{k+1})`, the duration of a speed profile `a = sd^2` on `s` (exact for
/// constant acceleration between the points; a close estimate for TOPP3 profiles).
pub fn duration_of_a(s: &[f64], a: &[f64]) -> f64 {
    (0..s.len() - 1)
        .map(|k| 2.0 * (s[k + 1] - s[k]) / (a[k].max(0.0).sqrt() + a[k + 1].max(0.0).sqrt()))
        .sum()
}

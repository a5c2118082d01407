//! The third-order time-optimal path parameterisation behind the rate-limited timing, on plain
//! rows: second-order rows `lo <= a A + b B <= hi` and third-order rows
//! `sqrt(A) (j_a A + j_b B + j_c C + j_d) <= j_max` at every station, solved by `copp`'s TOPP3-LP
//! (or TOPP3-SOCP) on Clarabel. Like [`crate::toppra`], it knows nothing of the robot:
//! [`crate::rate_limited`] builds the rows from the model.

use crate::jerk_profile::JerkProfile;
use clarabel::solver::SolverStatus;
use copp::constraints::Constraints;
use copp::solver::topp2_ra::{topp2_ra, ReachSet2OptionsBuilder, Topp2ProblemBuilder};
use copp::solver::topp3_lp::{
    topp3_lp_expert, ClarabelOptionsBuilder, LinearizationModeTopp3, Topp3ProblemBuilder, Topp3Profile,
};
use copp::solver::topp3_socp::topp3_socp_expert;
use nalgebra035::DMatrix;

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
    /// Duration after each TOPP3-LP solve, s (the coarse stages' first, see [`solve_topp3`]).
    pub durations_s: Vec<f64>,
    /// The TOPP2 (second-order rows only) duration, s.
    pub topp2_duration_s: f64,
}

/// Why [`solve_topp3`] failed.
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
fn scaled_rows(rows: &Topp3Rows) -> Topp3Rows {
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

fn matrix(rows: &[&[f64]], n: usize) -> DMatrix<f64> {
    DMatrix::from_fn(rows.len(), n, |r, k| rows[r][k])
}

fn fail(what: &str, e: impl std::fmt::Display) -> Topp3Failure {
    Topp3Failure::Solver(format!("{what}: {e}"))
}

/// Minimum time by copp: TOPP2-RA on the second-order rows for the first linearisation point and
/// as the bound `a <= a_TOPP2` (every profile meeting the rows lies below it), then TOPP3-LP
/// re-linearised around its last solution (copp's `GivenFeasibleAdaptive` anchors, which keep the
/// previous solution feasible, so the duration never grows) until it changes by less than
/// `opts.tolerance`.
///
/// With `opts.coarse_factor > 1` the first linearisation point is instead the solution of the same
/// problem on every `coarse_factor`-th station (the refined ends kept whole; solved the same way,
/// recursively), carried to the fine stations exactly as its motion runs between them (constant
/// `c` per coarse interval: `b` linear, `a = a_K + 2 b_K x + c x^2`, which meets the fine
/// stations' dynamics `a_{k+1} - a_k = ds (b_k + b_{k+1})` exactly). The fine sequence then starts
/// near its limit: 3 fine solves instead of 5-6 on T1 and T2 (the coarse ones cost a tenth each).
/// If anything fails on the way, the fine sequence starts from its TOPP2 profile as without.
///
/// The first fine solve from a coarse start keeps only the rows nearly active on the carried
/// profile (`opts.prune_slack`; a third of T1's and a quarter of T2's at 1000 points), checking
/// afterwards that every row left out holds (else the whole problem is solved). Only the first
/// solve of a grid is on all its stations: the later ones re-solve only the windows around
/// stations whose rate rows were nearly active (`opts.window_slack`), the rest of the profile
/// held (a quarter of T1's stations, a fifth of T2's).
///
/// The rows are built by copp and solved by Clarabel, not on Clarabel directly: copp's assembly
/// (TOPP2-RA, linearisation, the sparse matrices) is under 1 % of the time, all the rest is
/// Clarabel's interior point, which a hand-made assembly would call with the same matrices; copp
/// also brings the stationary end intervals and the adaptive anchors.
pub fn solve_topp3(rows: &Topp3Rows, opts: &RateOptions) -> Result<Topp3Solution, Topp3Failure> {
    solve_scaled(&scaled_rows(rows), opts)
}

fn solve_scaled(rows: &Topp3Rows, opts: &RateOptions) -> Result<Topp3Solution, Topp3Failure> {
    let mut stage = Stage::new(rows)?;
    let lp = clarabel_options(opts)?;
    let coarse = coarse_indices(&rows.s, opts.coarse_factor, opts.coarse_min_points);
    if let Some(idx) = coarse {
        let sub = rows.subset(&idx);
        if let Ok(c) = solve_scaled(&sub, opts) {
            let (a, b) = carry(&sub.s, &c.a, &c.b, &rows.s);
            let presolved = if opts.prune_slack > 0.0 {
                stage.pruned_first((&a, &b), opts, &lp)
            } else {
                None
            };
            // the first fine solve anchored at the carried `a` itself (copp's `Direct`): the
            // carried profile is not a solution of the fine rows, and the adaptive anchors
            // (made for one) cost a fine solve more
            if let Ok(mut sol) = stage.iterate(a, None, presolved, opts, &lp) {
                let mut d = c.durations_s;
                d.append(&mut sol.durations_s);
                sol.durations_s = d;
                return Ok(sol);
            }
        }
    }
    let reference = stage.topp2.clone();
    stage.iterate(reference, None, None, opts, &lp)
}

/// Clarabel's settings for the LP or SOCP.
fn clarabel_options(opts: &RateOptions) -> Result<copp::solver::topp3_lp::ClarabelOptions, Topp3Failure> {
    // Clarabel's Ruiz equilibration: on for the LP (the rows mix `1/ds`-scaled jerk stencils with
    // O(1) rows; with it and the rows scaled above, the interior point takes 25-31 iterations
    // instead of 35-110, same durations to 1e-7), off for the SOCP (there it ends "AlmostSolved"
    // and wanders). Iterative refinement of the KKT solves off for the LP: it was half the time
    // (up to 10 refinement steps per solve against the 1e-13 tolerance) and moves the durations
    // by 1e-9. One thread.
    let settings = clarabel::solver::DefaultSettings::<f64> {
        verbose: false,
        equilibrate_enable: opts.solver == Topp3Solver::Lp,
        iterative_refinement_enable: opts.solver == Topp3Solver::Socp,
        max_threads: 1,
        ..Default::default()
    };
    ClarabelOptionsBuilder::with_clarabel_setting(settings)
        .allow_almost_solved(true)
        .build()
        .map_err(|e| fail("Clarabel options", e))
}

/// [`Stage::solve_window`] on each window, spliced into the current solution (zero at first):
/// `(a, b, num_stationary if the whole grid was solved)`, or `None` when a window's solve was
/// not accepted and there is an earlier solution to keep.
#[allow(clippy::too_many_arguments)]
fn run_windows(
    cons: &mut Constraints,
    n: usize,
    windows: &[(usize, usize)],
    current: &Option<(Vec<f64>, Vec<f64>)>,
    reference: &[f64],
    reference_b: Option<&[f64]>,
    have_best: bool,
    opts: &RateOptions,
    lp: &copp::solver::topp3_lp::ClarabelOptions,
    debug: bool,
) -> Result<Option<Spliced>, Topp3Failure> {
    let (mut a_new, mut b_new) = current.clone().unwrap_or_else(|| (vec![0.0; n], vec![0.0; n]));
    let mut stationary = None;
    for &(i0, i1) in windows {
        let held = |v: &[f64], k: usize| if k == 0 || k == n - 1 { 0.0 } else { v[k] };
        let boundary = match current {
            Some((a, b)) => ((held(a, i0), held(a, i1)), (held(b, i0), held(b, i1))),
            None => ((0.0, 0.0), (0.0, 0.0)),
        };
        let (prof, status) =
            Stage::solve_window(cons, (i0, i1), reference, reference_b, boundary, opts, lp, debug)?;
        let prof = match prof {
            Some(p) if status == SolverStatus::Solved || !have_best => p,
            _ if have_best => return Ok(None),
            _ => {
                return Err(fail(
                    "TOPP3-LP",
                    format!("Clarabel ended with {status:?} on the first linearisation"),
                ))
            }
        };
        if (i0, i1) == (0, n - 1) {
            stationary = Some(prof.num_stationary);
        }
        // the window's inner stations (its ends stay at the values it was held to)
        let (k0, k1) = (if i0 == 0 { 0 } else { i0 + 1 }, if i1 == n - 1 { n } else { i1 });
        a_new[k0..k1].copy_from_slice(&prof.a[k0 - i0..k1 - i0]);
        b_new[k0..k1].copy_from_slice(&prof.b[k0 - i0..k1 - i0]);
    }
    Ok(Some((a_new, b_new, stationary)))
}

/// copp's anchor of one third-order row `(j_a, j_b, j_c, j_d, j_max)` linearised adaptively at the
/// state `(a, b, c)` (copp 0.2.3, `adaptive_anchor_3order`): `amax` where the row is slack at
/// that state for every `a` (`v = j_a a + j_b b + j_c c + j_d <= 0`), else the geometric mean of
/// `a` and the `a = (j_max / v)^2` where the row becomes active, at most `amax`.
fn adaptive_anchor(row: (f64, f64, f64, f64, f64), (a, b, c): (f64, f64, f64), amax: f64) -> f64 {
    let (ja, jb, jc, jd, jmax) = row;
    if !jmax.is_finite() || !amax.is_finite() || !c.is_finite() {
        return a;
    }
    let v = ja * a + jb * b + jc * c + jd;
    if v <= 0.0 {
        return amax;
    }
    let root = jmax / v;
    if a <= 0.0 {
        (root * root).min(amax)
    } else {
        (a.sqrt() * root).min(amax)
    }
}

/// The coarse stations of [`solve_topp3`]'s first stage: both ends' refinement whole (every
/// station closer to an end than 1.5 times the largest interval), every `factor`-th station in
/// between. `None` when the coarse grid would have fewer than `min_points` stations.
fn coarse_indices(s: &[f64], factor: usize, min_points: usize) -> Option<Vec<usize>> {
    let n = s.len();
    if factor < 2 || n / factor < min_points.max(8) {
        return None;
    }
    let h = s.windows(2).fold(0.0f64, |m, w| m.max(w[1] - w[0]));
    let (first, last) = (s[0], s[n - 1]);
    let idx: Vec<usize> = (0..n)
        .filter(|&k| {
            k == 0 || k == n - 1 || s[k] - first < 1.5 * h || last - s[k] < 1.5 * h || k % factor == 0
        })
        .collect();
    (idx.len() >= min_points.max(8) && idx.len() < n).then_some(idx)
}

/// The coarse solution `(a, b)` on `sc` at the fine stations `s`, as its motion runs: constant
/// `c = (b_{K+1} - b_K) / ds_K` on each coarse interval, `b = b_K + c x`,
/// `a = a_K + 2 b_K x + c x^2` at `x = s - s_K` (floored at 0).
fn carry(sc: &[f64], ac: &[f64], bc: &[f64], s: &[f64]) -> (Vec<f64>, Vec<f64>) {
    let mut a = Vec::with_capacity(s.len());
    let mut b = Vec::with_capacity(s.len());
    let mut kk = 0;
    for &x in s {
        while kk + 2 < sc.len() && x > sc[kk + 1] {
            kk += 1;
        }
        let d = x - sc[kk];
        let c = (bc[kk + 1] - bc[kk]) / (sc[kk + 1] - sc[kk]);
        b.push(bc[kk] + c * d);
        a.push((ac[kk] + 2.0 * bc[kk] * d + c * d * d).max(0.0));
    }
    let last = s.len() - 1;
    a[0] = ac[0];
    b[0] = bc[0];
    a[last] = ac[ac.len() - 1];
    b[last] = bc[bc.len() - 1];
    (a, b)
}

impl Topp3Rows {
    /// The same problem on the stations `idx` only.
    fn subset(&self, idx: &[usize]) -> Topp3Rows {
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

/// The windows' solutions spliced in: `(a, b, num_stationary if the whole grid was solved)`.
type Spliced = (Vec<f64>, Vec<f64>, Option<(usize, usize)>);

/// A solution `(a, b, num_stationary)` on a whole grid.
type Solved = (Vec<f64>, Vec<f64>, (usize, usize));

/// Which rows of a [`Topp3Rows`] to keep, station by station (second-, third-order kinds).
type Keep = (Vec<Vec<bool>>, Vec<Vec<bool>>);

/// The runs `[r0, r1)` of `true` in `mask` (the whole grid without a mask).
fn runs(mask: Option<&[bool]>, n: usize) -> Vec<(usize, usize)> {
    let Some(m) = mask else { return vec![(0, n)] };
    let mut out = Vec::new();
    let mut start = None;
    for (k, &on) in m.iter().enumerate() {
        match (on, start) {
            (true, None) => start = Some(k),
            (false, Some(r0)) => {
                out.push((r0, k));
                start = None;
            }
            _ => {}
        }
    }
    if let Some(r0) = start {
        out.push((r0, n));
    }
    out
}

/// copp's constraints of `rows` (only the kept stations of each row with `keep`).
fn constraints(rows: &Topp3Rows, keep: Option<&Keep>) -> Result<Constraints, Topp3Failure> {
    let s = &rows.s;
    let n = s.len();
    let mut cons = Constraints::with_capacity(1, n);
    cons.with_s(s.as_slice()).map_err(|e| fail("grid", e))?;
    cons.with_constraint_1order(rows.a_max.as_slice(), 0)
        .map_err(|e| fail("speed rows", e))?;
    // a side that is infinite everywhere is left out; a side infinite at some stations only is
    // made large there
    let side = |v: &[f64], big: f64| -> Option<Vec<f64>> {
        v.iter()
            .any(|x| x.is_finite())
            .then(|| v.iter().map(|x| if x.is_finite() { *x } else { big }).collect())
    };
    for (i, r) in rows.second.iter().enumerate() {
        for (bound, neg) in [(side(&r.hi, 1e12), false), (side(&r.lo, -1e12), true)] {
            let Some(bound) = bound else { continue };
            for (r0, r1) in runs(keep.map(|k| k.0[i].as_slice()), n) {
                let len = r1 - r0;
                let (a, b) = (matrix(&[&r.a[r0..r1]], len), matrix(&[&r.b[r0..r1]], len));
                let m = matrix(&[&bound[r0..r1]], len);
                cons.with_constraint_2order(&a.as_view(), &b.as_view(), &m.as_view(), r0, neg)
                    .map_err(|e| fail("second-order rows", e))?;
            }
        }
    }
    for (i, r) in rows.third.iter().enumerate() {
        for (bound, neg) in [(&r.hi, false), (&r.lo, true)] {
            for (r0, r1) in runs(keep.map(|k| k.1[i].as_slice()), n) {
                let len = r1 - r0;
                let (a, b, c, d) = (
                    matrix(&[&r.a[r0..r1]], len),
                    matrix(&[&r.b[r0..r1]], len),
                    matrix(&[&r.c[r0..r1]], len),
                    matrix(&[&r.d[r0..r1]], len),
                );
                let m = matrix(&[&bound[r0..r1]], len);
                cons.with_constraint_3order(
                    &a.as_view(),
                    &b.as_view(),
                    &c.as_view(),
                    &d.as_view(),
                    &m.as_view(),
                    r0,
                    neg,
                )
                .map_err(|e| fail("third-order rows", e))?;
            }
        }
    }
    Ok(cons)
}

/// How close to its bounds a row is at the state `(a, b)` of station `k`, as the smallest
/// fraction of its (scaled, O(1)) bound left: the second-order rows as they are, the third-order
/// ones in their nonlinear form with both stencils of `c`.
fn slack2(r: &SecondOrderRow, k: usize, a: &[f64], b: &[f64]) -> f64 {
    let v = r.a[k] * a[k] + r.b[k] * b[k];
    let mut m = f64::INFINITY;
    if r.hi[k].is_finite() {
        m = m.min(r.hi[k] - v);
    }
    if r.lo[k].is_finite() {
        m = m.min(v - r.lo[k]);
    }
    m
}

fn slack3(r: &ThirdOrderRow, k: usize, s: &[f64], a: &[f64], b: &[f64]) -> f64 {
    let n = s.len();
    let mut m = f64::INFINITY;
    for (ok, c) in [
        (
            k + 1 < n,
            if k + 1 < n {
                (b[k + 1] - b[k]) / (s[k + 1] - s[k])
            } else {
                0.0
            },
        ),
        (
            k > 0,
            if k > 0 {
                (b[k] - b[k - 1]) / (s[k] - s[k - 1])
            } else {
                0.0
            },
        ),
    ] {
        if !ok {
            continue;
        }
        let v = a[k].max(0.0).sqrt() * (r.a[k] * a[k] + r.b[k] * b[k] + r.c[k] * c + r.d[k]);
        m = m.min(r.hi[k] - v).min(v - r.lo[k]);
    }
    m
}

/// copp's constraints of one grid, with the TOPP2 profile (and the bound `a <= a_TOPP2` set).
struct Stage {
    s: Vec<f64>,
    /// The (scaled) rows, for [`Stage::windows`] and the pruned solves.
    rows: Topp3Rows,
    third: Vec<ThirdOrderRow>,
    cons: Constraints,
    topp2: Vec<f64>,
    topp2_duration_s: f64,
}

impl Stage {
    fn new(rows: &Topp3Rows) -> Result<Stage, Topp3Failure> {
        let s = &rows.s;
        let n = s.len();
        let mut cons = constraints(rows, None)?;
        // TOPP2 on the same rows: the first linearisation point, and an upper bound on a
        let topp2 = {
            let problem = Topp2ProblemBuilder::with_constraint(&cons, (0, n - 1), (0.0, 0.0))
                .build()
                .map_err(|e| fail("TOPP2 problem", e))?;
            let o = ReachSet2OptionsBuilder::new()
                .build()
                .map_err(|e| fail("TOPP2 options", e))?;
            topp2_ra(&problem, &o).map_err(|e| fail("TOPP2-RA", e))?
        };
        let topp2_duration_s = duration_of_a(s, &topp2);
        let bound: Vec<f64> = topp2.iter().map(|v| v.max(1e-12)).collect();
        cons.amax_substitute(&bound, 0)
            .map_err(|e| fail("speed rows", e))?;
        Ok(Stage {
            s: s.clone(),
            rows: rows.clone(),
            third: rows.third.clone(),
            cons,
            topp2,
            topp2_duration_s,
        })
    }

    /// The rows within `opts.prune_slack` of a bound at `(a, b)`, station by station, widened by
    /// `opts.window_margin` (both ends of the grid kept whole).
    fn keep_mask(&self, (a, b): (&[f64], &[f64]), opts: &RateOptions) -> Keep {
        let n = self.s.len();
        let s = &self.s;
        let margin = ((opts.window_margin * n as f64).ceil() as usize).max(4);
        let widen = |near: Vec<bool>| -> Vec<bool> {
            let mut m = vec![false; n];
            for k in 0..n {
                if near[k] || k <= margin || k + margin >= n - 1 {
                    m[k.saturating_sub(margin)..(k + margin + 1).min(n)].fill(true);
                }
            }
            m
        };
        let th = opts.prune_slack;
        (
            self.rows
                .second
                .iter()
                .map(|r| widen((0..n).map(|k| slack2(r, k, a, b) <= th).collect()))
                .collect(),
            self.rows
                .third
                .iter()
                .map(|r| widen((0..n).map(|k| slack3(r, k, s, a, b) <= th).collect()))
                .collect(),
        )
    }

    /// copp's constraints with only the rows of [`Stage::keep_mask`], and that mask.
    fn pruned_constraints(
        &self,
        (a, b): (&[f64], &[f64]),
        opts: &RateOptions,
    ) -> Option<(Constraints, Keep)> {
        let keep = self.keep_mask((a, b), opts);
        let mut cons = constraints(&self.rows, Some(&keep)).ok()?;
        let bound: Vec<f64> = self.topp2.iter().map(|v| v.max(1e-12)).collect();
        cons.amax_substitute(&bound, 0).ok()?;
        Some((cons, keep))
    }

    /// Does every row left out by `keep` hold at `(a, b)` on the `windows` with half the slack
    /// it was left out with?
    fn left_out_hold(
        &self,
        keep: &Keep,
        windows: &[(usize, usize)],
        (a, b): (&[f64], &[f64]),
        opts: &RateOptions,
    ) -> bool {
        let th = 0.5 * opts.prune_slack;
        let s = &self.s;
        windows.iter().all(|&(i0, i1)| {
            (i0..=i1).all(|k| {
                self.rows
                    .second
                    .iter()
                    .zip(&keep.0)
                    .all(|(r, m)| m[k] || slack2(r, k, a, b) >= th)
                    && self
                        .rows
                        .third
                        .iter()
                        .zip(&keep.1)
                        .all(|(r, m)| m[k] || slack3(r, k, s, a, b) >= th)
            })
        })
    }

    /// The first solve of a grid from a carried coarse solution `(a, b)` with only the rows within
    /// `opts.prune_slack` of a bound at `(a, b)` ([`Stage::keep_mask`]): `(a, b, num_stationary)`,
    /// or `None` unless every row left out holds at the solution with half that slack (then the
    /// whole grid is solved as usual).
    fn pruned_first(
        &self,
        (a, b): (&[f64], &[f64]),
        opts: &RateOptions,
        lp: &copp::solver::topp3_lp::ClarabelOptions,
    ) -> Option<Solved> {
        let n = self.s.len();
        let (mut cons, keep) = self.pruned_constraints((a, b), opts)?;
        let mut reference = a.to_vec();
        let top = reference.iter().fold(0.0f64, |m, v| m.max(*v));
        for v in reference[1..n - 1].iter_mut() {
            *v = v.max(1e-12 * top);
        }
        let debug = std::env::var_os("TAUT_RATE_DEBUG").is_some();
        let (prof, status) = Stage::solve_window(
            &mut cons,
            (0, n - 1),
            &reference,
            None,
            ((0.0, 0.0), (0.0, 0.0)),
            opts,
            lp,
            debug,
        )
        .ok()?;
        let prof = prof.filter(|_| status == SolverStatus::Solved)?;
        self.left_out_hold(&keep, &[(0, n - 1)], (&prof.a, &prof.b), opts)
            .then(|| (prof.a.clone(), prof.b.clone(), prof.num_stationary))
    }

    /// One TOPP3-LP (or SOCP) on the stations `i0..=i1`, linearised around `(reference,
    /// reference_b)` there, with `a` and `b` held at `boundary` at both ends (rest, `(0, 0)`, at the
    /// path's ends: copp's stationary intervals; elsewhere the current solution's values).
    #[allow(clippy::too_many_arguments)]
    fn solve_window(
        cons: &mut Constraints,
        (i0, i1): (usize, usize),
        reference: &[f64],
        reference_b: Option<&[f64]>,
        boundary: ((f64, f64), (f64, f64)),
        opts: &RateOptions,
        lp: &copp::solver::topp3_lp::ClarabelOptions,
        debug: bool,
    ) -> Result<(Option<Topp3Profile>, SolverStatus), Topp3Failure> {
        let reference = &reference[i0..=i1];
        let builder = Topp3ProblemBuilder::with_constraint(cons, i0, reference, boundary.0, boundary.1)
            .with_num_stationary_max(1);
        let builder = match reference_b {
            Some(b) => {
                builder.with_linearization_mode(LinearizationModeTopp3::GivenFeasibleAdaptive(&b[i0..=i1]))
            }
            None => builder,
        };
        let problem = builder
            .build_with_linearization()
            .map_err(|e| fail("TOPP3 linearisation", e))?;
        let (prof, sol) = match opts.solver {
            Topp3Solver::Lp => topp3_lp_expert(&problem, lp).map_err(|e| fail("TOPP3-LP", e))?,
            Topp3Solver::Socp => topp3_socp_expert(&problem, lp).map_err(|e| fail("TOPP3-SOCP", e))?,
        };
        if debug {
            eprintln!(
                "TOPP3-LP (stations {i0}..={i1} of {}): {:?}, {} iterations, {:.4} s",
                cons.len(),
                sol.status,
                sol.iterations,
                sol.solve_time
            );
        }
        Ok((prof, sol.status))
    }

    /// Is a rate row at station `k` nearly active in the LP just solved, at its solution `(a, b)`:
    /// the row as that LP had it (linearised at copp's anchor: `reference` itself with `Direct`,
    /// copp's adaptive anchor with `reference_b`, [`adaptive_anchor`]),
    /// `(j_a + j_max h^3 / 2) a + j_b b + j_c c <= 3 j_max h / 2 - j_d` with `h = anchor^-1/2`,
    /// within `slack * j_max h` of its bound, for either stencil of `c`? Only such rows loosen when
    /// re-linearised around `(a, b)` and let the next solution move.
    fn near_active(
        &self,
        k: usize,
        (a, b): (&[f64], &[f64]),
        reference: &[f64],
        reference_b: Option<&[f64]>,
        slack: f64,
    ) -> bool {
        let n = self.s.len();
        let s = &self.s;
        if k == 0 || k + 1 >= n {
            return false;
        }
        let stencil = |v: &[f64], fwd: bool| {
            if fwd {
                (v[k + 1] - v[k]) / (s[k + 1] - s[k])
            } else {
                (v[k] - v[k - 1]) / (s[k] - s[k - 1])
            }
        };
        // the stencils the LP has at k (copp: forward on [1, n - 2), backward on (1, n - 2])
        let stencils: Vec<bool> = [(true, k + 2 < n), (false, k > 1)]
            .iter()
            .filter(|(_, ok)| *ok)
            .map(|(f, _)| *f)
            .collect();
        let amax = self.topp2[k].max(1e-12);
        for r in &self.third {
            for (sign, jmax) in [(1.0, r.hi[k]), (-1.0, -r.lo[k])] {
                if !jmax.is_finite() {
                    continue;
                }
                let row = (sign * r.a[k], sign * r.b[k], sign * r.c[k], sign * r.d[k], jmax);
                let anchor = match reference_b {
                    None => reference[k],
                    Some(rb) => stencils
                        .iter()
                        .map(|&f| adaptive_anchor(row, (reference[k], rb[k], stencil(rb, f)), amax))
                        .fold(f64::INFINITY, f64::min),
                };
                let h = 1.0 / anchor.max(1e-10).sqrt();
                for &f in &stencils {
                    let lhs = (row.0 + 0.5 * jmax * h * h * h) * a[k] + row.1 * b[k] + row.2 * stencil(b, f);
                    let rhs = 1.5 * jmax * h - row.3;
                    if rhs - lhs <= slack * jmax * h {
                        return true;
                    }
                }
            }
        }
        false
    }

    /// The windows around the flagged stations, widened by `opts.window_margin` of the stations
    /// each side and merged; `None` when they would cover most of the grid.
    fn windows(&self, flags: &[bool], opts: &RateOptions) -> Option<Vec<(usize, usize)>> {
        let n = self.s.len();
        let margin = ((opts.window_margin * n as f64).ceil() as usize).max(4);
        let mut windows: Vec<(usize, usize)> = Vec::new();
        for k in (0..n).filter(|&k| flags[k]) {
            let (lo, hi) = (k.saturating_sub(margin), (k + margin).min(n - 1));
            match windows.last_mut() {
                Some(w) if lo <= w.1 + margin => w.1 = w.1.max(hi),
                _ => windows.push((lo, hi)),
            }
        }
        let covered: usize = windows.iter().map(|w| w.1 - w.0).sum();
        ((covered as f64) < opts.window_max_fraction * n as f64).then_some(windows)
    }

    /// TOPP3-LP (or SOCP) linearised first around `(reference, reference_b)` (copp's `Direct`
    /// anchors when `reference_b` is `None`), then around its last solution. From the second solve
    /// on, only the windows where the rate rows are nearly active ([`Self::windows`]) are solved
    /// again, the rest held (re-linearising a slack row changes nothing there): the profile stays
    /// feasible, the windows being joined at fixed `a`, `b`.
    fn iterate(
        &mut self,
        mut reference: Vec<f64>,
        mut reference_b: Option<Vec<f64>>,
        mut presolved: Option<Solved>,
        opts: &RateOptions,
        lp: &copp::solver::topp3_lp::ClarabelOptions,
    ) -> Result<Topp3Solution, Topp3Failure> {
        let n = self.s.len();
        let mut best: Option<(f64, Vec<f64>, Vec<f64>, JerkProfile)> = None;
        let mut durations_s = Vec::new();
        let debug = std::env::var_os("TAUT_RATE_DEBUG").is_some();
        let mut stationary = (1, 1);
        let mut current: Option<(Vec<f64>, Vec<f64>)> = None;
        // stations whose rate rows were nearly active when last solved
        let mut flags = vec![false; n];
        for _ in 0..opts.max_solves.max(1) {
            // interior linearisation points strictly positive (copp's requirement)
            let top = reference.iter().fold(0.0f64, |m, a| m.max(*a));
            let last = reference.len() - 1;
            for (k, a) in reference.iter_mut().enumerate() {
                *a = if k > 0 && k < last {
                    a.max(1e-12 * top)
                } else {
                    a.max(0.0)
                };
            }
            let windows = match &current {
                Some(_) if opts.window_slack > 0.0 => self.windows(&flags, opts),
                _ => None,
            };
            let windows = windows.unwrap_or_else(|| vec![(0, n - 1)]);
            if windows.is_empty() {
                // no rate row is nearly active: re-linearising changes nothing
                break;
            }
            let (mut a_new, mut b_new) = current.clone().unwrap_or_else(|| (vec![0.0; n], vec![0.0; n]));
            let mut failed = false;
            let done_already = presolved.is_some();
            if let Some((a, b, st)) = presolved.take() {
                // the first solve, done already ([`Stage::pruned_first`])
                (a_new, b_new, stationary) = (a, b, st);
            }
            if !done_already {
                // rows far from their bounds at the current solution left out (checked after)
                let mut pruned = match &current {
                    Some((a, b)) if opts.prune_slack > 0.0 => self.pruned_constraints((a, b), opts),
                    _ => None,
                };
                let mut outcome = None;
                if let Some((cons, keep)) = pruned.as_mut() {
                    let o = run_windows(
                        cons,
                        n,
                        &windows,
                        &current,
                        &reference,
                        reference_b.as_deref(),
                        best.is_some(),
                        opts,
                        lp,
                        debug,
                    )?;
                    outcome = o.filter(|(a, b, _)| self.left_out_hold(keep, &windows, (a, b), opts));
                    if outcome.is_none() && debug {
                        eprintln!("  pruned windows rejected: solving them with every row");
                    }
                }
                if outcome.is_none() {
                    outcome = run_windows(
                        &mut self.cons,
                        n,
                        &windows,
                        &current,
                        &reference,
                        reference_b.as_deref(),
                        best.is_some(),
                        opts,
                        lp,
                        debug,
                    )?;
                }
                match outcome {
                    Some((a, b, st)) => {
                        (a_new, b_new) = (a, b);
                        if let Some(st) = st {
                            stationary = st;
                        }
                    }
                    None => failed = true,
                }
            }
            if failed {
                break;
            }
            let (head, tail) = stationary;
            let motion = match JerkProfile::from_topp3(&self.s, &a_new, &b_new, head, tail) {
                Ok(m) => m,
                Err(e) if best.is_none() => return Err(Topp3Failure::Stall { index: e.index }),
                Err(_) => break,
            };
            if opts.window_slack > 0.0 {
                for &(i0, i1) in &windows {
                    for (k, flag) in flags.iter_mut().enumerate().take(i1 + 1).skip(i0) {
                        *flag = self.near_active(
                            k,
                            (&a_new, &b_new),
                            &reference,
                            reference_b.as_deref(),
                            opts.window_slack,
                        );
                    }
                }
            }
            let t = motion.duration();
            durations_s.push(t);
            let done = best
                .as_ref()
                .is_some_and(|(tb, ..)| (tb - t).abs() <= opts.tolerance * tb);
            reference = a_new.clone();
            reference_b = Some(b_new.clone());
            current = Some((a_new.clone(), b_new.clone()));
            if best.as_ref().is_none_or(|(tb, ..)| t < *tb) {
                best = Some((t, a_new, b_new, motion));
            }
            if done {
                break;
            }
        }
        let Some((_, a, b, profile)) = best else {
            return Err(Topp3Failure::Solver("no solve".into()));
        };
        Ok(Topp3Solution {
            profile,
            a,
            b,
            durations_s,
            topp2_duration_s: self.topp2_duration_s,
        })
    }
}

/// How the third-order problem is discretised and iterated.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RateOptions {
    /// Points of the (evenly spaced) third-order grid before the end refinement.
    pub grid_points: usize,
    /// First and last interval as a fraction of the path length.
    pub end_fraction: f64,
    /// At most this many TOPP3-LP solves (linearisations).
    pub max_solves: usize,
    /// Stop when the duration changes by less than this fraction between two solves.
    pub tolerance: f64,
    /// Start from the solution on every `coarse_factor`-th station (1: from the TOPP2 profile).
    pub coarse_factor: usize,
    /// ... when that coarse grid has at least this many stations.
    pub coarse_min_points: usize,
    /// From the second solve on, solve again only where a rate row is within this fraction of its
    /// bound (0: always the whole grid) ...
    pub window_slack: f64,
    /// ... widened by this fraction of the stations each side ...
    pub window_margin: f64,
    /// ... unless the windows cover more than this fraction of the grid.
    pub window_max_fraction: f64,
    /// The first solve from a coarse start keeps only the rows within this fraction of a bound at
    /// the carried profile (0: all rows), see [`solve_topp3`].
    pub prune_slack: f64,
    /// TOPP3-LP (maximises `sum w_k a_k`, a proxy of the time) or TOPP3-SOCP (minimises the
    /// time itself through reciprocal cones).
    pub solver: Topp3Solver,
}

/// copp's two third-order solvers (both on Clarabel).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Topp3Solver {
    #[default]
    Lp,
    Socp,
}

impl Default for RateOptions {
    fn default() -> Self {
        RateOptions {
            grid_points: 1000,
            end_fraction: 1e-5,
            max_solves: 6,
            tolerance: 1e-5,
            coarse_factor: 5,
            coarse_min_points: 40,
            window_slack: 0.05,
            window_margin: 0.02,
            window_max_fraction: 0.7,
            prune_slack: 0.15,
            solver: Topp3Solver::Lp,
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

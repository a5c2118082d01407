//! The third-order time-optimal path parameterisation behind the rate-limited timing, on plain
//! rows: second-order rows `lo <= a A + b B <= hi` and third-order rows
//! `sqrt(A) (j_a A + j_b B + j_c C + j_d) <= j_max` at every station, solved by `copp`'s TOPP3-LP
//! (or TOPP3-SOCP) on Clarabel. Like [`crate::toppra`], it knows nothing of the robot:
//! [`crate::rate_limited`] builds the rows from the model.
//!
//! * `rows`: the plain rows, the solution, the failure, the scaling;
//! * `options`: [`RateOptions`] and Clarabel's settings;
//! * `assemble`: copp's constraints of the rows, and the rows' slacks at a state;
//! * `stage`: one grid (constraints, TOPP2 bound, pruning, one window's solve);
//! * `iterate`: the sequence of linearisations on a grid, re-solving only the windows;
//! * here: [`solve_topp3`], the coarse start carried to the fine grid.

mod assemble;
mod iterate;
mod options;
mod rows;
mod stage;

pub use options::{RateOptions, Topp3Solver};
pub use rows::{duration_of_a, SecondOrderRow, ThirdOrderRow, Topp3Failure, Topp3Rows, Topp3Solution};

use options::clarabel_options;
use rows::scaled_rows;
use stage::Stage;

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

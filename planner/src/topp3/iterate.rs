//! The sequence of linearisations on one grid ([`Stage::iterate`]): TOPP3-LP re-linearised
//! around its last solution, from the second solve on only on the windows of stations whose rate
//! rows were nearly active, the rest of the profile held.

use super::options::RateOptions;
use super::rows::{fail, Topp3Failure, Topp3Solution};
use super::stage::{Solved, Stage};
use crate::jerk_profile::JerkProfile;
use clarabel::solver::SolverStatus;
use copp::constraints::Constraints;

/// The windows' solutions spliced in: `(a, b, num_stationary if the whole grid was solved)`.
type Spliced = (Vec<f64>, Vec<f64>, Option<(usize, usize)>);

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

impl Stage {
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
    pub(super) fn iterate(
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

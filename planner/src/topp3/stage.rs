//! One grid of the third-order problem ([`Stage`]): copp's constraints with the TOPP2 profile as
//! the bound `a <= a_TOPP2`, the rows pruned to those nearly active at a state, and one TOPP3-LP
//! (or SOCP) solve on a window of stations. The sequence of linearisations is in
//! [`super::iterate`].

use super::assemble::{constraints, slack2, slack3, Keep};
use super::options::{RateOptions, Topp3Solver};
use super::rows::{duration_of_a, fail, ThirdOrderRow, Topp3Failure, Topp3Rows};
use clarabel::solver::SolverStatus;
use copp::constraints::Constraints;
use copp::solver::topp2_ra::{topp2_ra, ReachSet2OptionsBuilder, Topp2ProblemBuilder};
use copp::solver::topp3_lp::{topp3_lp_expert, LinearizationModeTopp3, Topp3ProblemBuilder, Topp3Profile};
use copp::solver::topp3_socp::topp3_socp_expert;

/// A solution `(a, b, num_stationary)` on a whole grid.
pub(super) type Solved = (Vec<f64>, Vec<f64>, (usize, usize));

/// copp's constraints of one grid, with the TOPP2 profile (and the bound `a <= a_TOPP2` set).
pub(super) struct Stage {
    pub(super) s: Vec<f64>,
    /// The (scaled) rows, for [`Stage::windows`] and the pruned solves.
    pub(super) rows: Topp3Rows,
    pub(super) third: Vec<ThirdOrderRow>,
    pub(super) cons: Constraints,
    pub(super) topp2: Vec<f64>,
    pub(super) topp2_duration_s: f64,
}

impl Stage {
    pub(super) fn new(rows: &Topp3Rows) -> Result<Stage, Topp3Failure> {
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
    pub(super) fn pruned_constraints(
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
    pub(super) fn left_out_hold(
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
    pub(super) fn pruned_first(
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
    pub(super) fn solve_window(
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
}

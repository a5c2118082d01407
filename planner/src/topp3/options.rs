//! How the third-order problem is discretised and iterated ([`RateOptions`]), and Clarabel's
//! settings for it.

use super::rows::{fail, Topp3Failure};
use copp::solver::topp3_lp::ClarabelOptionsBuilder;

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
    /// the carried profile (0: all rows), see [`solve_topp3`](super::solve_topp3).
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

/// Clarabel's settings for the LP or SOCP.
pub(super) fn clarabel_options(
    opts: &RateOptions,
) -> Result<copp::solver::topp3_lp::ClarabelOptions, Topp3Failure> {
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

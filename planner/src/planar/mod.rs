//! Planning for the point-mass family of planar cable robots (issue 14): a payload on `m >= 2`
//! cables ([`taut_robot::planar::PlanarRobot`]).
//!
//! The tension constraints of the paper, "both tensions in `[t_min, t_max]`", become "some
//! tensions in `[t_min, t_max]` balance the required wrench": the wrench must lie in the zonotope
//! `Z(x) = {W(x) T : T in [t_min, t_max]^m}`, whose facets give one row per cable, linear in
//! `(sdd, sd^2)` along a path ([`taut_robot::planar::wrench`]):
//!
//! `lo_j <= m (n_j . x') sdd + m (n_j . x'') sd^2 - m n_j . g <= hi_j`,  `n_j = perp(u_j)`.
//!
//! This is the exact projection of the tension variables out of the problem, so the TOPP-RA of
//! [`crate::toppra`] runs on it unchanged ([`wrench_problem`], [`plan_time_optimal`]).
//!
//! The paper's quintic rule (eq. 9-10) generalises exactly: for the rest-to-rest quintic
//! `s(t) = L p(t / tf)`, `p(tau) = 10 tau^3 - 15 tau^4 + 6 tau^5`, the grid point `s_k` is reached
//! at the same `tau_k` for every `tf`, and there `sdd = L p''(tau_k) / tf^2`,
//! `sd^2 = (L p'(tau_k))^2 / tf^2`: every row is `lo - c <= lambda (a U_k + b X_k) <= hi - c` in
//! `lambda = 1 / tf^2`, and so is the speed limit, `lambda X_k <= v^2`. The smallest `tf` keeping
//! every row at every grid point is `1 / sqrt(lambda_max)`, the least of the rows' bounds on
//! `lambda` (closed form, no bisection) ([`plan_quintic`]).
//!
//! Both plans are checked densely in time ([`verify_planar`]: the facet test at every sample,
//! with the closed-form time scale that would make each sample pass) and slowed by that scale if
//! a sample between grid points fails. The planned tensions at any time come from the exact
//! distribution ([`PlanarPlan::tensions_at`]).
//!
//! * `settings`: [`PlanarSettings`], [`PlanarTiming`] and their ranges; `error`: [`PlanarPlanError`];
//! * `problem`: the grid and the wrench rows along the path ([`wrench_problem`]);
//! * `verify`: the timed path ([`sample_planar`]) and the dense verification ([`verify_planar`]);
//! * `quintic`: the quintic's smallest time in closed form ([`quintic_min_time`]);
//! * `plan`: [`PlanarPlan`] and the two timings ([`plan_planar`]).

mod error;
mod plan;
mod problem;
mod quintic;
mod settings;
mod verify;

pub use error::PlanarPlanError;
pub use plan::{plan_planar, plan_quintic, plan_time_optimal, PlanarPlan};
pub use problem::{planar_grid, wrench_problem};
pub use quintic::quintic_min_time;
pub use settings::{PlanarSettings, PlanarTiming};
pub use verify::{sample_planar, verify_planar, PlanarVerification, PlanarViolation};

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

use crate::path::Path;
use crate::profile::{Cursor, Profile, TableProfile};
use crate::quintic::Quintic;
use crate::toppra::{self, Discretization, Infeasibility, LinearConstraint, Problem};
use crate::verify::{sample_with, TrajectoryPoint};
use nalgebra::{DVector, Vector2};
use taut_robot::planar::{DistributionError, PlanarRobot, WrenchRow};
use taut_robot::{Reference, ReferenceSample};
use thiserror::Error;

/// The settings of a planar plan.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PlanarSettings {
    /// Points of the planning grid along the path (>= 2; path breakpoints are added).
    pub grid_points: usize,
    /// `sd <= speed_limit` in path units/s (m/s on a line), if any.
    pub speed_limit: Option<f64>,
    /// Time samples of the dense verification (>= 2).
    pub dense_samples: usize,
    /// The rows' bounds are tightened by this fraction of `t_max - t_min` (room for the wrench
    /// between grid points).
    pub margin: f64,
}

impl Default for PlanarSettings {
    fn default() -> Self {
        PlanarSettings {
            grid_points: 1000,
            speed_limit: None,
            dense_samples: 10_000,
            margin: 1e-5,
        }
    }
}

/// How a planar plan is timed.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum PlanarTiming {
    /// The rest-to-rest quintic at its smallest admissible `tf`.
    Quintic,
    /// Minimum time by TOPP-RA on the wrench rows.
    TimeOptimal,
}

/// Why no planar plan was returned.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum PlanarPlanError {
    /// A setting outside its range.
    #[error("`{key}` = {value}: {reason}")]
    Setting {
        key: &'static str,
        value: String,
        reason: &'static str,
    },
    /// The cables do not span the plane at a path point (payload on an exit, or all cables
    /// parallel).
    #[error("path point at s = {s:.4}, ({x:.4}, {y:.4}) m: the cables do not span the plane there", x = point.x, y = point.y)]
    Degenerate { s: f64, point: Vector2<f64> },
    /// At rest at a path point no tensions in the bounds hold the payload.
    #[error("path point at s = {s:.4}, ({x:.4}, {y:.4}) m is outside the wrench-feasible static workspace: at rest the weight leaves the facet of cable {cable} by {excess_n:.4} N (no tensions in [{min_n}, {max_n}] N hold it)", x = point.x, y = point.y, cable = cable + 1)]
    OutsideWorkspace {
        s: f64,
        point: Vector2<f64>,
        cable: usize,
        excess_n: f64,
        min_n: f64,
        max_n: f64,
    },
    /// The quintic's single polynomial cannot pass a corner (tangent jump) of the path.
    #[error(
        "path has a corner at s = {s:.4}: a single quintic cannot stop there; use the time-optimal timing"
    )]
    Corner { s: f64 },
    /// The reachability analysis found no timing (`what` from [`Infeasibility`]).
    #[error("no time-optimal timing: {what}")]
    Toppra { what: String },
    /// The dense verification still fails after slowing the plan down.
    #[error("dense verification fails at t = {time_s:.4} s, s = {s:.4}: facet of cable {cable} exceeded by {excess_n:.3e} N", cable = cable + 1)]
    Verification {
        time_s: f64,
        s: f64,
        cable: usize,
        excess_n: f64,
    },
}

/// A sample of the dense verification that fails: where, and which facet.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PlanarViolation {
    pub time_s: f64,
    pub s: f64,
    pub point: Vector2<f64>,
    /// The cable `j` of the most violated facet `perp(u_j)` (0-based).
    pub cable: usize,
    /// By how much the wrench leaves that facet's slab, N.
    pub excess_n: f64,
}

/// The dense verification of a planar plan.
#[derive(Debug, Clone, PartialEq)]
pub struct PlanarVerification {
    pub samples: usize,
    /// The least distance of a sample's wrench inside its slabs, N (negative: outside).
    pub min_margin_n: f64,
    /// Time of that sample, s.
    pub time_of_min_margin_s: f64,
    /// The failing samples (at most 100 kept) and their count.
    pub violations: Vec<PlanarViolation>,
    pub violation_count: usize,
    /// The smallest time scale `>= 1` at which every sample would pass (the closed form of the
    /// rows in `1 / lambda^2`); infinite if a sample fails at rest.
    pub required_time_scale: f64,
}

impl PlanarVerification {
    /// Did every sample pass?
    pub fn passed(&self) -> bool {
        self.violation_count == 0
    }
}

/// A timed trajectory of a point-mass payload, verified densely.
#[derive(Debug, Clone, PartialEq)]
pub struct PlanarPlan<P> {
    pub robot: PlanarRobot,
    pub path: P,
    pub timing: PlanarTiming,
    pub settings: PlanarSettings,
    /// The planning grid.
    pub grid: Vec<f64>,
    /// The timing law.
    pub profile: Profile,
    /// Duration, s (after any time scale).
    pub tf_s: f64,
    /// The time scale the verification required (1 if none).
    pub time_scale: f64,
    pub verification: PlanarVerification,
}

impl<P: Path> PlanarPlan<P> {
    /// The trajectory at `time_s` (at rest outside `[0, tf]`).
    pub fn sample(&self, time_s: f64) -> TrajectoryPoint {
        sample_planar(&self.path, &self.profile, time_s, &mut Cursor::default())
    }

    /// The planned tensions at `time_s`: the exact distribution of the required wrench
    /// `w = m (xdd - g)` ([`PlanarRobot::distribute_exact`]).
    pub fn tensions_at(&self, time_s: f64) -> Result<DVector<f64>, DistributionError> {
        let p = self.sample(time_s);
        self.robot
            .distribute_exact(p.x, self.robot.required_wrench(p.xdd))
    }
}

impl<P: Path> Reference for PlanarPlan<P> {
    fn duration_s(&self) -> f64 {
        self.tf_s
    }
    fn start_m(&self) -> Vector2<f64> {
        self.sample(0.0).x
    }
    fn reference_at(&self, time_s: f64) -> ReferenceSample {
        let p = self.sample(time_s);
        ReferenceSample {
            x_m: p.x,
            xd_mps: p.xd,
            xdd_mps2: p.xdd,
        }
    }
}

fn check_settings(settings: &PlanarSettings) -> Result<(), PlanarPlanError> {
    let bad = |key, value: String, reason| Err(PlanarPlanError::Setting { key, value, reason });
    if settings.grid_points < 2 {
        return bad(
            "grid_points",
            settings.grid_points.to_string(),
            "must be at least 2",
        );
    }
    if settings.dense_samples < 2 {
        return bad(
            "dense_samples",
            settings.dense_samples.to_string(),
            "must be at least 2",
        );
    }
    if let Some(v) = settings.speed_limit {
        if !(v.is_finite() && v > 0.0) {
            return bad(
                "speed_limit",
                v.to_string(),
                "must be a finite number > 0 (path units/s)",
            );
        }
    }
    if !(settings.margin.is_finite() && (0.0..0.5).contains(&settings.margin)) {
        return bad(
            "margin",
            settings.margin.to_string(),
            "must be in [0, 0.5) (a fraction of t_max - t_min)",
        );
    }
    Ok(())
}

/// The planning grid: `n` uniform points on `[0, L]` and the path's breakpoints.
pub fn planar_grid<P: Path + ?Sized>(path: &P, n: usize) -> Vec<f64> {
    let len = path.length();
    let mut s: Vec<f64> = (0..n).map(|k| len * k as f64 / (n - 1) as f64).collect();
    s.extend(path.breakpoints().into_iter().filter(|b| *b > 0.0 && *b < len));
    s.sort_by(f64::total_cmp);
    s.dedup_by(|a, b| (*a - *b).abs() <= 1e-12 * len.max(1.0));
    s
}

/// Breakpoints where the tangent `x'` jumps (corners).
fn corners<P: Path + ?Sized>(path: &P) -> Vec<f64> {
    let len = path.length();
    let eps = 1e-9 * len.max(1.0);
    path.breakpoints()
        .into_iter()
        .filter(|&b| {
            (path.at(b - eps).dx - path.at(b + eps).dx).norm() > 1e-6 * path.at(b).dx.norm().max(1e-12)
        })
        .collect()
}

/// The wrench rows of every grid point, tightened by the margin, checked at rest.
fn grid_rows<P: Path + ?Sized>(
    robot: &PlanarRobot,
    path: &P,
    grid: &[f64],
    margin: f64,
) -> Result<Vec<Vec<WrenchRow>>, PlanarPlanError> {
    let b = robot.params.limits;
    let shrink = margin * b.span_n();
    let mut out = Vec::with_capacity(grid.len());
    let corner = corners(path);
    let eps = 1e-9 * path.length().max(1.0);
    for &s in grid {
        let p = path.at(s);
        if robot.is_degenerate(p.x) {
            return Err(PlanarPlanError::Degenerate { s, point: p.x });
        }
        let mut rows = robot.wrench_rows(p.x, p.dx, p.ddx);
        if corner.iter().any(|c| (c - s).abs() <= eps) {
            // at a corner (at rest) the arriving motion has the earlier piece's tangent: its rows too
            let before = path.at(s - eps);
            rows.extend(robot.wrench_rows(p.x, before.dx, before.ddx));
        }
        // the slabs of the zonotope of the tightened bounds [t_min + d, t_max - d]: same centre,
        // half-width (r - d) sum |n . u_i| = half-width x (1 - d / r)
        let keep = (1.0 - shrink / (0.5 * b.span_n())).max(0.0);
        for r in rows.iter_mut() {
            let (centre, half) = (0.5 * (r.lo + r.hi), 0.5 * (r.hi - r.lo));
            r.lo = centre - half * keep;
            r.hi = centre + half * keep;
        }
        // at rest: c within every slab
        if let Some((cable, excess_n)) = rows
            .iter()
            .map(|r| (r.cable, r.excess(r.c)))
            .filter(|(_, e)| *e > 0.0)
            .max_by(|a, b| a.1.total_cmp(&b.1))
        {
            return Err(PlanarPlanError::OutsideWorkspace {
                s,
                point: p.x,
                cable: cable.min(robot.cable_count() - 1),
                excess_n,
                min_n: b.min_n(),
                max_n: b.max_n(),
            });
        }
        out.push(rows);
    }
    Ok(out)
}

/// The TOPP-RA problem of a path for a planar robot: at every grid point `s_k` the wrench rows
/// (tag = cable), `sd^2 <= speed_limit^2`, and rest (`sd = 0`) at corners.
pub fn wrench_problem<P: Path + ?Sized>(
    robot: &PlanarRobot,
    path: &P,
    settings: &PlanarSettings,
) -> Result<Problem, PlanarPlanError> {
    check_settings(settings)?;
    let grid = planar_grid(path, settings.grid_points);
    let rows = grid_rows(robot, path, &grid, settings.margin)?;
    let corner = corners(path);
    let x_speed = settings.speed_limit.map(|v| v * v).unwrap_or(f64::INFINITY);
    let mut p = Problem::with_capacity(grid.len(), robot.cable_count() + 1, Discretization::Interpolation);
    for (&s, rows) in grid.iter().zip(&rows) {
        let at_corner = corner
            .iter()
            .any(|c| (c - s).abs() <= 1e-9 * path.length().max(1.0));
        p.push_point(s, if at_corner { 0.0 } else { x_speed });
        for r in rows {
            p.push_constraint(LinearConstraint {
                a: r.a,
                b: r.b,
                c: r.c,
                lo: r.lo,
                hi: r.hi,
                tag: r.cable as u32,
            });
        }
    }
    Ok(p)
}

fn describe(e: Infeasibility, s: &[f64]) -> String {
    match e {
        Infeasibility::Malformed { index } => format!(
            "malformed problem at grid point {index} (s = {:.4})",
            s[index.min(s.len() - 1)]
        ),
        Infeasibility::Empty { index } => format!(
            "no speed is controllable at grid point {index} (s = {:.4})",
            s[index]
        ),
        Infeasibility::Start { x_start, lo, hi } => format!("start speed^2 {x_start} outside [{lo}, {hi}]"),
        Infeasibility::End { x_end, x_max } => format!("end speed^2 {x_end} above {x_max}"),
        Infeasibility::Unbounded { index } => {
            format!(
                "nothing bounds the path acceleration at grid point {index} (s = {:.4}): set a speed limit",
                s[index]
            )
        }
    }
}

/// The timed path at `time_s`: `xd = x' sd`, `xdd = x' sdd + x'' sd^2`. A single profile over a
/// path of pieces (a polyline planned as one, resting at its corners) is evaluated with
/// [`Path::at`] on the whole path; a segmented profile piece by piece
/// ([`crate::verify::sample_with`]).
pub fn sample_planar<P: Path + ?Sized>(
    path: &P,
    profile: &Profile,
    time_s: f64,
    cursor: &mut Cursor,
) -> TrajectoryPoint {
    if matches!(profile, Profile::Segments(_)) {
        return sample_with(path, profile, time_s, cursor);
    }
    let e = profile.eval_piece_with(time_s, cursor);
    let pp = path.at(e.l);
    TrajectoryPoint {
        time_s,
        l: e.l,
        ld: e.ld,
        ldd: e.ldd,
        x: pp.x,
        xd: pp.dx * e.ld,
        xdd: pp.dx * e.ldd + pp.ddx * e.ld * e.ld,
    }
}

/// Dense verification: at `samples` times over `[0, tf]`, the wrench `w = m (xdd - g)` of the
/// timed path against the zonotope's slabs at the sample's point ([`PlanarRobot::wrench_rows`]
/// with the exact bounds, no margin); the time scale `lambda` that makes each failing sample pass
/// solves `lo <= n . w_0 + n . m xdd / lambda^2 <= hi` (`w_0 = -m g`), since slowing down by
/// `lambda` keeps the points and divides `xdd` by `lambda^2`.
pub fn verify_planar<P: Path + ?Sized>(
    robot: &PlanarRobot,
    path: &P,
    profile: &Profile,
    samples: usize,
) -> PlanarVerification {
    let tf = profile.duration();
    let mass = robot.params.payload.mass_kg;
    let mut rows = Vec::with_capacity(robot.cable_count() + 1);
    let mut cursor = Cursor::default();
    let mut v = PlanarVerification {
        samples,
        min_margin_n: f64::INFINITY,
        time_of_min_margin_s: 0.0,
        violations: Vec::new(),
        violation_count: 0,
        required_time_scale: 1.0,
    };
    // strict: a sample passes only inside the closed zonotope (the repair's time scale then
    // leaves room for the distribution's round-off)
    let tol = 0.0;
    for k in 0..samples {
        let t = tf * k as f64 / (samples - 1).max(1) as f64;
        let p = sample_planar(path, profile, t, &mut cursor);
        robot.wrench_rows_into(p.x, Vector2::zeros(), Vector2::zeros(), &mut rows);
        let w = robot.required_wrench(p.xdd);
        let mut worst: Option<(usize, f64)> = None;
        for r in &rows {
            let e = r.excess(r.normal.dot(&w));
            if -e < v.min_margin_n {
                v.min_margin_n = -e;
                v.time_of_min_margin_s = t;
            }
            if e > tol {
                if worst.is_none_or(|(_, we)| e > we) {
                    worst = Some((r.cable, e));
                }
                // n . w = c0 + d / lambda^2 with c0 the static part, d the dynamic one
                let c0 = r.c;
                let d = mass * r.normal.dot(&p.xdd);
                let lam2 = if c0 > r.hi || c0 < r.lo {
                    f64::INFINITY
                } else if d > 0.0 {
                    d / (r.hi - c0)
                } else {
                    d / (r.lo - c0)
                };
                v.required_time_scale = v.required_time_scale.max(lam2.sqrt());
            }
        }
        if let Some((cable, excess_n)) = worst {
            v.violation_count += 1;
            if v.violations.len() < 100 {
                v.violations.push(PlanarViolation {
                    time_s: t,
                    s: p.l,
                    point: p.x,
                    cable: cable.min(robot.cable_count() - 1),
                    excess_n,
                });
            }
        }
    }
    v
}

/// Verify, and slow down by the required time scale (times `1 + 1e-6`, up to three rounds) if a
/// sample fails.
fn verified<P: Path + Clone>(
    robot: &PlanarRobot,
    path: &P,
    settings: &PlanarSettings,
    timing: PlanarTiming,
    grid: Vec<f64>,
    profile: Profile,
) -> Result<PlanarPlan<P>, PlanarPlanError> {
    let mut profile = profile;
    let mut scale = 1.0;
    let mut v = verify_planar(robot, path, &profile, settings.dense_samples);
    for _ in 0..3 {
        if v.passed() || !v.required_time_scale.is_finite() {
            break;
        }
        let lam = v.required_time_scale * (1.0 + 1e-6);
        profile = profile.time_scaled(lam);
        scale *= lam;
        v = verify_planar(robot, path, &profile, settings.dense_samples);
    }
    if let Some(f) = v.violations.first() {
        return Err(PlanarPlanError::Verification {
            time_s: f.time_s,
            s: f.s,
            cable: f.cable,
            excess_n: f.excess_n,
        });
    }
    Ok(PlanarPlan {
        robot: robot.clone(),
        path: path.clone(),
        timing,
        settings: *settings,
        grid,
        tf_s: profile.duration(),
        profile,
        time_scale: scale,
        verification: v,
    })
}

/// The time-optimal, rest-to-rest timing of `path` for `robot`: TOPP-RA ([`crate::toppra`]) on
/// [`wrench_problem`], a table profile of constant path acceleration between grid points, densely
/// verified.
pub fn plan_time_optimal<P: Path + Clone>(
    robot: &PlanarRobot,
    path: &P,
    settings: &PlanarSettings,
) -> Result<PlanarPlan<P>, PlanarPlanError> {
    let problem = wrench_problem(robot, path, settings)?;
    let sol = toppra::solve(&problem, 0.0, 0.0).map_err(|e| PlanarPlanError::Toppra {
        what: describe(e, problem.s()),
    })?;
    let grid = problem.s().to_vec();
    let ld: Vec<f64> = sol.x.iter().map(|x| x.max(0.0).sqrt()).collect();
    let profile = Profile::Table(TableProfile::from_speeds(grid.clone(), ld));
    verified(robot, path, settings, PlanarTiming::TimeOptimal, grid, profile)
}

/// `p(tau) = 10 tau^3 - 15 tau^4 + 6 tau^5` and its first two derivatives.
fn quintic_shape(tau: f64) -> (f64, f64, f64) {
    let (t2, t3) = (tau * tau, tau * tau * tau);
    (
        10.0 * t3 - 15.0 * t3 * tau + 6.0 * t3 * t2,
        30.0 * t2 - 60.0 * t3 + 30.0 * t2 * t2,
        60.0 * tau - 180.0 * t2 + 120.0 * t3,
    )
}

/// `tau` in `[0, 1]` with `p(tau) = q` (`p` increasing): bisection to machine precision.
fn quintic_tau(q: f64) -> f64 {
    let (mut lo, mut hi) = (0.0f64, 1.0f64);
    for _ in 0..60 {
        let mid = 0.5 * (lo + hi);
        if quintic_shape(mid).0 < q {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    0.5 * (lo + hi)
}

/// The smallest `tf` of the rest-to-rest quintic whose `(sdd, sd^2)` keeps every wrench row and
/// the speed limit at every grid point: `tf = 1 / sqrt(lambda_max)` (see the module doc), and the
/// bounds on `lambda = 1/tf^2` of each row.
pub fn quintic_min_time<P: Path + ?Sized>(
    robot: &PlanarRobot,
    path: &P,
    settings: &PlanarSettings,
) -> Result<f64, PlanarPlanError> {
    check_settings(settings)?;
    if let Some(&s) = corners(path).first() {
        return Err(PlanarPlanError::Corner { s });
    }
    let len = path.length();
    let grid = planar_grid(path, settings.grid_points);
    let rows = grid_rows(robot, path, &grid, settings.margin)?;
    let mut lambda_max = f64::INFINITY;
    for (&s, rows) in grid.iter().zip(&rows) {
        let (_, dp, ddp) = quintic_shape(quintic_tau(s / len));
        let (uu, xx) = (len * ddp, (len * dp).powi(2));
        for r in rows {
            let d = r.a * uu + r.b * xx;
            if d > 0.0 {
                lambda_max = lambda_max.min((r.hi - r.c) / d);
            } else if d < 0.0 {
                lambda_max = lambda_max.min((r.lo - r.c) / d);
            }
        }
    }
    // the speed limit on the quintic's peak speed 15 L / (8 tf) (at tf / 2, maybe between grid points)
    if let Some(v) = settings.speed_limit {
        lambda_max = lambda_max.min((8.0 * v / (15.0 * len)).powi(2));
    }
    if !lambda_max.is_finite() {
        return Err(PlanarPlanError::Toppra {
            what: "nothing bounds the quintic's time: set a speed limit".into(),
        });
    }
    Ok(1.0 / lambda_max.sqrt())
}

/// The rest-to-rest quintic at [`quintic_min_time`], densely verified.
pub fn plan_quintic<P: Path + Clone>(
    robot: &PlanarRobot,
    path: &P,
    settings: &PlanarSettings,
) -> Result<PlanarPlan<P>, PlanarPlanError> {
    let tf = quintic_min_time(robot, path, settings)?;
    let grid = planar_grid(path, settings.grid_points);
    let profile = Profile::Quintic(Quintic {
        length: path.length(),
        tf_s: tf,
    });
    verified(robot, path, settings, PlanarTiming::Quintic, grid, profile)
}

/// [`plan_quintic`] or [`plan_time_optimal`].
pub fn plan_planar<P: Path + Clone>(
    robot: &PlanarRobot,
    path: &P,
    timing: PlanarTiming,
    settings: &PlanarSettings,
) -> Result<PlanarPlan<P>, PlanarPlanError> {
    match timing {
        PlanarTiming::Quintic => plan_quintic(robot, path, settings),
        PlanarTiming::TimeOptimal => plan_time_optimal(robot, path, settings),
    }
}

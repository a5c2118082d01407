//! The planar plan ([`PlanarPlan`]) and its two timings, each verified densely and slowed down
//! by the required time scale if a sample fails.

use super::error::PlanarPlanError;
use super::problem::{describe, planar_grid, wrench_problem};
use super::quintic::quintic_min_time;
use super::settings::{PlanarSettings, PlanarTiming};
use super::verify::{sample_planar, verify_planar, PlanarVerification};
use crate::path::Path;
use crate::profile::{Cursor, Profile, TableProfile};
use crate::quintic::Quintic;
use crate::toppra;
use crate::verify::TrajectoryPoint;
use nalgebra::{DVector, Vector2};
use taut_robot::planar::{DistributionError, PlanarRobot};
use taut_robot::{Reference, ReferenceSample};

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
        self.robot.distribute_exact(p.x, self.robot.payload_wrench(p.xdd))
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

//! A scenario whose `robot` is a planar robot of the family (`kind = "point_mass"`, issue 14): the
//! same scenario file format, the tables that apply to such a robot, checked once.

use crate::scenario::{parse, resolve, ScenarioError, ScenarioFile};
use crate::scenario_file::Overrides;
use std::path::Path;
use taut_planner::prelude::*;
use taut_robot::planar::{kind_of, PlanarRobot};
use taut_robot::FieldError;

/// A scenario on a planar robot of the family, validated.
#[derive(Debug, Clone)]
pub struct PlanarScenario {
    pub file: String,
    pub spec: ScenarioFile,
    /// The planner's and the controller's robot, with the scenario's tension bounds.
    pub robot: PlanarRobot,
    /// The simulated machine: `plant_robot` (default: `robot`), with the same bounds.
    pub plant: PlanarRobot,
    pub path: PathSpec,
    pub speed_limit: SpeedLimit,
    pub bounds: TensionBounds,
    pub run: taut_sim::RunConfig,
}

/// The `kind` of the robot file a scenario file names, if it names a readable one with a `kind`
/// (`None`: the Padova machine, or something the usual loader will report).
pub fn robot_kind(scenario: &Path) -> Option<String> {
    let text = std::fs::read_to_string(scenario).ok()?;
    let v: toml::Value = toml::from_str(&text).ok()?;
    let robot = v.get("robot")?.as_str()?;
    kind_of(&std::fs::read_to_string(resolve(scenario, robot)).ok()?)
}

impl PlanarScenario {
    /// Load a scenario file whose robot file has a `kind`.
    pub fn load(path: &Path) -> Result<PlanarScenario, ScenarioError> {
        Self::load_with(path, None)
    }

    /// [`PlanarScenario::load`] with the timing replaced (`--timing`).
    pub fn load_with(path: &Path, timing: Option<TimingMethod>) -> Result<PlanarScenario, ScenarioError> {
        let file = path.display().to_string();
        let text = std::fs::read_to_string(path).map_err(|e| ScenarioError::Io {
            file: file.clone(),
            reason: e.to_string(),
        })?;
        let mut spec = parse(&text, &file)?;
        if let Some(t) = timing {
            spec.planner.timing = t;
        }
        let field = |field: FieldError| ScenarioError::Field {
            file: file.clone(),
            field,
        };
        let robot_path = resolve(path, &spec.robot);
        let robot = PlanarRobot::load(&robot_path).map_err(|source| ScenarioError::Robot {
            file: file.clone(),
            source,
        })?;
        unsupported(&spec).map_err(field)?;
        let bounds = spec.limits.bounds(robot.params.limits).map_err(field)?;
        let with_bounds = |r: &PlanarRobot| {
            let mut params = r.params.clone();
            params.limits = bounds;
            PlanarRobot::new(params)
        };
        let plant = match &spec.plant_robot {
            Some(target) => {
                let plant_path = resolve(path, target);
                let text = std::fs::read_to_string(&plant_path).ok();
                if text.as_deref().and_then(kind_of).is_none() {
                    return Err(field(FieldError::new(
                        "plant_robot",
                        format!("\"{target}\""),
                        format!(
                            "must be a `kind = \"point_mass\"` robot file like `robot` (read {})",
                            plant_path.display()
                        ),
                    )));
                }
                let p = PlanarRobot::load(&plant_path).map_err(|source| ScenarioError::Robot {
                    file: file.clone(),
                    source,
                })?;
                if p.cable_count() != robot.cable_count() {
                    return Err(field(FieldError::new(
                        "plant_robot",
                        format!("\"{target}\""),
                        format!(
                            "has {} cables, the robot file {}: the controller drives one motor per cable",
                            p.cable_count(),
                            robot.cable_count()
                        ),
                    )));
                }
                with_bounds(&p)
            }
            None => with_bounds(&robot),
        };
        let robot = with_bounds(&robot);
        let path_spec = spec.path.to_spec().map_err(field)?;
        let speed_limit = spec.limits.speed_limit(&path_spec).map_err(field)?;
        let run = taut_sim::RunConfig::new(spec.sim.clone(), spec.controller.clone(), spec.sensors.clone())
            .map_err(|source| ScenarioError::Sim {
            file: file.clone(),
            source,
        })?;
        spec.checks.validate().map_err(field)?;
        Ok(PlanarScenario {
            file,
            spec,
            robot,
            plant,
            path: path_spec,
            speed_limit,
            bounds,
            run,
        })
    }
}

/// The keys a planar robot of the family does not take (yet): named, with what to do instead.
fn unsupported(spec: &ScenarioFile) -> Result<(), FieldError> {
    let why = "is not supported for a `kind = \"point_mass\"` robot file";
    if !spec.plant.is_empty() {
        return Err(FieldError::new(
            "plant",
            "(set)",
            format!("{why}: give the simulated machine its own robot file with `plant_robot`"),
        ));
    }
    if spec.overrides != Overrides::default() {
        return Err(FieldError::new(
            "overrides",
            "(set)",
            format!("{why}: edit the robot file instead"),
        ));
    }
    if spec.limits.tension_rate_max_n_per_s.is_some() {
        return Err(FieldError::new(
            "limits.tension_rate_max_n_per_s",
            "(set)",
            format!("{why}: the rate-limited timing needs the Padova machine"),
        ));
    }
    if spec.planner.quintic_rule != QuinticRule::Eq10 {
        return Err(FieldError::new(
            "planner.quintic_rule",
            format!("{:?}", spec.planner.quintic_rule.to_string()),
            format!("{why}: its quintic is already timed by every wrench row at the actual speed and acceleration of each grid point"),
        ));
    }
    match spec.planner.timing {
        TimingMethod::Quintic | TimingMethod::TimeOptimal => Ok(()),
        other => Err(FieldError::new(
            "planner.timing",
            format!("{other:?}"),
            format!("{why}: use \"quintic\" or \"time-optimal\""),
        )),
    }
}

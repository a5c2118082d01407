//! Scenario files: which robot, which path, which limits, how to plan, simulate and check.
//! Every key carries its unit; unknown keys are errors. See `docs/scenarios.md`.

use crate::plant::PlantSpec;
use crate::scenario_file::{LimitsSpec, Overrides, RawPath};
use serde::Deserialize;
use std::path::{Path, PathBuf};
use taut_planner::prelude::*;
use taut_robot::{Robot, RobotError};
use thiserror::Error;

/// A scenario file that cannot be used. Every variant names the file.
#[derive(Debug, Error)]
pub enum ScenarioError {
    #[error("{file}: cannot read: {reason}")]
    Io { file: String, reason: String },
    #[error("{file}: {message}")]
    Syntax { file: String, message: String },
    #[error("{file}: {field}")]
    Field {
        file: String,
        #[source]
        field: FieldError,
    },
    #[error("{file}: robot file: {source}")]
    Robot { file: String, source: RobotError },
    #[error("{file}: {source}")]
    Sim {
        file: String,
        source: taut_sim::SimError,
    },
    #[error("{file}: cannot plan: {source}")]
    Plan { file: String, source: Box<PlanError> },
}

/// A scenario file as written.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ScenarioFile {
    pub name: String,
    #[serde(default)]
    pub description: String,
    /// Robot file, relative to the scenario file: the planner's and the controller's model.
    pub robot: String,
    /// Robot file the simulated world is built from, relative to the scenario file (default: the
    /// same file as `robot`).
    #[serde(default)]
    pub plant_robot: Option<String>,
    pub path: RawPath,
    #[serde(default)]
    pub limits: LimitsSpec,
    /// Changes to the robot file.
    #[serde(default)]
    pub overrides: Overrides,
    /// Changes to the simulated machine only, applied after `[overrides]` ([`crate::plant`]).
    #[serde(default)]
    pub plant: PlantSpec,
    #[serde(default)]
    pub planner: PlannerSettings,
    /// Physics settings.
    #[serde(default)]
    pub sim: taut_sim::SimConfig,
    /// Computed-torque controller settings.
    #[serde(default)]
    pub controller: taut_sim::ControllerConfig,
    /// Encoder noise and seed.
    #[serde(default)]
    pub sensors: taut_sim::SensorConfig,
    /// Pass/fail criteria of `taut run` and `taut check`.
    #[serde(default)]
    pub checks: crate::checks::ChecksSpec,
    /// Distributions of `[plant]` keys for `taut robust` (parsed and validated by
    /// `crate::robust::spec`; other commands ignore it).
    #[serde(default)]
    pub uncertainty: toml::Table,
}

/// A loaded, validated scenario.
#[derive(Debug, Clone)]
pub struct Scenario {
    /// Where it came from (a path, or `<embedded ...>`).
    pub file: String,
    pub spec: ScenarioFile,
    /// The planner's and the controller's robot: `robot` with `[overrides]` and the scenario's
    /// tension bounds.
    pub robot: Robot,
    /// The simulated machine: `plant_robot` (default `robot`) with `[overrides]`, then `[plant]`,
    /// and the same tension bounds. Equal to `robot` when neither is set.
    pub plant: Robot,
    pub request: PlanRequest,
    /// Simulation, controller and sensor settings.
    pub run: taut_sim::RunConfig,
}

/// The paper's T1 scenario and robot, built into the binary.
pub const EMBEDDED_T1: &str = include_str!("../scenarios/paper_t1_line.toml");
/// The reference robot, built into the binary.
pub const EMBEDDED_ROBOT: &str = include_str!("../assets/robots/padova_2cable.toml");

impl Scenario {
    /// Load a scenario file and the robot file it names.
    pub fn load(path: &Path) -> Result<Scenario, ScenarioError> {
        let file = path.display().to_string();
        let text = std::fs::read_to_string(path).map_err(|e| ScenarioError::Io {
            file: file.clone(),
            reason: e.to_string(),
        })?;
        Self::load_text(&text, path)
    }

    /// Load a scenario from its text as if it were the file at `path` (robot paths resolve from
    /// there); `taut sweep` uses it for modified copies of a file.
    pub fn load_text(text: &str, path: &Path) -> Result<Scenario, ScenarioError> {
        let file = path.display().to_string();
        let spec = parse(text, &file)?;
        let robot = load_robot(path, &file, "robot", &spec.robot)?;
        let plant = match &spec.plant_robot {
            Some(p) => Some(load_robot(path, &file, "plant_robot", p)?),
            None => None,
        };
        Self::assemble(file, spec, robot, plant)
    }

    /// The paper's T1, embedded in the binary.
    pub fn embedded_t1() -> Scenario {
        let file = "<embedded scenarios/paper_t1_line.toml>".to_string();
        let spec = parse(EMBEDDED_T1, &file).expect("the embedded scenario parses");
        let robot = Robot::from_toml_str(EMBEDDED_ROBOT, "<embedded assets/robots/padova_2cable.toml>")
            .expect("the embedded robot is valid");
        Self::assemble(file, spec, robot, None).expect("the embedded scenario is valid")
    }

    /// Load from text with the robot given (tests, fuzzing); a `plant_robot` is read relative to
    /// `file`.
    pub fn from_text(text: &str, file: &str, robot: Robot) -> Result<Scenario, ScenarioError> {
        let spec = parse(text, file)?;
        let plant = match &spec.plant_robot {
            Some(p) => Some(load_robot(Path::new(file), file, "plant_robot", p)?),
            None => None,
        };
        Self::assemble(file.to_string(), spec, robot, plant)
    }

    /// Check every table once, into the values the planner and the simulator take: the robot
    /// with the overrides and the scenario's tension bounds applied (so the planner, the SEW map,
    /// the figures and the telemetry all see the same bounds), the path, the speed limit, the
    /// run settings; and the plant: `plant_robot` (default `robot`) with the overrides, then
    /// `[plant]`, and the same bounds.
    fn assemble(
        file: String,
        spec: ScenarioFile,
        robot: Robot,
        plant_robot: Option<Robot>,
    ) -> Result<Scenario, ScenarioError> {
        let field = |field: FieldError| ScenarioError::Field {
            file: file.clone(),
            field,
        };
        if let Some(p) = &plant_robot {
            check_plant_matches(&robot, p, spec.plant_robot.as_deref().unwrap_or("")).map_err(field)?;
        }
        let params = spec.overrides.apply(&robot.params).map_err(field)?;
        let bounds = spec.limits.bounds(params.limits).map_err(field)?;
        let plant_params = match &plant_robot {
            Some(p) => spec.overrides.apply(&p.params).map_err(field)?,
            None => params.clone(),
        };
        let plant_params = spec.plant.apply(&plant_params).map_err(field)?;
        let plant = Robot::new(plant_params).with_bounds(bounds);
        let robot = Robot::new(params).with_bounds(bounds);
        let path = spec.path.to_spec().map_err(field)?;
        let speed_limit = spec.limits.speed_limit(&path).map_err(field)?;
        let run = taut_sim::RunConfig::new(spec.sim.clone(), spec.controller.clone(), spec.sensors.clone())
            .map_err(|source| ScenarioError::Sim {
            file: file.clone(),
            source,
        })?;
        // a run key that means nothing for this robot is an error for every command, not only `run`
        taut_sim::config::check_for_robot(&run, &robot).map_err(|source| ScenarioError::Sim {
            file: file.clone(),
            source,
        })?;
        spec.checks.validate().map_err(field)?;
        let mut settings = spec.planner.clone();
        settings.tension_rate_max_n_per_s = spec.limits.tension_rate_max_n_per_s;
        let request = PlanRequest {
            path,
            speed_limit,
            bounds,
            settings,
        };
        Ok(Scenario {
            file,
            spec,
            robot,
            plant,
            request,
            run,
        })
    }

    /// Plan the scenario's path.
    pub fn plan(&self) -> Result<Plan, ScenarioError> {
        taut_planner::plan(&self.robot, &self.request).map_err(|source| ScenarioError::Plan {
            file: self.file.clone(),
            source: Box::new(source),
        })
    }
}

pub(crate) fn parse(text: &str, file: &str) -> Result<ScenarioFile, ScenarioError> {
    toml::from_str(text).map_err(|e| ScenarioError::Syntax {
        file: file.to_string(),
        message: e.to_string().trim_end().to_string(),
    })
}

/// The robot file `target` named by the scenario's `key`, relative to the scenario file.
fn load_robot(scenario: &Path, file: &str, key: &str, target: &str) -> Result<Robot, ScenarioError> {
    let robot_path = resolve(scenario, target);
    if !robot_path.is_file() {
        return Err(ScenarioError::Field {
            field: FieldError::new(
                key,
                format!("\"{target}\""),
                format!(
                    "no robot file at {} (paths are relative to the scenario file)",
                    robot_path.display()
                ),
            ),
            file: file.to_string(),
        });
    }
    Robot::load(&robot_path).map_err(|source| ScenarioError::Robot {
        file: file.to_string(),
        source,
    })
}

/// The simulated machine must be the same kind of robot as the model the controller drives: as
/// many cables (one motor each) and an arm where the model has one.
fn check_plant_matches(robot: &Robot, plant: &Robot, target: &str) -> Result<(), FieldError> {
    let bad = |reason: String| FieldError::new("plant_robot", format!("\"{target}\""), reason);
    if plant.cable_count() != robot.cable_count() {
        return Err(bad(format!(
            "has {} cables, the robot file {}: the controller drives one motor per cable",
            plant.cable_count(),
            robot.cable_count()
        )));
    }
    if plant.arm().is_some() != robot.arm().is_some() {
        return Err(bad(format!(
            "{} a passive arm and the robot file {}: the plant must have the model's structure",
            if plant.arm().is_some() { "has" } else { "has no" },
            if robot.arm().is_some() {
                "has one"
            } else {
                "has none"
            }
        )));
    }
    Ok(())
}

pub(crate) fn resolve(scenario: &Path, target: &str) -> PathBuf {
    let t = Path::new(target);
    if t.is_absolute() {
        t.to_path_buf()
    } else {
        scenario.parent().unwrap_or(Path::new(".")).join(t)
    }
}

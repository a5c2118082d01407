//! Scenario files: which robot, which path, which limits, how to plan, simulate and check.
//! Every key carries its unit; unknown keys are errors. See `docs/scenarios.md`.

pub use crate::scenario_file::ScenarioFile;
use std::path::Path;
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
    /// A simulation of a plant that differs from the robot file failed: the message names what
    /// differs (`[plant]` keys, `plant_robot`), the likely cause.
    #[error("{file}: {source} (the simulated plant differs from the model: {plant})")]
    PlantSim {
        file: String,
        plant: String,
        source: Box<taut_sim::SimError>,
    },
    #[error("{file}: cannot plan: {source}")]
    Plan { file: String, source: Box<PlanError> },
}

/// Most grid points of a plan (`grid_points` times the segments of a `waypoints` path): planning
/// takes up to about 1.4 kB per point (the time-optimal and smooth timings).
pub const MAX_PLAN_POINTS: usize = 1_000_000;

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
    /// A rigid-body payload's orientation profile, pose path and limits (`None` for a point).
    pub body: Option<crate::scenario_body::BodyRequest>,
    /// The pose path and limits of a payload on a passive `[chain]` (`None` without one).
    pub chain: Option<crate::scenario_body::BodyRequest>,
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
        Self::load_text(&read(path)?, path)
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
            field: short_value(field),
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
        let (path, body, chain) = if robot.params.chain.is_some() {
            let (path, c) = crate::scenario_chain::chain_request(&spec, &robot).map_err(field)?;
            (path, None, Some(c))
        } else if robot.body().is_some() {
            let (path, b) = crate::scenario_body::body_request(&spec, &robot).map_err(field)?;
            (path, Some(b), None)
        } else {
            crate::scenario_body::check_point(&spec.path).map_err(field)?;
            (spec.path.to_spec().map_err(field)?, None, None)
        };
        let speed_limit = match body.as_ref().or(chain.as_ref()) {
            Some(b) => b.limits.speed_limit.map_or(SpeedLimit::Auto, SpeedLimit::Value),
            None => spec.limits.speed_limit(&path).map_err(field)?,
        };
        if let PathSpec::Waypoints(w) = &path {
            let segments = w.points_m().len().saturating_sub(1);
            let total = segments.saturating_mul(spec.planner.grid_points);
            if total > MAX_PLAN_POINTS {
                return Err(field(FieldError::new(
                    "planner.grid_points",
                    spec.planner.grid_points,
                    format!(
                        "on {segments} waypoint segments the plan would hold {total} grid points (grid_points per \
                         segment), more than {MAX_PLAN_POINTS}; use fewer points per segment or fewer waypoints"
                    ),
                )));
            }
        }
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
        spec.checks
            .validate(robot.cable_count(), robot.body().is_some())
            .map_err(field)?;
        crate::robust::spec::parse(&spec.uncertainty).map_err(|e| {
            let name = e.key.strip_prefix("uncertainty.").unwrap_or(&e.key);
            let value: String = spec
                .uncertainty
                .get(name)
                .map(|v| v.to_string())
                .unwrap_or_default()
                .chars()
                .take(80)
                .collect();
            field(FieldError::new(e.key.clone(), value, e.reason))
        })?;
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
            body,
            chain,
            run,
        })
    }

    /// The error of a failed simulation of this scenario: with what makes the simulated plant
    /// differ from the model, when something does (an interruption stays as it is).
    pub fn sim_error(&self, source: taut_sim::SimError) -> ScenarioError {
        let file = self.file.clone();
        let mut differs = Vec::new();
        if let Some(p) = &self.spec.plant_robot {
            differs.push(format!("plant_robot = \"{p}\""));
        }
        if !self.spec.plant.is_empty() {
            let keys: Vec<String> = self
                .spec
                .plant
                .0
                .iter()
                .map(|(k, v)| format!("{k} = {}", crate::plant::short_number(*v)))
                .collect();
            differs.push(format!("[plant] {}", keys.join(", ")));
        }
        match source {
            taut_sim::SimError::Interrupted { .. } | taut_sim::SimError::Config(_) => {
                ScenarioError::Sim { file, source }
            }
            _ if differs.is_empty() => ScenarioError::Sim { file, source },
            _ => ScenarioError::PlantSim {
                file,
                plant: differs.join("; "),
                source: Box::new(source),
            },
        }
    }

    /// Plan the scenario's path (a point payload's; a rigid body's is [`Scenario::plan_body`]).
    pub fn plan(&self) -> Result<Plan, ScenarioError> {
        self.require_point()?;
        taut_planner::plan(&self.robot, &self.request).map_err(|source| ScenarioError::Plan {
            file: self.file.clone(),
            source: Box::new(source),
        })
    }
}

/// The text of the scenario file at `path` ([`crate::input::read_text`]: a regular file of at
/// most [`crate::input::MAX_TEXT_BYTES`]).
pub fn read(path: &Path) -> Result<String, ScenarioError> {
    crate::input::read_text(path, crate::input::MAX_TEXT_BYTES).map_err(|e| ScenarioError::Io {
        file: path.display().to_string(),
        reason: e.0,
    })
}

pub(crate) fn parse(text: &str, file: &str) -> Result<ScenarioFile, ScenarioError> {
    toml::from_str(text).map_err(|e| syntax(text, file, &e))
}

/// The file as a TOML table (for copies with keys set).
pub fn document(text: &str, file: &str) -> Result<toml::Table, ScenarioError> {
    toml::from_str(text).map_err(|e| syntax(text, file, &e))
}

/// Longest excerpt of the offending line shown in a syntax error, characters.
const EXCERPT_CHARS: usize = 100;

/// A TOML error as `line L, column C: message` with an excerpt of at most [`EXCERPT_CHARS`]
/// characters of the line around the column (toml's own rendering repeats the whole line, which in
/// a one-line file is the whole file).
pub fn syntax(text: &str, file: &str, e: &toml::de::Error) -> ScenarioError {
    let full = e.to_string();
    let message = match e.span() {
        Some(span) if full.len() > 4 * EXCERPT_CHARS => {
            let mut start = span.start.min(text.len());
            while !text.is_char_boundary(start) {
                start -= 1;
            }
            let line_start = text[..start].rfind('\n').map_or(0, |i| i + 1);
            let line_end = text[start..].find('\n').map_or(text.len(), |i| start + i);
            let line_no = text[..start].matches('\n').count() + 1;
            let col = text[line_start..start].chars().count() + 1;
            let line: Vec<char> = text[line_start..line_end].chars().collect();
            let from = (col - 1).saturating_sub(EXCERPT_CHARS / 2);
            let to = (from + EXCERPT_CHARS).min(line.len());
            let excerpt: String = line[from..to].iter().collect();
            let (pre, post) = (
                if from > 0 { "..." } else { "" },
                if to < line.len() { "..." } else { "" },
            );
            let caret = " ".repeat(col - 1 - from + pre.len());
            let msg: String = e.message().trim_end().chars().take(4 * EXCERPT_CHARS).collect();
            format!(
                "TOML parse error at line {line_no}, column {col}\n  |\n  | {pre}{excerpt}{post}\n  | {caret}^\n{msg}"
            )
        }
        _ => full.trim_end().to_string(),
    };
    ScenarioError::Syntax {
        file: file.to_string(),
        message,
    }
}

/// `e` with a number that prints long (`1e300` as 301 digits) shown in scientific notation.
pub fn short_value(mut e: FieldError) -> FieldError {
    if e.value.len() > 24 {
        if let Ok(v) = e.value.parse::<f64>() {
            e.value = format!("{v:e}");
        } else {
            e.value = e.value.chars().take(60).collect::<String>() + "...";
        }
    }
    e
}

/// The robot file `target` named by the scenario's `key`, relative to the scenario file.
fn load_robot(scenario: &Path, file: &str, key: &str, target: &str) -> Result<Robot, ScenarioError> {
    let robot_path = crate::input::resolve(scenario, target);
    let field = |reason: String| ScenarioError::Field {
        field: FieldError::new(key, format!("\"{target}\""), reason),
        file: file.to_string(),
    };
    if std::fs::metadata(&robot_path).is_err() {
        return Err(field(format!(
            "no robot file at {} (paths are relative to the scenario file)",
            robot_path.display()
        )));
    }
    let text = crate::input::read_text(&robot_path, crate::input::MAX_TEXT_BYTES)
        .map_err(|e| field(format!("{}: {e}", robot_path.display())))?;
    let shown = robot_path.display().to_string();
    let table: toml::Table = toml::from_str(&text).map_err(|e| match syntax(&text, &shown, &e) {
        ScenarioError::Syntax { message, .. } => field(format!("{shown}: {message}")),
        other => other,
    })?;
    if table.contains_key("path") && table.contains_key("robot") {
        return Err(field(format!(
            "{shown} is a scenario file (it has `robot` and `[path]`), not a robot file"
        )));
    }
    let robot = Robot::from_toml_str(&text, &shown).map_err(|source| match key {
        "robot" => ScenarioError::Robot {
            file: file.to_string(),
            source,
        },
        _ => field(source.to_string()),
    })?;
    Ok(robot)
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
    if plant.body().is_some() != robot.body().is_some() {
        return Err(bad(format!(
            "carries a {} and the robot file a {}: the plant must have the model's payload",
            if plant.body().is_some() {
                "rigid body"
            } else {
                "point"
            },
            if robot.body().is_some() {
                "rigid body"
            } else {
                "point"
            }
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

impl Scenario {
    /// Refuse a scenario whose robot rides on a passive chain (the commands that do not take one).
    pub fn refuse_chain(&self) -> Result<(), ScenarioError> {
        crate::scenario_chain::refuse_chain(&self.robot, "robot", &format!("\"{}\"", self.spec.robot))
            .map_err(|field| ScenarioError::Field {
                file: self.file.clone(),
                field,
            })
    }

    /// Refuse a rigid-body scenario (for the point payload's planner).
    pub fn require_point(&self) -> Result<(), ScenarioError> {
        self.refuse_chain()?;
        match self.body {
            None => Ok(()),
            Some(_) => Err(ScenarioError::Field {
                file: self.file.clone(),
                field: FieldError::new(
                    "robot",
                    format!("\"{}\"", self.spec.robot),
                    crate::scenario_body::BODY_POINT_ONLY,
                ),
            }),
        }
    }

    /// Plan a rigid body's pose path with the scenario's timing (`planner.timing`, or
    /// `--timing`) and verify it ([`taut_planner::body_plan::plan_body`]).
    pub fn plan_body(&self) -> Result<taut_planner::body_plan::BodyPlan, ScenarioError> {
        self.refuse_chain()?;
        let Some(b) = &self.body else {
            return Err(ScenarioError::Field {
                file: self.file.clone(),
                field: FieldError::new(
                    "robot",
                    format!("\"{}\"", self.spec.robot),
                    "its payload is a point: plan it with the point planner",
                ),
            });
        };
        let timing = crate::scenario_body::body_timing(self.request.settings.timing).map_err(|field| {
            ScenarioError::Field {
                file: self.file.clone(),
                field,
            }
        })?;
        let drives = self
            .robot
            .body()
            .filter(|_| b.motor_torque_limits)
            .map(|body| taut_planner::body_drives::body_drives(&body));
        let planned = if timing == taut_planner::body_plan::BodyTiming::RateLimited {
            let s = &self.request.settings;
            let body = self.robot.body().expect("a body scenario");
            let rate = match s.tension_rate_max_n_per_s {
                Some(taut_planner::settings::TensionRateLimit::Value(v)) => Some(v),
                _ => taut_planner::body_rate::body_auto_rate(&body, &b.path),
            };
            let Some(rate_n_per_s) = rate else {
                return Err(ScenarioError::Field {
                    file: self.file.clone(),
                    field: FieldError::new(
                        "limits.tension_rate_max_n_per_s",
                        "\"auto\"",
                        "the body's natural period is undefined on this path; give a number of N/s",
                    ),
                });
            };
            let rate = taut_planner::body_plan::BodyRate {
                rate_n_per_s,
                grid_points: s.rate_grid_points.unwrap_or(
                    s.grid_points
                        .min(taut_planner::rate_limited::DEFAULT_RATE_GRID_POINTS),
                ),
            };
            taut_planner::body_plan::plan_body_rate_limited(
                &self.robot,
                &b.path,
                &b.limits,
                b.dense_factor,
                drives.as_deref(),
                &rate,
            )
        } else {
            taut_planner::body_plan::plan_body_with(
                &self.robot,
                &b.path,
                timing,
                &b.limits,
                b.dense_factor,
                drives.as_deref(),
            )
        };
        planned.map_err(|source| ScenarioError::Plan {
            file: self.file.clone(),
            source: Box::new(PlanError::Body(Box::new(source))),
        })
    }
}

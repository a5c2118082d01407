//! A scenario file as written: its tables, and their conversion into values that cannot be
//! invalid (a [`PathSpec`], a [`SpeedLimit`], [`TensionBounds`], a robot with the overrides
//! applied). Errors name the scenario's key. See `docs/scenarios.md`.

use serde::Deserialize;
use taut_planner::prelude::*;
use taut_planner::waypoints::{SplineSpec, WaypointsSpec};
use taut_robot::params::RobotParams;

/// A speed limit given as a number or as `"auto"`.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(untagged)]
pub enum LimitValue {
    Number(f64),
    Word(String),
}

/// The `[limits]` table.
#[derive(Debug, Clone, PartialEq, Deserialize, Default)]
#[serde(deny_unknown_fields)]
pub struct LimitsSpec {
    /// Path speed limit on a line, waypoints or a spline, m/s, or `"auto"`.
    pub speed_limit_mps: Option<LimitValue>,
    /// Path speed limit on an arc, rad/s, or `"auto"`.
    pub angular_speed_limit_radps: Option<LimitValue>,
    /// Replaces the robot file's lower tension bound, N.
    pub tension_min_n: Option<f64>,
    /// Replaces the robot file's upper tension bound, N.
    pub tension_max_n: Option<f64>,
    /// Bound on every cable's tension rate `|dT_i/dt|`, N/s, or `"auto"` (the rate-limited timing).
    pub tension_rate_max_n_per_s: Option<taut_planner::settings::TensionRateLimit>,
}

impl LimitsSpec {
    /// The tension bounds of the scenario: the robot file's, with the keys set here replacing them.
    pub fn bounds(&self, robot: TensionBounds) -> Result<TensionBounds, FieldError> {
        TensionBounds::new(
            self.tension_min_n.unwrap_or(robot.min_n()),
            self.tension_max_n.unwrap_or(robot.max_n()),
        )
    }

    /// The speed limit of `path`: `speed_limit_mps` on a line, waypoints or a spline,
    /// `angular_speed_limit_radps` on an arc (the other key is an error).
    pub fn speed_limit(&self, path: &PathSpec) -> Result<SpeedLimit, FieldError> {
        let (key, other, value) = match path {
            PathSpec::Arc(_) => (
                "limits.angular_speed_limit_radps",
                ("limits.speed_limit_mps", &self.speed_limit_mps),
                &self.angular_speed_limit_radps,
            ),
            _ => (
                "limits.speed_limit_mps",
                (
                    "limits.angular_speed_limit_radps",
                    &self.angular_speed_limit_radps,
                ),
                &self.speed_limit_mps,
            ),
        };
        if other.1.is_some() {
            return Err(FieldError::new(
                other.0,
                "(set)",
                format!(
                    "does not apply to a path of kind \"{}\"; use `{key}`",
                    path.kind()
                ),
            ));
        }
        match value {
            None => Err(FieldError::new(
                key,
                "(missing)",
                "a path speed limit is required: a number > 0 or \"auto\"",
            )),
            Some(LimitValue::Number(v)) if v.is_finite() && *v > 0.0 => Ok(SpeedLimit::Value(*v)),
            Some(LimitValue::Number(v)) => {
                Err(FieldError::new(key, v, "must be a finite number > 0 or \"auto\""))
            }
            Some(LimitValue::Word(w)) if w == "auto" => Ok(SpeedLimit::Auto),
            Some(LimitValue::Word(w)) => Err(FieldError::new(
                key,
                format!("\"{w}\""),
                "must be a number > 0 or \"auto\"",
            )),
        }
    }
}

/// The `[overrides]` table: changes to the robot file for this scenario (planner, controller and
/// simulation alike). Unset keys keep the robot file's values.
#[derive(Debug, Clone, PartialEq, Deserialize, Default)]
#[serde(deny_unknown_fields)]
pub struct Overrides {
    /// Payload mass `M`, kg.
    pub payload_mass_kg: Option<f64>,
    /// Diameter of both cables, m.
    pub cable_diameter_m: Option<f64>,
    /// Young's modulus of both cables, Pa.
    pub cable_youngs_modulus_pa: Option<f64>,
    /// Damping of both cables, N s/m.
    pub cable_damping_ns_per_m: Option<f64>,
    /// Route length (drive pulley to exit point) of both cables, m.
    pub route_length_m: Option<f64>,
    /// A passive chain's links: `chain.links.K.FIELD` ([`crate::chain_keys`]).
    pub chain: Option<toml::Table>,
}

impl Overrides {
    /// `(scenario key, robot-file key, value)` of every key set.
    fn set(&self) -> impl Iterator<Item = (&'static str, &'static str, f64)> {
        [
            (
                "overrides.payload_mass_kg",
                "payload.mass_kg",
                self.payload_mass_kg,
            ),
            (
                "overrides.cable_diameter_m",
                "cables[*].diameter_m",
                self.cable_diameter_m,
            ),
            (
                "overrides.cable_youngs_modulus_pa",
                "cables[*].youngs_modulus_pa",
                self.cable_youngs_modulus_pa,
            ),
            (
                "overrides.cable_damping_ns_per_m",
                "cables[*].damping_ns_per_m",
                self.cable_damping_ns_per_m,
            ),
            (
                "overrides.route_length_m",
                "cables[*].route_length_m",
                self.route_length_m,
            ),
        ]
        .into_iter()
        .filter_map(|(user, key, v)| v.map(|v| (user, key, v)))
    }

    /// The robot file's parameters with these changes, each validated like the robot file (an
    /// error names the scenario's key).
    pub fn apply(&self, params: &RobotParams) -> Result<RobotParams, FieldError> {
        let p = self
            .set()
            .try_fold(params.clone(), |p, (user, key, v)| p.with_scalar(key, v, user))?;
        let Some(chain) = &self.chain else {
            return Ok(p);
        };
        let mut links = Vec::new();
        crate::chain_keys::flatten("chain", chain, &mut links)
            .map_err(|e| FieldError::new("overrides.chain", "(a table)", e))?;
        links.iter().try_fold(p, |p, (name, v)| {
            crate::chain_keys::apply_link(&p, name, *v, &format!("overrides.{name}"))
        })
    }
}

/// The `[path]` table as written: every key of every kind, so that a wrong type is reported with
/// its line and column (serde's tagged enums lose positions), then checked against `kind`.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RawPath {
    pub kind: PathKind,
    pub start_m: Option<[f64; 2]>,
    pub end_m: Option<[f64; 2]>,
    pub center_m: Option<[f64; 2]>,
    pub radius_m: Option<f64>,
    pub start_angle_rad: Option<f64>,
    pub sweep_rad: Option<f64>,
    /// Waypoints and splines: the points, m.
    pub points_m: Option<Vec<[f64; 2]>>,
    /// Waypoints: rest at each waypoint (default true).
    pub rest: Option<bool>,
    /// A rigid body: its constant orientation along the path, rad.
    pub orientation_rad: Option<f64>,
    /// A rigid body: its orientation at the start and at the end (linear in between), rad.
    pub orientation_start_rad: Option<f64>,
    pub orientation_end_rad: Option<f64>,
    /// A rigid body on waypoints or a spline: its orientation at each point of `points_m`, rad.
    pub orientations_rad: Option<Vec<f64>>,
    /// A rigid body: the length `rho` that turns radians into metres in the path coordinate
    /// `ds^2 = dx^2 + dy^2 + (rho dphi)^2`, m (default the body's radius of gyration).
    pub rotation_length_m: Option<f64>,
}

/// Path kinds a scenario can name.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum PathKind {
    Line,
    Arc,
    Waypoints,
    Spline,
}

impl RawPath {
    /// The path this table describes, validated ([`PathSpec::validate`]); errors name the key.
    pub fn to_spec(&self) -> Result<PathSpec, FieldError> {
        let spec = self.build()?;
        spec.validate()?;
        Ok(spec)
    }

    /// The path this table describes, its keys checked against its kind; a line is not yet
    /// checked for a nonzero length (a rigid body may turn at a fixed point).
    pub fn build(&self) -> Result<PathSpec, FieldError> {
        let kind = match self.kind {
            PathKind::Line => "line",
            PathKind::Arc => "arc",
            PathKind::Waypoints => "waypoints",
            PathKind::Spline => "spline",
        };
        let missing = |name: &str| {
            FieldError::new(
                format!("path.{name}"),
                "(missing)",
                format!("required for kind \"{kind}\""),
            )
        };
        let need = |name: &str, v: Option<[f64; 2]>| v.ok_or_else(|| missing(name));
        let needf = |name: &str, v: Option<f64>| v.ok_or_else(|| missing(name));
        // the keys each kind takes; any other key set is an error
        let takes: &[&str] = match self.kind {
            PathKind::Line => &["start_m", "end_m"],
            PathKind::Arc => &["center_m", "radius_m", "start_angle_rad", "sweep_rad"],
            PathKind::Waypoints => &["points_m", "rest"],
            PathKind::Spline => &["points_m"],
        };
        let set = [
            ("start_m", self.start_m.is_some()),
            ("end_m", self.end_m.is_some()),
            ("center_m", self.center_m.is_some()),
            ("radius_m", self.radius_m.is_some()),
            ("start_angle_rad", self.start_angle_rad.is_some()),
            ("sweep_rad", self.sweep_rad.is_some()),
            ("points_m", self.points_m.is_some()),
            ("rest", self.rest.is_some()),
        ];
        if let Some((name, _)) = set.iter().find(|(name, s)| *s && !takes.contains(name)) {
            return Err(FieldError::new(
                format!("path.{name}"),
                "(set)",
                format!("does not apply to kind \"{kind}\""),
            ));
        }
        let spec = match self.kind {
            PathKind::Line => PathSpec::Line(Line {
                start_m: need("start_m", self.start_m)?,
                end_m: need("end_m", self.end_m)?,
            }),
            PathKind::Arc => PathSpec::Arc(Arc {
                center_m: need("center_m", self.center_m)?,
                radius_m: needf("radius_m", self.radius_m)?,
                start_angle_rad: self.start_angle_rad.unwrap_or(0.0),
                sweep_rad: needf("sweep_rad", self.sweep_rad)?,
            }),
            PathKind::Waypoints | PathKind::Spline => {
                let points_m = self.points_m.clone().ok_or_else(|| missing("points_m"))?;
                if self.kind == PathKind::Waypoints {
                    let rest = self.rest.unwrap_or(true);
                    PathSpec::Waypoints(Waypoints::try_from(WaypointsSpec { points_m, rest })?)
                } else {
                    PathSpec::Spline(Spline::try_from(SplineSpec { points_m })?)
                }
            }
        };
        Ok(spec)
    }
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
    pub plant: crate::plant::PlantSpec,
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
    /// Distributions of `[plant]` keys for `taut robust` and `checks.slack_probability_max`
    /// (their shape and parameters are checked when the scenario loads, by `crate::robust::spec`).
    #[serde(default)]
    pub uncertainty: toml::Table,
}

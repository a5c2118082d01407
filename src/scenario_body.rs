//! A scenario of a rigid-body payload: the orientation profile of its `[path]`, the pose path,
//! the body's speed limit and timing, checked once when the scenario loads (docs/scenarios.md,
//! "Rigid bodies").
//!
//! The orientation keys of `[path]`: `orientation_rad` (constant), `orientation_start_rad` with
//! `orientation_end_rad` (from one to the other, linear in the position's path coordinate), or
//! `orientations_rad` (one per point of `points_m`, waypoints and splines). Without any of them
//! the orientation is constant at 0 rad. On a point payload each of them is an error.

use crate::scenario_file::ScenarioFile;
use crate::scenario_file::{LimitValue, PathKind, RawPath};
use taut_planner::body_plan::{gyration_radius_m, BodyLimits, BodyTiming};
use taut_planner::pose_path::{Orientation, PosePath};
use taut_planner::prelude::*;
use taut_robot::Robot;

/// Largest orientation a scenario may name, rad (about 16 turns).
pub const MAX_ORIENTATION_RAD: f64 = 100.0;

/// The rigid body's part of a scenario: what `taut plan` hands to [`taut_planner::body_plan`].
#[derive(Debug, Clone)]
pub struct BodyRequest {
    pub orientation: Orientation,
    /// No orientation key was given (constant 0 rad).
    pub orientation_default: bool,
    /// `rho`, m, and whether it is the radius of gyration (no `path.rotation_length_m`).
    pub rho_m: f64,
    pub rho_default: bool,
    pub path: PosePath,
    pub limits: BodyLimits,
    pub dense_factor: usize,
    /// The drives' torque limits are rows of the timing (`planner.motor_torque_limits`).
    pub motor_torque_limits: bool,
}

/// The orientation keys of `[path]` that are set, by name.
pub fn orientation_keys(p: &RawPath) -> Vec<&'static str> {
    [
        ("orientation_rad", p.orientation_rad.is_some()),
        ("orientation_start_rad", p.orientation_start_rad.is_some()),
        ("orientation_end_rad", p.orientation_end_rad.is_some()),
        ("orientations_rad", p.orientations_rad.is_some()),
        ("rotation_length_m", p.rotation_length_m.is_some()),
    ]
    .into_iter()
    .filter_map(|(k, set)| set.then_some(k))
    .collect()
}

/// A point payload's scenario names no orientation key.
pub fn check_point(p: &RawPath) -> Result<(), FieldError> {
    match orientation_keys(p).first() {
        None => Ok(()),
        Some(k) => Err(FieldError::new(
            format!("path.{k}"),
            "(set)",
            "the robot's payload is a point, which has no orientation: orientation keys apply to a rigid \
             body ([payload] kind = \"body\"); remove the key",
        )),
    }
}

fn angle(key: &str, v: f64) -> Result<f64, FieldError> {
    if v.is_finite() && v.abs() <= MAX_ORIENTATION_RAD {
        Ok(v)
    } else {
        Err(FieldError::new(
            format!("path.{key}"),
            v,
            format!("must be a finite orientation (rad) with |value| <= {MAX_ORIENTATION_RAD}"),
        ))
    }
}

/// The orientation profile of `[path]` (constant 0 rad without a key) and whether it was the
/// default.
pub fn orientation(p: &RawPath) -> Result<(Orientation, bool), FieldError> {
    let constant = p.orientation_rad.is_some();
    let linear = p.orientation_start_rad.is_some() || p.orientation_end_rad.is_some();
    let each = p.orientations_rad.is_some();
    if [constant, linear, each].iter().filter(|&&b| b).count() > 1 {
        let keys: Vec<String> = orientation_keys(p)
            .into_iter()
            .filter(|k| *k != "rotation_length_m")
            .map(|k| format!("path.{k}"))
            .collect();
        return Err(FieldError::new(
            keys[0].clone(),
            "(set)",
            format!(
                "give one orientation profile: {} are set; use orientation_rad (constant), \
                 orientation_start_rad with orientation_end_rad, or orientations_rad (one per point)",
                keys.join(", ")
            ),
        ));
    }
    if constant {
        let phi = angle("orientation_rad", p.orientation_rad.unwrap_or(0.0))?;
        return Ok((Orientation::Constant { phi_rad: phi }, false));
    }
    if linear {
        let need = |k: &str, v: Option<f64>, other: &str| {
            v.ok_or_else(|| {
                FieldError::new(
                    format!("path.{k}"),
                    "(missing)",
                    format!("required with path.{other}: the orientation goes from the start to the end"),
                )
            })
        };
        let start = need(
            "orientation_start_rad",
            p.orientation_start_rad,
            "orientation_end_rad",
        )?;
        let end = need(
            "orientation_end_rad",
            p.orientation_end_rad,
            "orientation_start_rad",
        )?;
        return Ok((
            Orientation::Linear {
                start_rad: angle("orientation_start_rad", start)?,
                end_rad: angle("orientation_end_rad", end)?,
            },
            false,
        ));
    }
    if let Some(each) = &p.orientations_rad {
        if !matches!(p.kind, PathKind::Waypoints | PathKind::Spline) {
            return Err(FieldError::new(
                "path.orientations_rad",
                "(set)",
                "applies to kinds \"waypoints\" and \"spline\" (one orientation per point of points_m); on a line or \
                 an arc use orientation_rad or orientation_start_rad with orientation_end_rad",
            ));
        }
        let n = p.points_m.as_ref().map_or(0, Vec::len);
        if each.len() != n {
            return Err(FieldError::new(
                "path.orientations_rad",
                format!("{} value(s)", each.len()),
                format!("needs one orientation (rad) per point of path.points_m: {n}"),
            ));
        }
        for (k, v) in each.iter().enumerate() {
            angle(&format!("orientations_rad[{k}]"), *v)?;
        }
        return Ok((
            Orientation::Waypoints {
                phi_rad: each.clone(),
            },
            false,
        ));
    }
    Ok((Orientation::Constant { phi_rad: 0.0 }, true))
}

/// The timing of a rigid body's plan.
pub fn body_timing(t: TimingMethod) -> Result<BodyTiming, FieldError> {
    Ok(match t {
        TimingMethod::Quintic => BodyTiming::Quintic,
        TimingMethod::TimeOptimal => BodyTiming::TimeOptimal,
        TimingMethod::Smooth => BodyTiming::Smooth,
        TimingMethod::RateLimited => BodyTiming::RateLimited,
    })
}

/// `[planner]` keys that mean nothing for a rigid body's planner, set away from their defaults.
pub(crate) fn check_planner(
    s: &PlannerSettings,
    limits: &crate::scenario_file::LimitsSpec,
    what: &str,
) -> Result<(), FieldError> {
    let d = PlannerSettings::default();
    let refuse = |key: &str, value: String, why: &str| {
        Err(FieldError::new(
            key,
            value,
            format!("does not apply to {what}: {why}; remove the key"),
        ))
    };
    if s.quintic_rule != d.quintic_rule {
        return refuse(
            "planner.quintic_rule",
            format!("\"{}\"", s.quintic_rule),
            "its quintic is the shortest one that meets every wrench facet at every grid point",
        );
    }
    if s.time_scale != d.time_scale {
        return refuse(
            "planner.time_scale",
            s.time_scale.to_string(),
            "its plan is the shortest the tensions allow (slower plans are not offered yet)",
        );
    }
    if s.allow_violation {
        return refuse(
            "planner.allow_violation",
            "true".into(),
            "a body's plan that fails its verification is refused",
        );
    }
    for (key, set) in [
        ("planner.jerk_limit", s.jerk_limit.is_some()),
        ("planner.smooth_window_s", s.smooth_window_s.is_some()),
    ] {
        if set {
            return refuse(
                key,
                "(set)".into(),
                "a body's smooth timing averages over its natural period and is slowed down until it verifies",
            );
        }
    }
    if s.timing != TimingMethod::RateLimited {
        for (key, set) in [
            ("planner.rate_grid_points", s.rate_grid_points.is_some()),
            (
                "limits.tension_rate_max_n_per_s",
                limits.tension_rate_max_n_per_s.is_some(),
            ),
        ] {
            if set {
                return refuse(
                    key,
                    "(set)".into(),
                    &format!(
                        "the tension rate of {what} is bounded and checked by its rate-limited timing only (timing = \"rate-limited\")"
                    ),
                );
            }
        }
    }
    if s.smooth_tension_margin_n != d.smooth_tension_margin_n {
        return refuse(
            "planner.smooth_tension_margin_n",
            s.smooth_tension_margin_n.to_string(),
            "a body's timings plan inside the tension bounds themselves",
        );
    }
    Ok(())
}

/// The speed limit on a body's path coordinate (m/s on every path kind; `"auto"`: none).
fn speed_limit(limits: &crate::scenario_file::LimitsSpec) -> Result<Option<f64>, FieldError> {
    let key = "limits.speed_limit_mps";
    if limits.angular_speed_limit_radps.is_some() {
        return Err(FieldError::new(
            "limits.angular_speed_limit_radps",
            "(set)",
            "a rigid body's path coordinate is in metres on every path kind (ds^2 = dx^2 + dy^2 + (rho dphi)^2): \
             use limits.speed_limit_mps",
        ));
    }
    match &limits.speed_limit_mps {
        None => Err(FieldError::new(
            key,
            "(missing)",
            "a path speed limit is required: a number > 0 (m/s of the pose coordinate) or \"auto\"",
        )),
        Some(LimitValue::Number(v)) if v.is_finite() && *v > 0.0 => Ok(Some(*v)),
        Some(LimitValue::Number(v)) => {
            Err(FieldError::new(key, v, "must be a finite number > 0 or \"auto\""))
        }
        Some(LimitValue::Word(w)) if w == "auto" => Ok(None),
        Some(LimitValue::Word(w)) => Err(FieldError::new(
            key,
            format!("\"{w}\""),
            "must be a number > 0 or \"auto\"",
        )),
    }
}

/// The body's path (a line may start and end at one point if the orientation changes) and its
/// request, checked; the position path for [`PlanRequest`].
pub fn body_request(spec: &ScenarioFile, robot: &Robot) -> Result<(PathSpec, BodyRequest), FieldError> {
    let body = robot
        .body()
        .ok_or_else(|| FieldError::new("robot", "(point)", "not a rigid body"))?;
    check_planner(&spec.planner, &spec.limits, "a rigid body")?;
    body_timing(spec.planner.timing)?;
    pose_request(spec, gyration_radius_m(&body))
}

/// A pose path's request (a rigid body's, or a chain's payload's): the path with its orientation
/// profile and `rho` (default `rho_default_m`), the limits; the position path for
/// [`PlanRequest`]. The planner's keys are checked by the caller.
pub(crate) fn pose_request(
    spec: &ScenarioFile,
    rho_default_m: f64,
) -> Result<(PathSpec, BodyRequest), FieldError> {
    let path = spec.path.build()?;
    if !matches!(path, PathSpec::Line(_)) {
        path.validate()?;
    }
    let (orientation, orientation_default) = orientation(&spec.path)?;
    let (rho_m, rho_default) = match spec.path.rotation_length_m {
        Some(r) => {
            if !(r.is_finite() && r > 0.0 && r <= 1e3) {
                return Err(FieldError::new(
                    "path.rotation_length_m",
                    r,
                    "must be a finite length > 0 and <= 1000 (m)",
                ));
            }
            (r, false)
        }
        None => (rho_default_m, true),
    };
    let pose = PosePath::new(&path, &orientation, rho_m).map_err(|mut e| {
        // the pose path's own names for the profile, as the scenario spells it
        e.key = e
            .key
            .replace("path.orientation.phi_rad", "path.orientations_rad")
            .replace("path.orientation.start_rad", "path.orientation_start_rad")
            .replace("path.orientation.end_rad", "path.orientation_end_rad");
        if e.key.starts_with("path.points_m") && matches!(path, PathSpec::Line(_)) {
            e.key = "path.end_m".into();
            e.reason =
                "equals path.start_m and the orientation does not change: the body would not move".into();
        }
        e
    })?;
    let s = &spec.planner;
    s.validate()?;
    let limits = BodyLimits {
        speed_limit: speed_limit(&spec.limits)?,
        acceleration_limit: s.acceleration_limit,
        grid_points: s.grid_points,
    };
    let request = BodyRequest {
        orientation,
        orientation_default,
        rho_m,
        rho_default,
        path: pose,
        limits,
        dense_factor: s.dense_factor,
        motor_torque_limits: s.motor_torque_limits,
    };
    Ok((path, request))
}

/// Why the point payload's planner refuses a rigid body ([`crate::Scenario::require_point`]).
pub const BODY_POINT_ONLY: &str = "its payload is a rigid body ([payload] kind = \"body\"): the point \
    payload's planner (path envelopes, the rate-limited timing, the quintic rules) does not take it; the \
    body's planner does (`Scenario::plan_body`)";

//! The figures of a rigid body: its plan's tensions and profile against time, and the scene (the
//! workspace at an orientation with the path and the platform drawn along it); the workspace and
//! the total-orientation workspace of `taut sew`.

use super::figures::{planned_speed_panel, planned_tensions_figure, tension_limits_n, with_cable_name};
use super::model::{Figure, Panel, Series};
use super::sew::{workspace_svg, PlatformPose, WorkspaceView};
use super::svg::colors;
use crate::report_body::BodySample;
use nalgebra::Vector3;
use taut_robot::body::{body_sew_map, OrientationMap};
use taut_robot::prelude::*;

/// The view of a body robot's workspace: cells, exits and the legend's words.
fn view(
    robot: &Robot,
    title: String,
    cells: Vec<(f64, f64, SewClass)>,
    nx: usize,
    ny: usize,
    labels: [String; 3],
) -> WorkspaceView {
    let m = robot.cable_count();
    let [feasible_label, overload_label, slack_label] = labels;
    WorkspaceView {
        width_m: robot.params.base.width_m,
        height_m: robot.params.base.height_m,
        nx,
        ny,
        cells,
        exits: (0..m).map(|i| robot.exit_point(i)).collect(),
        exit_names: (0..m)
            .map(|i| with_cable_name(robot, i, format!("A{}", i + 1)))
            .collect(),
        arm_base: None,
        base_label: String::new(),
        title,
        exits_label: format!("cable exits A1..A{m}"),
        feasible_label,
        overload_label,
        slack_label,
        platforms: Vec::new(),
    }
}

/// The legend's words for the classes of a body's map at one orientation.
fn class_labels(robot: &Robot, phi: f64) -> [String; 3] {
    let (tmin, tmax) = tension_limits_n(robot);
    [
        format!("tensions in [{tmin}, {tmax}] N hold it at {phi} rad"),
        format!("only with a tension > {tmax} N"),
        format!("not even with unbounded tensions >= {tmin} N (or singular)"),
    ]
}

/// The body at pose `q`.
fn platform(robot: &Robot, q: Vector3<f64>) -> Option<PlatformPose> {
    let body = robot.body()?;
    let rot = taut_robot::body::rotation(q.z);
    let outline: Vec<Vector2<f64>> = body
        .params
        .outline_body_m
        .iter()
        .map(|p| q.xy() + rot * Vector2::from(*p))
        .collect();
    let size = body
        .params
        .outline_body_m
        .iter()
        .map(|p| Vector2::from(*p).norm())
        .fold(0.0, f64::max);
    Some(PlatformPose {
        outline,
        attachments: (0..body.cable_count())
            .map(|i| body.attachment_world(q, i))
            .collect(),
        origin: q.xy(),
        heading: q.xy() + rot * Vector2::new(size, 0.0),
    })
}

/// The workspace of a body robot at orientation `phi` (rad), with `path` and the platform at
/// `poses` drawn on it.
pub fn body_scene(
    name: &str,
    robot: &Robot,
    phi: f64,
    path: &[(f64, f64)],
    poses: &[Vector3<f64>],
    title: &str,
) -> String {
    let (nx, ny) = (72, 72);
    let cells = body_sew_map(robot, phi, nx, ny)
        .map(|m| m.points.iter().map(|p| (p.x_m, p.y_m, p.class)).collect())
        .unwrap_or_default();
    let mut v = view(
        robot,
        format!("{name}: {title}"),
        cells,
        nx,
        ny,
        class_labels(robot, phi),
    );
    v.platforms = poses.iter().filter_map(|q| platform(robot, *q)).collect();
    workspace_svg(name, &v, path)
}

/// The total-orientation workspace: every orientation feasible, some, none.
pub fn orientation_figure(name: &str, robot: &Robot, map: &OrientationMap) -> String {
    let n = map.orientations_rad.len();
    let cells = map
        .points
        .iter()
        .map(|p| {
            let c = if p.feasible == n {
                SewClass::Feasible
            } else if p.feasible > 0 {
                SewClass::Overload
            } else {
                SewClass::Slack
            };
            (p.x_m, p.y_m, c)
        })
        .collect();
    let (a, b) = (
        map.orientations_rad.first().copied().unwrap_or(0.0),
        map.orientations_rad.last().copied().unwrap_or(0.0),
    );
    let (tmin, tmax) = tension_limits_n(robot);
    let v = view(
        robot,
        format!("{name}: total-orientation workspace, {n} orientations in [{a:.4}, {b:.4}] rad"),
        cells,
        map.nx,
        map.ny,
        [
            format!("held in [{tmin}, {tmax}] N at every orientation"),
            "at some of them".into(),
            "at none".into(),
        ],
    );
    workspace_svg(name, &v, &[])
}

/// A rigid body's plan: `tensions.svg` (each cable's model tension against time, the bounds),
/// `profile.svg` (the pose coordinate's speed, the orientation and its rate) and `scene.svg`
/// (the workspace at the start orientation, the path, the platform at nine poses).
pub fn body_plan_figures(
    name: &str,
    robot: &Robot,
    samples: &[BodySample],
    speed_limit: Option<f64>,
) -> Vec<(String, String)> {
    let tensions = planned_tensions_figure(name, robot, "the rigid body's model", &|i| {
        samples.iter().map(|p| (p.time_s, p.tension_n[i])).collect()
    });
    let series = |label: &str, f: &dyn Fn(&BodySample) -> f64, c| {
        Series::solid(label, c, samples.iter().map(|p| (p.time_s, f(p))).collect())
    };
    let profile = Figure {
        scenario: name.into(),
        title: format!("{name}: planned speed and orientation"),
        x_label: "time [s]".into(),
        panels: vec![
            planned_speed_panel(samples.iter().map(|p| (p.time_s, p.sd)).collect(), speed_limit),
            Panel {
                y_label: "orientation [rad]".into(),
                series: vec![series("phi", &|p| p.q.z, colors(0).0)],
                ..Panel::default()
            },
            Panel {
                y_label: "orientation rate [rad/s]".into(),
                series: vec![series("phi rate", &|p| p.qd.z, colors(1).0)],
                ..Panel::default()
            },
        ],
    };
    let path: Vec<(f64, f64)> = samples.iter().map(|p| (p.q.x, p.q.y)).collect();
    let poses: Vec<Vector3<f64>> = (0..9)
        .filter_map(|k| {
            samples
                .get(k * (samples.len().saturating_sub(1)) / 8)
                .map(|p| p.q)
        })
        .collect();
    let phi0 = samples.first().map_or(0.0, |p| p.q.z);
    let scene = body_scene(
        name,
        robot,
        phi0,
        &path,
        &poses,
        &format!("path and platform on the workspace at the start orientation {phi0:.4} rad"),
    );
    vec![
        ("tensions.svg".into(), tensions.svg()),
        ("profile.svg".into(), profile.svg()),
        ("scene.svg".into(), scene),
    ]
}

/// A rigid body's simulated orientation against its plan, and the orientation error, against
/// time (`None` when the samples carry no orientation: a point payload).
pub fn orientation_error_figure(name: &str, samples: &[taut_sim::TickSample]) -> Option<(String, String)> {
    let ser = |f: &dyn Fn(&taut_sim::TickSample) -> Option<f64>| -> Vec<(f64, f64)> {
        samples
            .iter()
            .filter_map(|s| f(s).map(|v| (s.time_s, v)))
            .collect()
    };
    let error = ser(&|s| s.orientation_error_rad);
    if error.is_empty() {
        return None;
    }
    let (dark, light) = colors(0);
    let fig = Figure {
        scenario: name.into(),
        title: format!("{name}: planned and simulated orientation of the rigid body"),
        x_label: "time [s]".into(),
        panels: vec![
            Panel {
                y_label: "orientation [rad]".into(),
                series: vec![
                    Series::solid("phi actual", dark, ser(&|s| s.orientation_rad)),
                    Series::dashed("phi planned", light, ser(&|s| s.planned_orientation_rad)),
                ],
                ..Panel::default()
            },
            Panel {
                y_label: "planned - actual [mrad]".into(),
                series: vec![Series::solid(
                    "orientation error",
                    colors(1).0,
                    error.iter().map(|&(t, e)| (t, 1e3 * e)).collect(),
                )],
                ..Panel::default()
            },
        ],
    };
    Some(("orientation_error.svg".into(), fig.svg()))
}

//! What does not change during a run: the machine (base, exits, the arm's base joint where it
//! has one), the static equilibrium workspace, the planned path, the styles of the scene and
//! the limit lines.

use crate::layout::*;
use crate::send::{p2, put, rectangle, send_scalars};
use crate::styles::exit_labels;
use crate::TelemetryError;
use nalgebra::Vector2;
use re_sdk::RecordingStream;
use re_sdk_types::archetypes::{Image, LineStrips2D, Points2D, Transform3D};
use re_sdk_types::components::Color;
use taut_planner::path::Path as _;
use taut_planner::Plan;
use taut_robot::prelude::{sew_map, SewClass};
use taut_robot::Robot;

/// Target size of a cell of the workspace image, m.
pub(crate) const SEW_CELL_M: f64 = 0.005;
/// Everything static, the limit lines at `t = 0` and `t = tf`, and the envelopes on `l`; the
/// series' names and the envelopes' extents go into `plots`.
pub(crate) fn log_all(
    rec: &RecordingStream,
    robot: &Robot,
    plan: &Plan,
    tension_lines: &[(String, f64)],
    plots: &mut crate::views::Plots,
) -> Result<(), TelemetryError> {
    scene(rec, robot, plan)?;
    plots.names = crate::styles::series_styles(rec, robot, tension_lines)?;
    limits(
        rec,
        tension_lines,
        &torque_limit_values(&robot.params.cables),
        &[0.0, plan.tf_s.max(0.0)],
    )?;
    crate::envelopes::envelopes(rec, plan, plots)
}

fn scene(rec: &RecordingStream, robot: &Robot, plan: &Plan) -> Result<(), TelemetryError> {
    let b = &plan.request.bounds;
    machine(rec, robot, (b.min_n(), b.max_n()))?;
    let path: Vec<Vector2<f64>> = plan.grid.iter().map(|g| g.x).collect();
    let ends = (plan.request.path.at(0.0).x, plan.request.path.at(plan.length).x);
    path_line(rec, &path, ends)?;
    payload_styles(rec, robot.params.payload.disk_radius_m)
}

/// The machine: the Y flip, base, frame, the workspace map (a free point payload's), the tension
/// colour scale from `tension_range.0` to `.1` N, the exits, the arm's base joint, and the
/// styles of the arm and the cables.
pub(crate) fn machine(
    rec: &RecordingStream,
    robot: &Robot,
    tension_range: (f64, f64),
) -> Result<(), TelemetryError> {
    // Rerun's 2-D views draw +Y down; the view is rooted at `/`, so this flip applies
    put(rec, WORLD, &Transform3D::from_scale([1.0, -1.0, 1.0]))?;
    let (w, h) = (robot.params.base.width_m, robot.params.base.height_m);
    let (hw, hh) = (w / 2.0, h / 2.0);
    put(
        rec,
        BASE,
        &LineStrips2D::new([rectangle(hw, hh)])
            .with_colors([GREY])
            .with_radii([0.002f32])
            .with_draw_order(-5.0),
    )?;
    // the exits may lie outside the base rectangle: the frame holds both, with a margin of 8 %
    // of its height
    let m = robot.cable_count();
    let exits: Vec<Vector2<f64>> = (0..m).map(|i| robot.exit_point(i)).collect();
    let (ex, ey) = exits
        .iter()
        .fold((hw, hh), |(x, y), a| (x.max(a.x.abs()), y.max(a.y.abs())));
    let margin = 0.08 * 2.0 * ey;
    // room on the right for the tension colour scale and its labels
    put(
        rec,
        FRAME,
        &LineStrips2D::new([rectangle(ex + margin + 0.6 * ey, ey + margin)])
            .with_colors([Color::TRANSPARENT])
            .with_radii([0.0005f32]),
    )?;
    // the workspace map is a free point payload's
    if robot.body().is_none() && robot.params.chain.is_none() {
        sew_image(rec, robot)?;
    }
    crate::tension_scale::tension_scale(rec, ex + margin, ey, tension_range)?;
    // each exit in its cable's colour: the scene is the colour key of the plots
    put(
        rec,
        EXITS,
        &Points2D::new(exits.iter().map(|a| p2(a.x, a.y)))
            .with_labels(exit_labels(robot))
            .with_colors((0..m).map(series_color))
            .with_radii([0.012f32])
            .with_draw_order(6.0),
    )?;
    if let Some(arm) = robot.arm() {
        let o = arm.base_joint();
        put(
            rec,
            ARM_BASE,
            &Points2D::new([p2(o.x, o.y)])
                .with_labels(["O"])
                .with_colors([ARM_COLOR])
                .with_radii([0.015f32])
                .with_draw_order(6.0),
        )?;
    }
    if robot.arm().is_some() {
        put(
            rec,
            ARM,
            &LineStrips2D::update_fields()
                .with_colors([ARM_COLOR])
                .with_radii([0.012f32])
                .with_draw_order(2.0),
        )?;
    }
    for i in 0..m {
        put(
            rec,
            &cable(i),
            &LineStrips2D::update_fields().with_draw_order(3.0),
        )?;
    }
    Ok(())
}

/// The planned path through `points` and its ends `(start, end)`.
pub(crate) fn path_line(
    rec: &RecordingStream,
    points: &[Vector2<f64>],
    (s, e): (Vector2<f64>, Vector2<f64>),
) -> Result<(), TelemetryError> {
    let path: Vec<[f32; 2]> = points.iter().map(|x| p2(x.x, x.y)).collect();
    put(
        rec,
        PATH,
        &LineStrips2D::new([path])
            .with_colors([PATH_COLOR])
            .with_radii([0.0045f32])
            .with_draw_order(0.0),
    )?;
    // a closed path (a full circle) has one end: two labels on one point would overprint
    let (ends, labels) = if (e - s).norm() < 1e-6 {
        (vec![p2(s.x, s.y)], vec!["start = end"])
    } else {
        (vec![p2(s.x, s.y), p2(e.x, e.y)], vec!["start", "end"])
    };
    put(
        rec,
        PATH_ENDS,
        &Points2D::new(ends)
            .with_labels(labels)
            .with_colors([PATH_COLOR])
            .with_radii([0.008f32])
            .with_draw_order(0.5),
    )
}

/// The payload disk (radius `radius_m`) and the planned payload point, drawn over the cables.
pub(crate) fn payload_styles(rec: &RecordingStream, radius_m: f64) -> Result<(), TelemetryError> {
    put(
        rec,
        PAYLOAD,
        &Points2D::update_fields()
            .with_colors([PAYLOAD_COLOR])
            .with_radii([radius_m as f32])
            .with_draw_order(4.0),
    )?;
    put(
        rec,
        PLANNED_TCP,
        &Points2D::update_fields()
            .with_colors([MAGENTA])
            .with_radii([0.008f32])
            .with_draw_order(5.0),
    )
}

/// The static equilibrium workspace as an image behind the scene, one pixel per grid cell:
/// green where tensions within the limits hold the payload at rest ([`sew_map`]), dark red where
/// that takes a tension above `tension_max`, brown where no tensions of at least `tension_min`
/// can (a cable would go slack), background where the arm cannot reach or is singular.
fn sew_image(rec: &RecordingStream, robot: &Robot) -> Result<(), TelemetryError> {
    let (w, h) = (robot.params.base.width_m, robot.params.base.height_m);
    let (nx, ny) = sew_cells(w, h);
    let map = sew_map(robot, nx, ny);
    class_image(rec, w, h, nx, ny, map.points.iter().map(|p| p.class))
}

/// Grid cells of [`SEW_CELL_M`] over a `w` x `h` m base (2 to 1000 per side).
pub(crate) fn sew_cells(w: f64, h: f64) -> (usize, usize) {
    let cells = |len: f64| ((len / SEW_CELL_M).ceil() as usize).clamp(2, 1000);
    (cells(w), cells(h))
}

/// A workspace map (`nx` x `ny` classes, row-major from the bottom-left corner, over the base
/// rectangle `w` x `h` m centred at the origin) as an image behind the scene, one pixel per cell.
pub(crate) fn class_image(
    rec: &RecordingStream,
    w: f64,
    h: f64,
    nx: usize,
    ny: usize,
    classes: impl Iterator<Item = SewClass>,
) -> Result<(), TelemetryError> {
    let mut rgba = Vec::with_capacity(4 * nx * ny);
    // row-major from the bottom-left corner: under the Y flip image row 0 is drawn at the bottom
    for c in classes {
        rgba.extend_from_slice(&match c {
            SewClass::Feasible => [22, 62, 40, 255],
            SewClass::Overload => [80, 28, 28, 255],
            SewClass::Slack => [52, 40, 30, 255],
            SewClass::Unreachable => [24, 24, 28, 255],
            SewClass::Singular => [70, 70, 70, 255],
        });
    }
    let (cw, ch) = (w / nx as f64, h / ny as f64);
    put(
        rec,
        SEW,
        &Transform3D::from_translation_scale(
            [(-w / 2.0) as f32, (-h / 2.0) as f32, 0.0],
            [cw as f32, ch as f32, 1.0],
        ),
    )?;
    put(
        rec,
        SEW,
        &Image::from_rgba32(rgba, [nx as u32, ny as u32]).with_draw_order(-10.0),
    )
}

/// Points of the limit lines at `times`.
pub(crate) fn limits(
    rec: &RecordingStream,
    tension: &[(String, f64)],
    lim: &[f64],
    times: &[f64],
) -> Result<(), TelemetryError> {
    let flat: Vec<f64> = times.iter().flat_map(|_| tension.iter().map(|l| l.1)).collect();
    send_scalars(rec, TENSION_LIMITS, TIME, times, &flat, tension.len())?;
    let flat: Vec<f64> = times.iter().flat_map(|_| lim.iter().copied()).collect();
    send_scalars(rec, TORQUE_LIMITS, TIME, times, &flat, lim.len())
}

//! What does not change during a run: the machine, the workspace, the planned path, the styles
//! of every series, the limits, and the plan's envelopes against the path coordinate.

use crate::layout::*;
use crate::TelemetryError;
use re_sdk::log::TimeColumn;
use re_sdk::RecordingStream;
use re_sdk_types::archetypes::{Image, LineStrips2D, Points2D, Scalars, SeriesLines, Transform3D};
use re_sdk_types::components::Color;
use taut_planner::path::Path as _;
use taut_planner::Plan;
use taut_robot::params::CableParams;
use taut_robot::prelude::{sew_map, SewClass};
use taut_robot::Robot;

/// Target size of a cell of the workspace image, m.
pub(crate) const SEW_CELL_M: f64 = 0.005;
/// Samples of the planned profile against `l`.
pub(crate) const PROFILE_SAMPLES: usize = 2000;

pub(crate) fn p2(x: f64, y: f64) -> [f32; 2] {
    [x as f32, y as f32]
}

/// The closed outline of the rectangle `|x| <= hw`, `|y| <= hh` centred on the origin.
pub(crate) fn rectangle(hw: f64, hh: f64) -> Vec<[f32; 2]> {
    vec![p2(-hw, -hh), p2(hw, -hh), p2(hw, hh), p2(-hw, hh), p2(-hw, -hh)]
}

/// `log_static` with the error mapped.
pub(crate) fn put(
    rec: &RecordingStream,
    entity: &str,
    what: &dyn re_sdk::AsComponents,
) -> Result<(), TelemetryError> {
    rec.log_static(entity, what)
        .map_err(|e| TelemetryError::log(entity, e))
}

/// The style of the `names.len()` series of a Scalars entity.
pub(crate) fn style(
    rec: &RecordingStream,
    entity: &str,
    names: &[String],
    colors: &[Color],
    widths: &[f32],
) -> Result<(), TelemetryError> {
    put(
        rec,
        entity,
        &SeriesLines::new()
            .with_names(names.iter().map(String::as_str))
            .with_colors(colors.iter().copied())
            .with_widths(widths.iter().copied()),
    )
}

/// Send `times.len()` rows of `k` scalars each (`flat` is row-major) on a duration timeline.
pub(crate) fn send_scalars(
    rec: &RecordingStream,
    entity: &str,
    timeline: &'static str,
    times: &[f64],
    flat: &[f64],
    k: usize,
) -> Result<(), TelemetryError> {
    if times.is_empty() {
        return Ok(());
    }
    let time = TimeColumn::new_duration_secs(timeline, times.iter().copied());
    let cols = Scalars::new(flat.iter().copied())
        .columns(std::iter::repeat_n(k, times.len()))
        .map_err(|e| TelemetryError::log(entity, e))?;
    rec.send_columns(entity, [time], cols)
        .map_err(|e| TelemetryError::log(entity, e))
}

pub(crate) fn names(list: &[&str]) -> Vec<String> {
    list.iter().map(|s| s.to_string()).collect()
}

/// The torque limits as series values: `[+u1, -u1]`, plus `[+u2, -u2]` if motor 2 differs.
pub(crate) fn torque_limit_values(cables: &[CableParams]) -> Vec<f64> {
    let u: Vec<f64> = cables.iter().map(|c| c.motor_torque_max_nm).collect();
    if u.iter().all(|v| *v == u[0]) {
        vec![u[0], -u[0]]
    } else {
        u.iter().flat_map(|v| [*v, -*v]).collect()
    }
}

/// Everything static, the limit lines at `t = 0` and `t = tf`, and the envelopes on `l`.
pub(crate) fn log_all(
    rec: &RecordingStream,
    robot: &Robot,
    plan: &Plan,
    tension_lines: &[(String, f64)],
) -> Result<(), TelemetryError> {
    scene(rec, robot, plan)?;
    series_styles(rec, robot, tension_lines)?;
    limits(
        rec,
        tension_lines,
        &torque_limit_values(&robot.params.cables),
        &[0.0, plan.tf_s.max(0.0)],
    )?;
    envelopes(rec, plan)
}

fn scene(rec: &RecordingStream, robot: &Robot, plan: &Plan) -> Result<(), TelemetryError> {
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
    let (mw, mh) = (hw + 0.08 * h, hh + 0.08 * h);
    put(
        rec,
        FRAME,
        &LineStrips2D::new([rectangle(mw, mh)])
            .with_colors([Color::TRANSPARENT])
            .with_radii([0.0005f32]),
    )?;
    sew_image(rec, robot)?;
    let a = [0, 1].map(|i| robot.exit_point(i));
    put(
        rec,
        EXITS,
        &Points2D::new([p2(a[0].x, a[0].y), p2(a[1].x, a[1].y)])
            .with_labels(["A1", "A2"])
            .with_colors([WHITE])
            .with_radii([0.012f32])
            .with_draw_order(6.0),
    )?;
    let o = robot.arm().map(|a| a.base_joint()).unwrap_or_default();
    put(
        rec,
        ARM_BASE,
        &Points2D::new([p2(o.x, o.y)])
            .with_labels(["O"])
            .with_colors([ARM_COLOR])
            .with_radii([0.015f32])
            .with_draw_order(6.0),
    )?;
    let path: Vec<[f32; 2]> = plan.grid.iter().map(|g| p2(g.x.x, g.x.y)).collect();
    put(
        rec,
        PATH,
        &LineStrips2D::new([path])
            .with_colors([PATH_COLOR])
            .with_radii([0.0045f32])
            .with_draw_order(0.0),
    )?;
    let (s, e) = (plan.request.path.at(0.0).x, plan.request.path.at(plan.length).x);
    put(
        rec,
        PATH_ENDS,
        &Points2D::new([p2(s.x, s.y), p2(e.x, e.y)])
            .with_labels(["start", "end"])
            .with_colors([PATH_COLOR])
            .with_radii([0.008f32])
            .with_draw_order(0.5),
    )?;
    // styles of the per-tick entities (their rows carry only the geometry)
    put(
        rec,
        ARM,
        &LineStrips2D::update_fields()
            .with_colors([ARM_COLOR])
            .with_radii([0.012f32])
            .with_draw_order(2.0),
    )?;
    for c in CABLES {
        put(rec, c, &LineStrips2D::update_fields().with_draw_order(3.0))?;
    }
    payload_styles(rec, robot.params.payload.disk_radius_m)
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
/// green where both static tensions are within the limits, dark red where one exceeds
/// `tension_max`, brown where gravity cannot keep a cable taut, background elsewhere.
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

fn series_styles(
    rec: &RecordingStream,
    robot: &Robot,
    tension_lines: &[(String, f64)],
) -> Result<(), TelemetryError> {
    let xy = [BLUE, LIGHT_BLUE, ORANGE, LIGHT_ORANGE];
    let planned_actual = [1.0, 2.0, 1.0, 2.0];
    style(
        rec,
        POSITION,
        &names(&["x planned [m]", "x actual [m]", "y planned [m]", "y actual [m]"]),
        &[LIGHT_BLUE, BLUE, LIGHT_ORANGE, ORANGE],
        &planned_actual,
    )?;
    style(
        rec,
        VELOCITY,
        &names(&[
            "xd planned [m/s]",
            "xd actual [m/s]",
            "yd planned [m/s]",
            "yd actual [m/s]",
        ]),
        &[LIGHT_BLUE, BLUE, LIGHT_ORANGE, ORANGE],
        &planned_actual,
    )?;
    style(
        rec,
        ERROR,
        &names(&[
            "X error, true TCP [mm]",
            "Y error, true TCP [mm]",
            "X error, encoders [mm]",
            "Y error, encoders [mm]",
        ]),
        &[xy[0], xy[2], xy[1], xy[3]],
        &[2.0, 2.0, 1.0, 1.0],
    )?;
    style(
        rec,
        TENSION,
        &names(&[
            "tension 1 [N]",
            "tension 2 [N]",
            "tension 1 planned [N]",
            "tension 2 planned [N]",
        ]),
        &[BLUE, ORANGE, LIGHT_BLUE, LIGHT_ORANGE],
        &[2.0, 2.0, 1.0, 1.0],
    )?;
    style(
        rec,
        TENSION_LIMITS,
        &tension_lines.iter().map(|l| l.0.clone()).collect::<Vec<_>>(),
        &vec![RED; tension_lines.len()],
        &vec![1.0; tension_lines.len()],
    )?;
    style(
        rec,
        TORQUE,
        &names(&["torque 1 [N m]", "torque 2 [N m]"]),
        &[BLUE, ORANGE],
        &[2.0, 2.0],
    )?;
    let lim = torque_limit_values(&robot.params.cables);
    let lim_names: Vec<String> = if lim.len() == 2 {
        names(&["+torque limit [N m]", "-torque limit [N m]"])
    } else {
        names(&[
            "+torque limit 1 [N m]",
            "-torque limit 1 [N m]",
            "+torque limit 2 [N m]",
            "-torque limit 2 [N m]",
        ])
    };
    style(
        rec,
        TORQUE_LIMITS,
        &lim_names,
        &vec![RED; lim.len()],
        &vec![1.0; lim.len()],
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

/// `ld_lim`, `ldd_inf(l)`, `ldd_sup(l)` and the planned `ld`, `ldd` on the timeline `l`.
fn envelopes(rec: &RecordingStream, plan: &Plan) -> Result<(), TelemetryError> {
    let u = plan.request.path.unit();
    let prof: Vec<(f64, f64, f64)> = (0..=PROFILE_SAMPLES)
        .map(|k| plan.profile.eval(plan.tf_s * k as f64 / PROFILE_SAMPLES as f64))
        .collect();
    let peak = prof
        .iter()
        .map(|p| p.2.abs())
        .filter(|v| v.is_finite())
        .fold(0.0, f64::max);
    // the envelope is unbounded where a cable's acceleration coefficient vanishes: clip for drawing
    let mut clip = 4.0 * plan.critical.ldd_max.max(peak);
    if !(clip.is_finite() && clip > 0.0) {
        clip = 4.0 * peak.max(1.0);
    }
    let x_axis = format!("(x: l [{u}] shown as s)");
    style(
        rec,
        SPEED_LIMIT,
        &[format!("ld_lim [{u}/s] {x_axis}")],
        &[RED],
        &[1.0],
    )?;
    style(
        rec,
        SPEED_PLANNED,
        &[format!("planned ld [{u}/s] {x_axis}")],
        &[GREEN],
        &[2.0],
    )?;
    style(
        rec,
        ACC_BOUNDS,
        &[
            format!("ldd_inf(l) [{u}/s^2] {x_axis}"),
            format!("ldd_sup(l) [{u}/s^2] {x_axis}"),
        ],
        &[BLUE, RED],
        &[1.5, 1.5],
    )?;
    style(
        rec,
        ACC_PLANNED,
        &[format!("planned ldd [{u}/s^2] {x_axis}")],
        &[GREEN],
        &[2.0],
    )?;
    let ends = [0.0, plan.length];
    send_scalars(rec, SPEED_LIMIT, PATH_COORD, &ends, &[plan.ld_lim; 2], 1)?;
    let ls: Vec<f64> = prof.iter().map(|p| p.0).collect();
    let ld: Vec<f64> = prof.iter().map(|p| p.1).collect();
    let ldd: Vec<f64> = prof.iter().map(|p| p.2).collect();
    send_scalars(rec, SPEED_PLANNED, PATH_COORD, &ls, &ld, 1)?;
    send_scalars(rec, ACC_PLANNED, PATH_COORD, &ls, &ldd, 1)?;
    let pts = &plan.envelope.points;
    let el: Vec<f64> = pts.iter().map(|p| p.l).collect();
    let flat: Vec<f64> = pts
        .iter()
        .flat_map(|p| [p.ldd_inf.max(-clip), p.ldd_sup.min(clip)])
        .collect();
    send_scalars(rec, ACC_BOUNDS, PATH_COORD, &el, &flat, 2)?;
    Ok(())
}

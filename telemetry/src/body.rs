//! A rigid-body payload in the recording: its outline, orientation axis and cable attachments
//! at each scene row (true pose; the planned pose's outline faint), the static content of a
//! body's recording (no workspace map or envelopes: those are a point payload's), and the
//! styles of its orientation series.

use crate::layout::*;
use crate::send::{names, p2, put, send_cols, style};
use crate::styles::Names;
use crate::TelemetryError;
use nalgebra::Vector2;
use re_sdk::log::TimeColumn;
use re_sdk::RecordingStream;
use re_sdk_types::archetypes::{LineStrips2D, Points2D};
use re_sdk_types::components::Color;
use taut_planner::body_plan::BodyPlan;
use taut_robot::body::rotation;
use taut_robot::Robot;

/// Samples of the planned path drawn in the scene.
const PATH_SAMPLES: usize = 400;

/// The body-frame geometry drawn at every pose.
#[derive(Debug, Clone)]
pub(crate) struct BodyDrawing {
    /// The outline's vertices, m (body frame).
    outline: Vec<Vector2<f64>>,
    /// The attachments `b_i`, m (body frame).
    attachments: Vec<Vector2<f64>>,
    /// Length of the orientation axis, m.
    axis_m: f64,
}

impl BodyDrawing {
    /// The drawing of `robot`'s body (a free body, or a body on its chain), `None` for a point
    /// payload.
    pub(crate) fn of(robot: &Robot) -> Option<Self> {
        let v = |b: &[f64; 2]| Vector2::new(b[0], b[1]);
        let attachments: Vec<Vector2<f64>> = match robot.body() {
            Some(body) => (0..body.cable_count()).map(|i| body.attachment(i)).collect(),
            None => robot
                .params
                .chain
                .as_ref()?
                .payload
                .body()?
                .attachments_m
                .iter()
                .map(v)
                .collect(),
        };
        // a chain's body assembled without a `[payload]` outline: the polygon of its attachments
        let outline: Vec<Vector2<f64>> = match &robot.params.payload.body {
            Some(b) if !b.outline_body_m.is_empty() => b.outline_body_m.iter().map(v).collect(),
            _ => attachments.clone(),
        };
        let radius = outline.iter().map(|p| p.norm()).fold(0.0, f64::max);
        let disk = robot.params.payload.disk_radius_m;
        Some(BodyDrawing {
            outline,
            attachments,
            axis_m: 0.6
                * if disk.is_finite() && disk > 0.0 {
                    disk
                } else {
                    radius
                },
        })
    }

    /// Attachment `i` at pose `(x, phi)`, m (world).
    pub(crate) fn attachment(&self, x: Vector2<f64>, phi: f64, i: usize) -> Vector2<f64> {
        x + rotation(phi) * self.attachments[i]
    }

    /// The closed outline at pose `(x, phi)`.
    fn outline_at(&self, x: Vector2<f64>, phi: f64) -> Vec<[f32; 2]> {
        let r = rotation(phi);
        let mut v: Vec<[f32; 2]> = self
            .outline
            .iter()
            .map(|b| {
                let w = x + r * b;
                p2(w.x, w.y)
            })
            .collect();
        if let Some(first) = v.first().copied() {
            v.push(first);
        }
        v
    }
}

/// The body's scene rows.
#[derive(Default)]
pub(crate) struct BodyColumns {
    outline: Vec<Vec<[f32; 2]>>,
    axis: Vec<Vec<[f32; 2]>>,
    attachments: Vec<Vec<[f32; 2]>>,
    planned: Vec<Vec<[f32; 2]>>,
}

impl BodyColumns {
    /// The row of the true pose `(x, phi)` and the planned one `(xp, phip)`.
    pub(crate) fn push(
        &mut self,
        d: &BodyDrawing,
        (x, phi): (Vector2<f64>, f64),
        (xp, phip): (Vector2<f64>, f64),
    ) {
        self.outline.push(d.outline_at(x, phi));
        let tip = x + rotation(phi) * Vector2::new(d.axis_m, 0.0);
        self.axis.push(vec![p2(x.x, x.y), p2(tip.x, tip.y)]);
        self.attachments.push(
            (0..d.attachments.len())
                .map(|i| {
                    let a = d.attachment(x, phi, i);
                    p2(a.x, a.y)
                })
                .collect(),
        );
        self.planned.push(d.outline_at(xp, phip));
    }

    /// Send the rows against `time` (one per row).
    pub(crate) fn send(
        self,
        rec: &RecordingStream,
        time: impl Fn() -> TimeColumn,
    ) -> Result<(), TelemetryError> {
        if self.outline.is_empty() {
            return Ok(());
        }
        let strips = |rows: Vec<Vec<[f32; 2]>>| {
            LineStrips2D::update_fields()
                .with_strips(rows)
                .columns_of_unit_batches()
                .map(Iterator::collect)
        };
        send_cols(rec, BODY_OUTLINE, time(), strips(self.outline))?;
        send_cols(rec, BODY_AXIS, time(), strips(self.axis))?;
        send_cols(rec, BODY_PLANNED, time(), strips(self.planned))?;
        let lengths: Vec<usize> = self.attachments.iter().map(Vec::len).collect();
        send_cols(
            rec,
            BODY_ATTACHMENTS,
            time(),
            Points2D::update_fields()
                .with_positions(self.attachments.into_iter().flatten())
                .columns(lengths)
                .map(Iterator::collect),
        )
    }
}

/// The static content of a body's recording: the machine, the planned path of the body origin
/// and its ends, the styles of the body's scene entities.
pub(crate) fn statics(rec: &RecordingStream, robot: &Robot, plan: &BodyPlan) -> Result<(), TelemetryError> {
    let b = robot.params.limits;
    crate::statics::machine(rec, robot, (b.min_n(), b.max_n()))?;
    let len = plan.path.length();
    let at = |s: f64| plan.path.at(s).q.xy();
    let points: Vec<Vector2<f64>> = (0..=PATH_SAMPLES)
        .map(|k| at(len * k as f64 / PATH_SAMPLES as f64))
        .collect();
    let ends = (points[0], points[PATH_SAMPLES]);
    crate::statics::path_line(rec, &points, ends)?;
    styles(rec, robot.cable_count())?;
    // the body origin as a small dot, the planned one magenta
    crate::statics::payload_styles(rec, 0.006)
}

/// The styles of the body's scene entities: outline, axis, planned outline and the attachments
/// of its `m` cables.
pub(crate) fn styles(rec: &RecordingStream, m: usize) -> Result<(), TelemetryError> {
    put(
        rec,
        BODY_OUTLINE,
        &LineStrips2D::update_fields()
            .with_colors([PAYLOAD_COLOR])
            .with_radii([0.004f32])
            .with_draw_order(4.0),
    )?;
    put(
        rec,
        BODY_AXIS,
        &LineStrips2D::update_fields()
            .with_colors([ORANGE])
            .with_radii([0.004f32])
            .with_draw_order(4.2),
    )?;
    put(
        rec,
        BODY_PLANNED,
        &LineStrips2D::update_fields()
            .with_colors([Color::from_unmultiplied_rgba(200, 80, 200, 110)])
            .with_radii([0.002f32])
            .with_draw_order(3.8),
    )?;
    put(
        rec,
        BODY_ATTACHMENTS,
        &Points2D::update_fields()
            .with_colors((0..m).map(series_color))
            .with_radii([0.008f32])
            .with_draw_order(4.5),
    )
}

/// The styles of the orientation series, added to `names`.
pub(crate) fn series_styles(rec: &RecordingStream, names_out: &mut Names) -> Result<(), TelemetryError> {
    let n = names(&["orientation planned [rad]", "orientation actual [rad]"]);
    style(rec, ORIENTATION, &n, &[LIGHT_BLUE, BLUE], &[1.0, 2.0])?;
    names_out.insert(ORIENTATION, n);
    let n = names(&["orientation error, planned - actual [mrad]"]);
    style(rec, ORIENTATION_ERROR, &n, &[BLUE], &[2.0])?;
    names_out.insert(ORIENTATION_ERROR, n);
    Ok(())
}

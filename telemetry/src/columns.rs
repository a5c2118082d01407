//! The column buffers of [`crate::RerunRecorder`]: what one control tick, one scene row and one
//! log line add, and how each buffer is sent to Rerun as columns (`send_columns`) and emptied.

use crate::layout::*;
use crate::send::{p2, send_cols, send_scalars};
use crate::TelemetryError;
use nalgebra::Vector2;
use re_sdk::log::TimeColumn;
use re_sdk::RecordingStream;
use re_sdk_types::archetypes::{LineStrips2D, Points2D, TextLog};
use re_sdk_types::components::{Color, TextLogLevel};
use taut_sim::TickSample;

/// Dashes of a slack cable.
const SLACK_DASHES: usize = 12;
const CABLE_RADIUS: f32 = 0.003;
const SLACK_RADIUS: f32 = 0.002;

/// The time series of the plots, one row per control tick, for `m` cables.
pub(crate) struct TickColumns {
    m: usize,
    time: Vec<f64>,
    /// Per tick: x planned, x actual, y planned, y actual (m).
    position: Vec<f64>,
    /// xd planned, xd actual, yd planned, yd actual (m/s).
    velocity: Vec<f64>,
    /// planned - true (X, Y), mm.
    error_true: Vec<f64>,
    /// planned - encoders (X, Y), mm.
    error_encoder: Vec<f64>,
    /// tension 1..m, planned 1..m (N).
    tension: Vec<f64>,
    /// What the rig measures: the true tensions 1..m (N), beside the drives' estimates 1..m (N).
    rig_true: Vec<f64>,
    estimated: Vec<f64>,
    /// motor 1..m (N m).
    torque: Vec<f64>,
    /// Plant: drive torque 1..m and friction 1..m (N m).
    plant_torque: Vec<f64>,
    /// Plant: guide wrap 1..m (rad).
    plant_wrap: Vec<f64>,
    /// A rigid body's run: orientation planned, actual (rad) and the error (mrad).
    body: bool,
    orientation: Vec<f64>,
    orientation_error: Vec<f64>,
    /// A passive chain's run: its `joints` coordinates, per tick planned and actual of each
    /// (rad), and the errors (mrad).
    joints: usize,
    joint: Vec<f64>,
    joint_error: Vec<f64>,
}

impl TickColumns {
    /// Empty buffers for `m` cables (and a rigid body's orientation if `body`, a passive
    /// chain's `joints` coordinates).
    pub(crate) fn new(m: usize, body: bool, joints: usize) -> Self {
        TickColumns {
            m,
            body,
            joints,
            joint: Vec::new(),
            joint_error: Vec::new(),
            orientation: Vec::new(),
            orientation_error: Vec::new(),
            time: Vec::new(),
            position: Vec::new(),
            velocity: Vec::new(),
            error_true: Vec::new(),
            error_encoder: Vec::new(),
            tension: Vec::new(),
            rig_true: Vec::new(),
            estimated: Vec::new(),
            torque: Vec::new(),
            plant_torque: Vec::new(),
            plant_wrap: Vec::new(),
        }
    }

    /// Ticks buffered.
    pub(crate) fn len(&self) -> usize {
        self.time.len()
    }

    /// Append the row of tick `s` (its per-cable fields have `m` entries each).
    pub(crate) fn push(&mut self, s: &TickSample) {
        self.time.push(s.time_s);
        let (px, tx, ex) = (s.planned_x_m, s.true_x_m, s.encoder_x_m);
        self.position.extend([px.x, tx.x, px.y, tx.y]);
        let (pv, tv) = (s.planned_xd_mps, s.true_xd_mps);
        self.velocity.extend([pv.x, tv.x, pv.y, tv.y]);
        self.error_true.extend([1e3 * (px.x - tx.x), 1e3 * (px.y - tx.y)]);
        self.error_encoder
            .extend([1e3 * (px.x - ex.x), 1e3 * (px.y - ex.y)]);
        self.tension
            .extend(s.tension_n.iter().chain(&s.planned_tension_n));
        self.rig_true.extend(&s.tension_n);
        self.estimated.extend(&s.estimated_tension_n);
        self.torque.extend(&s.motor_torque_nm);
        self.plant_torque
            .extend(s.drive_torque_nm.iter().chain(&s.friction_torque_nm));
        self.plant_wrap.extend(&s.wrap_angle_rad);
        if self.body {
            let nan = f64::NAN;
            let (p, a) = (
                s.planned_orientation_rad.unwrap_or(nan),
                s.orientation_rad.unwrap_or(nan),
            );
            self.orientation.extend([p, a]);
            self.orientation_error.push(1e3 * (p - a));
        }
        for k in 0..self.joints {
            let at = |v: &[f64]| v.get(k).copied().unwrap_or(f64::NAN);
            let (p, a) = (at(&s.planned_joint_rad), at(&s.joint_rad));
            self.joint.extend([p, a]);
            self.joint_error.push(1e3 * at(&s.joint_error_rad));
        }
    }

    /// The last row of every series entity: `(entity, its values)`.
    pub(crate) fn last(&self) -> Vec<(&'static str, &[f64])> {
        let m = self.m;
        fn tail(v: &[f64], k: usize) -> &[f64] {
            &v[v.len().saturating_sub(k)..]
        }
        let mut out = vec![
            (POSITION, tail(&self.position, 4)),
            (VELOCITY, tail(&self.velocity, 4)),
            (ERROR_TRUE, tail(&self.error_true, 2)),
            (ERROR_ENCODER, tail(&self.error_encoder, 2)),
            (TENSION, tail(&self.tension, 2 * m)),
            (RIG_TRUE, tail(&self.rig_true, m)),
            (TENSION_ESTIMATED, tail(&self.estimated, m)),
            (TORQUE, tail(&self.torque, m)),
            (PLANT_TORQUE, tail(&self.plant_torque, 2 * m)),
            (PLANT_WRAP, tail(&self.plant_wrap, m)),
        ];
        if self.body {
            out.push((ORIENTATION, tail(&self.orientation, 2)));
            out.push((ORIENTATION_ERROR, tail(&self.orientation_error, 1)));
        }
        if self.joints > 0 {
            out.push((JOINTS, tail(&self.joint, 2 * self.joints)));
            out.push((JOINT_ERROR, tail(&self.joint_error, self.joints)));
        }
        out
    }

    /// Send every series against the timeline `time`, then empty the buffers (keeping their
    /// storage).
    pub(crate) fn send(&mut self, rec: &RecordingStream) -> Result<(), TelemetryError> {
        let (t, m) = (&self.time, self.m);
        let sent = send_scalars(rec, POSITION, TIME, t, &self.position, 4)
            .and_then(|_| send_scalars(rec, VELOCITY, TIME, t, &self.velocity, 4))
            .and_then(|_| send_scalars(rec, ERROR_TRUE, TIME, t, &self.error_true, 2))
            .and_then(|_| send_scalars(rec, ERROR_ENCODER, TIME, t, &self.error_encoder, 2))
            .and_then(|_| send_scalars(rec, TENSION, TIME, t, &self.tension, 2 * m))
            .and_then(|_| send_scalars(rec, RIG_TRUE, TIME, t, &self.rig_true, m))
            .and_then(|_| send_scalars(rec, TENSION_ESTIMATED, TIME, t, &self.estimated, m))
            .and_then(|_| send_scalars(rec, TORQUE, TIME, t, &self.torque, m))
            .and_then(|_| send_scalars(rec, PLANT_TORQUE, TIME, t, &self.plant_torque, 2 * m))
            .and_then(|_| send_scalars(rec, PLANT_WRAP, TIME, t, &self.plant_wrap, m))
            .and_then(|_| {
                if self.body {
                    send_scalars(rec, ORIENTATION, TIME, t, &self.orientation, 2).and_then(|_| {
                        send_scalars(rec, ORIENTATION_ERROR, TIME, t, &self.orientation_error, 1)
                    })
                } else {
                    Ok(())
                }
            })
            .and_then(|_| {
                let f = self.joints;
                if f > 0 {
                    send_scalars(rec, JOINTS, TIME, t, &self.joint, 2 * f)
                        .and_then(|_| send_scalars(rec, JOINT_ERROR, TIME, t, &self.joint_error, f))
                } else {
                    Ok(())
                }
            });
        for v in [
            &mut self.time,
            &mut self.position,
            &mut self.velocity,
            &mut self.error_true,
            &mut self.error_encoder,
            &mut self.tension,
            &mut self.rig_true,
            &mut self.estimated,
            &mut self.torque,
            &mut self.plant_torque,
            &mut self.plant_wrap,
            &mut self.orientation,
            &mut self.orientation_error,
            &mut self.joint,
            &mut self.joint_error,
        ] {
            v.clear();
        }
        sent
    }
}

/// One cable of the scene: per row one strip from the exit to the TCP, or dashes when slack.
#[derive(Default)]
pub(crate) struct CableColumn {
    strips: Vec<Vec<[f32; 2]>>,
    colors: Vec<Color>,
    radii: Vec<f32>,
    /// Strips per row (1 when taut, `SLACK_DASHES` when slack).
    lengths: Vec<usize>,
}

impl CableColumn {
    /// A taut cable from exit `a` to the TCP `p`, coloured `color` (by its tension).
    pub(crate) fn push_taut(&mut self, a: Vector2<f64>, p: Vector2<f64>, color: Color) {
        self.strips.push(vec![p2(a.x, a.y), p2(p.x, p.y)]);
        self.colors.push(color);
        self.radii.push(CABLE_RADIUS);
        self.lengths.push(1);
    }

    /// A slack cable from exit `a` to the TCP `p`: `SLACK_DASHES` grey dashes.
    pub(crate) fn push_slack(&mut self, a: Vector2<f64>, p: Vector2<f64>) {
        for k in 0..SLACK_DASHES {
            let f0 = k as f64 / SLACK_DASHES as f64;
            let f1 = (k as f64 + 0.55) / SLACK_DASHES as f64;
            let at = |f: f64| {
                let v = a + (p - a) * f;
                p2(v.x, v.y)
            };
            self.strips.push(vec![at(f0), at(f1)]);
            self.colors.push(SLACK_GREY);
            self.radii.push(SLACK_RADIUS);
        }
        self.lengths.push(SLACK_DASHES);
    }
}

impl CableColumn {
    /// Send the rows to `entity` against `time`.
    pub(crate) fn send(
        self,
        rec: &RecordingStream,
        entity: &str,
        time: TimeColumn,
    ) -> Result<(), TelemetryError> {
        send_cols(
            rec,
            entity,
            time,
            LineStrips2D::update_fields()
                .with_strips(self.strips)
                .with_colors(self.colors)
                .with_radii(self.radii)
                .columns(self.lengths)
                .map(Iterator::collect),
        )
    }
}

/// Rows of one trace piece: its index, the times and the strip so far at each.
struct TracePiece {
    piece: usize,
    times: Vec<f64>,
    strips: Vec<Vec<[f32; 2]>>,
}

/// The 2-D scene, one row per scene sample.
#[derive(Default)]
pub(crate) struct SceneColumns {
    pub(crate) time: Vec<f64>,
    /// The links O-E-P per row (empty: the robot has no arm).
    pub(crate) arm: Vec<Vec<[f32; 2]>>,
    /// One column per cable.
    pub(crate) cables: Vec<CableColumn>,
    pub(crate) payload: Vec<[f32; 2]>,
    pub(crate) planned: Vec<[f32; 2]>,
    /// The trace pieces touched since the last flush.
    trace: Vec<TracePiece>,
    /// A rigid body's outline, axis, attachments and planned outline.
    pub(crate) body: crate::body::BodyColumns,
    /// A passive chain's links and joints.
    pub(crate) chain: crate::chain::ChainColumns,
}

impl SceneColumns {
    /// Empty buffers for `m` cables.
    pub(crate) fn new(m: usize) -> Self {
        SceneColumns {
            cables: (0..m).map(|_| CableColumn::default()).collect(),
            ..Default::default()
        }
    }

    /// Add `strip` (the trace so far) at `time_s` to trace piece `piece`, opening the piece
    /// if it is not the last one.
    pub(crate) fn push_trace(&mut self, piece: usize, time_s: f64, strip: Vec<[f32; 2]>) {
        match self.trace.last_mut() {
            Some(t) if t.piece == piece => {
                t.times.push(time_s);
                t.strips.push(strip);
            }
            _ => self.trace.push(TracePiece {
                piece,
                times: vec![time_s],
                strips: vec![strip],
            }),
        }
    }

    /// Send the scene buffers as columns.
    pub(crate) fn send(self, rec: &RecordingStream) -> Result<(), TelemetryError> {
        if self.time.is_empty() {
            return Ok(());
        }
        let time = || TimeColumn::new_duration_secs(TIME, self.time.iter().copied());
        let send = |entity: &str, time: TimeColumn, cols| send_cols(rec, entity, time, cols);
        if !self.arm.is_empty() {
            send(
                ARM,
                time(),
                LineStrips2D::update_fields()
                    .with_strips(self.arm)
                    .columns_of_unit_batches()
                    .map(Iterator::collect),
            )?;
        }
        for (i, c) in self.cables.into_iter().enumerate() {
            c.send(rec, &cable(i), time())?;
        }
        self.body.send(rec, time)?;
        self.chain.send(rec, time)?;
        send(
            PAYLOAD,
            time(),
            Points2D::update_fields()
                .with_positions(self.payload)
                .columns_of_unit_batches()
                .map(Iterator::collect),
        )?;
        send(
            PLANNED_TCP,
            time(),
            Points2D::update_fields()
                .with_positions(self.planned)
                .columns_of_unit_batches()
                .map(Iterator::collect),
        )?;
        for TracePiece { piece, times, strips } in self.trace {
            let entity = trace_piece(piece);
            let rows = strips.len();
            send(
                &entity,
                TimeColumn::new_duration_secs(TIME, times),
                LineStrips2D::new(strips)
                    .with_colors(vec![TRACE_COLOR; rows])
                    .with_radii(vec![0.002f32; rows])
                    .with_many_draw_order(vec![1.0f32; rows])
                    .columns_of_unit_batches()
                    .map(Iterator::collect),
            )?;
        }
        Ok(())
    }
}

/// Lines of one `TextLog` entity.
#[derive(Default)]
pub(crate) struct LogColumns {
    time: Vec<f64>,
    text: Vec<String>,
    level: Vec<&'static str>,
}

impl LogColumns {
    pub(crate) fn push(&mut self, time_s: f64, level: &'static str, text: String) {
        self.time.push(time_s);
        self.level.push(level);
        self.text.push(text);
    }

    pub(crate) fn send(&mut self, rec: &RecordingStream, entity: &str) -> Result<(), TelemetryError> {
        if self.time.is_empty() {
            return Ok(());
        }
        let time = TimeColumn::new_duration_secs(TIME, self.time.drain(..));
        let levels: Vec<TextLogLevel> = self.level.drain(..).map(TextLogLevel::from).collect();
        let cols = TextLog::update_fields()
            .with_many_text(self.text.drain(..))
            .with_many_level(levels)
            .columns_of_unit_batches()
            .map_err(|e| TelemetryError::log(entity, e))?;
        rec.send_columns(entity, [time], cols)
            .map_err(|e| TelemetryError::log(entity, e))
    }
}

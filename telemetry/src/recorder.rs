//! [`RerunRecorder`]: a [`taut_sim::Recorder`] that buffers every control tick in columns and
//! sends them to Rerun in batches.

use crate::columns::{LogColumns, TickColumns};
use crate::layout::*;
use crate::scene::{Scene, SceneTick};
use crate::sink::{self, Opened, Sink};
use crate::views::{Notes, Plots};
use crate::{blueprint, body, logs, statics, views, TelemetryError};
use re_sdk::RecordingStream;
use re_sdk_types::components::TextLogLevel;
use taut_planner::body_plan::BodyPlan;
use taut_planner::chain_plan::ChainPlan;
use taut_planner::path::Path as _;
use taut_planner::Plan;
use taut_robot::Robot;
use taut_robot::TensionBounds;
use taut_sim::{Recorder, RunResult, SimEvent, TickSample};

/// Default rate of the 2-D scene, Hz (every 20th tick at the default 1 kHz control rate).
pub const DEFAULT_SCENE_RATE_HZ: f64 = 50.0;
/// Default number of ticks buffered before a batch is sent.
pub const DEFAULT_BATCH_TICKS: usize = 1000;
/// Scene rows per piece of the TCP trace (1 s at 50 Hz).
pub const TRACE_PIECE_ROWS: usize = 50;

/// Records a run of any robot to Rerun (`m` cables, the arm where the robot has one): create it
/// with [`RerunRecorder::new`], pass it to [`taut_sim::simulate`], then call
/// [`RerunRecorder::finish_recording`].
///
/// Per control tick it buffers the time series in columns and, every
/// [`DEFAULT_BATCH_TICKS`] ticks and at the end, sends them with `send_columns`; the 2-D scene is
/// sampled at [`DEFAULT_SCENE_RATE_HZ`] (every `round(control rate / scene rate)`-th tick, plus
/// the last one). The [`Recorder`] methods cannot fail: the first error is kept and returned by
/// `finish_recording`. One recorder records one run; to keep no file of a failed run, drop it
/// instead of finishing it.
pub struct RerunRecorder {
    opened: Option<Opened>,
    robot: Robot,
    plan_tf_s: f64,
    /// The tension panel's limit lines (name, N): see [`crate::layout::tension_lines`].
    tension_lines: Vec<(String, f64)>,
    torque_limits: Vec<f64>,
    scene_rate_hz: f64,
    batch_ticks: usize,
    /// `tick` calls so far, and the time of the first.
    ticks: usize,
    first_time_s: Option<f64>,
    /// Ticks per scene row, known from the second tick on.
    decimation: Option<usize>,
    /// The scene's part of the last tick.
    last: Option<SceneTick>,
    cols: TickColumns,
    scene: Scene,
    slack_log: LogColumns,
    run_log: LogColumns,
    /// The plots' names and data extents, and what else the blueprint says.
    plots: Plots,
    notes: Notes,
    /// The blueprint store (one per recording; the final blueprint updates the first).
    blueprint_store: String,
    finished: bool,
    error: Option<TelemetryError>,
}

impl std::fmt::Debug for RerunRecorder {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("RerunRecorder")
            .field("destination", &self.destination())
            .field("ticks", &self.ticks)
            .field("scene_rows", &self.scene.rows)
            .finish_non_exhaustive()
    }
}

impl RerunRecorder {
    /// Open the stream (application id `taut`, recording named `scenario_name`), send the
    /// blueprint, and log the static content: base polygon, cable exits, the arm's base joint
    /// (where the robot has an arm), planned path, static equilibrium workspace, the limit lines
    /// and the plan's envelopes against `l`.
    pub fn new(sink: Sink, scenario_name: &str, robot: &Robot, plan: &Plan) -> Result<Self, TelemetryError> {
        let v = &plan.verification;
        let planned = planned_range(&v.tension_min_n, &v.tension_max_n, plan.request.bounds);
        let unit = plan.request.path.unit().to_string();
        let (tf, bounds) = (plan.tf_s, plan.request.bounds);
        let kind = Payload {
            body: false,
            envelopes: true,
            joints: 0,
        };
        let mut this = Self::open(sink, scenario_name, robot, (tf, bounds, planned), unit, kind)?;
        if let Some(rec) = this.opened.as_ref().map(Opened::stream) {
            statics::log_all(rec, robot, plan, &this.tension_lines, &mut this.plots)?;
        }
        this.send_blueprint(0)?;
        this.run_log
            .push(0.0, TextLogLevel::INFO, logs::legend(scenario_name, plan));
        Ok(this)
    }

    /// [`RerunRecorder::new`] for a rigid-body payload's plan: the body drawn with its outline,
    /// orientation axis and attachments (the planned pose's outline faint), the orientation and
    /// its error plotted; no workspace map or path envelopes (a point payload's).
    pub fn new_body(
        sink: Sink,
        scenario_name: &str,
        robot: &Robot,
        plan: &BodyPlan,
    ) -> Result<Self, TelemetryError> {
        if robot.body().is_none() {
            return Err(TelemetryError::Option {
                key: "robot",
                value: robot.params.name.clone(),
                reason: if robot.params.chain.is_some() {
                    "carries its payload on a passive [chain]: record it with RerunRecorder::new_chain"
                } else {
                    "carries a point payload, not a rigid body: record it with RerunRecorder::new"
                },
            });
        }
        let v = &plan.verification;
        let planned = planned_range(&v.tension_min_n, &v.tension_max_n, robot.params.limits);
        let timing = (plan.duration_s, robot.params.limits, planned);
        let kind = Payload {
            body: true,
            envelopes: false,
            joints: 0,
        };
        let mut this = Self::open(sink, scenario_name, robot, timing, "m".into(), kind)?;
        if let Some(rec) = this.opened.as_ref().map(Opened::stream) {
            body::statics(rec, robot, plan)?;
            this.plots.names = crate::styles::series_styles(rec, robot, &this.tension_lines)?;
            body::series_styles(rec, &mut this.plots.names)?;
            statics::limits(
                rec,
                &this.tension_lines,
                &this.torque_limits,
                &[0.0, plan.duration_s.max(0.0)],
            )?;
        }
        this.send_blueprint(0)?;
        let b = robot.params.limits;
        this.run_log.push(
            0.0,
            TextLogLevel::INFO,
            format!(
                "{scenario_name}: rigid body, {:?} plan tf = {:.4} s (time scale {:.4}), path {:.4} m. Scene: the \
                 body's outline (grey) with its orientation axis (orange) and attachments, the planned \
                 pose's outline faint magenta; cables cyan at {:.0} N to red at {:.0} N, grey dashed \
                 when slack; magenta dot = planned body origin; yellow = its trace.",
                plan.timing,
                plan.duration_s,
                plan.time_scale,
                plan.path.length(),
                b.min_n(),
                b.max_n()
            ),
        );
        Ok(this)
    }

    /// [`RerunRecorder::new`] for a payload on a passive chain (any number of links, a point or a
    /// body, pivoted or welded): the links drawn joint to joint with the joints marked, the
    /// payload as a point or as a body (outline, orientation axis, attachments), the cables from
    /// their exits to their attachments; the chain's coordinates planned and actual and their
    /// errors plotted, and a body's orientation and its error; no workspace map or path
    /// envelopes (a point payload's).
    pub fn new_chain(
        sink: Sink,
        scenario_name: &str,
        robot: &Robot,
        plan: &ChainPlan,
    ) -> Result<Self, TelemetryError> {
        let chain = match robot.chain() {
            Some(Ok(c)) => c,
            Some(Err(e)) => {
                return Err(TelemetryError::Option {
                    key: "robot",
                    value: format!("{}: {e}", robot.params.name),
                    reason: "its [chain] cannot be built",
                })
            }
            None => {
                return Err(TelemetryError::Option {
                    key: "robot",
                    value: robot.params.name.clone(),
                    reason: "has no passive [chain]: record it with RerunRecorder::new (a point) or \
                             RerunRecorder::new_body (a rigid body)",
                })
            }
        };
        let v = &plan.verification;
        let bounds = TensionBounds::new(v.bound_min_n, v.bound_max_n).unwrap_or(robot.params.limits);
        let planned = planned_range(&v.tension_min_n, &v.tension_max_n, bounds);
        let timing = (plan.duration_s, bounds, planned);
        let body = chain.params.payload.body().is_some();
        let kind = Payload {
            body,
            envelopes: false,
            joints: chain.freedom(),
        };
        let mut this = Self::open(sink, scenario_name, robot, timing, "m".into(), kind)?;
        if let Some(rec) = this.opened.as_ref().map(Opened::stream) {
            crate::chain::statics(rec, robot, &chain, plan)?;
            this.plots.names = crate::styles::series_styles(rec, robot, &this.tension_lines)?;
            if body {
                body::series_styles(rec, &mut this.plots.names)?;
            }
            crate::chain::series_styles(rec, &chain, &mut this.plots.names)?;
            statics::limits(
                rec,
                &this.tension_lines,
                &this.torque_limits,
                &[0.0, plan.duration_s.max(0.0)],
            )?;
        }
        this.send_blueprint(0)?;
        let payload = if body {
            "the body's outline (grey) with its orientation axis (orange) and attachments, the planned \
             pose's outline faint magenta"
        } else {
            "the payload point (grey disk)"
        };
        this.run_log.push(
            0.0,
            TextLogLevel::INFO,
            format!(
                "{scenario_name}: payload on a passive chain of {} link{} ({} coordinates), {:?} plan \
                 tf = {:.4} s (time scale {:.4}), path {:.4} m. Scene: the links (light grey) joint to \
                 joint from the base joint O, the joints grey dots; {payload}; cables cyan at {:.0} N \
                 to red at {:.0} N, grey dashed when slack; magenta dot = planned payload point; \
                 yellow = its trace.",
                chain.link_count(),
                if chain.link_count() == 1 { "" } else { "s" },
                chain.freedom(),
                plan.timing,
                plan.duration_s,
                plan.time_scale,
                plan.path.length(),
                bounds.min_n(),
                bounds.max_n()
            ),
        );
        Ok(this)
    }

    /// The recorder without its static content: the stream opened, the buffers empty; `plan` is
    /// the plan's duration, its tension bounds and the range of its planned tensions.
    fn open(
        sink: Sink,
        scenario_name: &str,
        robot: &Robot,
        (plan_tf_s, b, planned): (f64, TensionBounds, (f64, f64)),
        unit: String,
        kind: Payload,
    ) -> Result<Self, TelemetryError> {
        let (tension_lines, note) = tension_lines((b.min_n(), b.max_n()), planned);
        let torque_limits = crate::layout::torque_limit_values(&robot.params.cables);
        let r_max = robot
            .params
            .cables
            .iter()
            .map(|c| c.pulley_radius_m)
            .fold(0.0, f64::max);
        let notes = Notes {
            unit,
            tension_lines: tension_lines.iter().map(|l| l.1).collect(),
            tension_note: note,
            torque_limits: torque_limits.clone(),
            torque_expected: (r_max * planned.0, r_max * planned.1),
            body: kind.body,
            envelopes: kind.envelopes,
            joints: kind.joints,
        };
        let opened = sink::open(&sink, scenario_name)?;
        opened.stream().set_log_time_enabled(false);
        let blueprint_store = format!(
            "{}-blueprint",
            opened
                .stream()
                .store_info()
                .map_or_else(|| scenario_name.to_string(), |i| i.recording_id().to_string())
        );
        // owned by the recorder at once: an error later drops it, which removes a temporary file
        Ok(RerunRecorder {
            opened: Some(opened),
            robot: robot.clone(),
            plan_tf_s,
            tension_lines,
            torque_limits,
            scene_rate_hz: DEFAULT_SCENE_RATE_HZ,
            batch_ticks: DEFAULT_BATCH_TICKS,
            ticks: 0,
            first_time_s: None,
            decimation: None,
            last: None,
            cols: TickColumns::new(robot.cable_count(), kind.body, kind.joints),
            scene: Scene::new(robot, (b.min_n(), b.max_n())),
            slack_log: LogColumns::default(),
            run_log: LogColumns::default(),
            plots: Plots::default(),
            notes,
            blueprint_store,
            finished: false,
            error: None,
        })
    }

    /// Sample the 2-D scene at `hz` instead of [`DEFAULT_SCENE_RATE_HZ`] (at most the control
    /// rate: every tick). Call before the run.
    pub fn with_scene_rate_hz(mut self, hz: f64) -> Result<Self, TelemetryError> {
        if !(hz.is_finite() && hz > 0.0) {
            return Err(TelemetryError::Option {
                key: "scene_rate_hz",
                value: hz.to_string(),
                reason: "must be a finite number > 0",
            });
        }
        self.scene_rate_hz = hz;
        Ok(self)
    }

    /// Send a batch every `ticks` control ticks instead of [`DEFAULT_BATCH_TICKS`].
    pub fn with_batch_ticks(mut self, ticks: usize) -> Result<Self, TelemetryError> {
        if ticks == 0 {
            return Err(TelemetryError::Option {
                key: "batch_ticks",
                value: "0".into(),
                reason: "must be at least 1",
            });
        }
        self.batch_ticks = ticks;
        Ok(self)
    }

    /// Where the recording goes: the `.rrd` path or the viewer's URL.
    pub fn destination(&self) -> String {
        match &self.opened {
            Some(Opened::File { target, .. }) => target.display().to_string(),
            Some(Opened::Grpc { url, .. }) => url.clone(),
            None => "(closed)".into(),
        }
    }

    /// Control ticks recorded so far, and scene rows.
    pub fn counts(&self) -> (usize, usize) {
        (self.ticks, self.scene.rows)
    }

    /// Send what is buffered, flush and close the stream. For [`Sink::File`] the temporary file
    /// is renamed to the target only now; for a viewer, the flush waits at most
    /// [`crate::FLUSH_TIMEOUT`] and fails with [`TelemetryError::NotListening`] if nobody took the
    /// data. The first error met while recording, if any, is returned instead, and a file sink's
    /// temporary file is removed (no recording with a gap is left behind).
    pub fn finish_recording(mut self) -> Result<(), TelemetryError> {
        self.close_scene();
        self.flush_now();
        if let Some(e) = self.error.take() {
            return Err(e); // dropping `self` removes the temporary file
        }
        match self.opened.take() {
            Some(o) => sink::close(o),
            None => Ok(()),
        }
    }

    fn rec(&self) -> Option<&RecordingStream> {
        self.opened.as_ref().map(Opened::stream)
    }

    /// Send the blueprint fitted to the plots so far, as step `step` of the blueprint store.
    fn send_blueprint(&self, step: i64) -> Result<(), TelemetryError> {
        match self.rec() {
            Some(rec) => blueprint::send(
                rec,
                &self.blueprint_store,
                &views::layout(&self.notes, &self.plots),
                step,
            ),
            None => Ok(()),
        }
    }

    fn flush_now(&mut self) {
        if let Err(e) = self.flush() {
            self.error.get_or_insert(e);
        }
    }

    /// Send every buffer as columns and clear it (also after an error).
    fn flush(&mut self) -> Result<(), TelemetryError> {
        let scene = self.scene.take();
        let Some(rec) = self.opened.as_ref().map(Opened::stream) else {
            self.cols = TickColumns::new(self.robot.cable_count(), self.notes.body, self.notes.joints);
            self.slack_log = LogColumns::default();
            self.run_log = LogColumns::default();
            return Ok(());
        };
        let sent = self.cols.send(rec);
        let scene = scene.send(rec);
        let slack = self.slack_log.send(rec, LOG_SLACK);
        let run = self.run_log.send(rec, LOG_RUN);
        sent.and(scene).and(slack).and(run)
    }

    /// Add the last tick to the scene if the decimation skipped it.
    fn close_scene(&mut self) {
        if let Some(last) = &self.last {
            if self.scene.last_tick != Some(last.tick) {
                self.scene.row(&self.robot, last);
            }
        }
    }
}

/// What a recording draws of its payload: a body's orientation, a point plan's envelopes, a
/// chain's coordinates.
#[derive(Debug, Clone, Copy)]
struct Payload {
    body: bool,
    envelopes: bool,
    joints: usize,
}

/// The range of the planned tensions (the verification's extremes), or `bounds` if unknown.
fn planned_range(min_n: &[f64], max_n: &[f64], bounds: TensionBounds) -> (f64, f64) {
    let lo = min_n.iter().copied().reduce(f64::min);
    let hi = max_n.iter().copied().reduce(f64::max);
    match (lo, hi) {
        (Some(lo), Some(hi)) if lo <= hi => (lo, hi),
        _ => (bounds.min_n(), bounds.max_n()),
    }
}

impl Recorder for RerunRecorder {
    fn tick(&mut self, s: &TickSample) {
        let m = self.robot.cable_count();
        if [
            s.tension_n.len(),
            s.planned_tension_n.len(),
            s.motor_torque_nm.len(),
            s.slack.len(),
            s.drive_torque_nm.len(),
            s.friction_torque_nm.len(),
            s.wrap_angle_rad.len(),
            s.estimated_tension_n.len(),
        ] != [m; 8]
        {
            // another robot's run: its rows would not match the series; record nothing more
            self.error.get_or_insert_with(|| {
                TelemetryError::log(
                    TENSION,
                    format!(
                        "tick {} at {} s carries {} tensions for the robot's {m} cables",
                        self.ticks,
                        s.time_s,
                        s.tension_n.len()
                    ),
                )
            });
            return;
        }
        let f = self.notes.joints;
        if [
            s.joint_rad.len(),
            s.planned_joint_rad.len(),
            s.joint_error_rad.len(),
        ] != [f; 3]
        {
            // a run of another robot (or not of this chain): the coordinate series would not match
            self.error.get_or_insert_with(|| {
                TelemetryError::log(
                    JOINTS,
                    format!(
                        "tick {} at {} s carries {} chain coordinates for the robot's {f}",
                        self.ticks,
                        s.time_s,
                        s.joint_rad.len()
                    ),
                )
            });
            return;
        }
        let k = self.ticks;
        self.ticks += 1;
        match (self.first_time_s, self.decimation) {
            (None, _) => self.first_time_s = Some(s.time_s),
            (Some(t0), None) => {
                let period = s.time_s - t0;
                let d = if period.is_finite() && period > 0.0 {
                    (1.0 / (self.scene_rate_hz * period)).round().max(1.0)
                } else {
                    1.0
                };
                self.decimation = Some(d.min(1e9) as usize);
            }
            _ => {}
        }
        self.cols.push(s);
        for (entity, values) in self.cols.last() {
            self.plots.push(entity, s.time_s, values.iter().copied());
        }
        let last = self.last.get_or_insert_with(SceneTick::default);
        last.set(k, s);
        if k % self.decimation.unwrap_or(1) == 0 {
            self.scene.row(&self.robot, last);
        }
        if self.cols.len() >= self.batch_ticks {
            self.flush_now();
        }
    }

    fn event(&mut self, e: &SimEvent) {
        let (time_s, text) = logs::slack(&self.robot, e);
        self.slack_log.push(time_s, TextLogLevel::WARN, text);
    }

    fn finish(&mut self, r: &RunResult) {
        if self.finished {
            return;
        }
        self.finished = true;
        self.close_scene();
        if r.sim_time_s > self.plan_tf_s + 1e-9 {
            if let Some(rec) = self.rec() {
                if let Err(e) =
                    statics::limits(rec, &self.tension_lines, &self.torque_limits, &[r.sim_time_s])
                {
                    self.error.get_or_insert(e);
                }
            }
        }
        let level = if r.slack_events.is_empty() {
            TextLogLevel::INFO
        } else {
            TextLogLevel::WARN
        };
        self.run_log
            .push(r.sim_time_s, level, logs::summary(&self.robot, r));
        self.flush_now();
        // the final layout: every plot fitted to what was recorded
        if let Err(e) = self.send_blueprint(1) {
            self.error.get_or_insert(e);
        }
    }
}

impl Drop for RerunRecorder {
    /// Without [`RerunRecorder::finish_recording`]: close the stream and, for a file, remove the
    /// temporary file (no half-written `.rrd` is left behind).
    fn drop(&mut self) {
        match self.opened.take() {
            Some(Opened::File { stream, tmp, .. }) => {
                drop(stream);
                let _ = std::fs::remove_file(tmp);
            }
            Some(Opened::Grpc { stream, .. }) => drop(stream),
            None => {}
        }
    }
}

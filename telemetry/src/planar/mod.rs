//! The Rerun recording of a finished run of a planar robot of the family (issue 14,
//! `kind = "point_mass"`: a point-mass payload on `m >= 2` cables with exits anywhere), made post
//! hoc from [`PlanarRunResult::samples`], so the planar physics never sees Rerun.
//!
//! The look is the Padova recording's ([`crate::RerunRecorder`], see the crate documentation)
//! where it applies, on the same entity paths ([`crate::layout`]) and the same blueprint panels:
//!
//! | entity | content | rows |
//! |---|---|---|
//! | `/world`, `/world/base`, `/world/frame` | the Y flip, the base rectangle and the view's margin | 1 static each |
//! | `/world/sew` | wrench-feasible static workspace ([`PlanarRobot::static_workspace`], 5 mm cells; green = tensions in `[t_min, t_max]` hold the payload at rest, dark red = only with a tension above `t_max`, brown = not even then) | 2 static |
//! | `/world/exits` | the `m` cable exits A1..Am (`Points2D`, labelled) | 1 static |
//! | `/world/path`, `/world/path_ends` | the planned path (on the planning grid) and its ends | 1 static each |
//! | `/world/cable1` .. `/world/cableM` | exit-payload strip coloured by tension (cyan `t_min` ... red `t_max`), 12 grey dashes when slack | scene rows + 1 style |
//! | `/world/payload`, `/world/planned_tcp` | true payload (disk radius) and planned payload (magenta) | scene rows + 1 style |
//! | `/world/trace/NNNN` | payload trace in pieces of [`TRACE_PIECE_ROWS`] scene rows | up to 50 each |
//! | `/plots/position/tcp`, `/plots/velocity/tcp` | x, y (xd, yd) planned / actual | ticks + 1 style |
//! | `/plots/error/tcp` | planned - actual X, Y of the true payload and of the encoder estimate, mm | ticks + 1 |
//! | `/plots/tension/cables` | tension 1..m, then planned tension 1..m, N | ticks + 1 |
//! | `/plots/tension/limits` | slack line 0 N, `tension_min` (if > 0), `tension_max` only near the planned tensions ([`crate::layout::limit_on_scale`]) | 2 or 3 + 1 |
//! | `/plots/torque/motors`, `/plots/torque/limits` | motor torque 1..m; +- the torque limit(s), N m | ticks + 1; 2 or 3 + 1 |
//! | `/envelope/speed/limit`, `/envelope/speed/planned`, `/envelope/acceleration/planned` | `ld_lim` (if any), planned `ld`, `ldd` vs `l` (timeline `l`) | 2 + 1, 2001 + 1 |
//! | `/log/slack`, `/log/run` | WARN at every slack start and end; INFO legend and run summary | |
//!
//! "ticks" = `samples.len()`; "scene rows" = every `round(control rate / 50 Hz)`-th tick from the
//! first, plus the last. Series colours: [`crate::layout::SERIES_RGB`] / `PLANNED_RGB` by cable,
//! repeating after four.

use crate::layout::*;
use crate::sink::{self, Opened, Sink};
use crate::statics::{
    self, class_image, names, p2, payload_styles, put, rectangle, send_scalars, sew_cells, style,
    torque_limit_values, PROFILE_SAMPLES,
};
use crate::{
    columns::{send_cols, CableColumn, LogColumns},
    TelemetryError, DEFAULT_BATCH_TICKS, DEFAULT_SCENE_RATE_HZ, TRACE_PIECE_ROWS,
};
use nalgebra::Vector2;
use re_sdk::log::TimeColumn;
use re_sdk::RecordingStream;
use re_sdk_types::archetypes::{LineStrips2D, Points2D, Transform3D};
use re_sdk_types::components::{Color, TextLogLevel};
use taut_planner::path::Path;
use taut_planner::planar::PlanarPlan;
use taut_robot::planar::PlanarRobot;
use taut_sim::planar::{PlanarRunResult, PlanarTickSample};

mod logs;
mod scene;
mod styles;
use logs::logs;
use scene::{scene, scene_statics};
use styles::{envelopes, styles};

/// The scene entity of cable `i` (0-based): `/world/cable{i+1}`, the Padova paths for 1 and 2.
pub fn planar_cable(i: usize) -> String {
    format!("{WORLD}/cable{}", i + 1)
}

fn series_color(i: usize) -> Color {
    let c = SERIES_RGB[i % SERIES_RGB.len()];
    Color::from_rgb(c[0], c[1], c[2])
}

fn planned_color(i: usize) -> Color {
    let c = PLANNED_RGB[i % PLANNED_RGB.len()];
    Color::from_rgb(c[0], c[1], c[2])
}

/// The open stream; dropped without [`Guard::close`] it removes a file sink's temporary file, so
/// a recording that failed half-way leaves no `.rrd`.
struct Guard(Option<Opened>);

impl Guard {
    fn rec(&self) -> &RecordingStream {
        self.0.as_ref().map(Opened::stream).expect("open until closed")
    }

    fn close(mut self) -> Result<(), TelemetryError> {
        match self.0.take() {
            Some(o) => sink::close(o),
            None => Ok(()),
        }
    }
}

impl Drop for Guard {
    fn drop(&mut self) {
        match self.0.take() {
            Some(Opened::File { stream, tmp, .. }) => {
                drop(stream);
                let _ = std::fs::remove_file(tmp);
            }
            Some(Opened::Grpc { stream, .. }) => drop(stream),
            None => {}
        }
    }
}

/// Record the finished planar run `result` of `plan` on `robot` (the robot with the scenario's
/// tension bounds) to `sink`, in one go: the static scene, the limits, the envelopes against `l`,
/// then every tick's series as columns (`send_columns`, [`DEFAULT_BATCH_TICKS`] rows a chunk),
/// the scene at [`DEFAULT_SCENE_RATE_HZ`] and the logs. A [`Sink::File`] appears only when all of
/// it was written (temporary file + rename).
pub fn record_planar<P: Path>(
    sink: Sink,
    scenario_name: &str,
    robot: &PlanarRobot,
    plan: &PlanarPlan<P>,
    result: &PlanarRunResult,
) -> Result<(), TelemetryError> {
    let m = robot.cable_count();
    let samples = &result.samples;
    if let Some(k) = samples.iter().position(|s| {
        [
            s.tension_n.len(),
            s.planned_tension_n.len(),
            s.motor_torque_nm.len(),
            s.slack.len(),
        ] != [m; 4]
    }) {
        return Err(TelemetryError::log(
            "/plots",
            format!("tick {k} does not carry one value per cable for the robot's {m} cables"),
        ));
    }
    let b = robot.params.limits;
    let planned = samples
        .iter()
        .flat_map(|s| s.planned_tension_n.iter().copied())
        .filter(|v| v.is_finite())
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), v| {
            (lo.min(v), hi.max(v))
        });
    let planned = if planned.0 <= planned.1 {
        planned
    } else {
        (b.min_n(), b.max_n())
    };
    let (tension_lines, note) = tension_lines((b.min_n(), b.max_n()), planned);
    let guard = Guard(Some(sink::open(
        &sink,
        scenario_name,
        blueprint(
            plan.path.unit(),
            &format!("scene (+Y up), {m} cables"),
            "payload",
            &note,
        ),
    )?));
    let rec = guard.rec();
    rec.set_log_time_enabled(false);
    scene_statics(rec, robot, plan)?;
    styles(rec, robot, &tension_lines)?;
    let end_s = samples.last().map_or(plan.tf_s, |s| s.time_s);
    let mut limit_times = vec![0.0, plan.tf_s.max(0.0)];
    if end_s > plan.tf_s + 1e-9 {
        limit_times.push(end_s);
    }
    statics::limits(
        rec,
        &tension_lines,
        &torque_limit_values(&robot.params.cables),
        &limit_times,
    )?;
    envelopes(rec, plan)?;
    for chunk in samples.chunks(DEFAULT_BATCH_TICKS) {
        series(rec, m, chunk)?;
    }
    scene(rec, robot, samples)?;
    logs(rec, scenario_name, robot, plan, result)?;
    guard.close()
}

/// The rows of the time series of `ticks`, sent as columns against `time`.
fn series(rec: &RecordingStream, m: usize, ticks: &[PlanarTickSample]) -> Result<(), TelemetryError> {
    let n = ticks.len();
    let time: Vec<f64> = ticks.iter().map(|s| s.time_s).collect();
    let (mut position, mut velocity, mut error) = (
        Vec::with_capacity(4 * n),
        Vec::with_capacity(4 * n),
        Vec::with_capacity(4 * n),
    );
    let (mut tension, mut torque) = (Vec::with_capacity(2 * m * n), Vec::with_capacity(m * n));
    for s in ticks {
        let (px, tx, ex) = (s.planned_x_m, s.true_x_m, s.estimated_x_m);
        position.extend([px.x, tx.x, px.y, tx.y]);
        let (pv, tv) = (s.planned_xd_mps, s.true_xd_mps);
        velocity.extend([pv.x, tv.x, pv.y, tv.y]);
        error.extend([
            1e3 * (px.x - tx.x),
            1e3 * (px.y - tx.y),
            1e3 * (px.x - ex.x),
            1e3 * (px.y - ex.y),
        ]);
        tension.extend(s.tension_n.iter().chain(&s.planned_tension_n));
        torque.extend(&s.motor_torque_nm);
    }
    send_scalars(rec, POSITION, TIME, &time, &position, 4)?;
    send_scalars(rec, VELOCITY, TIME, &time, &velocity, 4)?;
    send_scalars(rec, ERROR, TIME, &time, &error, 4)?;
    send_scalars(rec, TENSION, TIME, &time, &tension, 2 * m)?;
    send_scalars(rec, TORQUE, TIME, &time, &torque, m)
}

/// Ticks per scene row: `round(1 / (scene rate * control period))`, at least 1.
fn decimation(samples: &[PlanarTickSample]) -> usize {
    match samples {
        [a, b, ..] => {
            let period = b.time_s - a.time_s;
            let d = if period.is_finite() && period > 0.0 {
                (1.0 / (DEFAULT_SCENE_RATE_HZ * period)).round().max(1.0)
            } else {
                1.0
            };
            d.min(1e9) as usize
        }
        _ => 1,
    }
}

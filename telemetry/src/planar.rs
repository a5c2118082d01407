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

/// The 2-D scene at the scene rate: cables, payload, planned payload, trace.
fn scene(
    rec: &RecordingStream,
    robot: &PlanarRobot,
    samples: &[PlanarTickSample],
) -> Result<(), TelemetryError> {
    let Some(last) = samples.len().checked_sub(1) else {
        return Ok(());
    };
    let d = decimation(samples);
    let rows: Vec<&PlanarTickSample> = (0..samples.len())
        .filter(|k| k % d == 0 || *k == last)
        .map(|k| &samples[k])
        .collect();
    let m = robot.cable_count();
    let exits: Vec<Vector2<f64>> = (0..m).map(|i| robot.exit_point(i)).collect();
    let (lo, hi) = (robot.params.limits.min_n(), robot.params.limits.max_n());
    let mut cables: Vec<CableColumn> = (0..m).map(|_| CableColumn::default()).collect();
    for s in &rows {
        for (i, c) in cables.iter_mut().enumerate() {
            if s.slack[i] {
                c.push_slack(exits[i], s.true_x_m);
            } else {
                c.push_taut(exits[i], s.true_x_m, tension_color(s.tension_n[i], lo, hi));
            }
        }
    }
    let times: Vec<f64> = rows.iter().map(|s| s.time_s).collect();
    let time = || TimeColumn::new_duration_secs(TIME, times.iter().copied());
    for (i, c) in cables.into_iter().enumerate() {
        let entity = planar_cable(i);
        c.send(rec, &entity, time())?;
    }
    let at = |f: fn(&PlanarTickSample) -> Vector2<f64>| -> Vec<[f32; 2]> {
        rows.iter()
            .map(|s| {
                let v = f(s);
                p2(v.x, v.y)
            })
            .collect()
    };
    let payload = at(|s| s.true_x_m);
    send_cols(
        rec,
        PAYLOAD,
        time(),
        Points2D::update_fields()
            .with_positions(payload.clone())
            .columns_of_unit_batches()
            .map(Iterator::collect),
    )?;
    send_cols(
        rec,
        PLANNED_TCP,
        time(),
        Points2D::update_fields()
            .with_positions(at(|s| s.planned_x_m))
            .columns_of_unit_batches()
            .map(Iterator::collect),
    )?;
    // the trace in pieces of TRACE_PIECE_ROWS rows, each row the piece so far (continuing from the
    // previous piece's last point), so that scrubbing shows the history
    for (piece, start) in (0..payload.len()).step_by(TRACE_PIECE_ROWS).enumerate() {
        let end = (start + TRACE_PIECE_ROWS).min(payload.len());
        let from = start.saturating_sub(1);
        let strips: Vec<Vec<[f32; 2]>> = (start..end).map(|k| payload[from..=k].to_vec()).collect();
        let n = strips.len();
        send_cols(
            rec,
            &trace_piece(piece),
            TimeColumn::new_duration_secs(TIME, times[start..end].iter().copied()),
            LineStrips2D::new(strips)
                .with_colors(vec![TRACE_COLOR; n])
                .with_radii(vec![0.002f32; n])
                .with_many_draw_order(vec![1.0f32; n])
                .columns_of_unit_batches()
                .map(Iterator::collect),
        )?;
    }
    Ok(())
}

/// The Y flip, base, frame, workspace image, exits, path and the styles of the scene entities.
fn scene_statics<P: Path>(
    rec: &RecordingStream,
    robot: &PlanarRobot,
    plan: &PlanarPlan<P>,
) -> Result<(), TelemetryError> {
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
    // the exits may lie outside the base rectangle: the frame holds both, with an 8 % margin
    let m = robot.cable_count();
    let exits: Vec<Vector2<f64>> = (0..m).map(|i| robot.exit_point(i)).collect();
    let (ex, ey) = exits
        .iter()
        .fold((hw, hh), |(x, y), a| (x.max(a.x.abs()), y.max(a.y.abs())));
    let margin = 0.08 * 2.0 * ey;
    put(
        rec,
        FRAME,
        &LineStrips2D::new([rectangle(ex + margin, ey + margin)])
            .with_colors([Color::TRANSPARENT])
            .with_radii([0.0005f32]),
    )?;
    let (w, h) = (robot.params.base.width_m, robot.params.base.height_m);
    let (nx, ny) = sew_cells(w, h);
    let map = robot.static_workspace(nx, ny);
    class_image(rec, w, h, nx, ny, map.points.iter().map(|p| p.class))?;
    let labels: Vec<String> = (1..=m).map(|i| format!("A{i}")).collect();
    put(
        rec,
        EXITS,
        &Points2D::new(exits.iter().map(|a| p2(a.x, a.y)))
            .with_labels(labels)
            .with_colors([WHITE])
            .with_radii([0.012f32])
            .with_draw_order(6.0),
    )?;
    let path: Vec<[f32; 2]> = plan
        .grid
        .iter()
        .map(|&s| {
            let x = plan.path.at(s).x;
            p2(x.x, x.y)
        })
        .collect();
    put(
        rec,
        PATH,
        &LineStrips2D::new([path])
            .with_colors([PATH_COLOR])
            .with_radii([0.0045f32])
            .with_draw_order(0.0),
    )?;
    // a closed path (a full circle) has one end: two labels on one point would overprint
    let (s, e) = (plan.path.at(0.0).x, plan.path.at(plan.path.length()).x);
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
    )?;
    for i in 0..m {
        put(
            rec,
            &planar_cable(i),
            &LineStrips2D::update_fields().with_draw_order(3.0),
        )?;
    }
    payload_styles(rec, robot.params.payload.disk_radius_m)
}

fn styles(
    rec: &RecordingStream,
    robot: &PlanarRobot,
    tension_lines: &[(String, f64)],
) -> Result<(), TelemetryError> {
    let m = robot.cable_count();
    let (b, lb, o, lo) = (
        series_color(0),
        planned_color(0),
        series_color(1),
        planned_color(1),
    );
    let planned_actual = [1.0, 2.0, 1.0, 2.0];
    style(
        rec,
        POSITION,
        &names(&["x planned [m]", "x actual [m]", "y planned [m]", "y actual [m]"]),
        &[lb, b, lo, o],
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
        &[lb, b, lo, o],
        &planned_actual,
    )?;
    style(
        rec,
        ERROR,
        &names(&[
            "X error, true payload [mm]",
            "Y error, true payload [mm]",
            "X error, encoders [mm]",
            "Y error, encoders [mm]",
        ]),
        &[b, o, lb, lo],
        &[2.0, 2.0, 1.0, 1.0],
    )?;
    let tension_names: Vec<String> = (1..=m)
        .map(|i| format!("tension {i} [N]"))
        .chain((1..=m).map(|i| format!("tension {i} planned [N]")))
        .collect();
    let tension_colors: Vec<Color> = (0..m)
        .map(series_color)
        .chain((0..m).map(planned_color))
        .collect();
    let widths: Vec<f32> = (0..2 * m).map(|k| if k < m { 2.0 } else { 1.0 }).collect();
    style(rec, TENSION, &tension_names, &tension_colors, &widths)?;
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
        &(1..=m).map(|i| format!("torque {i} [N m]")).collect::<Vec<_>>(),
        &(0..m).map(series_color).collect::<Vec<_>>(),
        &vec![2.0; m],
    )?;
    let lim = torque_limit_values(&robot.params.cables);
    let lim_names: Vec<String> = if lim.len() == 2 {
        names(&["+torque limit [N m]", "-torque limit [N m]"])
    } else {
        (1..=m)
            .flat_map(|i| {
                [
                    format!("+torque limit {i} [N m]"),
                    format!("-torque limit {i} [N m]"),
                ]
            })
            .collect()
    };
    style(
        rec,
        TORQUE_LIMITS,
        &lim_names,
        &vec![RED; lim.len()],
        &vec![1.0; lim.len()],
    )
}

/// `ld_lim` (if the plan has one) and the planned `ld`, `ldd` against `l` on the timeline `l`.
fn envelopes<P: Path>(rec: &RecordingStream, plan: &PlanarPlan<P>) -> Result<(), TelemetryError> {
    let u = plan.path.unit();
    let x_axis = format!("(x: l [{u}] shown as s)");
    let prof: Vec<(f64, f64, f64)> = (0..=PROFILE_SAMPLES)
        .map(|k| plan.profile.eval(plan.tf_s * k as f64 / PROFILE_SAMPLES as f64))
        .collect();
    style(
        rec,
        SPEED_PLANNED,
        &[format!("planned ld [{u}/s] {x_axis}")],
        &[GREEN],
        &[2.0],
    )?;
    style(
        rec,
        ACC_PLANNED,
        &[format!("planned ldd [{u}/s^2] {x_axis}")],
        &[GREEN],
        &[2.0],
    )?;
    let ls: Vec<f64> = prof.iter().map(|p| p.0).collect();
    let ld: Vec<f64> = prof.iter().map(|p| p.1).collect();
    let ldd: Vec<f64> = prof.iter().map(|p| p.2).collect();
    send_scalars(rec, SPEED_PLANNED, PATH_COORD, &ls, &ld, 1)?;
    send_scalars(rec, ACC_PLANNED, PATH_COORD, &ls, &ldd, 1)?;
    if let Some(v) = plan.settings.speed_limit {
        style(
            rec,
            SPEED_LIMIT,
            &[format!("ld_lim [{u}/s] {x_axis}")],
            &[RED],
            &[1.0],
        )?;
        send_scalars(
            rec,
            SPEED_LIMIT,
            PATH_COORD,
            &[0.0, plan.path.length()],
            &[v; 2],
            1,
        )?;
    }
    Ok(())
}

fn list(v: &[f64]) -> String {
    v.iter()
        .map(|x| format!("{x:.2}"))
        .collect::<Vec<_>>()
        .join(" / ")
}

/// The legend at `t = 0`, the slack starts and ends, and the run summary at its end.
fn logs<P: Path>(
    rec: &RecordingStream,
    scenario_name: &str,
    robot: &PlanarRobot,
    plan: &PlanarPlan<P>,
    r: &PlanarRunResult,
) -> Result<(), TelemetryError> {
    let b = robot.params.limits;
    let m = robot.cable_count();
    let mut run = LogColumns::default();
    run.push(
        0.0,
        TextLogLevel::INFO,
        format!(
            "{scenario_name}: point mass on {m} cables, plan tf = {:.4} s, path {:.4} {} ({:.4} m). Scene: \
             cables cyan at {:.0} N to red at {:.0} N, grey dashed when slack; magenta dot = planned \
             payload; yellow = payload trace; green = wrench-feasible static workspace (dark red: only \
             with a tension above {:.0} N).",
            plan.tf_s,
            plan.path.length(),
            plan.path.unit(),
            plan.path.arc_length_m(),
            b.min_n(),
            b.max_n(),
            b.max_n()
        ),
    );
    let level = if r.slack_events.is_empty() {
        TextLogLevel::INFO
    } else {
        TextLogLevel::WARN
    };
    run.push(
        r.sim_time_s,
        level,
        format!(
            "run finished at {:.4} s: tracking error max {:.3} mm, RMS {:.3} mm, final {:.3} mm; tension \
             min {} N, max {} N; {} slack interval(s); {} saturated tick(s); {} tick(s) without \
             tensions in the bounds",
            r.sim_time_s,
            1e3 * r.tracking_error_max_m,
            1e3 * r.tracking_error_rms_m,
            1e3 * r.final_error_m,
            list(&r.tension_min_n),
            list(&r.tension_max_n),
            r.slack_events.len(),
            r.saturated_ticks,
            r.distribution_failed_ticks
        ),
    );
    // slack lines in time order (the events are sorted by start; ends interleave)
    let mut slack: Vec<(f64, String)> = Vec::new();
    for ev in &r.slack_events {
        slack.push((ev.start_s, format!("cable {} went slack", ev.cable)));
        slack.push((
            ev.start_s + ev.duration_s,
            format!(
                "cable {} slack ended: {:.2} ms from {:.4} s",
                ev.cable,
                1e3 * ev.duration_s,
                ev.start_s
            ),
        ));
    }
    slack.sort_by(|a, b| a.0.total_cmp(&b.0));
    let mut slack_log = LogColumns::default();
    for (t, text) in slack {
        slack_log.push(t, TextLogLevel::WARN, text);
    }
    slack_log.send(rec, LOG_SLACK)?;
    run.send(rec, LOG_RUN)
}

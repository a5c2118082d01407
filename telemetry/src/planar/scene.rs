//! The 2-D scene of a planar recording: its static parts and its rows at the scene rate.

use super::*;

/// The 2-D scene at the scene rate: cables, payload, planned payload, trace.
pub(super) fn scene(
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
pub(super) fn scene_statics<P: Path>(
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

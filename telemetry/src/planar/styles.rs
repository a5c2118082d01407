//! The series styles of a planar recording and its planned profile against the path coordinate.

use super::*;

pub(super) fn styles(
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
pub(super) fn envelopes<P: Path>(rec: &RecordingStream, plan: &PlanarPlan<P>) -> Result<(), TelemetryError> {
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

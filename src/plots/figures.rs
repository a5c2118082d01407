//! The figure builders of a plan and a run: the constraint envelopes against the path
//! coordinate, and planned vs actual motion, tracking error, tensions and torques against time.

use super::model::{Band, Figure, Limit, Panel, Series, Stroke};
use super::svg::{colors, Rgb, GREEN, RED};
use taut_planner::path::Path as _;
use taut_planner::Plan;
use taut_robot::prelude::*;
use taut_sim::TickSample;

/// The tension limits drawn in the figures, N: read from the robot the figures are given.
pub(super) fn tension_limits_n(robot: &Robot) -> (f64, f64) {
    (robot.params.limits.min_n(), robot.params.limits.max_n())
}

/// The slack line (0 N): grey, dotted.
pub const SLACK: Stroke = Stroke {
    color: Rgb(110, 110, 110),
    width: 1.5,
    dash: Some("2 3"),
};
/// A lower limit (`tension_min`, `-torque`): red, dashed.
pub(super) const FLOOR: Stroke = Stroke {
    color: RED,
    width: 1.2,
    dash: Some("8 4"),
};
/// An upper limit: red, solid.
pub(super) const CEILING: Stroke = Stroke {
    color: RED,
    width: 1.2,
    dash: None,
};
/// The end of the motion (a vertical mark): dark grey, dash-dot.
pub(super) const END: Stroke = Stroke {
    color: Rgb(60, 60, 60),
    width: 1.2,
    dash: Some("6 3 1.5 3"),
};

/// A limit line named `name` at `value` (in `unit`), drawn with `stroke`.
pub(super) fn limit(name: &str, value: f64, unit: &str, stroke: Stroke) -> Limit {
    Limit {
        name: name.into(),
        value,
        unit: unit.into(),
        stroke,
        always: false,
    }
}

/// The end of the motion: the time from which the planned position no longer changes (the
/// plan's `tf`, read from the samples: the run may go on settling after it), if it moved.
pub(super) fn motion_end_s(samples: &[TickSample]) -> Option<f64> {
    let last = samples.last()?.planned_x_m;
    let moving = samples
        .iter()
        .rposition(|s| (s.planned_x_m - last).norm() > 1e-12)?;
    samples.get(moving + 1).map(|s| s.time_s)
}

/// `short` for cable `i` (0-based), followed by ` (NAME)` where the robot file names the
/// cable other than `cable {i+1}`.
pub(super) fn with_cable_name(robot: &Robot, i: usize, short: String) -> String {
    let name = robot.params.cables[i].name.trim();
    if name.is_empty() || name == format!("cable {}", i + 1) {
        short
    } else {
        format!("{short} ({name})")
    }
}

/// `cable N`, with the robot file's name where it says more than that.
pub(super) fn cable_label(robot: &Robot, i: usize) -> String {
    with_cable_name(robot, i, format!("cable {}", i + 1))
}

/// The planned tensions of a rigid body's or a chain's plan against time (`model` says what
/// gives them), with the tension bounds; `tension(i)` is cable `i`'s series `(time_s, tension_n)`.
pub(super) fn planned_tensions_figure(
    name: &str,
    robot: &Robot,
    model: &str,
    tension: &dyn Fn(usize) -> Vec<(f64, f64)>,
) -> Figure {
    let (tmin, tmax) = tension_limits_n(robot);
    Figure {
        scenario: name.into(),
        title: format!("{name}: planned cable tensions ({model})"),
        x_label: "time [s]".into(),
        panels: vec![Panel {
            y_label: "tension [N]".into(),
            series: (0..robot.cable_count())
                .map(|i| {
                    Series::solid(
                        &with_cable_name(robot, i, format!("T{}", i + 1)),
                        colors(i).0,
                        tension(i),
                    )
                })
                .collect(),
            limits: vec![
                limit("tension_min", tmin, "N", FLOOR),
                limit("tension_max", tmax, "N", CEILING),
            ],
            ..Panel::default()
        }],
    }
}

/// The path coordinate's planned speed `ld` of a rigid body's or a chain's plan against time,
/// with its limit `ld_lim` where the plan has one, m/s.
pub(super) fn planned_speed_panel(ld: Vec<(f64, f64)>, speed_limit: Option<f64>) -> Panel {
    Panel {
        y_label: "pose speed ld [m/s]".into(),
        series: vec![Series::solid("ld", GREEN, ld)],
        limits: speed_limit
            .map(|v| vec![limit("ld_lim", v, "m/s", CEILING)])
            .unwrap_or_default(),
        ..Panel::default()
    }
}

/// A one-panel line figure.
fn one_panel(scenario: &str, title: String, x_label: &str, panel: Panel) -> Figure {
    Figure {
        scenario: scenario.into(),
        title,
        x_label: x_label.into(),
        panels: vec![panel],
    }
}

/// Constraint envelopes with the planned profiles against the path coordinate (Fig. 5 and 9).
pub fn envelope_figures(name: &str, plan: &Plan) -> Result<Vec<(String, String)>, String> {
    let u = plan.request.path.unit();
    let e = &plan.envelope.points;
    let n = 2000;
    let prof: Vec<(f64, f64, f64)> = (0..=n)
        .map(|k| plan.profile.eval(plan.tf_s * k as f64 / n as f64))
        .collect();
    // clip the unbounded parts of the envelope for drawing
    let clip = 4.0
        * plan
            .critical
            .ldd_max
            .max(prof.iter().map(|p| p.2.abs()).fold(0.0, f64::max));
    let xl = format!("path coordinate l [{u}]");
    let acc = one_panel(
        name,
        format!("{name}: acceleration envelope and planned acceleration"),
        &xl,
        Panel {
            y_label: format!("path acceleration [{u}/s^2]"),
            series: vec![
                Series::solid(
                    "ldd_sup(l)",
                    RED,
                    e.iter().map(|p| (p.l, p.ldd_sup.min(clip))).collect(),
                ),
                Series::solid(
                    "ldd_inf(l)",
                    colors(0).0,
                    e.iter().map(|p| (p.l, p.ldd_inf.max(-clip))).collect(),
                ),
                Series::solid("planned ldd", GREEN, prof.iter().map(|p| (p.0, p.2)).collect()),
            ],
            ..Panel::default()
        },
    );
    let vel = one_panel(
        name,
        format!("{name}: speed limit and planned speed"),
        &xl,
        Panel {
            y_label: format!("path speed [{u}/s]"),
            series: vec![Series::solid(
                "planned ld",
                GREEN,
                prof.iter().map(|p| (p.0, p.1)).collect(),
            )],
            limits: vec![limit("ld_lim", plan.ld_lim, &format!("{u}/s"), CEILING)],
            ..Panel::default()
        },
    );
    Ok(vec![
        ("envelope_acceleration.svg".into(), acc.svg()),
        ("envelope_speed.svg".into(), vel.svg()),
    ])
}

/// Planned vs actual motion, tracking errors, tensions and torques (Fig. 6-8, 12).
pub fn run_figures(
    name: &str,
    robot: &Robot,
    samples: &[TickSample],
) -> Result<Vec<(String, String)>, String> {
    let ser = |f: &dyn Fn(&TickSample) -> f64| -> Vec<(f64, f64)> {
        samples.iter().map(|s| (s.time_s, f(s))).collect()
    };
    let mut out = Vec::new();
    // the end of the motion, marked in every panel
    let end: Vec<Limit> = motion_end_s(samples)
        .map(|t| Limit {
            always: true,
            ..limit("end of motion", t, "s", END)
        })
        .into_iter()
        .collect();
    // x and y (colour of axis 0 and 1): actual solid, planned light and dashed on top
    let planned_vs_actual =
        |q: [&str; 2],
         planned: &dyn Fn(&TickSample) -> nalgebra::Vector2<f64>,
         actual: &dyn Fn(&TickSample) -> nalgebra::Vector2<f64>| {
            let mut v = Vec::new();
            for (i, axis) in q.iter().enumerate() {
                let (dark, light) = colors(i);
                v.push(Series::solid(
                    &format!("{axis} actual"),
                    dark,
                    ser(&|s| actual(s)[i]),
                ));
                v.push(Series::dashed(
                    &format!("{axis} planned"),
                    light,
                    ser(&|s| planned(s)[i]),
                ));
            }
            v
        };
    let fig = |title: String, y_label: &str, panel: Panel| {
        one_panel(
            name,
            title,
            "time [s]",
            Panel {
                y_label: y_label.into(),
                marks: end.clone(),
                ..panel
            },
        )
        .svg()
    };
    out.push((
        "displacement.svg".to_string(),
        fig(
            format!("{name}: planned and actual TCP position"),
            "position [m]",
            Panel {
                series: planned_vs_actual(["x", "y"], &|s| s.planned_x_m, &|s| s.true_x_m),
                ..Panel::default()
            },
        ),
    ));
    out.push((
        "velocity.svg".to_string(),
        fig(
            format!("{name}: planned and actual TCP velocity"),
            "velocity [m/s]",
            Panel {
                series: planned_vs_actual(["xd", "yd"], &|s| s.planned_xd_mps, &|s| s.true_xd_mps),
                ..Panel::default()
            },
        ),
    ));
    // tracking error: the true TCP error on its own scale; below, the encoder-based error
    // (quantisation noise) as light bands with the true error drawn on top at that scale
    let true_err = |i: usize| ser(&|s| 1e3 * (s.planned_x_m[i] - s.true_x_m[i]));
    let enc_err = |i: usize| ser(&|s| 1e3 * (s.planned_x_m[i] - s.encoder_x_m[i]));
    let true_series = |w: f64| {
        ["X", "Y"]
            .iter()
            .enumerate()
            .map(|(i, a)| Series {
                name: format!("{a} (true TCP)"),
                color: colors(i).0,
                dashed: false,
                width: w,
                points: true_err(i),
            })
            .collect::<Vec<_>>()
    };
    out.push((
        "tracking_error.svg".to_string(),
        Figure {
            scenario: name.into(),
            title: format!("{name}: tracking error (planned - actual)"),
            x_label: "time [s]".into(),
            panels: vec![
                Panel {
                    y_label: "true TCP error [mm]".into(),
                    series: true_series(2.0),
                    marks: end.clone(),
                    ..Panel::default()
                },
                Panel {
                    y_label: "encoder-based error [mm]".into(),
                    bands: ["X", "Y"]
                        .iter()
                        .enumerate()
                        .map(|(i, a)| Band {
                            name: format!("{a} (encoders, spread)"),
                            color: colors(i).1,
                            points: enc_err(i),
                        })
                        .collect(),
                    series: true_series(1.2),
                    marks: end.clone(),
                    ..Panel::default()
                },
            ],
        }
        .svg(),
    ));
    let (tmin, tmax) = tension_limits_n(robot);
    let m = robot.cable_count();
    // what the rig reads (the drives' estimate, `estimated_tension{i}_n`) first, wide and light:
    // a halo around the true tension where the two agree, a line of its own where they part
    let mut tension_series: Vec<Series> = (0..m)
        .map(|i| Series {
            width: 5.0,
            ..Series::solid(
                &format!("{} drive estimate", cable_label(robot, i)),
                colors(i).1,
                ser(&|s| s.estimated_tension_n[i]),
            )
        })
        .collect();
    for i in 0..m {
        tension_series.push(Series::solid(
            &cable_label(robot, i),
            colors(i).0,
            ser(&|s| s.tension_n[i]),
        ));
    }
    for i in 0..m {
        tension_series.push(Series::dashed(
            &format!("{} planned", cable_label(robot, i)),
            colors(i).1,
            ser(&|s| s.planned_tension_n[i]),
        ));
    }
    let mut tension_limits = vec![limit("slack", 0.0, "N", SLACK)];
    if tmin > 0.0 {
        tension_limits.push(limit("tension_min", tmin, "N", FLOOR));
    }
    tension_limits.push(limit("tension_max", tmax, "N", CEILING));
    out.push((
        "tensions.svg".to_string(),
        fig(
            format!("{name}: cable tensions"),
            "tension [N]",
            Panel {
                series: tension_series,
                limits: tension_limits,
                ..Panel::default()
            },
        ),
    ));
    let mut torque_limits = Vec::new();
    for c in &robot.params.cables {
        let u = c.motor_torque_max_nm;
        if !torque_limits.iter().any(|l: &Limit| l.value == u) {
            torque_limits.push(limit("+limit", u, "N m", FLOOR));
            torque_limits.push(limit("-limit", -u, "N m", FLOOR));
        }
    }
    out.push((
        "torques.svg".to_string(),
        fig(
            format!("{name}: motor torques"),
            "torque [N m]",
            Panel {
                series: (0..m)
                    .map(|i| {
                        Series::solid(
                            &format!("motor {}", i + 1),
                            colors(i).0,
                            ser(&|s| s.motor_torque_nm[i]),
                        )
                    })
                    .collect(),
                limits: torque_limits,
                ..Panel::default()
            },
        ),
    ));
    Ok(out)
}

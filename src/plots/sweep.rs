//! The figures of `taut sweep --plots`: over one varied key, the response of every numeric output
//! (one line per cable, a dot per run, a red ring on each run that failed its checks, a vertical
//! mark where a run could not run); over two keys on a grid, a heat map of every output column.

use super::figures::{cable_label, FLOOR};
use super::heatmap::{HeatMap, FAILED, NOT_RUN};
use super::model::{Dots, Figure, Limit, Panel, Series, Stroke};
use super::svg::{colors, Rgb, RED};
use crate::sweep::{outputs, Output, SweepRow};
use taut_robot::Robot;

/// Most runs a sweep may have to be plotted (a figure of more points is not read point by point).
pub const MAX_PLOTTED_RUNS: usize = 10_000;
const NOT_RUN_STROKE: Stroke = Stroke {
    color: Rgb(120, 120, 120),
    width: 1.2,
    dash: FLOOR.dash,
};

/// The unit of a scenario key, from the unit its name ends with (`payload_mass_kg`: kg); `-` for
/// a ratio or a count without one (`time_scale`, `grid_points`).
pub fn key_unit(key: &str) -> &'static str {
    const SUFFIXES: [(&str, &str); 24] = [
        ("_ns_per_m", "N s/m"),
        ("_nms_per_rad", "N m s/rad"),
        ("_nm_per_rad", "N m/rad"),
        ("_n_per_s", "N/s"),
        ("_rad_per_s", "rad/s"),
        ("_radps", "rad/s"),
        ("_per_s3", "1/s^3"),
        ("_per_s2", "1/s^2"),
        ("_per_s", "1/s"),
        ("_mps2", "m/s^2"),
        ("_mps", "m/s"),
        ("_kgm2", "kg m^2"),
        ("_kg", "kg"),
        ("_pa", "Pa"),
        ("_hz", "Hz"),
        ("_nm", "N m"),
        ("_n", "N"),
        ("_rad", "rad"),
        ("_m", "m"),
        ("_s", "s"),
        ("_counts", "counts"),
        ("_ticks", "ticks"),
        ("_points", "-"),
        ("_scale", "-"),
    ];
    SUFFIXES
        .iter()
        .find(|(s, _)| key.ends_with(s))
        .map_or("-", |(_, u)| u)
}

/// `KEY [unit]`.
pub fn key_label(key: &str) -> String {
    format!("{key} [{}]", key_unit(key))
}

/// The figures `(file name, SVG)` of a sweep over `keys` (one or two; two on a grid) of runs
/// `rows` of the scenario `name` on `robot`.
pub fn sweep_figures(
    name: &str,
    robot: &Robot,
    keys: &[String],
    rows: &[SweepRow],
) -> Result<Vec<(String, String)>, String> {
    let m = robot.cable_count();
    match keys {
        [key] => Ok(outputs(robot)
            .map(|out| {
                let file = format!("{}{}.svg", out.stem, out.suffix);
                (file, response(name, robot, key, out, rows).svg())
            })
            .collect()),
        [kx, ky] => {
            let mut figs = Vec::new();
            for out in outputs(robot) {
                for (j, column) in out.columns(m).into_iter().enumerate() {
                    let what = if out.per_cable {
                        format!("{} of {}", out.label, cable_label(robot, j))
                    } else {
                        out.label.to_string()
                    };
                    let map = HeatMap {
                        scenario: name.into(),
                        title: format!("{name}: {what} over {kx} and {ky}"),
                        x_label: key_label(kx),
                        y_label: key_label(ky),
                        value_label: format!("{what} [{}]", out.unit),
                        cells: rows
                            .iter()
                            .map(|r| {
                                let v = r.outcome.as_ref().ok().map(|o| (out.values)(o)[j] * out.scale);
                                let failed = r.outcome.as_ref().is_ok_and(|o| !o.passed);
                                (r.values[0], r.values[1], v, failed)
                            })
                            .collect(),
                    };
                    figs.push((format!("{column}.svg"), map.svg()?));
                }
            }
            Ok(figs)
        }
        _ => Err(format!(
            "--plots draws a sweep over one or two keys; this one varies {}",
            keys.len()
        )),
    }
}

/// The response of `out` over `key`: one line per cable through the runs, sorted by the key.
fn response(name: &str, robot: &Robot, key: &str, out: &Output, rows: &[SweepRow]) -> Figure {
    let mut ran: Vec<(f64, &crate::summary::RunSummary)> = rows
        .iter()
        .filter_map(|r| r.outcome.as_ref().ok().map(|o| (r.values[0], o)))
        .collect();
    ran.sort_by(|a, b| a.0.total_cmp(&b.0));
    let lines = if out.per_cable { robot.cable_count() } else { 1 };
    let mut series = Vec::new();
    let mut dots = Vec::new();
    let mut failing = Vec::new();
    for j in 0..lines {
        let points: Vec<(f64, f64)> = ran
            .iter()
            .map(|(x, o)| (*x, (out.values)(o)[j] * out.scale))
            .collect();
        failing.extend(
            ran.iter()
                .zip(&points)
                .filter(|((_, o), _)| !o.passed)
                .map(|(_, p)| *p),
        );
        let (color, label) = if out.per_cable {
            (colors(j).0, cable_label(robot, j))
        } else {
            (colors(0).0, out.label.to_string())
        };
        dots.push(Dots {
            name: String::new(),
            color,
            ring: false,
            points: points.clone(),
        });
        series.push(Series::solid(&label, color, points));
    }
    if !failing.is_empty() {
        dots.push(Dots {
            name: FAILED.into(),
            color: RED,
            ring: true,
            points: failing,
        });
    }
    let marks = rows
        .iter()
        .filter(|r| r.outcome.is_err())
        .map(|r| Limit {
            name: NOT_RUN.into(),
            value: r.values[0],
            unit: key_unit(key).replace('-', ""),
            stroke: NOT_RUN_STROKE,
            always: true,
        })
        .collect();
    Figure {
        scenario: name.into(),
        title: format!("{name}: {} over {key}", out.label),
        x_label: key_label(key),
        panels: vec![Panel {
            y_label: format!("{} [{}]", out.label, out.unit),
            series,
            dots,
            marks,
            pad_x: true,
            ..Panel::default()
        }],
    }
}

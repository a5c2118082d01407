//! Figures of a run of a planar robot of the family (`kind = "point_mass"`): the payload's planned
//! and actual position, the tracking error, and every cable's actual and planned tension with its
//! bounds.

use super::model::{Figure, Limit, Panel, Series};
use super::svg::colors;
use taut_robot::planar::PlanarRobot;
use taut_sim::planar::PlanarTickSample;

fn one_panel(scenario: &str, title: String, panel: Panel) -> String {
    Figure {
        scenario: scenario.into(),
        title,
        x_label: "time [s]".into(),
        panels: vec![panel],
    }
    .svg()
}

/// `workspace.svg` of a planar plan: the wrench-feasible static workspace with the path.
pub fn planar_plan_figures(name: &str, robot: &PlanarRobot, path: &[(f64, f64)]) -> Vec<(String, String)> {
    vec![(
        "workspace.svg".to_string(),
        super::sew::planar_workspace_figure(name, robot, path),
    )]
}

/// `displacement.svg`, `tracking_error.svg`, `tensions.svg` of a planar run.
pub fn planar_run_figures(
    name: &str,
    robot: &PlanarRobot,
    samples: &[PlanarTickSample],
) -> Vec<(String, String)> {
    let ser = |f: &dyn Fn(&PlanarTickSample) -> f64| -> Vec<(f64, f64)> {
        samples.iter().map(|s| (s.time_s, f(s))).collect()
    };
    let mut out = Vec::new();
    let mut position = Vec::new();
    for (i, axis) in ["x", "y"].iter().enumerate() {
        let (dark, light) = colors(i);
        position.push(Series::solid(
            &format!("{axis} actual"),
            dark,
            ser(&|s| s.true_x_m[i]),
        ));
        position.push(Series::dashed(
            &format!("{axis} planned"),
            light,
            ser(&|s| s.planned_x_m[i]),
        ));
    }
    out.push((
        "displacement.svg".to_string(),
        one_panel(
            name,
            format!("{name}: planned and actual payload position"),
            Panel {
                y_label: "position [m]".into(),
                series: position,
                ..Panel::default()
            },
        ),
    ));
    let error = ["X", "Y"]
        .iter()
        .enumerate()
        .map(|(i, a)| {
            Series::solid(
                &format!("{a} (true payload)"),
                colors(i).0,
                ser(&|s| 1e3 * (s.planned_x_m[i] - s.true_x_m[i])),
            )
        })
        .collect();
    out.push((
        "tracking_error.svg".to_string(),
        one_panel(
            name,
            format!("{name}: tracking error (planned - actual)"),
            Panel {
                y_label: "error [mm]".into(),
                series: error,
                ..Panel::default()
            },
        ),
    ));
    let m = robot.cable_count();
    let mut tensions: Vec<Series> = (0..m)
        .map(|i| Series::solid(&format!("cable {}", i + 1), colors(i).0, ser(&|s| s.tension_n[i])))
        .collect();
    tensions.extend((0..m).map(|i| {
        Series::dashed(
            &format!("cable {} planned", i + 1),
            colors(i).1,
            ser(&|s| s.planned_tension_n[i]),
        )
    }));
    let b = robot.params.limits;
    let mut limits = vec![Limit {
        name: "slack".into(),
        value: 0.0,
        unit: "N".into(),
        dashed: true,
        always: true,
    }];
    if b.min_n() > 0.0 {
        limits.push(Limit {
            name: "tension_min".into(),
            value: b.min_n(),
            unit: "N".into(),
            dashed: true,
            always: false,
        });
    }
    limits.push(Limit {
        name: "tension_max".into(),
        value: b.max_n(),
        unit: "N".into(),
        dashed: false,
        always: false,
    });
    out.push((
        "tensions.svg".to_string(),
        one_panel(
            name,
            format!("{name}: cable tensions ({m} cables)"),
            Panel {
                y_label: "tension [N]".into(),
                series: tensions,
                limits,
                ..Panel::default()
            },
        ),
    ));
    out
}

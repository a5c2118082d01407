//! The figures of a payload on a passive chain's plan: the tensions and the profile (the path
//! speed and every joint angle) against time, and the scene: the path of the chain's end, the
//! links and the payload at nine times, the cables at the start, the exits.

use super::figures::{planned_speed_panel, planned_tensions_figure, with_cable_name};
use super::model::{Dots, Figure, Panel, Series};
use super::svg::{colors, GREEN};
use crate::report_chain::ChainSample;
use taut_robot::prelude::*;

/// `tensions.svg`, `profile.svg` and `scene.svg` of a chain's plan.
pub fn chain_plan_figures(
    name: &str,
    robot: &Robot,
    samples: &[ChainSample],
    speed_limit: Option<f64>,
) -> Vec<(String, String)> {
    let tensions = planned_tensions_figure(name, robot, "the chain's inverse dynamics", &|i| {
        samples.iter().map(|p| (p.time_s, p.tension_n[i])).collect()
    });
    let f = samples.first().map_or(0, |p| p.q.len());
    let profile = Figure {
        scenario: name.into(),
        title: format!("{name}: planned path speed and joint angles"),
        x_label: "time [s]".into(),
        panels: vec![
            planned_speed_panel(samples.iter().map(|p| (p.time_s, p.sd)).collect(), speed_limit),
            Panel {
                y_label: "joint angle [rad]".into(),
                series: (0..f)
                    .map(|k| {
                        Series::solid(
                            &format!("q{}", k + 1),
                            colors(k).0,
                            samples.iter().map(|p| (p.time_s, p.q[k])).collect(),
                        )
                    })
                    .collect(),
                ..Panel::default()
            },
        ],
    };
    vec![
        ("tensions.svg".into(), tensions.svg()),
        ("profile.svg".into(), profile.svg()),
        ("scene.svg".into(), scene(name, robot, samples)),
    ]
}

/// The scene in the plane (x right, y up, m, on equal scales): the end's path, the links at nine
/// times, the platform's outline there (a body), the cables at the start, the exits.
fn scene(name: &str, robot: &Robot, samples: &[ChainSample]) -> String {
    let m = robot.cable_count();
    let mut series = vec![Series::solid(
        "path of the chain's end",
        GREEN,
        samples.iter().map(|p| (p.end.x, p.end.y)).collect(),
    )];
    let outline = robot
        .params
        .payload
        .body
        .as_ref()
        .map(|b| b.outline_body_m.clone());
    let n = samples.len();
    for k in 0..9 {
        let Some(p) = samples.get(k * n.saturating_sub(1) / 8) else {
            continue;
        };
        let (dark, light) = colors(0);
        let mut links = Series::solid(
            &format!("links at t = {:.3} s", p.time_s),
            if k == 0 { dark } else { light },
            p.joints.iter().map(|j| (j.x, j.y)).collect(),
        );
        links.width = 3.0;
        series.push(links);
        if let (Some(o), Some(phi)) = (&outline, p.phi) {
            let (s, c) = phi.sin_cos();
            let mut pts: Vec<(f64, f64)> = o
                .iter()
                .map(|b| (p.end.x + c * b[0] - s * b[1], p.end.y + s * b[0] + c * b[1]))
                .collect();
            pts.extend(pts.first().copied());
            series.push(Series::solid(
                &format!("platform at t = {:.3} s", p.time_s),
                colors(1).0,
                pts,
            ));
        }
    }
    if let Some(p) = samples.first() {
        for i in 0..m {
            let a = robot.exit_point(i);
            series.push(Series::solid(
                &with_cable_name(robot, i, format!("cable {} at the start", i + 1)),
                colors(2 + i).1,
                vec![(a.x, a.y), (p.attachments[i].x, p.attachments[i].y)],
            ));
        }
    }
    let dots = vec![Dots {
        name: format!("cable exits A1..A{m}"),
        color: colors(2).0,
        ring: false,
        points: (0..m)
            .map(|i| (robot.exit_point(i).x, robot.exit_point(i).y))
            .collect(),
    }];
    Figure {
        scenario: name.into(),
        title: format!("{name}: the chain along its planned path (x right, y up)"),
        x_label: "x [m]".into(),
        panels: vec![Panel {
            y_label: "y [m]".into(),
            series,
            dots,
            pad_x: true,
            equal_scale: true,
            ..Panel::default()
        }],
    }
    .svg()
}

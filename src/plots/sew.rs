//! The static-equilibrium-workspace figure: the SEW map of the robot with the planned path,
//! the cable exits and the arm base, on equal scales.

use super::axes::{label, nice_step, ticks};
use super::figures::{tension_limits_n, with_cable_name};
use super::panels::{legend, Swatch};
use super::svg::{
    frame_and_titles, header, points_attr, r1, simplify, small_print, small_print_svg, title_svg, Rgb, AXIS,
    RED, TITLE_H,
};
use std::fmt::Write as _;
use taut_robot::prelude::*;
use taut_telemetry::layout::SERIES_RGB;

/// What a workspace figure shows: the base rectangle's grid of classes, the exits, the arm base
/// (if any) and the legend's words.
pub(super) struct WorkspaceView {
    pub width_m: f64,
    pub height_m: f64,
    pub nx: usize,
    pub ny: usize,
    /// Row-major from the bottom-left corner: `(x_m, y_m, class)` of each cell centre.
    pub cells: Vec<(f64, f64, SewClass)>,
    pub exits: Vec<Vector2<f64>>,
    /// The label drawn next to each exit (`A1`, or `A1 (NAME)` for a named cable).
    pub exit_names: Vec<String>,
    pub arm_base: Option<Vector2<f64>>,
    /// The legend's words for `arm_base`.
    pub base_label: String,
    pub title: String,
    pub exits_label: String,
    pub feasible_label: String,
    pub overload_label: String,
    pub slack_label: String,
    /// A rigid body drawn at poses along the path (none for a point payload).
    pub platforms: Vec<PlatformPose>,
}

/// A rigid body at one pose, in world coordinates (m): its outline, its attachment points, its
/// origin and a point along its body-frame X axis (the orientation).
pub(super) struct PlatformPose {
    pub outline: Vec<Vector2<f64>>,
    pub attachments: Vec<Vector2<f64>>,
    pub origin: Vector2<f64>,
    pub heading: Vector2<f64>,
}

/// The static equilibrium workspace with the path drawn on it (equal scales on both axes).
pub fn sew_figure(name: &str, robot: &Robot, path: &[(f64, f64)]) -> Result<String, String> {
    let (nx, ny) = (72, 112);
    let map = sew_map(robot, nx, ny);
    let (tmin, tmax) = tension_limits_n(robot);
    let m = robot.cable_count();
    let (feasible_label, overload_label, slack_label) = if robot.is_redundant() {
        (
            format!("tensions in [{tmin}, {tmax}] N hold the payload"),
            format!("only with a tension > {tmax} N"),
            format!("not even with unbounded tensions >= {tmin} N"),
        )
    } else {
        (
            format!("SEW: static tensions in ({tmin}, {tmax}] N"),
            format!("a static tension > {tmax} N"),
            format!("a static tension <= {tmin} N (slack)"),
        )
    };
    let view = WorkspaceView {
        width_m: robot.params.base.width_m,
        height_m: robot.params.base.height_m,
        nx,
        ny,
        cells: map.points.iter().map(|p| (p.x_m, p.y_m, p.class)).collect(),
        exits: (0..m).map(|i| robot.exit_point(i)).collect(),
        exit_names: (0..m)
            .map(|i| with_cable_name(robot, i, format!("A{}", i + 1)))
            .collect(),
        arm_base: robot.arm().map(|a| a.base_joint()),
        base_label: "arm base O".into(),
        title: format!("{name}: static equilibrium workspace"),
        exits_label: if m == 2 {
            "cable exits A1, A2".into()
        } else {
            format!("cable exits A1..A{m}")
        },
        feasible_label,
        overload_label,
        slack_label,
        platforms: Vec::new(),
    };
    Ok(workspace_svg(name, &view, path))
}

/// Draw a [`WorkspaceView`] with `path` on it.
pub(super) fn workspace_svg(name: &str, view: &WorkspaceView, path: &[(f64, f64)]) -> String {
    let (nx, ny) = (view.nx, view.ny);
    let (w, h) = (view.width_m, view.height_m);
    let (fw, left, right) = (560.0, 70.0, 24.0);
    let pw = fw - left - right;
    let ph = pw * h / w;
    let top = TITLE_H + 6.0;
    let px = |x: f64| left + (x + w / 2.0) / w * pw;
    let py = |y: f64| top + (h / 2.0 - y) / h * ph;
    let mut body = String::new();
    let _ = writeln!(
        body,
        r#"<g class="panel" data-x0="{}" data-x1="{}" data-y0="{}" data-y1="{}" data-left="{}" data-top="{}" data-width="{}" data-height="{}">"#,
        -w / 2.0,
        w / 2.0,
        -h / 2.0,
        h / 2.0,
        r1(left),
        r1(top),
        r1(pw),
        r1(ph)
    );
    let feasible = Rgb(198, 230, 198);
    let overload = Rgb(250, 215, 160);
    let slack = Rgb(236, 236, 236);
    let color = |c: SewClass| match c {
        SewClass::Feasible => feasible,
        SewClass::Overload => overload,
        SewClass::Slack => slack,
        _ => Rgb(200, 200, 200),
    };
    let (dx, dy) = (w / nx as f64, h / ny as f64);
    // one rectangle per run of equal cells along a row keeps the SVG small
    for iy in 0..ny {
        let mut ix = 0;
        while ix < nx {
            let c = view.cells[iy * nx + ix].2;
            let start = ix;
            while ix < nx && view.cells[iy * nx + ix].2 == c {
                ix += 1;
            }
            let (p0, p1) = (view.cells[iy * nx + start], view.cells[iy * nx + ix - 1]);
            let (xa, xb) = (px(p0.0 - dx / 2.0), px(p1.0 + dx / 2.0));
            let (ya, yb) = (py(p0.1 + dy / 2.0), py(p0.1 - dy / 2.0));
            let _ = writeln!(
                body,
                r#"<rect x="{}" y="{}" width="{}" height="{}" fill="{}"/>"#,
                r1(xa),
                r1(ya),
                r1(xb - xa + 0.3),
                r1(yb - ya + 0.3),
                color(c).hex()
            );
        }
    }
    for vertical in [true, false] {
        let (lo, hi) = if vertical {
            (-w / 2.0, w / 2.0)
        } else {
            (-h / 2.0, h / 2.0)
        };
        let (tk, dec) = ticks(lo, hi, nice_step(hi - lo, if vertical { 5.0 } else { 8.0 }));
        for t in tk {
            if vertical {
                let _ = writeln!(
                    body,
                    r#"<line x1="{0}" y1="{1}" x2="{0}" y2="{2}" stroke="{3}"/><text x="{0}" y="{4}" text-anchor="middle" font-size="11">{5}</text>"#,
                    r1(px(t)),
                    r1(top + ph),
                    r1(top + ph + 4.0),
                    AXIS.hex(),
                    r1(top + ph + 17.0),
                    label(t, dec)
                );
            } else {
                let _ = writeln!(
                    body,
                    r#"<line x1="{0}" y1="{1}" x2="{2}" y2="{1}" stroke="{3}"/><text x="{4}" y="{1}" text-anchor="end" dominant-baseline="central" font-size="11">{5}</text>"#,
                    r1(left - 4.0),
                    r1(py(t)),
                    r1(left),
                    AXIS.hex(),
                    r1(left - 6.0),
                    label(t, dec)
                );
            }
        }
    }
    let pts: Vec<(f64, f64)> = path.iter().map(|&(x, y)| (px(x), py(y))).collect();
    let _ = writeln!(
        body,
        r#"<polyline class="series" data-name="path" points="{}" fill="none" stroke="{}" stroke-width="3" stroke-linejoin="round"/>"#,
        points_attr(&simplify(&pts, 0.1)),
        Rgb::of(SERIES_RGB[0]).hex()
    );
    // the end (a small filled dot) first, the start (an open ring around it) on top: on a
    // closed path both stay visible, as the legend says
    if let (Some(a), Some(b)) = (pts.first(), pts.last()) {
        let _ = writeln!(
            body,
            r##"<circle class="path-end" cx="{}" cy="{}" r="3.5" fill="{c}"/><circle class="path-start" cx="{}" cy="{}" r="6" fill="none" stroke="{c}" stroke-width="2"/>"##,
            r1(b.0),
            r1(b.1),
            r1(a.0),
            r1(a.1),
            c = Rgb::of(SERIES_RGB[0]).hex()
        );
    }
    for (e, name) in view.exits.iter().zip(&view.exit_names) {
        let (x, y) = (px(e.x), py(e.y));
        // the label inside the plot area, towards its centre
        let (dx, anchor) = if x > left + pw / 2.0 {
            (-9.0, "end")
        } else {
            (9.0, "start")
        };
        let dy = if y < top + ph / 2.0 { 15.0 } else { -9.0 };
        let _ = writeln!(
            body,
            r#"<circle class="exit" cx="{}" cy="{}" r="5" fill="{}"/><text class="exit-label" x="{}" y="{}" text-anchor="{anchor}" font-size="12" fill="{}">{}</text>"#,
            r1(x),
            r1(y),
            RED.hex(),
            r1(x + dx),
            r1(y + dy),
            RED.hex(),
            super::svg::esc(name)
        );
    }
    let dark = Rgb(40, 40, 40);
    for p in &view.platforms {
        let outline: Vec<(f64, f64)> = p.outline.iter().map(|v| (px(v.x), py(v.y))).collect();
        let _ = writeln!(
            body,
            r#"<polygon class="platform" points="{}" fill="none" stroke="{}" stroke-width="1.5"/><line class="platform-heading" x1="{}" y1="{}" x2="{}" y2="{}" stroke="{}" stroke-width="1.5"/>"#,
            points_attr(&outline),
            dark.hex(),
            r1(px(p.origin.x)),
            r1(py(p.origin.y)),
            r1(px(p.heading.x)),
            r1(py(p.heading.y)),
            dark.hex()
        );
        for a in &p.attachments {
            let _ = writeln!(
                body,
                r#"<circle class="attachment" cx="{}" cy="{}" r="2.5" fill="{}"/>"#,
                r1(px(a.x)),
                r1(py(a.y)),
                dark.hex()
            );
        }
    }
    if let Some(o) = view.arm_base {
        let _ = writeln!(
            body,
            r##"<circle cx="{}" cy="{}" r="5" fill="#000000"/>"##,
            r1(px(o.x)),
            r1(py(o.y))
        );
    }
    frame_and_titles(&mut body, (left, top, pw, ph), "X [m]", "Y [m]", 16.0);
    // legend below the plot area, outside it
    let blue = Rgb::of(SERIES_RGB[0]);
    let mut items = vec![
        (Swatch::Line(blue, None, 3.0), "planned path".to_string()),
        (Swatch::Ring(blue), "start".to_string()),
        (Swatch::Dot(blue), "end".to_string()),
        (Swatch::Dot(RED), view.exits_label.clone()),
    ];
    if view.arm_base.is_some() {
        items.push((Swatch::Dot(Rgb(0, 0, 0)), view.base_label.clone()));
    }
    if !view.platforms.is_empty() {
        items.push((
            Swatch::Line(dark, None, 1.5),
            format!(
                "platform at {} poses: outline, body X axis from the origin",
                view.platforms.len()
            ),
        ));
        items.push((Swatch::Dot(dark), "attachment points".to_string()));
    }
    items.extend([
        (Swatch::Fill(feasible), view.feasible_label.clone()),
        (Swatch::Fill(overload), view.overload_label.clone()),
        (Swatch::Fill(slack), view.slack_label.clone()),
    ]);
    let (leg, lh) = legend(&items, left, top + ph + 46.0, pw);
    body.push_str(&leg);
    let fh = top + ph + 46.0 + lh + 24.0;
    let mut s = header(fw, fh);
    s.push_str(&title_svg(&view.title, fw));
    s.push_str(&body);
    s.push_str(&small_print_svg(&small_print(name, "m, N"), fw, fh));
    s.push_str("</svg>\n");
    s
}

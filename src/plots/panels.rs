//! Layout of the line figures: the panels stacked under the title, each with its legend above
//! it (outside the plot area), grid, ticks, clipped bands, limit lines and series; the x ticks
//! and label under the last panel, the small print at the bottom right.

use super::axes::{label, marks_shown, nice_step, ticks, x_range, y_range};
use super::model::{Band, Dots, Figure, Limit, Panel, Stroke, MIN_EQUAL_PANEL_H};
use super::svg::{
    esc, header, points_attr, r1, simplify, small_print, small_print_svg, text_w, title_svg, units_of, Rgb,
    AXIS, GRID, TITLE_H,
};
use std::fmt::Write as _;

/// Width of the line figures, px.
const W: f64 = 900.0;
/// Height of one panel's plot area, px.
const PANEL_H: f64 = 300.0;
const LEFT: f64 = 78.0;
const RIGHT: f64 = 24.0;
const LEGEND_FONT: f64 = 12.0;
const LEGEND_ROW: f64 = 18.0;
const BOTTOM: f64 = 64.0;

/// The dash pattern of a dashed series (the plan), in the plot and in the legend.
pub(super) const SERIES_DASH: &str = "7 4";

/// One legend entry: a swatch and its text.
pub(super) enum Swatch {
    /// A line: colour, dash pattern (`None`: solid), width.
    Line(Rgb, Option<&'static str>, f64),
    /// A vertical line (a mark on the x axis): its stroke.
    Vertical(Stroke),
    /// A marker: an open ring over a filled dot (the path's start and end).
    Ring(Rgb),
    Fill(Rgb),
    Dot(Rgb),
    Note,
}

/// Lay out `items` in rows from `(x, y)` within `width`; returns the SVG and the box height.
pub(super) fn legend(items: &[(Swatch, String)], x: f64, y: f64, width: f64) -> (String, f64) {
    let mut s = String::new();
    let (pad, sw, gap) = (6.0, 22.0, 16.0);
    let (mut cx, mut row) = (x + pad, 0.0);
    let mut body = String::new();
    for (sw_kind, text) in items {
        let tw = text_w(text, LEGEND_FONT);
        let iw = match sw_kind {
            Swatch::Note => tw,
            _ => sw + 5.0 + tw,
        };
        if cx > x + pad && cx + iw > x + width - pad {
            cx = x + pad;
            row += 1.0;
        }
        let cy = y + pad + LEGEND_ROW * row + LEGEND_ROW / 2.0;
        let tx = match sw_kind {
            Swatch::Line(c, dash, w) => {
                let _ = write!(
                    body,
                    r#"<line x1="{}" y1="{}" x2="{}" y2="{}" stroke="{}" stroke-width="{}"{}/>"#,
                    r1(cx),
                    r1(cy),
                    r1(cx + sw),
                    r1(cy),
                    c.hex(),
                    w,
                    dash_attr(*dash)
                );
                cx + sw + 5.0
            }
            Swatch::Vertical(st) => {
                let _ = write!(
                    body,
                    r#"<line x1="{0}" y1="{1}" x2="{0}" y2="{2}" stroke="{3}" stroke-width="{4}"{5}/>"#,
                    r1(cx + sw / 2.0),
                    r1(cy - 7.0),
                    r1(cy + 7.0),
                    st.color.hex(),
                    st.width,
                    dash_attr(st.dash)
                );
                cx + sw + 5.0
            }
            Swatch::Ring(c) => {
                let _ = write!(
                    body,
                    r##"<circle cx="{}" cy="{}" r="5" fill="#ffffff" stroke="{}" stroke-width="2"/>"##,
                    r1(cx + sw / 2.0),
                    r1(cy),
                    c.hex()
                );
                cx + sw + 5.0
            }
            Swatch::Fill(c) => {
                let _ = write!(
                    body,
                    r#"<rect x="{}" y="{}" width="{sw}" height="10" fill="{}" stroke="{}" stroke-width="0.5"/>"#,
                    r1(cx),
                    r1(cy - 5.0),
                    c.hex(),
                    AXIS.hex()
                );
                cx + sw + 5.0
            }
            Swatch::Dot(c) => {
                let _ = write!(
                    body,
                    r#"<circle cx="{}" cy="{}" r="4" fill="{}"/>"#,
                    r1(cx + sw / 2.0),
                    r1(cy),
                    c.hex()
                );
                cx + sw + 5.0
            }
            Swatch::Note => cx,
        };
        let _ = writeln!(
            body,
            r##"<text x="{}" y="{}" font-size="{LEGEND_FONT}" dominant-baseline="central"{}>{}</text>"##,
            r1(tx),
            r1(cy),
            if matches!(sw_kind, Swatch::Note) {
                r##" fill="#444" font-style="italic""##
            } else {
                ""
            },
            esc(text)
        );
        cx += iw + gap;
    }
    let h = 2.0 * pad + LEGEND_ROW * (row + 1.0);
    let _ = writeln!(
        s,
        r##"<g class="legend"><rect class="legend-box" x="{}" y="{}" width="{}" height="{}" fill="#ffffff" stroke="#bbbbbb" stroke-width="0.8"/>"##,
        r1(x),
        r1(y),
        r1(width),
        r1(h)
    );
    s.push_str(&body);
    s.push_str("</g>\n");
    (s, h)
}

impl Figure {
    /// The figure as SVG text.
    pub fn svg(&self) -> String {
        let pw = W - LEFT - RIGHT;
        let (x0, x1) = x_range(&self.panels);
        let (xticks, xdec) = ticks(x0, x1, nice_step(x1 - x0, 8.0));
        let mut body = String::new();
        let mut y = TITLE_H;
        let n = self.panels.len();
        for (k, p) in self.panels.iter().enumerate() {
            body.push_str(&self.panel_svg(k, p, (x0, x1), &xticks, xdec, &mut y, pw, k + 1 == n));
        }
        let h = y + BOTTOM;
        let mut s = header(W, h);
        s.push_str(&title_svg(&self.title, W));
        s.push_str(&body);
        let _ = writeln!(
            s,
            r#"<text x="{}" y="{}" text-anchor="middle" font-size="13">{}</text>"#,
            r1(LEFT + pw / 2.0),
            r1(y + 36.0),
            esc(&self.x_label)
        );
        let mut labels = vec![self.x_label.as_str()];
        labels.extend(self.panels.iter().map(|p| p.y_label.as_str()));
        s.push_str(&small_print_svg(
            &small_print(&self.scenario, &units_of(&labels)),
            W,
            h,
        ));
        s.push_str("</svg>\n");
        s
    }

    #[allow(clippy::too_many_arguments)]
    fn panel_svg(
        &self,
        k: usize,
        p: &Panel,
        (x0, x1): (f64, f64),
        xticks: &[f64],
        xdec: usize,
        y: &mut f64,
        pw: f64,
        last: bool,
    ) -> String {
        let mut s = String::new();
        // y range: the data, the always-shown limits, and the limits near the data
        let (mut y0, mut y1, shown) = y_range(p);
        // equal scales: the height that gives a metre of y the width of a metre of x
        let ph = if p.equal_scale {
            let h = pw * (y1 - y0) / (x1 - x0);
            if h < MIN_EQUAL_PANEL_H {
                let (mid, half) = (0.5 * (y0 + y1), 0.5 * MIN_EQUAL_PANEL_H / pw * (x1 - x0));
                (y0, y1) = (mid - half, mid + half);
                MIN_EQUAL_PANEL_H
            } else {
                h
            }
        } else {
            PANEL_H
        };
        // legend above the plot area, outside it
        let mut items: Vec<(Swatch, String)> = Vec::new();
        for b in &p.bands {
            items.push((Swatch::Fill(b.color), b.name.clone()));
        }
        for sr in &p.series {
            items.push((
                Swatch::Line(sr.color, sr.dashed.then_some(SERIES_DASH), sr.width),
                sr.name.clone(),
            ));
        }
        for d in p.dots.iter().filter(|d| !d.name.is_empty()) {
            items.push((
                if d.ring {
                    Swatch::Ring(d.color)
                } else {
                    Swatch::Dot(d.color)
                },
                d.name.clone(),
            ));
        }
        let marks = marks_shown(p, (x0, x1));
        let entry = |l: &Limit, shown: &[&Limit], swatch: Swatch| {
            if shown.iter().any(|m| std::ptr::eq(*m, l)) {
                Some((swatch, l.text()))
            } else if l.value.is_finite() {
                Some((Swatch::Note, format!("{}, off scale", l.text())))
            } else {
                None
            }
        };
        for l in &p.limits {
            items.extend(entry(
                l,
                &shown,
                Swatch::Line(l.stroke.color, l.stroke.dash, l.stroke.width),
            ));
        }
        for l in &p.marks {
            items.extend(entry(l, &marks, Swatch::Vertical(l.stroke)));
        }
        let (leg, lh) = legend(&items, LEFT, *y, pw);
        s.push_str(&leg);
        *y += lh + 6.0;
        let top = *y;
        let px = |x: f64| LEFT + (x - x0) / (x1 - x0) * pw;
        let py = |v: f64| top + (y1 - v) / (y1 - y0) * ph;
        let _ = writeln!(
            s,
            r#"<g class="panel" data-x0="{x0}" data-x1="{x1}" data-y0="{y0}" data-y1="{y1}" data-left="{}" data-top="{}" data-width="{}" data-height="{}">"#,
            r1(LEFT),
            r1(top),
            r1(pw),
            r1(ph)
        );
        let _ = writeln!(
            s,
            r#"<clipPath id="clip{k}"><rect x="{}" y="{}" width="{}" height="{}"/></clipPath>"#,
            r1(LEFT),
            r1(top),
            r1(pw),
            r1(ph)
        );
        // grid and ticks
        let (yticks, ydec) = ticks(y0, y1, nice_step(y1 - y0, 6.0));
        for &t in &yticks {
            let v = py(t);
            let _ = writeln!(
                s,
                r#"<line x1="{}" y1="{}" x2="{}" y2="{}" stroke="{}" stroke-width="1"/><text x="{}" y="{}" text-anchor="end" dominant-baseline="central" font-size="11">{}</text>"#,
                r1(LEFT),
                r1(v),
                r1(LEFT + pw),
                r1(v),
                GRID.hex(),
                r1(LEFT - 6.0),
                r1(v),
                label(t, ydec)
            );
        }
        for &t in xticks {
            let u = px(t);
            let _ = write!(
                s,
                r#"<line x1="{}" y1="{}" x2="{}" y2="{}" stroke="{}" stroke-width="1"/>"#,
                r1(u),
                r1(top),
                r1(u),
                r1(top + ph),
                GRID.hex()
            );
            if last {
                let _ = write!(
                    s,
                    r#"<text x="{}" y="{}" text-anchor="middle" font-size="11">{}</text>"#,
                    r1(u),
                    r1(top + ph + 16.0),
                    label(t, xdec)
                );
            }
            s.push('\n');
        }
        let _ = writeln!(
            s,
            r#"<text x="16" y="{}" text-anchor="middle" font-size="13" transform="rotate(-90 16 {})">{}</text>"#,
            r1(top + ph / 2.0),
            r1(top + ph / 2.0),
            esc(&p.y_label)
        );
        let _ = writeln!(s, r#"<g clip-path="url(#clip{k})">"#);
        for b in &p.bands {
            s.push_str(&band_svg(b, &px, &py));
        }
        for l in &shown {
            let v = py(l.value);
            s.push_str(&rule("limit", l, (LEFT, v), (LEFT + pw, v)));
        }
        for l in &marks {
            let u = px(l.value);
            s.push_str(&rule("mark", l, (u, top), (u, top + ph)));
        }
        for sr in &p.series {
            let pts: Vec<(f64, f64)> = sr
                .points
                .iter()
                .filter(|q| q.0.is_finite() && q.1.is_finite())
                .map(|&(a, b)| (px(a), py(b)))
                .collect();
            let pts = simplify(&pts, 0.1);
            let _ = writeln!(
                s,
                r#"<polyline class="series" data-name="{}" points="{}" fill="none" stroke="{}" stroke-width="{}" stroke-linejoin="round"{}/>"#,
                esc(&sr.name),
                points_attr(&pts),
                sr.color.hex(),
                sr.width,
                dash_attr(sr.dashed.then_some(SERIES_DASH))
            );
        }
        for d in &p.dots {
            s.push_str(&dots_svg(d, &px, &py));
        }
        s.push_str("</g>\n");
        let _ = writeln!(
            s,
            r#"<rect class="plot-area" x="{}" y="{}" width="{}" height="{}" fill="none" stroke="{}" stroke-width="1"/>"#,
            r1(LEFT),
            r1(top),
            r1(pw),
            r1(ph),
            AXIS.hex()
        );
        s.push_str("</g>\n");
        *y = top + ph + if last { 0.0 } else { 14.0 };
        s
    }
}

/// ` stroke-dasharray="..."` for a dash pattern, nothing for a solid line.
fn dash_attr(dash: Option<&str>) -> String {
    dash.map_or_else(String::new, |d| format!(r#" stroke-dasharray="{d}""#))
}

/// A reference line of class `class` (`limit`: horizontal, `mark`: vertical) from `a` to `b`.
fn rule(class: &str, l: &Limit, a: (f64, f64), b: (f64, f64)) -> String {
    format!(
        "<line class=\"{class}\" data-name=\"{}\" data-value=\"{}\" x1=\"{}\" y1=\"{}\" x2=\"{}\" y2=\"{}\" stroke=\"{}\" stroke-width=\"{}\"{}/>\n",
        esc(&l.name),
        l.value,
        r1(a.0),
        r1(a.1),
        r1(b.0),
        r1(b.1),
        l.stroke.color.hex(),
        l.stroke.width,
        dash_attr(l.stroke.dash)
    )
}

/// The markers of `d`, each a `circle` of class `dot` with its data coordinates.
fn dots_svg(d: &Dots, px: &dyn Fn(f64) -> f64, py: &dyn Fn(f64) -> f64) -> String {
    let mut s = String::new();
    for &(x, y) in d.points.iter().filter(|q| q.0.is_finite() && q.1.is_finite()) {
        let paint = if d.ring {
            format!(r#"r="6" fill="none" stroke="{}" stroke-width="2""#, d.color.hex())
        } else {
            format!(r#"r="3.5" fill="{}""#, d.color.hex())
        };
        let _ = writeln!(
            s,
            r#"<circle class="dot" data-name="{}" data-x="{x}" data-y="{y}" cx="{}" cy="{}" {paint}/>"#,
            esc(&d.name),
            r1(px(x)),
            r1(py(y))
        );
    }
    s
}

/// The band of `b`: per pixel column the minimum and maximum of its values, as one polygon.
fn band_svg(b: &Band, px: &dyn Fn(f64) -> f64, py: &dyn Fn(f64) -> f64) -> String {
    let mut cols: Vec<(f64, f64, f64)> = Vec::new(); // (column x, min y, max y) in px
    for &(x, v) in &b.points {
        if !(x.is_finite() && v.is_finite()) {
            continue;
        }
        let (cx, cy) = (px(x).round(), py(v));
        match cols.last_mut() {
            Some(c) if c.0 == cx => {
                c.1 = c.1.min(cy);
                c.2 = c.2.max(cy);
            }
            _ => cols.push((cx, cy, cy)),
        }
    }
    let mut pts: Vec<(f64, f64)> = cols.iter().map(|c| (c.0, c.1 - 0.5)).collect();
    pts.extend(cols.iter().rev().map(|c| (c.0, c.2 + 0.5)));
    format!(
        "<polygon class=\"band\" data-name=\"{}\" points=\"{}\" fill=\"{}\" fill-opacity=\"0.75\" stroke=\"none\"/>\n",
        esc(&b.name),
        points_attr(&pts),
        b.color.hex()
    )
}

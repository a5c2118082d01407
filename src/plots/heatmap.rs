//! A heat map: one cell per run of a two-key grid sweep, coloured by an output on a scale drawn
//! beside it (with the output's unit); a red ring on each run that failed its checks, a grey cell
//! where a run could not run. Cells carry their key values and value as `data-*` attributes.

use super::axes::{label, nice_step, ticks};
use super::panels::{legend, Swatch};
use super::svg::{
    esc, frame_and_titles, header, r1, small_print, small_print_svg, text_w, title_svg, units_of, Rgb, AXIS,
    RED, TITLE_H,
};
use std::fmt::Write as _;

/// The colour scale: viridis at five stops, interpolated linearly in sRGB.
const STOPS: [[f64; 3]; 5] = [
    [68.0, 1.0, 84.0],
    [59.0, 82.0, 139.0],
    [33.0, 145.0, 140.0],
    [94.0, 201.0, 98.0],
    [253.0, 231.0, 37.0],
];
const NOT_RUN_FILL: Rgb = Rgb(190, 190, 190);
/// The name of the failing runs' markers (the heat map's rings, the response figures' too).
pub const FAILED: &str = "failed its checks";
/// The name of the marks (1-D) and cells (2-D) of runs that could not run.
pub const NOT_RUN: &str = "could not run";

/// The colour of `t` in [0, 1] on the scale.
pub(super) fn ramp(t: f64) -> Rgb {
    let t = if t.is_finite() { t.clamp(0.0, 1.0) } else { 0.0 };
    let u = t * (STOPS.len() - 1) as f64;
    let k = (u.floor() as usize).min(STOPS.len() - 2);
    let f = u - k as f64;
    let c = |i: usize| (STOPS[k][i] + f * (STOPS[k + 1][i] - STOPS[k][i])).round() as u8;
    Rgb(c(0), c(1), c(2))
}

/// A heat map over two keys.
#[derive(Debug, Clone)]
pub struct HeatMap {
    pub scenario: String,
    pub title: String,
    pub x_label: String,
    pub y_label: String,
    /// What the colour shows, with its unit in brackets.
    pub value_label: String,
    /// `(x, y, value, failed its checks)` of each run; value `None`: it could not run.
    pub cells: Vec<(f64, f64, Option<f64>, bool)>,
}

/// The sorted distinct values of `v`, and the edges of the cells around them (halfway between
/// neighbours; a lone value gets a cell of 20 % of its size, or of width 1 at 0).
fn edges(v: impl Iterator<Item = f64>) -> (Vec<f64>, Vec<f64>) {
    let mut u: Vec<f64> = v.filter(|x| x.is_finite()).collect();
    u.sort_by(f64::total_cmp);
    u.dedup();
    if u.is_empty() {
        return (u, vec![0.0, 1.0]);
    }
    let mut e = Vec::with_capacity(u.len() + 1);
    let half = |a: f64, b: f64| 0.5 * (b - a);
    let first = if u.len() > 1 {
        half(u[0], u[1])
    } else {
        if u[0] == 0.0 {
            0.5
        } else {
            0.1 * u[0].abs()
        }
    };
    e.push(u[0] - first);
    for w in u.windows(2) {
        e.push(0.5 * (w[0] + w[1]));
    }
    let last = if u.len() > 1 {
        half(u[u.len() - 2], u[u.len() - 1])
    } else {
        first
    };
    e.push(u[u.len() - 1] + last);
    (u, e)
}

impl HeatMap {
    /// The heat map as SVG text.
    pub fn svg(&self) -> Result<String, String> {
        let (xs, xe) = edges(self.cells.iter().map(|c| c.0));
        let (ys, ye) = edges(self.cells.iter().map(|c| c.1));
        let (x0, x1, y0, y1) = (xe[0], xe[xe.len() - 1], ye[0], ye[ye.len() - 1]);
        let values = || self.cells.iter().filter_map(|c| c.2).filter(|v| v.is_finite());
        let (mut lo, mut hi) = values().fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), v| {
            (a.min(v), b.max(v))
        });
        if lo > hi {
            (lo, hi) = (0.0, 1.0);
        } else if lo == hi {
            // one value: a scale of width 1 around it (or 10 % of it, when larger)
            let d = (0.05 * lo.abs()).max(0.5);
            (lo, hi) = (lo - d, hi + d);
        }
        let (left, pw, ph) = (90.0, 480.0, 400.0);
        let top = TITLE_H + 6.0;
        let px = |x: f64| left + (x - x0) / (x1 - x0) * pw;
        let py = |y: f64| top + (y1 - y) / (y1 - y0) * ph;
        let mut body = String::new();
        let _ = writeln!(
            body,
            r#"<g class="panel" data-x0="{x0}" data-x1="{x1}" data-y0="{y0}" data-y1="{y1}" data-left="{}" data-top="{}" data-width="{}" data-height="{}">"#,
            r1(left),
            r1(top),
            r1(pw),
            r1(ph)
        );
        let find = |u: &[f64], v: f64| u.iter().position(|&w| w == v);
        let mut rings = String::new();
        for &(x, y, v, failed) in &self.cells {
            let (Some(i), Some(j)) = (find(&xs, x), find(&ys, y)) else {
                continue;
            };
            let (xa, xb, ya, yb) = (px(xe[i]), px(xe[i + 1]), py(ye[j + 1]), py(ye[j]));
            let (fill, value) = match v {
                Some(v) if v.is_finite() => (ramp((v - lo) / (hi - lo)), v.to_string()),
                _ => (NOT_RUN_FILL, String::new()),
            };
            let _ = writeln!(
                body,
                r#"<rect class="cell" data-x="{x}" data-y="{y}" data-value="{value}" x="{}" y="{}" width="{}" height="{}" fill="{}" stroke="{}" stroke-width="0.5"/>"#,
                r1(xa),
                r1(ya),
                r1(xb - xa),
                r1(yb - ya),
                fill.hex(),
                Rgb(255, 255, 255).hex()
            );
            if failed {
                let rad = (0.35 * (xb - xa).min(yb - ya)).clamp(2.5, 8.0);
                let _ = writeln!(
                    rings,
                    r#"<circle class="dot" data-name="{}" data-x="{x}" data-y="{y}" cx="{}" cy="{}" r="{}" fill="none" stroke="{}" stroke-width="2"/>"#,
                    FAILED,
                    r1(0.5 * (xa + xb)),
                    r1(0.5 * (ya + yb)),
                    r1(rad),
                    RED.hex()
                );
            }
        }
        body.push_str(&rings);
        let (xt, xdec) = ticks(x0, x1, nice_step(x1 - x0, 6.0));
        for t in xt {
            let _ = writeln!(
                body,
                r#"<line x1="{0}" y1="{1}" x2="{0}" y2="{2}" stroke="{3}"/><text x="{0}" y="{4}" text-anchor="middle" font-size="11">{5}</text>"#,
                r1(px(t)),
                r1(top + ph),
                r1(top + ph + 4.0),
                AXIS.hex(),
                r1(top + ph + 17.0),
                label(t, xdec)
            );
        }
        let (yt, ydec) = ticks(y0, y1, nice_step(y1 - y0, 6.0));
        for t in yt {
            let _ = writeln!(
                body,
                r#"<line x1="{0}" y1="{1}" x2="{2}" y2="{1}" stroke="{3}"/><text x="{4}" y="{1}" text-anchor="end" dominant-baseline="central" font-size="11">{5}</text>"#,
                r1(left - 4.0),
                r1(py(t)),
                r1(left),
                AXIS.hex(),
                r1(left - 6.0),
                label(t, ydec)
            );
        }
        frame_and_titles(&mut body, (left, top, pw, ph), &self.x_label, &self.y_label, 18.0);
        let (bar, right) = self.color_bar(left + pw + 28.0, top, ph, (lo, hi));
        body.push_str(&bar);
        let fw = (right + 16.0).max(760.0).ceil();
        // legend below the plot area, outside it
        let mut items = vec![(Swatch::Note, "each cell one run".to_string())];
        if self.cells.iter().any(|c| c.3) {
            items.push((Swatch::Ring(RED), FAILED.to_string()));
        }
        if self.cells.iter().any(|c| c.2.is_none_or(|v| !v.is_finite())) {
            items.push((Swatch::Fill(NOT_RUN_FILL), NOT_RUN.to_string()));
        }
        let (leg, lh) = legend(&items, left, top + ph + 46.0, pw);
        body.push_str(&leg);
        let fh = top + ph + 46.0 + lh + 24.0;
        let mut s = header(fw, fh);
        s.push_str(&title_svg(&self.title, fw));
        s.push_str(&body);
        let labels = [
            self.x_label.as_str(),
            self.y_label.as_str(),
            self.value_label.as_str(),
        ];
        s.push_str(&small_print_svg(
            &small_print(&self.scenario, &units_of(&labels)),
            fw,
            fh,
        ));
        s.push_str("</svg>\n");
        Ok(s)
    }

    /// The colour scale at `x`, from `top` over `h` px: `lo` at the bottom, `hi` at the top,
    /// ticked, labelled with the value and its unit; and its right edge, px.
    fn color_bar(&self, x: f64, top: f64, h: f64, (lo, hi): (f64, f64)) -> (String, f64) {
        let (w, steps) = (16.0, 48);
        let mut s = String::new();
        let _ = writeln!(
            s,
            r#"<g class="colorbar" data-lo="{lo}" data-hi="{hi}" data-left="{}" data-top="{}" data-width="{w}" data-height="{}">"#,
            r1(x),
            r1(top),
            r1(h)
        );
        for k in 0..steps {
            let t = (k as f64 + 0.5) / steps as f64;
            let _ = writeln!(
                s,
                r#"<rect x="{}" y="{}" width="{w}" height="{}" fill="{}"/>"#,
                r1(x),
                r1(top + h * (1.0 - (k + 1) as f64 / steps as f64)),
                r1(h / steps as f64 + 0.3),
                ramp(t).hex()
            );
        }
        let _ = writeln!(
            s,
            r#"<rect x="{}" y="{}" width="{w}" height="{}" fill="none" stroke="{}"/>"#,
            r1(x),
            r1(top),
            r1(h),
            AXIS.hex()
        );
        let (tk, dec) = ticks(lo, hi, nice_step(hi - lo, 6.0));
        let widest = tk
            .iter()
            .map(|&t| text_w(&label(t, dec), 11.0))
            .fold(0.0, f64::max);
        for t in tk {
            let y = top + (hi - t) / (hi - lo) * h;
            let _ = writeln!(
                s,
                r#"<line x1="{0}" y1="{1}" x2="{2}" y2="{1}" stroke="{3}"/><text x="{4}" y="{1}" dominant-baseline="central" font-size="11">{5}</text>"#,
                r1(x + w),
                r1(y),
                r1(x + w + 4.0),
                AXIS.hex(),
                r1(x + w + 6.0),
                label(t, dec)
            );
        }
        let lx = r1(x + w + 6.0 + widest + 14.0);
        let _ = writeln!(
            s,
            r#"<text class="colorbar-label" x="{lx}" y="{0}" text-anchor="middle" font-size="13" transform="rotate(-90 {lx} {0})">{1}</text></g>"#,
            r1(top + h / 2.0),
            esc(&self.value_label)
        );
        (s, lx + 8.0)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_scale_runs_through_its_stops_and_cells_surround_their_values() {
        assert_eq!(ramp(0.0), Rgb(68, 1, 84));
        assert_eq!(ramp(1.0), Rgb(253, 231, 37));
        assert_eq!(ramp(0.5), Rgb(33, 145, 140));
        let (u, e) = edges([2.0, 1.0, 3.0, 2.0].into_iter());
        assert_eq!(u, [1.0, 2.0, 3.0]);
        assert_eq!(e, [0.5, 1.5, 2.5, 3.5]);
        let (_, e) = edges([400.0].into_iter());
        assert!(e[0] < 400.0 && e[1] > 400.0);
    }
}

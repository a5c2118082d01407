//! The SVG writer: colours, numbers with one decimal, escaped text, polylines (simplified to
//! sub-pixel tolerance), the frame of a figure (header, title, small print) and its date.

use std::fmt::Write as _;
use taut_telemetry::layout::{LIMIT_RGB, PLANNED_RGB, SERIES_RGB};

/// Height of the title band at the top of every figure, px.
pub(super) const TITLE_H: f64 = 34.0;
pub(super) const GREEN: Rgb = Rgb(44, 160, 44);
pub(super) const GRID: Rgb = Rgb(232, 232, 232);
pub(super) const AXIS: Rgb = Rgb(90, 90, 90);

/// An sRGB colour.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Rgb(pub u8, pub u8, pub u8);

impl Rgb {
    pub(super) fn hex(self) -> String {
        format!("#{:02x}{:02x}{:02x}", self.0, self.1, self.2)
    }
    pub(super) const fn of(c: [u8; 3]) -> Rgb {
        Rgb(c[0], c[1], c[2])
    }
}

pub(super) const RED: Rgb = Rgb::of(LIMIT_RGB);

/// Actual (solid, dark) and planned (dashed, light) colour of cable or axis `i` (0 to 3, then
/// repeating).
pub(super) fn colors(i: usize) -> (Rgb, Rgb) {
    let i = i % SERIES_RGB.len();
    (Rgb::of(SERIES_RGB[i]), Rgb::of(PLANNED_RGB[i]))
}

/// Round to one decimal (sub-pixel precision: smooth curves stay smooth).
pub(super) fn r1(v: f64) -> f64 {
    let r = (v * 10.0).round() / 10.0;
    if r == 0.0 {
        0.0
    } else {
        r
    }
}

pub(super) fn esc(s: &str) -> String {
    s.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
        .replace('"', "&quot;")
}

/// Width of `s` in the sans-serif font at `size` px (an upper estimate: 0.62 em per character).
pub(super) fn text_w(s: &str, size: f64) -> f64 {
    0.62 * size * s.chars().count() as f64
}

/// Indices kept by Ramer-Douglas-Peucker at tolerance `eps` (px): the polyline stays within
/// `eps` of every dropped vertex.
pub(super) fn simplify(p: &[(f64, f64)], eps: f64) -> Vec<(f64, f64)> {
    if p.len() < 3 {
        return p.to_vec();
    }
    let mut keep = vec![false; p.len()];
    keep[0] = true;
    keep[p.len() - 1] = true;
    let mut stack = vec![(0usize, p.len() - 1)];
    while let Some((a, b)) = stack.pop() {
        if b <= a + 1 {
            continue;
        }
        let (ax, ay) = p[a];
        let (dx, dy) = (p[b].0 - ax, p[b].1 - ay);
        let len = (dx * dx + dy * dy).sqrt();
        let (mut worst, mut at) = (0.0, a);
        for (i, q) in p.iter().enumerate().take(b).skip(a + 1) {
            let d = if len > 0.0 {
                ((q.0 - ax) * dy - (q.1 - ay) * dx).abs() / len
            } else {
                ((q.0 - ax).powi(2) + (q.1 - ay).powi(2)).sqrt()
            };
            if d > worst {
                worst = d;
                at = i;
            }
        }
        if worst > eps {
            keep[at] = true;
            stack.push((a, at));
            stack.push((at, b));
        }
    }
    p.iter().zip(keep).filter(|(_, k)| *k).map(|(q, _)| *q).collect()
}

pub(super) fn points_attr(p: &[(f64, f64)]) -> String {
    let mut s = String::with_capacity(12 * p.len());
    for (i, (x, y)) in p.iter().enumerate() {
        if i > 0 {
            s.push(' ');
        }
        let _ = write!(s, "{},{}", r1(*x), r1(*y));
    }
    s
}

/// Today's date (UTC) as `YYYY-MM-DD`, or that of `SOURCE_DATE_EPOCH` (seconds) when set.
pub fn today() -> String {
    let secs = std::env::var("SOURCE_DATE_EPOCH")
        .ok()
        .and_then(|s| s.trim().parse::<i64>().ok())
        .unwrap_or_else(|| {
            std::time::SystemTime::now()
                .duration_since(std::time::UNIX_EPOCH)
                .map(|d| d.as_secs() as i64)
                .unwrap_or(0)
        });
    civil_date(secs)
}

/// The UTC date `YYYY-MM-DD` of `secs` seconds after 1970-01-01T00:00Z.
fn civil_date(secs: i64) -> String {
    // days since 1970-01-01 to the proleptic Gregorian calendar (H. Hinnant's civil_from_days)
    let z = secs.div_euclid(86_400) + 719_468;
    let era = z.div_euclid(146_097);
    let doe = z - era * 146_097;
    let yoe = (doe - doe / 1460 + doe / 36_524 - doe / 146_096) / 365;
    let doy = doe - (365 * yoe + yoe / 4 - yoe / 100);
    let mp = (5 * doy + 2) / 153;
    let d = doy - (153 * mp + 2) / 5 + 1;
    let m = if mp < 10 { mp + 3 } else { mp - 9 };
    let y = yoe + era * 400 + i64::from(m <= 2);
    format!("{y:04}-{m:02}-{d:02}")
}

/// The small print of every figure: scenario, units (when the labels name any), taut version,
/// date.
pub(super) fn small_print(scenario: &str, units: &str) -> String {
    let units = if units.is_empty() {
        String::new()
    } else {
        format!(" · units: {units}")
    };
    format!(
        "scenario {scenario}{units} · taut {} · {}",
        env!("CARGO_PKG_VERSION"),
        today()
    )
}

/// The units named in brackets in `labels`, deduplicated, in order.
pub(super) fn units_of(labels: &[&str]) -> String {
    let mut u: Vec<String> = Vec::new();
    for l in labels {
        if let (Some(a), Some(b)) = (l.find('['), l.rfind(']')) {
            if a < b && !u.iter().any(|x| x == &l[a + 1..b]) {
                u.push(l[a + 1..b].to_string());
            }
        }
    }
    u.join(", ")
}

pub(super) fn header(w: f64, h: f64) -> String {
    format!(
        "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"{w}\" height=\"{h}\" viewBox=\"0 0 {w} {h}\" \
         font-family=\"DejaVu Sans, Verdana, Arial, sans-serif\">\n<rect width=\"{w}\" height=\"{h}\" fill=\"#ffffff\"/>\n"
    )
}

pub(super) fn title_svg(title: &str, w: f64) -> String {
    format!(
        "<text class=\"title\" x=\"{}\" y=\"22\" text-anchor=\"middle\" font-size=\"16\">{}</text>\n",
        r1(w / 2.0),
        esc(title)
    )
}

pub(super) fn small_print_svg(text: &str, w: f64, h: f64) -> String {
    format!(
        "<text class=\"smallprint\" x=\"{}\" y=\"{}\" text-anchor=\"end\" font-size=\"10\" fill=\"#777777\">{}</text>\n",
        r1(w - 8.0),
        r1(h - 6.0),
        esc(text)
    )
}

/// The plot area's frame (closing the plot group) and the axis titles under and left of it; the
/// Y title is centred at `y_title_x` and turned upright.
pub(super) fn frame_and_titles(
    body: &mut String,
    (left, top, pw, ph): (f64, f64, f64, f64),
    x_title: &str,
    y_title: &str,
    y_title_x: f64,
) {
    let _ = writeln!(
        body,
        r#"<rect class="plot-area" x="{}" y="{}" width="{}" height="{}" fill="none" stroke="{}"/></g>"#,
        r1(left),
        r1(top),
        r1(pw),
        r1(ph),
        AXIS.hex()
    );
    let _ = writeln!(
        body,
        r#"<text x="{}" y="{}" text-anchor="middle" font-size="13">{}</text><text x="{y_title_x}" y="{}" text-anchor="middle" font-size="13" transform="rotate(-90 {y_title_x} {})">{}</text>"#,
        r1(left + pw / 2.0),
        r1(top + ph + 34.0),
        esc(x_title),
        r1(top + ph / 2.0),
        r1(top + ph / 2.0),
        esc(y_title)
    );
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn simplify_keeps_every_point_within_tolerance() {
        // a parabola: every dropped vertex lies within eps of the kept polyline (checked by
        // the distance to each kept segment, an independent route from the RDP recursion)
        let p: Vec<(f64, f64)> = (0..500)
            .map(|i| (i as f64, (i as f64 - 250.0).powi(2) / 300.0))
            .collect();
        let k = simplify(&p, 0.1);
        assert!(k.len() < 120, "{}", k.len());
        for q in &p {
            let d = k
                .windows(2)
                .map(|w| {
                    let (a, b) = (w[0], w[1]);
                    let (dx, dy) = (b.0 - a.0, b.1 - a.1);
                    let t = (((q.0 - a.0) * dx + (q.1 - a.1) * dy) / (dx * dx + dy * dy)).clamp(0.0, 1.0);
                    ((q.0 - a.0 - t * dx).powi(2) + (q.1 - a.1 - t * dy).powi(2)).sqrt()
                })
                .fold(f64::INFINITY, f64::min);
            assert!(d <= 0.1 + 1e-12, "{q:?}: {d}");
        }
    }

    #[test]
    fn civil_date_of_known_epochs() {
        // 2000-03-01 is day 11017 after 1970-01-01; 2026-12-15 is day 20802
        let d = civil_date;
        assert_eq!(d(0), "1970-01-01");
        assert_eq!(d(11_017 * 86_400), "2000-03-01");
        assert_eq!(d(20_802 * 86_400 + 3600), "2026-12-15");
        assert_eq!(d(-86_400), "1969-12-31");
    }
}

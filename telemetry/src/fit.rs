//! Where a plot's legend goes: the corner its data leaves free, and the y range that keeps the
//! legend off the data (the viewer draws a legend inside the plot, over whatever lies there).

use crate::extent::Extent;
use re_sdk_types::blueprint::components::Corner2D;

/// Nominal size of a plot area in a 1600 x 900 px window, px (width, height): the grid's plots
/// (two columns, three rows) and the full-width plots of the other tabs (three rows).
pub const GRID_PLOT_PX: (f64, f64) = (430.0, 205.0);
pub const WIDE_PLOT_PX: (f64, f64) = (900.0, 205.0);
/// Height of one legend row and the legend's padding, px; width of a character and of the
/// swatch with padding, px (egui's legend at its default font).
pub const LEGEND_ROW_PX: f64 = 21.0;
pub const LEGEND_PAD_PX: f64 = 12.0;
pub const LEGEND_CHAR_PX: f64 = 7.0;
pub const LEGEND_SWATCH_PX: f64 = 34.0;
/// The largest part of a plot's height a legend may take; above, it is hidden.
pub const LEGEND_MAX_HEIGHT: f64 = 0.6;
/// Margin of a fitted y axis beyond the data, and the gap kept between data and legend, as
/// parts of the data's range.
pub const Y_MARGIN: f64 = 0.05;
pub const LEGEND_GAP: f64 = 0.03;

/// A corner of a plot.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Corner {
    RightTop,
    LeftTop,
    RightBottom,
    LeftBottom,
}

impl Corner {
    pub const ALL: [Corner; 4] = [
        Corner::RightTop,
        Corner::LeftTop,
        Corner::RightBottom,
        Corner::LeftBottom,
    ];
    pub fn is_top(self) -> bool {
        matches!(self, Corner::RightTop | Corner::LeftTop)
    }
    pub fn is_right(self) -> bool {
        matches!(self, Corner::RightTop | Corner::RightBottom)
    }
    pub(crate) fn component(self) -> Corner2D {
        match self {
            Corner::RightTop => Corner2D::RightTop,
            Corner::LeftTop => Corner2D::LeftTop,
            Corner::RightBottom => Corner2D::RightBottom,
            Corner::LeftBottom => Corner2D::LeftBottom,
        }
    }
}

/// Where a plot's legend goes and the y range that keeps it off the data.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Fit {
    pub corner: Corner,
    /// `None`: the viewer's automatic range.
    pub range: Option<[f64; 2]>,
    pub legend_visible: bool,
}

/// The legend's size as parts of a plot of `plot_px`: (width, height).
pub fn legend_fraction(entries: &[String], plot_px: (f64, f64)) -> (f64, f64) {
    let chars = entries.iter().map(|e| e.chars().count()).max().unwrap_or(0) as f64;
    let w = LEGEND_SWATCH_PX + LEGEND_CHAR_PX * chars;
    let h = LEGEND_PAD_PX + LEGEND_ROW_PX * entries.len() as f64;
    (w / plot_px.0, h / plot_px.1)
}

/// Fold of `(lo, hi)` pairs.
fn union(a: Option<(f64, f64)>, b: Option<(f64, f64)>) -> Option<(f64, f64)> {
    match (a, b) {
        (Some(a), Some(b)) => Some((a.0.min(b.0), a.1.max(b.1))),
        (a, None) => a,
        (None, b) => b,
    }
}

/// The legend's corner and the y range of a plot of `plot_px` showing `data` and the constant
/// `lines` (limits drawn across it) with the legend `entries`: for each corner, the smallest
/// range holding the data (with [`Y_MARGIN`]) in which the data under the legend's columns (its
/// width, at that side of the x axis) stays out of the legend's rows (with [`LEGEND_GAP`]); the
/// corner whose range is smallest wins, the first of [`Corner::ALL`] on a tie. Without data the
/// range is the viewer's.
pub fn fit(data: &[&Extent], lines: &[f64], entries: &[String], plot_px: (f64, f64)) -> Fit {
    let (fw, fh) = legend_fraction(entries, plot_px);
    let visible = !entries.is_empty() && fh <= LEGEND_MAX_HEIGHT && fw <= 0.7;
    let auto = Fit {
        corner: Corner::RightTop,
        range: None,
        legend_visible: visible,
    };
    let lines = lines
        .iter()
        .filter(|v| v.is_finite())
        .fold(None, |acc, v| union(acc, Some((*v, *v))));
    let span_x = data.iter().fold(None, |acc, e| union(acc, e.x_span()));
    let range = data.iter().fold(lines, |acc, e| union(acc, e.range()));
    let (Some((lo, hi)), Some((x0, x1))) = (range, span_x) else {
        return auto;
    };
    let window = |a: f64, b: f64| data.iter().fold(lines, |acc, e| union(acc, e.window(a, b)));
    let span = if hi > lo { hi - lo } else { lo.abs().max(1e-9) };
    let (a0, b0) = (lo - Y_MARGIN * span, hi + Y_MARGIN * span);
    if !visible {
        return Fit {
            range: Some([a0, b0]),
            ..auto
        };
    }
    let cols = fw * (x1 - x0);
    let mut best: Option<(f64, Fit)> = None;
    for corner in Corner::ALL {
        let under = if corner.is_right() {
            window(x1 - cols, x1)
        } else {
            window(x0, x0 + cols)
        };
        let (a, b) = match under {
            None => (a0, b0),
            // the legend covers the top fh of [a, b]: the data under it ends below b - fh (b - a)
            Some((_, wh)) if corner.is_top() => (a0, b0.max((wh + LEGEND_GAP * span - fh * a0) / (1.0 - fh))),
            Some((wl, _)) => (a0.min((wl - LEGEND_GAP * span - fh * b0) / (1.0 - fh)), b0),
        };
        let cand = Fit {
            corner,
            range: Some([a, b]),
            legend_visible: true,
        };
        if best.as_ref().is_none_or(|(w, _)| b - a < *w - 1e-12 * span) {
            best = Some((b - a, cand));
        }
    }
    best.map_or(auto, |b| b.1)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The legend's box in data units for `f` on a plot of `plot_px` over `x0..x1`:
    /// `(xa, xb, ya, yb)`.
    fn legend_box(
        f: &Fit,
        entries: &[String],
        plot_px: (f64, f64),
        (x0, x1): (f64, f64),
    ) -> (f64, f64, f64, f64) {
        let (fw, fh) = legend_fraction(entries, plot_px);
        let [a, b] = f.range.unwrap();
        let (xa, xb) = if f.corner.is_right() {
            (x1 - fw * (x1 - x0), x1)
        } else {
            (x0, x0 + fw * (x1 - x0))
        };
        let (ya, yb) = if f.corner.is_top() {
            (b - fh * (b - a), b)
        } else {
            (a, a + fh * (b - a))
        };
        (xa, xb, ya, yb)
    }

    fn samples(f: impl Fn(f64) -> Vec<f64>) -> Vec<(f64, Vec<f64>)> {
        (0..=1500).map(|k| k as f64 * 1e-3).map(|t| (t, f(t))).collect()
    }

    /// Every sample lies in the range and none under the legend (checked on the samples, not on
    /// the extent the fit reads).
    fn check(name: &str, data: &[(f64, Vec<f64>)], entries: &[String], px: (f64, f64)) -> Fit {
        let mut e = Extent::new(1e-3);
        for (t, v) in data {
            e.push(*t, v.iter().copied());
        }
        let f = fit(&[&e], &[], entries, px);
        assert!(f.legend_visible, "{name}: legend shown");
        let [a, b] = f.range.unwrap();
        let (xa, xb, ya, yb) = legend_box(&f, entries, px, (0.0, 1.5));
        for (t, v) in data {
            for y in v {
                assert!(*y >= a && *y <= b, "{name}: {y} outside [{a}, {b}]");
                let under = *t >= xa && *t <= xb && *y >= ya && *y <= yb;
                assert!(
                    !under,
                    "{name}: ({t}, {y}) under the legend {:?} at {:?}",
                    (xa, xb, ya, yb),
                    f.corner
                );
            }
        }
        f
    }

    fn names(n: usize) -> Vec<String> {
        (0..n).map(|i| format!("tension {} planned [N]", i + 1)).collect()
    }

    #[test]
    fn legends_stay_off_the_data() {
        let px = GRID_PLOT_PX;
        // a rise from 0 to 1 (a position): the top right and bottom left are taken
        let rise = samples(|t| vec![(t / 1.5).min(1.0), 0.5 * (t / 1.5)]);
        let f = check("rise", &rise, &names(3), px);
        assert!(
            matches!(f.corner, Corner::LeftTop | Corner::RightBottom),
            "{:?}",
            f.corner
        );
        // a free corner needs no widening: the range is the data's with its margin
        let [a, b] = f.range.unwrap();
        assert!(b - a <= 1.0 * (1.0 + 2.0 * Y_MARGIN) + 1e-9, "{a} {b}");
        // noise filling the whole plot: the range widens to make room
        let noise = samples(|t| vec![(t * 7919.0).sin(), (t * 104_729.0).cos()]);
        let f = check("noise", &noise, &names(2), px);
        let [a, b] = f.range.unwrap();
        assert!(b - a > 2.0 * (1.0 + 2.0 * Y_MARGIN), "widened: {a} {b}");
        // a bump in the middle, flat at both ends
        let bump = samples(|t| vec![(-(t - 0.75).powi(2) / 0.02).exp(); 4]);
        check("bump", &bump, &names(4), px);
    }

    #[test]
    fn a_legend_too_tall_is_hidden_and_the_range_is_the_datas() {
        // 2 x 8 cables: more rows than the plot holds
        let data = samples(|t| vec![t; 16]);
        let mut e = Extent::new(1e-3);
        for (t, v) in &data {
            e.push(*t, v.iter().copied());
        }
        let f = fit(&[&e], &[], &names(16), GRID_PLOT_PX);
        assert!(!f.legend_visible);
        let [a, b] = f.range.unwrap();
        assert!(
            a < 0.0 && b > 1.5 && b - a < 1.5 * (1.0 + 2.0 * Y_MARGIN) + 1e-9,
            "{a} {b}"
        );
        // no data: the viewer's own range
        let f = fit(&[], &[], &names(2), GRID_PLOT_PX);
        assert_eq!(f.range, None);
    }

    #[test]
    fn constant_lines_are_in_the_range() {
        let data = samples(|t| vec![1.0 + 0.3 * t]);
        let mut e = Extent::new(1e-3);
        for (t, v) in &data {
            e.push(*t, v.iter().copied());
        }
        let f = fit(&[&e], &[0.0, 2.0], &names(2), GRID_PLOT_PX);
        let [a, b] = f.range.unwrap();
        assert!(a < 0.0 && b > 2.0, "{a} {b}");
    }
}

//! Axes: the range of each axis (the data, plus the limits that lie near it: the off-scale
//! rule of [`limit_on_scale`]), "nice" tick steps and their labels.

use super::model::{Limit, Panel};
use taut_telemetry::layout::limit_on_scale;

/// A "nice" tick step (1, 2 or 5 x 10^k) giving about `n` intervals over `span`.
pub(super) fn nice_step(span: f64, n: f64) -> f64 {
    let raw = (span / n).max(1e-300);
    let p = 10f64.powf(raw.log10().floor());
    let m = raw / p;
    p * if m < 1.5 {
        1.0
    } else if m < 3.5 {
        2.0
    } else if m < 7.5 {
        5.0
    } else {
        10.0
    }
}

/// Ticks of `[lo, hi]` with step `step`, and the decimals their labels need.
pub(super) fn ticks(lo: f64, hi: f64, step: f64) -> (Vec<f64>, usize) {
    let dec = (-step.log10().floor()).max(0.0) as usize;
    let mut k = (lo / step).ceil();
    let mut v = Vec::new();
    while k * step <= hi + 1e-9 * step && v.len() < 100 {
        v.push(k * step);
        k += 1.0;
    }
    (v, dec)
}

pub(super) fn label(v: f64, dec: usize) -> String {
    let s = format!("{v:.dec$}");
    if s.trim_start_matches('-').chars().all(|c| c == '0' || c == '.') {
        s.trim_start_matches('-').to_string()
    } else {
        s
    }
}

/// Finite min and max of `values`, if any.
fn extent(values: impl Iterator<Item = f64>) -> Option<(f64, f64)> {
    values.filter(|v| v.is_finite()).fold(None, |acc, v| match acc {
        None => Some((v, v)),
        Some((a, b)) => Some((a.min(v), b.max(v))),
    })
}

/// The limits of `limits` drawn on an axis whose data spans `data` (`None`: no data): the
/// `always` ones and those [`limit_on_scale`]; and that span widened to hold them.
fn on_scale(limits: &[Limit], data: Option<(f64, f64)>) -> (Vec<&Limit>, Option<(f64, f64)>) {
    let finite = || limits.iter().filter(|l| l.value.is_finite());
    let mut span = data;
    for l in finite().filter(|l| l.always) {
        span = Some(span.map_or((l.value, l.value), |(a, b)| (a.min(l.value), b.max(l.value))));
    }
    let shown: Vec<&Limit> = finite()
        .filter(|l| l.always || span.is_some_and(|(a, b)| limit_on_scale(l.value, a, b)))
        .collect();
    for l in &shown {
        span = Some(span.map_or((l.value, l.value), |(a, b)| (a.min(l.value), b.max(l.value))));
    }
    (shown, span)
}

/// The x range shared by `panels` and the vertical marks drawn: the extent of every series
/// and band, widened to the marks that lie near it ([`limit_on_scale`]); `(0, 1)` without
/// data; at least 1e-9 wide.
pub(super) fn x_range(panels: &[Panel]) -> (f64, f64) {
    let xs = panels.iter().flat_map(|p| {
        p.series
            .iter()
            .flat_map(|s| s.points.iter().map(|q| q.0))
            .chain(p.bands.iter().flat_map(|b| b.points.iter().map(|q| q.0)))
            .chain(p.dots.iter().flat_map(|d| d.points.iter().map(|q| q.0)))
    });
    let marks: Vec<Limit> = panels.iter().flat_map(|p| p.marks.iter().cloned()).collect();
    let (mut x0, mut x1) = on_scale(&marks, extent(xs)).1.unwrap_or((0.0, 1.0));
    if x1 <= x0 {
        if panels.iter().any(|p| p.pad_x) {
            // a single point in the middle
            let half = 0.5 * x0.abs().max(1.0);
            (x0, x1) = (x0 - half, x0 + half);
        } else {
            x1 = x0 + x0.abs().max(1.0);
        }
    }
    if panels.iter().any(|p| p.pad_x) {
        let pad = 0.04 * (x1 - x0);
        (x0, x1) = (x0 - pad, x1 + pad);
    }
    (x0, x1)
}

/// The marks of `p` drawn on the x range `(x0, x1)` (those inside it).
pub(super) fn marks_shown(p: &Panel, (x0, x1): (f64, f64)) -> Vec<&Limit> {
    let tol = 1e-9 * (x1 - x0);
    p.marks
        .iter()
        .filter(|m| m.value.is_finite() && m.value >= x0 - tol && m.value <= x1 + tol)
        .collect()
}

/// The y range `(y0, y1)` of panel `p` and the limits drawn in it: the data and the limits
/// near it ([`limit_on_scale`]; a limit far from the data is left out, the axis fitted to the
/// data), with a 6 % margin each side.
pub(super) fn y_range(p: &Panel) -> (f64, f64, Vec<&Limit>) {
    let data = p
        .series
        .iter()
        .flat_map(|s| s.points.iter().map(|q| q.1))
        .chain(p.bands.iter().flat_map(|b| b.points.iter().map(|q| q.1)))
        .chain(p.dots.iter().flat_map(|d| d.points.iter().map(|q| q.1)));
    let (shown, span) = on_scale(&p.limits, extent(data));
    let (lo, hi) = span.unwrap_or((0.0, 1.0));
    let span = if hi > lo { hi - lo } else { lo.abs().max(1.0) };
    (lo - 0.06 * span, hi + 0.06 * span, shown)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn nice_steps_are_1_2_5_decades() {
        assert_eq!(nice_step(10.0, 5.0), 2.0);
        assert_eq!(nice_step(0.7, 7.0), 0.1);
        assert_eq!(nice_step(35.0, 6.0), 5.0);
        let (t, dec) = ticks(-0.03, 0.12, 0.05);
        assert_eq!(dec, 2);
        assert_eq!(t.len(), 3);
        assert_eq!(label(-0.0, 1), "0.0");
    }
}

//! Figures of a study: the histogram of each cable's minimum tension with the slack line
//! (tension 0 N, where it lies near the data), and quantiles of the tracking error over time.

use super::{stats, Record};
use crate::plots::{Figure, Limit, Panel, Rgb, Series, SLACK};

const BLUE: Rgb = Rgb(31, 119, 180);
const RED: Rgb = Rgb(214, 39, 40);

fn line(name: &str, color: Rgb, dashed: bool, points: Vec<(f64, f64)>) -> Series {
    Series {
        name: name.into(),
        color,
        dashed,
        width: if dashed { 1.6 } else { 2.0 },
        points,
    }
}

/// Histogram of `values` (N) in `bins` equal bins over the data's range, drawn as the outline
/// of its bars, with the slack line (0 N) where it lies near the data (else named "off scale"),
/// through the figures' own SVG writer (legend outside the plot).
pub fn histogram(scenario: &str, title: &str, values: &[f64], bins: usize) -> Result<String, String> {
    let finite: Vec<f64> = values.iter().copied().filter(|v| v.is_finite()).collect();
    let (mut lo, mut hi) = finite
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &v| {
            (a.min(v), b.max(v))
        });
    if finite.is_empty() {
        (lo, hi) = (0.0, 0.0);
    }
    if hi - lo < 1e-9 {
        let half = 0.5 * lo.abs().max(1.0) * 1e-3;
        lo -= half;
        hi += half;
    }
    let pad = 0.03 * (hi - lo);
    let (lo, hi) = (lo - pad, hi + pad);
    let width = (hi - lo) / bins as f64;
    let mut counts = vec![0usize; bins];
    for v in &finite {
        let b = (((v - lo) / width) as usize).min(bins - 1);
        counts[b] += 1;
    }
    // the bars' outline: up and down at every bin edge
    let mut outline = vec![(lo, 0.0)];
    for (i, &c) in counts.iter().enumerate() {
        let x0 = lo + i as f64 * width;
        outline.push((x0, c as f64));
        outline.push((x0 + width, c as f64));
    }
    outline.push((hi, 0.0));
    let fig = Figure {
        scenario: scenario.into(),
        title: title.into(),
        x_label: "minimum tension over the run [N]".into(),
        panels: vec![Panel {
            y_label: "samples per bin".into(),
            series: vec![line("samples per bin", BLUE, false, outline)],
            marks: vec![Limit {
                name: "slack".into(),
                value: 0.0,
                unit: "N".into(),
                stroke: SLACK,
                always: false,
            }],
            ..Panel::default()
        }],
    };
    Ok(fig.svg())
}

/// The figures: `robust_min_tension_cable1.svg`, `..._cable2.svg` and
/// `robust_tracking_error_quantiles.svg` (p50, p95, p99 and max of `|x_planned - x_true|` at each
/// control tick over the samples, from `series`: one error series per sample, ticks of `dt_s`).
pub fn figures(
    name: &str,
    records: &[Record],
    series: &[Vec<f64>],
    dt_s: f64,
) -> Result<Vec<(String, String)>, String> {
    let mut figs = Vec::new();
    let m = records.iter().map(|r| r.slack.len()).max().unwrap_or(0);
    for i in 0..m {
        let mins: Vec<f64> = records
            .iter()
            .filter_map(|r| r.tension_min_n.as_ref().and_then(|t| t.get(i).copied()))
            .collect();
        figs.push((
            format!("robust_min_tension_cable{}.svg", i + 1),
            histogram(
                name,
                &format!(
                    "{name}: minimum tension of cable {}, {}",
                    i + 1,
                    crate::message::count(mins.len() as u64, "sample")
                ),
                &mins,
                40,
            )?,
        ));
    }
    let runs: Vec<&Vec<f64>> = series.iter().filter(|s| !s.is_empty()).collect();
    if let Some(len) = runs.iter().map(|s| s.len()).min() {
        let stride = len.div_ceil(600).max(1);
        let qs = [("p50", 0.5), ("p95", 0.95), ("p99", 0.99), ("max", 1.0)];
        let colors = [BLUE, Rgb(255, 127, 14), RED, Rgb(120, 120, 120)];
        let mut pts = vec![Vec::new(); qs.len()];
        for t in (0..len).step_by(stride) {
            let col: Vec<f64> = runs.iter().map(|s| s[t]).collect();
            let v = stats::quantiles(&col, &qs.map(|q| q.1));
            for (p, x) in pts.iter_mut().zip(v) {
                p.push((t as f64 * dt_s, x * 1e3));
            }
        }
        let s: Vec<Series> = qs
            .iter()
            .zip(pts)
            .zip(colors)
            .map(|((q, points), color)| line(q.0, color, q.0 == "max", points))
            .collect();
        let fig = Figure {
            scenario: name.into(),
            title: format!(
                "tracking error quantiles over {}",
                crate::message::count(runs.len() as u64, "sample")
            ),
            x_label: "time [s]".into(),
            panels: vec![Panel {
                y_label: "|x_planned - x_true| [mm]".into(),
                series: s,
                ..Panel::default()
            }],
        };
        figs.push(("robust_tracking_error_quantiles.svg".into(), fig.svg()));
    }
    Ok(figs)
}

//! The colour scale of the cables' tension colouring, drawn beside the machine: a bar from
//! `tension_min` (cyan) to `tension_max` (red) in the colours a taut cable takes, labelled, and a
//! slack cable's grey dash under it.

use crate::layout::{tension_color, GREY, SLACK_GREY, TENSION_SCALE};
use crate::send::{p2, put};
use crate::TelemetryError;
use re_sdk::RecordingStream;
use re_sdk_types::archetypes::{LineStrips2D, Points2D};

/// Segments of the tension colour scale.
const SCALE_STEPS: usize = 24;

/// The colour scale of the cables' tension colouring ([`tension_color`] from `lo` to `hi`, N): a
/// vertical bar at `x_m` from `-0.8 half_height_m` (`lo`) to `+0.8 half_height_m` (`hi`), in
/// [`SCALE_STEPS`] segments each coloured as a taut cable at its middle's tension, labelled at
/// both ends and in the middle; a slack cable's grey dash under it.
pub(crate) fn tension_scale(
    rec: &RecordingStream,
    x_m: f64,
    half_height_m: f64,
    (lo, hi): (f64, f64),
) -> Result<(), TelemetryError> {
    let (y0, y1) = (-0.8 * half_height_m, 0.8 * half_height_m);
    let y = |f: f64| y0 + f * (y1 - y0);
    let width = (0.03 * half_height_m) as f32;
    let mut strips: Vec<Vec<[f32; 2]>> = (0..SCALE_STEPS)
        .map(|k| {
            let (a, b) = (k as f64 / SCALE_STEPS as f64, (k + 1) as f64 / SCALE_STEPS as f64);
            vec![p2(x_m, y(a)), p2(x_m, y(b))]
        })
        .collect();
    let mut colors: Vec<_> = (0..SCALE_STEPS)
        .map(|k| tension_color(lo + (k as f64 + 0.5) / SCALE_STEPS as f64 * (hi - lo), lo, hi))
        .collect();
    let slack_y = y0 - 0.12 * half_height_m;
    strips.push(vec![
        p2(x_m, slack_y - 0.02 * half_height_m),
        p2(x_m, slack_y + 0.02 * half_height_m),
    ]);
    colors.push(SLACK_GREY);
    put(
        rec,
        &format!("{TENSION_SCALE}/bar"),
        &LineStrips2D::new(strips)
            .with_colors(colors)
            .with_radii([width])
            .with_draw_order(3.0),
    )?;
    let n = |v: f64| format!("{} N", (v * 10.0).round() / 10.0);
    put(
        rec,
        &format!("{TENSION_SCALE}/labels"),
        &Points2D::new([p2(x_m, y1), p2(x_m, y(0.5)), p2(x_m, y0), p2(x_m, slack_y)])
            .with_labels([
                format!("cable tension {} (tension_max)", n(hi)),
                n(0.5 * (lo + hi)),
                format!("{} (tension_min)", n(lo)),
                "slack".to_string(),
            ])
            .with_colors([GREY])
            .with_radii([0.5 * width])
            .with_draw_order(3.5),
    )
}

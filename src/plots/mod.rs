//! Static SVG figures: the paper's figures from headless runs, written as SVG text directly.
//!
//! Layout of a figure (all in SVG pixels, coordinates with one decimal):
//!
//! ```text
//!  title (scenario: what)
//!  [legend of panel 1: one row of swatches, outside the plot area]
//!  +--------------------------------------+
//!  | panel 1 (own y scale)                |   y axis: the data with 6 % margin, plus the
//!  +--------------------------------------+   limits that lie near it ([`limit_on_scale`]);
//!  [legend of panel 2]                          a limit far from the data is named in the
//!  +--------------------------------------+   legend as "..., off scale" (0 N too)
//!  | panel 2                              |
//!  +--------------------------------------+
//!   x ticks, x label                 small print: scenario, units, taut version, date
//! ```
//!
//! Colours come from [`taut_telemetry::layout`], so a cable has the same colour here and in
//! the Rerun recording: the actual series solid, the planned one lighter, narrower and dashed,
//! drawn on top. The run's figures mark the end of the motion (a vertical dash-dot line); the
//! slack line (0 N, grey, dotted), a lower limit (red, dashed) and an upper one (red, solid)
//! differ in style.
//! Every panel, legend and series carries its geometry as attributes (`class`, `data-*`), so
//! tests read the layout back from the SVG.
//!
//! The parts: `model.rs` what a figure holds, in data units; `axes.rs` the
//! ranges, the off-scale rule and the ticks; `panels.rs` the layout of panels and legends;
//! `svg.rs` the SVG text itself (numbers, polylines, title, small print); `figures.rs` and
//! `sew.rs` the figures of a plan and a run; `sweep.rs` and `heatmap.rs` those of a sweep. This file names the entry points.
//!
//! [`limit_on_scale`]: taut_telemetry::layout::limit_on_scale

mod axes;
mod body;
mod chain;
mod chain_sew;
mod figures;
mod heatmap;
mod model;
mod panels;
mod sew;
mod svg;
mod sweep;

pub use body::{body_plan_figures, body_scene, orientation_error_figure, orientation_figure};
pub use chain::chain_plan_figures;
pub use chain_sew::chain_sew_figure;
pub use figures::SLACK;
pub use figures::{envelope_figures, run_figures};
pub use heatmap::{FAILED, NOT_RUN};
pub use model::{Band, Dots, Figure, Limit, Panel, Series, Stroke};
pub use sew::sew_figure;
pub use svg::{today, Rgb};
pub use sweep::{key_label, key_unit, sweep_figures, MAX_PLOTTED_RUNS};

use taut_planner::Plan;
use taut_robot::Robot;

/// The plan's figures: envelopes and the SEW map with the path.
pub fn plan_figures(name: &str, robot: &Robot, plan: &Plan) -> Result<Vec<(String, String)>, String> {
    let mut figs = envelope_figures(name, plan)?;
    let n = 400;
    let path: Vec<(f64, f64)> = (0..=n)
        .map(|k| {
            let p = plan.sample(plan.tf_s * k as f64 / n as f64).x;
            (p.x, p.y)
        })
        .collect();
    figs.push(("sew.svg".into(), sew_figure(name, robot, &path)?));
    Ok(figs)
}

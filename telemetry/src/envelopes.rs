//! The plan against the path coordinate `l` (timeline `l`, 1 s = 1 path unit): the speed limit
//! and the planned speed, the acceleration envelope `ldd_inf(l)`, `ldd_sup(l)` (eq. 7-8) with the
//! planned acceleration, and the bounds `u_i(l) <= p_i ldd <= s_i(l)` of every tension row.

use crate::layout::*;
use crate::send::{send_scalar_rows, send_scalars, style};
use crate::views::Plots;
use crate::TelemetryError;
use re_sdk::RecordingStream;
use re_sdk_types::components::Color;
use taut_planner::path::Path as _;
use taut_planner::prelude::EnvelopePoint;
use taut_planner::Plan;

/// Samples of the planned profile against `l`.
const PROFILE_SAMPLES: usize = 2000;

/// `ld_lim`, `ldd_inf(l)`, `ldd_sup(l)` and the planned `ld`, `ldd` on the timeline `l`, added
/// to `plots` (names and extents) as they are sent.
pub(crate) fn envelopes(rec: &RecordingStream, plan: &Plan, plots: &mut Plots) -> Result<(), TelemetryError> {
    let u = plan.request.path.unit();
    let prof: Vec<(f64, f64, f64)> = (0..=PROFILE_SAMPLES)
        .map(|k| plan.profile.eval(plan.tf_s * k as f64 / PROFILE_SAMPLES as f64))
        .collect();
    let peak = prof
        .iter()
        .map(|p| p.2.abs())
        .filter(|v| v.is_finite())
        .fold(0.0, f64::max);
    // the envelope is unbounded where a cable's acceleration coefficient vanishes: clip for drawing
    let mut clip = 4.0 * plan.critical.ldd_max.max(peak);
    if !(clip.is_finite() && clip > 0.0) {
        clip = 4.0 * peak.max(1.0);
    }
    let mut put = |entity: &'static str, names: Vec<String>, colors: &[Color], widths: &[f32]| {
        let r = style(rec, entity, &names, colors, widths);
        plots.names.insert(entity, names);
        r
    };
    put(SPEED_LIMIT, vec![format!("ld_lim [{u}/s]")], &[RED], &[1.0])?;
    put(
        SPEED_PLANNED,
        vec![format!("planned ld [{u}/s]")],
        &[GREEN],
        &[2.0],
    )?;
    put(
        ACC_BOUNDS,
        vec![format!("ldd_inf(l) [{u}/s^2]"), format!("ldd_sup(l) [{u}/s^2]")],
        &[BLUE, RED],
        &[1.5, 1.5],
    )?;
    put(
        ACC_PLANNED,
        vec![format!("planned ldd [{u}/s^2]")],
        &[GREEN],
        &[2.0],
    )?;
    let ends = [0.0, plan.length];
    send_scalars(rec, SPEED_LIMIT, PATH_COORD, &ends, &[plan.ld_lim; 2], 1)?;
    let ls: Vec<f64> = prof.iter().map(|p| p.0).collect();
    let ld: Vec<f64> = prof.iter().map(|p| p.1).collect();
    let ldd: Vec<f64> = prof.iter().map(|p| p.2).collect();
    send_scalars(rec, SPEED_PLANNED, PATH_COORD, &ls, &ld, 1)?;
    send_scalars(rec, ACC_PLANNED, PATH_COORD, &ls, &ldd, 1)?;
    let pts = &plan.envelope.points;
    let el: Vec<f64> = pts.iter().map(|p| p.l).collect();
    let flat: Vec<f64> = pts
        .iter()
        .flat_map(|p| [p.ldd_inf.max(-clip), p.ldd_sup.min(clip)])
        .collect();
    send_scalars(rec, ACC_BOUNDS, PATH_COORD, &el, &flat, 2)?;
    for (x, v) in ends.iter().zip([plan.ld_lim; 2]) {
        plots.push(SPEED_LIMIT, *x, [v]);
    }
    for (k, x) in ls.iter().enumerate() {
        plots.push(SPEED_PLANNED, *x, [ld[k]]);
        plots.push(ACC_PLANNED, *x, [ldd[k]]);
    }
    for (x, v) in el.iter().zip(flat.chunks(2)) {
        plots.push(ACC_BOUNDS, *x, v.iter().copied());
    }
    rows(rec, plan, &el, plots)
}

/// `u_i(l)` and `s_i(l)` of every tension row on the planning grid, coloured by the row's cable.
fn rows(rec: &RecordingStream, plan: &Plan, el: &[f64], plots: &mut Plots) -> Result<(), TelemetryError> {
    let pts = &plan.envelope.points;
    // the rows of the first grid point name the series: (cable, is a facet, cables); a point
    // where every cable is parallel would add one more row, last
    let first: Vec<(usize, bool, usize)> = match plan.grid.first() {
        Some(g) if plan.grid.len() == pts.len() => g
            .rows
            .iter()
            .map(|r| (r.cable, g.facets, g.coeff.d.len()))
            .collect(),
        _ => {
            let n = pts.first().map_or(0, |p| p.u.len());
            (0..n).map(|i| (i, false, n)).collect()
        }
    };
    let what = |i: usize, &(cable, facet, m): &(usize, bool, usize)| match (facet, cable < m) {
        (false, _) => format!("{}, cable {}", i + 1, cable + 1),
        (true, true) => format!("{}, facet along cable {}", i + 1, cable + 1),
        (true, false) => format!("{}, facet across the parallel cables", i + 1),
    };
    type Bound = (
        &'static str,
        &'static str,
        fn(usize) -> Color,
        fn(&EnvelopePoint) -> &[f64],
    );
    let bounds: [Bound; 2] = [
        (ROWS_U, "u", planned_color, |p| &p.u),
        (ROWS_S, "s", series_color, |p| &p.s),
    ];
    for (entity, symbol, shade, values) in bounds {
        let names: Vec<String> = first
            .iter()
            .enumerate()
            .map(|(i, r)| format!("{symbol}_{} [N]", what(i, r)))
            .collect();
        style(
            rec,
            entity,
            &names,
            &first.iter().map(|r| shade(r.0)).collect::<Vec<_>>(),
            &vec![1.5; first.len()],
        )?;
        plots.names.insert(entity, names);
        for (x, p) in el.iter().zip(pts) {
            plots.push(entity, *x, values(p).iter().copied());
        }
        let flat: Vec<f64> = pts.iter().flat_map(|p| values(p).iter().copied()).collect();
        let lengths = pts.iter().map(|p| values(p).len());
        send_scalar_rows(rec, entity, PATH_COORD, el, &flat, lengths)?;
    }
    Ok(())
}

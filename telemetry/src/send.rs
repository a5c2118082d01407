//! The helpers that log a static value, style a series and send buffered scalar columns to
//! Rerun, with their errors mapped to [`TelemetryError`].

use crate::TelemetryError;
use re_sdk::log::TimeColumn;
use re_sdk::RecordingStream;
use re_sdk_types::archetypes::{Scalars, SeriesLines};
use re_sdk_types::components::Color;

pub(crate) fn p2(x: f64, y: f64) -> [f32; 2] {
    [x as f32, y as f32]
}

/// The closed outline of the rectangle `|x| <= hw`, `|y| <= hh` centred on the origin.
pub(crate) fn rectangle(hw: f64, hh: f64) -> Vec<[f32; 2]> {
    vec![p2(-hw, -hh), p2(hw, -hh), p2(hw, hh), p2(-hw, hh), p2(-hw, -hh)]
}

/// `log_static` with the error mapped.
pub(crate) fn put(
    rec: &RecordingStream,
    entity: &str,
    what: &dyn re_sdk::AsComponents,
) -> Result<(), TelemetryError> {
    rec.log_static(entity, what)
        .map_err(|e| TelemetryError::log(entity, e))
}

/// The style of the `names.len()` series of a Scalars entity.
pub(crate) fn style(
    rec: &RecordingStream,
    entity: &str,
    names: &[String],
    colors: &[Color],
    widths: &[f32],
) -> Result<(), TelemetryError> {
    put(
        rec,
        entity,
        &SeriesLines::new()
            .with_names(names.iter().map(String::as_str))
            .with_colors(colors.iter().copied())
            .with_widths(widths.iter().copied()),
    )
}

/// Send `times.len()` rows of `k` scalars each (`flat` is row-major) on a duration timeline.
pub(crate) fn send_scalars(
    rec: &RecordingStream,
    entity: &str,
    timeline: &'static str,
    times: &[f64],
    flat: &[f64],
    k: usize,
) -> Result<(), TelemetryError> {
    send_scalar_rows(
        rec,
        entity,
        timeline,
        times,
        flat,
        std::iter::repeat_n(k, times.len()),
    )
}

/// Send `times.len()` rows of scalars, row `j` with `lengths[j]` of them (`flat` is row-major),
/// on a duration timeline.
pub(crate) fn send_scalar_rows(
    rec: &RecordingStream,
    entity: &str,
    timeline: &'static str,
    times: &[f64],
    flat: &[f64],
    lengths: impl IntoIterator<Item = usize> + Clone,
) -> Result<(), TelemetryError> {
    if times.is_empty() {
        return Ok(());
    }
    let time = TimeColumn::new_duration_secs(timeline, times.iter().copied());
    let cols = Scalars::new(flat.iter().copied())
        .columns(lengths)
        .map_err(|e| TelemetryError::log(entity, e))?;
    rec.send_columns(entity, [time], cols)
        .map_err(|e| TelemetryError::log(entity, e))
}

pub(crate) fn names(list: &[&str]) -> Vec<String> {
    list.iter().map(|s| s.to_string()).collect()
}

/// Send serialised columns to `entity` against `time` (errors name the entity).
pub(crate) fn send_cols(
    rec: &RecordingStream,
    entity: &str,
    time: TimeColumn,
    cols: Result<Vec<re_sdk::SerializedComponentColumn>, re_sdk::SerializationError>,
) -> Result<(), TelemetryError> {
    let cols = cols.map_err(|e| TelemetryError::log(entity, e))?;
    rec.send_columns(entity, [time], cols)
        .map_err(|e| TelemetryError::log(entity, e))
}

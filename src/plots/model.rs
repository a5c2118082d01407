//! What a figure is made of, in data units: panels sharing an x axis, each with its series,
//! bands and limit lines. Nothing here draws; [`Figure::svg`] lays it out.

use super::svg::Rgb;

/// One named line. The plan is [`Series::dashed`] in the lighter shade, narrower than the
/// actual [`Series::solid`] and listed after it (drawn on top): where the two coincide the
/// actual line shows as a dark edge around the plan's light dashes.
#[derive(Debug, Clone)]
pub struct Series {
    pub name: String,
    pub color: Rgb,
    pub dashed: bool,
    /// Stroke width, px.
    pub width: f64,
    pub points: Vec<(f64, f64)>,
}

impl Series {
    pub(super) fn solid(name: &str, color: Rgb, points: Vec<(f64, f64)>) -> Series {
        Series {
            name: name.into(),
            color,
            dashed: false,
            width: 2.4,
            points,
        }
    }
    pub(super) fn dashed(name: &str, color: Rgb, points: Vec<(f64, f64)>) -> Series {
        Series {
            name: name.into(),
            color,
            dashed: true,
            width: 1.6,
            points,
        }
    }
}

/// A light band between `lo(x)` and `hi(x)`: the spread of a noisy series, drawn per pixel
/// column as its minimum and maximum.
#[derive(Debug, Clone)]
pub struct Band {
    pub name: String,
    pub color: Rgb,
    pub points: Vec<(f64, f64)>,
}

/// Markers at data points: filled dots (the runs of a sweep), or open rings drawn over them (the
/// runs that failed their checks). Listed in the legend unless the name is empty.
#[derive(Debug, Clone)]
pub struct Dots {
    pub name: String,
    pub color: Rgb,
    pub ring: bool,
    pub points: Vec<(f64, f64)>,
}

/// How a reference line is stroked: colour, width (px) and SVG dash pattern (`None`: solid).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Stroke {
    pub color: Rgb,
    pub width: f64,
    pub dash: Option<&'static str>,
}

/// A horizontal limit line at `value` (y), or with [`Panel::marks`] a vertical line at `value`
/// (x): drawn when [`limit_on_scale`] for the data (or `always`); otherwise stated in the legend
/// as `name value unit, off scale`, the axis fitted to the data alone.
///
/// [`limit_on_scale`]: taut_telemetry::layout::limit_on_scale
#[derive(Debug, Clone)]
pub struct Limit {
    pub name: String,
    pub value: f64,
    pub unit: String,
    pub stroke: Stroke,
    pub always: bool,
}

impl Limit {
    /// The legend's text: `name value unit` with at most four significant decimals.
    pub(super) fn text(&self) -> String {
        let v = format!("{:.4}", self.value);
        let v = v.trim_end_matches('0').trim_end_matches('.');
        let v = if v == "-0" { "0" } else { v };
        if self.unit.is_empty() {
            format!("{} {v}", self.name)
        } else {
            format!("{} {v} {}", self.name, self.unit)
        }
    }
}

/// One plot area with its own y scale and its own legend.
#[derive(Debug, Clone, Default)]
pub struct Panel {
    pub y_label: String,
    pub bands: Vec<Band>,
    pub series: Vec<Series>,
    /// Markers, drawn over the series.
    pub dots: Vec<Dots>,
    /// Horizontal lines (a value of the y axis).
    pub limits: Vec<Limit>,
    /// Vertical lines (a value of the x axis, shared by every panel of the figure).
    pub marks: Vec<Limit>,
    /// Widen the shared x axis by 4 % each side, so markers at its ends are drawn whole (discrete
    /// points, such as the runs of a sweep; a time series ends at the axis).
    pub pad_x: bool,
    /// Draw x and y on one scale (a scene in the plane, m on both axes): the panel's height
    /// follows its width and the two ranges, the y range widened (about its middle) where the
    /// panel would be lower than [`MIN_EQUAL_PANEL_H`] px. A figure of one panel.
    pub equal_scale: bool,
}

/// The lowest panel drawn on equal scales, px.
pub const MIN_EQUAL_PANEL_H: f64 = 150.0;

/// A figure: panels sharing the x axis.
#[derive(Debug, Clone)]
pub struct Figure {
    pub scenario: String,
    pub title: String,
    pub x_label: String,
    pub panels: Vec<Panel>,
}

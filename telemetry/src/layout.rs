//! Entity paths and colours of the recording. The viewer's layout is the blueprint of
//! [`crate::blueprint`].
//!
//! Every per-cable series has one value per cable, in the robot file's order, coloured by
//! [`series_rgb`] (the plan in the lighter [`planned_rgb`]); the scene draws each cable exit in
//! its cable's colour, so the scene is the colour key of every plot.

use re_sdk_types::components::Color;
use taut_robot::params::CableParams;

/// Timeline of the run: simulated time, s.
pub const TIME: &str = "time";
/// Timeline of the envelopes: the path coordinate as a duration, 1 s = 1 path unit (m or rad).
pub const PATH_COORD: &str = "l";

/// The Y flip of the scene (a `Transform3D` scale (1, -1, 1)); everything drawn is below it.
pub const WORLD: &str = "/world";
pub const BASE: &str = "/world/base";
/// An invisible rectangle around the base polygon (margin 8 % of its height): the view's default bounds.
pub const FRAME: &str = "/world/frame";
pub const SEW: &str = "/world/sew";
pub const EXITS: &str = "/world/exits";
pub const ARM_BASE: &str = "/world/arm_base";
pub const PATH: &str = "/world/path";
pub const PATH_ENDS: &str = "/world/path_ends";
pub const ARM: &str = "/world/arm";
/// Prefix of the cables `/world/cable1` .. `/world/cableM` ([`cable`]).
pub const CABLE: &str = "/world/cable";
pub const PAYLOAD: &str = "/world/payload";
pub const PLANNED_TCP: &str = "/world/planned_tcp";
/// A rigid body's outline at its pose, `x + R(phi) v_k` for the robot file's `outline_body_m`.
pub const BODY_OUTLINE: &str = "/world/body/outline";
/// A rigid body's orientation: a line from its origin along its body-frame x axis.
pub const BODY_AXIS: &str = "/world/body/axis";
/// A rigid body's cable attachment points `x + R(phi) b_i`.
pub const BODY_ATTACHMENTS: &str = "/world/body/attachments";
/// The planned pose's outline (faint).
pub const BODY_PLANNED: &str = "/world/body/planned";
/// A passive chain's base joint O (static).
pub const CHAIN_BASE: &str = "/world/chain/base";
/// A passive chain's links, one strip through its joints from the base joint to the chain's end.
pub const CHAIN_LINKS: &str = "/world/chain/links";
/// A passive chain's joints: the base joint, every joint between links and the chain's end.
pub const CHAIN_JOINTS: &str = "/world/chain/joints";
/// Prefix of the TCP trace pieces `/world/trace/0000`, `/world/trace/0001`, ...
pub const TRACE: &str = "/world/trace";

pub const POSITION: &str = "/plots/position/tcp";
pub const VELOCITY: &str = "/plots/velocity/tcp";
/// Planned - actual TCP, X and Y, of the true TCP (the plant's), mm.
pub const ERROR_TRUE: &str = "/plots/error/true";
/// Planned - actual TCP, X and Y, of the TCP the encoders see (what the controller knows), mm.
pub const ERROR_ENCODER: &str = "/plots/error/encoder";
pub const TENSION: &str = "/plots/tension/cables";
pub const TENSION_LIMITS: &str = "/plots/tension/limits";
/// What the rig measures: the true tension of each cable (the plant's), N, drawn with
/// [`TENSION_ESTIMATED`].
pub const RIG_TRUE: &str = "/plots/rig/true";
/// The drives' tension estimates (what a rig would log, [`taut_sim::rig_estimate`]), one per cable, N.
pub const TENSION_ESTIMATED: &str = "/plots/rig/estimated";
pub const TORQUE: &str = "/plots/torque/motors";
pub const TORQUE_LIMITS: &str = "/plots/torque/limits";
/// Plant signals: drive torque applied after delay and lag, and friction torque of each cable, N m.
pub const PLANT_TORQUE: &str = "/plots/plant/torque";
/// Plant signals: guide wrap angle of each cable, rad.
pub const PLANT_WRAP: &str = "/plots/plant/wrap";
/// A rigid body's orientation, planned and actual, rad.
pub const ORIENTATION: &str = "/plots/orientation/body";
/// A rigid body's orientation error, planned - actual, mrad.
pub const ORIENTATION_ERROR: &str = "/plots/orientation/error";
/// A passive chain's coordinates (every joint angle, a pivoted body's orientation), planned and
/// actual, rad.
pub const JOINTS: &str = "/plots/joints/angles";
/// A passive chain's coordinate errors, planned - actual, mrad.
pub const JOINT_ERROR: &str = "/plots/joints/error";
/// The tension colour scale of the scene: the ramp of the cables' colours with its ends labelled.
pub const TENSION_SCALE: &str = "/world/tension_scale";

pub const SPEED_LIMIT: &str = "/envelope/speed/limit";
pub const SPEED_PLANNED: &str = "/envelope/speed/planned";
pub const ACC_BOUNDS: &str = "/envelope/acceleration/bounds";
pub const ACC_PLANNED: &str = "/envelope/acceleration/planned";
/// `u_i(l)` of eq. 7, one series per tension row (a cable, or a facet of the wrench zonotope).
pub const ROWS_U: &str = "/envelope/rows/u";
/// `s_i(l)` of eq. 8, one series per tension row.
pub const ROWS_S: &str = "/envelope/rows/s";

/// Slack start and end (WARN).
pub const LOG_SLACK: &str = "/log/slack";
/// Run start and summary (INFO).
pub const LOG_RUN: &str = "/log/run";

/// The path of trace piece `k`.
pub fn trace_piece(k: usize) -> String {
    format!("{TRACE}/{k:04}")
}

/// The scene entity of cable `i` (0-based): `/world/cable{i+1}`.
pub fn cable(i: usize) -> String {
    format!("{CABLE}{}", i + 1)
}

/// sRGB of cable / motor / axis 1 to 8, actual values: the same in the recording and in the
/// SVG figures of the `taut` CLI (one colour per cable; the plan is the lighter shade). No red
/// (the limits) and no grey (slack); [`series_rgb`] continues past eight.
pub const SERIES_RGB: [[u8; 3]; 8] = [
    [31, 119, 180],
    [255, 127, 14],
    [44, 160, 44],
    [148, 103, 189],
    [140, 86, 75],
    [227, 119, 194],
    [188, 189, 34],
    [23, 190, 207],
];
/// sRGB of the planned values of cable / axis 1 to 8 (lighter shades of [`SERIES_RGB`]).
pub const PLANNED_RGB: [[u8; 3]; 8] = [
    [130, 190, 235],
    [255, 196, 130],
    [152, 223, 138],
    [197, 176, 213],
    [196, 156, 148],
    [247, 182, 210],
    [219, 219, 141],
    [158, 218, 229],
];

/// The colour of cable / series `i` (0-based): [`SERIES_RGB`] for the first eight, then hues a
/// golden angle apart (so that neighbours differ for any number of cables).
pub fn series_rgb(i: usize) -> [u8; 3] {
    match SERIES_RGB.get(i) {
        Some(c) => *c,
        None => golden_hue(i, 0.0),
    }
}

/// The lighter shade of [`series_rgb`] for the plan of cable / series `i`.
pub fn planned_rgb(i: usize) -> [u8; 3] {
    match PLANNED_RGB.get(i) {
        Some(c) => *c,
        None => golden_hue(i, 0.45),
    }
}

/// The darker shade of [`series_rgb`] for the drive estimate of cable `i`'s tension: the cable's
/// colour mixed with 45 % black (distinct from the true tension's colour and the plan's lighter one).
pub fn estimated_rgb(i: usize) -> [u8; 3] {
    series_rgb(i).map(|c| (0.55 * c as f64).round() as u8)
}

/// The colour of series `i` past the palette: hues a golden angle apart, kept out of the limits'
/// red (hue 30 to 330 degrees), saturation and value alternating every eight; mixed with `white`
/// (0 to 1) of white.
fn golden_hue(i: usize, white: f64) -> [u8; 3] {
    let h = (30.0 + 300.0 * (0.45 + 0.618_033_988_75 * i as f64).fract()) / 60.0;
    let (sat, val) = if (i / 8) % 2 == 0 {
        (0.75, 0.8)
    } else {
        (0.55, 0.95)
    };
    // HSV to RGB
    let c = val * sat;
    let x = c * (1.0 - (h % 2.0 - 1.0).abs());
    let (r, g, b) = match h as usize {
        0 => (c, x, 0.0),
        1 => (x, c, 0.0),
        2 => (0.0, c, x),
        3 => (0.0, x, c),
        4 => (x, 0.0, c),
        _ => (c, 0.0, x),
    };
    let to_u8 = |v: f64| {
        let v = v + val - c;
        (255.0 * (v + white * (1.0 - v))).round().clamp(0.0, 255.0) as u8
    };
    [to_u8(r), to_u8(g), to_u8(b)]
}

/// sRGB of the limit lines.
pub const LIMIT_RGB: [u8; 3] = [220, 50, 47];

/// Whether a limit at `limit` is drawn on a plot whose data spans `[lo, hi]`: when taking it
/// into the axis range at most doubles that range (it lies within one data span, at least
/// 1e-9, of the data). A limit further away would flatten the data; it is named
/// ("..., off scale") instead.
pub fn limit_on_scale(limit: f64, lo: f64, hi: f64) -> bool {
    let span = (hi - lo).max(1e-9);
    limit.is_finite() && limit >= lo - span && limit <= hi + span
}

pub(crate) const BLUE: Color = rgb3(SERIES_RGB[0]);
pub(crate) const LIGHT_BLUE: Color = rgb3(PLANNED_RGB[0]);
pub(crate) const ORANGE: Color = rgb3(SERIES_RGB[1]);
pub(crate) const LIGHT_ORANGE: Color = rgb3(PLANNED_RGB[1]);

/// [`series_rgb`] as a colour.
pub(crate) fn series_color(i: usize) -> Color {
    rgb3(series_rgb(i))
}

/// [`estimated_rgb`] as a colour.
pub(crate) fn estimated_color(i: usize) -> Color {
    rgb3(estimated_rgb(i))
}

/// [`planned_rgb`] as a colour.
pub(crate) fn planned_color(i: usize) -> Color {
    rgb3(planned_rgb(i))
}
pub(crate) const GREEN: Color = rgb(44, 190, 80);
pub(crate) const RED: Color = rgb3(LIMIT_RGB);
pub(crate) const MAGENTA: Color = rgb(200, 80, 200);
pub(crate) const GREY: Color = rgb(150, 150, 150);
pub(crate) const SLACK_GREY: Color = rgb(140, 140, 140);
pub(crate) const ARM_COLOR: Color = rgb(200, 200, 210);
pub(crate) const PAYLOAD_COLOR: Color = rgb(150, 165, 190);
pub(crate) const PATH_COLOR: Color = rgb(40, 110, 255);
pub(crate) const TRACE_COLOR: Color = rgb(255, 220, 60);

const fn rgb(r: u8, g: u8, b: u8) -> Color {
    Color(re_sdk_types::datatypes::Rgba32::from_rgb(r, g, b))
}

const fn rgb3(c: [u8; 3]) -> Color {
    rgb(c[0], c[1], c[2])
}

/// Colour of a taut cable at tension `t`: cyan at `lo`, green, yellow, red at `hi` and above.
pub(crate) fn tension_color(t: f64, lo: f64, hi: f64) -> Color {
    const STOPS: [(f64, [f64; 3]); 4] = [
        (0.0, [0.0, 200.0, 255.0]),
        (1.0 / 3.0, [60.0, 220.0, 90.0]),
        (2.0 / 3.0, [255.0, 220.0, 40.0]),
        (1.0, [235.0, 40.0, 40.0]),
    ];
    let x = if hi > lo && t.is_finite() {
        ((t - lo) / (hi - lo)).clamp(0.0, 1.0)
    } else {
        0.0
    };
    let k = STOPS
        .iter()
        .rposition(|s| s.0 <= x)
        .unwrap_or(0)
        .min(STOPS.len() - 2);
    let (a, b) = (STOPS[k], STOPS[k + 1]);
    let f = (x - a.0) / (b.0 - a.0);
    let c = |i: usize| (a.1[i] + f * (b.1[i] - a.1[i])).round().clamp(0.0, 255.0) as u8;
    Color::from_rgb(c(0), c(1), c(2))
}

/// The tension lines of the tension panel: `(name, value N)`, the slack line at 0 N always,
/// `tension_min` (when above 0) and `tension_max` when [`limit_on_scale`] for the planned
/// tensions `[lo, hi]`; and the note for the panel's title naming the limits left off scale.
pub(crate) fn tension_lines(bounds: (f64, f64), planned: (f64, f64)) -> (Vec<(String, f64)>, String) {
    let (lo, hi) = (planned.0.min(0.0), planned.1.max(0.0));
    let mut lines = vec![("slack [N]".to_string(), 0.0)];
    let mut off = Vec::new();
    for (name, v) in [("tension_min", bounds.0), ("tension_max", bounds.1)] {
        if name == "tension_min" && v <= 0.0 {
            continue;
        }
        if limit_on_scale(v, lo, hi) {
            lines.push((format!("{name} [N]"), v));
        } else {
            off.push(format!("{name} {v} N"));
        }
    }
    let note = if off.is_empty() {
        String::new()
    } else {
        format!(" ({}, off scale)", off.join(", "))
    };
    (lines, note)
}

/// The torque limits as series values: `[+u1, -u1]`, plus `[+u2, -u2]` if motor 2 differs.
pub(crate) fn torque_limit_values(cables: &[CableParams]) -> Vec<f64> {
    let u: Vec<f64> = cables.iter().map(|c| c.motor_torque_max_nm).collect();
    if u.iter().all(|v| *v == u[0]) {
        vec![u[0], -u[0]]
    } else {
        u.iter().flat_map(|v| [*v, -*v]).collect()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn ramp() {
        let c = |t| tension_color(t, 0.0, 200.0).to_array();
        assert_eq!(c(0.0), [0, 200, 255, 255]);
        assert_eq!(c(-5.0), c(0.0));
        assert_eq!(c(200.0), [235, 40, 40, 255]);
        assert_eq!(c(1e9), c(200.0));
        assert_eq!(c(f64::NAN), c(0.0));
        assert_eq!(tension_color(5.0, 1.0, 1.0).to_array(), c(0.0));
        assert_eq!(BLUE.to_array(), [31, 119, 180, 255]);
    }

    #[test]
    fn every_cable_of_a_large_robot_has_its_own_colour() {
        // sRGB distance between any two of the first 24 colours, and to the limits' red
        let d = |a: [u8; 3], b: [u8; 3]| {
            (0..3)
                .map(|k| (a[k] as f64 - b[k] as f64).powi(2))
                .sum::<f64>()
                .sqrt()
        };
        for i in 0..24 {
            assert!(d(series_rgb(i), LIMIT_RGB) > 40.0, "{i}: {:?}", series_rgb(i));
            for j in 0..i {
                assert!(d(series_rgb(i), series_rgb(j)) > 20.0, "{i} {j}");
            }
            // the planned shade is lighter
            let sum = |c: [u8; 3]| c.iter().map(|v| *v as u32).sum::<u32>();
            assert!(sum(planned_rgb(i)) > sum(series_rgb(i)), "{i}");
        }
        assert_eq!(series_rgb(1), SERIES_RGB[1]);
        assert_eq!(cable(0), "/world/cable1");
        assert_eq!(cable(15), "/world/cable16");
    }

    #[test]
    fn a_far_limit_is_left_off_scale_and_named() {
        // T1's planned tensions span about [1, 33] N: 200 N is off scale, 0 N always shows
        let (lines, note) = tension_lines((0.0, 200.0), (1.37, 32.66));
        assert_eq!(lines, vec![("slack [N]".to_string(), 0.0)]);
        assert_eq!(note, " (tension_max 200 N, off scale)");
        // tensions up to 150 N: the 200 N limit lies within one span of the data
        let (lines, note) = tension_lines((2.0, 200.0), (5.0, 150.0));
        assert_eq!(lines.len(), 3);
        assert_eq!(note, "");
        assert!(limit_on_scale(2.0, 0.0, 1.0) && !limit_on_scale(2.01, 0.0, 1.0));
        assert!(limit_on_scale(-1.0, 0.0, 1.0) && !limit_on_scale(f64::NAN, 0.0, 1.0));
    }
}

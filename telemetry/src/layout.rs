//! Entity paths, colours and the blueprint (the viewer's layout).
//!
//! ```text
//! +-------------------------------+----------------------------+
//! | scene (2-D, +Y up)            | [vs time] [vs l]  (tabs)   |
//! |  /world/**                    |  TCP position      /plots/position
//! |                               |  TCP velocity      /plots/velocity
//! |                               |  tracking error    /plots/error
//! |                               |  cable tensions    /plots/tension
//! +-------------------------------+  motor torques     /plots/torque
//! | log  /log/** (slack events)   |                            |
//! +-------------------------------+----------------------------+
//!        60 %                                 40 %
//! ```
//! The "vs l" tab holds the envelopes on the timeline `l` (`/envelope/speed`,
//! `/envelope/acceleration`); the time panel starts on the timeline `time`, following the data.

use re_sdk::blueprint::{
    Blueprint, ContainerLike, Horizontal, Spatial2DView, Tabs, TextLogView, TimePanel, TimeSeriesView,
    Vertical,
};
use re_sdk_types::blueprint::components::PlayState;
use re_sdk_types::components::Color;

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
pub const CABLES: [&str; 2] = ["/world/cable1", "/world/cable2"];
pub const PAYLOAD: &str = "/world/payload";
pub const PLANNED_TCP: &str = "/world/planned_tcp";
/// Prefix of the TCP trace pieces `/world/trace/0000`, `/world/trace/0001`, ...
pub const TRACE: &str = "/world/trace";

pub const POSITION: &str = "/plots/position/tcp";
pub const VELOCITY: &str = "/plots/velocity/tcp";
pub const ERROR: &str = "/plots/error/tcp";
pub const TENSION: &str = "/plots/tension/cables";
pub const TENSION_LIMITS: &str = "/plots/tension/limits";
pub const TORQUE: &str = "/plots/torque/motors";
pub const TORQUE_LIMITS: &str = "/plots/torque/limits";

pub const SPEED_LIMIT: &str = "/envelope/speed/limit";
pub const SPEED_PLANNED: &str = "/envelope/speed/planned";
pub const ACC_BOUNDS: &str = "/envelope/acceleration/bounds";
pub const ACC_PLANNED: &str = "/envelope/acceleration/planned";

/// Slack start and end (WARN).
pub const LOG_SLACK: &str = "/log/slack";
/// Run start and summary (INFO).
pub const LOG_RUN: &str = "/log/run";

/// The path of trace piece `k`.
pub fn trace_piece(k: usize) -> String {
    format!("{TRACE}/{k:04}")
}

pub(crate) const BLUE: Color = rgb(31, 119, 180);
pub(crate) const LIGHT_BLUE: Color = rgb(130, 190, 235);
pub(crate) const ORANGE: Color = rgb(255, 127, 14);
pub(crate) const LIGHT_ORANGE: Color = rgb(255, 196, 130);
pub(crate) const GREEN: Color = rgb(44, 190, 80);
pub(crate) const RED: Color = rgb(220, 50, 47);
pub(crate) const MAGENTA: Color = rgb(200, 80, 200);
pub(crate) const WHITE: Color = rgb(240, 240, 240);
pub(crate) const GREY: Color = rgb(150, 150, 150);
pub(crate) const SLACK_GREY: Color = rgb(140, 140, 140);
pub(crate) const ARM_COLOR: Color = rgb(200, 200, 210);
pub(crate) const PAYLOAD_COLOR: Color = rgb(150, 165, 190);
pub(crate) const PATH_COLOR: Color = rgb(40, 110, 255);
pub(crate) const TRACE_COLOR: Color = rgb(255, 220, 60);

const fn rgb(r: u8, g: u8, b: u8) -> Color {
    Color(re_sdk_types::datatypes::Rgba32::from_rgb(r, g, b))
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

/// The layout described in the module documentation. `unit` is the path unit (m or rad).
pub(crate) fn blueprint(unit: &str) -> Blueprint {
    let ts =
        |name: &str, origin: &str| -> ContainerLike { TimeSeriesView::new(name).with_origin(origin).into() };
    let left: ContainerLike = Vertical::new([
        Spatial2DView::new("scene (+Y up)")
            .with_origin("/")
            .with_contents(["/world/**"])
            .into(),
        TextLogView::new("log (slack events)").with_origin("/log").into(),
    ])
    .with_row_shares([3.0, 1.0])
    .into();
    let vs_time: ContainerLike = Vertical::new([
        ts("TCP position [m]", "/plots/position"),
        ts("TCP velocity [m/s]", "/plots/velocity"),
        ts("tracking error [mm]", "/plots/error"),
        ts("cable tensions [N]", "/plots/tension"),
        ts("motor torques [N m]", "/plots/torque"),
    ])
    .with_name("vs time")
    .into();
    let vs_l: ContainerLike = Vertical::new([
        ts(
            &format!("path speed [{unit}/s] vs l (timeline l: 1 s = 1 {unit})"),
            "/envelope/speed",
        ),
        ts(
            &format!("path acceleration [{unit}/s^2] vs l (timeline l: 1 s = 1 {unit})"),
            "/envelope/acceleration",
        ),
    ])
    .with_name("vs l (select timeline l)")
    .into();
    let right: ContainerLike = Tabs::new([vs_time, vs_l]).into();
    Blueprint::new(Horizontal::new([left, right]).with_column_shares([3.0, 2.0])).with_time_panel(
        TimePanel::new()
            .with_timeline(TIME)
            .with_play_state(PlayState::Following),
    )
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
}

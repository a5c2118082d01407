//! # taut-telemetry
//!
//! The Rerun recording of taut runs, behind one small boundary: the physics and the controller
//! never call Rerun, they hand [`taut_sim::TickSample`]s and [`taut_sim::SimEvent`]s to a
//! [`taut_sim::Recorder`], and [`RerunRecorder`] is one, for every robot (`m` cables, with or
//! without the arm, a point, a rigid body or a payload on a passive chain), streaming: it sends the run in batches as it goes, in constant memory.
//!
//! ```no_run
//! use taut_telemetry::prelude::*;
//! # fn main() -> Result<(), Box<dyn std::error::Error>> {
//! # let robot: taut_robot::Robot = unimplemented!();
//! # let plan: taut_planner::Plan = unimplemented!();
//! let mut rec = RerunRecorder::new(Sink::File("out/t1.rrd".into()), "T1", &robot, &plan)?;
//! let result = taut_sim::simulate(&robot, &plan, &taut_sim::RunConfig::default(), &mut rec)?;
//! rec.finish_recording()?; // only now does out/t1.rrd appear
//! let rows = read_back("out/t1.rrd")?; // rows per entity path
//! assert_eq!(rows["/plots/tension/cables"], result.control_ticks as usize + 2);
//! # Ok(()) }
//! ```
//!
//! The crate depends on `re_sdk` + `re_sdk_types` =0.36.3 (not the `rerun` facade: 340 instead of
//! 396 crates and no C builds of aws-lc/ring for TLS; it has everything used here: the
//! blueprint, gRPC and the `.rrd` decoder). Open recordings with the viewer of the same minor
//! version: `pip install rerun-sdk==0.36.3`, then `rerun out/t1.rrd`.
//!
//! ## What is recorded
//!
//! Timelines: `time` (simulated seconds, every per-tick entity) and `l` (the path coordinate as a
//! duration, **1 s = 1 path unit**, m on lines, rad on arcs: the envelopes; select it in the time
//! panel to see them). Entity paths are the constants of [`layout`]; "rows" are what
//! [`read_back`] counts (static rows included).
//!
//! | entity | content | rows |
//! |---|---|---|
//! | `/world` | `Transform3D` scale (1, -1, 1): the 2-D view draws +Y up | 1 static |
//! | `/world/base` | base polygon (`LineStrips2D`) | 1 static |
//! | `/world/frame` | an invisible rectangle around it and the exits (margin of the view's default bounds) | 1 static |
//! | `/world/sew` | static equilibrium workspace ([`taut_robot::sew::sew_map`]: `Image` + `Transform3D`, 5 mm cells; green = tensions within the limits hold the payload at rest, dark red = only with a tension above `tension_max`, brown = not with every tension at `tension_min` or more) | 2 static |
//! | `/world/exits` | the `m` cable exits A1..Am (`Points2D`, labelled; a cable the robot file names otherwise than "cable i" adds its name) | 1 static |
//! | `/world/arm_base` | the arm's base joint O (only a robot with an arm) | 1 static |
//! | `/world/path`, `/world/path_ends` | the planned path and its ends (one "start = end" on a closed path) | 1 static each |
//! | `/world/arm` | links O-E-P (`LineStrips2D`; only a robot with an arm) | scene rows + 1 style |
//! | `/world/chain/base` | a passive chain's base joint O (only a chain) | 1 static |
//! | `/world/chain/links` | its links, one strip through its joints from O to the chain's end at the true coordinates (forward kinematics of the tick's `joint_rad`; only a chain) | scene rows + 1 style |
//! | `/world/chain/joints` | its joints marked: O, every joint between links, the chain's end (`Points2D`; only a chain) | scene rows + 1 style |
//! | `/world/cable1` .. `/world/cableM` | A_i-P coloured by tension (cyan `tension_min` ... red `tension_max`), 12 grey dashes when slack | scene rows + 1 style |
//! | `/world/tension_scale/bar`, `/world/tension_scale/labels` | the colour scale of the cables' tension colouring (`tension_min` ... `tension_max`, slack grey), right of the base | 1 static each |
//! | `/world/payload` | payload disk at the TCP (`Points2D`, disk radius) | scene rows + 1 style |
//! | `/world/planned_tcp` | planned TCP (magenta dot) | scene rows + 1 style |
//! | `/world/body/outline` | a rigid body's (a free body's or a chain's) outline at its true pose, `x + R(phi) v_k` for the robot file's `outline_body_m` (closed `LineStrips2D`; only a body) | scene rows + 1 style |
//! | `/world/body/axis` | its orientation: a line from the body origin along its x axis (0.6 of its outline's radius) | scene rows + 1 style |
//! | `/world/body/attachments` | its cable attachments `x + R(phi) b_i` (`Points2D`, in the cables' colours); each cable is drawn from its exit to its attachment | scene rows + 1 style |
//! | `/world/body/planned` | the planned pose's outline (faint magenta) | scene rows + 1 style |
//! | `/world/trace/NNNN` | TCP trace, piece `NNNN` of [`TRACE_PIECE_ROWS`] scene rows (each row: the piece so far) | up to 50 each |
//! | `/plots/position/tcp` | x, y planned / actual `[m]` (`Scalars`, 4 series) | ticks + 1 style |
//! | `/plots/velocity/tcp` | xd, yd planned / actual `[m/s]` | ticks + 1 |
//! | `/plots/error/true` | planned - actual X, Y of the true TCP `[mm]` | ticks + 1 |
//! | `/plots/error/encoder` | planned - actual X, Y of the TCP the encoders see `[mm]` | ticks + 1 |
//! | `/plots/tension/cables` | tension 1..m, then planned tension 1..m `[N]` | ticks + 1 |
//! | `/plots/rig/true` | the true tension 1..m `[N]` (the plant's), beside the estimate in the plant tab's "what the rig measures" panel | ticks + 1 |
//! | `/plots/rig/estimated` | the drives' tension estimate 1..m `[N]` (what a rig would log: applied torque and motor encoder through the controller's pulley model; the cable's colour darkened, narrow) | ticks + 1 |
//! | `/plots/tension/limits` | the slack line (0 N), and tension_min (if above 0), tension_max `[N]` only when near the planned tensions (else named in the panel's title, "off scale"), at t = 0, tf and the run's end | 3 + 1 |
//! | `/plots/orientation/body` | a rigid body's orientation planned / actual `[rad]` (only a body) | ticks + 1 |
//! | `/plots/orientation/error` | its orientation error planned - actual `[mrad]` (only a body) | ticks + 1 |
//! | `/plots/joints/angles` | a passive chain's coordinates planned / actual, per coordinate (`q1` .. `qn` the links' absolute angles, then a pivoted body's orientation) `[rad]` (only a chain) | ticks + 1 |
//! | `/plots/joints/error` | their errors planned - actual `[mrad]` (only a chain) | ticks + 1 |
//! | `/plots/torque/motors` | applied motor torques 1..m `[N m]` | ticks + 1 |
//! | `/plots/torque/limits` | +- motor torque limit `[N m]` (one pair per cable if they differ), same times | 3 + 1 |
//! | `/plots/plant/torque` | drive torque 1..m, friction torque 1..m `[N m]` | ticks + 1 |
//! | `/plots/plant/wrap` | guide wrap angle 1..m `[rad]` | ticks + 1 |
//! | `/envelope/speed/limit` | `ld_lim` at l = 0 and l = L (timeline `l`) | 2 + 1 |
//! | `/envelope/speed/planned` | planned `ld` vs `l` (2001 samples) | 2001 + 1 |
//! | `/envelope/acceleration/bounds` | `ldd_inf(l)`, `ldd_sup(l)` on the planning grid (clipped at 4x the binding bound) | grid + 1 |
//! | `/envelope/acceleration/planned` | planned `ldd` vs `l` | 2001 + 1 |
//! | `/envelope/rows/u`, `/envelope/rows/s` | `u_i(l)`, `s_i(l)` of eq. 7-8 `[N]`, one series per tension row (a cable; for a redundant robot a facet of the wrench zonotope), coloured by its cable | grid + 1 each |
//! | `/log/slack` | `TextLog` WARN at every slack start and end ([`taut_sim::SimEvent`]) | 2 per slack interval |
//! | `/log/run` | INFO at t = 0 (plan, colour legend) and the run summary at the end (every cable's tension extremes) | 2 |
//!
//! Per-cable series are coloured by cable ([`layout::series_rgb`]; the plan in the lighter
//! [`layout::planned_rgb`]).
//!
//! A rigid body's recording ([`RerunRecorder::new_body`]) has no `/world/sew` and no
//! `/envelope/...` entities (nor the "vs l" tab), and its payload dot marks the body origin. A
//! chain's recording ([`RerunRecorder::new_chain`]) has none of them either; its payload dot marks
//! the chain's end (a body's origin), and a body on it is drawn as a free body is.
//!
//! "ticks" = calls of `Recorder::tick` = `RunResult::control_ticks + 1`; "scene rows" = every
//! `d = round(control rate / scene rate)`-th tick starting with the first, plus the last tick.
//!
//! The blueprint (see [`blueprint`]): the 2-D scene with the tension colour scale and the log
//! under it on the left (40 %), tabs "vs time" (position, velocity, true and encoder tracking
//! error, tensions, torques), "vs l" (envelopes, tension rows) and "plant" (drive and friction torque, guide wrap, what the rig measures: true tension and the drives' estimate) on the right; each
//! plot's legend in the corner its data leaves free; side and time panels collapsed.

mod blueprint;
mod body;
mod chain;
mod columns;
mod envelopes;
mod error;
mod extent;
mod fit;
pub mod layout;
mod logs;
mod recorder;
mod scene;
mod send;
mod sink;
mod statics;
mod styles;
mod tension_scale;
mod views;

pub use error::TelemetryError;
pub use recorder::{RerunRecorder, DEFAULT_BATCH_TICKS, DEFAULT_SCENE_RATE_HZ, TRACE_PIECE_ROWS};
pub use sink::{connect_url, locate_viewer, Sink, FLUSH_TIMEOUT, VIEWER_PORT};

use std::collections::BTreeMap;
use std::path::Path;

/// The Rerun SDK version this crate records with; a viewer must have the same minor version.
pub const RERUN_VERSION: &str = "0.36.3";
/// How to install the matching viewer.
pub const VIEWER_INSTALL: &str = "pip install rerun-sdk==0.36.3";

/// The usual imports.
pub mod prelude {
    pub use crate::{
        read_back, read_strips, RerunRecorder, Sink, TelemetryError, RERUN_VERSION, VIEWER_INSTALL,
    };
}

/// One row of line strips: its time, s, and its strips (points, m).
pub type StripRow = (f64, Vec<Vec<[f32; 2]>>);

/// The line strips of `entity` per row on the `time` timeline: `(time_s, strips)`, in the
/// order they were logged (static rows, such as styles, left out). For checking a recording's
/// geometry.
pub fn read_strips(path: impl AsRef<Path>, entity: &str) -> Result<Vec<StripRow>, TelemetryError> {
    use re_sdk::external::re_log_encoding::DecoderApp;
    use re_sdk::log::{Chunk, LogMsg};
    use re_sdk_types::archetypes::LineStrips2D;
    use re_sdk_types::components::LineStrip2D;
    let path = path.as_ref();
    let err = |reason: String| TelemetryError::Decode {
        path: path.display().to_string(),
        reason,
    };
    let file = std::fs::File::open(path).map_err(|e| err(e.to_string()))?;
    let component = LineStrips2D::descriptor_strips().component;
    let mut out = Vec::new();
    for msg in DecoderApp::decode_eager(std::io::BufReader::new(file)).map_err(|e| err(e.to_string()))? {
        if let LogMsg::ArrowMsg(store_id, arrow) = msg.map_err(|e| err(e.to_string()))? {
            if store_id.kind() != re_sdk::StoreKind::Recording {
                continue;
            }
            let chunk = Chunk::from_arrow_msg(&arrow).map_err(|e| err(e.to_string()))?;
            if chunk.entity_path().to_string() != entity || chunk.is_static() {
                continue;
            }
            let times = chunk.iter_component_indices(layout::TIME.into(), component);
            for ((t, _), strips) in times.zip(chunk.iter_component::<LineStrip2D>(component)) {
                let strips = strips.iter().map(|s| s.0.iter().map(|v| v.0).collect()).collect();
                out.push((t.as_i64() as f64 * 1e-9, strips));
            }
        }
    }
    Ok(out)
}

/// Rows per entity path of the recording (data store only, not the blueprint), static rows
/// included. Decodes with the SDK's own decoder, so it also reads a file still being written.
pub fn read_back(path: impl AsRef<Path>) -> Result<BTreeMap<String, usize>, TelemetryError> {
    use re_sdk::external::re_log_encoding::DecoderApp;
    use re_sdk::log::{Chunk, LogMsg};
    let path = path.as_ref();
    let err = |reason: String| TelemetryError::Decode {
        path: path.display().to_string(),
        reason,
    };
    let file = std::fs::File::open(path).map_err(|e| err(e.to_string()))?;
    let mut rows = BTreeMap::new();
    for msg in DecoderApp::decode_eager(std::io::BufReader::new(file)).map_err(|e| err(e.to_string()))? {
        if let LogMsg::ArrowMsg(store_id, arrow) = msg.map_err(|e| err(e.to_string()))? {
            if store_id.kind() != re_sdk::StoreKind::Recording {
                continue;
            }
            let chunk = Chunk::from_arrow_msg(&arrow).map_err(|e| err(e.to_string()))?;
            *rows.entry(chunk.entity_path().to_string()).or_default() += chunk.num_rows();
        }
    }
    Ok(rows)
}

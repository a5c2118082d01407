//! The 2-D scene of a run at the scene rate: the arm or the passive chain (where the robot has
//! one, [`crate::chain`]), every cable from
//! its exit to the payload (a rigid body's attachment) coloured by its tension (dashed when
//! slack), the payload (a body's outline, axis and attachments, [`crate::body`]), the planned
//! TCP and the TCP trace, buffered in [`SceneColumns`] until the recorder sends a batch.

use crate::body::BodyDrawing;
use crate::columns::SceneColumns;
use crate::layout::tension_color;
use crate::send::p2;
use crate::TRACE_PIECE_ROWS;
use nalgebra::Vector2;
use taut_robot::chain::Chain;
use taut_robot::Robot;
use taut_sim::{ArmState, TickSample};

/// What a scene row needs of one tick: kept for the last tick, which ends the scene even when
/// the decimation skips it. Refilled in place (no allocation per tick).
#[derive(Debug, Clone, Default)]
pub(crate) struct SceneTick {
    /// The tick's index (calls of `Recorder::tick` before it).
    pub(crate) tick: usize,
    time_s: f64,
    true_x_m: Vector2<f64>,
    planned_x_m: Vector2<f64>,
    arm: Option<ArmState>,
    tension_n: Vec<f64>,
    slack: Vec<bool>,
    /// A rigid body's true and planned orientation, rad.
    phi_rad: Option<f64>,
    planned_phi_rad: Option<f64>,
    /// A passive chain's true coordinates, rad (empty without a chain).
    joint_rad: Vec<f64>,
}

impl SceneTick {
    /// Take the scene's part of tick `tick`, `s`.
    pub(crate) fn set(&mut self, tick: usize, s: &TickSample) {
        self.tick = tick;
        self.time_s = s.time_s;
        self.true_x_m = s.true_x_m;
        self.planned_x_m = s.planned_x_m;
        self.arm = s.arm;
        self.tension_n.clone_from(&s.tension_n);
        self.slack.clone_from(&s.slack);
        self.phi_rad = s.orientation_rad;
        self.planned_phi_rad = s.planned_orientation_rad;
        self.joint_rad.clone_from(&s.joint_rad);
    }
}

/// The scene rows of one run.
pub(crate) struct Scene {
    /// The cable exits `A_i`, m.
    exits: Vec<Vector2<f64>>,
    /// Tensions of the colour ramp's ends (cyan, red), N.
    tension_range: (f64, f64),
    /// A rigid body's geometry, if the payload is one.
    body: Option<BodyDrawing>,
    /// The passive chain carrying the payload, if the robot has one.
    chain: Option<Chain>,
    /// Buffered rows, sent and replaced by [`Scene::take`].
    columns: SceneColumns,
    /// The current piece of the trace.
    trace_points: Vec<[f32; 2]>,
    /// Rows so far, and the tick of the last one.
    pub(crate) rows: usize,
    pub(crate) last_tick: Option<usize>,
}

impl Scene {
    /// An empty scene of `robot`, cables coloured from `tension_range.0` (cyan) to `.1` (red).
    pub(crate) fn new(robot: &Robot, tension_range: (f64, f64)) -> Self {
        let m = robot.cable_count();
        Scene {
            exits: (0..m).map(|i| robot.exit_point(i)).collect(),
            tension_range,
            body: BodyDrawing::of(robot),
            chain: robot.chain().and_then(Result::ok),
            columns: SceneColumns::new(m),
            trace_points: Vec::new(),
            rows: 0,
            last_tick: None,
        }
    }

    /// The buffered rows, leaving empty buffers.
    pub(crate) fn take(&mut self) -> SceneColumns {
        std::mem::replace(&mut self.columns, SceneColumns::new(self.exits.len()))
    }

    /// Add the row of `s` (`robot` draws the arm if it has one and the tick carries its joints).
    pub(crate) fn row(&mut self, robot: &Robot, s: &SceneTick) {
        let p = s.true_x_m;
        let pp = p2(p.x, p.y);
        let sc = &mut self.columns;
        sc.time.push(s.time_s);
        if let (Some(arm), Some(a)) = (robot.arm(), s.arm) {
            let q = Vector2::new(a.phi1_rad, a.phi1_rad + a.phi2r_rad);
            let (o, e) = (arm.base_joint(), arm.elbow(q));
            sc.arm.push(vec![p2(o.x, o.y), p2(e.x, e.y), pp]);
        }
        if let Some(chain) = &self.chain {
            if s.joint_rad.len() == chain.freedom() {
                sc.chain.push(chain, &s.joint_rad);
            }
        }
        let (lo, hi) = self.tension_range;
        // a body's pose: without an orientation in the tick (not a body run) it is drawn at 0
        let phi = s.phi_rad.unwrap_or(0.0);
        for (i, c) in sc.cables.iter_mut().enumerate() {
            let a = self.exits[i];
            let end = self.body.as_ref().map_or(p, |d| d.attachment(p, phi, i));
            if s.slack[i] {
                c.push_slack(a, end);
            } else {
                c.push_taut(a, end, tension_color(s.tension_n[i], lo, hi));
            }
        }
        if let Some(d) = &self.body {
            let planned = (s.planned_x_m, s.planned_phi_rad.unwrap_or(phi));
            sc.body.push(d, (p, phi), planned);
        }
        sc.payload.push(pp);
        sc.planned.push(p2(s.planned_x_m.x, s.planned_x_m.y));
        // the trace in pieces of TRACE_PIECE_ROWS rows: each row of a piece holds the piece so far
        // (continuing from the previous piece's last point), so that scrubbing shows the history
        let piece = self.rows / TRACE_PIECE_ROWS;
        if self.rows % TRACE_PIECE_ROWS == 0 {
            let keep = self.trace_points.last().copied();
            self.trace_points.clear();
            self.trace_points.extend(keep);
        }
        self.trace_points.push(pp);
        sc.push_trace(piece, s.time_s, self.trace_points.clone());
        self.rows += 1;
        self.last_tick = Some(s.tick);
    }
}

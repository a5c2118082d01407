//! # taut-sim
//!
//! The testbed, one for every robot of the family (a point payload on `m` elastic cables, free or
//! carried by the passive two-link arm of the paper's machine, or a rigid-body payload with its
//! orientation): a rapier2d-f64 world of the payload (the arm's multibody where the robot has
//! one, else one free body; a rigid body's cables pull at their attachments), `m` torque-driven
//! drive pulleys and `m` elastic, unilateral cables computed here every physics step ([`world`],
//! [`cable`]); incremental encoders with optional seeded noise ([`sensors`]: motor encoders on
//! every drive, link encoders where there is an arm); a computed-torque controller with a
//! model-based velocity observer ([`controller`], [`observer`]): eq. 4 where the tensions are
//! unique, the exact tension distribution where the robot is redundant ([`tension`]); and the
//! streaming run loop ([`run::simulate_plant`]) that reports every tick to a [`recorder::Recorder`].
//!
//! ## Public API
//!
//! * [`simulate`]`(robot, reference, cfg, recorder)`, [`simulate_plant`]`(plant, model, ...)`
//!   -> [`RunResult`] (per-cable `Vec`s, one entry per cable): the whole closed loop.
//!   [`run::planned_steps`] gives the ticks and steps of a run up front; [`run::MAX_STEPS`]
//!   bounds it.
//! * [`RunConfig`] (validated `[sim]`, `[controller]`, `[sensors]`; [`RunTables`] as written);
//!   [`config::check_for_robot`] refuses the keys that mean nothing for a robot (the link-encoder
//!   keys and `sim.payload_joint = "folded"` without an arm).
//! * [`Recorder`]: `tick(&TickSample)` every control tick, `event(&SimEvent)`, `finish(&RunResult)`,
//!   `stop_requested()` asked every tick. [`TickSample`]'s per-cable fields are `Vec`s the loop
//!   refills in place (no allocation per tick); `arm: Option<ArmState>` holds the arm's angles.
//!   [`MemoryRecorder`] keeps owned samples and writes CSV ([`MemoryRecorder::csv_header`]`(m, arm)`;
//!   the paper machine's [`MemoryRecorder::CSV_HEADER`] unchanged). [`NullRecorder`].
//! * [`World`] (`new`, `start_at_rest`, `set_payload`, `set_arm_state`, `set_pulleys`,
//!   `set_drives_locked`, `step(&[f64])`, `state() -> &TrueState`, `body_energy_j`, `energy_j`;
//!   for a rigid body `start_pose_at_rest`, `set_pose`, `TrueState::body`),
//!   [`controller::Controller`] ([`controller::BodyController`] for a rigid body),
//!   [`sensors::Sensors`] for tests and tools that drive the parts.
//! * Rigid-body payloads run through the same [`simulate`] / [`simulate_plant`]: the reference's
//!   samples carry the orientation (`taut_planner::body_plan::BodyPlan` implements
//!   [`Reference`]), the run starts at its pose at `t = 0`, and the samples and the result carry
//!   the orientation, its reference and its error (`None` for a point payload; CSV columns
//!   [`MemoryRecorder::csv_header_of`]`(m, arm, true)`).
//!
//! Conventions and choices:
//! * The run starts in exact static equilibrium at the reference's first point: the payload at
//!   rest there (the arm at its inverse kinematics), pulleys at `beta = 0`, rest lengths `l0_i`
//!   chosen so that `beta = 0` stretches each cable to its static tension (`d_i` of eq. 4, or the
//!   exact distribution of the static wrench for a redundant robot), motors holding `r_i T_i`.
//! * Encoders are incremental, zeroed at that pose, and round to the nearest count (default;
//!   `[sensors] quantise = "edges"`: edge counting with a seeded line phase, [`encoder`]).
//! * The plant may differ from the controller's model ([`run::simulate_plant`]): drive friction
//!   with stick-slip ([`friction`]), guide pulleys ([`guide`]), actuation delay and current-loop
//!   lag ([`actuator`]), for every cable of every robot; each off by default, bit-identical to the
//!   ideal plant then.
//! * The controller runs every `1 / (control_rate_hz dt_s)` physics steps with a zero-order hold
//!   of the motor torques; motor torques saturate in the world at `motor_torque_max_nm`.
//! * Each drive estimates its cable's tension from its applied torque and motor encoder with the
//!   controller's pulley model, as a real rig does ([`rig_estimate`]): an output only
//!   (`TickSample::estimated_tension_n`, `RunResult::estimated_tension_min_n`).
//! * Physics and controller never log: every control tick becomes one [`recorder::TickSample`].
//! * Deterministic: the same inputs and seed give bit-identical results
//!   ([`run::RunResult::without_timing`] drops the wall-clock fields).
//!
//! ```no_run
//! use taut_sim::prelude::*;
//! # fn main() -> Result<(), Box<dyn std::error::Error>> {
//! let robot = Robot::load(std::path::Path::new("assets/robots/point_mass_3cable.toml"))?;
//! let hold = Hold { x_m: Vector2::new(0.1, -0.1) };
//! let cfg = RunConfig::with_sim(SimConfig { settle_s: 1.0, ..Default::default() })?;
//! let mut recorder = MemoryRecorder::new();
//! let result = simulate(&robot, &hold, &cfg, &mut recorder)?;
//! println!("{:.2e} m, tensions up to {:?} N", result.tracking_error_max_m, result.tension_max_n);
//! recorder.write_csv(&mut std::io::stdout())?;
//! # Ok(()) }
//! ```

pub mod actuator;
pub mod cable;
pub mod config;
pub mod controller;
pub mod convert;
pub mod encoder;
pub mod error;
pub mod friction;
pub mod guide;
pub mod identify;
pub mod locate;
pub mod modes;
pub mod observer;
pub mod recorder;
pub mod result;
pub mod rig_estimate;
pub mod rng;
pub mod run;
pub mod sensors;
mod stats;
pub mod tension;
pub mod world;

pub use config::{
    ControlStructure, ControllerConfig, PayloadJoint, PulleyLayout, Quantise, RunConfig, RunTables,
    SensorConfig, SimConfig, Stepper,
};
pub use error::SimError;
pub use recorder::{MemoryRecorder, NullRecorder, Recorder, SimEvent, SlackEvent, TickSample};
pub use result::RunResult;
pub use run::{simulate, simulate_plant};
pub use taut_robot::{Hold, Reference, ReferenceSample};
pub use world::{ArmState, BodyState, TrueState, World};

/// The usual imports.
pub mod prelude {
    pub use crate::cable::{Cable, CableReading};
    pub use crate::config::{
        ControlStructure, ControllerConfig, PayloadJoint, PulleyLayout, Quantise, RunConfig, RunTables,
        SensorConfig, SimConfig, Stepper,
    };
    pub use crate::controller::{ActuatorSetpoints, ControlOutput, Controller};
    pub use crate::error::SimError;
    pub use crate::recorder::{MemoryRecorder, NullRecorder, Recorder, SimEvent, SlackEvent, TickSample};
    pub use crate::result::RunResult;
    pub use crate::run::{simulate, simulate_plant};
    pub use crate::sensors::{LinkReading, Measurement, Sensors};
    pub use crate::world::{ArmState, TrueState, World};
    pub use nalgebra::Vector2;
    pub use taut_robot::{Hold, Reference, ReferenceSample, Robot};
}

//! # taut-sim
//!
//! The testbed: a rapier2d-f64 world of the passive two-link arm carrying the payload disk, two
//! torque-driven drive pulleys and two elastic, unilateral cables computed here every physics step
//! ([`world`], [`cable`]); incremental encoders with optional seeded noise ([`sensors`]); a
//! computed-torque controller with a model-based velocity observer ([`controller`], [`observer`]);
//! and the run loop ([`run::simulate`]) that reports to a [`recorder::Recorder`].
//!
//! Conventions and choices:
//! * The run starts in exact static equilibrium at the reference's first point: inverse kinematics,
//!   pulleys at `beta = 0`, rest lengths `l0_i` chosen so that `beta = 0` stretches each cable to its
//!   static tension `d_i` of eq. 4, motors holding `r_i d_i`.
//! * Encoders are incremental, zeroed at that pose, and round to the nearest count (default;
//!   `[sensors] quantise = "edges"`: edge counting with a seeded line phase, [`encoder`]).
//! * The plant (issue 10) may differ from the controller's model ([`run::simulate_plant`]): drive
//!   friction with stick-slip ([`friction`]), guide pulleys ([`guide`]), actuation delay and
//!   current-loop lag ([`actuator`]); each off by default, bit-identical to the ideal plant then.
//! * The controller runs every `1 / (control_rate_hz dt_s)` physics steps with a zero-order hold
//!   of the motor torques; motor torques saturate in the world at `motor_torque_max_nm`.
//! * Physics and controller never log: every control tick becomes one [`recorder::TickSample`].
//! * Deterministic: the same inputs and seed give bit-identical results
//!   ([`run::RunResult::without_timing`] drops the wall-clock fields).
//!
//! ```no_run
//! use taut_sim::prelude::*;
//! # fn main() -> Result<(), Box<dyn std::error::Error>> {
//! let robot = Robot::load(std::path::Path::new("assets/robots/padova_2cable.toml"))?;
//! let hold = Hold { x_m: Vector2::new(0.0, -0.3) };
//! let cfg = RunConfig::with_sim(SimConfig { settle_s: 1.0, ..Default::default() })?;
//! let mut recorder = MemoryRecorder::new();
//! let result = simulate(&robot, &hold, &cfg, &mut recorder)?;
//! println!("{:.2e} m, {:.1}x real time", result.tracking_error_max_m, result.real_time_factor);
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
pub mod observer;
pub mod planar;
pub mod recorder;
pub mod result;
pub mod rng;
pub mod run;
pub mod sensors;
pub mod world;

pub use config::{
    ControllerConfig, PayloadJoint, PulleyLayout, Quantise, RunConfig, RunTables, SensorConfig, SimConfig,
    Stepper,
};
pub use error::SimError;
pub use recorder::{MemoryRecorder, NullRecorder, Recorder, SimEvent, SlackEvent, TickSample};
pub use result::RunResult;
pub use run::{simulate, simulate_plant};
pub use taut_robot::{Hold, Reference, ReferenceSample};
pub use world::{ArmState, TrueState, World};

/// The usual imports.
pub mod prelude {
    pub use crate::cable::{Cable, CableReading};
    pub use crate::config::{
        ControllerConfig, PayloadJoint, PulleyLayout, Quantise, RunConfig, RunTables, SensorConfig,
        SimConfig, Stepper,
    };
    pub use crate::controller::{ControlOutput, Controller};
    pub use crate::error::SimError;
    pub use crate::recorder::{MemoryRecorder, NullRecorder, Recorder, SimEvent, SlackEvent, TickSample};
    pub use crate::result::RunResult;
    pub use crate::run::{simulate, simulate_plant};
    pub use crate::sensors::{Measurement, Sensors};
    pub use crate::world::{ArmState, TrueState, World};
    pub use nalgebra::Vector2;
    pub use taut_robot::{Hold, Reference, ReferenceSample, Robot};
}

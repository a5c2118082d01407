//! Simulation and control of the point-mass robots of the planar family (issue 14,
//! `kind = "point_mass"` robot files, [`taut_robot::planar::PlanarRobot`]): a payload on `m >= 2`
//! elastic unilateral cables with exits anywhere, each wound on its own drive.
//!
//! * [`world`]: one dynamic rapier body for the payload, `m` cables ([`crate::cable::Cable`]) and
//!   `m` 1-dof drive rotors, with the Padova world's stick-slip drive friction
//!   ([`crate::friction`]) where the robot file sets it.
//! * [`control`]: motor encoders, the payload located from the cable lengths, the computed-torque
//!   law `w = M (xdd_d + K_D (xd_d - xd^) + K_P (x_d - x^) + K_I z - g)`, `T_c = distribute(x^, w)`,
//!   and the Padova drive loop per cable, with the Padova controller's integral action, friction
//!   feed-forward and delay compensation.
//! * [`run`]: [`simulate_planar_plant`] (world and encoders from the plant, controller from the
//!   model, the command delayed and lagged by [`crate::actuator`]), [`simulate_planar`] (the
//!   same robot for both), per-tick samples and statistics in a [`PlanarRunResult`].
//!
//! The Padova world ([`crate::world`]), controller and run loop are untouched: this module only
//! reuses [`crate::cable`], [`crate::observer`], [`crate::encoder`], [`crate::config`],
//! [`crate::friction`], [`crate::actuator`] and [`crate::controller::trilaterate`]. Guide pulleys
//! are not modelled for this family (refused with their key by [`PlanarWorld::new`]).
//!
//! ```no_run
//! use taut_robot::planar::PlanarRobot;
//! use taut_sim::planar::simulate_planar;
//! use taut_sim::{Hold, RunConfig};
//! # fn main() -> Result<(), Box<dyn std::error::Error>> {
//! let robot = PlanarRobot::load(std::path::Path::new("assets/robots/point_mass_3cable.toml"))?;
//! let hold = Hold { x_m: nalgebra::Vector2::new(0.1, -0.1) };
//! let result = simulate_planar(&robot, &hold, &RunConfig::default())?;
//! println!("{:.2e} m, tensions {:?} N", result.tracking_error_max_m, result.tension_max_n);
//! # Ok(()) }
//! ```

pub mod control;
pub mod run;
pub mod world;

pub use control::{multilaterate, tensions_for, PlanarControlOutput, PlanarController, PlanarSensors};
pub use run::{
    check_planar_config, simulate_planar, simulate_planar_plant, PlanarRunResult, PlanarTickSample,
};
pub use world::{PlanarState, PlanarWorld};

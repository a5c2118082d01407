//! Simulation and control of the point-mass robots of the planar family (issue 14,
//! `kind = "point_mass"` robot files, [`taut_robot::planar::PlanarRobot`]): a payload on `m >= 2`
//! elastic unilateral cables with exits anywhere, each wound on its own drive.
//!
//! * [`world`]: one dynamic rapier body for the payload, `m` cables ([`crate::cable::Cable`]) and
//!   `m` 1-dof drive rotors.
//! * [`control`]: motor encoders, the payload located from the cable lengths, the computed-torque
//!   law `w = M (xdd_d + K_D (xd_d - xd^) + K_P (x_d - x^) - g)`, `T_c = distribute(x^, w)`, and
//!   the Padova drive loop per cable.
//! * [`run`]: [`simulate_planar`], per-tick samples and statistics in a [`PlanarRunResult`].
//!
//! The Padova world ([`crate::world`]), controller and run loop are untouched: this module only
//! reuses [`crate::cable`], [`crate::observer`], [`crate::encoder`], [`crate::config`] and
//! [`crate::controller::trilaterate`].

pub mod control;
pub mod run;
pub mod world;

pub use control::{multilaterate, tensions_for, PlanarControlOutput, PlanarController, PlanarSensors};
pub use run::{simulate_planar, PlanarRunResult, PlanarTickSample};
pub use world::{PlanarState, PlanarWorld};

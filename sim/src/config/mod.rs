//! Run configuration: the `[sim]`, `[controller]` and `[sensors]` tables of a scenario file.
//! Every key carries its unit and a documented default. The tables are checked once, together
//! (the observer bandwidths are bounded by the control rate), into a [`RunConfig`], which cannot
//! be invalid: the world, the controller and the run loop take it and check nothing again.

mod controller;
mod quantise;
mod robot;
mod sensors;

pub use controller::{ControlStructure, ControllerConfig};
pub use quantise::{Quantise, QuantiseRepr};
pub use robot::check_for_robot;
pub use sensors::SensorConfig;

use crate::error::SimError;
use serde::{Deserialize, Serialize};
use taut_robot::FieldError;

/// How the drive pulleys are jointed to the ground in rapier.
///
/// All three are the same physics (a rotor of inertia `J_i` about a fixed axis, semi-implicit Euler);
/// they differ in cost. Measured with `benches/step.rs` and instruction counts (callgrind, 20k steps,
/// cables on, the world's direct multibody step, [`crate::world::Stepper`]): `locked` 15.7k, `separate`
/// 25.2k, `shared` 32.0k instructions per physics step (31.0k, 43.8k, 50.2k through rapier's full pipeline).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum PulleyLayout {
    /// Each pulley a dynamic body with both translations locked, i.e. a revolute joint to the
    /// ground built into the body (rapier's rigid-body solver, no multibody). Fastest: the default.
    #[default]
    Locked,
    /// Each pulley on a reduced-coordinate revolute joint to its own fixed anchor: one 1-dof
    /// multibody per cable next to the arm's.
    Separate,
    /// Every pulley on a revolute joint to the ground body (the arm's, at O; at the origin without
    /// an arm): one multibody of `m` (plus the arm's 3) dofs.
    Shared,
}

/// How the payload disk is attached at P in rapier (robots with an arm; a free payload is one
/// body, and `folded` is refused for it).
///
/// The disk turns freely about P, so no torque reaches it and its own inertia `M r^2 / 2` never
/// enters the arm's equations: both are the same physics. They differ in cost and, through
/// rapier's linearly implicit Coriolis term (which sees the extra dof), at first order in `dt`:
/// on T1 with ideal encoders the two differ by at most 7.3e-4 N and 0.19 um at dt = 0.1 ms,
/// half that at 0.05 ms (the step's own discretisation error there is 1.5e-2 N, 1.6 um).
/// Callgrind, T1 loop (direct multibody step): `free` 16.6k, `folded` 11.3k instructions per physics step.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum PayloadJoint {
    /// A disk body on a free multibody revolute joint at P (a 3-dof arm): the default.
    #[default]
    Free,
    /// The payload folded into link 2 as the point mass `M` at P (a 2-dof arm): 32 % fewer
    /// instructions per step.
    Folded,
}

/// How the world advances rapier (`sim.stepper`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Stepper {
    /// The bodies' own dynamics only (the multibodies' and the free payload's, `Engine::step_direct`,
    /// `world/direct.rs`): the default;
    /// used where the world cannot collide (no collider, no impulse joint, always so today),
    /// bit-identical to `Pipeline` (tests/stepper.rs), about 2.5x faster.
    #[default]
    Direct,
    /// rapier's full `PhysicsPipeline::step` (collision detection, islands, the staged solver):
    /// for side-by-side checks and benchmarks.
    Pipeline,
}

/// Physics settings (`[sim]`).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct SimConfig {
    /// Physics step, s (default 1e-4; valid (0, 0.01]).
    pub dt_s: f64,
    /// Controller rate, Hz (default 1000). `1 / (control_rate_hz dt_s)` must be a whole number of
    /// physics steps.
    pub control_rate_hz: f64,
    /// Simulated time after the end of the reference, s (default 0.5; valid [0, 3600]).
    pub settle_s: f64,
    /// rapier `num_solver_iterations`, i.e. substeps per physics step (default 1; valid 1..=64).
    /// 1 passes every test and is the fastest (benches/step.rs).
    pub substeps: usize,
    /// Multiplies the cables' axial rigidity `E A` (default 1; valid (0, 1e6]); e.g. 100 for the
    /// rigid limit.
    pub stiffness_scale: f64,
    /// Multiplies the cables' damping `c_i` (default 1; valid [0, 1e6]).
    pub cable_damping_scale: f64,
    /// How the pulleys are jointed (default `locked`, the fastest; see [`PulleyLayout`]).
    pub pulley_layout: PulleyLayout,
    /// How the payload disk is attached (default `free`; see [`PayloadJoint`]).
    pub payload_joint: PayloadJoint,
    /// How rapier is stepped (default `direct`; see [`Stepper`]).
    pub stepper: Stepper,
    /// Whole control periods between reading the encoders and applying the torque they produce
    /// (default 0; valid 0..=100): the torque computed at tick `k` acts from tick `k + N` on
    /// ([`crate::actuator::Delay`]); until then the static holding torques act.
    pub actuation_delay_ticks: usize,
    /// Time constant of the drives' current (torque) loop, `tau yd = u - y`, s (default 0: the
    /// torque follows the command within the step; valid [0, 1]) ([`crate::actuator::FirstOrderLag`],
    /// advanced every physics step).
    pub torque_time_constant_s: f64,
}

impl Default for SimConfig {
    fn default() -> Self {
        SimConfig {
            dt_s: 1e-4,
            control_rate_hz: 1000.0,
            settle_s: 0.5,
            substeps: 1,
            stiffness_scale: 1.0,
            cable_damping_scale: 1.0,
            pulley_layout: PulleyLayout::Locked,
            payload_joint: PayloadJoint::Free,
            stepper: Stepper::Direct,
            actuation_delay_ticks: 0,
            torque_time_constant_s: 0.0,
        }
    }
}

/// Everything a run needs besides the robot and the reference, validated: built only by
/// [`RunConfig::new`] (or deserialised through it), so every value lies in its range. `Default`
/// holds the documented defaults, which are valid (test `defaults_are_valid`).
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
#[serde(try_from = "RunTables", into = "RunTables")]
pub struct RunConfig {
    sim: SimConfig,
    controller: ControllerConfig,
    sensors: SensorConfig,
}

/// The three tables as written (`[sim]`, `[controller]`, `[sensors]`), unchecked.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct RunTables {
    pub sim: SimConfig,
    pub controller: ControllerConfig,
    pub sensors: SensorConfig,
}

/// `lo < v <= hi` (`open_lo`) or `lo <= v <= hi`, and finite.
fn in_range(key: &str, v: f64, lo: f64, hi: f64, open_lo: bool) -> Result<(), FieldError> {
    let ok = v.is_finite() && (if open_lo { v > lo } else { v >= lo }) && v <= hi;
    if ok {
        Ok(())
    } else {
        let l = if open_lo { "(" } else { "[" };
        Err(FieldError::new(key, v, format!("must be in {l}{lo}, {hi}]")))
    }
}

impl SimConfig {
    /// Check every key.
    fn check(&self) -> Result<(), FieldError> {
        in_range("sim.dt_s", self.dt_s, 0.0, 0.01, true)?;
        // at most one control tick per physics step, with rounding: `1 / dt_s` itself is valid
        // even when `control_rate_hz dt_s` rounds to just above 1 (100000 Hz at dt 1e-5 s)
        if !(self.control_rate_hz.is_finite()
            && self.control_rate_hz > 0.0
            && self.control_rate_hz * self.dt_s <= 1.0 + 4.0 * f64::EPSILON)
        {
            in_range(
                "sim.control_rate_hz",
                self.control_rate_hz,
                0.0,
                1.0 / self.dt_s,
                true,
            )?;
        }
        let ratio = 1.0 / (self.control_rate_hz * self.dt_s);
        if (ratio - ratio.round()).abs() > 1e-6 * ratio {
            return Err(FieldError::new(
                "sim.control_rate_hz",
                self.control_rate_hz,
                format!(
                    "1 / (control_rate_hz dt_s) = {ratio} must be a whole number of physics steps (dt_s = {})",
                    self.dt_s
                ),
            ));
        }
        in_range("sim.settle_s", self.settle_s, 0.0, 3600.0, false)?;
        if !(1..=64).contains(&self.substeps) {
            return Err(FieldError::new(
                "sim.substeps",
                self.substeps,
                "must be in 1..=64",
            ));
        }
        in_range("sim.stiffness_scale", self.stiffness_scale, 0.0, 1e6, true)?;
        in_range(
            "sim.cable_damping_scale",
            self.cable_damping_scale,
            0.0,
            1e6,
            false,
        )?;
        if self.actuation_delay_ticks > 100 {
            return Err(FieldError::new(
                "sim.actuation_delay_ticks",
                self.actuation_delay_ticks,
                "must be in 0..=100 control periods",
            ));
        }
        in_range(
            "sim.torque_time_constant_s",
            self.torque_time_constant_s,
            0.0,
            1.0,
            false,
        )?;
        Ok(())
    }

    /// Physics steps per control period.
    pub fn steps_per_tick(&self) -> usize {
        (1.0 / (self.control_rate_hz * self.dt_s)).round().max(1.0) as usize
    }
}

impl RunConfig {
    /// Check all three tables, and the observer bandwidths against the control rate: the one
    /// validation of a run's settings. The error names the key, the value and the valid range.
    pub fn new(
        sim: SimConfig,
        controller: ControllerConfig,
        sensors: SensorConfig,
    ) -> Result<Self, SimError> {
        sim.check()?;
        controller.check(sim.control_rate_hz)?;
        sensors.check(sim.control_rate_hz)?;
        Ok(RunConfig {
            sim,
            controller,
            sensors,
        })
    }

    /// `sim` with the default controller and sensors.
    pub fn with_sim(sim: SimConfig) -> Result<Self, SimError> {
        Self::new(sim, ControllerConfig::default(), SensorConfig::default())
    }

    /// `[sim]`.
    pub fn sim(&self) -> &SimConfig {
        &self.sim
    }

    /// `[controller]`.
    pub fn controller(&self) -> &ControllerConfig {
        &self.controller
    }

    /// `[sensors]`.
    pub fn sensors(&self) -> &SensorConfig {
        &self.sensors
    }

    /// The tables, to change and check again with [`RunTables::validate`].
    pub fn tables(&self) -> RunTables {
        self.clone().into()
    }
}

impl RunTables {
    /// Check the tables into a [`RunConfig`].
    pub fn validate(self) -> Result<RunConfig, SimError> {
        RunConfig::new(self.sim, self.controller, self.sensors)
    }
}

impl TryFrom<RunTables> for RunConfig {
    type Error = SimError;
    fn try_from(t: RunTables) -> Result<Self, SimError> {
        t.validate()
    }
}

impl From<RunConfig> for RunTables {
    fn from(c: RunConfig) -> Self {
        RunTables {
            sim: c.sim,
            controller: c.controller,
            sensors: c.sensors,
        }
    }
}

#[cfg(test)]
mod tests;

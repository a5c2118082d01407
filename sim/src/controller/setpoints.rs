//! The actuator-space setpoints of a reference: what a real machine's motion controller takes
//! from the plan, per control tick and per cable, computed with the controller's own model of
//! its drives and cables (so the export is what the simulated controller feeds forward when it
//! tracks without error).

use super::feedforward::{CablePlan, DriveModel};
use super::Controller;
use crate::config::ControllerConfig;
use crate::error::SimError;
use taut_robot::{FieldError, Reference};

/// Per-tick, per-cable setpoints (each per-cable field holds `ticks x cables` values, tick-major:
/// `value(k, i) = field[k * cables + i]`).
#[derive(Debug, Clone, PartialEq, Default)]
pub struct ActuatorSetpoints {
    /// Cables of the robot.
    pub cables: usize,
    /// Tick times `t_k = k / rate`, from 0 to the reference's end inclusive, s.
    pub time_s: Vec<f64>,
    /// The planned tension `max(tau_d(t_k), floor)`, N.
    pub tension_n: Vec<f64>,
    /// The free (unstretched) length to command, `l_free = (l + l_route) / (1 + tau / (E A))`
    /// with `l` the cable length at the planned position (the cable's elastic elongation at the
    /// planned tension removed), m.
    pub free_length_m: Vec<f64>,
    /// The drive pulley's angle `beta = (l0 - l_free) / r` (0 at the start's static
    /// equilibrium, positive winding in), rad.
    pub pulley_angle_rad: Vec<f64>,
    /// The pulley speed over the hold interval `[t_k, t_k + T]`:
    /// `(beta_f(t_k + T) - beta_f(t_k)) / T`, rad/s.
    pub pulley_speed_radps: Vec<f64>,
    /// The pulley acceleration at the middle of the hold interval, the second central difference
    /// of `beta_f` over `T / 2`, rad/s^2.
    pub pulley_accel_radps2: Vec<f64>,
    /// The feed-forward motor torque held over the interval, from the pulley equation
    /// `u = r tau(t_k + T/2) + J betadd + cv betad` (plus the controller's friction compensation
    /// `F_c sgn(betad)` when it has one), N m.
    pub motor_torque_nm: Vec<f64>,
}

impl ActuatorSetpoints {
    /// Ticks held.
    pub fn ticks(&self) -> usize {
        self.time_s.len()
    }
}

/// The setpoints of a reference of `duration_s` at `rate_hz`, for every payload kind: `compute(ff,
/// t)` evaluates the controller's model at `t` into `ff` (three evaluations per tick: `t_k`,
/// `t_k + T/2`, `t_k + T`). The tension `max(T(t_k), floor)`, the free length and pulley angle of
/// the cable length at that tension, the pulley speed over the hold interval and its acceleration
/// at the middle, and the torque `u = r T(t_k + T/2) + J betadd + cv betad` (plus the friction
/// compensation).
pub(crate) fn assemble<F: CablePlan>(
    drives: &[DriveModel],
    cfg: &ControllerConfig,
    duration_s: f64,
    rate_hz: f64,
    ff: &mut [F; 3],
    mut compute: impl FnMut(&mut F, f64) -> Result<(), SimError>,
) -> Result<ActuatorSetpoints, SimError> {
    if !(rate_hz.is_finite() && rate_hz > 0.0) {
        return Err(SimError::Config(FieldError::new(
            "rate_hz",
            rate_hz,
            "the setpoint rate must be a positive number of Hz",
        )));
    }
    let (m, t) = (drives.len(), 1.0 / rate_hz);
    let n = (duration_s / t).ceil().max(0.0) as usize;
    let floor = cfg.tension_floor_n;
    let fc = cfg.friction_compensation_nm;
    let mut out = ActuatorSetpoints {
        cables: m,
        ..Default::default()
    };
    for v in [
        &mut out.tension_n,
        &mut out.free_length_m,
        &mut out.pulley_angle_rad,
        &mut out.pulley_speed_radps,
        &mut out.pulley_accel_radps2,
        &mut out.motor_torque_nm,
    ] {
        v.reserve((n + 1) * m);
    }
    let half = 0.5 * t;
    for k in 0..=n {
        let t_k = k as f64 * t;
        let [f0, f1, f2] = ff;
        compute(f0, t_k)?;
        compute(f1, t_k + half)?;
        compute(f2, t_k + t)?;
        out.time_s.push(t_k);
        for (i, d) in drives.iter().enumerate() {
            let (b0, b1, b2) = (f0.beta_rad()[i], f1.beta_rad()[i], f2.beta_rad()[i]);
            let speed = (b2 - b0) / t;
            let accel = (b2 - 2.0 * b1 + b0) / (half * half);
            let tension = f0.tension_n()[i].max(floor);
            let free = d.cable.free_length_for(f0.length_m()[i], tension);
            let mut u = d.cable.radius_m * f1.tension_n()[i].max(floor)
                + d.inertia_kgm2 * accel
                + d.damping_nms * speed;
            if fc > 0.0 && speed.abs() > cfg.friction_deadband_radps {
                u += fc.copysign(speed);
            }
            out.tension_n.push(tension);
            out.free_length_m.push(free);
            out.pulley_angle_rad
                .push((d.cable.rest_length_m - free) / d.cable.radius_m);
            out.pulley_speed_radps.push(speed);
            out.pulley_accel_radps2.push(accel);
            out.motor_torque_nm.push(u);
        }
    }
    Ok(out)
}

impl Controller {
    /// The setpoints of `reference` at `rate_hz` (each held for `T = 1 / rate_hz`; the
    /// controller's own rate is `1 / period_s()`), from 0 to the reference's end inclusive (the
    /// hold interval of the last tick reaches past the end, where the reference rests). The
    /// controller's state is not touched beyond its feed-forward scratch.
    pub fn actuator_setpoints(
        &mut self,
        reference: &dyn Reference,
        rate_hz: f64,
    ) -> Result<ActuatorSetpoints, SimError> {
        let (model, drives, terms) = (&self.model, &self.drives, &mut self.terms);
        let out = assemble(
            drives,
            &self.cfg,
            reference.duration_s(),
            rate_hz,
            &mut self.ff,
            |f, t| f.compute(model, drives, reference, t, terms),
        );
        // the scratch now holds other times: the next control tick recomputes its feed-forward
        self.next_valid = false;
        out
    }
}

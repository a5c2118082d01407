//! The actuator-space setpoints of a reference: what a real machine's motion controller takes
//! from the plan, per control tick and per cable, computed with the controller's own model of
//! its drives and cables (so the export is what the simulated controller feeds forward when it
//! tracks without error).

use super::Controller;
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
        if !(rate_hz.is_finite() && rate_hz > 0.0) {
            return Err(SimError::Config(FieldError::new(
                "rate_hz",
                rate_hz,
                "the setpoint rate must be a positive number of Hz",
            )));
        }
        let (m, t) = (self.drives.len(), 1.0 / rate_hz);
        let n = (reference.duration_s() / t).ceil().max(0.0) as usize;
        let floor = self.cfg.tension_floor_n;
        let fc = self.cfg.friction_compensation_nm;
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
            let (model, drives, terms, ff) = (&self.model, &self.drives, &mut self.terms, &mut self.ff);
            ff[0].compute(model, drives, reference, t_k, terms)?;
            ff[1].compute(model, drives, reference, t_k + half, terms)?;
            ff[2].compute(model, drives, reference, t_k + t, terms)?;
            out.time_s.push(t_k);
            for (i, d) in drives.iter().enumerate() {
                let (b0, b1, b2) = (ff[0].beta_rad[i], ff[1].beta_rad[i], ff[2].beta_rad[i]);
                let speed = (b2 - b0) / t;
                let accel = (b2 - 2.0 * b1 + b0) / (half * half);
                let tension = ff[0].tension_n[i].max(floor);
                let free = d.cable.free_length_for(ff[0].length_m[i], tension);
                let mut u = d.cable.radius_m * ff[1].tension_n[i].max(floor)
                    + d.inertia_kgm2 * accel
                    + d.damping_nms * speed;
                if fc > 0.0 && speed.abs() > self.cfg.friction_deadband_radps {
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
        // the scratch now holds other times: the next control tick recomputes its feed-forward
        self.next_valid = false;
        Ok(out)
    }
}

//! The actuator-space setpoints of a rigid body's reference: the point payload's export
//! ([`crate::controller::ActuatorSetpoints`]) computed with the body controller's own model (its
//! tension distribution, cable lengths to the attachments, drives), so that the export is what
//! the simulated body controller feeds forward when it tracks without error.

use super::BodyController;
use crate::controller::ActuatorSetpoints;
use crate::error::SimError;
use taut_robot::{FieldError, Reference};

impl BodyController {
    /// The setpoints of `reference` at `rate_hz` (each held for `T = 1 / rate_hz`), from 0 to
    /// the reference's end inclusive, as [`crate::controller::Controller::actuator_setpoints`]
    /// gives a point payload's: the planned tension `max(T(t_k), floor)`, the free length and
    /// pulley angle of the attachment's cable length at that tension, the pulley speed over the
    /// hold interval and its acceleration at the middle, and the feed-forward torque
    /// `u = r T(t_k + T/2) + J betadd + cv betad` (plus the friction compensation). The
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
        let body = self.model.body().expect("checked in new");
        let half = 0.5 * t;
        for k in 0..=n {
            let t_k = k as f64 * t;
            let (drives, ff) = (&self.drives, &mut self.ff);
            ff[0].compute(&body, drives, reference, t_k)?;
            ff[1].compute(&body, drives, reference, t_k + half)?;
            ff[2].compute(&body, drives, reference, t_k + t)?;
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

//! Computed-torque control of a rigid-body payload through elastic cables: the point
//! controller's law ([`super`]) in pose space `q = (x, y, phi)`.
//!
//! Every control period `T`, with the motor encoders read at `t_k`:
//!
//! 1. **Pose estimate.** The cable lengths the motor encoders imply (with the stretch of the
//!    planned tensions), then the pose by the model's least-squares forward kinematics
//!    ([`taut_robot::Body::forward_kinematics`]) warm-started at the last estimate; a 3-D
//!    alpha-beta [`Observer`] (`observer_bandwidth_rad_per_s` on every coordinate) driven by the
//!    commanded pose acceleration of the previous tick gives `q^`, `qd^`.
//! 2. **Outer loop** in pose space, `a = qdd_d + K_D (qd_d - qd^) + K_P (q_d - q^)` with the same
//!    `K_P` (1/s^2) and `K_D` (1/s) for the orientation as for the position: the law is
//!    decoupled by the mass matrix, so each coordinate's error obeys `e'' + K_D e' + K_P e = 0`
//!    whatever its unit, and equal gains give the rotation the translation's bandwidth. The
//!    wrench `w = M(q^) qdd_d + h(q^, qd^) - g(q^) + w_fb` of the controller's model, the
//!    feedback's share `w_fb = M(q^) a_fb` (`a_fb = a - qdd_d`) bounded in cable space
//!    ([`bounded_feedback_wrench`]: the eigenvalues of `W^+ M W^+T` clipped at
//!    [`feedback_mass_bound_kg`], so that the motor encoders' view of the drive-cable modes is not
//!    fed back with more gain than the cables' damping carries; docs/model.md section 11.2), and
//!    the tensions
//!    [`body_tensions`] (unique for three cables, the exact distribution for more, floored at
//!    `tension_floor_n`; the fallback counted in [`ControlOutput::distribution_failed`]). With
//!    `feedback = false` the planned tensions.
//! 3. **Drives** exactly as for a point payload: the planned pulley angle `beta_f` from the
//!    cable length to the planned attachment and the planned tension, its central differences
//!    over the hold interval, the pulley-angle target for the commanded tension, and
//!    `u = r (tau_c + tau_d(t_m) - tau_d(t_k)) + J betadd_f + cv betad_f + K_pb (beta_r - beta)
//!    + K_db (betad_f - betad^)` (plus the nominal friction feed-forward when configured).
//!
//! Integral action, delay compensation, the stretch-rate damper and the cascaded structure's
//! task-space loop (`cascade_*`) of the point controller are not part of the body law: their keys
//! are refused for a body ([`BodyController::new`]); `controller.structure` does not change the
//! body's law (its gains `kp_per_s2`, `kd_per_s` are set with `structure = "computed_torque"`).
//!
//! The controller calibrates `l0` like the world: `beta = 0` at the start pose with the static
//! tensions of its own model.

mod setpoints;

use super::body_model::{
    body_tensions, bounded_feedback_wrench, drive_torques, feedback_mass_bound_kg, locate_pose,
    BodyFeedforward,
};
use super::feedforward::DriveModel;
use super::ControlOutput;
use crate::cable::Cable;
use crate::config::{ControllerConfig, RunConfig};
use crate::error::SimError;
use crate::observer::Observer;
use crate::sensors::Measurement;
use nalgebra::{Vector2, Vector3};
use taut_robot::{Reference, Robot};

/// What the body controller believed about the orientation at one tick.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct OrientationEstimate {
    /// The orientation from the motor encoders' forward kinematics, rad.
    pub encoder_phi_rad: f64,
    /// The observer's orientation, rad, and rate, rad/s.
    pub estimated_phi_rad: f64,
    pub estimated_phid_radps: f64,
}

/// The computed-torque controller of a rigid-body payload with its observers.
#[derive(Debug, Clone)]
pub struct BodyController {
    model: Robot,
    cfg: ControllerConfig,
    period_s: f64,
    drives: Vec<DriveModel>,
    /// The bound on the feedback's cable-space mass, kg ([`feedback_mass_bound_kg`]).
    feedback_mass_max_kg: f64,
    pose: Observer<3>,
    pulleys: Vec<Observer<1>>,
    accel_prev: [f64; 3],
    pulley_accel_prev: Vec<f64>,
    ff: [BodyFeedforward; 3],
    next_valid: bool,
    started: bool,
    lengths: Vec<f64>,
    betad_f: Vec<f64>,
    betadd_f: Vec<f64>,
    out: ControlOutput,
}

/// Which law refuses the point controller's keys, in its messages.
pub(crate) struct Law {
    /// "the rigid-body controller"
    pub(crate) controller: &'static str,
    /// "a rigid body"
    pub(crate) payload: &'static str,
    /// "pose"
    pub(crate) space: &'static str,
    /// "the body's"
    pub(crate) owner: &'static str,
}

/// The rigid body's law.
const BODY_LAW: Law = Law {
    controller: "the rigid-body controller",
    payload: "a rigid body",
    space: "pose",
    owner: "the body's",
};

/// The point controller's keys the pose- or joint-space law does not have, when set.
pub(crate) fn refuse_point_only(cfg: &ControllerConfig, law: &Law) -> Result<(), SimError> {
    let why = format!("{} has no such term; remove the key", law.controller);
    let why = why.as_str();
    if cfg.ki_per_s3 != 0.0 {
        return Err(SimError::config("controller.ki_per_s3", cfg.ki_per_s3, why));
    }
    if cfg.delay_compensation_s != 0.0 {
        return Err(SimError::config(
            "controller.delay_compensation_s",
            cfg.delay_compensation_s,
            why,
        ));
    }
    let d = ControllerConfig::default();
    for (key, v, default) in [
        (
            "controller.cascade_integral_rate_per_s",
            cfg.cascade_integral_rate_per_s,
            d.cascade_integral_rate_per_s,
        ),
        (
            "controller.cascade_proportional_gain",
            cfg.cascade_proportional_gain,
            d.cascade_proportional_gain,
        ),
        (
            "controller.cascade_correction_limit_m",
            cfg.cascade_correction_limit_m,
            d.cascade_correction_limit_m,
        ),
    ] {
        if v != default {
            return Err(SimError::config(
                key,
                v,
                format!(
                    "{} is controlled by computed torque in {} space (the cascaded structure is \
                     built for point payloads); remove the key, and tune {} loop with structure = \
                     \"computed_torque\" and kp_per_s2, kd_per_s",
                    law.payload, law.space, law.owner
                ),
            ));
        }
    }
    if cfg.stretch_damping_ns_per_m != 0.0 {
        return Err(SimError::config(
            "controller.stretch_damping_ns_per_m",
            cfg.stretch_damping_ns_per_m,
            why,
        ));
    }
    Ok(())
}

impl BodyController {
    /// A controller for the rigid-body robot `robot` (its model uses `controller.payload_mass_kg`
    /// if given) with the settings of `run`, calibrated at rest at the pose `start`.
    pub fn new(robot: &Robot, run: &RunConfig, start: Vector3<f64>) -> Result<Self, SimError> {
        let (cfg, sim): (&ControllerConfig, _) = (run.controller(), run.sim());
        refuse_point_only(cfg, &BODY_LAW)?;
        let model = match cfg.payload_mass_kg {
            Some(m) => robot.with_payload_mass(m),
            None => robot.clone(),
        };
        let body = model.body().ok_or_else(|| {
            SimError::World(format!(
                "robot {:?} has no rigid-body payload: control it with Controller",
                model.params.name
            ))
        })?;
        let t0 = body.static_tensions(start).map_err(|e| {
            SimError::Reference(format!(
                "the controller's model: start pose ({:.4} m, {:.4} m, {:.4} rad): {e}",
                start.x, start.y, start.z
            ))
        })?;
        let drives: Vec<DriveModel> = model
            .params
            .cables
            .iter()
            .enumerate()
            .map(|(i, c)| {
                let cable =
                    Cable::from_params(c, sim.stiffness_scale, sim.cable_damping_scale, 0.0).with_guide(c);
                let mut d = DriveModel {
                    cable,
                    inertia_kgm2: c.pulley_inertia_kgm2,
                    damping_nms: c.pulley_damping_nms,
                };
                let l = d.length_m(body.attachment_world(start, i));
                d.cable.rest_length_m = d.cable.free_length_for(l, t0[i]);
                d
            })
            .collect();
        let m = drives.len();
        let period_s = 1.0 / sim.control_rate_hz;
        Ok(BodyController {
            feedback_mass_max_kg: feedback_mass_bound_kg(&drives),
            cfg: cfg.clone(),
            period_s,
            pose: Observer::new(cfg.observer_bandwidth_rad_per_s, period_s, start.into()),
            pulleys: vec![Observer::new(cfg.pulley_observer_bandwidth_rad_per_s, period_s, [0.0]); m],
            accel_prev: [0.0; 3],
            pulley_accel_prev: vec![0.0; m],
            ff: Default::default(),
            next_valid: false,
            started: false,
            lengths: Vec::with_capacity(m),
            betad_f: vec![0.0; m],
            betadd_f: vec![0.0; m],
            out: ControlOutput {
                torque_nm: vec![0.0; m],
                commanded_tension_n: vec![0.0; m],
                planned_tension_n: vec![0.0; m],
                orientation: Some(OrientationEstimate {
                    encoder_phi_rad: start.z,
                    estimated_phi_rad: start.z,
                    estimated_phid_radps: 0.0,
                }),
                ..Default::default()
            },
            drives,
            model,
        })
    }

    /// The controller's model.
    pub fn model(&self) -> &Robot {
        &self.model
    }

    /// Control period, s.
    pub fn period_s(&self) -> f64 {
        self.period_s
    }

    /// The feed-forward at `t`, `t + T/2`, `t + T` (the first reused from the last tick's third
    /// when the times match).
    fn feedforwards(&mut self, reference: &dyn Reference, t_k: f64) -> Result<(), SimError> {
        let t = self.period_s;
        let body = self.model.body().expect("checked in new");
        let (drives, ff) = (&self.drives, &mut self.ff);
        let reused = self.next_valid && (ff[2].time_s - t_k).abs() < 1e-9 * t;
        self.next_valid = false;
        if reused {
            ff.swap(0, 2);
        } else {
            ff[0].compute(&body, drives, reference, t_k)?;
        }
        ff[1].compute(&body, drives, reference, t_k + 0.5 * t)?;
        ff[2].compute(&body, drives, reference, t_k + t)?;
        self.next_valid = true;
        Ok(())
    }

    /// One control tick at `time_s` with encoder readings `m`; the output is held until the next
    /// tick.
    pub fn update(
        &mut self,
        time_s: f64,
        reference: &dyn Reference,
        m: &Measurement,
    ) -> Result<&ControlOutput, SimError> {
        let t = self.period_s;
        let n = self.drives.len();
        self.feedforwards(reference, time_s)?;
        let half = 0.5 * t;
        for i in 0..n {
            let (k, mid, next) = (
                self.ff[0].beta_rad[i],
                self.ff[1].beta_rad[i],
                self.ff[2].beta_rad[i],
            );
            self.betad_f[i] = (next - k) / t;
            self.betadd_f[i] = (next - 2.0 * mid + k) / (half * half);
        }
        self.out.planned_tension_n.copy_from_slice(&self.ff[0].tension_n);
        let planned = self.ff[0].sample;
        let body = self.model.body().expect("checked in new");

        // the pose from the motor encoders, and the observers
        let guess = Vector3::from(self.pose.position);
        let y = locate_pose(
            &body,
            &self.drives,
            &m.pulley_angle_rad,
            &self.out.planned_tension_n,
            guess,
            &mut self.lengths,
        );
        if self.started {
            self.pose.update(self.accel_prev, y.into());
            for (i, o) in self.pulleys.iter_mut().enumerate() {
                o.update([self.pulley_accel_prev[i]], [m.pulley_angle_rad[i]]);
            }
        } else {
            self.pose.position = y.into();
            for (o, &b) in self.pulleys.iter_mut().zip(&m.pulley_angle_rad) {
                o.position = [b];
            }
            self.started = true;
        }
        let q_hat = Vector3::from(self.pose.position);
        let qd_hat = Vector3::from(self.pose.rate);

        let floor = self.cfg.tension_floor_n;
        let [q_d, qd_d, qdd_d] = planned.pose();
        let (accel, failed) = if self.cfg.feedback {
            let a = qdd_d + self.cfg.kd_per_s * (qd_d - qd_hat) + self.cfg.kp_per_s2 * (q_d - q_hat);
            let a_fb = a - qdd_d;
            let bound = self.feedback_mass_max_kg;
            let w = match bounded_feedback_wrench(&body, q_hat, a_fb, bound)? {
                Some(feedback) => body.required_wrench(q_hat, qd_hat, qdd_d) + feedback,
                None => body.required_wrench(q_hat, qd_hat, a),
            };
            let failed = body_tensions(&body, q_hat, w, floor, &mut self.out.commanded_tension_n)?;
            (a, failed)
        } else {
            self.out
                .commanded_tension_n
                .copy_from_slice(&self.ff[0].tension_n);
            (qdd_d, false)
        };
        for v in &mut self.out.commanded_tension_n {
            *v = v.max(floor);
        }

        drive_torques(
            &self.cfg,
            &self.drives,
            (&self.ff[0].length_m, &self.ff[0].tension_n),
            &self.ff[1].tension_n,
            (&self.betad_f, &self.betadd_f),
            &self.out.commanded_tension_n,
            &m.pulley_angle_rad,
            &self.pulleys,
            &mut self.out.torque_nm,
        );
        // the acceleration expected over the hold interval, at its middle
        let [_, _, qdd_mid] = self.ff[1].sample.pose();
        let accel = accel + qdd_mid - qdd_d;
        self.accel_prev = accel.into();
        self.pulley_accel_prev.copy_from_slice(&self.betadd_f);
        let out = &mut self.out;
        out.planned = planned;
        out.encoder_x_m = Vector2::new(y.x, y.y);
        out.estimated_x_m = q_hat.xy();
        out.estimated_xd_mps = qd_hat.xy();
        out.distribution_failed = failed;
        out.orientation = Some(OrientationEstimate {
            encoder_phi_rad: y.z,
            estimated_phi_rad: q_hat.z,
            estimated_phid_radps: qd_hat.z,
        });
        Ok(&self.out)
    }
}

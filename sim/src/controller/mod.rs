//! Control of the payload through elastic cables (docs/model.md section 5), one controller for
//! every point-payload robot, with two structures (`controller.structure`): `cascaded` (the
//! default: step 2b) and `computed_torque` (the paper's: step 2). Steps 1, 3 and 4 are shared. A
//! rigid-body payload has the computed-torque law in pose space ([`BodyController`], `body.rs`),
//! a passive chain the same law in joint space ([`ChainController`], `chain.rs`).
//!
//! Every control period `T`, with the encoders read at `t_k`:
//!
//! 1. **Payload estimate.** With an arm: `x_enc = fk(phi1, phi1 + phi2r)` from the link encoders
//!    (one count moves the TCP by up to ~0.2 mm). With `motor_encoder_fusion` (default) the
//!    measurement fed to the observer is `y = x_mot + b`: `x_mot` the payload located by the cable
//!    lengths the motor encoders imply (29 um of cable per count; two circles for two cables, least
//!    squares for more, [`crate::locate`]), `b` a first-order low-pass (`fusion_time_constant_s`)
//!    of `x_enc - x_mot`, so the link encoders fix the absolute position and the finer motor
//!    encoders the fast part. Without an arm `y = x_mot` (the motor encoders are all there is).
//!    Position and velocity `x^`, `xd^` then come from an alpha-beta [`Observer`] driven by the
//!    commanded acceleration of the previous tick. (A plain difference of `x_enc` at 1 kHz would be
//!    0.2 m/s per count.)
//! 2. **Outer loop** with the controller's own model (whose payload mass may differ):
//!    `a = xdd_d + K_D (xd_d - xd^) + K_P (x_d - x^)`; the commanded tensions, floored at
//!    `tension_floor_n`, are eq. 4 `tau_c = B(x^) a - C(x^) (J^-1 xd^)^2 + d(x^)` where they are
//!    unique (as many cables as degrees of freedom), and the exact distribution
//!    `T_c = distribute(x^, w)` of the required wrench `w = M_x a - N_S (J^-1 xd^)^2 + w_0`
//!    (`M (a - g)` without an arm) for a redundant robot; where no tensions within the bounds give
//!    `w` the minimum-norm tensions clamped to the bounds ([`crate::tension::distribute`],
//!    counted in [`ControlOutput::distribution_failed`]). With `feedback = false`:
//!    `tau_c = tau_d`, the model's tensions along the plan (at `x_d, xd_d, xdd_d`).
//!
//! **2b. Cascaded**, in place of 2 (`cascade.rs`): `tau_c = tau_d`, and the payload error moves
//! the pulley targets to those of `x_t = x_d + dx + k_p (x_d - x^)`, `dx += T w_i (x_d - x^)`
//! (clamped).
//!
//! 3. **Elastic cables.** The planned pulley angle `beta_f(t) = (l0 - l_free(l(x_d), tau_d)) / r`,
//!    `l_free(l, tau) = (l + l_route) / (1 + tau / (E A))`, is evaluated at `t_k`, `t_k + T/2` and
//!    `t_k + T`; central differences give `betad_f`, `betadd_f` at the middle of the hold interval
//!    `t_m = t_k + T/2`. The pulley-angle target is `beta_r = (l0 - l_free(l(x_d), tau_c)) / r`
//!    (`l(x_t)` with the cascade).
//! 4. **Motor torque** of each drive from the pulley equation `J betadd + cv betad = u - r tau`:
//!    `u = r (tau_c + tau_d(t_m) - tau_d(t_k)) + J betadd_f + cv betad_f
//!         + K_pb (beta_r - beta_enc) + K_db (betad_f - betad^)`,
//!    held (zero-order hold) until the next tick; `betad^` from an alpha-beta observer on the motor
//!    encoder driven by `betadd_f`. The feed-forward is taken at `t_m` because a held torque acts
//!    on average at the middle of its interval.
//!
//! Options a real machine would run (all off by default): integral action on the payload error
//! (computed torque),
//! `a += K_I z` with `z = sum T (x_d - x^)` and each component of `K_I z` clamped
//! (anti-windup, `ki_per_s3`, `integral_limit_mps2`; the observer is not told about `K_I z`, which
//! balances a force the model lacks rather than accelerating the payload); nominal Coulomb
//! friction feed-forward `u += F_c sgn(betad_f)` outside a dead band on the planned pulley speed
//! (`friction_compensation_nm`, `friction_deadband_radps`); delay compensation
//! (`delay_compensation_s = L`): the law evaluated for `t_k + L` with the states predicted to it
//! from the observers, the observers fed the command that acts now.
//!
//! Composite term (`stretch_damping_ns_per_m = c_s`, off by default): each drive adds
//! `r c_s (ed_f - ed^)`, the planned cable stretch rate `ed_f = -e(x_d) . xd_d + r betad_f` less
//! the estimated `ed^ = -e(x_p) . xd_p + r betad_p` (`e` the model's pull direction): a damper on
//! the fast drive-cable modes acting through the motor (the singular-perturbation fast part).
//!
//! Cable damping: under computed torque the motor-encoder fusion feeds the lightly damped
//! drive-cable mode back and the Padova loop goes unstable below ~0.3x of the 150 N s/m cable
//! damping; the cascade holds from 0.02x to 1x with 0-3 ticks of delay (`cascade.rs` says why;
//! `sim/tests/plant_damping.rs`, `tests/controller_grid.rs`).
//!
//! Guide pulleys: the controller models the guide pulleys of ITS robot file (a design dimension:
//! `l = rho theta + |P - T|` in the lengths above, and the motor-encoder position less the wrap's
//! excess at the current estimate); the pull directions of eq. 4 stay the point exits'. A guide
//! the model does not have is a length error the loop cannot correct (measured: 8.5 mm on T1 with
//! rho = 15 mm), since a millimetre of cable length is ~140 N of tension.
//!
//! The controller calibrates `l0` like the world: `beta = 0` at the start point with the static
//! tensions of its own model ([`crate::tension::static_tensions`]). Its cable model is the robot
//! file's cables with the simulation's stiffness and damping scales (it knows the cables it drives).

mod body;
mod body_model;
mod cascade;
mod chain;
mod estimate;
mod feedforward;
mod setpoints;

pub use crate::locate::{multilaterate, trilaterate};
pub use body::{BodyController, OrientationEstimate};
pub use chain::{chain_model, joint_reference, ChainController};
pub use setpoints::ActuatorSetpoints;

use crate::cable::Cable;
use crate::config::{ControlStructure, ControllerConfig, RunConfig};
use crate::error::SimError;
use crate::observer::Observer;
use crate::sensors::Measurement;
use crate::tension::static_tensions;
use cascade::TaskCorrection;
use estimate::MotorLocator;
use feedforward::{model_tensions, DriveModel, Feedforward};
use nalgebra::Vector2;
use taut_robot::{DynamicTerms, Reference, ReferenceSample, Robot};

/// The controller's output for one tick, with what it believed (one entry per cable in the
/// per-cable fields).
#[derive(Debug, Clone, PartialEq, Default)]
pub struct ControlOutput {
    /// Motor torques to hold until the next tick (before saturation), N m.
    pub torque_nm: Vec<f64>,
    /// Commanded tensions `tau_c`, N.
    pub commanded_tension_n: Vec<f64>,
    /// Planned tensions `tau_d(t_k)` (the model's along the plan), N.
    pub planned_tension_n: Vec<f64>,
    /// The reference at `t_k`.
    pub planned: ReferenceSample,
    /// The payload from the encoders alone: the link encoders' direct kinematics with an arm,
    /// the motor encoders' location without, m.
    pub encoder_x_m: Vector2<f64>,
    /// Observer estimates of the payload position, m, and velocity, m/s.
    pub estimated_x_m: Vector2<f64>,
    pub estimated_xd_mps: Vector2<f64>,
    /// The tension distribution found no tensions within the bounds for the commanded wrench
    /// this tick (the fallback was used; redundant robots only).
    pub distribution_failed: bool,
    /// A rigid-body payload's orientation as the controller saw it (`None`: a point payload).
    pub orientation: Option<OrientationEstimate>,
    /// A passive chain's planned coordinates `q_d` and the observer's `q^`, rad (empty without
    /// a chain).
    pub planned_joint_rad: Vec<f64>,
    pub estimated_joint_rad: Vec<f64>,
}

/// The controller (either structure) with its observers.
#[derive(Debug, Clone)]
pub struct Controller {
    model: Robot,
    cfg: ControllerConfig,
    period_s: f64,
    drives: Vec<DriveModel>,
    tcp: Observer<2>,
    pulleys: Vec<Observer<1>>,
    accel_prev: [f64; 2],
    pulley_accel_prev: Vec<f64>,
    /// The last `round(L / T)` (payload, pulley) accelerations commanded, a ring with its next
    /// slot: with a compensated delay `L` the observers propagate with the command that acts now,
    /// not the newest one (empty at `L = 0`).
    accel_ring: Vec<([f64; 2], Vec<f64>)>,
    ring_next: usize,
    /// The feed-forward at `t_a`, `t_a + T/2`, `t_a + T` (the last kept for the next tick).
    ff: [Feedforward; 3],
    next_valid: bool,
    started: bool,
    /// Low-passed `x_enc - x_mot`, m (with an arm).
    fusion_bias: Vector2<f64>,
    fusion_gain: f64,
    locator: MotorLocator,
    /// Planned tensions at the current tick (for the stretch of the motor-encoder position), N.
    stretch_tension: Vec<f64>,
    /// `z = sum T (x_d - x^)`, m s (integral action, `ki_per_s3 > 0` only).
    integral: Vector2<f64>,
    /// The cascaded structure's task-space loop, and the offset of the pulley targets it gave
    /// this tick, m.
    cascade: TaskCorrection,
    target_offset: Vector2<f64>,
    /// Scratch: the model's dynamic terms (their storage reused every tick).
    terms: DynamicTerms,
    /// Scratch: the acting pulley accelerations, the predicted pulley states.
    acting_pulley: Vec<f64>,
    pulley_p: Vec<f64>,
    pulley_rate_p: Vec<f64>,
    betad_f: Vec<f64>,
    betadd_f: Vec<f64>,
    out: ControlOutput,
}

impl Controller {
    /// A controller for the robot `robot` (its model uses `controller.payload_mass_kg` if
    /// given), with the settings of `run` (`[controller]`, and the rate and cable scales of
    /// `[sim]`), calibrated at rest at `start` (the reference's start point).
    pub fn new(robot: &Robot, run: &RunConfig, start: Vector2<f64>) -> Result<Self, SimError> {
        let (cfg, sim): (&ControllerConfig, _) = (run.controller(), run.sim());
        let model = match cfg.payload_mass_kg {
            Some(m) => robot.with_payload_mass(m),
            None => robot.clone(),
        };
        let t0 = static_tensions(&model, start).map_err(|e| match e {
            SimError::Reference(why) => SimError::Reference(format!("the controller's model: {why}")),
            other => other,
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
                d.cable.rest_length_m = d.cable.free_length_for(d.length_m(start), t0[i]);
                d
            })
            .collect();
        let m = drives.len();
        let period_s = 1.0 / sim.control_rate_hz;
        let lag_ticks = (cfg.delay_compensation_s / period_s).round() as usize;
        Ok(Controller {
            cfg: cfg.clone(),
            period_s,
            tcp: Observer::new(cfg.observer_bandwidth_rad_per_s, period_s, [start.x, start.y]),
            pulleys: vec![Observer::new(cfg.pulley_observer_bandwidth_rad_per_s, period_s, [0.0]); m],
            accel_prev: [0.0; 2],
            pulley_accel_prev: vec![0.0; m],
            accel_ring: vec![([0.0; 2], vec![0.0; m]); lag_ticks],
            ring_next: 0,
            ff: Default::default(),
            next_valid: false,
            started: false,
            fusion_bias: Vector2::zeros(),
            fusion_gain: 1.0 - (-period_s / cfg.fusion_time_constant_s).exp(),
            locator: MotorLocator::new(&drives),
            stretch_tension: t0,
            integral: Vector2::zeros(),
            cascade: TaskCorrection::new(
                cfg.cascade_integral_rate_per_s,
                cfg.cascade_proportional_gain,
                cfg.cascade_correction_limit_m,
            ),
            target_offset: Vector2::zeros(),
            terms: DynamicTerms::default(),
            acting_pulley: vec![0.0; m],
            pulley_p: vec![0.0; m],
            pulley_rate_p: vec![0.0; m],
            betad_f: vec![0.0; m],
            betadd_f: vec![0.0; m],
            out: ControlOutput {
                torque_nm: vec![0.0; m],
                commanded_tension_n: vec![0.0; m],
                planned_tension_n: vec![0.0; m],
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

    /// Integral action with anti-windup: `z += T e`, then each component of `K_I z` clamped to
    /// `+-integral_limit_mps2` (and `z` with it, so the integrator stops at the clamp);
    /// returns `K_I z`, m/s^2.
    fn integral_term(&mut self, error_m: Vector2<f64>) -> Vector2<f64> {
        let (ki, lim) = (self.cfg.ki_per_s3, self.cfg.integral_limit_mps2);
        self.integral += self.period_s * error_m;
        self.integral = self.integral.map(|z| (ki * z).clamp(-lim, lim) / ki);
        ki * self.integral
    }

    /// The feed-forward at `t_a`, `t_a + T/2`, `t_a + T` into `self.ff` (the first reused from
    /// the last tick's third when the times match).
    fn feedforwards(&mut self, reference: &dyn Reference, t_a: f64) -> Result<(), SimError> {
        let t = self.period_s;
        let (model, drives, terms, ff) = (&self.model, &self.drives, &mut self.terms, &mut self.ff);
        let reused = self.next_valid && (ff[2].time_s - t_a).abs() < 1e-9 * t;
        self.next_valid = false;
        if reused {
            ff.swap(0, 2);
        } else {
            ff[0].compute(model, drives, reference, t_a, terms)?;
        }
        ff[1].compute(model, drives, reference, t_a + 0.5 * t, terms)?;
        ff[2].compute(model, drives, reference, t_a + t, terms)?;
        self.next_valid = true;
        Ok(())
    }

    /// The payload measurement fed to the observer (module docs, 1), and the payload from the
    /// encoders alone.
    fn measure(&mut self, m: &Measurement) -> (Vector2<f64>, Vector2<f64>) {
        let guess = Vector2::from(self.tcp.position);
        let x_enc = match (m.link, self.model.arm()) {
            (Some(l), Some(arm)) => Some(arm.fk(Vector2::new(l.phi1_rad, l.phi1_rad + l.phi2r_rad))),
            _ => None,
        };
        match x_enc {
            None => {
                let x_mot =
                    self.locator
                        .locate(&self.drives, &m.pulley_angle_rad, &self.stretch_tension, guess);
                (x_mot, x_mot)
            }
            Some(x_enc) if self.cfg.motor_encoder_fusion => {
                let x_mot =
                    self.locator
                        .locate(&self.drives, &m.pulley_angle_rad, &self.stretch_tension, guess);
                if self.started {
                    self.fusion_bias += self.fusion_gain * (x_enc - x_mot - self.fusion_bias);
                } else {
                    self.fusion_bias = x_enc - x_mot;
                }
                (x_mot + self.fusion_bias, x_enc)
            }
            Some(x_enc) => (x_enc, x_enc),
        }
    }

    /// One control tick at `time_s` with encoder readings `m`; the output is held by the
    /// controller until the next tick.
    pub fn update(
        &mut self,
        time_s: f64,
        reference: &dyn Reference,
        m: &Measurement,
    ) -> Result<&ControlOutput, SimError> {
        let t = self.period_s;
        let n = self.drives.len();
        // The law is evaluated for the moment the torque acts, t_a = t_k + L (L = 0 unless the
        // controller compensates a delay). Feed-forward at t_a (cached from the last tick when it
        // matches), t_a + T/2, t_a + T.
        let lead_s = self.cfg.delay_compensation_s;
        let t_a = time_s + lead_s;
        self.feedforwards(reference, t_a)?;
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

        // the reference at t_k itself (what the measurements are compared with)
        let planned_now = if lead_s > 0.0 {
            let now = reference.reference_at(time_s);
            let out = &mut self.out.planned_tension_n;
            model_tensions(
                &self.model,
                now.x_m,
                now.xd_mps,
                now.xdd_mps2,
                0.0,
                &mut self.terms,
                out,
            )?;
            now
        } else {
            self.out.planned_tension_n.copy_from_slice(&self.ff[0].tension_n);
            self.ff[0].sample
        };

        // the payload from the encoders, and the observers
        self.stretch_tension.copy_from_slice(&self.out.planned_tension_n);
        let (y, x_enc) = self.measure(m);
        if self.started {
            let a = if self.accel_ring.is_empty() {
                self.acting_pulley.copy_from_slice(&self.pulley_accel_prev);
                self.accel_prev
            } else {
                let slot = &mut self.accel_ring[self.ring_next];
                let a = slot.0;
                self.acting_pulley.copy_from_slice(&slot.1);
                slot.0 = self.accel_prev;
                slot.1.copy_from_slice(&self.pulley_accel_prev);
                self.ring_next = (self.ring_next + 1) % self.accel_ring.len();
                a
            };
            self.tcp.update(a, [y.x, y.y]);
            for (i, o) in self.pulleys.iter_mut().enumerate() {
                o.update([self.acting_pulley[i]], [m.pulley_angle_rad[i]]);
            }
        } else {
            // at rest at the start pose
            self.tcp.position = [y.x, y.y];
            for (o, &b) in self.pulleys.iter_mut().zip(&m.pulley_angle_rad) {
                o.position = [b];
            }
            self.started = true;
        }
        let x_hat = Vector2::from(self.tcp.position);
        let xd_hat = Vector2::from(self.tcp.rate);
        // states predicted to t_a with the acceleration the observers expect (identity at L = 0)
        let (x_p, xd_p) = if lead_s > 0.0 {
            let a = Vector2::from(self.accel_prev);
            let l2 = 0.5 * lead_s * lead_s;
            for (i, o) in self.pulleys.iter().enumerate() {
                let pa = self.pulley_accel_prev[i];
                self.pulley_p[i] = o.position[0] + lead_s * o.rate[0] + l2 * pa;
                self.pulley_rate_p[i] = o.rate[0] + lead_s * pa;
            }
            (x_hat + lead_s * xd_hat + l2 * a, xd_hat + lead_s * a)
        } else {
            self.pulley_p.copy_from_slice(&m.pulley_angle_rad);
            for (i, o) in self.pulleys.iter().enumerate() {
                self.pulley_rate_p[i] = o.rate[0];
            }
            (x_hat, xd_hat)
        };

        let planned = self.ff[0].sample;
        let floor = self.cfg.tension_floor_n;
        let cascaded = self.cfg.structure == ControlStructure::Cascaded;
        let (accel, failed) = if self.cfg.feedback && cascaded {
            // the planned tensions; the payload error moves the pulley targets
            self.target_offset = self.cascade.update(planned_now.x_m - x_hat, t);
            self.out
                .commanded_tension_n
                .copy_from_slice(&self.ff[0].tension_n);
            (planned.xdd_mps2, false)
        } else if self.cfg.feedback {
            let a = planned.xdd_mps2
                + self.cfg.kd_per_s * (planned.xd_mps - xd_p)
                + self.cfg.kp_per_s2 * (planned.x_m - x_p);
            // the integral term balances an unmodelled force: it is not an acceleration the
            // observer should expect, so it is left out of `accel`
            let a_i = if self.cfg.ki_per_s3 > 0.0 {
                a + self.integral_term(planned.x_m - x_p)
            } else {
                a
            };
            let out = &mut self.out.commanded_tension_n;
            let terms = &mut self.terms;
            (a, model_tensions(&self.model, x_p, xd_p, a_i, floor, terms, out)?)
        } else {
            self.out
                .commanded_tension_n
                .copy_from_slice(&self.ff[0].tension_n);
            (planned.xdd_mps2, false)
        };
        for v in &mut self.out.commanded_tension_n {
            *v = v.max(floor);
        }

        let fc = self.cfg.friction_compensation_nm;
        let c_s = self.cfg.stretch_damping_ns_per_m;
        for i in 0..n {
            let d = &self.drives[i];
            let (ff_k, ff_m) = (&self.ff[0], &self.ff[1]);
            let tension_c = self.out.commanded_tension_n[i];
            let r = d.cable.radius_m;
            let length = if cascaded {
                d.length_m(planned.x_m + self.target_offset)
            } else {
                ff_k.length_m[i]
            };
            let beta_r = d.beta_for(length, tension_c);
            let lead = ff_m.tension_n[i].max(floor) - ff_k.tension_n[i].max(floor);
            let (betad_f, betadd_f) = (self.betad_f[i], self.betadd_f[i]);
            let mut u = r * (tension_c + lead)
                + d.inertia_kgm2 * betadd_f
                + d.damping_nms * betad_f
                + self.cfg.pulley_kp_nm_per_rad * (beta_r - self.pulley_p[i])
                + self.cfg.pulley_kd_nms_per_rad * (betad_f - self.pulley_rate_p[i]);
            if fc > 0.0 && betad_f.abs() > self.cfg.friction_deadband_radps {
                u += fc.copysign(betad_f);
            }
            if c_s > 0.0 {
                // ed = -e . xd + r betad, planned and estimated
                let planned_rate = -d.cable.geometry(planned.x_m).1.dot(&planned.xd_mps) + r * betad_f;
                let rate = -d.cable.geometry(x_p).1.dot(&xd_p) + r * self.pulley_rate_p[i];
                u += r * c_s * (planned_rate - rate);
            }
            self.out.torque_nm[i] = u;
        }
        // the acceleration expected over the hold interval, at its middle
        let accel = accel + self.ff[1].sample.xdd_mps2 - planned.xdd_mps2;
        self.accel_prev = [accel.x, accel.y];
        self.pulley_accel_prev.copy_from_slice(&self.betadd_f);
        let out = &mut self.out;
        out.planned = planned_now;
        out.encoder_x_m = x_enc;
        out.estimated_x_m = x_hat;
        out.estimated_xd_mps = xd_hat;
        out.distribution_failed = failed;
        Ok(&self.out)
    }
}

//! Computed-torque control of the payload through elastic cables (docs/model.md section 5).
//!
//! Every control period `T`, with the encoders read at `t_k`:
//!
//! 1. **TCP estimate.** `x_enc = fk(phi1, phi1 + phi2r)` from the link encoders (one count moves
//!    the TCP by up to ~0.2 mm). With `motor_encoder_fusion` (default) the measurement fed to the
//!    observer is `y = x_mot + b`: `x_mot` the TCP located by the two cable lengths the motor
//!    encoders imply (29 um of cable per count, [`trilaterate`]), `b` a first-order low-pass
//!    (`fusion_time_constant_s`) of `x_enc - x_mot`, so the link encoders fix the absolute position
//!    and the finer motor encoders the fast part. Position and velocity `x^`, `xd^` then come from
//!    an alpha-beta [`Observer`] driven by the commanded acceleration of the previous tick. (A
//!    plain difference of `x_enc` at 1 kHz would be 0.2 m/s per count.)
//! 2. **Outer loop** (eq. 4 with the controller's own model, whose payload mass may differ):
//!    `a = xdd_d + K_D (xd_d - xd^) + K_P (x_d - x^)`, `tau_c = B(x^) a - C(x^) (J^-1 xd^)^2 + d(x^)`,
//!    floored at `tension_floor_n`. With `feedback = false`: `tau_c = tau_d`, the model's tension
//!    along the plan (eq. 4 at `x_d, xd_d, xdd_d`).
//! 3. **Elastic cables.** The planned pulley angle `beta_f(t) = (l0 - l_free(l(x_d), tau_d)) / r`,
//!    `l_free(l, tau) = (l + l_route) / (1 + tau / (E A))`, is evaluated at `t_k`, `t_k + T/2` and
//!    `t_k + T`; central differences give `betad_f`, `betadd_f` at the middle of the hold interval
//!    `t_m = t_k + T/2`. The pulley-angle target is `beta_r = (l0 - l_free(l(x_d), tau_c)) / r`.
//! 4. **Motor torque** from the pulley equation `J betadd + cv betad = u - r tau`:
//!    `u = r (tau_c + tau_d(t_m) - tau_d(t_k)) + J betadd_f + cv betad_f
//!         + K_pb (beta_r - beta_enc) + K_db (betad_f - betad^)`,
//!    held (zero-order hold) until the next tick; `betad^` from an alpha-beta observer on the motor
//!    encoder driven by `betadd_f`. The feed-forward is taken at `t_m` because a held torque acts
//!    on average at the middle of its interval.
//!
//!
//! Options a real machine would run (all off by default): integral action on the TCP error,
//! `a += K_I z` with `z = sum T (x_d - x^)` and each component of `K_I z` clamped
//! (anti-windup, `ki_per_s3`, `integral_limit_mps2`; the observer is not told about `K_I z`, which
//! balances a force the model lacks rather than accelerating the payload); nominal Coulomb friction feed-forward
//! `u += F_c sgn(betad_f)` outside a dead band on the planned pulley speed
//! (`friction_compensation_nm`, `friction_deadband_radps`).
//!
//! Cable damping: with the default TCP observer bandwidth (150 rad/s) the motor-encoder fusion
//! feeds the lightly damped drive-cable mode back and the loop goes unstable below ~0.3x of the
//! 150 N s/m cable damping; `observer_bandwidth_rad_per_s = 50` keeps T1 tracking at 0.1x and
//! 0.05x with fusion on (test `sim/tests/plant_damping.rs`). A virtual cable damper on the
//! estimated stretch rate was tried and did not stabilise 0.1x.
//!
//! Guide pulleys: the controller models the guide pulleys of ITS robot file (a design dimension:
//! `l = rho theta + |P - T|` in the lengths above, and the motor-encoder TCP less the wrap's
//! excess at the current estimate); the pull directions of eq. 4 stay the point exits'. A guide
//! the model does not have is a length error the TCP loop cannot correct (measured: 8.5 mm on T1
//! with rho = 15 mm), since a millimetre of cable length is ~140 N of tension.
//!
//! The controller calibrates `l0` like the world: `beta = 0` at the start point with the static
//! tension of its own model. Its cable model is the robot file's cables with the simulation's
//! stiffness and damping scales (it knows the cables it drives).

use crate::cable::Cable;
use crate::config::{ControllerConfig, RunConfig};
use crate::error::SimError;
use crate::observer::Observer;
use crate::sensors::Measurement;
use nalgebra::Vector2;
use taut_robot::{Reference, ReferenceSample, Robot};

/// The controller's output for one tick, with what it believed.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct ControlOutput {
    /// Motor torques to hold until the next tick (before saturation), N m.
    pub torque_nm: [f64; 2],
    /// Commanded tensions `tau_c`, N.
    pub commanded_tension_n: [f64; 2],
    /// Planned tensions `tau_d(t_k)` (eq. 4 along the plan), N.
    pub planned_tension_n: [f64; 2],
    /// The reference at `t_k`.
    pub planned: ReferenceSample,
    /// TCP by direct kinematics of the link encoders, m.
    pub encoder_x_m: Vector2<f64>,
    /// Observer estimates of the TCP position, m, and velocity, m/s.
    pub estimated_x_m: Vector2<f64>,
    pub estimated_xd_mps: Vector2<f64>,
}

/// Feed-forward at one time.
#[derive(Debug, Clone, Copy, PartialEq)]
struct Feedforward {
    time_s: f64,
    sample: ReferenceSample,
    tension_n: Vector2<f64>,
    /// Geometric cable lengths at the planned position, m.
    length_m: [f64; 2],
    beta_rad: [f64; 2],
}

#[derive(Debug, Clone, Copy)]
struct DriveModel {
    cable: Cable,
    inertia_kgm2: f64,
    damping_nms: f64,
}

/// The computed-torque controller with its observers.
#[derive(Debug, Clone)]
pub struct Controller {
    model: Robot,
    cfg: ControllerConfig,
    period_s: f64,
    drives: [DriveModel; 2],
    tcp: Observer<2>,
    pulleys: Observer<2>,
    accel_prev: [f64; 2],
    pulley_accel_prev: [f64; 2],
    /// The last `round(L / T)` (TCP, pulley) accelerations commanded, oldest first: with a
    /// compensated delay `L` the observers propagate with the command that acts now, not the
    /// newest one (empty at `L = 0`).
    accel_queue: std::collections::VecDeque<([f64; 2], [f64; 2])>,
    next: Option<Feedforward>,
    started: bool,
    /// Low-passed `x_enc - x_mot`, m.
    fusion_bias: Vector2<f64>,
    fusion_gain: f64,
    /// Planned tensions at the current tick (for the stretch of the motor-encoder TCP), N.
    stretch_tension: Vector2<f64>,
    /// `z = sum T (x_d - x^)`, m s (integral action, `ki_per_s3 > 0` only).
    integral: Vector2<f64>,
}

/// The cable length to the TCP `x` in the controller's model: `point_m` (the point exit, from the
/// robot crate) unless the model's robot file has a guide pulley, then `rho theta + |P - T|`
/// ([`crate::guide`]).
fn guided_length(cable: &Cable, x: Vector2<f64>, point_m: f64) -> f64 {
    if cable.guide.is_some() {
        cable.geometry(x).0
    } else {
        point_m
    }
}

/// The intersection of the circles `|P - a1| = l1`, `|P - a2| = l2` nearest to `guess`:
/// `a = (l1^2 - l2^2 + d^2) / (2 d)`, `h = sqrt(l1^2 - a^2)`, `P = a1 + a u +- h perp(u)`, `u = (a2 - a1) / d`.
pub fn trilaterate(
    a1: Vector2<f64>,
    a2: Vector2<f64>,
    l1: f64,
    l2: f64,
    guess: Vector2<f64>,
) -> Vector2<f64> {
    let dv = a2 - a1;
    let d = dv.norm();
    let u = dv / d;
    let n = Vector2::new(-u.y, u.x);
    let a = (l1 * l1 - l2 * l2 + d * d) / (2.0 * d);
    let h = (l1 * l1 - a * a).max(0.0).sqrt();
    let base = a1 + a * u;
    let (p, m) = (base + h * n, base - h * n);
    if (p - guess).norm_squared() <= (m - guess).norm_squared() {
        p
    } else {
        m
    }
}

impl Controller {
    /// A controller for the true robot `robot` (its model uses `controller.payload_mass_kg` if
    /// given), with the settings of `run` (`[controller]`, and the rate and cable scales of
    /// `[sim]`), calibrated at rest at `start` (the reference's start point).
    pub fn new(robot: &Robot, run: &RunConfig, start: Vector2<f64>) -> Result<Self, SimError> {
        let (cfg, sim): (&ControllerConfig, _) = (run.controller(), run.sim());
        let model = match cfg.payload_mass_kg {
            Some(m) => robot.with_payload_mass(m),
            None => robot.clone(),
        };
        let dynamics = model.dynamics(start)?;
        let drives = [0, 1].map(|i| {
            let c = &model.params.cables[i];
            let mut cable =
                Cable::from_params(c, sim.stiffness_scale, sim.cable_damping_scale, 0.0).with_guide(c);
            let length = guided_length(&cable, start, dynamics.cables.length_m[i]);
            cable.rest_length_m = cable.free_length_for(length, dynamics.d[i]);
            DriveModel {
                cable,
                inertia_kgm2: c.pulley_inertia_kgm2,
                damping_nms: c.pulley_damping_nms,
            }
        });
        let period_s = 1.0 / sim.control_rate_hz;
        Ok(Controller {
            model,
            cfg: cfg.clone(),
            period_s,
            drives,
            tcp: Observer::new(cfg.observer_bandwidth_rad_per_s, period_s, [start.x, start.y]),
            pulleys: Observer::new(cfg.pulley_observer_bandwidth_rad_per_s, period_s, [0.0; 2]),
            accel_prev: [0.0; 2],
            pulley_accel_prev: [0.0; 2],
            accel_queue: std::iter::repeat_n(
                ([0.0; 2], [0.0; 2]),
                (cfg.delay_compensation_s / period_s).round() as usize,
            )
            .collect(),
            next: None,
            started: false,
            fusion_bias: Vector2::zeros(),
            fusion_gain: 1.0 - (-period_s / cfg.fusion_time_constant_s).exp(),
            stretch_tension: dynamics.d,
            integral: Vector2::zeros(),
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

    /// The pulley angle that realises tension `tau` over geometric length `l`:
    /// `beta = (l0 - l_free(l, tau)) / r`.
    fn beta_for(&self, i: usize, length_m: f64, tension_n: f64) -> f64 {
        let c = &self.drives[i].cable;
        (c.rest_length_m - c.free_length_for(length_m, tension_n)) / c.radius_m
    }

    /// The TCP from the motor encoders: cable lengths `l_i = l0_i - r_i beta_i - l_route_i + e_i`
    /// with the stretch `e_i = tau_d,i l_free_i / (E A)` of the planned tension (not the commanded one,
    /// which would close an algebraic loop through the feedback), then [`trilaterate`].
    fn motor_tcp(&self, m: &Measurement, guess: Vector2<f64>) -> Vector2<f64> {
        let l = [0, 1].map(|i| {
            let c = &self.drives[i].cable;
            let free = c.rest_length_m - c.radius_m * m.pulley_angle_rad[i];
            let l = free - c.route_m + self.stretch_tension[i].max(0.0) * free / c.axial_rigidity_n;
            // with a guide pulley: less the excess of the wrapped length over the point exit,
            // evaluated at the guess (it varies slowly with the position)
            if c.guide.is_some() {
                l - (c.geometry(guess).0 - (c.exit_m - guess).norm())
            } else {
                l
            }
        });
        let (a1, a2) = (self.drives[0].cable.exit_m, self.drives[1].cable.exit_m);
        trilaterate(a1, a2, l[0], l[1], guess)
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

    fn feedforward(&self, reference: &dyn Reference, time_s: f64) -> Result<Feedforward, SimError> {
        let sample = reference.reference_at(time_s);
        let dynamics = self.model.dynamics(sample.x_m)?;
        let tension_n = dynamics.tensions(sample.xd_mps, sample.xdd_mps2);
        let length_m =
            [0, 1].map(|i| guided_length(&self.drives[i].cable, sample.x_m, dynamics.cables.length_m[i]));
        let beta_rad = [0, 1].map(|i| self.beta_for(i, length_m[i], tension_n[i]));
        Ok(Feedforward {
            time_s,
            sample,
            tension_n,
            length_m,
            beta_rad,
        })
    }

    /// One control tick at `time_s` with encoder readings `m`.
    pub fn update(
        &mut self,
        time_s: f64,
        reference: &dyn Reference,
        m: &Measurement,
    ) -> Result<ControlOutput, SimError> {
        let t = self.period_s;
        // The law is evaluated for the moment the torque acts, t_a = t_k + L (L = 0 unless the
        // controller compensates a delay). Feed-forward at t_a (cached from the last tick when it
        // matches), t_a + T/2, t_a + T.
        let lead_s = self.cfg.delay_compensation_s;
        let t_a = time_s + lead_s;
        let ff_k = match self.next {
            Some(f) if (f.time_s - t_a).abs() < 1e-9 * t => f,
            _ => self.feedforward(reference, t_a)?,
        };
        let ff_m = self.feedforward(reference, t_a + 0.5 * t)?;
        let ff_n = self.feedforward(reference, t_a + t)?;
        self.next = Some(ff_n);
        let half = 0.5 * t;
        let betad_f = [0, 1].map(|i| (ff_n.beta_rad[i] - ff_k.beta_rad[i]) / t);
        let betadd_f =
            [0, 1].map(|i| (ff_n.beta_rad[i] - 2.0 * ff_m.beta_rad[i] + ff_k.beta_rad[i]) / (half * half));

        // the reference at t_k itself (what the measurements are compared with)
        let (planned_now, planned_tension_now) = if lead_s > 0.0 {
            let now = reference.reference_at(time_s);
            let tension = self.model.dynamics(now.x_m)?.tensions(now.xd_mps, now.xdd_mps2);
            (now, tension)
        } else {
            (ff_k.sample, ff_k.tension_n)
        };

        // TCP from the link encoders and the observers.
        self.stretch_tension = planned_tension_now;
        let q = Vector2::new(m.phi1_rad, m.phi1_rad + m.phi2r_rad);
        let x_enc = self.model.fk(q);
        let y = if self.cfg.motor_encoder_fusion {
            let x_mot = self.motor_tcp(m, Vector2::from(self.tcp.position));
            if self.started {
                self.fusion_bias += self.fusion_gain * (x_enc - x_mot - self.fusion_bias);
            } else {
                self.fusion_bias = x_enc - x_mot;
            }
            x_mot + self.fusion_bias
        } else {
            x_enc
        };
        if self.started {
            let (a, pa) = match self.accel_queue.pop_front() {
                Some(acting) => {
                    self.accel_queue
                        .push_back((self.accel_prev, self.pulley_accel_prev));
                    acting
                }
                None => (self.accel_prev, self.pulley_accel_prev),
            };
            self.tcp.update(a, [y.x, y.y]);
            self.pulleys.update(pa, m.pulley_angle_rad);
        } else {
            // at rest at the start pose
            self.tcp.position = [y.x, y.y];
            self.pulleys.position = m.pulley_angle_rad;
            self.started = true;
        }
        let x_hat = Vector2::from(self.tcp.position);
        let xd_hat = Vector2::from(self.tcp.rate);
        // states predicted to t_a with the acceleration the observers expect (identity at L = 0)
        let (x_p, xd_p, pulley_p, pulley_rate_p) = if lead_s > 0.0 {
            let a = Vector2::from(self.accel_prev);
            let x_p = x_hat + lead_s * xd_hat + 0.5 * lead_s * lead_s * a;
            let pa = self.pulley_accel_prev;
            let (pp, pr) = (self.pulleys.position, self.pulleys.rate);
            (
                x_p,
                xd_hat + lead_s * a,
                [0, 1].map(|i| pp[i] + lead_s * pr[i] + 0.5 * lead_s * lead_s * pa[i]),
                [0, 1].map(|i| pr[i] + lead_s * pa[i]),
            )
        } else {
            (x_hat, xd_hat, m.pulley_angle_rad, self.pulleys.rate)
        };

        let planned = ff_k.sample;
        let (tension_c, accel) = if self.cfg.feedback {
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
            (self.model.dynamics(x_p)?.tensions(xd_p, a_i), a)
        } else {
            (ff_k.tension_n, planned.xdd_mps2)
        };
        let floor = self.cfg.tension_floor_n;
        let tension_c = tension_c.map(|v| v.max(floor));

        let mut torque_nm = [0.0; 2];
        for (i, u) in torque_nm.iter_mut().enumerate() {
            let d = &self.drives[i];
            let r = d.cable.radius_m;
            let beta_r = self.beta_for(i, ff_k.length_m[i], tension_c[i]);
            let lead = ff_m.tension_n[i].max(floor) - ff_k.tension_n[i].max(floor);
            *u = r * (tension_c[i] + lead)
                + d.inertia_kgm2 * betadd_f[i]
                + d.damping_nms * betad_f[i]
                + self.cfg.pulley_kp_nm_per_rad * (beta_r - pulley_p[i])
                + self.cfg.pulley_kd_nms_per_rad * (betad_f[i] - pulley_rate_p[i]);
            let fc = self.cfg.friction_compensation_nm;
            if fc > 0.0 && betad_f[i].abs() > self.cfg.friction_deadband_radps {
                *u += fc.copysign(betad_f[i]);
            }
        }
        // the acceleration expected over the hold interval, at its middle
        let accel = accel + ff_m.sample.xdd_mps2 - planned.xdd_mps2;
        self.accel_prev = [accel.x, accel.y];
        self.pulley_accel_prev = betadd_f;
        Ok(ControlOutput {
            torque_nm,
            commanded_tension_n: [tension_c.x, tension_c.y],
            planned_tension_n: [planned_tension_now.x, planned_tension_now.y],
            planned: planned_now,
            encoder_x_m: x_enc,
            estimated_x_m: x_hat,
            estimated_xd_mps: xd_hat,
        })
    }
}

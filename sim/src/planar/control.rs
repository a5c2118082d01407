//! Sensors and computed-torque control of a point-mass planar robot (issue 14), the structure of
//! the Padova controller ([`crate::controller`]) for `m` cables and no link encoders.
//!
//! * **Encoders** ([`PlanarSensors`]): one incremental motor encoder per drive, zeroed at the start
//!   pose, read as in [`crate::sensors`]: `beta_home + res round((beta - beta_home) / res + n)`
//!   (`quantise = true`), unrounded (`false`), or edge counting with a seeded line phase (`"edges"`).
//! * **Payload estimate.** The cable lengths the pulleys pay out,
//!   `l_i = l_free,i - l_route,i + e_i`, `l_free,i = l0_i - r_i beta_i`, with the stretch
//!   `e_i = T_d,i l_free,i / (E A)` of the planned tension; then the payload from the lengths:
//!   `m = 2` the intersection of two circles nearest to the last estimate
//!   ([`crate::controller::trilaterate`]), `m > 2` least squares
//!   `min_x sum_i (|A_i - x| - l_i)^2` by Gauss-Newton from the last estimate ([`multilaterate`]).
//!   An alpha-beta [`Observer`] driven by the commanded acceleration gives `x^`, `xd^`.
//! * **Outer loop:** `a = xdd_d + K_D (xd_d - xd^) + K_P (x_d - x^)`, `w = M (a - g)`,
//!   `T_c = distribute(x^, w)` (the robot's tension distribution), floored at `tension_floor_n`.
//!   Where the distribution finds no tensions in the bounds (a reference too fast for the cables)
//!   the fallback is the minimum-norm `T = T_mid + W^+ (w - W T_mid)` clamped to
//!   `[max(t_min, floor), t_max]` (the cables that would have to push go slack), counted per tick.
//! * **Drives** as the Padova drive loop: the planned pulley angle
//!   `beta_f = (l0 - l_free(l(x_d), T_d)) / r` at `t_k`, `t_k + T/2`, `t_k + T` (central differences
//!   `betad_f`, `betadd_f`), `beta_r = (l0 - l_free(l(x_d), T_c)) / r`, and
//!   `u_i = r_i (T_c,i + T_d,i(t_m) - T_d,i(t_k)) + J_i betadd_f,i + cv_i betad_f,i
//!          + K_pb (beta_r,i - beta_enc,i) + K_db (betad_f,i - betad^_i)`,
//!   `betad^_i` from an alpha-beta observer on encoder `i` driven by `betadd_f,i`.
//!
//! * **Integral action** (`ki_per_s3 > 0`) as the Padova controller: `a_i = a + K_I z`,
//!   `z = sum T (x_d - x_p)`, each component of `K_I z` clamped to `+-integral_limit_mps2` (and `z`
//!   with it); `a_i` sets the wrench, the observer is still driven by `a` (the integral balances an
//!   unmodelled force, not an acceleration the observer should expect).
//! * **Friction feed-forward** (`friction_compensation_nm = F > 0`): `u_i += F sgn(betad_f,i)` where
//!   `|betad_f,i| > friction_deadband_radps`, nothing inside the band.
//! * **Delay compensation** (`delay_compensation_s = L > 0`) as the Padova controller: the law is
//!   evaluated for `t_a = t_k + L` (feed-forward, planned tensions and pulley angles at `t_a`,
//!   `t_a + T/2`, `t_a + T`), with the states predicted to it from the observers,
//!   `x_p = x^ + L xd^ + L^2/2 a`, `xd_p = xd^ + L a` (and so for every pulley with `betadd_f`);
//!   the observers are fed the command that acts now (a queue of the last `round(L / T)`
//!   commanded accelerations). The output's `planned` and planned tensions stay those at `t_k`.
//!
//! Of `[controller]` these are used: `feedback`, `kp_per_s2`, `kd_per_s`, `payload_mass_kg`,
//! `pulley_kp_nm_per_rad`, `pulley_kd_nms_per_rad`, both observer bandwidths, `tension_floor_n`,
//! `ki_per_s3`, `integral_limit_mps2`, `friction_compensation_nm`, `friction_deadband_radps`,
//! `delay_compensation_s`. Not for this family: motor-encoder fusion (there are no link encoders).

use crate::cable::Cable;
use crate::config::{ControllerConfig, Quantise, RunConfig, SensorConfig};
use crate::controller::trilaterate;
use crate::encoder::EdgeEncoder;
use crate::error::SimError;
use crate::observer::Observer;
use crate::planar::world::PlanarState;
use crate::rng::Rng;
use nalgebra::{DMatrix, DVector, Matrix2, Vector2};
use std::f64::consts::TAU;
use taut_robot::planar::PlanarRobot;
use taut_robot::{Reference, ReferenceSample};

/// Xor-ed into the run's seed for the planar encoders' line phases ("planar" in ASCII).
const PHASE_STREAM: u64 = 0x706C_616E_6172;

/// The motor encoders of a planar robot, one per drive.
#[derive(Debug, Clone)]
pub struct PlanarSensors {
    res_rad: Vec<f64>,
    home_rad: Vec<f64>,
    noise: f64,
    quantise: Quantise,
    edges: Vec<EdgeEncoder>,
    rng: Rng,
}

impl PlanarSensors {
    /// The encoders of `robot`, homed at the pulley angles `home_rad` (the true start pose).
    pub fn new(robot: &PlanarRobot, cfg: &SensorConfig, home_rad: &[f64]) -> Self {
        let counts: Vec<u32> = robot
            .params
            .cables
            .iter()
            .map(|c| c.motor_encoder_counts_per_rev)
            .collect();
        let mut phases = Rng::new(cfg.seed ^ PHASE_STREAM);
        let edges = counts
            .iter()
            .zip(home_rad)
            .map(|(&n, &h)| {
                let phase = (phases.next_u64() >> 11) as f64 * (1.0 / (1u64 << 53) as f64);
                EdgeEncoder::new(n, h, phase)
            })
            .collect();
        PlanarSensors {
            res_rad: counts.iter().map(|&n| TAU / n.max(1) as f64).collect(),
            home_rad: home_rad.to_vec(),
            noise: cfg.motor_noise_counts,
            quantise: cfg.quantise,
            edges,
            rng: Rng::new(cfg.seed),
        }
    }

    /// Read every motor encoder, rad.
    pub fn read(&mut self, s: &PlanarState) -> Vec<f64> {
        (0..self.res_rad.len())
            .map(|i| {
                let (q, home, res) = (s.pulley_angle_rad[i], self.home_rad[i], self.res_rad[i]);
                let n = if self.noise > 0.0 {
                    self.noise * self.rng.normal()
                } else {
                    0.0
                };
                match self.quantise {
                    Quantise::Edges => self.edges[i].read(q + res * n),
                    Quantise::Round => home + res * ((q - home) / res + n).round(),
                    Quantise::Off => home + res * ((q - home) / res + n),
                }
            })
            .collect()
    }
}

/// The point `x` whose distances to the exits best match `lengths` in least squares,
/// `min_x sum_i (|A_i - x| - l_i)^2`, by Gauss-Newton from `guess`: residual `r_i = |A_i - x| - l_i`,
/// Jacobian row `-u_i^T` (`u_i = (A_i - x) / |A_i - x|`), step `dx = (J^T J)^-1 (-J^T r)`, until
/// `|dx| < 1e-13 m` (at most 20 iterations). Returns `guess` if `J^T J` is singular at the start.
pub fn multilaterate(exits: &[Vector2<f64>], lengths: &[f64], guess: Vector2<f64>) -> Vector2<f64> {
    let mut x = guess;
    for _ in 0..20 {
        let mut jtj = Matrix2::zeros();
        let mut jtr = Vector2::zeros();
        for (a, &l) in exits.iter().zip(lengths) {
            let d = a - x;
            let n = d.norm();
            let u = d / n;
            let r = n - l;
            // J_i = -u^T
            jtj += u * u.transpose();
            jtr -= u * r;
        }
        let Some(inv) = jtj.try_inverse() else {
            return x;
        };
        let dx = -(inv * jtr);
        x += dx;
        if dx.norm() < 1e-13 {
            break;
        }
    }
    x
}

/// Tensions for the wrench `w` at `x`: the exact distribution (the QP `min |T - T_mid|` on
/// `W T = w` within the bounds, [`PlanarRobot::distribute_exact`], the planner's too) floored at
/// `floor`, or (where no tensions exist) the minimum-norm `T_mid + W^+ (w - W T_mid)` clamped to `[max(t_min, floor), t_max]`.
/// Returns the tensions and whether the fallback was used.
pub fn tensions_for(robot: &PlanarRobot, x: Vector2<f64>, w: Vector2<f64>, floor: f64) -> (Vec<f64>, bool) {
    match robot.distribute_exact(x, w) {
        Ok(t) => (t.iter().map(|v| v.max(floor)).collect(), false),
        Err(_) => {
            let b = robot.params.limits;
            let (lo, hi) = (b.min_n().max(floor), b.max_n());
            let mid = 0.5 * (b.min_n() + b.max_n());
            let wm: DMatrix<f64> = robot.structure_matrix(x);
            let tm = DVector::from_element(wm.ncols(), mid);
            let t = match (&wm * wm.transpose()).try_inverse() {
                Some(inv) => {
                    let r = DVector::from_column_slice(w.as_slice()) - &wm * &tm;
                    &tm + wm.transpose() * (inv * r)
                }
                None => tm,
            };
            (t.iter().map(|v| v.clamp(lo, hi.max(lo))).collect(), true)
        }
    }
}

/// The controller's output for one tick, with what it believed.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct PlanarControlOutput {
    /// Motor torques to hold until the next tick (before saturation), N m.
    pub torque_nm: Vec<f64>,
    /// Commanded tensions `T_c`, N.
    pub commanded_tension_n: Vec<f64>,
    /// Planned tensions `T_d(t_k)` (the distribution along the plan), N.
    pub planned_tension_n: Vec<f64>,
    /// The reference at `t_k`.
    pub planned: ReferenceSample,
    /// The payload located from the motor encoders, m.
    pub motor_x_m: Vector2<f64>,
    /// Observer estimates of the payload position, m, and velocity, m/s.
    pub estimated_x_m: Vector2<f64>,
    pub estimated_xd_mps: Vector2<f64>,
    /// The distribution found no tensions in the bounds for `T_c` this tick (fallback used).
    pub distribution_failed: bool,
}

#[derive(Debug, Clone)]
struct Feedforward {
    time_s: f64,
    sample: ReferenceSample,
    tension_n: Vec<f64>,
    length_m: Vec<f64>,
    beta_rad: Vec<f64>,
}

#[derive(Debug, Clone, Copy)]
struct DriveModel {
    cable: Cable,
    inertia_kgm2: f64,
    damping_nms: f64,
}

/// The computed-torque controller of a point-mass planar robot, with its observers.
#[derive(Debug, Clone)]
pub struct PlanarController {
    model: PlanarRobot,
    cfg: ControllerConfig,
    period_s: f64,
    drives: Vec<DriveModel>,
    tcp: Observer<2>,
    pulleys: Vec<Observer<1>>,
    accel_prev: [f64; 2],
    pulley_accel_prev: Vec<f64>,
    /// The last `round(L / T)` (payload, pulley) accelerations commanded, oldest first: with a
    /// compensated delay `L` the observers propagate with the command that acts now (empty at `L = 0`).
    accel_queue: std::collections::VecDeque<([f64; 2], Vec<f64>)>,
    next: Option<Feedforward>,
    started: bool,
    stretch_tension: Vec<f64>,
    /// `z = sum T (x_d - x_p)`, m s (integral action, `ki_per_s3 > 0` only).
    integral: Vector2<f64>,
}

impl PlanarController {
    /// A controller for `robot` (its model's payload mass `controller.payload_mass_kg` if given), with
    /// the settings of `run`, calibrated at rest at `start` like the world: `beta = 0` there with the
    /// static tensions `distribute(start, -M g)` of its model.
    pub fn new(robot: &PlanarRobot, run: &RunConfig, start: Vector2<f64>) -> Result<Self, SimError> {
        let (cfg, sim) = (run.controller(), run.sim());
        let mut model = robot.clone();
        if let Some(m) = cfg.payload_mass_kg {
            model.params.payload.mass_kg = m;
        }
        let w = model.required_wrench(Vector2::zeros());
        let t0 = model.distribute(start, w).map_err(|e| {
            SimError::Reference(format!(
                "start point ({:.4}, {:.4}) m is outside the controller model's static equilibrium workspace: {e}",
                start.x, start.y
            ))
        })?;
        let lengths = model.lengths(start);
        let drives = model
            .params
            .cables
            .iter()
            .enumerate()
            .map(|(i, c)| {
                let mut cable = Cable::from_params(c, sim.stiffness_scale, sim.cable_damping_scale, 0.0);
                cable.rest_length_m = cable.free_length_for(lengths[i], t0[i]);
                DriveModel {
                    cable,
                    inertia_kgm2: c.pulley_inertia_kgm2,
                    damping_nms: c.pulley_damping_nms,
                }
            })
            .collect::<Vec<_>>();
        let m = drives.len();
        let period_s = 1.0 / sim.control_rate_hz;
        Ok(PlanarController {
            model,
            cfg: cfg.clone(),
            period_s,
            drives,
            tcp: Observer::new(cfg.observer_bandwidth_rad_per_s, period_s, [start.x, start.y]),
            pulleys: vec![Observer::new(cfg.pulley_observer_bandwidth_rad_per_s, period_s, [0.0]); m],
            accel_prev: [0.0; 2],
            pulley_accel_prev: vec![0.0; m],
            accel_queue: std::iter::repeat_n(
                ([0.0; 2], vec![0.0; m]),
                (cfg.delay_compensation_s / period_s).round() as usize,
            )
            .collect(),
            next: None,
            started: false,
            stretch_tension: t0.iter().copied().collect(),
            integral: Vector2::zeros(),
        })
    }

    /// The controller's model.
    pub fn model(&self) -> &PlanarRobot {
        &self.model
    }

    /// Control period, s.
    pub fn period_s(&self) -> f64 {
        self.period_s
    }

    /// `beta = (l0 - l_free(l, tau)) / r`.
    fn beta_for(&self, i: usize, length_m: f64, tension_n: f64) -> f64 {
        let c = &self.drives[i].cable;
        (c.rest_length_m - c.free_length_for(length_m, tension_n)) / c.radius_m
    }

    fn feedforward(&self, reference: &dyn Reference, time_s: f64) -> Feedforward {
        let sample = reference.reference_at(time_s);
        let w = self.model.required_wrench(sample.xdd_mps2);
        let tension_n = tensions_for(&self.model, sample.x_m, w, 0.0).0;
        let length_m = self.model.lengths(sample.x_m);
        let beta_rad = (0..self.drives.len())
            .map(|i| self.beta_for(i, length_m[i], tension_n[i]))
            .collect();
        Feedforward {
            time_s,
            sample,
            tension_n,
            length_m,
            beta_rad,
        }
    }

    /// The payload from the motor encoders (`pulley_angle_rad`), near `guess`.
    pub fn motor_position(&self, pulley_angle_rad: &[f64], guess: Vector2<f64>) -> Vector2<f64> {
        let l: Vec<f64> = self
            .drives
            .iter()
            .enumerate()
            .map(|(i, d)| {
                let c = &d.cable;
                let free = c.rest_length_m - c.radius_m * pulley_angle_rad[i];
                free - c.route_m + self.stretch_tension[i].max(0.0) * free / c.axial_rigidity_n
            })
            .collect();
        let exits: Vec<Vector2<f64>> = self.drives.iter().map(|d| d.cable.exit_m).collect();
        if exits.len() == 2 {
            trilaterate(exits[0], exits[1], l[0], l[1], guess)
        } else {
            multilaterate(&exits, &l, guess)
        }
    }

    /// Integral action with anti-windup (the Padova controller's): `z += T e`, then each
    /// component of `K_I z` clamped to `+-integral_limit_mps2` (and `z` with it, so the integrator
    /// stops at the clamp); returns `K_I z`, m/s^2.
    fn integral_term(&mut self, error_m: Vector2<f64>) -> Vector2<f64> {
        let (ki, lim) = (self.cfg.ki_per_s3, self.cfg.integral_limit_mps2);
        self.integral += self.period_s * error_m;
        self.integral = self.integral.map(|z| (ki * z).clamp(-lim, lim) / ki);
        ki * self.integral
    }

    /// One control tick at `time_s` with the motor encoder readings `pulley_angle_rad`.
    pub fn update(
        &mut self,
        time_s: f64,
        reference: &dyn Reference,
        pulley_angle_rad: &[f64],
    ) -> PlanarControlOutput {
        let t = self.period_s;
        let m = self.drives.len();
        // the law is evaluated for the moment the torque acts, t_a = t_k + L (L = 0 unless the
        // controller compensates a delay)
        let lead_s = self.cfg.delay_compensation_s;
        let t_a = time_s + lead_s;
        let ff_k = match self.next.take() {
            Some(f) if (f.time_s - t_a).abs() < 1e-9 * t => f,
            _ => self.feedforward(reference, t_a),
        };
        let ff_m = self.feedforward(reference, t_a + 0.5 * t);
        let ff_n = self.feedforward(reference, t_a + t);
        let half = 0.5 * t;
        let betad_f: Vec<f64> = (0..m)
            .map(|i| (ff_n.beta_rad[i] - ff_k.beta_rad[i]) / t)
            .collect();
        let betadd_f: Vec<f64> = (0..m)
            .map(|i| (ff_n.beta_rad[i] - 2.0 * ff_m.beta_rad[i] + ff_k.beta_rad[i]) / (half * half))
            .collect();

        // the reference at t_k itself (what the measurements are compared with)
        let (planned_now, planned_tension_now) = if lead_s > 0.0 {
            let now = self.feedforward(reference, time_s);
            (now.sample, now.tension_n)
        } else {
            (ff_k.sample, ff_k.tension_n.clone())
        };

        self.stretch_tension.clone_from(&planned_tension_now);
        let y = self.motor_position(pulley_angle_rad, Vector2::from(self.tcp.position));
        if self.started {
            let (a, pa) = match self.accel_queue.pop_front() {
                Some(acting) => {
                    self.accel_queue
                        .push_back((self.accel_prev, self.pulley_accel_prev.clone()));
                    acting
                }
                None => (self.accel_prev, self.pulley_accel_prev.clone()),
            };
            self.tcp.update(a, [y.x, y.y]);
            for (i, o) in self.pulleys.iter_mut().enumerate() {
                o.update([pa[i]], [pulley_angle_rad[i]]);
            }
        } else {
            self.tcp.position = [y.x, y.y];
            for (o, &b) in self.pulleys.iter_mut().zip(pulley_angle_rad) {
                o.position = [b];
            }
            self.started = true;
        }
        let x_hat = Vector2::from(self.tcp.position);
        let xd_hat = Vector2::from(self.tcp.rate);
        // states predicted to t_a with the accelerations the observers expect (identity at L = 0)
        let (x_p, xd_p, pulley_p, pulley_rate_p): (_, _, Vec<f64>, Vec<f64>) = if lead_s > 0.0 {
            let a = Vector2::from(self.accel_prev);
            let pa = &self.pulley_accel_prev;
            (
                x_hat + lead_s * xd_hat + 0.5 * lead_s * lead_s * a,
                xd_hat + lead_s * a,
                (0..m)
                    .map(|i| {
                        let o = &self.pulleys[i];
                        o.position[0] + lead_s * o.rate[0] + 0.5 * lead_s * lead_s * pa[i]
                    })
                    .collect(),
                (0..m).map(|i| self.pulleys[i].rate[0] + lead_s * pa[i]).collect(),
            )
        } else {
            (
                x_hat,
                xd_hat,
                pulley_angle_rad.to_vec(),
                self.pulleys.iter().map(|o| o.rate[0]).collect(),
            )
        };

        let planned = ff_k.sample;
        let floor = self.cfg.tension_floor_n;
        let (tension_c, accel, failed) = if self.cfg.feedback {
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
            let (tc, failed) = tensions_for(&self.model, x_p, self.model.required_wrench(a_i), floor);
            (tc, a, failed)
        } else {
            let tc = ff_k.tension_n.iter().map(|v| v.max(floor)).collect();
            (tc, planned.xdd_mps2, false)
        };

        let fc = self.cfg.friction_compensation_nm;
        let torque_nm = (0..m)
            .map(|i| {
                let d = &self.drives[i];
                let r = d.cable.radius_m;
                let beta_r = self.beta_for(i, ff_k.length_m[i], tension_c[i]);
                let lead = ff_m.tension_n[i].max(floor) - ff_k.tension_n[i].max(floor);
                let mut u = r * (tension_c[i] + lead)
                    + d.inertia_kgm2 * betadd_f[i]
                    + d.damping_nms * betad_f[i]
                    + self.cfg.pulley_kp_nm_per_rad * (beta_r - pulley_p[i])
                    + self.cfg.pulley_kd_nms_per_rad * (betad_f[i] - pulley_rate_p[i]);
                if fc > 0.0 && betad_f[i].abs() > self.cfg.friction_deadband_radps {
                    u += fc.copysign(betad_f[i]);
                }
                u
            })
            .collect();
        // the acceleration expected over the hold interval, at its middle
        let accel = accel + ff_m.sample.xdd_mps2 - planned.xdd_mps2;
        self.accel_prev = [accel.x, accel.y];
        self.pulley_accel_prev = betadd_f;
        let out = PlanarControlOutput {
            torque_nm,
            commanded_tension_n: tension_c,
            planned_tension_n: planned_tension_now,
            planned: planned_now,
            motor_x_m: y,
            estimated_x_m: x_hat,
            estimated_xd_mps: xd_hat,
            distribution_failed: failed,
        };
        self.next = Some(ff_n);
        out
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn multilaterate_recovers_a_point_from_exact_lengths() {
        let exits = [
            Vector2::new(-0.5, 0.5),
            Vector2::new(0.5, 0.5),
            Vector2::new(0.5, -0.5),
            Vector2::new(-0.5, -0.5),
        ];
        let p = Vector2::new(0.123, -0.234);
        let l: Vec<f64> = exits.iter().map(|a| (a - p).norm()).collect();
        let x = multilaterate(&exits, &l, Vector2::new(0.1, -0.2));
        assert!((x - p).norm() < 1e-12, "{x:?}");
        // three of them, from farther away
        let x = multilaterate(&exits[..3], &l[..3], Vector2::zeros());
        assert!((x - p).norm() < 1e-12, "{x:?}");
    }
}

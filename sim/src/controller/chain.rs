//! Computed-torque control of a passive chain through elastic cables: the rigid body's law
//! ([`super::BodyController`]) in joint space, the chain's coordinates `q` (absolute link
//! angles, and a pivoted body's orientation).
//!
//! Every control period `T`, with the encoders read at `t_k`:
//!
//! 1. **Joint estimate.** Where every coordinate has a joint encoder (every link has one and no
//!    body pivots at the end), the angles the model reads from their counts
//!    ([`taut_robot::Chain::joints_from_encoders`]); else from the motor encoders: the cable
//!    lengths they imply (with the stretch of the planned tensions, as for a body) and
//!    Gauss-Newton on `q` for `l(q) = l_enc`, warm-started at the last estimate (the estimate
//!    kept where it does not converge). An alpha-beta [`Observer`] per coordinate
//!    (`observer_bandwidth_rad_per_s`) driven by the commanded `qdd` of the previous tick gives
//!    `q^`, `qd^`.
//! 2. **Outer loop** in joint space, `a = qdd_d + K_D (qd_d - qd^) + K_P (q_d - q^)`, the
//!    generalised force `Q = M(q^) a + h(q^, qd^) + g(q^)` of the controller's model and the
//!    tensions `W(q^) T = Q`: unique when the cables equal the freedom, else the exact
//!    distribution within the tension bounds floored at `tension_floor_n` (where none exists,
//!    the minimum-norm tensions clamped to the bounds, counted in
//!    [`ControlOutput::distribution_failed`]). With `feedback = false` the planned tensions.
//! 3. **Drives** as for a rigid body (the pulley loop on the cable lengths to the planned
//!    attachments).
//!
//! The reference in joint space comes from the plan's pose samples by the model's inverse
//! kinematics: `q_d = ik(p_d, phi_d)`, `qd_d = J^-1 pd_d`, `qdd_d = J^-1 (pdd_d - Jd qd_d)`
//! ([`taut_robot::Chain::joint_path`]). The point controller's integral action, delay
//! compensation, stretch-rate damper and cascade are refused as for a body.

mod setpoints;

use super::body::{refuse_point_only, Law, OrientationEstimate};
use super::body_model::{drive_torques, encoder_lengths, nearest_wrench_tensions, FK_TOLERANCE_M};
use super::feedforward::DriveModel;
use super::ControlOutput;
use crate::cable::Cable;
use crate::config::{ControllerConfig, RunConfig};
use crate::error::SimError;
use crate::observer::Observer;
use crate::sensors::Measurement;
use nalgebra::{DVector, Vector2};
use taut_robot::chain::{Chain, ChainError};
use taut_robot::{Reference, ReferenceSample, Robot};

const CHAIN_LAW: Law = Law {
    controller: "the chain controller",
    payload: "a passive chain",
    space: "joint",
    owner: "the chain's",
};

/// The chain model of `robot`, or an error that names the robot.
pub fn chain_model(robot: &Robot) -> Result<Chain, SimError> {
    match robot.chain() {
        Some(Ok(c)) => Ok(c),
        Some(Err(e)) => Err(SimError::World(e.to_string())),
        None => Err(SimError::World(format!(
            "robot {:?} has no [chain]",
            robot.params.name
        ))),
    }
}

fn reference_err(what: &str, t: f64, e: ChainError) -> SimError {
    SimError::Reference(format!("{what} at t = {t:.4} s: {e}"))
}

/// The joint-space reference of a pose sample: `(q, qd, qdd)` by the inverse kinematics and
/// [`Chain::joint_path`] in the chain's task coordinates (`(x, y)`, and `phi` where the pose
/// takes it: [`Chain::task_dim`]).
pub fn joint_reference(
    chain: &Chain,
    s: &ReferenceSample,
    time_s: f64,
) -> Result<[DVector<f64>; 3], SimError> {
    let needs_phi = chain.task_dim() == 3;
    let q = chain
        .ik(s.x_m, needs_phi.then_some(s.phi_rad))
        .map_err(|e| reference_err("the chain's inverse kinematics", time_s, e))?;
    let [_, v, a] = s.pose();
    let rows = chain.task_dim();
    let (dx, ddx) = (
        DVector::from_column_slice(&v.as_slice()[..rows]),
        DVector::from_column_slice(&a.as_slice()[..rows]),
    );
    let (qd, qdd) = chain
        .joint_path(&q, &dx, &ddx)
        .map_err(|e| reference_err("the chain's joint rates", time_s, e))?;
    Ok([q, qd, qdd])
}

/// Tensions for the generalised force `force` at `q`, written to `out` (module docs, step 2).
/// Returns whether the fallback was used.
fn chain_tensions(
    chain: &Chain,
    robot: &Robot,
    q: &DVector<f64>,
    force: &DVector<f64>,
    floor: f64,
    out: &mut [f64],
) -> Result<bool, SimError> {
    let b = robot.params.limits;
    match chain.tensions_for(q, force, b.min_n(), b.max_n()) {
        Ok(t) => {
            let unique = chain.cable_count() == chain.freedom();
            for (o, v) in out.iter_mut().zip(t.iter()) {
                *o = if unique { *v } else { v.max(floor) };
            }
            Ok(false)
        }
        Err(ChainError::Infeasible { .. }) => {
            nearest_wrench_tensions(
                &chain.structure_matrix(q),
                force,
                b.min_n().max(floor),
                b.max_n(),
                out,
            );
            Ok(true)
        }
        Err(e) => Err(SimError::Reference(format!("the controller's chain model: {e}"))),
    }
}

/// The model along the plan at one time (one entry per cable).
#[derive(Debug, Clone, Default)]
struct ChainFeedforward {
    time_s: f64,
    sample: ReferenceSample,
    /// `q_d`, `qd_d`, `qdd_d`.
    joints: [DVector<f64>; 3],
    tension_n: Vec<f64>,
    length_m: Vec<f64>,
    beta_rad: Vec<f64>,
}

super::feedforward::cable_plan!(ChainFeedforward);

impl ChainFeedforward {
    fn compute(
        &mut self,
        chain: &Chain,
        robot: &Robot,
        drives: &[DriveModel],
        reference: &dyn Reference,
        time_s: f64,
    ) -> Result<(), SimError> {
        let m = drives.len();
        self.time_s = time_s;
        self.sample = reference.reference_at(time_s);
        self.joints = joint_reference(chain, &self.sample, time_s)?;
        let [q, qd, qdd] = &self.joints;
        self.tension_n.resize(m, 0.0);
        let force = chain.generalised_force(q, qd, qdd);
        chain_tensions(chain, robot, q, &force, 0.0, &mut self.tension_n)?;
        let pose = chain.fk(q);
        if let (2, Some(phi)) = (chain.task_dim(), pose.phi) {
            // a body welded to one or two links: the planned orientation is the one its joints give
            let j = chain.payload_jacobian(q);
            let jd_qd = chain.payload_jd_qd(q, qd);
            self.sample.phi_rad = phi;
            self.sample.phid_radps = j.row(2).dot(&qd.transpose());
            self.sample.phidd_radps2 = j.row(2).dot(&qdd.transpose()) + jd_qd[2];
        }
        self.length_m.clear();
        self.beta_rad.clear();
        for (d, (p, t)) in drives.iter().zip(pose.attachments.iter().zip(&self.tension_n)) {
            let l = d.length_m(*p);
            self.length_m.push(l);
            self.beta_rad.push(d.beta_for(l, *t));
        }
        Ok(())
    }
}

/// Gauss-Newton iterations of the motor-encoder estimate at most, and the step below which it
/// has converged, rad.
const GN_ITERATIONS: usize = 12;
const GN_STEP_RAD: f64 = 1e-12;

/// The computed-torque controller of a passive chain with its observers.
#[derive(Debug, Clone)]
pub struct ChainController {
    model: Robot,
    chain: Chain,
    cfg: ControllerConfig,
    period_s: f64,
    drives: Vec<DriveModel>,
    /// Every coordinate read by a joint encoder?
    joint_encoders: bool,
    joints: Vec<Observer<1>>,
    pulleys: Vec<Observer<1>>,
    accel_prev: DVector<f64>,
    pulley_accel_prev: Vec<f64>,
    ff: [ChainFeedforward; 3],
    next_valid: bool,
    started: bool,
    lengths: Vec<f64>,
    betad_f: Vec<f64>,
    betadd_f: Vec<f64>,
    out: ControlOutput,
}

impl ChainController {
    /// A controller for the chain robot `robot` (its model uses `controller.payload_mass_kg` if
    /// given) with the settings of `run`, calibrated at rest at the configuration `start` (its
    /// model's static tensions there).
    pub fn new(robot: &Robot, run: &RunConfig, start: &DVector<f64>) -> Result<Self, SimError> {
        let (cfg, sim): (&ControllerConfig, _) = (run.controller(), run.sim());
        refuse_point_only(cfg, &CHAIN_LAW)?;
        let model = match cfg.payload_mass_kg {
            Some(m) => robot.with_payload_mass(m),
            None => robot.clone(),
        };
        let chain = chain_model(&model)?;
        let b = model.params.limits;
        let t0 = chain
            .tensions_for(start, &chain.gravity_terms(start), b.min_n(), b.max_n())
            .map_err(|e| SimError::Reference(format!("the controller's model: start configuration: {e}")))?;
        let pose = chain.fk(start);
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
                let l = d.length_m(pose.attachments[i]);
                d.cable.rest_length_m = d.cable.free_length_for(l, t0[i]);
                d
            })
            .collect();
        let m = drives.len();
        let f = chain.freedom();
        let joint_encoders = f == chain.link_count()
            && chain
                .params
                .links
                .iter()
                .all(|l| l.encoder_counts_per_rev.is_some());
        let period_s = 1.0 / sim.control_rate_hz;
        let bw = cfg.observer_bandwidth_rad_per_s;
        Ok(ChainController {
            cfg: cfg.clone(),
            period_s,
            joints: start.iter().map(|&q| Observer::new(bw, period_s, [q])).collect(),
            pulleys: vec![Observer::new(cfg.pulley_observer_bandwidth_rad_per_s, period_s, [0.0]); m],
            accel_prev: DVector::zeros(f),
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
                ..Default::default()
            },
            joint_encoders,
            drives,
            chain,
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

    /// Every coordinate read by a joint encoder (else the motor encoders locate the chain)?
    pub fn uses_joint_encoders(&self) -> bool {
        self.joint_encoders
    }

    fn feedforwards(&mut self, reference: &dyn Reference, t_k: f64) -> Result<(), SimError> {
        let t = self.period_s;
        let (chain, model, drives, ff) = (&self.chain, &self.model, &self.drives, &mut self.ff);
        let reused = self.next_valid && (ff[2].time_s - t_k).abs() < 1e-9 * t;
        self.next_valid = false;
        if reused {
            ff.swap(0, 2);
        } else {
            ff[0].compute(chain, model, drives, reference, t_k)?;
        }
        ff[1].compute(chain, model, drives, reference, t_k + 0.5 * t)?;
        ff[2].compute(chain, model, drives, reference, t_k + t)?;
        self.next_valid = true;
        Ok(())
    }

    /// The coordinates from the motor encoders: Gauss-Newton on `l(q) = l_enc` from `guess`.
    fn locate(&mut self, pulley_angle_rad: &[f64], guess: &DVector<f64>) -> DVector<f64> {
        let chain = &self.chain;
        let at = chain.fk(guess).attachments;
        encoder_lengths(
            &self.drives,
            pulley_angle_rad,
            &self.out.planned_tension_n,
            |i| at[i],
            &mut self.lengths,
        );
        let target = DVector::from_column_slice(&self.lengths);
        let mut q = guess.clone();
        for _ in 0..GN_ITERATIONS {
            let r = DVector::from_vec(chain.cable_lengths(&q)) - &target;
            let j = chain.cable_jacobian(&q);
            let Ok(step) = j.svd(true, true).solve(&r, 0.0) else {
                return guess.clone();
            };
            q -= &step;
            if step.amax() < GN_STEP_RAD {
                break;
            }
        }
        let r = DVector::from_vec(chain.cable_lengths(&q)) - &target;
        let rms = (r.norm_squared() / r.len() as f64).sqrt();
        if q.iter().all(|v| v.is_finite()) && rms < FK_TOLERANCE_M {
            q
        } else {
            guess.clone()
        }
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
        self.feedforwards(reference, time_s)?;
        let half = 0.5 * t;
        for i in 0..self.drives.len() {
            let (k, mid, next) = (
                self.ff[0].beta_rad[i],
                self.ff[1].beta_rad[i],
                self.ff[2].beta_rad[i],
            );
            self.betad_f[i] = (next - k) / t;
            self.betadd_f[i] = (next - 2.0 * mid + k) / (half * half);
        }
        self.out.planned_tension_n.copy_from_slice(&self.ff[0].tension_n);

        // the coordinates from the encoders, and the observers
        let guess = DVector::from_iterator(self.joints.len(), self.joints.iter().map(|o| o.position[0]));
        let counts: Option<Vec<i64>> = m.joint_counts.iter().copied().collect();
        let y = match counts {
            Some(c) if self.joint_encoders && !c.is_empty() => self
                .chain
                .joints_from_encoders(&c)
                .map_err(|e| SimError::World(e.to_string()))?,
            _ => self.locate(&m.pulley_angle_rad, &guess),
        };
        if self.started {
            for (j, o) in self.joints.iter_mut().enumerate() {
                o.update([self.accel_prev[j]], [y[j]]);
            }
            for (i, o) in self.pulleys.iter_mut().enumerate() {
                o.update([self.pulley_accel_prev[i]], [m.pulley_angle_rad[i]]);
            }
        } else {
            for (o, &q) in self.joints.iter_mut().zip(y.iter()) {
                o.position = [q];
            }
            for (o, &b) in self.pulleys.iter_mut().zip(&m.pulley_angle_rad) {
                o.position = [b];
            }
            self.started = true;
        }
        let f = self.joints.len();
        let q_hat = DVector::from_iterator(f, self.joints.iter().map(|o| o.position[0]));
        let qd_hat = DVector::from_iterator(f, self.joints.iter().map(|o| o.rate[0]));

        let floor = self.cfg.tension_floor_n;
        let [q_d, qd_d, qdd_d] = self.ff[0].joints.clone();
        let (accel, failed) = if self.cfg.feedback {
            let a = &qdd_d + self.cfg.kd_per_s * (&qd_d - &qd_hat) + self.cfg.kp_per_s2 * (&q_d - &q_hat);
            let force = self.chain.generalised_force(&q_hat, &qd_hat, &a);
            let failed = chain_tensions(
                &self.chain,
                &self.model,
                &q_hat,
                &force,
                floor,
                &mut self.out.commanded_tension_n,
            )?;
            (a, failed)
        } else {
            self.out
                .commanded_tension_n
                .copy_from_slice(&self.ff[0].tension_n);
            (qdd_d.clone(), false)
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
        self.accel_prev = accel + &self.ff[1].joints[2] - &qdd_d;
        self.pulley_accel_prev.copy_from_slice(&self.betadd_f);
        let (enc, est) = (self.chain.fk(&y), self.chain.fk(&q_hat));
        let rate = self.chain.payload_jacobian(&q_hat) * &qd_hat;
        let out = &mut self.out;
        out.planned = self.ff[0].sample;
        out.encoder_x_m = enc.end;
        out.estimated_x_m = est.end;
        out.estimated_xd_mps = Vector2::new(rate[0], rate[1]);
        out.distribution_failed = failed;
        out.orientation = est.phi.map(|phi| OrientationEstimate {
            encoder_phi_rad: enc.phi.unwrap_or(phi),
            estimated_phi_rad: phi,
            estimated_phid_radps: rate[2],
        });
        out.planned_joint_rad.clear();
        out.planned_joint_rad.extend(q_d.iter());
        out.estimated_joint_rad.clear();
        out.estimated_joint_rad.extend(q_hat.iter());
        Ok(&self.out)
    }
}

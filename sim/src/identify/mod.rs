//! Identification from a rig log: the payload mass and each drive's pulley inertia, viscous and
//! Coulomb friction (and torque offset) by linear least squares on what a real machine records
//! ([`log`]: time, applied motor torques, motor encoder counts, link encoder counts where there
//! is an arm). The algorithm knows the robot model (geometry, arm), never the plant.
//!
//! **Equations.** Each drive obeys
//! `tau_i = J_i betadd_i + cv_i betad_i + Fc_i sgn(betad_i) + o_i + r_i T_i` (`o_i` a torque offset, e.g. of the current measurement), and the cable tensions
//! hold the payload (and the arm) on its measured motion: `W(x) T = w_arm(x, xd, xdd) + M (xdd - g)`
//! ([`taut_robot::DynamicTerms::required_wrench`] of the robot with a massless payload gives
//! `w_arm`; zero without an arm). Substituting `T_i` from the drive equations eliminates the
//! tensions exactly, for any number of cables (for `m > 2` this is the joint fit of the stacked
//! drive equations and the payload's equation with an unknown `T` per sample: the `m` tensions
//! absorb the drive equations, the payload's two equations remain), giving
//!
//! `M (xdd - g) + sum_i (u_i / r_i) (J_i betadd_i + cv_i betad_i + Fc_i sgn(betad_i) + o_i)
//!  = sum_i (u_i / r_i) tau_i - w_arm`,
//!
//! two rows per sample (`u_i` the unit pull of cable `i` on the payload: towards the exit `A_i`,
//! or towards the tangent point of the model's guide pulley, [`geometry`]), linear in
//! `theta = (M, J_1, cv_1, Fc_1, o_1, ..., J_m, ...)`, solved by
//! [`lsq::solve`] (standard errors `sigma^2 (A^T A)^-1`, collinear parameters dropped).
//!
//! **From the log to the rows.** `beta_i = 2 pi counts_i / cpr_i`; the payload from the link
//! encoders' forward kinematics where there is an arm, else from the cable lengths
//! `l_i = L_i(x_home) - r_i beta_i` (`L_i = |A_i - x|`, or `rho theta + |P - T|` around the model's
//! guide pulley; [`crate::locate::locate`], [`geometry::CableGeometry::locate`]; the cables' elastic stretch is
//! neglected: 0.1 mm at 20 N on 1 m of 1.5 mm Dyneema). Every signal is differentiated by a local
//! polynomial fit over `2h + 1` samples ([`smooth`], half-width `half_window_s`, degree 4); the
//! torque held from row `k` to row `k + 1` is placed at the middle of that interval and smoothed
//! by the same fit, so the linear terms of the equation see the same filter. Every row is a
//! sample. The windows of neighbouring samples overlap, so their noise is correlated: the
//! standard errors are those of `sigma^2 (A^T A)^-1` times `sqrt(2h + 1)` (as if every window's
//! `2h + 1` samples were one independent sample: a conservative bound). A sample is dropped when
//! a drive's speed could change sign within its window (`|betad_i| <= |betadd_i| h dt +
//! speed_floor_radps`): there the friction is not `Fc sgn(betad)` (sticking, breakaway). The
//! quantisation noise of the encoders enters the regressor (the accelerations) as well as the
//! torques' side, which biases the estimates towards zero by about the noise's share of the
//! regressor's variance (errors in variables): the wide window keeps that share small.
//!
//! **A rigid body** (`[payload] kind = "body"`) has its own rows: its pose from the motor
//! encoders' forward kinematics and its Newton-Euler equations, linear in its mass, first moment
//! and inertia ([`body`]); the drives' terms, the windows and the standard errors are these.
//!
//! **A payload on a passive chain** (`[chain]`) has its own rows: the chain's coordinates from
//! its joint encoders and its equations of motion `M(q) qdd + h + g = W(q) T`, linear in the
//! payload's mass and a body's inertia about its centre of mass ([`chain`]); the drives' terms,
//! the windows and the standard errors are these.
//!
//! **What is not identified.** A parameter whose column the log cannot tell from the others
//! (e.g. `Fc_i` without a speed reversal of drive `i`: its column is then the offset's) or whose
//! estimate is within three standard errors of zero, or negative for a mass, inertia or friction,
//! is reported as unidentified with the reason.
//! Stiction (its rows are dropped) and cable damping (the rigid force balance does not contain
//! the cables' constitutive law) are never in the regressor and are always reported so.

pub mod body;
pub mod chain;
mod estimates;
pub mod fitted;
pub mod geometry;
pub mod log;
pub mod lsq;
pub mod smooth;

pub use log::{JointLog, LinkLog, LogError, RigLog, RigLogWriter, RIG_LOG_MAGIC};

use estimates::{drive_estimates, judge, not_in_model, Sign, COLLINEAR};

use geometry::CableGeometry;
use nalgebra::{DMatrix, DVector, Vector2};
use std::f64::consts::TAU;
use taut_robot::Robot;

/// How the log is turned into rows.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Options {
    /// Half-width `h dt` of the differentiation window, s.
    pub half_window_s: f64,
    /// Speed below which a drive counts as reversing, rad/s (added to the window's own margin).
    pub speed_floor_radps: f64,
}

impl Default for Options {
    fn default() -> Self {
        Options {
            half_window_s: 0.08,
            speed_floor_radps: 0.2,
        }
    }
}

/// The motion and the torques at one sample, as the rows need them.
#[derive(Debug, Clone, PartialEq)]
pub struct Sample {
    /// Payload position, m, velocity, m/s, acceleration, m/s^2.
    pub x_m: Vector2<f64>,
    pub xd_mps: Vector2<f64>,
    pub xdd_mps2: Vector2<f64>,
    /// Per drive: `betad`, rad/s, `betadd`, rad/s^2, applied torque, N m.
    pub betad_radps: Vec<f64>,
    pub betadd_radps2: Vec<f64>,
    pub torque_nm: Vec<f64>,
}

/// One fitted parameter.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct Estimate {
    /// The robot-file key (`payload.mass_kg`, `cables[0].pulley_inertia_kgm2`, ...), or
    /// `cables[i].torque_offset_nm` (not a robot-file key).
    pub key: String,
    /// The estimate (`NaN`: none).
    pub value: f64,
    /// Its standard error (`NaN`: none).
    pub standard_error: f64,
    /// The value of the given robot file (`NaN` for the offset).
    pub given: f64,
    /// Did the log determine it?
    pub identified: bool,
    /// Why not (empty when identified).
    pub why: String,
}

/// The result of a fit.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct Fit {
    pub estimates: Vec<Estimate>,
    /// Parameters never in the regressor, with the reason.
    pub not_in_model: Vec<(String, String)>,
    /// Rows of the log, samples taken (every row with a full window), samples used.
    pub rows: usize,
    pub samples: usize,
    pub samples_used: usize,
    /// Samples dropped near a speed reversal, and where the model had no dynamics (singular
    /// pose, unreachable point).
    pub dropped_reversal: usize,
    pub dropped_model: usize,
    pub rank: usize,
    /// The number of unknowns in the regressor (the columns the rank is of).
    pub unknowns: usize,
    pub condition: f64,
    /// Root mean square of the force-balance residual, N.
    pub residual_rms_n: f64,
    pub half_window_s: f64,
}

impl Fit {
    /// The estimate of `key`.
    pub fn get(&self, key: &str) -> Option<&Estimate> {
        self.estimates.iter().find(|e| e.key == key)
    }

    /// The Coulomb level for the controller's feed-forward (`controller.friction_compensation_nm`,
    /// one level for every drive): the smallest identified `drive_coulomb_friction_nm`, N m
    /// (`None` if no drive's is identified). The fitted levels include the guide pulleys' losses,
    /// which grow with the tension and change with the direction of motion; the smallest keeps
    /// the feed-forward from pushing any drive past its own friction.
    pub fn friction_feedforward_nm(&self) -> Option<f64> {
        self.estimates
            .iter()
            .filter(|e| e.identified && e.key.ends_with(".drive_coulomb_friction_nm"))
            .map(|e| e.value)
            .reduce(f64::min)
    }
}

/// Why the log cannot be fitted.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum IdentifyError {
    #[error(transparent)]
    Log(#[from] LogError),
    #[error(
        "{rows} rows: too short for a window of {window} rows and {params} parameters (at least {need} rows)"
    )]
    TooShort {
        rows: usize,
        window: usize,
        params: usize,
        need: usize,
    },
    #[error("{used} usable samples for {params} parameters: the motion must move every drive away from rest (speed reversals, accelerations, several speeds)")]
    TooFewSamples { used: usize, params: usize },
    #[error("the robot has a rigid-body payload: the point payload's rows do not apply (`identify` fits a body with its own)")]
    Body,
    #[error("cables[{0}] wraps a guide pulley: a rigid body's forward kinematics and structure matrix model point exits, so its identification does not handle guide pulleys (set guide_pulley_radius_m = 0 or fit without them)")]
    BodyGuide(usize),
    #[error("the robot has a point payload: a rigid body's rows do not apply (`identify` fits a point with its own)")]
    PointPayload,
    #[error("the robot's payload rides on a passive [chain]: a point's or a rigid body's rows do not apply (`identify` fits a chain with its own)")]
    Chain,
    #[error("the robot has no passive [chain]: a chain's rows do not apply")]
    NoChain,
    #[error("the chain model: {0}")]
    ChainModel(String),
    #[error("the chain's payload is a body pivoting at its end: its orientation is a coordinate no joint encoder reads, and a chain's identification takes its coordinates from the joint encoders (the least-squares location from the motor encoders' cable lengths is not implemented for a chain)")]
    ChainPivotBody,
    #[error("chain.links[{0}] has no joint encoder (`encoder_counts_per_rev`): a chain's identification takes its coordinates from the joint encoders (the least-squares location from the motor encoders' cable lengths is not implemented for a chain)")]
    ChainNoEncoder(usize),
    #[error("cables[{0}] wraps a guide pulley: the chain's structure matrix models point exits, so its identification does not handle guide pulleys (set guide_pulley_radius_m = 0 or fit without them)")]
    ChainGuide(usize),
    #[error("row {row} (t = {time_s} s): the body's pose from the motor encoders: {why}")]
    Kinematics { row: usize, time_s: f64, why: String },
}

/// Per drive, the parameter names in `theta` order after the mass.
pub(crate) const DRIVE_KEYS: [&str; 4] = [
    "pulley_inertia_kgm2",
    "pulley_damping_nms",
    "drive_coulomb_friction_nm",
    "torque_offset_nm",
];

/// The number of unknowns for `m` cables.
pub fn parameter_count(m: usize) -> usize {
    1 + DRIVE_KEYS.len() * m
}

/// Identify `robot`'s payload (a point's mass, a rigid body's mass, first moment and inertia,
/// [`body`], or the mass and inertia of a payload on a passive chain, [`chain`]) and drive
/// parameters from `log`.
pub fn identify(robot: &Robot, log: &RigLog, opts: &Options) -> Result<Fit, IdentifyError> {
    if robot.params.chain.is_some() {
        return chain::identify(robot, log, opts);
    }
    if robot.body().is_some() {
        return body::identify(robot, log, opts);
    }
    let (samples, stats) = samples(robot, log, opts)?;
    let window = stats.window;
    let mut fit = fit(robot, &samples, (window as f64).sqrt())?;
    fit.rows = log.len();
    fit.samples = stats.taken;
    fit.dropped_reversal = stats.reversal;
    fit.half_window_s = opts.half_window_s;
    Ok(fit)
}

/// What every fit needs from the log: the window's half-width `h` in rows, the torques' hold
/// times and the pulley angles `beta_i`, rad.
pub(crate) struct Prepared {
    pub h: usize,
    pub window: usize,
    pub t_hold: Vec<f64>,
    pub beta: Vec<Vec<f64>>,
}

/// The window for `opts` on `log`, checked to leave enough rows for `params` unknowns.
pub(crate) fn prepare(log: &RigLog, opts: &Options, params: usize) -> Result<Prepared, IdentifyError> {
    let n = log.len();
    let span = log.time_s.last().copied().unwrap_or(0.0) - log.time_s.first().copied().unwrap_or(0.0);
    let dt = if n > 1 { span / (n - 1) as f64 } else { 0.0 };
    let h = if dt > 0.0 {
        ((opts.half_window_s / dt).round() as usize).max(1)
    } else {
        1
    };
    let window = 2 * h + 1;
    let need = window * (params + 1);
    if n < need {
        return Err(IdentifyError::TooShort {
            rows: n,
            window,
            params,
            need,
        });
    }
    let t = &log.time_s;
    // the torque of row k acts until row k + 1: place it at the middle
    let t_hold: Vec<f64> = (0..n)
        .map(|k| {
            if k + 1 < n {
                0.5 * (t[k] + t[k + 1])
            } else {
                t[k] + 0.5 * (t[k] - t[k - 1])
            }
        })
        .collect();
    let beta: Vec<Vec<f64>> = log
        .motor_counts
        .iter()
        .zip(&log.motor_counts_per_rev)
        .map(|(c, &cpr)| c.iter().map(|&c| TAU * c / cpr).collect())
        .collect();
    Ok(Prepared {
        h,
        window,
        t_hold,
        beta,
    })
}

/// The drives at row `k` (a full window around it): `betad`, `betadd`, the smoothed torque, and
/// whether a drive's speed could change sign within the window.
pub(crate) fn drives_at(
    log: &RigLog,
    p: &Prepared,
    k: usize,
    opts: &Options,
) -> (Vec<f64>, Vec<f64>, Vec<f64>, bool) {
    let (t, h) = (&log.time_s, p.h);
    let m = p.beta.len();
    let half = (t[k + h] - t[k]).max(t[k] - t[k - h]);
    let (mut bd, mut bdd, mut tau) = (
        Vec::with_capacity(m),
        Vec::with_capacity(m),
        Vec::with_capacity(m),
    );
    let mut near_reversal = false;
    for (b, u) in p.beta.iter().zip(&log.torque_nm) {
        let b = smooth::at(t, t, b, k, h);
        near_reversal |= b[1].abs() <= b[2].abs() * half + opts.speed_floor_radps;
        bd.push(b[1]);
        bdd.push(b[2]);
        tau.push(smooth::at(t, &p.t_hold, u, k, h)[0]);
    }
    (bd, bdd, tau, near_reversal)
}

/// How [`samples`] went: samples taken (every row with a full window), dropped near a speed
/// reversal, rows per window.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct SampleCounts {
    pub taken: usize,
    pub reversal: usize,
    pub window: usize,
}

/// The samples of `log`, and how many were taken and dropped.
pub fn samples(
    robot: &Robot,
    log: &RigLog,
    opts: &Options,
) -> Result<(Vec<Sample>, SampleCounts), IdentifyError> {
    if robot.params.chain.is_some() {
        return Err(IdentifyError::Chain);
    }
    if robot.body().is_some() {
        return Err(IdentifyError::Body);
    }
    let m = robot.cable_count();
    let p = prepare(log, opts, parameter_count(m))?;
    let (n, h, t) = (log.len(), p.h, &log.time_s);
    let x = positions(robot, log, &p.beta);
    let xs: [Vec<f64>; 2] = [x.iter().map(|p| p.x).collect(), x.iter().map(|p| p.y).collect()];
    let mut out = Vec::new();
    let (mut taken, mut reversal) = (0, 0);
    let mut k = h;
    while k + h < n {
        taken += 1;
        let px = smooth::at(t, t, &xs[0], k, h);
        let py = smooth::at(t, t, &xs[1], k, h);
        let (betad_radps, betadd_radps2, torque_nm, near_reversal) = drives_at(log, &p, k, opts);
        if near_reversal {
            reversal += 1;
        } else {
            out.push(Sample {
                x_m: Vector2::new(px[0], py[0]),
                xd_mps: Vector2::new(px[1], py[1]),
                xdd_mps2: Vector2::new(px[2], py[2]),
                betad_radps,
                betadd_radps2,
                torque_nm,
            });
        }
        k += 1;
    }
    Ok((
        out,
        SampleCounts {
            taken,
            reversal,
            window: p.window,
        },
    ))
}

/// The payload at every row: the link encoders' kinematics, or the cable lengths' location.
fn positions(robot: &Robot, log: &RigLog, beta: &[Vec<f64>]) -> Vec<Vector2<f64>> {
    let n = log.len();
    match &log.link {
        Some(l) => {
            let res = TAU / l.counts_per_rev;
            (0..n)
                .map(|k| {
                    let phi1 = l.home_rad[0] + res * l.counts[0][k];
                    let phi2r = l.home_rad[1] + res * l.counts[1][k];
                    robot.position(Vector2::new(phi1, phi1 + phi2r))
                })
                .collect()
        }
        None => {
            let m = robot.cable_count();
            let exits: Vec<Vector2<f64>> = (0..m).map(|i| robot.exit_point(i)).collect();
            let geometry = CableGeometry::new(robot);
            let l_home: Vec<f64> = (0..m).map(|i| geometry.length_m(i, log.home_x_m)).collect();
            let r: Vec<f64> = robot.params.cables.iter().map(|c| c.pulley_radius_m).collect();
            let mut guess = log.home_x_m;
            let mut lengths = vec![0.0; m];
            (0..n)
                .map(|k| {
                    for i in 0..m {
                        lengths[i] = l_home[i] - r[i] * beta[i][k];
                    }
                    guess = if geometry.guided() {
                        geometry.locate(&lengths, guess)
                    } else {
                        crate::locate::locate(&exits, &lengths, guess)
                    };
                    guess
                })
                .collect()
        }
    }
}

/// Fit the samples (the rows of the module's equation) for `robot`'s geometry; the standard
/// errors of `sigma^2 (A^T A)^-1` are multiplied by `se_scale` (1 for independent samples).
pub fn fit(robot: &Robot, samples: &[Sample], se_scale: f64) -> Result<Fit, IdentifyError> {
    let m = robot.cable_count();
    let p = parameter_count(m);
    let massless = robot.with_payload_mass(0.0);
    let g = robot.gravity();
    let r: Vec<f64> = robot.params.cables.iter().map(|c| c.pulley_radius_m).collect();
    let geometry = CableGeometry::new(robot);
    let mut a_rows: Vec<f64> = Vec::with_capacity(2 * samples.len() * p);
    let mut b_rows: Vec<f64> = Vec::with_capacity(2 * samples.len());
    let mut dropped_model = 0;
    let mut row = vec![0.0; p];
    for s in samples {
        let Ok(dynamics) = massless.dynamics(s.x_m) else {
            dropped_model += 1;
            continue;
        };
        let w_arm = dynamics.required_wrench(s.xd_mps, s.xdd_mps2);
        let units: Vec<Vector2<f64>> = (0..r.len())
            .map(|i| geometry.pull_unit(i, s.x_m, dynamics.cables.unit[i]))
            .collect();
        for e in 0..2 {
            row[0] = (s.xdd_mps2 - g)[e];
            let mut b = -w_arm[e];
            for (i, ri) in r.iter().enumerate() {
                let c = units[i][e] / ri;
                let j = 1 + DRIVE_KEYS.len() * i;
                row[j] = c * s.betadd_radps2[i];
                row[j + 1] = c * s.betad_radps[i];
                row[j + 2] = c * s.betad_radps[i].signum();
                row[j + 3] = c;
                b += c * s.torque_nm[i];
            }
            a_rows.extend_from_slice(&row);
            b_rows.push(b);
        }
    }
    let used = b_rows.len() / 2;
    if b_rows.len() <= 2 * p {
        return Err(IdentifyError::TooFewSamples { used, params: p });
    }
    let a = DMatrix::from_row_slice(b_rows.len(), p, &a_rows);
    let b = DVector::from_vec(b_rows);
    let sol = lsq::solve(&a, &b);
    let mut estimates = vec![{
        let (value, se) = (sol.theta[0], sol.se[0] * se_scale);
        let why = judge(value, se, sol.collinear[0], COLLINEAR, Sign::Positive, &sol);
        Estimate::new("payload.mass_kg", value, se, robot.params.payload.mass_kg, why)
    }];
    estimates.extend(drive_estimates(robot, &sol, 1, se_scale));
    let not_in_model = not_in_model(m);
    Ok(Fit {
        estimates,
        not_in_model,
        rows: samples.len(),
        samples: samples.len(),
        samples_used: used - dropped_model.min(used),
        dropped_reversal: 0,
        dropped_model,
        rank: sol.rank,
        unknowns: p,
        condition: sol.condition,
        residual_rms_n: sol.residual_rms,
        half_window_s: 0.0,
    })
}

//! Identification of a payload on a passive `[chain]`: the payload's mass `m_p` (and, for a body,
//! its inertia about its centre of mass `I_p`) and each drive's inertia, viscous and Coulomb
//! friction and torque offset, by the linear least squares of [`super::lsq`]. The links' masses,
//! centres and inertias, the payload's centre of mass and the geometry are taken as known from
//! the robot file.
//!
//! **The coordinates** `q` at every row come from the chain's joint encoders
//! ([`Chain::joints_from_encoders`]: each joint's absolute count read at its middle); their rates
//! and accelerations by the local polynomial fit of [`super::smooth`] over the drives' window.
//! Supported: a chain whose every coordinate has an encoder (every link has one, and the payload
//! is a point or a welded body). Refused with the reason: a link without an encoder and a body
//! pivoting at the chain's end (its orientation has no encoder): the least-squares location of
//! the coordinates from the motor encoders' cable lengths is not implemented for a chain. Guide
//! pulleys are refused as for a rigid body (the chain's structure matrix models point exits).
//!
//! **The equations.** The chain's equations of motion `M(q) qdd + h(q, qd) + g(q) = W(q) T`
//! split by the payload's parameters ([`taut_robot::chain::PayloadRegressor`]:
//! `Q_rest + m_p y_m + I_p y_I`), and the drives' balance `tau_i = J_i betadd_i + cv_i betad_i +
//! Fc_i sgn(betad_i) + o_i + r_i T_i` eliminate the tensions as for a point:
//!
//! `m_p y_m + I_p y_I + sum_i (W_i / r_i) (J_i betadd_i + cv_i betad_i + Fc_i sgn(betad_i) + o_i)
//!  = sum_i (W_i / r_i) tau_i - Q_rest`,
//!
//! `f` rows per sample (one per coordinate, `W_i` the structure matrix's column of cable `i`),
//! each divided by the chain's reach `sum_k l_k` so that every row is a force (N), linear in
//! `theta = (m_p, [I_p,] J_1, cv_1, Fc_1, o_1, ...)`. Samples near a drive's speed reversal are
//! dropped as for a point; the standard errors are inflated by the window as there.
//!
//! **What the log can determine.** The mass through the payload's weight (a vertical robot) and
//! its accelerations. The inertia only through the angular acceleration of the link the body is
//! welded to: a motion at constant orientation leaves it collinear (reported so, with the
//! regressor's rank and condition number), and a small turn leaves it within its standard errors
//! of zero (reported so). A mass or inertia within three standard errors of zero, or negative, is
//! not identified.

use super::estimates::{drive_estimates, judge, not_in_model, Sign, COLLINEAR};
use super::{
    drives_at, lsq, prepare, smooth, Estimate, Fit, IdentifyError, LogError, Options, RigLog, SampleCounts,
    DRIVE_KEYS,
};
use nalgebra::{DMatrix, DVector};
use taut_robot::chain::{Chain, ChainPayload};
use taut_robot::Robot;

/// The payload's unknowns of a chain, first in `theta`: the mass, and a body's inertia.
pub fn payload_keys(chain: &Chain) -> &'static [&'static str] {
    const POINT: &[&str] = &["payload.mass_kg"];
    const BODY: &[&str] = &["payload.mass_kg", "payload.inertia_kgm2"];
    match chain.params.payload {
        ChainPayload::PivotPoint { .. } => POINT,
        _ => BODY,
    }
}

/// The number of unknowns for `chain` on its cables.
pub fn parameter_count(chain: &Chain) -> usize {
    payload_keys(chain).len() + DRIVE_KEYS.len() * chain.cable_count()
}

/// The motion and the torques at one sample.
#[derive(Debug, Clone, PartialEq)]
pub struct ChainSample {
    /// The coordinates (rad), their rates and accelerations.
    pub q: DVector<f64>,
    pub qd: DVector<f64>,
    pub qdd: DVector<f64>,
    /// Per drive: `betad`, rad/s, `betadd`, rad/s^2, applied torque, N m.
    pub betad_radps: Vec<f64>,
    pub betadd_radps2: Vec<f64>,
    pub torque_nm: Vec<f64>,
}

/// Identify the payload on the chain of `robot` and its drives from `log`.
pub fn identify(robot: &Robot, log: &RigLog, opts: &Options) -> Result<Fit, IdentifyError> {
    let (samples, stats) = samples(robot, log, opts)?;
    let mut fit = fit(robot, &samples, (stats.window as f64).sqrt())?;
    fit.rows = log.len();
    fit.samples = stats.taken;
    fit.dropped_reversal = stats.reversal;
    fit.half_window_s = opts.half_window_s;
    Ok(fit)
}

/// The robot's chain, refused with the reason where this fit does not apply.
fn checked(robot: &Robot) -> Result<Chain, IdentifyError> {
    let chain = match robot.chain() {
        None => return Err(IdentifyError::NoChain),
        Some(c) => c.map_err(|e| IdentifyError::ChainModel(e.to_string()))?,
    };
    if let Some(i) = robot
        .params
        .cables
        .iter()
        .position(|c| c.guide_pulley_radius_m > 0.0)
    {
        return Err(IdentifyError::ChainGuide(i));
    }
    if matches!(chain.params.payload, ChainPayload::PivotBody(_)) {
        return Err(IdentifyError::ChainPivotBody);
    }
    if let Some(k) = chain
        .params
        .links
        .iter()
        .position(|l| l.encoder_counts_per_rev.is_none())
    {
        return Err(IdentifyError::ChainNoEncoder(k));
    }
    Ok(chain)
}

/// The samples of `log` for the chain of `robot`, and how many were taken and dropped.
pub fn samples(
    robot: &Robot,
    log: &RigLog,
    opts: &Options,
) -> Result<(Vec<ChainSample>, SampleCounts), IdentifyError> {
    let chain = checked(robot)?;
    const KEY: &str = "joint_encoder_counts_per_rev";
    let joints = log.joints.as_ref().ok_or(LogError::MissingKey(
        KEY,
        "the chain's joint encoders, one resolution per link",
    ))?;
    let n = chain.link_count();
    let listed = || {
        joints
            .counts_per_rev
            .iter()
            .map(|c| c.map_or("none".to_string(), |c| c.to_string()))
            .collect::<Vec<_>>()
            .join(", ")
    };
    if joints.counts_per_rev.len() != n {
        return Err(LogError::BadKey {
            key: KEY.into(),
            value: listed(),
            why: format!(
                "{} values for the robot file's {n} links",
                joints.counts_per_rev.len()
            ),
        }
        .into());
    }
    for (k, (c, l)) in joints.counts_per_rev.iter().zip(&chain.params.links).enumerate() {
        let file = l.encoder_counts_per_rev.map(f64::from);
        if *c != file {
            return Err(LogError::BadKey {
                key: KEY.into(),
                value: listed(),
                why: format!(
                    "link {}: the log's encoder has {}, the robot file's `chain.links[{k}].encoder_counts_per_rev` {} \
                     (the fit reads the joints with the file's resolution: the log must be of this chain)",
                    k + 1,
                    c.map_or("none".to_string(), |c| format!("{c} counts per revolution")),
                    file.map_or("is not set".to_string(), |c| format!("is {c}"))
                ),
            }
            .into());
        }
    }
    let p = prepare(log, opts, parameter_count(&chain))?;
    let (rows, h, t) = (log.len(), p.h, &log.time_s);
    let mut q: Vec<Vec<f64>> = vec![Vec::with_capacity(rows); n];
    let mut counts = vec![0_i64; n];
    for (row, &time_s) in t.iter().enumerate() {
        for (c, col) in counts.iter_mut().zip(&joints.counts) {
            *c = col[row].round() as i64;
        }
        let qk = chain
            .joints_from_encoders(&counts)
            .map_err(|e| IdentifyError::Kinematics {
                row,
                time_s,
                why: e.to_string(),
            })?;
        for (c, v) in q.iter_mut().zip(qk.iter()) {
            c.push(*v);
        }
    }
    let mut out = Vec::new();
    let (mut taken, mut reversal) = (0, 0);
    let mut k = h;
    while k + h < rows {
        taken += 1;
        let fits: Vec<[f64; 3]> = q.iter().map(|c| smooth::at(t, t, c, k, h)).collect();
        let (betad_radps, betadd_radps2, torque_nm, near_reversal) = drives_at(log, &p, k, opts);
        if near_reversal {
            reversal += 1;
        } else {
            let col = |d: usize| DVector::from_iterator(n, fits.iter().map(|f| f[d]));
            out.push(ChainSample {
                q: col(0),
                qd: col(1),
                qdd: col(2),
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

/// Fit the samples (the rows of the module's equation) for the chain of `robot`; the standard
/// errors of `sigma^2 (A^T A)^-1` are multiplied by `se_scale` (1 for independent samples).
pub fn fit(robot: &Robot, samples: &[ChainSample], se_scale: f64) -> Result<Fit, IdentifyError> {
    let chain = checked(robot)?;
    let (m, f) = (chain.cable_count(), chain.freedom());
    let keys = payload_keys(&chain);
    let np = parameter_count(&chain);
    let r: Vec<f64> = robot.params.cables.iter().map(|c| c.pulley_radius_m).collect();
    let reach: f64 = chain.params.links.iter().map(|l| l.length_m).sum();
    let scale = 1.0 / reach;
    let mut a_rows: Vec<f64> = Vec::with_capacity(f * samples.len() * np);
    let mut b_rows: Vec<f64> = Vec::with_capacity(f * samples.len());
    let mut row = vec![0.0; np];
    for s in samples {
        let reg = chain.payload_regressor(&s.q, &s.qd, &s.qdd);
        let w = chain.structure_matrix(&s.q);
        for e in 0..f {
            row[0] = reg.mass[e] * scale;
            if let Some(y) = &reg.inertia {
                row[1] = y[e] * scale;
            }
            let mut b = -reg.rest[e] * scale;
            for (i, ri) in r.iter().enumerate() {
                let c = w[(e, i)] * scale / ri;
                let j = keys.len() + DRIVE_KEYS.len() * i;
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
    let used = samples.len();
    if used <= np {
        return Err(IdentifyError::TooFewSamples { used, params: np });
    }
    let a = DMatrix::from_row_slice(b_rows.len(), np, &a_rows);
    let sol = lsq::solve(&a, &DVector::from_vec(b_rows));
    let mut estimates = payload_estimates(&chain, &sol, se_scale);
    estimates.extend(drive_estimates(robot, &sol, keys.len(), se_scale));
    let mut known = vec![(
        "chain.links[*]".to_string(),
        "the links' masses, centres of mass and inertias are taken as known from the robot file".to_string(),
    )];
    if keys.len() > 1 {
        known.push((
            "payload.com_body_m".to_string(),
            "taken as known from the robot file: the chain's equations are linear in the payload's mass and \
             inertia about a known centre of mass, not in the centre"
                .to_string(),
        ));
    }
    known.extend(not_in_model(m));
    Ok(Fit {
        estimates,
        not_in_model: known,
        rows: samples.len(),
        samples: samples.len(),
        samples_used: used,
        dropped_reversal: 0,
        dropped_model: 0,
        rank: sol.rank,
        unknowns: np,
        condition: sol.condition,
        residual_rms_n: sol.residual_rms,
        half_window_s: 0.0,
    })
}

/// The estimates of the payload's mass and a body's inertia (the first columns).
fn payload_estimates(chain: &Chain, sol: &lsq::Solution, se_scale: f64) -> Vec<Estimate> {
    let given = match &chain.params.payload {
        ChainPayload::PivotPoint { mass_kg } => [*mass_kg, f64::NAN],
        ChainPayload::PivotBody(b) | ChainPayload::Welded { body: b, .. } => [b.mass_kg, b.inertia_kgm2],
    };
    let inertia = "collinear with other parameters: the payload's inertia acts only through the angular \
        acceleration of the link it is welded to, and the motion does not turn it enough to tell it from the others";
    payload_keys(chain)
        .iter()
        .enumerate()
        .map(|(j, key)| {
            let (value, se) = (sol.theta[j], sol.se[j] * se_scale);
            let why = judge(
                value,
                se,
                sol.collinear[j],
                if j == 0 { COLLINEAR } else { inertia },
                Sign::Positive,
                sol,
            );
            Estimate::new(key, value, se, given[j], why)
        })
        .collect()
}

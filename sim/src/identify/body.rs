//! Identification of a rigid-body payload (`[payload] kind = "body"`): its mass `M`, its first
//! moment `M c_b` (the centre of mass `c_b` in the body frame, times the mass), its inertia
//! about the body origin `I_O = I_G + M |c_b|^2`, and each drive's inertia, viscous and Coulomb
//! friction and torque offset, by the linear least squares of [`super::lsq`].
//!
//! **The pose** `q = (x, y, phi)` at every row is the body's least-squares forward kinematics
//! ([`taut_robot::body::Body::forward_kinematics`]) of the cable lengths
//! `l_i = L_i(q_home) - r_i beta_i` (`q_home` from the log's `home_x_m` and `home_phi_rad`; the
//! cables' elastic stretch is neglected, as for a point), from the previous row's pose; its rate
//! and acceleration by the local polynomial fit of [`super::smooth`] over the same window as the
//! drives'. Samples near a drive's speed reversal are dropped as for a point.
//!
//! **The equations.** With `e_1 = R(phi) (1, 0)`, `e_2 = R(phi) (0, 1)` (the body axes in the
//! world), `p = (p_1, p_2) = M c_b` and `a = xdd - g`, the Newton-Euler equations of the body
//! (force, and moment about its origin) are
//!
//! `M a + p_1 (phidd e_2 - phid^2 e_1) + p_2 (-phidd e_1 - phid^2 e_2) = sum_i u_i T_i`,
//! `p_1 (e_1 x a) + p_2 (e_2 x a) + I_O phidd = sum_i (r_i x u_i) T_i`,
//!
//! (the mass matrix form of [`taut_robot::body`], `M(q) qdd + h - g`, written out in the
//! unknowns), and the drives' torque balance `tau_i = J_i betadd_i + cv_i betad_i + Fc_i
//! sgn(betad_i) + o_i + r_i T_i` eliminates the tensions as for a point: three rows per sample,
//! linear in `theta = (M, p_1, p_2, I_O, J_1, cv_1, Fc_1, o_1, ...)`. The moment row is divided
//! by the largest attachment radius `rho = max |b_i|`, so that every row is a force (N) and the
//! rows weigh alike. The centre of mass `c_b = p / M` and the inertia about it
//! `I_G = I_O - |p|^2 / M` (the robot-file keys) follow, their standard errors by the first-order
//! propagation of the fit's covariance.
//!
//! **What the log can determine.** The mass through the body's accelerations and, in a vertical
//! robot, through its weight. The first moment through the moment the cables need to accelerate
//! an off-centre mass (`c x a`: a horizontal robot sees it even in pure translation, from
//! accelerations in two directions), through the centripetal and tangential forces of a rotation,
//! and through gravity's moment in a vertical robot (at one orientation only its component across
//! gravity: telling both apart needs the body turned). The inertia only through the angular
//! acceleration: a motion that does not turn the body leaves `I_O` collinear (reported so, with
//! the regressor's rank and condition number), and then `I_G` is not identified either. A
//! first moment near zero is a value (a centre of mass at the origin), not a failure to
//! identify; a mass or inertia within three standard errors of zero, or negative, is not
//! identified.

use super::estimates::{drive_estimates, judge, not_in_model, Sign, COLLINEAR};
use super::{
    drives_at, lsq, prepare, smooth, Estimate, Fit, IdentifyError, LogError, Options, RigLog, SampleCounts,
    DRIVE_KEYS,
};
use nalgebra::{DMatrix, DVector, Vector2, Vector3};
use taut_robot::body::cross;
use taut_robot::Robot;

/// The body's unknowns, first in `theta` (the regressor's columns; not all robot-file keys).
pub const BODY_KEYS: [&str; 4] = [
    "payload.mass_kg",
    "payload.first_moment_body_kgm[0]",
    "payload.first_moment_body_kgm[1]",
    "payload.inertia_origin_kgm2",
];

/// The largest rms mismatch of the cable lengths the forward kinematics accepts, m (far above
/// the stretch the location neglects: 0.5 mm at 60 N on 1.5 m of 1.5 mm Dyneema).
pub const FK_TOL_M: f64 = 0.01;

/// The number of unknowns for a body on `m` cables.
pub fn parameter_count(m: usize) -> usize {
    BODY_KEYS.len() + DRIVE_KEYS.len() * m
}

/// The motion and the torques at one sample.
#[derive(Debug, Clone, PartialEq)]
pub struct BodySample {
    /// Pose `(x, y, phi)` (m, rad), its rate and its acceleration.
    pub q: Vector3<f64>,
    pub qd: Vector3<f64>,
    pub qdd: Vector3<f64>,
    /// Per drive: `betad`, rad/s, `betadd`, rad/s^2, applied torque, N m.
    pub betad_radps: Vec<f64>,
    pub betadd_radps2: Vec<f64>,
    pub torque_nm: Vec<f64>,
}

/// Identify the rigid body of `robot` and its drives from `log`.
pub fn identify(robot: &Robot, log: &RigLog, opts: &Options) -> Result<Fit, IdentifyError> {
    let (samples, stats) = samples(robot, log, opts)?;
    let mut fit = fit(robot, &samples, (stats.window as f64).sqrt())?;
    fit.rows = log.len();
    fit.samples = stats.taken;
    fit.dropped_reversal = stats.reversal;
    fit.half_window_s = opts.half_window_s;
    Ok(fit)
}

/// The robot's body, refused with the reason where this fit does not apply.
fn checked(robot: &Robot) -> Result<taut_robot::body::Body<'_>, IdentifyError> {
    if robot.params.chain.is_some() {
        return Err(IdentifyError::Chain);
    }
    let body = robot.body().ok_or(IdentifyError::PointPayload)?;
    if let Some(i) = robot
        .params
        .cables
        .iter()
        .position(|c| c.guide_pulley_radius_m > 0.0)
    {
        return Err(IdentifyError::BodyGuide(i));
    }
    Ok(body)
}

/// The samples of `log` for the rigid body of `robot`, and how many were taken and dropped.
pub fn samples(
    robot: &Robot,
    log: &RigLog,
    opts: &Options,
) -> Result<(Vec<BodySample>, SampleCounts), IdentifyError> {
    let body = checked(robot)?;
    let phi0 = log.home_phi_rad.ok_or(LogError::MissingKey(
        "home_phi_rad",
        "the rigid body's orientation at homing",
    ))?;
    let m = robot.cable_count();
    let p = prepare(log, opts, parameter_count(m))?;
    let (n, h, t) = (log.len(), p.h, &log.time_s);
    let home = Vector3::new(log.home_x_m.x, log.home_x_m.y, phi0);
    let l_home = body.lengths(home);
    let r: Vec<f64> = robot.params.cables.iter().map(|c| c.pulley_radius_m).collect();
    let mut guess = home;
    let mut lengths = vec![0.0; m];
    let mut q: [Vec<f64>; 3] = Default::default();
    for (k, &time_s) in t.iter().enumerate() {
        for i in 0..m {
            lengths[i] = l_home[i] - r[i] * p.beta[i][k];
        }
        guess = body
            .forward_kinematics(&lengths, guess, FK_TOL_M)
            .map_err(|e| IdentifyError::Kinematics {
                row: k,
                time_s,
                why: e.to_string(),
            })?
            .pose;
        for (c, v) in q.iter_mut().zip(guess.iter()) {
            c.push(*v);
        }
    }
    let mut out = Vec::new();
    let (mut taken, mut reversal) = (0, 0);
    let mut k = h;
    while k + h < n {
        taken += 1;
        let f: Vec<[f64; 3]> = q.iter().map(|c| smooth::at(t, t, c, k, h)).collect();
        let (betad_radps, betadd_radps2, torque_nm, near_reversal) = drives_at(log, &p, k, opts);
        if near_reversal {
            reversal += 1;
        } else {
            out.push(BodySample {
                q: Vector3::new(f[0][0], f[1][0], f[2][0]),
                qd: Vector3::new(f[0][1], f[1][1], f[2][1]),
                qdd: Vector3::new(f[0][2], f[1][2], f[2][2]),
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

/// Fit the samples (the rows of the module's equations) for the body of `robot`; the standard
/// errors of `sigma^2 (A^T A)^-1` are multiplied by `se_scale` (1 for independent samples).
pub fn fit(robot: &Robot, samples: &[BodySample], se_scale: f64) -> Result<Fit, IdentifyError> {
    let body = checked(robot)?;
    let m = robot.cable_count();
    let np = parameter_count(m);
    let g = body.gravity();
    let r: Vec<f64> = robot.params.cables.iter().map(|c| c.pulley_radius_m).collect();
    let rho = (0..m).map(|i| body.attachment(i).norm()).fold(0.0, f64::max);
    let rho = if rho > 0.0 { rho } else { 1.0 };
    let mut a_rows: Vec<f64> = Vec::with_capacity(3 * samples.len() * np);
    let mut b_rows: Vec<f64> = Vec::with_capacity(3 * samples.len());
    let mut dropped_model = 0;
    let mut row = vec![0.0; np];
    for s in samples {
        let Ok(w) = body.spanning_structure_matrix(s.q) else {
            dropped_model += 1;
            continue;
        };
        let (sn, cs) = s.q.z.sin_cos();
        let (e1, e2) = (Vector2::new(cs, sn), Vector2::new(-sn, cs));
        let a = s.qdd.xy() - g;
        let (phid, phidd) = (s.qd.z, s.qdd.z);
        for e in 0..3 {
            let scale = if e == 2 { 1.0 / rho } else { 1.0 };
            if e < 2 {
                row[0] = a[e];
                row[1] = phidd * e2[e] - phid * phid * e1[e];
                row[2] = -phidd * e1[e] - phid * phid * e2[e];
                row[3] = 0.0;
            } else {
                row[0] = 0.0;
                row[1] = cross(e1, a) / rho;
                row[2] = cross(e2, a) / rho;
                row[3] = phidd / rho;
            }
            let mut b = 0.0;
            for (i, ri) in r.iter().enumerate() {
                let c = w[(e, i)] * scale / ri;
                let j = BODY_KEYS.len() + DRIVE_KEYS.len() * i;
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
    let used = b_rows.len() / 3;
    if b_rows.len() <= 3 * np {
        return Err(IdentifyError::TooFewSamples { used, params: np });
    }
    let a = DMatrix::from_row_slice(b_rows.len(), np, &a_rows);
    let sol = lsq::solve(&a, &DVector::from_vec(b_rows));
    let mut estimates = body_estimates(robot, &sol, se_scale);
    estimates.extend(drive_estimates(robot, &sol, BODY_KEYS.len(), se_scale));
    estimates.extend(derived(&estimates, &sol, se_scale, robot));
    Ok(Fit {
        estimates,
        not_in_model: not_in_model(m),
        rows: samples.len(),
        samples: samples.len(),
        samples_used: used,
        dropped_reversal: 0,
        dropped_model,
        rank: sol.rank,
        unknowns: np,
        condition: sol.condition,
        residual_rms_n: sol.residual_rms,
        half_window_s: 0.0,
    })
}

/// The estimates of `M`, `p` and `I_O` (the first four columns).
fn body_estimates(robot: &Robot, sol: &lsq::Solution, se_scale: f64) -> Vec<Estimate> {
    let pl = &robot.params.payload;
    let (mass, b) = (pl.mass_kg, pl.body.as_ref());
    let (com, ig) = b.map_or(([0.0; 2], f64::NAN), |b| (b.com_body_m, b.inertia_kgm2));
    let given = [
        mass,
        mass * com[0],
        mass * com[1],
        ig + mass * (com[0] * com[0] + com[1] * com[1]),
    ];
    let first_moment = "collinear with other parameters: the first moment acts through the moment needed to \
        accelerate an off-centre mass, the forces of a rotation and gravity's moment, and the motion does not \
        tell this component from the others (a vertical robot at one orientation sees only the component across gravity)";
    let inertia = "collinear with other parameters: the inertia acts only through the angular acceleration, \
        and the motion does not turn the body enough to tell it from the others";
    (0..BODY_KEYS.len())
        .map(|j| {
            let (value, se) = (sol.theta[j], sol.se[j] * se_scale);
            let (why, sign) = match j {
                0 => (COLLINEAR, Sign::Positive),
                1 | 2 => (first_moment, Sign::AnyWithZero),
                _ => (inertia, Sign::Positive),
            };
            let why = judge(value, se, sol.collinear[j], why, sign, sol);
            Estimate::new(BODY_KEYS[j], value, se, given[j], why)
        })
        .collect()
}

/// The robot-file keys from the body's unknowns: `payload.com_body_m[k] = p_k / M` and
/// `payload.inertia_kgm2 = I_O - |p|^2 / M`, with the propagated standard errors.
fn derived(est: &[Estimate], sol: &lsq::Solution, se_scale: f64, robot: &Robot) -> Vec<Estimate> {
    let th = &sol.theta;
    let (mass, p1, p2) = (th[0], th[1], th[2]);
    let se_of = |grad: &[(usize, f64)]| {
        let mut v = 0.0;
        for &(i, gi) in grad {
            for &(j, gj) in grad {
                v += gi * gj * sol.cov[(i, j)];
            }
        }
        v.max(0.0).sqrt() * se_scale
    };
    let needs = |cols: &[usize]| -> String {
        let missing: Vec<&str> = cols
            .iter()
            .filter(|&&j| !est[j].identified)
            .map(|&j| BODY_KEYS[j])
            .collect();
        if missing.is_empty() {
            String::new()
        } else {
            format!(
                "follows from {}, which the log does not determine",
                missing.join(" and ")
            )
        }
    };
    let b = robot.params.payload.body.as_ref();
    let mut out = Vec::with_capacity(3);
    for (k, pk) in [p1, p2].into_iter().enumerate() {
        let value = pk / mass;
        let se = se_of(&[(0, -pk / (mass * mass)), (k + 1, 1.0 / mass)]);
        let given = b.map_or(f64::NAN, |b| b.com_body_m[k]);
        out.push(Estimate::new(
            &format!("payload.com_body_m[{k}]"),
            value,
            se,
            given,
            needs(&[0, k + 1]),
        ));
    }
    let p2sum = p1 * p1 + p2 * p2;
    let value = th[3] - p2sum / mass;
    let se = se_of(&[
        (0, p2sum / (mass * mass)),
        (1, -2.0 * p1 / mass),
        (2, -2.0 * p2 / mass),
        (3, 1.0),
    ]);
    let mut why = needs(&[0, 1, 2, 3]);
    if why.is_empty() {
        why = judge(value, se, false, COLLINEAR, Sign::Positive, sol);
    }
    let given = b.map_or(f64::NAN, |b| b.inertia_kgm2);
    out.push(Estimate::new("payload.inertia_kgm2", value, se, given, why));
    out
}

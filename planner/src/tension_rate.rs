//! The tension-rate-limited timing of a payload on a pose path (a rigid body's, a chain's):
//! minimum time with every cable's tension rate bounded, `|dT_i/dt| <= R`, on the third-order
//! solver of the point payload's rate-limited timing ([`crate::topp3`], generic rows), and its
//! dense check, for any payload whose tensions are affine in the path's rates
//! ([`AffineTensionPath`]: [`crate::body_rate`], [`crate::chain_rate`]).
//!
//! The rows need tensions affine in `(A, B) = (sd^2, sdd)`, `T_i = m_i B + n_i A + g_i` (the
//! distribution nearest the middle of the bounds, [`crate::drive_rows::affine_tensions_of`]). Its
//! second-order rows are each cable's tension within the bounds (tightened by the point
//! payload's [`TENSION_MARGIN`]): inside them it is the exact distribution (the QP nearest the
//! middle), so the rate rows `sqrt(A) (n_i' A + (m_i' + 2 n_i) B + m_i C + g_i') within +-R`
//! (`C = sddd / sd`, the derivatives along `s` by central differences) bound the rates of the
//! tensions the verification and the controller compute. With more cables than the freedom this
//! is a subset of the feasible set (the facets let a cable rest at a bound; these rows do not).
//! The drives' torque rows are those of the other timings; the speed and acceleration limits as
//! for a point payload ([`crate::rate_rows`]).
//!
//! The dense check ([`check_rate`]): the exact tensions of the timed motion at evenly spaced
//! times, their differences over the spacing against `R (1 + RATE_TOLERANCE)`; a plan whose
//! check fails is slowed down by its overshoot ([`slow_to_rate`]).

use crate::actuation::{Drive, TorqueCoefficients};
use crate::drive_rows::viscous_range;
use crate::pose_limits::PoseLimits;
use crate::pose_path::PosePath;
use crate::profile::Profile;
use crate::rate_limited::{rate_grid, RATE_MARGIN, RATE_TOLERANCE, TENSION_MARGIN};
use crate::rate_rows::{limit_rows, push_torque_rows};
use crate::row_timing::TimingFailure;
use crate::topp3::{solve_topp3, RateOptions, SecondOrderRow, ThirdOrderRow, Topp3Failure, Topp3Rows};
use crate::toppra::{LinearConstraint, Projector};
use nalgebra::DVector;
use serde::Serialize;

/// A payload on a pose path whose tensions are affine in `(sdd, sd^2)` at each point: what the
/// rate-limited timing's rows need (a rigid body's, a chain's).
pub(crate) trait AffineTensionPath {
    /// The payload, for the messages ("body", "chain").
    fn what(&self) -> &'static str;
    /// The tension bounds, N.
    fn bounds(&self) -> (f64, f64);
    /// The cables.
    fn cable_count(&self) -> usize;
    /// The affine tensions `(m, n, g)` (of `sdd`, `sd^2`, 1) at `s`.
    fn coefficients(&self, s: f64) -> Result<[DVector<f64>; 3], TimingFailure>;
    /// The torque coefficients of `drives` at `s`.
    fn torque_coefficients(&self, s: f64, drives: &[Drive])
        -> Result<Vec<TorqueCoefficients>, TimingFailure>;
}

/// The rate-limited rest-to-rest profile of one piece `path` of `model` with the bound
/// `rate_n_per_s`, N/s (the module doc's rows).
pub(crate) fn rate_limited_rows(
    model: &dyn AffineTensionPath,
    path: &PosePath,
    limits: &PoseLimits,
    drives: Option<&[Drive]>,
    rate_n_per_s: f64,
    opts: &RateOptions,
) -> Result<Profile, TimingFailure> {
    let len = path.length();
    let s = rate_grid(len, opts.grid_points, &path.breakpoints(), opts.end_fraction);
    let n = s.len();
    let m = model.cable_count();
    let (b_lo, b_hi) = model.bounds();
    let margin = TENSION_MARGIN * (b_hi - b_lo);
    let (lo, hi) = (b_lo + margin, b_hi - margin);
    let x_speed = limits.speed_limit.map_or(f64::INFINITY, |v| v * v);
    let r = rate_n_per_s * (1.0 - RATE_MARGIN);
    let h = 1e-6 * len;
    let mut a_max = vec![0.0; n];
    let mut tension = vec![SecondOrderRow::default(); m];
    let mut torque_hi = vec![SecondOrderRow::default(); m];
    let mut torque_lo = vec![SecondOrderRow::default(); m];
    let mut rate = vec![ThirdOrderRow::default(); m];
    let mut proj = Projector::default();
    let mut rows: Vec<LinearConstraint> = Vec::with_capacity(3 * m);
    for (k, &sk) in s.iter().enumerate() {
        let [cm, cn, cg] = model.coefficients(sk)?;
        if k == 0 || k + 1 == n {
            if let Some(i) = (0..m).find(|&i| !(cg[i] >= lo && cg[i] <= hi)) {
                return Err((
                    sk,
                    format!(
                        "the {what} rests here with cable {} at {:.3} N, outside [{lo:.3}, {hi:.3}] N, in the \
                         distribution nearest the middle of the bounds: the rate-limited timing of a {what} keeps \
                         every cable of that distribution within the bounds (its rates are then the exact \
                         distribution's) and cannot rest a cable at a bound, which would take the exact \
                         distribution's active set in its rows; end the path where every cable is inside \
                         the bounds at rest, widen them, or use timing = \"smooth\"",
                        i + 1,
                        cg[i],
                        what = model.what(),
                    ),
                ));
            }
        }
        let (sa, sb) = ((sk - h).max(0.0), (sk + h).min(len));
        let ([ma, na, ga], [mb, nb, gb]) = (model.coefficients(sa)?, model.coefficients(sb)?);
        let w = 1.0 / (sb - sa);
        rows.clear();
        for i in 0..m {
            rows.push(LinearConstraint {
                a: cm[i],
                b: cn[i],
                c: cg[i],
                lo,
                hi,
                tag: i as u32,
            });
            let t = &mut tension[i];
            t.a.push(cn[i]);
            t.b.push(cm[i]);
            t.lo.push(lo - cg[i]);
            t.hi.push(hi - cg[i]);
            let z = &mut rate[i];
            z.a.push((nb[i] - na[i]) * w);
            z.b.push((mb[i] - ma[i]) * w + 2.0 * cn[i]);
            z.c.push(cm[i]);
            z.d.push((gb[i] - ga[i]) * w);
            z.lo.push(-r);
            z.hi.push(r);
        }
        let mut x_m = proj.max_x(&rows, x_speed).unwrap_or(0.0).min(x_speed);
        if let Some(drives) = drives {
            let coeffs = model.torque_coefficients(sk, drives)?;
            // as in the other timings: the viscous envelope on [0, x_m], x_m imposed
            x_m = viscous_range(&mut proj, &rows, &coeffs, drives, x_speed);
            for (i, (tc, d)) in coeffs.iter().zip(drives).enumerate() {
                push_torque_rows(&mut torque_hi[i], &mut torque_lo[i], tc, d, x_m);
            }
        }
        if !x_m.is_finite() {
            x_m = 1e8;
        }
        a_max[k] = x_m.max(1e-12);
    }
    let mut second = tension;
    if drives.is_some() {
        second.extend(torque_hi);
        second.extend(torque_lo);
    }
    second.extend(limit_rows(&s, limits.speed_limit, limits.acceleration_limit));
    let problem = Topp3Rows {
        s: s.clone(),
        a_max,
        second,
        third: rate,
    };
    let sol = solve_topp3(&problem, opts).map_err(|e| match e {
        Topp3Failure::Solver(msg) => (
            0.0,
            format!(
                "rate-limited timing: {msg}; with tension_rate_max_n_per_s = {rate_n_per_s} N/s (a larger bound \
                 or another planner.rate_grid_points may work)"
            ),
        ),
        Topp3Failure::Stall { index } => (
            s[index],
            "the third-order solution stalls here (zero speed inside the path): raise \
             limits.tension_rate_max_n_per_s"
                .to_string(),
        ),
    })?;
    Ok(Profile::Jerk(sol.profile))
}

/// The dense check of a payload's tension rates.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct PoseRateCheck {
    pub samples: usize,
    /// The bound, N/s.
    pub rate_max_n_per_s: f64,
    /// The largest `|dT_i/dt|` of each cable, N/s.
    pub rate_abs_max_n_per_s: Vec<f64>,
    /// The time of the largest over the cables, s.
    pub time_of_max_s: f64,
    /// Every difference within `R (1 + RATE_TOLERANCE)`?
    pub ok: bool,
}

impl PoseRateCheck {
    /// The largest rate over the cables, N/s.
    pub fn worst(&self) -> f64 {
        self.rate_abs_max_n_per_s.iter().fold(0.0, |a, b| a.max(*b))
    }
}

/// The dense check of any payload's tension rates: `tensions(t)` (the `m` tensions of the
/// motion at time `t`, asked at increasing times) at `samples` evenly spaced times of
/// `profile`, their differences over the spacing against `rate_n_per_s`. `None` where
/// `tensions` has none.
pub(crate) fn check_rate(
    profile: &Profile,
    samples: usize,
    rate_n_per_s: f64,
    m: usize,
    mut tensions: impl FnMut(f64) -> Option<DVector<f64>>,
) -> Option<PoseRateCheck> {
    let n = samples.max(3);
    let tf = profile.duration();
    let dt = tf / (n - 1) as f64;
    let mut check = PoseRateCheck {
        samples: n,
        rate_max_n_per_s: rate_n_per_s,
        rate_abs_max_n_per_s: vec![0.0; m],
        time_of_max_s: 0.0,
        ok: true,
    };
    let mut prev: Option<DVector<f64>> = None;
    let mut worst = 0.0;
    for k in 0..n {
        let t = if k == n - 1 { tf } else { k as f64 * dt };
        let tn = tensions(t)?;
        if let Some(pt) = &prev {
            for i in 0..m {
                let rt = ((tn[i] - pt[i]) / dt).abs();
                check.rate_abs_max_n_per_s[i] = check.rate_abs_max_n_per_s[i].max(rt);
                if rt > worst {
                    worst = rt;
                    check.time_of_max_s = t - 0.5 * dt;
                }
            }
        }
        prev = Some(tn);
    }
    check.ok = worst <= rate_n_per_s * (1.0 + RATE_TOLERANCE);
    Some(check)
}

/// Rounds of slowing down a rate-limited plan whose dense rate check fails.
const RATE_ROUNDS: usize = 3;

/// Between the third-order grid's stations the rates can pass `R`: `raw` slowed down by the
/// overshoot of its dense check `check` (every term of a rate scales by `1 / lambda` or
/// faster), a few rounds, with the time scale applied.
pub(crate) fn slow_to_rate(
    mut raw: Profile,
    rate_n_per_s: f64,
    check: impl Fn(&Profile) -> Option<PoseRateCheck>,
) -> (Profile, f64) {
    let mut time_scale = 1.0;
    for _ in 0..RATE_ROUNDS {
        let Some(c) = check(&raw) else {
            break;
        };
        if c.ok {
            break;
        }
        let lambda = c.worst() / rate_n_per_s * (1.0 + 1e-6);
        raw = raw.time_scaled(lambda);
        time_scale *= lambda;
    }
    (raw, time_scale)
}

//! Dense verification: recompute every tension from the model (eq. 4, not the planner's
//! coefficients or rows; with more cables than degrees of freedom the exact distribution within
//! the bounds) along the timed trajectory, and optionally the motor torques, and report their
//! extremes per cable, and the path speed against the speed limit if there is one.
//!
//! The evaluation is [`FastModel`], an independent implementation of eq. 1-4 and of the pulley model
//! from the state `(x, xd, xdd)` of each time sample (tested against [`Robot::tensions`]).
//!
//! Besides pass/fail it gives, in closed form, the smallest time scale `lambda >= 1` at which the
//! same samples would pass: slowing a profile down by `lambda` keeps the path points and turns
//! `tau - d` into `(tau - d) / lambda^2` (`d` the static tension there) and a motor torque
//! `r d + v + w` (viscous part `v`, the rest `w`) into `r d + v / lambda + w / lambda^2`.

use crate::fastmodel::FastModel;
use crate::path::Path;
use crate::profile::{Cursor, Profile};
use nalgebra::Vector2;
use serde::Serialize;
use taut_robot::{Robot, TensionBounds};

/// One sample of a timed trajectory.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TrajectoryPoint {
    pub time_s: f64,
    /// Path coordinate and its derivatives.
    pub l: f64,
    pub ld: f64,
    pub ldd: f64,
    /// Payload position, velocity and acceleration (m, m/s, m/s^2).
    pub x: Vector2<f64>,
    pub xd: Vector2<f64>,
    pub xdd: Vector2<f64>,
}

/// Sample a path timed by a profile: `xd = x' ld`, `xdd = x' ldd + x'' ld^2` (on a multi-piece
/// path, within the piece the profile is on).
pub fn sample<P: Path + ?Sized>(path: &P, profile: &Profile, time_s: f64) -> TrajectoryPoint {
    sample_with(path, profile, time_s, &mut Cursor::default())
}

/// [`sample`] for increasing times, with a profile cursor.
#[inline]
pub fn sample_with<P: Path + ?Sized>(
    path: &P,
    profile: &Profile,
    time_s: f64,
    cursor: &mut Cursor,
) -> TrajectoryPoint {
    let e = profile.eval_piece_with(time_s, cursor);
    let pp = path.at_piece(e.piece, e.local_l, e.l);
    TrajectoryPoint {
        time_s,
        l: e.l,
        ld: e.ld,
        ldd: e.ldd,
        x: pp.x,
        xd: pp.dx * e.ld,
        xdd: pp.dx * e.ldd + pp.ddx * e.ld * e.ld,
    }
}

/// Tension (and torque) extremes found by the dense verification.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Verification {
    /// Number of time samples.
    pub samples: usize,
    pub tension_min_n: Vec<f64>,
    pub tension_max_n: Vec<f64>,
    /// Times of the extremes, s.
    pub time_of_min_s: Vec<f64>,
    pub time_of_max_s: Vec<f64>,
    /// Path coordinates of the extremes.
    pub l_of_min: Vec<f64>,
    pub l_of_max: Vec<f64>,
    /// Bounds checked against, N.
    pub bound_min_n: f64,
    pub bound_max_n: f64,
    /// Were the motor torques checked against their limits?
    pub torque_checked: bool,
    /// Largest `|u_i|`, N m, with time and path coordinate.
    pub torque_max_abs_nm: Vec<f64>,
    pub time_of_torque_max_s: Vec<f64>,
    pub l_of_torque_max: Vec<f64>,
    /// `motor_torque_max_nm` of each drive.
    pub torque_limit_nm: Vec<f64>,
    /// The speed limit `ld <= ld_lim` checked against (path units/s), if any.
    pub speed_limit: Option<f64>,
    /// Largest `|ld|` over the samples, path units/s, with its time and path coordinate.
    pub speed_max: f64,
    pub time_of_speed_max_s: f64,
    pub l_of_speed_max: f64,
    /// Did every sample stay within the bounds and the speed limit (and the model stay defined)?
    pub ok: bool,
    /// A point where the model was undefined, if any.
    pub model_error: Option<String>,
    /// The smallest time scale `lambda >= 1` with which these samples would pass (1 if they do;
    /// with [`VerifyOptions::margin_n`], would stay that far inside the tension bounds), `None` if
    /// no slowing down can help (a static load outside the bounds, or a model error).
    pub min_time_scale: Option<f64>,
    /// Bounds on each tension between consecutive samples, N: on `[t_j, t_{j+1}]` a continuous
    /// tension whose slope is continuous but for kinks stays within
    /// `min(tau_j, tau_{j+1}) - (|D2_j| + |D2_{j+1}|) / 4` and `max(..) + (..)`, with
    /// `D2_j = tau_{j+1} - 2 tau_j + tau_{j-1}` (a quadratic passes its samples by `|D2| / 8`, a kink
    /// by at most a quarter of the slope jump times the spacing). Meaningful for the quintic and
    /// smooth timings; across the time-optimal profile's acceleration jumps these are loose.
    pub tension_min_between_n: Vec<f64>,
    pub tension_max_between_n: Vec<f64>,
    /// The largest such allowance `(|D2_j| + |D2_{j+1}|) / 4` over the intervals whose bounds leave
    /// `[bound_min_n, bound_max_n]`, N (0 if none does).
    pub between_excursion_n: f64,
}

impl Verification {
    /// Do the between-samples bounds stay within the tension bounds (up to round-off)?
    pub fn between_ok(&self) -> bool {
        let tol = 1e-9 * self.bound_max_n.abs().max(1.0);
        (0..self.tension_min_between_n.len()).all(|i| {
            self.tension_min_between_n[i] >= self.bound_min_n - tol
                && self.tension_max_between_n[i] <= self.bound_max_n + tol
        })
    }
}

/// What the dense verification checks.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct VerifyOptions {
    /// Evenly spaced time samples over `[0, tf]`, both ends included.
    pub samples: usize,
    pub bounds: TensionBounds,
    /// Check `|u_i| <= motor_torque_max_nm` too.
    pub torque: bool,
    /// `min_time_scale` aims this far inside the tension bounds, N (the pass/fail check does not).
    pub margin_n: f64,
    /// Check `|ld| <= speed_limit` (path units/s) too.
    pub speed_limit: Option<f64>,
}

/// The speed check accepts `ld_lim (1 + SPEED_TOLERANCE)` (round-off where a plan rides the limit).
pub const SPEED_TOLERANCE: f64 = 1e-9;

/// Verify on `samples` evenly spaced times over `[0, tf]` (tensions only).
pub fn verify<P: Path + ?Sized>(
    robot: &Robot,
    path: &P,
    profile: &Profile,
    samples: usize,
    bounds: TensionBounds,
) -> Verification {
    verify_with(
        &FastModel::new(robot),
        path,
        profile,
        &VerifyOptions {
            samples,
            bounds,
            torque: false,
            margin_n: 0.0,
            speed_limit: None,
        },
    )
}

/// The smallest positive root of `a m^2 + b m + c` (with `c < 0`), if any.
fn first_positive_root(a: f64, b: f64, c: f64) -> Option<f64> {
    if a == 0.0 {
        return (b > 0.0).then(|| -c / b);
    }
    let disc = b * b - 4.0 * a * c;
    if disc < 0.0 {
        return None;
    }
    let q = -0.5 * (b + b.signum() * disc.sqrt());
    let mut best: Option<f64> = None;
    for r in [q / a, if q != 0.0 { c / q } else { f64::NAN }] {
        if r > 0.0 && r.is_finite() && best.is_none_or(|b| r < b) {
            best = Some(r);
        }
    }
    best
}

/// The largest `mu = 1/lambda in (0, 1]` up to which `lo <= s + v mu + w mu^2 <= hi` holds for all
/// smaller `mu`, given that it holds at `mu = 0` (`None` if it does not).
fn largest_rate(s: f64, v: f64, w: f64, lo: f64, hi: f64) -> Option<f64> {
    if !(s > lo && s < hi) {
        return None;
    }
    let mut mu = 1.0f64;
    // s + v m + w m^2 - hi = 0 and lo - s - v m - w m^2 = 0, both negative at m = 0
    if let Some(r) = first_positive_root(w, v, s - hi) {
        mu = mu.min(r);
    }
    if let Some(r) = first_positive_root(-w, -v, lo - s) {
        mu = mu.min(r);
    }
    Some(mu)
}

/// Widen cable `i`'s between-samples bounds by the interval `[a, b]` (sampled tensions) with its
/// allowance.
fn between(v: &mut Verification, i: usize, a: f64, b: f64, allowance: f64) {
    let lo = a.min(b) - allowance;
    let hi = a.max(b) + allowance;
    v.tension_min_between_n[i] = v.tension_min_between_n[i].min(lo);
    v.tension_max_between_n[i] = v.tension_max_between_n[i].max(hi);
    if lo < v.bound_min_n || hi > v.bound_max_n {
        v.between_excursion_n = v.between_excursion_n.max(allowance);
    }
}

/// Dense verification with an independent model evaluation.
pub fn verify_with<P: Path + ?Sized>(
    model: &FastModel,
    path: &P,
    profile: &Profile,
    opts: &VerifyOptions,
) -> Verification {
    let (min_n, max_n) = (opts.bounds.min_n(), opts.bounds.max_n());
    let drives = model.drives();
    let m = drives.len();
    let redundant = model.is_redundant();
    let samples = opts.samples;
    let mut v = Verification {
        samples,
        tension_min_n: vec![f64::INFINITY; m],
        tension_max_n: vec![f64::NEG_INFINITY; m],
        time_of_min_s: vec![0.0; m],
        time_of_max_s: vec![0.0; m],
        l_of_min: vec![0.0; m],
        l_of_max: vec![0.0; m],
        bound_min_n: min_n,
        bound_max_n: max_n,
        torque_checked: opts.torque,
        torque_max_abs_nm: vec![0.0; m],
        time_of_torque_max_s: vec![0.0; m],
        l_of_torque_max: vec![0.0; m],
        torque_limit_nm: drives.iter().map(|d| d.torque_max_nm).collect(),
        speed_limit: opts.speed_limit,
        speed_max: 0.0,
        time_of_speed_max_s: 0.0,
        l_of_speed_max: 0.0,
        ok: true,
        model_error: None,
        min_time_scale: Some(1.0),
        tension_min_between_n: vec![f64::INFINITY; m],
        tension_max_between_n: vec![f64::NEG_INFINITY; m],
        between_excursion_n: 0.0,
    };
    let (aim_lo, aim_hi) = (min_n + opts.margin_n, max_n - opts.margin_n);
    // the last three tensions per cable (oldest first) and the last second difference
    let mut prev = vec![[f64::NAN; 3]; m];
    let mut last_dd = vec![f64::NAN; m];
    let mut loads = model.loads_buffer();
    let tf = profile.duration();
    let n = samples.max(2);
    // the smallest mu = 1/lambda over the samples
    let mut mu_min = 1.0f64;
    let mut hopeless = false;
    let mut cursor = Cursor::default();
    let dt = tf / (n - 1) as f64;
    for k in 0..n {
        let t = if k == n - 1 { tf } else { dt * k as f64 };
        let p = sample_with(path, profile, t, &mut cursor);
        // the speed: slowing down by lambda divides ld by lambda
        if p.ld.abs() > v.speed_max {
            v.speed_max = p.ld.abs();
            v.time_of_speed_max_s = t;
            v.l_of_speed_max = p.l;
        }
        if let Some(lim) = opts.speed_limit {
            if p.ld.abs() > lim {
                mu_min = mu_min.min(lim / p.ld.abs());
            }
        }
        if let Err(e) = model.loads_into(p.x, p.xd, p.xdd, opts.bounds, &mut loads) {
            v.ok = false;
            v.model_error = Some(format!("t = {t:.4} s: {e}"));
            hopeless = true;
            break;
        }
        for (i, drive) in drives.iter().enumerate() {
            let tau = loads.tension_n[i];
            if tau < v.tension_min_n[i] {
                v.tension_min_n[i] = tau;
                v.time_of_min_s[i] = t;
                v.l_of_min[i] = p.l;
            }
            if tau > v.tension_max_n[i] {
                v.tension_max_n[i] = tau;
                v.time_of_max_s[i] = t;
                v.l_of_max[i] = p.l;
            }
            // second difference at the previous sample; bounds on the interval before it
            let [_, t1, t2] = prev[i];
            let dd = (tau - 2.0 * t2 + t1).abs();
            if dd.is_finite() {
                let allowance = if last_dd[i].is_finite() {
                    (last_dd[i] + dd) / 4.0
                } else {
                    dd / 2.0
                };
                between(&mut v, i, t1, t2, allowance);
                last_dd[i] = dd;
            }
            prev[i] = [t1, t2, tau];
            if tau < aim_lo || tau > aim_hi {
                // with more cables than degrees of freedom the tensions are distributed: the
                // zonotope's facets give the scale in closed form instead
                let mu = if redundant {
                    loads.facet_rate(aim_lo, aim_hi)
                } else {
                    let d = loads.static_n[i];
                    largest_rate(d, 0.0, tau - d, aim_lo, aim_hi)
                };
                match mu {
                    Some(mu) => mu_min = mu_min.min(mu),
                    None => hopeless = true,
                }
            }
            if opts.torque {
                let u = loads.torque_nm[i];
                if u.abs() > v.torque_max_abs_nm[i] {
                    v.torque_max_abs_nm[i] = u.abs();
                    v.time_of_torque_max_s[i] = t;
                    v.l_of_torque_max[i] = p.l;
                }
                let lim = drive.torque_max_nm;
                if u.abs() > lim {
                    let s = drive.radius_m * loads.static_n[i];
                    let visc = loads.torque_viscous_nm[i];
                    match largest_rate(s, visc, u - s - visc, -lim, lim) {
                        Some(mu) => mu_min = mu_min.min(mu),
                        None => hopeless = true,
                    }
                }
            }
        }
    }
    // the last interval: only one second difference
    for i in 0..m {
        let [_, t1, t2] = prev[i];
        if last_dd[i].is_finite() {
            between(&mut v, i, t1, t2, last_dd[i] / 2.0);
        }
    }
    // A tiny tolerance for round-off where a bound is met exactly.
    let tol = 1e-9 * max_n.abs().max(1.0);
    for i in 0..m {
        if v.tension_min_n[i] < min_n - tol || v.tension_max_n[i] > max_n + tol {
            v.ok = false;
        }
        if opts.torque && v.torque_max_abs_nm[i] > v.torque_limit_nm[i] * (1.0 + 1e-9) {
            v.ok = false;
        }
    }
    if v.speed_limit
        .is_some_and(|lim| v.speed_max > lim * (1.0 + SPEED_TOLERANCE))
    {
        v.ok = false;
    }
    v.min_time_scale = if hopeless {
        None
    } else if v.ok && opts.margin_n == 0.0 {
        Some(1.0)
    } else {
        Some(1.0 / mu_min)
    };
    v
}

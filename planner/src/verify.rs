//! Dense verification: recompute both tensions from the model (eq. 4, not the planner's
//! coefficients) along the timed trajectory and report their extremes per cable.

use crate::path::Path;
use crate::profile::Profile;
use nalgebra::Vector2;
use serde::Serialize;
use taut_robot::Robot;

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

/// Sample a path timed by a profile: `xd = x' ld`, `xdd = x' ldd + x'' ld^2`.
pub fn sample<P: Path + ?Sized>(path: &P, profile: &Profile, time_s: f64) -> TrajectoryPoint {
    let (l, ld, ldd) = profile.eval(time_s);
    let pp = path.at(l);
    TrajectoryPoint {
        time_s,
        l,
        ld,
        ldd,
        x: pp.x,
        xd: pp.dx * ld,
        xdd: pp.dx * ldd + pp.ddx * ld * ld,
    }
}

/// Tension extremes found by the dense verification.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Verification {
    /// Number of time samples.
    pub samples: usize,
    pub tension_min_n: [f64; 2],
    pub tension_max_n: [f64; 2],
    /// Times of the extremes, s.
    pub time_of_min_s: [f64; 2],
    pub time_of_max_s: [f64; 2],
    /// Path coordinates of the extremes.
    pub l_of_min: [f64; 2],
    pub l_of_max: [f64; 2],
    /// Bounds checked against, N.
    pub bound_min_n: f64,
    pub bound_max_n: f64,
    /// Did every sample stay within the bounds (and the model stay defined)?
    pub ok: bool,
    /// A point where the model was undefined, if any.
    pub model_error: Option<String>,
}

/// Verify on `samples` evenly spaced times over `[0, tf]`.
pub fn verify<P: Path + ?Sized>(
    robot: &Robot,
    path: &P,
    profile: &Profile,
    samples: usize,
    min_n: f64,
    max_n: f64,
) -> Verification {
    let tf = profile.duration();
    let mut v = Verification {
        samples,
        tension_min_n: [f64::INFINITY; 2],
        tension_max_n: [f64::NEG_INFINITY; 2],
        time_of_min_s: [0.0; 2],
        time_of_max_s: [0.0; 2],
        l_of_min: [0.0; 2],
        l_of_max: [0.0; 2],
        bound_min_n: min_n,
        bound_max_n: max_n,
        ok: true,
        model_error: None,
    };
    let n = samples.max(2);
    for k in 0..n {
        let t = tf * k as f64 / (n - 1) as f64;
        let p = sample(path, profile, t);
        let tau = match robot.tensions(p.x, p.xd, p.xdd) {
            Ok(tau) => tau,
            Err(e) => {
                v.ok = false;
                v.model_error = Some(format!("t = {t:.4} s: {e}"));
                break;
            }
        };
        for i in 0..2 {
            if tau[i] < v.tension_min_n[i] {
                v.tension_min_n[i] = tau[i];
                v.time_of_min_s[i] = t;
                v.l_of_min[i] = p.l;
            }
            if tau[i] > v.tension_max_n[i] {
                v.tension_max_n[i] = tau[i];
                v.time_of_max_s[i] = t;
                v.l_of_max[i] = p.l;
            }
        }
    }
    // A tiny tolerance for round-off where a bound is met exactly.
    let tol = 1e-9 * max_n.abs().max(1.0);
    for i in 0..2 {
        if v.tension_min_n[i] < min_n - tol || v.tension_max_n[i] > max_n + tol {
            v.ok = false;
        }
    }
    v
}

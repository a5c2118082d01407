//! The shortest rest-to-rest quintic `s = L sigma(t / tf)` meeting generic rows
//! `lo <= a sdd + b sd^2 + c <= hi` at grid points, the speed and the acceleration limit: with
//! `mu = 1 / tf^2` every row is `c + mu (a L sigma'' + b L^2 sigma'^2)` at the grid point's
//! normalised time, so the largest admissible `mu` is in closed form. The solver knows nothing of
//! the robot: a rigid body's wrench facets and a chain's tension rows both come here.

use crate::quintic::Quintic;
use crate::toppra::LinearConstraint;

/// What decides the shortest quintic's duration.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum QuinticDecider {
    /// The peak speed `15 L / (8 tf)` at the speed limit (also when nothing else binds).
    Speed,
    /// The peak acceleration `10 L / (sqrt(3) tf^2)` at the acceleration limit.
    Acceleration,
    /// Row `tag` at grid point `point`, at its upper or lower bound.
    Row { point: usize, tag: u32, upper: bool },
}

/// Why no quintic exists.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum QuinticFailure {
    /// A row is broken at rest at grid point `point` (the payload cannot be held there).
    AtRest { point: usize },
    /// Nothing bounds the motion, or the duration would be zero; `point` of the decider.
    Unbounded { point: usize },
}

/// `tau` in `[0, 1]` with `10 tau^3 - 15 tau^4 + 6 tau^5 = f` (bisection).
pub fn quintic_tau(f: f64) -> f64 {
    let (mut a, mut b) = (0.0f64, 1.0f64);
    for _ in 0..60 {
        let t = 0.5 * (a + b);
        if t * t * t * (10.0 - 15.0 * t + 6.0 * t * t) < f {
            a = t;
        } else {
            b = t;
        }
    }
    0.5 * (a + b)
}

/// The shortest quintic over the grid `s` (from 0 to the length `s.last()`) meeting `rows[k]` at
/// `s[k]`, `|sd| <= speed_limit` and `|sdd| <= acceleration_limit`, and what decides it.
pub fn shortest_quintic(
    s: &[f64],
    rows: &[Vec<LinearConstraint>],
    speed_limit: Option<f64>,
    acceleration_limit: Option<f64>,
) -> Result<(Quintic, QuinticDecider), QuinticFailure> {
    let len = *s.last().unwrap_or(&0.0);
    let mut mu = f64::INFINITY;
    let mut decided = QuinticDecider::Speed;
    if let Some(v) = speed_limit {
        mu = (8.0 * v / (15.0 * len)).powi(2);
    }
    if let Some(acc) = acceleration_limit {
        let m_acc = acc * 3f64.sqrt() / (10.0 * len);
        if m_acc < mu {
            mu = m_acc;
            decided = QuinticDecider::Acceleration;
        }
    }
    for (k, &sk) in s.iter().enumerate() {
        let t = quintic_tau(sk / len);
        let d1 = 30.0 * t * t * (1.0 - t) * (1.0 - t);
        let d2 = 60.0 * t * (1.0 - t) * (1.0 - 2.0 * t);
        for r in &rows[k] {
            if !(r.c >= r.lo && r.c <= r.hi) {
                return Err(QuinticFailure::AtRest { point: k });
            }
            let d = r.a * len * d2 + r.b * len * len * d1 * d1;
            let (lim, upper) = if d > 0.0 {
                ((r.hi - r.c) / d, true)
            } else if d < 0.0 {
                ((r.lo - r.c) / d, false)
            } else {
                continue;
            };
            if lim < mu {
                mu = lim;
                decided = QuinticDecider::Row {
                    point: k,
                    tag: r.tag,
                    upper,
                };
            }
        }
    }
    if !(mu.is_finite() && mu > 0.0) {
        let point = match decided {
            QuinticDecider::Row { point, .. } => point,
            _ => 0,
        };
        return Err(QuinticFailure::Unbounded { point });
    }
    Ok((
        Quintic {
            length: len,
            tf_s: 1.0 / mu.sqrt(),
        },
        decided,
    ))
}

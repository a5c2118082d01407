//! The rigid-cable pulley model along a path (docs/model.md section 2.3).
//!
//! With rigid cables `l_i + l_route_i = l0_i - r_i beta_i`, so `beta_i = -l_i / r_i + const`.
//! Along a path `x(s)`, with `e_i = (A_i - x)/l_i`:
//!
//! `l_i' = -e_i . x'`, `l_i'' = (|x'|^2 - (e_i . x')^2) / l_i - e_i . x''`,
//!
//! `betad_i = -l_i' sd / r_i`, `betadd_i = -(l_i' sdd + l_i'' sd^2) / r_i`, and the motor torque
//! `u_i = J_i betadd_i + cv_i betad_i + r_i tau_i` becomes, with `tau_i = a_i sdd + b_i sd^2 + d_i`,
//!
//! `u_i = (r_i a_i - J_i l_i'/r_i) sdd + (r_i b_i - J_i l_i''/r_i) sd^2 + r_i d_i - (cv_i l_i'/r_i) sd`.
//!
//! The last (viscous) term is linear in `sd`, not in `x = sd^2`; see [`TorqueCoefficients`].

use nalgebra::Vector2;
use taut_robot::{CableGeometry, PathCoefficients, Robot};

/// One drive: pulley, motor and its torque limit.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Drive {
    /// `r_i`, m.
    pub radius_m: f64,
    /// `J_i`, kg m^2.
    pub inertia_kgm2: f64,
    /// `cv_i`, N m s.
    pub damping_nms: f64,
    /// `|u_i| <= torque_max_nm`, N m.
    pub torque_max_nm: f64,
}

impl Drive {
    /// The drives of a robot, in cable order.
    pub fn of(robot: &Robot) -> Vec<Drive> {
        robot
            .params
            .cables
            .iter()
            .map(|c| Drive {
                radius_m: c.pulley_radius_m,
                inertia_kgm2: c.pulley_inertia_kgm2,
                damping_nms: c.pulley_damping_nms,
                torque_max_nm: c.motor_torque_max_nm,
            })
            .collect()
    }
}

/// Derivatives of every cable length with respect to the path coordinate.
#[derive(Debug, Clone, PartialEq)]
pub struct CableRates {
    /// `l_i' = -e_i . x'`.
    pub dl: Vec<f64>,
    /// `l_i'' = (|x'|^2 - (e_i . x')^2) / l_i - e_i . x''`.
    pub ddl: Vec<f64>,
}

/// `l_i'` and `l_i''` at a path point with geometry `geom` and derivatives `x'`, `x''`.
pub fn cable_rates(geom: &CableGeometry, dx: Vector2<f64>, ddx: Vector2<f64>) -> CableRates {
    let m = geom.len();
    let mut r = CableRates {
        dl: vec![0.0; m],
        ddl: vec![0.0; m],
    };
    let v2 = dx.norm_squared();
    for i in 0..m {
        let e = geom.unit[i];
        let ex = e.dot(&dx);
        r.dl[i] = -ex;
        r.ddl[i] = (v2 - ex * ex) / geom.length_m[i] - e.dot(&ddx);
    }
    r
}

/// Motor torque along a path: `u_i = a sdd + b sd^2 + c + k sd`, N m.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TorqueCoefficients {
    /// `r_i a_i - J_i l_i' / r_i`.
    pub a: f64,
    /// `r_i b_i - J_i l_i'' / r_i`.
    pub b: f64,
    /// `r_i d_i`, the static torque.
    pub c: f64,
    /// `-cv_i l_i' / r_i`, the viscous coefficient of `sd`.
    pub k: f64,
}

impl TorqueCoefficients {
    /// Coefficients of motor `i`.
    pub fn new(drive: &Drive, coeff: &PathCoefficients, rates: &CableRates, i: usize) -> Self {
        let (r, j) = (drive.radius_m, drive.inertia_kgm2);
        TorqueCoefficients {
            a: r * coeff.a[i] - j * rates.dl[i] / r,
            b: r * coeff.b[i] - j * rates.ddl[i] / r,
            c: r * coeff.d[i],
            k: -drive.damping_nms * rates.dl[i] / r,
        }
    }

    /// `u = a sdd + b sd^2 + c + k sd`.
    pub fn torque(&self, sd: f64, sdd: f64) -> f64 {
        self.a * sdd + self.b * sd * sd + self.c + self.k * sd
    }

    /// Linear bounds on the viscous term for `0 <= x = sd^2 <= x_max`: since `sqrt` is concave,
    /// `x / sqrt(x_max) <= sqrt(x) <= (x + x_max) / (2 sqrt(x_max))` (chord below, tangent at
    /// `x_max` above). Returns `(lower, upper)`, each `(coefficient of x, constant)`, such that
    /// `lower(x) <= k sqrt(x) <= upper(x)` on `[0, x_max]`; `None` when `k != 0` and `x_max` is not
    /// finite (no sound linear bound exists then).
    pub fn viscous_envelope(&self, x_max: f64) -> Option<((f64, f64), (f64, f64))> {
        if self.k == 0.0 || x_max == 0.0 {
            return Some(((0.0, 0.0), (0.0, 0.0)));
        }
        if !(x_max.is_finite() && x_max > 0.0) {
            return None;
        }
        let sm = x_max.sqrt();
        let chord = (self.k / sm, 0.0);
        let tangent = (self.k / (2.0 * sm), self.k * sm / 2.0);
        Some(if self.k > 0.0 {
            (chord, tangent)
        } else {
            (tangent, chord)
        })
    }
}

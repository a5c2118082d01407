//! The estimates of a fit from the least-squares solution: which the log determined, and why
//! not the others.

use super::{lsq, Estimate, DRIVE_KEYS};
use taut_robot::Robot;

/// Why a parameter whose column the log cannot tell from the others has no estimate.
pub(crate) const COLLINEAR: &str = "collinear with other parameters: the motion does not excite it";

/// What sign an estimate may have.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum Sign {
    /// A mass, inertia or friction: negative is impossible, zero is not determined.
    Positive,
    /// A torque offset: any sign, zero is not determined.
    Any,
    /// A first moment (a centre of mass): any sign, and zero is a value like any other.
    AnyWithZero,
}

/// Why an estimate is not identified (empty if it is): collinear (`collinear_why`, with the
/// regressor's rank and condition), negative for a [`Sign::Positive`] one, or within three
/// standard errors of zero.
pub(crate) fn judge(
    value: f64,
    se: f64,
    collinear: bool,
    collinear_why: &str,
    sign: Sign,
    sol: &lsq::Solution,
) -> String {
    if collinear || !value.is_finite() {
        format!(
            "{collinear_why} (the regressor has rank {} of {} columns, condition {:.2e})",
            sol.rank,
            sol.theta.len(),
            sol.condition
        )
    } else if value < 0.0 && sign == Sign::Positive {
        format!("negative ({value:.3e} +- {se:.1e}): a mass, inertia or friction cannot be; the log does not determine it")
    } else if value.abs() <= 3.0 * se && sign != Sign::AnyWithZero {
        format!("within three standard errors of zero ({value:.3e} +- {se:.1e}): the motion does not excite it above the noise and model mismatch")
    } else {
        String::new()
    }
}

impl Estimate {
    /// An estimate, identified when `why` is empty.
    pub(crate) fn new(key: &str, value: f64, standard_error: f64, given: f64, why: String) -> Self {
        Estimate {
            key: key.to_string(),
            value,
            standard_error,
            given,
            identified: why.is_empty(),
            why,
        }
    }
}

/// The drives' estimates from the solution's columns `first ..` (four per drive, [`DRIVE_KEYS`]).
pub(crate) fn drive_estimates(
    robot: &Robot,
    sol: &lsq::Solution,
    first: usize,
    se_scale: f64,
) -> Vec<Estimate> {
    let n = DRIVE_KEYS.len();
    (0..n * robot.cable_count())
        .map(|j| {
            let (i, q) = (j / n, j % n);
            let c = &robot.params.cables[i];
            let given = [
                c.pulley_inertia_kgm2,
                c.pulley_damping_nms,
                c.drive_coulomb_friction_nm,
                f64::NAN,
            ][q];
            let col = first + j;
            let (value, se) = (sol.theta[col], sol.se[col] * se_scale);
            let collinear_why = if q >= 2 {
                "collinear: this drive's Coulomb friction and torque offset cannot be told apart (its speed never reverses in the usable samples)"
            } else {
                COLLINEAR
            };
            let sign = if q == 3 { Sign::Any } else { Sign::Positive };
            let why = judge(value, se, sol.collinear[col], collinear_why, sign, sol);
            Estimate::new(&format!("cables[{i}].{}", DRIVE_KEYS[q]), value, se, given, why)
        })
        .collect()
}

/// The parameters never in the regressor of a robot with `m` cables, with the reason.
pub(crate) fn not_in_model(m: usize) -> Vec<(String, String)> {
    (0..m)
        .flat_map(|i| {
            [
                (
                    format!("cables[{i}].drive_stiction_nm"),
                    "samples near a speed reversal are dropped: breakaway is not in the regressor".to_string(),
                ),
                (
                    format!("cables[{i}].damping_ns_per_m"),
                    "the force balance takes the tensions from the payload's motion, not from the cable's stretch: cable damping is not in the regressor".to_string(),
                ),
            ]
        })
        .collect()
}

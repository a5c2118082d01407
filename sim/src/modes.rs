//! The drive-cable modes: how stiff, how fast and how damped the elastic cables make the drives
//! against the payload. The one place their damping ratio is computed.
//!
//! Linearised about the payload at rest at `x` (small motions; the tensions' geometric stiffness
//! and gravity, which shape only the slow payload modes, left out), with coordinates
//! `q = (x, s_1 .. s_m)`, `s_i = r_i beta_i` the cable each pulley has wound in:
//! * mass `diag(M_x, J_1 / r_1^2, .., J_m / r_m^2)` (`M_x` the payload's task-space inertia, the
//!   arm's links included);
//! * cable `i` stretches by `e_i = g_i . q` with `g_i = (-e_hat_i, unit_i)` (`dl/dx = -e_hat`);
//!   it adds `k_i g_i g_i^T` to the stiffness, `k_i = E A / (l_i + l_route,i)`, and `c_i g_i g_i^T`
//!   to the damping, with the pulley's viscous `cv_i / r_i^2` on `s_i`.
//!
//! The stiffness has rank `m`: `n` modes of zero frequency (payload and drives moving together,
//! no cable stretching) and `m` drive-cable modes. Each eigenvalue `lambda` of the first-order
//! system gives the natural frequency `|lambda|` and the damping ratio `-Re(lambda) / |lambda|`.

use crate::error::SimError;
use nalgebra::{DMatrix, DVector, Vector2};
use taut_robot::Robot;

/// One drive-cable mode.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DriveCableMode {
    /// Undamped natural frequency `|lambda| / (2 pi)`, Hz.
    pub frequency_hz: f64,
    /// `zeta = -Re(lambda) / |lambda|` (1: critical damping).
    pub damping_ratio: f64,
}

/// The `m` drive-cable modes of `robot` at `x`, from the lowest frequency up, with every cable's
/// damping `c_i` scaled by `damping_scale`. An error where the robot's model has no dynamics at
/// `x` (an arm that cannot reach it).
pub fn drive_cable_modes(
    robot: &Robot,
    x: Vector2<f64>,
    damping_scale: f64,
) -> Result<Vec<DriveCableMode>, SimError> {
    let m = robot.cable_count();
    let n = 2 + m;
    let inertia = robot.dynamics(x)?.inertia;
    let mut mass = DMatrix::zeros(n, n);
    mass.view_mut((0, 0), (2, 2)).copy_from(&inertia);
    let (mut k, mut c) = (DMatrix::zeros(n, n), DMatrix::zeros(n, n));
    for (i, p) in robot.params.cables.iter().enumerate() {
        let r = p.pulley_radius_m;
        mass[(2 + i, 2 + i)] = p.pulley_inertia_kgm2 / (r * r);
        let to_exit = Vector2::from(p.exit_point_m) - x;
        let l = to_exit.norm();
        let e = to_exit / l;
        let mut g = DVector::zeros(n);
        g[0] = -e.x;
        g[1] = -e.y;
        g[2 + i] = 1.0;
        let gg = &g * g.transpose();
        k += gg.clone() * (p.axial_rigidity_n() / (l + p.route_length_m));
        c += gg * (p.damping_ns_per_m * damping_scale);
        c[(2 + i, 2 + i)] += p.pulley_damping_nms / (r * r);
    }
    let inv = mass
        .try_inverse()
        .ok_or_else(|| SimError::World("the mass matrix is singular".into()))?;
    let mut a = DMatrix::zeros(2 * n, 2 * n);
    a.view_mut((0, n), (n, n)).fill_with_identity();
    a.view_mut((n, 0), (n, n)).copy_from(&(-&inv * k));
    a.view_mut((n, n), (n, n)).copy_from(&(-&inv * c));
    let mut modes: Vec<DriveCableMode> = a
        .complex_eigenvalues()
        .iter()
        .filter(|l| l.im > 0.0 || (l.im == 0.0 && l.norm() > 0.0))
        .map(|l| DriveCableMode {
            frequency_hz: l.norm() / std::f64::consts::TAU,
            damping_ratio: -l.re / l.norm(),
        })
        .collect();
    modes.sort_by(|a, b| b.frequency_hz.total_cmp(&a.frequency_hz));
    // the m fastest (an over-damped mode shows as two real roots: keep the fastest m)
    modes.truncate(m);
    modes.reverse();
    Ok(modes)
}

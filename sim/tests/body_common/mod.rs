//! Shared fixtures of the rigid-body tests: the body test robots of `assets/robots/`, a
//! world of one at rest with its drives locked, and the closed-form stiffness matrix of its
//! elastic cables.
#![allow(dead_code)]

use nalgebra::{Matrix2, Matrix3, Vector2, Vector3};
use std::path::Path;
use taut_robot::body::{cross, rotation};
use taut_robot::model::perp;
use taut_robot::Robot;
use taut_sim::prelude::*;

/// The body test robot `assets/robots/{name}.toml`.
pub fn load(name: &str) -> Robot {
    let path = format!("{}/../assets/robots/{name}.toml", env!("CARGO_MANIFEST_DIR"));
    Robot::load(Path::new(&path)).unwrap_or_else(|e| panic!("{path}: {e}"))
}

/// The three body test robots with a pose inside each one's static workspace.
pub fn robots() -> Vec<(&'static str, Robot, Vector3<f64>)> {
    vec![
        (
            "kntu_planar_4cable_horizontal",
            load("kntu_planar_4cable_horizontal"),
            Vector3::new(0.1, -0.05, 0.2),
        ),
        (
            "kntu_planar_4cable_vertical",
            load("kntu_planar_4cable_vertical"),
            Vector3::new(0.1, -0.05, 0.2),
        ),
        (
            "suspended_3cable_body",
            load("suspended_3cable_body"),
            Vector3::new(0.01, -0.2, 0.02),
        ),
    ]
}

/// Physics settings with step `dt_s` (one control tick per step) and the cable damping scaled
/// by `damping`.
pub fn config(dt_s: f64, damping: f64) -> RunConfig {
    RunConfig::with_sim(SimConfig {
        dt_s,
        control_rate_hz: 1.0 / dt_s,
        cable_damping_scale: damping,
        ..SimConfig::default()
    })
    .unwrap()
}

/// A world of `robot` at rest in static equilibrium at `q0`, drives locked.
pub fn locked_world(robot: &Robot, q0: Vector3<f64>, cfg: &RunConfig) -> World {
    let mut w = World::new(robot, cfg, true).unwrap();
    w.start_pose_at_rest(q0).unwrap();
    w.set_drives_locked(true);
    w
}

/// The pose of the world's body.
pub fn pose(w: &World) -> Vector3<f64> {
    let s = w.state();
    Vector3::new(s.x_m.x, s.x_m.y, s.body.unwrap().phi_rad)
}

/// The stiffness matrix `K = -d(Q + g)/dq` at `q0` of a body on elastic cables with fixed free
/// lengths, carrying the static tensions `t` (N), each of stiffness `k_i = E A / l_free,i` (N/m).
///
/// With `v_i = a_i - x - r_i`, `r_i = R(phi) b_i`, `l_i = |v_i|`, `u_i = v_i / l_i`,
/// `P_i = I - u_i u_i^T`, the cable force `Q = sum T_i w_i`, `w_i = (u_i, r_i x u_i)`,
/// `T_i = T0_i + k_i (l_i - l_i0)`, so `dT_i/dq = -k_i w_i^T` (`dl_i/dq = -w_i^T`), and
///
/// * `du_i/dx = -P_i / l_i`, `du_i/dphi = -P_i perp(r_i) / l_i` (`dr_i/dphi = perp(r_i)`);
/// * `d(r_i x u_i)/dx = -perp(r_i)^T P_i / l_i` (`r x v = perp(r) . v`);
/// * `d(r_i x u_i)/dphi = perp(r_i) x u_i + r_i x du_i/dphi = -r_i . u_i - perp(r_i)^T P_i perp(r_i) / l_i`;
/// * gravity `g = (M g, c x M g)`, `c = R(phi) c_b`: `dg_phi/dphi = perp(c) x M g = -M c . g`.
///
/// Hence `K = sum_i k_i w_i w_i^T + sum_i T_i / l_i [[P_i, P_i perp(r_i)], [perp(r_i)^T P_i,
/// l_i r_i . u_i + perp(r_i)^T P_i perp(r_i)]] + M c . g e_phi e_phi^T`.
pub fn stiffness(robot: &Robot, q0: Vector3<f64>, t: &[f64], k: &[f64]) -> Matrix3<f64> {
    let body = robot.body().unwrap();
    let mut kk = Matrix3::zeros();
    for i in 0..body.cable_count() {
        let r = rotation(q0.z) * body.attachment(i);
        let v = body.exit(i) - q0.xy() - r;
        let l = v.norm();
        let u = v / l;
        let w = Vector3::new(u.x, u.y, cross(r, u));
        kk += k[i] * w * w.transpose();
        let p = Matrix2::identity() - u * u.transpose();
        let pr = p * perp(r);
        let g = Matrix3::new(
            p[(0, 0)],
            p[(0, 1)],
            pr.x,
            p[(1, 0)],
            p[(1, 1)],
            pr.y,
            pr.x,
            pr.y,
            l * r.dot(&u) + perp(r).dot(&pr),
        );
        kk += t[i] / l * g;
    }
    let c = body.com_offset(q0.z);
    kk[(2, 2)] += body.mass_kg() * c.dot(&body.gravity());
    kk
}

/// The static tensions the world's cables carry now and their stiffnesses `E A / l_free`.
pub fn tensions_and_stiffness(w: &World) -> (Vec<f64>, Vec<f64>) {
    let cables = w.cables().unwrap();
    let s = w.state();
    let t = s.cables.iter().map(|c| c.tension_n).collect();
    let k = cables
        .iter()
        .zip(&s.cables)
        .map(|(c, r)| c.axial_rigidity_n / r.free_length_m)
        .collect();
    (t, k)
}

/// `Vector2` from a pose's position.
pub fn xy(q: Vector3<f64>) -> Vector2<f64> {
    q.xy()
}

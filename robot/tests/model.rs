//! The robot model checked by independent routes: finite differences of the kinematics, the
//! power balance of the whole arm + payload system (cable power = d/dt of kinetic + potential
//! energy, with the energy computed from the centres of gravity, not from the model's matrices),
//! virtual work for static tensions, and the mass matrix as the Hessian of the kinetic energy.

use proptest::prelude::*;
use std::path::Path;
use taut_robot::prelude::*;

fn robot() -> Robot {
    Robot::load(Path::new(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../assets/robots/padova_2cable.toml"
    )))
    .unwrap()
}

fn u(a: f64) -> Vector2<f64> {
    Vector2::new(a.cos(), a.sin())
}

/// Kinetic energy of arm + payload from the velocities of the centres of gravity.
fn kinetic_energy(r: &Robot, q: Vector2<f64>, qd: Vector2<f64>) -> f64 {
    let a = r.params.arm.as_ref().expect("a robot with an arm");
    let v_e = a.link1_length_m * qd.x * perp(u(q.x));
    let v_g2 = v_e + a.link2_cog_m * qd.y * perp(u(q.y));
    let v_p = v_e + a.link2_length_m * qd.y * perp(u(q.y));
    0.5 * a.link1_inertia_o_kgm2 * qd.x * qd.x
        + 0.5 * a.elbow_encoder_mass_kg * v_e.norm_squared()
        + 0.5 * a.link2_mass_kg * v_g2.norm_squared()
        + 0.5 * a.link2_inertia_g_kgm2 * qd.y * qd.y
        + 0.5 * r.params.payload.mass_kg * v_p.norm_squared()
}

/// Potential energy of arm + payload from the heights of the centres of gravity.
fn potential_energy(r: &Robot, q: Vector2<f64>) -> f64 {
    let a = r.params.arm.as_ref().expect("a robot with an arm");
    let o = r.arm().expect("a robot with an arm").base_joint();
    let g1 = o + a.link1_cog_m * u(q.x);
    let e = o + a.link1_length_m * u(q.x);
    let g2 = e + a.link2_cog_m * u(q.y);
    let p = e + a.link2_length_m * u(q.y);
    -r.params.gravity_mps2.0[1]
        * (a.link1_mass_kg * g1.y
            + a.elbow_encoder_mass_kg * e.y
            + a.link2_mass_kg * g2.y
            + r.params.payload.mass_kg * p.y)
}

/// A smooth test trajectory inside the workspace: x, xd, xdd (closed form).
fn lissajous(t: f64) -> (Vector2<f64>, Vector2<f64>, Vector2<f64>) {
    let (ax, ay, wx, wy) = (0.15, 0.12, 3.1, 4.7);
    let c = Vector2::new(0.02, -0.25);
    let x = c + Vector2::new(ax * (wx * t).sin(), ay * (wy * t + 0.4).cos());
    let xd = Vector2::new(ax * wx * (wx * t).cos(), -ay * wy * (wy * t + 0.4).sin());
    let xdd = Vector2::new(
        -ax * wx * wx * (wx * t).sin(),
        -ay * wy * wy * (wy * t + 0.4).cos(),
    );
    (x, xd, xdd)
}

#[test]
fn jacobian_matches_finite_differences_of_fk() {
    let r = robot();
    for &(a, b) in &[(-1.9, -1.2), (-2.3, -0.4), (-1.2, -2.0)] {
        let q = Vector2::new(a, b);
        let j = r.arm().expect("a robot with an arm").jacobian(q);
        let h = 1e-6;
        for k in 0..2 {
            let mut dq = Vector2::zeros();
            dq[k] = h;
            let fd = (r.arm().expect("a robot with an arm").fk(q + dq)
                - r.arm().expect("a robot with an arm").fk(q - dq))
                / (2.0 * h);
            assert!(
                (fd - j.column(k)).norm() < 1e-8,
                "column {k}: fd {fd} vs {}",
                j.column(k)
            );
        }
    }
}

#[test]
fn jd_qd_matches_finite_differences_of_the_jacobian() {
    let r = robot();
    let q = Vector2::new(-1.9, -1.1);
    let qd = Vector2::new(0.7, -1.3);
    let h = 1e-6;
    let jd = (r.arm().expect("a robot with an arm").jacobian(q + qd * h)
        - r.arm().expect("a robot with an arm").jacobian(q - qd * h))
        / (2.0 * h);
    assert!((jd * qd - r.arm().expect("a robot with an arm").jd_qd(q, qd)).norm() < 1e-7);
}

#[test]
fn mass_matrix_is_the_hessian_of_the_kinetic_energy() {
    // T = 1/2 qd^T M qd for the arm alone (payload mass removed): M = d2T/dqd2.
    let r = robot().with_payload_mass(1e-300);
    let q = Vector2::new(-1.7, -0.9);
    let m = r.arm().expect("a robot with an arm").mass_matrix(q);
    let h = 1e-3;
    for i in 0..2 {
        for j in 0..2 {
            let e = |a: f64, b: f64| {
                let mut v = Vector2::zeros();
                v[i] += a;
                v[j] += b;
                kinetic_energy(&r, q, v)
            };
            let fd = (e(h, h) - e(h, -h) - e(-h, h) + e(-h, -h)) / (4.0 * h * h);
            // the payload would add M z1 z2 terms; with M ~ 0 only the arm remains
            assert!((fd - m[(i, j)]).abs() < 1e-9, "M[{i}{j}] = {} vs {fd}", m[(i, j)]);
        }
    }
}

#[test]
fn velocity_and_gravity_torques_follow_from_the_lagrangian() {
    // For the arm alone (payload mass ~ 0): d/dt(dT/dqd) - dT/dq + dV/dq = M qdd + n + g. With
    // qdd = 0 along q(t) = q + qd t the left side, by finite differences of the energies computed
    // from the centres of gravity, must equal n(q, qd) + g(q).
    let r = robot().with_payload_mass(1e-300);
    let h = 1e-5;
    for &(a, b, ad, bd) in &[
        (-1.7, -0.9, 0.8, -1.4),
        (-2.2, -0.4, -1.1, 2.0),
        (-1.2, -2.1, 0.3, 0.9),
    ] {
        let (q, qd) = (Vector2::new(a, b), Vector2::new(ad, bd));
        let e = |i: usize| {
            let mut v = Vector2::zeros();
            v[i] = 1.0;
            v
        };
        let dt_dqd = |q: Vector2<f64>, i: usize| {
            (kinetic_energy(&r, q, qd + h * e(i)) - kinetic_energy(&r, q, qd - h * e(i))) / (2.0 * h)
        };
        let lhs = Vector2::from_fn(|i, _| {
            let ddt = (dt_dqd(q + qd * h, i) - dt_dqd(q - qd * h, i)) / (2.0 * h);
            let dtdq =
                (kinetic_energy(&r, q + h * e(i), qd) - kinetic_energy(&r, q - h * e(i), qd)) / (2.0 * h);
            let dvdq = (potential_energy(&r, q + h * e(i)) - potential_energy(&r, q - h * e(i))) / (2.0 * h);
            ddt - dtdq + dvdq
        });
        let rhs = r.arm().expect("a robot with an arm").velocity_torques(q, qd)
            + r.arm().expect("a robot with an arm").gravity_torques(q);
        assert!(
            (lhs - rhs).norm() < 1e-5 * (1.0 + rhs.norm()),
            "at q {q}, qd {qd}: {lhs} vs {rhs}"
        );
    }
}

#[test]
fn static_tensions_satisfy_virtual_work() {
    // At rest the cable forces balance gravity: S d = grad V(x), V the potential energy of
    // arm + payload as a function of the payload position.
    let r = robot();
    for &(x, y) in &[(0.0, -0.554), (0.3, 0.046), (0.1, -0.1), (-0.1, -0.3)] {
        let p = Vector2::new(x, y);
        let d = r.static_tensions(p).unwrap();
        let s = r.cables(p).structure_matrix();
        let h = 1e-6;
        let v = |p: Vector2<f64>| potential_energy(&r, r.arm().expect("a robot with an arm").ik(p).unwrap());
        let grad = Vector2::new(
            (v(p + Vector2::new(h, 0.0)) - v(p - Vector2::new(h, 0.0))) / (2.0 * h),
            (v(p + Vector2::new(0.0, h)) - v(p - Vector2::new(0.0, h))) / (2.0 * h),
        );
        assert!(
            (&s * &d - grad).norm() < 1e-6 * grad.norm(),
            "at {p}: S d = {} vs grad V = {grad}",
            &s * &d
        );
    }
}

#[test]
fn cable_power_equals_rate_of_energy_along_a_random_smooth_trajectory() {
    let r = robot();
    let energy = |t: f64| {
        let (x, xd, _) = lissajous(t);
        let q = r.arm().expect("a robot with an arm").ik(x).unwrap();
        let qd = r
            .arm()
            .expect("a robot with an arm")
            .jacobian(q)
            .try_inverse()
            .unwrap()
            * xd;
        kinetic_energy(&r, q, qd) + potential_energy(&r, q)
    };
    let mut worst: f64 = 0.0;
    let mut peak: f64 = 0.0;
    for k in 0..400 {
        let t = k as f64 * 0.005;
        let (x, xd, xdd) = lissajous(t);
        let tau = r.tensions(x, xd, xdd).unwrap();
        let power = (r.cables(x).structure_matrix() * tau).dot(&xd);
        let h = 1e-4;
        let de_dt = (energy(t + h) - energy(t - h)) / (2.0 * h);
        worst = worst.max((power - de_dt).abs());
        peak = peak.max(power.abs());
    }
    assert!(
        peak > 1.0,
        "the test trajectory must do real work, peak power {peak} W"
    );
    assert!(
        worst < 1e-5 * peak,
        "power balance off by {worst} W (peak {peak} W)"
    );
}

#[test]
fn path_coefficients_reproduce_eq4() {
    // eq. 6's form `tau = p at + (q / gamma - c) v^2 + d` (the path coefficients of a circle of
    // radius gamma through x with tangent t: x' = t, x'' = n / gamma) against eq. 4.
    let r = robot();
    let x = Vector2::new(0.05, -0.2);
    let terms = r.dynamics(x).unwrap();
    let a = 0.7f64;
    let t = Vector2::new(a.cos(), a.sin());
    let n = perp(t);
    let (v, at, gamma) = (0.8, -2.5, 0.15);
    let k = terms.path_coefficients(t, n / gamma);
    let tau6 = &k.a * at + &k.b * (v * v) + &k.d;
    let tau4 = terms.tensions(v * t, at * t + v * v / gamma * n);
    assert!((&tau6 - &tau4).norm() < 1e-9 * tau4.norm());
}

#[test]
fn paper_geometry_start_and_end_points_are_in_the_sew() {
    let r = robot();
    for &(x, y) in &[(0.0, -0.554), (0.3, 0.046), (0.2, -0.1)] {
        let d = r.static_tensions(Vector2::new(x, y)).unwrap();
        assert!(d[0] > 0.0 && d[1] > 0.0, "static tensions at ({x}, {y}): {d}");
    }
}

#[test]
fn elbow_lies_on_the_minus_x_side_for_the_positive_branch() {
    let r = robot();
    let q = r
        .arm()
        .expect("a robot with an arm")
        .ik(Vector2::new(0.0, -0.4))
        .unwrap();
    assert!(r.arm().expect("a robot with an arm").elbow(q).x < 0.0);
    assert!(q.y - q.x > 0.0);
}

#[test]
fn unreachable_and_singular_points_are_reported() {
    let r = robot();
    assert!(matches!(
        r.dynamics(Vector2::new(0.0, -0.8)),
        Err(RobotError::Unreachable { .. })
    ));
    assert!(matches!(
        r.dynamics(Vector2::new(0.0, 0.554 - 1.244)),
        Err(RobotError::Singular { .. })
    ));
}

proptest! {
    #[test]
    fn ik_then_fk_returns_the_point(rad in 0.05f64..1.2, ang in -3.1f64..0.0) {
        let r = robot();
        let p = r.arm().expect("a robot with an arm").base_joint() + rad * u(ang);
        let q = r.arm().expect("a robot with an arm").ik(p).unwrap();
        prop_assert!((r.arm().expect("a robot with an arm").fk(q) - p).norm() < 1e-12);
        prop_assert!(q.y - q.x >= 0.0);
    }

    #[test]
    fn eq4_balances_forces_on_the_payload(x in -0.3f64..0.3, y in -0.5f64..0.2,
                                          vx in -1.0f64..1.0, vy in -1.0f64..1.0,
                                          ax in -5.0f64..5.0, ay in -5.0f64..5.0) {
        // Newton on the payload with the arm's force from its own equations of motion:
        // S tau + f_S + p_E = M xdd, f_S = -J^-T (M_arm qdd + n + g).
        let r = robot();
        let p = Vector2::new(x, y);
        let (xd, xdd) = (Vector2::new(vx, vy), Vector2::new(ax, ay));
        let tau = r.tensions(p, xd, xdd).unwrap();
        let q = r.arm().expect("a robot with an arm").ik(p).unwrap();
        let j = r.arm().expect("a robot with an arm").jacobian(q);
        let ji = j.try_inverse().unwrap();
        let qd = ji * xd;
        let qdd = ji * (xdd - r.arm().expect("a robot with an arm").jd_qd(q, qd));
        let f_s = -ji.transpose() * (r.arm().expect("a robot with an arm").mass_matrix(q) * qdd + r.arm().expect("a robot with an arm").velocity_torques(q, qd) + r.arm().expect("a robot with an arm").gravity_torques(q));
        let m = r.params.payload.mass_kg;
        let resid = r.cables(p).structure_matrix() * &tau + f_s + Vector2::new(0.0, -m * 9.81) - m * xdd;
        prop_assert!(resid.norm() < 1e-9 * (1.0 + tau.norm()));
    }
}

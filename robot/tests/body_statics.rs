//! Statics and dynamics of a rigid-body payload by independent routes: the structure matrix against
//! finite differences of the cable lengths (virtual work), the tensions of a hanging 3-cable
//! platform against a hand-derived solution, and the equations of motion against Newton-Euler
//! about the centre of mass and against the kinetic energy.

mod common_body;

use common_body::{load, path, Rng, BODY_ROBOTS};
use nalgebra::{Vector2, Vector3};
use taut_robot::body::{cross, rotation};
use taut_robot::Robot;

/// A pose within `r` m of the origin (plus `y0`) and `|phi| <= 0.4` rad.
fn pose(rng: &mut Rng, r: f64, y0: f64) -> Vector3<f64> {
    Vector3::new(
        rng.uniform(-r, r),
        y0 + rng.uniform(-r, r),
        rng.uniform(-0.4, 0.4),
    )
}

fn home(name: &str) -> (f64, f64) {
    // (reach, centre y) of each test robot's workspace
    if name.starts_with("suspended") {
        (0.1, -0.2)
    } else {
        (0.5, 0.0)
    }
}

#[test]
fn structure_matrix_is_minus_the_derivative_of_the_cable_lengths() {
    let mut rng = Rng(3);
    for name in BODY_ROBOTS {
        let r = load(name);
        let b = r.body().unwrap();
        let (reach, y0) = home(name);
        for _ in 0..50 {
            let q = pose(&mut rng, reach, y0);
            let w = b.structure_matrix(q);
            let h = 1e-6;
            for k in 0..3 {
                let mut e = Vector3::zeros();
                e[k] = h;
                let (lp, lm) = (b.lengths(q + e), b.lengths(q - e));
                for i in 0..b.cable_count() {
                    let d = (lp[i] - lm[i]) / (2.0 * h);
                    assert!(
                        (d + w[(k, i)]).abs() < 1e-8,
                        "{name} q {q:?} row {k} cable {i}: {d} vs {}",
                        w[(k, i)]
                    );
                }
            }
        }
    }
}

/// `sum_i T_i dl_i/dq_k = M g . dp_c/dq_k` (the work of the tensions on a virtual displacement
/// against the work of gravity), both sides by central differences of the geometry alone.
fn assert_virtual_work(r: &Robot, q: Vector3<f64>, t: &[f64], what: &str) {
    let b = r.body().unwrap();
    let g = r.gravity();
    let m = r.params.payload.mass_kg;
    let com = |q: Vector3<f64>| q.xy() + rotation(q.z) * Vector2::from(b.params.com_body_m);
    let h = 1e-6;
    for k in 0..3 {
        let mut e = Vector3::zeros();
        e[k] = h;
        let (lp, lm) = (b.lengths(q + e), b.lengths(q - e));
        let cables: f64 = (0..t.len()).map(|i| t[i] * (lp[i] - lm[i]) / (2.0 * h)).sum();
        let gravity = m * g.dot(&((com(q + e) - com(q - e)) / (2.0 * h)));
        assert!(
            (cables - gravity).abs() < 1e-6,
            "{what} q {q:?} dof {k}: {cables} vs {gravity}"
        );
    }
}

#[test]
fn static_tensions_do_the_work_of_gravity() {
    let mut rng = Rng(5);
    for name in BODY_ROBOTS {
        let r = load(name);
        let b = r.body().unwrap();
        let (reach, y0) = home(name);
        let mut solved = 0;
        for _ in 0..100 {
            let q = pose(&mut rng, reach, y0);
            let Ok(t) = b.static_tensions(q) else { continue };
            solved += 1;
            assert_virtual_work(&r, q, t.as_slice(), name);
        }
        assert!(
            solved >= 20,
            "{name}: only {solved} of 100 poses statically feasible"
        );
    }
}

#[test]
fn any_gravity_vector_in_the_plane() {
    let text = std::fs::read_to_string(path("kntu_planar_4cable_vertical")).unwrap();
    for g in ["[0.0, 0.0]", "[3.0, -4.0]", "[-2.0, 1.0]"] {
        let t = text.replacen("gravity_mps2 = 9.81", &format!("gravity_mps2 = {g}"), 1);
        let r = Robot::from_toml_str(&t, "g.toml").unwrap();
        let b = r.body().unwrap();
        for q in [Vector3::new(0.0, 0.0, 0.0), Vector3::new(0.2, -0.1, 0.2)] {
            let tensions = b.static_tensions(q).unwrap();
            let lim = r.params.limits;
            assert!(tensions
                .iter()
                .all(|&v| v >= lim.min_n() - 1e-9 && v <= lim.max_n() + 1e-9));
            assert_virtual_work(&r, q, tensions.as_slice(), g);
        }
    }
}

#[test]
fn hanging_three_cable_platform_matches_the_hand_solution() {
    // World-frame geometry at the pose (x, y, phi) = (0.1, -0.2, 0.3): cables 1 and 2 leave
    // attachments r_1 = (-d, 0), r_2 = (d, 0) (from the body origin, world axes) in the directions
    // (-s, c) and (s, c), 30 degrees either side of vertical; cable 3 leaves r_3 = (e, 0) straight
    // up; the centre of mass is at (c_x, c_y) from the origin; gravity (0, -g).
    // Force balance along X: s (T_2 - T_1) = 0, so T_1 = T_2.
    // Moment about the origin (r x u: -d c, d c, e; gravity's c x (0, -M g) = -M g c_x):
    //   d c (T_2 - T_1) + e T_3 - M g c_x = 0, so T_3 = M g c_x / e.
    // Along Y: c (T_1 + T_2) + T_3 = M g, so T_1 = T_2 = (M g - T_3) / (2 c). (c_y does not enter.)
    let (d, e, mass, g) = (0.25, 0.1, 3.0, 9.81);
    let (cx, cy) = (0.04, 0.03);
    let (s, c) = (30f64.to_radians().sin(), 30f64.to_radians().cos());
    let q = Vector3::new(0.1, -0.2, 0.3);
    let back = rotation(-q.z);
    let world = [
        (Vector2::new(-d, 0.0), Vector2::new(-s, c)),
        (Vector2::new(d, 0.0), Vector2::new(s, c)),
        (Vector2::new(e, 0.0), Vector2::new(0.0, 1.0)),
    ];
    let text = std::fs::read_to_string(path("suspended_3cable_body")).unwrap();
    let mut t = text.replacen("mass_kg = 2.0", &format!("mass_kg = {mass}"), 1);
    let com_b = back * Vector2::new(cx, cy);
    t = t.replacen(
        "com_body_m = [0.05, 0.0]",
        &format!("com_body_m = [{:e}, {:e}]", com_b.x, com_b.y),
        1,
    );
    for (i, (exit, att)) in [
        ("[-0.6, 0.6]", "[-0.2, 0.0]"),
        ("[0.1, 0.6]", "[0.1, 0.05]"),
        ("[0.6, 0.6]", "[0.2, 0.0]"),
    ]
    .iter()
    .enumerate()
    {
        let (r_i, u_i) = world[i];
        let b_i = back * r_i;
        let a_i = q.xy() + r_i + 0.7 * u_i;
        t = t.replacen(
            &format!("exit_point_m = {exit}"),
            &format!("exit_point_m = [{:e}, {:e}]", a_i.x, a_i.y),
            1,
        );
        t = t.replacen(
            &format!("attachment_body_m = {att}"),
            &format!("attachment_body_m = [{:e}, {:e}]", b_i.x, b_i.y),
            1,
        );
    }
    let r = Robot::from_toml_str(&t, "hand.toml").unwrap();
    let tensions = r.body().unwrap().static_tensions(q).unwrap();
    let t3 = mass * g * cx / e;
    let t12 = (mass * g - t3) / (2.0 * c);
    for (i, want) in [t12, t12, t3].iter().enumerate() {
        assert!(
            (tensions[i] - want).abs() < 1e-9 * want.abs().max(1.0),
            "cable {i}: {} vs {want}",
            tensions[i]
        );
    }
}

#[test]
fn suspended_library_platform_carries_its_weight_as_derived_in_its_file() {
    // home pose (0, -0.2, 0): T_2 = M g / 2 by the moment about the meeting point of cables 1 and
    // 3; then X balance T_1 = T_3 and Y balance 2 T_1 cos(theta) = M g / 2, with cable 1 along
    // (-0.4, 0.8): cos(theta) = 0.8 / sqrt(0.8).
    let r = load("suspended_3cable_body");
    let t = r
        .body()
        .unwrap()
        .static_tensions(Vector3::new(0.0, -0.2, 0.0))
        .unwrap();
    let mg = 2.0 * 9.81;
    let cos = 0.8 / 0.8f64.sqrt();
    for (i, want) in [mg / (4.0 * cos), mg / 2.0, mg / (4.0 * cos)].iter().enumerate() {
        assert!((t[i] - want).abs() < 1e-9 * want, "cable {i}: {} vs {want}", t[i]);
    }
}

#[test]
fn equations_of_motion_match_newton_euler_about_the_centre_of_mass_and_the_kinetic_energy() {
    let mut rng = Rng(17);
    for name in BODY_ROBOTS {
        let r = load(name);
        let b = r.body().unwrap();
        let (mass, inertia) = (r.params.payload.mass_kg, b.params.inertia_kgm2);
        let g = r.gravity();
        let (reach, y0) = home(name);
        for _ in 0..50 {
            let q = pose(&mut rng, reach, y0);
            let qd = Vector3::new(
                rng.uniform(-1.0, 1.0),
                rng.uniform(-1.0, 1.0),
                rng.uniform(-3.0, 3.0),
            );
            let qdd = Vector3::new(
                rng.uniform(-5.0, 5.0),
                rng.uniform(-5.0, 5.0),
                rng.uniform(-20.0, 20.0),
            );
            let w = b.required_wrench(q, qd, qdd);
            // Newton-Euler: the cables' force accelerates the centre of mass, their moment about it
            // the rotation; c = R c_b, a_c = xdd + phidd perp(c) - phid^2 c
            let c = rotation(q.z) * Vector2::from(b.params.com_body_m);
            let perp_c = Vector2::new(-c.y, c.x);
            let a_c = qdd.xy() + qdd.z * perp_c - qd.z * qd.z * c;
            let force = mass * (a_c - g);
            let moment_about_com = inertia * qdd.z;
            // a wrench (f, tau_origin) has the moment tau_origin - c x f about the centre of mass
            let f = w.xy();
            assert!(
                (f - force).norm() < 1e-9 * force.norm().max(1.0),
                "{name}: {f:?} vs {force:?}"
            );
            let tau_com = w.z - cross(c, f);
            assert!(
                (tau_com - moment_about_com).abs() < 1e-9 * moment_about_com.abs().max(1.0),
                "{name}: {tau_com} vs {moment_about_com}"
            );
            // kinetic energy: qd^T M qd / 2 = M |v_c|^2 / 2 + I_G phid^2 / 2
            let v_c = qd.xy() + qd.z * perp_c;
            let energy = 0.5 * mass * v_c.norm_squared() + 0.5 * inertia * qd.z * qd.z;
            let quad = 0.5 * qd.dot(&(b.mass_matrix(q.z) * qd));
            assert!((energy - quad).abs() < 1e-12 * energy.max(1.0));
        }
    }
}

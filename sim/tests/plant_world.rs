//! The plant's non-ideal parts at the world level, for every robot file, each against an
//! independent route: a drive held by stiction stays exactly still, a slipping drive loses exactly
//! its friction work, and the guide pulley's free length follows the closed-form tangent geometry.

mod common;

use std::f64::consts::{FRAC_PI_2, PI, TAU};
use taut_sim::prelude::*;
use taut_sim::tension::{required_wrench, static_tensions};

/// Points inside every robot's static equilibrium workspace (and the arm's reach).
fn points(robot: &Robot) -> Vec<Vector2<f64>> {
    let p: &[[f64; 2]] = if robot.arm().is_some() {
        &[
            [0.0, -0.554],
            [0.15, -0.2],
            [-0.2, -0.45],
            [0.25, -0.05],
            [-0.1, 0.1],
        ]
    } else {
        &[[0.0, -0.3], [0.15, -0.2], [-0.2, -0.1], [0.25, 0.05], [-0.1, 0.1]]
    };
    p.iter().map(|&x| Vector2::from(x)).collect()
}

/// Does the robot file's plant wrap guide pulleys?
fn guided(robot: &Robot) -> bool {
    robot.params.cables.iter().any(|c| c.guide_pulley_radius_m > 0.0)
}

#[test]
fn the_start_is_in_static_equilibrium_on_the_guides() {
    // the payload's static wrench, from the robot model (gravity on the payload and the arm's
    // links), against the forces the world's cables exert along the guides' tangents
    let mut seen = 0;
    for (name, nominal) in common::robots() {
        for rho in [0.0, 0.015, 0.03] {
            let robot = common::with(&nominal, &[("cables[*].guide_pulley_radius_m", rho)]);
            let mut world = World::new(&robot, &RunConfig::default(), true).unwrap();
            for x0 in points(&robot) {
                world.start_at_rest(x0).unwrap();
                let w = required_wrench(&robot, x0, Vector2::zeros(), Vector2::zeros()).unwrap();
                let f: Vector2<f64> = world.state().cables.iter().map(|c| c.tension_n * c.unit).sum();
                let residual = (f - w).norm();
                assert!(residual < 1e-9, "{name}, rho {rho} m, at {x0:?}: {residual:e} N");
                assert!(world.state().cables.iter().all(|c| !c.slack), "{name}");
            }
            seen += guided(&robot) as usize;
        }
    }
    assert!(seen >= 2 * common::robots().len());
}

#[test]
fn a_drive_below_breakaway_stays_still_in_the_world() {
    for (name, nominal) in common::robots() {
        // stiction 0.05 N m, Coulomb 0.03 N m on every drive; the motors hold the static torque
        // r T plus an imbalance of 0.045 N m (> Coulomb, < breakaway) on drive 1 and -0.045 on
        // drive 2
        let robot = common::with(
            &nominal,
            &[
                ("cables[*].drive_stiction_nm", 0.05),
                ("cables[*].drive_coulomb_friction_nm", 0.03),
            ],
        );
        let m = robot.cable_count();
        let cfg = RunConfig::default();
        let mut world = World::new(&robot, &cfg, true).unwrap();
        let hold = world.start_at_rest(points(&robot)[1]).unwrap();
        let x0 = world.state().x_m;
        let mut worst = 0.0f64;
        let mut u = hold.clone();
        for k in 0..5000 {
            // the imbalance flips sign every 1000 steps
            let sign = if (k / 1000) % 2 == 0 { 1.0 } else { -1.0 };
            u[0] = hold[0] + 0.045 * sign;
            u[1] = hold[1] - 0.045 * sign;
            world.step(&u);
            let s = world.state();
            assert!(s.pulley_angle_rad.iter().all(|&b| b == 0.0), "{name} step {k}");
            assert!(s.pulley_rate_radps.iter().all(|&w| w == 0.0), "{name} step {k}");
            // the friction carries the imbalance (the cable stays at its static tension to ~1e-9 N)
            let f = world.last_friction_nm();
            worst = worst
                .max((f[0] - 0.045 * sign).abs())
                .max((f[1] + 0.045 * sign).abs());
            for (i, fi) in f.iter().enumerate().skip(2) {
                assert!(fi.abs() < 1e-6, "{name}: drive {i} friction {fi}");
            }
        }
        assert!(worst < 1e-6, "{name}: friction torque vs imbalance: {worst} N m");
        assert!((world.state().x_m - x0).norm() < 1e-9, "{name}");
        // above breakaway (0.06 N m) the same drive moves
        let mut u = hold.clone();
        u[0] += 0.06;
        for _ in 0..10 {
            world.step(&u);
        }
        assert!(world.state().pulley_angle_rad[0] > 0.0, "{name}");
        // and without friction a tenth of the breakaway turns it
        let frictionless = common::with(
            &nominal,
            &[
                ("cables[*].drive_stiction_nm", 0.0),
                ("cables[*].drive_coulomb_friction_nm", 0.0),
            ],
        );
        let mut w = World::new(&frictionless, &cfg, true).unwrap();
        let mut u = w.start_at_rest(points(&robot)[1]).unwrap();
        u[0] += 0.005;
        for _ in 0..100 {
            w.step(&u);
        }
        assert!(
            w.state().pulley_angle_rad[0] > 0.0,
            "{name}: frictionless drive held"
        );
        println!("{name}: held by stiction, friction = imbalance to {worst:.2e} N m ({m} drives)");
    }
}

#[test]
fn slip_energy_equals_friction_work_in_the_world() {
    for (name, nominal) in common::robots() {
        // no cables: the pulleys spin down from +-40, -25 rad/s under friction alone
        let robot = common::with(
            &nominal,
            &[
                ("cables[*].drive_stiction_nm", 0.05),
                ("cables[*].drive_coulomb_friction_nm", 0.03),
                ("cables[*].pulley_damping_nms", 2e-3),
            ],
        );
        let m = robot.cable_count();
        let mut world = World::new(&robot, &RunConfig::default(), false).unwrap();
        let w0: Vec<f64> = (0..m)
            .map(|i| [40.0, -25.0][i % 2] * (1.0 + 0.1 * i as f64))
            .collect();
        world.set_pulleys(&vec![0.0; m], &w0);
        let mut work = vec![0.0; m];
        let dt = world.dt_s();
        let mut w = w0.clone();
        for _ in 0..30_000 {
            world.step(&vec![0.0; m]);
            let f = world.last_friction_nm().to_vec();
            let w1 = world.state().pulley_rate_radps.clone();
            for i in 0..m {
                // trapezoidal angle increment (friction.rs: exact energy balance of the step)
                work[i] += f[i] * dt * (w[i] + w1[i]) / 2.0;
            }
            w = w1;
        }
        assert!(
            w.iter().all(|&v| v == 0.0),
            "{name}: every drive came to rest and sticks"
        );
        for i in 0..m {
            let j = robot.params.cables[i].pulley_inertia_kgm2;
            let ke0 = 0.5 * j * w0[i] * w0[i];
            assert!(
                (ke0 - work[i]).abs() < 1e-9 * ke0,
                "{name} drive {i}: KE {ke0} J vs friction work {} J",
                work[i]
            );
        }
    }
}

/// The closed-form free length around a guide of radius `rho` centred at `c`, the cable arriving
/// along the angle `arrival` and turning counter-clockwise (`ccw`) or clockwise: with `q = P - C`,
/// straight part `s = sqrt(|q|^2 - rho^2)`, the leaving direction is at
/// `angle(q) + sgn atan2(rho, s)` and the wrap is the turn from the arrival direction to it.
fn closed_form(c: Vector2<f64>, rho: f64, arrival: f64, ccw: bool, p: Vector2<f64>) -> (f64, f64) {
    let q = p - c;
    let s = (q.norm_squared() - rho * rho).sqrt();
    let sgn = if ccw { 1.0 } else { -1.0 };
    let leave = q.y.atan2(q.x) + sgn * rho.atan2(s);
    let wrap = (sgn * (leave - arrival)).rem_euclid(TAU);
    (rho * wrap + s, wrap)
}

/// How a cable arrives on the guide at the exit `c`, as the robot files do: straight down from a
/// drive above an exit in the upper half (`guide_arrival_deg = -90`), horizontally from the
/// outside at an exit in the lower half; and the sense in which it then turns towards the base
/// centroid (the origin): counter-clockwise iff `d x (O - C) > 0`, `d` the arrival direction.
fn arrival(c: Vector2<f64>) -> (f64, bool) {
    if c.y > 0.0 {
        (-FRAC_PI_2, c.x < 0.0)
    } else if c.x >= 0.0 {
        // d = (-1, 0): d x (-C) = c.y
        (PI, c.y > 0.0)
    } else {
        // d = (1, 0): d x (-C) = -c.y
        (0.0, c.y < 0.0)
    }
}

#[test]
fn guide_free_length_matches_the_tangent_geometry() {
    let rho = 0.015;
    for (name, nominal) in common::robots() {
        let mut robot = common::with(&nominal, &[("cables[*].guide_pulley_radius_m", rho)]);
        for c in &mut robot.params.cables {
            c.guide_arrival_deg = arrival(Vector2::from(c.exit_point_m)).0.to_degrees();
        }
        let mut world = World::new(&robot, &RunConfig::default(), true).unwrap();
        for p in points(&robot) {
            world.set_payload(p, Vector2::zeros()).unwrap();
            let s = world.state();
            assert!((s.x_m - p).norm() < 1e-12, "{name}");
            for (i, r) in s.cables.iter().enumerate() {
                let c = Vector2::from(robot.params.cables[i].exit_point_m);
                let (a, ccw) = arrival(c);
                let (length, wrap) = closed_form(c, rho, a, ccw, p);
                assert!(
                    (r.length_m - length).abs() < 1e-12,
                    "{name} cable {i} at {p:?}: {} vs {length}",
                    r.length_m
                );
                assert!((r.wrap_angle_rad - wrap).abs() < 1e-12, "{name} cable {i}");
                // the pull is along the leaving tangent: perpendicular to the radius at T = P + s e
                let t = p + r.unit * (length - rho * wrap);
                assert!(((t - c).norm() - rho).abs() < 1e-12, "{name} cable {i}");
                assert!((t - c).dot(&r.unit).abs() < 1e-12, "{name} cable {i}");
                // longer than the point exit by less than the arc
                let point = (c - p).norm();
                assert!(
                    r.length_m > point && r.length_m < point + rho * wrap,
                    "{name} cable {i}"
                );
            }
        }
    }
}

#[test]
fn guide_stiffness_counts_the_wrapped_arc() {
    for (name, nominal) in common::robots() {
        // start at rest with the guide: the static tension holds, with k = E A / l_free and
        // l_free = (l + l_route) / (1 + T / (E A)), l including the arc
        let robot = common::with(&nominal, &[("cables[*].guide_pulley_radius_m", 0.02)]);
        let mut world = World::new(&robot, &RunConfig::default(), true).unwrap();
        let x0 = points(&robot)[1];
        world.start_at_rest(x0).unwrap();
        let s = world.state();
        let model = static_tensions(&robot, x0).unwrap();
        for (i, r) in s.cables.iter().enumerate() {
            let c = &robot.params.cables[i];
            // the tension the world's cable law gives (balancing the wrench on the tangents, off
            // the point-exit model's)
            let t = r.tension_n;
            assert!(t > 0.0 && model[i] > 0.0, "{name} cable {i}");
            let free = (r.length_m + c.route_length_m) / (1.0 + t / c.axial_rigidity_n());
            assert!((r.free_length_m - free).abs() < 1e-12, "{name} cable {i}");
            assert!(
                (c.axial_rigidity_n() / free * r.stretch_m - t).abs() < 1e-9 * t,
                "{name} cable {i}"
            );
            assert!(r.wrap_angle_rad > 0.1, "{name} cable {i}");
        }
    }
}

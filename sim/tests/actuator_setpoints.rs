//! The actuator-space setpoints (`Controller::actuator_setpoints`, `taut plan --actuators`)
//! checked three ways: at rest against statics solved by hand (2x2 by Cramer's rule) and Hooke's
//! law; along a quintic line against lengths from the geometry and tensions from eq. 4 of the
//! robot crate, differenced here; and against the closed loop, whose controller commands what the
//! setpoints say up to its small feedback.

mod common;

use nalgebra::Vector2;
use taut_sim::prelude::*;

/// `E pi d^2 / 4` of cable `i`, N.
fn axial_rigidity(robot: &Robot, i: usize) -> f64 {
    let c = &robot.params.cables[i];
    c.youngs_modulus_pa * std::f64::consts::PI * c.diameter_m * c.diameter_m / 4.0
}

/// The free length of cable `i` that stretches to reach `x` at tension `t`, from Hooke's law
/// `l + l_route = l_free (1 + t / EA)`.
fn free_length(robot: &Robot, i: usize, x: Vector2<f64>, t: f64) -> f64 {
    let c = &robot.params.cables[i];
    let a = Vector2::new(c.exit_point_m[0], c.exit_point_m[1]);
    ((a - x).norm() + c.route_length_m) / (1.0 + t / axial_rigidity(robot, i))
}

fn settings() -> RunConfig {
    RunTables::default().validate().unwrap()
}

/// The 2-cable point payload held still: one tick, tensions from `T1 u1 + T2 u2 = -m g` by
/// Cramer's rule, torques `r T`, free lengths by Hooke's law, the pulleys at zero.
#[test]
fn at_rest_the_setpoints_are_the_hand_solved_statics() {
    let robot = common::load("point_mass_2cable");
    for x in [
        Vector2::new(0.0, -0.2),
        Vector2::new(0.12, -0.05),
        Vector2::new(-0.2, -0.3),
    ] {
        let hold = Hold { x_m: x };
        let mut c = Controller::new(&robot, &settings(), x).unwrap();
        let s = c.actuator_setpoints(&hold, 1000.0).unwrap();
        assert_eq!((s.ticks(), s.cables), (1, 2));
        let exit = |i: usize| {
            let e = robot.params.cables[i].exit_point_m;
            Vector2::new(e[0], e[1])
        };
        let (u1, u2) = ((exit(0) - x).normalize(), (exit(1) - x).normalize());
        let w = -robot.params.payload.mass_kg * robot.gravity();
        let det = u1.x * u2.y - u2.x * u1.y;
        let t = [(w.x * u2.y - u2.x * w.y) / det, (u1.x * w.y - w.x * u1.y) / det];
        for (i, &t_i) in t.iter().enumerate() {
            let r = robot.params.cables[i].pulley_radius_m;
            assert!(
                (s.tension_n[i] - t_i).abs() < 1e-9 * t_i,
                "{x:?} cable {i}: {} vs {}",
                s.tension_n[i],
                t_i
            );
            assert!((s.motor_torque_nm[i] - r * t_i).abs() < 1e-9 * r * t_i);
            let l = free_length(&robot, i, x, t_i);
            assert!(
                (s.free_length_m[i] - l).abs() < 1e-12,
                "{} vs {l}",
                s.free_length_m[i]
            );
            assert!(s.pulley_angle_rad[i].abs() < 1e-9 && s.pulley_speed_radps[i].abs() < 1e-9);
        }
    }
}

/// Every nominal robot whose tensions are unique, along its quintic line: the free lengths from
/// the geometry and eq. 4 (`Robot::tensions`), the pulley angle `(l0 - l_free) / r`, its mean
/// speed over the hold interval and its second difference, and the torque from the pulley
/// equation, all recomputed here.
#[test]
fn along_a_line_the_setpoints_follow_the_geometry_and_eq4() {
    for (name, robot) in common::nominal_robots() {
        if robot.is_redundant() {
            continue;
        }
        let line = common::line_for(&robot);
        let rate = 500.0;
        let mut c = Controller::new(&robot, &settings(), line.a).unwrap();
        let s = c.actuator_setpoints(&line, rate).unwrap();
        let m = robot.cable_count();
        assert_eq!(s.ticks(), 501, "{name}");
        let tension = |t: f64| -> Vec<f64> {
            let p = line.reference_at(t);
            robot
                .tensions(p.x_m, p.xd_mps, p.xdd_mps2)
                .unwrap()
                .iter()
                .copied()
                .collect()
        };
        let beta = |t: f64, i: usize| -> f64 {
            let r = robot.params.cables[i].pulley_radius_m;
            let l0 = free_length(&robot, i, line.a, tension(0.0)[i]);
            (l0 - free_length(&robot, i, line.reference_at(t).x_m, tension(t)[i])) / r
        };
        let h = 1.0 / rate;
        let mut worst = [0.0f64; 4];
        for k in (0..s.ticks()).step_by(7) {
            let t = k as f64 * h;
            for i in 0..m {
                let cable = &robot.params.cables[i];
                let j = k * m + i;
                let speed = (beta(t + h, i) - beta(t, i)) / h;
                let accel = (beta(t + h, i) - 2.0 * beta(t + h / 2.0, i) + beta(t, i)) / (h * h / 4.0);
                let torque = cable.pulley_radius_m * tension(t + h / 2.0)[i]
                    + cable.pulley_inertia_kgm2 * accel
                    + cable.pulley_damping_nms * speed;
                let got = [
                    s.pulley_angle_rad[j],
                    s.pulley_speed_radps[j],
                    s.pulley_accel_radps2[j],
                    s.motor_torque_nm[j],
                ];
                let want = [beta(t, i), speed, accel, torque];
                for q in 0..4 {
                    worst[q] = worst[q].max((got[q] - want[q]).abs() / want[q].abs().max(1e-3));
                }
            }
        }
        println!("{name}: relative differences (angle, speed, acceleration, torque) {worst:?}");
        // the acceleration's second difference over T/2 amplifies the last bits of the angle by
        // 4 / T^2: 1e-6 relative leaves room for that and nothing else
        assert!(worst.iter().all(|w| *w < 1e-6), "{name}: {worst:?}");
    }
}

/// Every nominal robot on its quintic line in the closed loop (ideal plant, default gains): the
/// controller's motor torques and the pulley angles of the simulated machine agree with the
/// setpoints, the difference being the feedback on a tracking error of tens of micrometres.
#[test]
fn the_closed_loop_commands_what_the_setpoints_say() {
    for (name, robot) in common::nominal_robots() {
        let line = common::line_for(&robot);
        let mut tables = RunTables::default();
        if robot.params.cables.iter().any(|c| c.damping_ns_per_m < 50.0) {
            tables.controller.observer_bandwidth_rad_per_s = 50.0;
        }
        tables.sim.settle_s = 0.0;
        let cfg = tables.validate().unwrap();
        let mut rec = MemoryRecorder::new();
        let res = simulate(&robot, &line, &cfg, &mut rec).expect("run");
        let mut c = Controller::new(&robot, &cfg, line.a).unwrap();
        let s = c.actuator_setpoints(&line, cfg.sim().control_rate_hz).unwrap();
        let m = robot.cable_count();
        let u_max = s.motor_torque_nm.iter().fold(0.0f64, |a, u| a.max(u.abs()));
        let (mut du, mut dl) = (0.0f64, 0.0f64);
        let mut compared = 0;
        for (k, sample) in rec.samples.iter().enumerate().take(s.ticks()) {
            assert!((sample.time_s - s.time_s[k]).abs() < 1e-9, "{name}: tick {k}");
            for i in 0..m {
                let r = robot.params.cables[i].pulley_radius_m;
                du = du.max((sample.motor_torque_nm[i] - s.motor_torque_nm[k * m + i]).abs());
                dl = dl.max(r * (sample.pulley_angle_rad[i] - s.pulley_angle_rad[k * m + i]).abs());
            }
            compared += 1;
        }
        println!(
            "{name}: {compared} ticks, torque max |u_loop - u_set| {du:.3e} N m of {u_max:.3} N m, \
             cable wound |r (beta - beta_set)| max {dl:.3e} m (tracking error max {:.3e} m)",
            res.tracking_error_max_m
        );
        assert!(compared + 1 >= s.ticks(), "{name}: {compared} of {}", s.ticks());
        assert!(du < 0.05 * u_max, "{name}: torques differ by {du} N m of {u_max}");
        assert!(
            dl < 2e-4,
            "{name}: the pulleys wound {dl} m away from the setpoints"
        );
    }
}

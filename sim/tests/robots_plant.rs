//! The plant may differ from the controller's model, on every robot file: a heavier payload
//! leaves the closed-form offset at rest (which integral action removes); the actuation delay
//! shifts a step response by exactly N ticks and delay compensation restores the undelayed
//! tracking; the current loop is the exact first-order lag at the ticks; the friction
//! feed-forward recovers the tracking on a plant with drive friction; and every plant effect at
//! once runs, each of them visible in what the run reports.

mod common;

use nalgebra::Vector2;
use taut_sim::prelude::*;

fn hold_point(robot: &Robot) -> Vector2<f64> {
    if robot.arm().is_some() {
        Vector2::new(0.1, -0.3)
    } else {
        Vector2::new(0.0, -0.2)
    }
}

/// A payload 10 % heavier in the plant than in the model, held still. With the pulley-angle loop
/// off (`pulley_kp_nm_per_rad = 0`: at rest the drive loop then delivers `u = r T_c` exactly, so
/// the world's tensions are the commanded ones) the force balance `W T_c = w_0,plant` with
/// `W T_c = M_x a + w_0,model` needs the commanded acceleration `a = -dm M_x^-1 g` (`M_x = M I`
/// without an arm, `M I - I_S` with one: the model's inertia at the point), which the P-loop makes
/// from the offset. The controller's observer, driven by that constant `a` while the payload
/// stands still, is biased at rest (fixed point of the alpha-beta recursion of `crate::observer`
/// with `p = exp(-w T)`): `x^ - x = c_x a`, `xd^ = c_v a`, `c_x = p^2 T^2 / (1 - p)^2`,
/// `c_v = T ((1 + p) / (1 - p) - 1/2)`, so `a = K_P (e - c_x a) - K_D c_v a` and
/// `e = a (1 + K_P c_x + K_D c_v) / K_P`. Integral action leaves < 1 % of it (`ki_per_s3 = 2000`
/// without the pulley-angle loop, 8000 with the default one).
#[test]
fn a_heavier_payload_leaves_the_closed_form_offset_that_integral_action_removes() {
    for (name, nominal) in common::nominal_robots() {
        let hold = Hold {
            x_m: hold_point(&nominal),
        };
        let plant = nominal
            .with_scalar("payload.mass_kg", 1.1 * nominal.params.payload.mass_kg, "plant")
            .unwrap();
        let run = |kpb: f64, ki: f64| {
            let mut t = common::computed_torque();
            t.sim.settle_s = 3.0;
            t.sensors.quantise = Quantise::Off;
            t.controller.pulley_kp_nm_per_rad = kpb;
            t.controller.ki_per_s3 = ki;
            let cfg = t.validate().unwrap();
            let mut rec = MemoryRecorder::new();
            simulate_plant(&plant, &nominal, &hold, &cfg, &mut rec).unwrap();
            let s = rec.samples.last().unwrap().clone();
            (s.planned_x_m - s.true_x_m, cfg)
        };
        let (e, cfg) = run(0.0, 0.0);
        let c = cfg.controller();
        let period = 1.0 / cfg.sim().control_rate_hz;
        let p = (-c.observer_bandwidth_rad_per_s * period).exp();
        let c_x = p * p * period * period / ((1.0 - p) * (1.0 - p));
        let c_v = period * ((1.0 + p) / (1.0 - p) - 0.5);
        let dm = plant.params.payload.mass_kg - nominal.params.payload.mass_kg;
        let inertia = nominal.dynamics(hold.x_m).unwrap().inertia;
        let a = -dm * inertia.try_inverse().unwrap() * nominal.gravity();
        let closed = a * (1.0 + c.kp_per_s2 * c_x + c.kd_per_s * c_v) / c.kp_per_s2;
        println!(
            "{name}: offset {:.4?} mm, closed form {:.4?} mm",
            e * 1e3,
            closed * 1e3
        );
        if nominal.gravity() == Vector2::zeros() {
            // a horizontal robot: the payload's mass has no weight to leave an offset
            assert!(e.norm() < 1e-9, "{name}: {e:?} m");
            continue;
        }
        assert!(
            (e - closed).norm() < 0.01 * closed.norm(),
            "{name}: {e:?} vs {closed:?} m"
        );
        // (with the pulley-angle loop off, 8000 s^-3 rings on the arm's robot: +-0.4 mm after 3 s)
        let (with_ki, _) = run(0.0, 2000.0);
        assert!(
            with_ki.norm() < 0.01 * e.norm(),
            "{name}: {with_ki:?} with integral action"
        );
        // the default drive loop (pulley-angle stiffness on): smaller, but an offset all the same
        let (e5, _) = run(5.0, 0.0);
        let (e5_ki, _) = run(5.0, 8000.0);
        println!(
            "{name}, default pulley loop: {:.4} mm without, {:.2e} m with integral action",
            e5.norm() * 1e3,
            e5_ki.norm()
        );
        assert!(e5.norm() > 1e-4, "{name}");
        assert!(e5_ki.norm() < 0.01 * e5.norm(), "{name}");
    }
}

/// The actuation delay of N ticks shifts the world's response to a reference step by exactly N
/// ticks (the first tick at which a pulley has left its rest angle, and the angle there: the
/// same state under the same command, N ticks later); until the first command arrives the
/// static holding torques act.
#[test]
fn the_delay_shifts_the_step_response_by_exactly_n_ticks() {
    for (name, r) in common::nominal_robots() {
        let m = r.cable_count();
        let step = common::Step {
            x0: hold_point(&r),
            jump: Vector2::new(1e-3, 0.0),
            at_s: 0.02,
        };
        let run = |n: usize| {
            let mut t = common::computed_torque();
            t.sim.actuation_delay_ticks = n;
            t.sim.settle_s = 0.0;
            let mut rec = MemoryRecorder::new();
            simulate(&r, &step, &t.validate().unwrap(), &mut rec).unwrap();
            rec.samples
        };
        let base = run(0);
        let beta0 = base[0].pulley_angle_rad.clone();
        let moved = |s: &[TickSample]| {
            s.iter()
                .position(|x| (0..m).any(|i| (x.pulley_angle_rad[i] - beta0[i]).abs() > 1e-7))
                .unwrap()
        };
        let k0 = moved(&base);
        assert!(
            k0 >= 20,
            "{name}: nothing moves before the step at tick 20 ({k0})"
        );
        for n in [1usize, 3, 7] {
            let delayed = run(n);
            assert_eq!(moved(&delayed), k0 + n, "{name}, delay {n}");
            for i in 0..m {
                let (a, b) = (base[k0].pulley_angle_rad[i], delayed[k0 + n].pulley_angle_rad[i]);
                assert!(
                    (a - b).abs() < 1e-12 * a.abs().max(1e-3),
                    "{name}, delay {n}: {a} vs {b}"
                );
            }
            for k in 1..n {
                assert_eq!(delayed[k].motor_torque_nm, delayed[0].motor_torque_nm, "{name}");
            }
            assert_eq!(
                delayed[n].motor_torque_nm, base[0].motor_torque_nm,
                "{name}, delay {n}"
            );
            // without a current-loop lag the drive delivers the (delayed) command of the tick before
            for k in 25..40 {
                assert_eq!(
                    delayed[k].motor_torque_nm,
                    delayed[k + 1].drive_torque_nm,
                    "{name}"
                );
            }
        }
    }
}

/// The current loop `tau yd = u - y` with the command held over the tick: at the ticks the drive
/// torque is the continuous step response, `y(t_k+1) = u_k + (y(t_k) - u_k) exp(-T / tau)`.
#[test]
fn the_current_loop_is_the_first_order_lag_at_the_ticks() {
    let tau = 2e-3;
    for (name, r) in common::nominal_robots() {
        let mut t = common::computed_torque();
        t.sim.settle_s = 0.3;
        t.sim.torque_time_constant_s = tau;
        let cfg = t.validate().unwrap();
        let mut rec = MemoryRecorder::new();
        let res = simulate(&r, &common::line_for(&r), &cfg, &mut rec).unwrap();
        let decay = (-1.0 / (cfg.sim().control_rate_hz * tau)).exp();
        let mut worst = 0.0f64;
        for w in rec.samples.windows(2) {
            for i in 0..r.cable_count() {
                let u = w[0].motor_torque_nm[i];
                let expect = u + (w[0].drive_torque_nm[i] - u) * decay;
                worst = worst.max((w[1].drive_torque_nm[i] - expect).abs());
            }
        }
        println!(
            "{name}: lag {tau} s: worst |y - closed form| {worst:.2e} N m; error max {:.3e} m",
            res.tracking_error_max_m
        );
        assert!(worst < 1e-12, "{name}: {worst}");
        assert!(res.slack_events.is_empty(), "{name}");
    }
}

/// A delay of 3 ticks (3 ms) raises the tracking error of the quintic line several times (ideal
/// encoders, so that quantisation does not hide it); compensating it
/// (`delay_compensation_s = 3 ms`) brings the maximum and rms errors back within 10 % of the
/// undelayed ones. The reference of the check is the undelayed loop itself.
#[test]
fn delay_compensation_restores_the_undelayed_tracking() {
    for (name, r) in common::nominal_robots() {
        let run = |n: usize, lead_s: f64| {
            let mut t = common::computed_torque();
            t.sim.settle_s = 0.3;
            t.sensors.quantise = Quantise::Off;
            t.sim.actuation_delay_ticks = n;
            t.controller.delay_compensation_s = lead_s;
            let mut rec = MemoryRecorder::new();
            let res = simulate(&r, &common::line_for(&r), &t.validate().unwrap(), &mut rec).unwrap();
            (res, rec)
        };
        let ((base, rb), (delayed, _), (comp, rc)) = (run(0, 0.0), run(3, 0.0), run(3, 3e-3));
        println!(
            "{name}: max / rms error {:.3e} / {:.3e} m undelayed, {:.3e} / {:.3e} m delayed, {:.3e} / {:.3e} m compensated",
            base.tracking_error_max_m,
            base.tracking_error_rms_m,
            delayed.tracking_error_max_m,
            delayed.tracking_error_rms_m,
            comp.tracking_error_max_m,
            comp.tracking_error_rms_m
        );
        assert!(
            delayed.tracking_error_max_m > 3.0 * base.tracking_error_max_m,
            "{name}"
        );
        assert!(
            comp.tracking_error_max_m < 1.1 * base.tracking_error_max_m,
            "{name}"
        );
        assert!(
            comp.tracking_error_rms_m < 1.1 * base.tracking_error_rms_m,
            "{name}"
        );
        // the output still compares with the reference at t_k, not t_k + L
        assert_eq!(rc.samples[400].planned_x_m, rb.samples[400].planned_x_m, "{name}");
    }
}

/// On a plant whose drives have 0.03 N m Coulomb friction (0.045 N m breakaway) the controller's
/// model does not know, the tracking error of the quintic line grows; feeding the nominal Coulomb
/// level forward brings it down again. The friction torque reported stays within the breakaway
/// level.
#[test]
fn friction_feed_forward_recovers_tracking_on_a_plant_with_drive_friction() {
    for (name, nominal) in common::nominal_robots() {
        let plant = common::with(
            &nominal,
            &[
                ("cables[*].drive_stiction_nm", 0.045),
                ("cables[*].drive_coulomb_friction_nm", 0.03),
            ],
        );
        let run = |plant: &Robot, fc: f64| {
            let mut t = common::computed_torque();
            t.sim.settle_s = 0.3;
            t.controller.friction_compensation_nm = fc;
            let mut rec = MemoryRecorder::new();
            let res = simulate_plant(
                plant,
                &nominal,
                &common::line_for(&nominal),
                &t.validate().unwrap(),
                &mut rec,
            )
            .unwrap();
            (res, rec)
        };
        let ((ideal, _), (off, _), (on, rec)) = (run(&nominal, 0.0), run(&plant, 0.0), run(&plant, 0.03));
        println!(
            "{name}: error max {:.4e} m frictionless, {:.4e} m with friction, {:.4e} m with feed-forward",
            ideal.tracking_error_max_m, off.tracking_error_max_m, on.tracking_error_max_m
        );
        assert!(off.tracking_error_max_m > ideal.tracking_error_max_m, "{name}");
        assert!(on.tracking_error_max_m < off.tracking_error_max_m, "{name}");
        let fr = rec
            .samples
            .iter()
            .flat_map(|s| s.friction_torque_nm.iter())
            .fold(0.0f64, |a, f| a.max(f.abs()));
        assert!(fr <= 0.045 + 1e-3 && fr > 0.02, "{name}: {fr}");
    }
}

/// Every non-ideal effect at once, on every cable of every robot: stick-slip drive friction,
/// 15 mm guide pulleys with 0.98 efficiency, a payload 5 % off, a cable exit 1 mm off, cable
/// damping 10 N s/m, a 1-tick actuation delay, a 0.5 ms current loop, edge-counting encoders with
/// noise. The controller's model knows the guides (a calibrated geometry) and nothing else; it
/// feeds friction forward, integrates, compensates the delay. The run stays bounded and taut, and
/// each effect shows in what it reports.
#[test]
fn every_plant_effect_runs_on_every_robot() {
    for (name, nominal) in common::nominal_robots() {
        let guides = [("cables[*].guide_pulley_radius_m", 0.015)];
        let model = common::with(&nominal, &guides);
        let mut plant = common::with(
            &model,
            &[
                ("cables[*].drive_stiction_nm", 0.045),
                ("cables[*].drive_coulomb_friction_nm", 0.03),
                ("cables[*].guide_pulley_efficiency", 0.98),
                ("cables[*].damping_ns_per_m", 10.0),
                ("payload.mass_kg", 1.05 * nominal.params.payload.mass_kg),
            ],
        );
        plant.params.cables[0].exit_point_m[0] += 1e-3;
        let mut t = common::computed_torque();
        t.sim.settle_s = 0.3;
        t.sim.actuation_delay_ticks = 1;
        t.sim.torque_time_constant_s = 5e-4;
        t.sensors.quantise = Quantise::Edges;
        t.sensors.motor_noise_counts = 0.3;
        if nominal.arm().is_some() {
            t.sensors.link_noise_counts = 0.3;
        }
        t.controller.observer_bandwidth_rad_per_s = 30.0;
        t.controller.friction_compensation_nm = 0.03;
        t.controller.ki_per_s3 = 100.0;
        t.controller.delay_compensation_s = 1e-3;
        let mut rec = MemoryRecorder::new();
        let res = simulate_plant(
            &plant,
            &model,
            &common::line_for(&nominal),
            &t.validate().unwrap(),
            &mut rec,
        )
        .unwrap();
        println!(
            "{name}, every effect: error max {:.3e} m, final {:.3e} m, tensions [{:.2?}, {:.2?}] N, {} slack events",
            res.tracking_error_max_m,
            res.final_error_m,
            res.tension_min_n,
            res.tension_max_n,
            res.slack_events.len()
        );
        assert!(res.slack_events.is_empty(), "{name}: {:?}", res.slack_events);
        assert!(
            res.tracking_error_max_m < 2e-3,
            "{name}: {} m",
            res.tracking_error_max_m
        );
        let m = nominal.cable_count();
        let any =
            |f: &dyn Fn(&TickSample, usize) -> bool| (0..m).all(|i| rec.samples.iter().any(|s| f(s, i)));
        assert!(
            any(&|s, i| s.wrap_angle_rad[i] > 0.01),
            "{name}: every cable wraps its guide"
        );
        assert!(
            any(&|s, i| s.friction_torque_nm[i].abs() > 0.02),
            "{name}: every drive has dry friction"
        );
        assert!(
            any(&|s, i| (s.drive_torque_nm[i] - s.motor_torque_nm[i]).abs() > 1e-4),
            "{name}: lag"
        );
    }
}

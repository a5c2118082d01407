//! The plant in the closed loop: nothing set reproduces today's numbers bit for bit,
//! the actuation delay shifts the world's response by exactly N ticks, a payload the controller
//! does not know leaves a tracking error (which integral action removes at rest).

mod common;

use taut_sim::prelude::*;

/// Every new robot-file key at its documented default, set explicitly.
const ROBOT_DEFAULTS: &[(&str, f64)] = &[
    ("cables[*].drive_coulomb_friction_nm", 0.0),
    ("cables[*].drive_stiction_nm", 0.0),
    ("cables[*].guide_pulley_radius_m", 0.0),
    ("cables[*].guide_arrival_deg", -90.0),
    ("cables[*].guide_pulley_efficiency", 1.0),
];

#[test]
fn nothing_set_reproduces_todays_t1_bit_for_bit() {
    let nominal = common::robot();
    let plant = ROBOT_DEFAULTS
        .iter()
        .fold(nominal.clone(), |r, &(k, v)| r.with_scalar(k, v, k).unwrap());
    let mut t = common::computed_torque();
    t.sim.actuation_delay_ticks = 0;
    t.sim.torque_time_constant_s = 0.0;
    t.sensors.quantise = Quantise::Round;
    t.controller.friction_compensation_nm = 0.0;
    t.controller.ki_per_s3 = 0.0;
    let cfg = t.validate().unwrap();
    let plan = common::t1(&nominal);
    let r = simulate_plant(&plant, &nominal, &plan, &cfg, &mut NullRecorder).unwrap();
    // the numbers of the code before the plant keys existed (`taut run
    // scenarios/paper_t1_line.toml --json`), pinned to the last bit
    assert_eq!(r.tracking_error_max_m, 3.529637090277241e-05);
    assert_eq!(r.tracking_error_rms_m, 1.8715696439526277e-05);
    assert_eq!(r.encoder_tracking_error_max_m, 0.00024434643427129443);
    assert_eq!(r.tension_min_n, [17.970498659336535, 1.2214340019546743]);
    assert_eq!(r.tension_max_n, [32.88086354432285, 24.282599624956738]);
    assert_eq!(r.torque_max_nm, [1.3018401057304851, 1.0043518383863619]);
    assert_eq!(r.steps, 14540);
}

#[test]
fn the_delay_shifts_the_step_response_by_exactly_n_ticks() {
    let robot = common::robot();
    let step = common::Step {
        x0: Vector2::new(0.0, -0.35),
        jump: Vector2::new(1e-3, 0.0),
        at_s: 0.02,
    };
    let run = |n: usize| {
        let mut t = common::computed_torque();
        t.sim.actuation_delay_ticks = n;
        t.sim.settle_s = 0.0;
        let mut rec = MemoryRecorder::new();
        simulate(&robot, &step, &t.validate().unwrap(), &mut rec).unwrap();
        rec.samples
    };
    let base = run(0);
    let beta0 = base[0].pulley_angle_rad.clone();
    // the first tick at which a pulley has left its rest angle (the world's response)
    let moved = |s: &[TickSample]| {
        s.iter()
            .position(|x| (0..2).any(|i| (x.pulley_angle_rad[i] - beta0[i]).abs() > 1e-7))
            .unwrap()
    };
    let k0 = moved(&base);
    assert!(
        k0 >= 20,
        "nothing moves before the step at tick 20 (moved at {k0})"
    );
    for n in [1usize, 3, 7] {
        let delayed = run(n);
        assert_eq!(moved(&delayed), k0 + n, "delay {n}");
        // its first tick is the same, N ticks later (same state, same command; after that the
        // delayed feedback makes the responses differ)
        for i in 0..2 {
            let (a, b) = (base[k0].pulley_angle_rad[i], delayed[k0 + n].pulley_angle_rad[i]);
            assert!((a - b).abs() < 1e-12 * a.abs().max(1e-3), "delay {n}: {a} vs {b}");
        }
        // without a current-loop lag the drive delivers the (delayed) command of the tick before
        for k in 25..40 {
            assert_eq!(delayed[k].motor_torque_nm, delayed[k + 1].drive_torque_nm);
        }
    }
}

#[test]
fn an_unknown_payload_leaves_a_tracking_error_the_integral_removes() {
    let nominal = common::robot();
    let m = nominal.params.payload.mass_kg;
    let plant = nominal
        .with_scalar("payload.mass_kg", 1.1 * m, "plant.payload_mass_kg")
        .unwrap();
    let plan = common::t1(&nominal);
    let cfg = RunConfig::default();
    let r = simulate_plant(&plant, &nominal, &plan, &cfg, &mut NullRecorder).unwrap();
    // the controller's model still holds the nominal payload
    let controller = Controller::new(&nominal, &cfg, plan.start_m()).unwrap();
    assert_eq!(controller.model().params.payload.mass_kg, 1.977);
    assert_eq!(nominal.params.payload.mass_kg, 1.977);
    println!(
        "T1, plant payload +10 %: error max {:.3} mm",
        r.tracking_error_max_m * 1e3
    );
    assert!(r.tracking_error_max_m >= 1e-4, "{} m", r.tracking_error_max_m);
    // at rest, the offset of the heavier payload (ideal encoders, so that quantisation does not
    // hide it): K_P e balances the unmodelled weight without integral action, nothing is left with it
    let hold = Hold {
        x_m: Vector2::new(0.1, -0.3),
    };
    let offset = |ki: f64| {
        let mut t = common::computed_torque();
        t.sim.settle_s = 3.0;
        t.controller.ki_per_s3 = ki;
        t.sensors.quantise = Quantise::Off;
        let r = simulate_plant(&plant, &nominal, &hold, &t.validate().unwrap(), &mut NullRecorder).unwrap();
        r.final_error_m
    };
    let (without, with) = (offset(0.0), offset(8000.0));
    println!("hold, payload +10 %: final error {without:.3e} m without, {with:.3e} m with integral action");
    assert!(without > 1e-4, "{without}");
    assert!(with < 0.01 * without, "{with} vs {without}");
}

#[test]
fn friction_feed_forward_recovers_tracking_on_a_plant_with_drive_friction() {
    // the plant's drives have 0.03 N m Coulomb (0.045 N m breakaway); the controller knows only
    // the nominal Coulomb value it is told to feed forward
    let nominal = common::robot();
    let plant = [
        ("cables[*].drive_stiction_nm", 0.045),
        ("cables[*].drive_coulomb_friction_nm", 0.03),
    ]
    .iter()
    .fold(nominal.clone(), |r, &(k, v)| r.with_scalar(k, v, k).unwrap());
    let plan = common::t1(&nominal);
    let run = |fc: f64| {
        let mut t = common::computed_torque();
        t.controller.friction_compensation_nm = fc;
        simulate_plant(&plant, &nominal, &plan, &t.validate().unwrap(), &mut NullRecorder).unwrap()
    };
    let ideal = simulate(&nominal, &plan, &RunConfig::default(), &mut NullRecorder).unwrap();
    let (off, on) = (run(0.0), run(0.03));
    println!(
        "T1 with drive friction: error max {:.4} mm without, {:.4} mm with friction feed-forward \
         ({:.4} mm frictionless); cable 2 min {:.3} / {:.3} N",
        off.tracking_error_max_m * 1e3,
        on.tracking_error_max_m * 1e3,
        ideal.tracking_error_max_m * 1e3,
        off.tension_min_n[1],
        on.tension_min_n[1]
    );
    assert!(off.tracking_error_max_m > ideal.tracking_error_max_m);
    assert!(on.tracking_error_max_m < off.tracking_error_max_m);
}

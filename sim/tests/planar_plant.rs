//! The plant of the planar point-mass robots (issue 14) may differ from the controller's model:
//! with nothing set `simulate_planar` reproduces the numbers of the code before the plant bit for
//! bit; a heavier payload leaves the closed-form offset at rest (which integral action removes);
//! the actuation delay shifts a step response by exactly N ticks and delay compensation restores
//! the undelayed tracking; the current loop is the exact first-order lag at the ticks; stick-slip
//! drive friction holds a drive below the breakaway torque and dissipates `F_c |dtheta|` on a
//! sliding one; the friction feed-forward recovers the tracking on a plant with drive friction.

use nalgebra::Vector2;
use std::path::Path;
use taut_robot::planar::PlanarRobot;
use taut_robot::{Hold, Reference, ReferenceSample};
use taut_sim::planar::{
    check_planar_config, simulate_planar, simulate_planar_plant, PlanarRunResult, PlanarWorld,
};
use taut_sim::{Quantise, RunConfig, RunTables};

fn robot(m: usize) -> PlanarRobot {
    let path = format!(
        "{}/../assets/robots/point_mass_{m}cable.toml",
        env!("CARGO_MANIFEST_DIR")
    );
    PlanarRobot::load(Path::new(&path)).expect("robot file")
}

/// `robot` with every drive's Coulomb friction `fc` and breakaway `fs`, N m.
fn with_friction(r: &PlanarRobot, fc: f64, fs: f64) -> PlanarRobot {
    let mut p = r.clone();
    for c in &mut p.params.cables {
        c.drive_coulomb_friction_nm = fc;
        c.drive_stiction_nm = fs;
    }
    p
}

/// The straight line from `a` to `b` in `duration_s` with the quintic time law
/// `s(tau) = 10 tau^3 - 15 tau^4 + 6 tau^5`, `tau = t / T` (at rest at both ends).
struct QuinticLine {
    a: Vector2<f64>,
    b: Vector2<f64>,
    duration_s: f64,
}

impl Reference for QuinticLine {
    fn duration_s(&self) -> f64 {
        self.duration_s
    }
    fn start_m(&self) -> Vector2<f64> {
        self.a
    }
    fn reference_at(&self, time_s: f64) -> ReferenceSample {
        let big_t = self.duration_s;
        let t = (time_s / big_t).clamp(0.0, 1.0);
        let (s, sd, sdd) = (
            t * t * t * (10.0 - 15.0 * t + 6.0 * t * t),
            30.0 * t * t * (1.0 - t) * (1.0 - t),
            60.0 * t * (1.0 - t) * (1.0 - 2.0 * t),
        );
        let d = self.b - self.a;
        ReferenceSample {
            x_m: self.a + s * d,
            xd_mps: sd / big_t * d,
            xdd_mps2: sdd / (big_t * big_t) * d,
        }
    }
}

fn line() -> QuinticLine {
    QuinticLine {
        a: Vector2::new(-0.15, -0.1),
        b: Vector2::new(0.15, -0.25),
        duration_s: 1.0,
    }
}

/// A step of the reference: at `x0` until `at_s`, then at `x0 + jump` (velocity and acceleration
/// zero): a closed-loop step response.
struct Step {
    x0: Vector2<f64>,
    jump: Vector2<f64>,
    at_s: f64,
}

impl Reference for Step {
    fn duration_s(&self) -> f64 {
        self.at_s + 0.05
    }
    fn start_m(&self) -> Vector2<f64> {
        self.x0
    }
    fn reference_at(&self, time_s: f64) -> ReferenceSample {
        let x_m = if time_s >= self.at_s {
            self.x0 + self.jump
        } else {
            self.x0
        };
        ReferenceSample {
            x_m,
            ..Default::default()
        }
    }
}

/// FNV-1a over the bits of every sample's numbers (time, planned, true and estimated states,
/// true, commanded and planned tensions, applied torques, pulley angles).
fn digest(r: &PlanarRunResult) -> u64 {
    let mut h: u64 = 0xcbf2_9ce4_8422_2325;
    let mut eat = |v: f64| {
        h ^= v.to_bits();
        h = h.wrapping_mul(0x0100_0000_01b3);
    };
    for s in &r.samples {
        for v in [
            s.time_s,
            s.planned_x_m.x,
            s.planned_x_m.y,
            s.true_x_m.x,
            s.true_x_m.y,
            s.true_xd_mps.x,
            s.true_xd_mps.y,
            s.estimated_x_m.x,
            s.estimated_x_m.y,
        ] {
            eat(v);
        }
        for v in s
            .tension_n
            .iter()
            .chain(&s.commanded_tension_n)
            .chain(&s.planned_tension_n)
            .chain(&s.motor_torque_nm)
            .chain(&s.pulley_angle_rad)
        {
            eat(*v);
        }
    }
    h
}

fn ideal_tables() -> RunTables {
    let mut t = RunTables::default();
    t.sim.settle_s = 0.3;
    t
}

fn noisy_tables() -> RunTables {
    let mut t = RunTables::default();
    t.sim.settle_s = 0.2;
    t.sensors.quantise = Quantise::Edges;
    t.sensors.motor_noise_counts = 0.7;
    t.sensors.seed = 7;
    t.controller.tension_floor_n = 2.0;
    t
}

/// The digests and numbers of the code before the plant (commit 06fe2df, `simulate_planar` on
/// the quintic line, measured with this file's `digest` there), pinned to the last bit: nothing
/// set, and every new key set explicitly to its default, reproduce them; and `simulate_planar` is
/// `simulate_planar_plant` with the robot as plant and model.
#[test]
fn nothing_set_reproduces_the_planar_runs_bit_for_bit() {
    let before: [(usize, u64, u64, f64); 3] = [
        (
            2,
            0x98a0_2da0_c989_cc3e,
            0x0a05_ce82_e3f9_9366,
            1.403591553207523e-5,
        ),
        (
            3,
            0x85f2_6f73_efc0_8281,
            0xf809_3bae_439f_ce20,
            1.1509352509937423e-5,
        ),
        (
            4,
            0xc109_d2d3_ee59_4727,
            0x5290_4f57_b06c_65f3,
            8.149472380245986e-6,
        ),
    ];
    let explicit = |mut t: RunTables| {
        t.sim.actuation_delay_ticks = 0;
        t.sim.torque_time_constant_s = 0.0;
        t.controller.ki_per_s3 = 0.0;
        t.controller.friction_compensation_nm = 0.0;
        t.controller.delay_compensation_s = 0.0;
        t.validate().unwrap()
    };
    for (m, ideal, noisy, err_max) in before {
        let r = robot(m);
        let plant = with_friction(&r, 0.0, 0.0);
        let a = simulate_planar(&r, &line(), &ideal_tables().validate().unwrap()).unwrap();
        assert_eq!(digest(&a), ideal, "m = {m}");
        assert_eq!(a.tracking_error_max_m, err_max, "m = {m}");
        assert_eq!(a.steps, 13000);
        let b = simulate_planar_plant(&plant, &r, &line(), &explicit(ideal_tables())).unwrap();
        assert_eq!(digest(&b), ideal, "m = {m}, explicit defaults");
        assert_eq!(a.without_timing(), b.without_timing(), "m = {m}");
        let c = simulate_planar(&r, &line(), &noisy_tables().validate().unwrap()).unwrap();
        assert_eq!(digest(&c), noisy, "m = {m}, edges and noise");
        let d = simulate_planar_plant(&plant, &r, &line(), &explicit(noisy_tables())).unwrap();
        assert_eq!(digest(&d), noisy, "m = {m}, edges and noise, explicit defaults");
        // without delay and lag the drives deliver the command of the tick before
        for k in 1..a.samples.len() {
            assert_eq!(a.samples[k].drive_torque_nm, a.samples[k - 1].motor_torque_nm);
        }
    }
}

/// A payload 10 % heavier in the plant than in the model, held on the vertical of the exits'
/// symmetry axis. With the pulley-angle loop off (`pulley_kp_nm_per_rad = 0`: at rest the drive
/// loop then delivers `u = r T_c` exactly, so the world's tensions are the commanded ones) the
/// force balance `M_model (a - g) + M_plant g = 0` needs the commanded acceleration
/// `a = dm g / M` upwards, which the P-loop makes from the offset: `e = dm g / (M K_P)` for ideal
/// feedback. The controller's observer, driven by that constant `a` while the payload stands still,
/// is biased at rest (fixed point of the alpha-beta recursion of `crate::observer` with
/// `p = exp(-w T)`): `x^ - x = p^2 T^2 a / (1 - p)^2`, `xd^ = T a ((1 + p) / (1 - p) - 1/2)`, so
/// `a = K_P (e - (x^ - x)) - K_D xd^` and `e = (dm g / (M K_P)) (1 + K_P c_x + K_D c_v)` with
/// `c_x = p^2 T^2 / (1 - p)^2`, `c_v = T ((1 + p) / (1 - p) - 1/2)` (1.53 times the ideal P-loop at
/// the default gains). Measured 3.751 / 3.749 / 3.739 mm (m = 2 / 3 / 4) against 3.7513 mm; the
/// ideal P-loop form gives 2.4525 mm. Integral action (`ki_per_s3 = 8000`) leaves < 1 % of it,
/// with the default pulley loop too (0.37 / 0.23 / 0.26 mm without, < 1 um with).
#[test]
fn a_heavier_payload_leaves_the_closed_form_offset_that_integral_action_removes() {
    let hold = Hold {
        x_m: Vector2::new(0.0, -0.2),
    };
    for m in [2, 3, 4] {
        let nominal = robot(m);
        let mut plant = nominal.clone();
        plant.params.payload.mass_kg *= 1.1;
        let run = |kpb: f64, ki: f64| {
            let mut t = RunTables::default();
            t.sim.settle_s = 3.0;
            t.sensors.quantise = Quantise::Off;
            t.controller.pulley_kp_nm_per_rad = kpb;
            t.controller.ki_per_s3 = ki;
            let cfg = t.validate().unwrap();
            let r = simulate_planar_plant(&plant, &nominal, &hold, &cfg).unwrap();
            let s = r.samples.last().unwrap().clone();
            (s.planned_x_m - s.true_x_m, cfg)
        };
        let (e, cfg) = run(0.0, 0.0);
        let c = cfg.controller();
        let period = 1.0 / cfg.sim().control_rate_hz;
        let p = (-c.observer_bandwidth_rad_per_s * period).exp();
        let c_x = p * p * period * period / ((1.0 - p) * (1.0 - p));
        let c_v = period * ((1.0 + p) / (1.0 - p) - 0.5);
        let dm = plant.params.payload.mass_kg - nominal.params.payload.mass_kg;
        let p_loop = dm * nominal.params.gravity_mps2 / (nominal.params.payload.mass_kg * c.kp_per_s2);
        let closed = p_loop * (1.0 + c.kp_per_s2 * c_x + c.kd_per_s * c_v);
        println!(
            "m = {m}: offset {:.4} mm (x {:.1e} m), closed form {:.4} mm (ideal P-loop {:.4} mm)",
            e.y * 1e3,
            e.x,
            closed * 1e3,
            p_loop * 1e3
        );
        // the payload sags below the reference, on the vertical
        assert!(e.x.abs() < 1e-3 * e.y, "m = {m}: {e:?}");
        assert!(
            (e.y - closed).abs() < 0.01 * closed,
            "m = {m}: {} vs {closed} m",
            e.y
        );
        let (with_ki, _) = run(0.0, 8000.0);
        assert!(
            with_ki.norm() < 0.01 * e.y,
            "m = {m}: {with_ki:?} with integral action"
        );
        // the default drive loop (pulley-angle stiffness on): smaller, but an offset all the same
        let (e5, _) = run(5.0, 0.0);
        let (e5_ki, _) = run(5.0, 8000.0);
        println!(
            "m = {m}, default pulley loop: {:.4} mm without, {:.2e} m with integral action",
            e5.norm() * 1e3,
            e5_ki.norm()
        );
        assert!(e5.norm() > 1e-4, "m = {m}");
        assert!(e5_ki.norm() < 0.01 * e5.norm(), "m = {m}");
    }
}

/// The actuation delay of N ticks shifts the world's response to a reference step by exactly N
/// ticks (the first tick at which a pulley has left its rest angle, and the angle there, the
/// same state under the same command, N ticks later), for every robot.
#[test]
fn the_delay_shifts_the_step_response_by_exactly_n_ticks() {
    for m in [2, 3, 4] {
        let r = robot(m);
        let step = Step {
            x0: Vector2::new(0.05, -0.15),
            jump: Vector2::new(1e-3, 0.0),
            at_s: 0.02,
        };
        let run = |n: usize| {
            let mut t = RunTables::default();
            t.sim.actuation_delay_ticks = n;
            t.sim.settle_s = 0.0;
            simulate_planar(&r, &step, &t.validate().unwrap())
                .unwrap()
                .samples
        };
        let base = run(0);
        let beta0 = base[0].pulley_angle_rad.clone();
        let moved = |s: &[taut_sim::planar::PlanarTickSample]| {
            s.iter()
                .position(|x| (0..m).any(|i| (x.pulley_angle_rad[i] - beta0[i]).abs() > 1e-7))
                .unwrap()
        };
        let k0 = moved(&base);
        assert!(
            k0 >= 20,
            "m = {m}: nothing moves before the step at tick 20 ({k0})"
        );
        for n in [1usize, 3, 7] {
            let delayed = run(n);
            assert_eq!(moved(&delayed), k0 + n, "m = {m}, delay {n}");
            for i in 0..m {
                let (a, b) = (base[k0].pulley_angle_rad[i], delayed[k0 + n].pulley_angle_rad[i]);
                assert!(
                    (a - b).abs() < 1e-12 * a.abs().max(1e-3),
                    "m = {m}, delay {n}: {a} vs {b}"
                );
            }
            // the static holding torques act until the first command arrives, and that is the
            // undelayed run's first command
            for k in 1..n {
                assert_eq!(delayed[k].motor_torque_nm, delayed[0].motor_torque_nm);
            }
            assert_eq!(
                delayed[n].motor_torque_nm, base[0].motor_torque_nm,
                "m = {m}, delay {n}"
            );
        }
    }
}

/// The current loop `tau yd = u - y` with the command held over the tick: at the ticks the drive
/// torque is the continuous step response, `y(t_k+1) = u_k + (y(t_k) - u_k) exp(-T / tau)`.
#[test]
fn the_current_loop_is_the_first_order_lag_at_the_ticks() {
    let r = robot(3);
    let tau = 2e-3;
    let mut t = ideal_tables();
    t.sim.torque_time_constant_s = tau;
    let cfg = t.validate().unwrap();
    let res = simulate_planar(&r, &line(), &cfg).unwrap();
    let decay = (-1.0 / (cfg.sim().control_rate_hz * tau)).exp();
    let mut worst = 0.0f64;
    for k in 0..res.samples.len() - 1 {
        let (s, next) = (&res.samples[k], &res.samples[k + 1]);
        for i in 0..3 {
            let u = s.motor_torque_nm[i];
            let expect = u + (s.drive_torque_nm[i] - u) * decay;
            worst = worst.max((next.drive_torque_nm[i] - expect).abs());
        }
    }
    println!(
        "lag {tau} s: worst |y - closed form| {worst:.2e} N m; error max {:.3e} m",
        res.tracking_error_max_m
    );
    assert!(worst < 1e-12, "{worst}");
    assert!(res.slack_events.is_empty());
}

/// A delay of 3 ticks (3 ms) raises the tracking error of the quintic line 5 to 30 times
/// (ideal encoders, so that quantisation does not hide it); compensating it
/// (`delay_compensation_s = 3 ms`) brings the maximum and rms errors back within 10 % of the
/// undelayed ones. Measured max 3.32 / 4.09 / 4.14 um undelayed, 46.9 / 125 / 33.1 um delayed,
/// 3.42 / 4.33 / 4.19 um compensated (m = 2 / 3 / 4).
#[test]
fn delay_compensation_restores_the_undelayed_tracking() {
    for m in [2, 3, 4] {
        let r = robot(m);
        let run = |n: usize, lead_s: f64| {
            let mut t = ideal_tables();
            t.sensors.quantise = Quantise::Off;
            t.sim.actuation_delay_ticks = n;
            t.controller.delay_compensation_s = lead_s;
            simulate_planar(&r, &line(), &t.validate().unwrap()).unwrap()
        };
        let (base, delayed, comp) = (run(0, 0.0), run(3, 0.0), run(3, 3e-3));
        println!(
            "m = {m}: max / rms error {:.3e} / {:.3e} m undelayed, {:.3e} / {:.3e} m delayed, {:.3e} / {:.3e} m compensated",
            base.tracking_error_max_m,
            base.tracking_error_rms_m,
            delayed.tracking_error_max_m,
            delayed.tracking_error_rms_m,
            comp.tracking_error_max_m,
            comp.tracking_error_rms_m
        );
        assert!(
            delayed.tracking_error_max_m > 5.0 * base.tracking_error_max_m,
            "m = {m}"
        );
        assert!(
            comp.tracking_error_max_m < 1.1 * base.tracking_error_max_m,
            "m = {m}"
        );
        assert!(
            comp.tracking_error_rms_m < 1.1 * base.tracking_error_rms_m,
            "m = {m}"
        );
        // the output still compares with the reference at t_k, not t_k + L
        let k = 400;
        assert_eq!(comp.samples[k].planned_x_m, base.samples[k].planned_x_m);
    }
}

/// Stick-slip drive friction: in static equilibrium at the start pose, the motor torque of one
/// drive off its holding torque `r T` by `d` leaves the net torque `d` on that drive (the cable
/// still carries `T` while nothing moves). While `|d| < F_s` the drive holds exactly (its angle
/// stays at 0 to the bit, the payload stays put) for either sign; just above `F_s` it breaks away
/// within a step; without friction even `|d| = 0.1 F_s` turns it.
#[test]
fn a_drive_at_rest_holds_while_the_net_torque_is_below_stiction() {
    let (fc, fs) = (0.03, 0.05);
    for m in [2, 3, 4] {
        let r = with_friction(&robot(m), fc, fs);
        let cfg = RunConfig::default();
        let x0 = Vector2::new(0.05, -0.15);
        let run = |robot: &PlanarRobot, d: f64, steps: usize| {
            let mut w = PlanarWorld::new(robot, &cfg).unwrap();
            let (_, hold) = w.start_at_rest(x0).unwrap();
            let mut u = hold.clone();
            u[0] += d;
            for _ in 0..steps {
                w.step(&u);
            }
            w.state()
        };
        for d in [0.99 * fs, -0.99 * fs, 0.5 * fs, -0.7 * fs] {
            let s = run(&r, d, 2000);
            assert!(
                s.pulley_angle_rad.iter().all(|&b| b == 0.0),
                "m = {m}, d = {d}: {:?}",
                s.pulley_angle_rad
            );
            assert!(s.pulley_rate_radps.iter().all(|&w| w == 0.0));
            assert!((s.x_m - x0).norm() < 1e-12, "m = {m}: {:?}", s.x_m - x0);
        }
        for d in [1.01 * fs, -1.01 * fs] {
            let s = run(&r, d, 1);
            assert!(
                s.pulley_rate_radps[0] * d > 0.0,
                "m = {m}, d = {d}: {:?}",
                s.pulley_rate_radps
            );
        }
        let s = run(&robot(m), 0.1 * fs, 100);
        assert!(s.pulley_angle_rad[0] > 0.0, "m = {m}: frictionless drive held");
    }
}

/// Work balance on a sliding drive: cable 1 paid out by a constant motor torque `u = -0.2 N m`
/// (the other drives held by their stiction) goes slack, after which its drive (viscous damping
/// 0) is a free rotor with only `u` and the
/// Coulomb friction `F_c` on it, and `u dtheta - d(J w^2 / 2) = F_c |dtheta|` over the interval
/// (the angle and speed from the world's state; the friction torque the world reports is not used).
/// With the trapezoidal angle `dtheta = sum dt (w_k + w_k+1) / 2` of the speeds at the steps the
/// balance is exact (to round-off, the energy identity of the implicit friction step); with the
/// world's own (semi-implicit Euler) angle it holds within `(|u| + F_c) dt |w_end - w_start| / 2`,
/// the difference of the two angles being `dt (w_end - w_start) / 2`.
#[test]
fn coulomb_friction_dissipates_f_times_the_angle_on_a_sliding_drive() {
    let (fc, fs, u1) = (0.03, 0.045, -0.2);
    for m in [2, 3, 4] {
        let mut r = with_friction(&robot(m), fc, fs);
        for c in &mut r.params.cables {
            c.pulley_damping_nms = 0.0;
        }
        // the other drives braked (a breakaway torque no cable reaches), so that the payload
        // stays where their cables hold it and cable 1 stays slack
        for c in &mut r.params.cables[1..] {
            c.drive_stiction_nm = 50.0;
        }
        let cfg = RunConfig::default();
        let dt = cfg.sim().dt_s;
        let j = r.params.cables[0].pulley_inertia_kgm2;
        let mut w = PlanarWorld::new(&r, &cfg).unwrap();
        let (_, hold) = w.start_at_rest(Vector2::new(0.0, -0.2)).unwrap();
        let mut u = hold.clone();
        u[0] = u1;
        // until cable 1 has been slack for 100 steps in a row (past the release transient)
        let (mut n, mut slack_steps) = (0, 0);
        while slack_steps < 100 {
            slack_steps = if w.step(&u)[0].slack { slack_steps + 1 } else { 0 };
            n += 1;
            assert!(n < 5000, "m = {m}: cable 1 never went slack");
        }
        let s0 = w.state();
        let (mut trap, mut rate) = (0.0, s0.pulley_rate_radps[0]);
        for _ in 0..1000 {
            let c = w.step(&u);
            assert!(c[0].slack && c[0].tension_n == 0.0, "m = {m}: {:?}", c[0]);
            let next = w.state().pulley_rate_radps[0];
            trap += dt * (rate + next) / 2.0;
            rate = next;
        }
        let s1 = w.state();
        let dtheta = s1.pulley_angle_rad[0] - s0.pulley_angle_rad[0];
        let (w0, w1) = (s0.pulley_rate_radps[0], s1.pulley_rate_radps[0]);
        let kinetic = 0.5 * j * (w1 * w1 - w0 * w0);
        let (dissipated, expect) = (u1 * dtheta - kinetic, fc * dtheta.abs());
        let (dissipated_trap, expect_trap) = (u1 * trap - kinetic, fc * trap.abs());
        println!(
            "m = {m}: dtheta {dtheta:.4} rad, dissipated {dissipated:.6e} J, F_c |dtheta| {expect:.6e} J; \
             trapezoid: {dissipated_trap:.9e} J vs {expect_trap:.9e} J"
        );
        assert!(dtheta < -0.1, "m = {m}: {dtheta}");
        assert!(
            (dissipated_trap - expect_trap).abs() < 1e-9 * expect_trap,
            "m = {m}: {dissipated_trap} vs {expect_trap} J"
        );
        assert!(
            (dissipated - expect).abs() <= (u1.abs() + fc) * dt * (w1 - w0).abs() / 2.0 + 1e-12,
            "m = {m}: {dissipated} vs {expect} J"
        );
    }
}

/// On a plant whose drives have 0.03 N m Coulomb friction (0.045 N m breakaway) the controller's
/// model does not know, the tracking error of the quintic line grows; feeding the nominal Coulomb
/// level forward brings it down again.
#[test]
fn friction_feed_forward_recovers_tracking_on_a_plant_with_drive_friction() {
    for m in [2, 3, 4] {
        let nominal = robot(m);
        let plant = with_friction(&nominal, 0.03, 0.045);
        let run = |plant: &PlanarRobot, fc: f64| {
            let mut t = ideal_tables();
            t.controller.friction_compensation_nm = fc;
            simulate_planar_plant(plant, &nominal, &line(), &t.validate().unwrap()).unwrap()
        };
        let (ideal, off, on) = (run(&nominal, 0.0), run(&plant, 0.0), run(&plant, 0.03));
        println!(
            "m = {m}: error max {:.4e} m frictionless, {:.4e} m with friction, {:.4e} m with feed-forward",
            ideal.tracking_error_max_m, off.tracking_error_max_m, on.tracking_error_max_m
        );
        assert!(off.tracking_error_max_m > ideal.tracking_error_max_m, "m = {m}");
        assert!(on.tracking_error_max_m < off.tracking_error_max_m, "m = {m}");
        // the friction torque reported is within the Coulomb / breakaway level on sliding drives
        let fr = on
            .samples
            .iter()
            .flat_map(|s| s.friction_torque_nm.iter())
            .fold(0.0f64, |a, f| a.max(f.abs()));
        assert!(fr <= 0.045 + 1e-12, "m = {m}: {fr}");
    }
}

/// The run keys once refused are accepted now; a guide pulley on a point-mass robot is still
/// refused with its key.
#[test]
fn the_plant_keys_are_accepted_and_guide_pulleys_refused() {
    let mut t = RunTables::default();
    t.sim.actuation_delay_ticks = 2;
    t.sim.torque_time_constant_s = 1e-3;
    t.controller.ki_per_s3 = 100.0;
    t.controller.friction_compensation_nm = 0.01;
    t.controller.delay_compensation_s = 2e-3;
    let cfg = t.validate().unwrap();
    check_planar_config(&cfg).unwrap();
    let mut r = robot(3);
    r.params.cables[2].guide_pulley_radius_m = 0.01;
    let e = PlanarWorld::new(&r, &cfg)
        .err()
        .expect("guide refused")
        .to_string();
    assert!(e.starts_with("cables[2].guide_pulley_radius_m = 0.01"), "{e}");
    let hold = Hold {
        x_m: Vector2::new(0.0, -0.2),
    };
    let e = simulate_planar_plant(&robot(3), &robot(4), &hold, &cfg)
        .unwrap_err()
        .to_string();
    assert!(e.contains("as many cables"), "{e}");
}

//! Closed-loop control of every robot file: a smooth quintic line is tracked to a small error with
//! every cable taut and the final tensions balancing gravity; the same inputs give the same run
//! bit for bit, another seed another run; a reference accelerating downwards faster than g slacks
//! a cable of the suspended 2-cable robot where the closed form says it must; bad starts and keys
//! that mean nothing for a robot are errors.

mod common;

use nalgebra::Vector2;
use taut_sim::prelude::*;

/// The run settings of a robot file: the default ones, with the slower TCP observer a cable
/// damping of 10 N s/m needs (`tests/plant_damping.rs`).
fn tables(robot: &Robot) -> RunTables {
    let mut t = common::computed_torque();
    if robot.params.cables.iter().any(|c| c.damping_ns_per_m < 50.0) {
        t.controller.observer_bandwidth_rad_per_s = 50.0;
    }
    t
}

/// `sum T_i u_i + M g` at `x` (N), and with an arm the torque residual
/// `J^T (sum T_i u_i + M g) - g(q)` (N m) of the arm at the configuration of `x`.
fn static_residual(robot: &Robot, x: Vector2<f64>, tensions: &[f64]) -> (Vector2<f64>, f64) {
    let mut f = robot.params.payload.mass_kg * robot.gravity();
    for (i, t) in tensions.iter().enumerate() {
        f += *t * (robot.exit_point(i) - x).normalize();
    }
    let torque = robot.arm().map_or(0.0, |arm| {
        let q = arm.ik(x).unwrap();
        (arm.jacobian(q).transpose() * f - arm.gravity_torques(q)).norm()
    });
    (f, torque)
}

/// Every nominal robot file, as its own plant and model (default gains, quantised encoders):
/// max error under 0.1 mm, final under 50 um (measured: 8-43 um and 3-30 um).
#[test]
fn tracks_a_quintic_line_with_every_cable_taut() {
    for (name, r) in common::nominal_robots() {
        let line = common::line_for(&r);
        let mut t = tables(&r);
        t.sim.settle_s = 0.3;
        let mut rec = MemoryRecorder::new();
        let res = simulate(&r, &line, &t.validate().unwrap(), &mut rec).expect("run");
        println!(
            "{name}: max error {:.3e} m, rms {:.3e} m, final {:.3e} m, tensions min {:.3?} max {:.3?} N, torque max {:.3?} N m, {} ticks",
            res.tracking_error_max_m,
            res.tracking_error_rms_m,
            res.final_error_m,
            res.tension_min_n,
            res.tension_max_n,
            res.torque_max_nm,
            res.control_ticks
        );
        assert!(
            res.slack_events.is_empty(),
            "{name}: slack {:?}",
            res.slack_events
        );
        assert_eq!(res.distribution_failed_ticks, 0, "{name}");
        assert_eq!(res.saturated_ticks, 0, "{name}");
        assert!(
            res.tracking_error_max_m < 1e-4,
            "{name}: {} m",
            res.tracking_error_max_m
        );
        assert!(res.final_error_m < 5e-5, "{name}: {} m", res.final_error_m);
        assert_eq!(rec.samples.len() as u64, res.control_ticks + 1);
        let b = r.params.limits;
        for i in 0..r.cable_count() {
            assert!(
                res.tension_min_n[i] > 0.0 && res.tension_max_n[i] < b.max_n(),
                "{name} cable {i}"
            );
        }
        // without an arm the payload is located from the motor encoders alone: within a few
        // encoder counts of cable of the truth (half a count is r pi / N = 14.7 um of cable)
        if r.arm().is_none() {
            let c0 = &r.params.cables[0];
            let half_count_m =
                c0.pulley_radius_m * std::f64::consts::PI / c0.motor_encoder_counts_per_rev as f64;
            let est = rec
                .samples
                .iter()
                .map(|s| (s.encoder_x_m - s.true_x_m).norm())
                .fold(0.0, f64::max);
            println!("{name}: |x_enc - x| <= {est:.3e} m (half a count of cable {half_count_m:.3e} m)");
            assert!(est < 3.0 * half_count_m, "{name}: estimate off by {est} m");
        }
        // the tensions at the end balance gravity at the true position (an independent check of
        // what the samples report)
        let last = rec.samples.last().expect("samples");
        let (f, torque) = static_residual(&r, last.true_x_m, &last.tension_n);
        let scale = last.tension_n.iter().sum::<f64>();
        if r.arm().is_none() {
            assert!(f.norm() < 0.01 * scale, "{name}: net force at rest {f:?} N");
        } else {
            assert!(
                torque < 0.01 * scale,
                "{name}: torque residual at rest {torque} N m"
            );
        }
    }
}

/// Each `*_realistic` plant (drive friction, 10 N s/m cable damping, guide pulleys on the Padova
/// machine) under its controller's model (the calibrated `*_guided` geometry where there is one),
/// with the settings a real machine would run (a 30 rad/s observer, friction feed-forward, integral
/// action): bounded, taut and within a millimetre along the line. The loss against the nominal
/// files is the finding this measures (printed).
#[test]
fn realistic_plants_track_within_a_millimetre() {
    for (name, plant, model) in common::realistic_plants() {
        let mut t = tables(&plant);
        t.sim.settle_s = 0.3;
        t.controller.observer_bandwidth_rad_per_s = 30.0;
        t.controller.friction_compensation_nm = 0.03;
        t.controller.ki_per_s3 = 100.0;
        let res = simulate_plant(
            &plant,
            &model,
            &common::line_for(&model),
            &t.validate().unwrap(),
            &mut NullRecorder,
        )
        .expect("run");
        println!(
            "{name} under {}: max error {:.3e} m, rms {:.3e} m, final {:.3e} m, tensions min {:.3?} max {:.3?} N",
            model.params.name,
            res.tracking_error_max_m,
            res.tracking_error_rms_m,
            res.final_error_m,
            res.tension_min_n,
            res.tension_max_n
        );
        assert!(res.slack_events.is_empty(), "{name}: {:?}", res.slack_events);
        assert!(
            res.tracking_error_max_m < 1e-3,
            "{name}: {} m",
            res.tracking_error_max_m
        );
    }
}

/// Noise is seeded: the same seed reproduces a run bit for bit (every number of the result but
/// the wall-clock ones, every sample, every event); another seed does not, sample by sample.
#[test]
fn same_seed_same_run_other_seed_other_run() {
    for (name, r) in common::robots() {
        let line = common::line_for(&r);
        let run = |seed: u64| {
            let mut t = tables(&r);
            t.sim.settle_s = 0.1;
            t.sensors.quantise = Quantise::Edges;
            t.sensors.motor_noise_counts = 0.5;
            if r.arm().is_some() {
                t.sensors.link_noise_counts = 0.5;
            }
            t.sensors.seed = seed;
            let mut rec = MemoryRecorder::new();
            let res = simulate(&r, &line, &t.validate().unwrap(), &mut rec).expect("run");
            (res, rec)
        };
        let ((a, ra), (b, rb), (c, rc)) = (run(7), run(7), run(8));
        assert_eq!(a.without_timing(), b.without_timing(), "{name}");
        assert_eq!(ra.samples, rb.samples, "{name}");
        assert_eq!(ra.events, rb.events, "{name}");
        assert_ne!(a.tracking_error_rms_m, c.tracking_error_rms_m, "{name}");
        // the noise reaches the controller: the encoder position differs sample by sample
        let differ = ra
            .samples
            .iter()
            .zip(&rc.samples)
            .filter(|(x, y)| x.encoder_x_m != y.encoder_x_m)
            .count();
        assert!(
            differ > ra.samples.len() / 2,
            "{name}: {differ} of {} samples differ",
            ra.samples.len()
        );
        assert!(
            a.slack_events.is_empty() && a.tracking_error_max_m < 1e-3,
            "{name}: {a:?}"
        );
        println!(
            "{name}: edges + 0.5 count noise: rms {:.3e} m (seed 7), {:.3e} m (seed 8)",
            a.tracking_error_rms_m, c.tracking_error_rms_m
        );
    }
}

/// A vertical drop of 0.2 m in 0.25 s: the quintic's peak downward acceleration is
/// `5.77 h / T^2 = 18.5 m/s^2 > g`. Two cables from above can only pull up, so while
/// `ydd_d < -g` no tensions balance `M (xdd_d - g)` and the cables must go slack. The first slack
/// starts after the first time `ydd_d(t) = -g` (solved here from the quintic's closed-form
/// acceleration by bisection), and no later than one control period plus the time the drive needs
/// to pay out the static stretch against its inertia once the commanded tension is zero:
/// `r^2 T t^2 / (2 J) = e0 = T l_free / (E A)`, i.e. `t_release = sqrt(2 J l_free / (r^2 E A))`
/// (2.6 ms here), with a 50 % margin for the payload's own fall.
#[test]
fn a_reference_faster_than_gravity_slacks_the_cables() {
    let r = common::load("point_mass_2cable");
    let (h, big_t) = (0.2, 0.25);
    let line = common::QuinticLine {
        a: Vector2::new(0.0, -0.05),
        b: Vector2::new(0.0, -0.05 - h),
        duration_s: big_t,
    };
    let g = -r.gravity().y;
    // ydd(t) = -h s''(t / T) / T^2; first crossing of -g in the accelerating half (tau < 0.5 - 1/sqrt(12))
    let ydd = |t: f64| -h * common::QuinticLine::law(t / big_t).2 / (big_t * big_t);
    let (mut lo, mut hi) = (0.0, big_t * (0.5 - 1.0 / 12f64.sqrt()));
    for _ in 0..60 {
        let mid = 0.5 * (lo + hi);
        if ydd(mid) > -g {
            lo = mid
        } else {
            hi = mid
        }
    }
    let t_cross = 0.5 * (lo + hi);
    let mut t = common::computed_torque();
    t.sim.settle_s = 0.5;
    let mut rec = MemoryRecorder::new();
    let res = simulate(&r, &line, &t.validate().unwrap(), &mut rec).expect("run");
    println!(
        "ydd_d = -g at t = {t_cross:.4} s; slack events {:?}; max error {:.3e} m",
        res.slack_events, res.tracking_error_max_m
    );
    let first = res.slack_events.first().expect("a cable went slack");
    let c = &r.params.cables[0];
    let l_free = (r.exit_point(0) - line.a).norm() + c.route_length_m;
    let t_release =
        (2.0 * c.pulley_inertia_kgm2 * l_free / (c.pulley_radius_m.powi(2) * c.axial_rigidity_n())).sqrt();
    assert!(
        first.start_s > t_cross && first.start_s < t_cross + 1e-3 + 1.5 * t_release,
        "first slack at {} s, ydd_d = -g at {t_cross} s (t_release {t_release} s)",
        first.start_s
    );
    assert!(
        rec.samples.iter().any(|s| s.slack.iter().all(|&b| b)),
        "both cables slack at some tick"
    );
    assert!(
        res.tracking_error_max_m > 1e-3,
        "the payload cannot follow: {} m",
        res.tracking_error_max_m
    );
}

/// A start point where no tensions in the bounds hold the payload (above the top exits) is a clear
/// error naming the point, not a panic.
#[test]
fn a_start_outside_the_static_workspace_is_an_error() {
    let hold = Hold {
        x_m: Vector2::new(0.0, 0.6),
    };
    for (name, r) in common::robots().into_iter().filter(|(_, r)| r.arm().is_none()) {
        let err = simulate(&r, &hold, &RunConfig::default(), &mut NullRecorder).expect_err("above the exits");
        let text = err.to_string();
        assert!(
            text.contains("static equilibrium workspace") && text.contains("(0.0000, 0.6000)"),
            "{name}: {text}"
        );
    }
}

/// Sets one key of the run tables.
type Setter = fn(&mut RunTables);

/// The run keys that mean nothing without an arm (the link encoders', the folded payload joint)
/// are refused with their key for a robot without one, accepted for the arm's robots; a plant that
/// is not the model's kind of machine is refused.
#[test]
fn keys_without_meaning_for_the_robot_are_refused() {
    let hold = Hold {
        x_m: Vector2::new(0.1, -0.3),
    };
    let settings: [(&str, Setter); 4] = [
        ("sensors.link_noise_counts = 0.5", |t| {
            t.sensors.link_noise_counts = 0.5
        }),
        ("controller.motor_encoder_fusion = false", |t| {
            t.controller.motor_encoder_fusion = false
        }),
        ("controller.fusion_time_constant_s = 0.1", |t| {
            t.controller.fusion_time_constant_s = 0.1
        }),
        ("sim.payload_joint = \"folded\"", |t| {
            t.sim.payload_joint = PayloadJoint::Folded
        }),
    ];
    for (name, r) in common::robots() {
        for (key, set) in settings {
            let mut t = common::computed_torque();
            t.sim.settle_s = 0.01;
            set(&mut t);
            let res = simulate(&r, &hold, &t.validate().unwrap(), &mut NullRecorder);
            match r.arm() {
                Some(_) => assert!(res.is_ok(), "{name}: {key}: {res:?}"),
                None => {
                    let e = res.expect_err(key).to_string();
                    assert!(e.starts_with(key) && e.contains("has no [arm]"), "{name}: {e}");
                }
            }
        }
    }
    let e = simulate_plant(
        &common::load("point_mass_3cable"),
        &common::load("point_mass_4cable"),
        &hold,
        &RunConfig::default(),
        &mut NullRecorder,
    )
    .unwrap_err()
    .to_string();
    assert!(e.contains("as many cables"), "{e}");
    let e = simulate_plant(
        &common::load("padova_2cable"),
        &common::load("point_mass_2cable"),
        &hold,
        &RunConfig::default(),
        &mut NullRecorder,
    )
    .unwrap_err()
    .to_string();
    assert!(e.contains("both must, or neither"), "{e}");
}

/// A plan the planner verified (time-optimal along the line of `line_for`, 1 m/s, tensions within
/// the robot's bounds with a 3 N floor) runs on every nominal robot file with every cable taut,
/// no motor saturated, and the tensions inside the bounds; the simulated extremes lie near the
/// plan's own (within 3 N: the held torque's ripple and the reaction to quantisation).
#[test]
fn a_verified_plan_runs_without_slack_on_every_robot() {
    use taut_planner::prelude::*;
    for (name, r) in common::nominal_robots() {
        let line = common::line_for(&r);
        let b = r.params.limits;
        let request = PlanRequest {
            path: PathSpec::Line(Line {
                start_m: [line.a.x, line.a.y],
                end_m: [line.b.x, line.b.y],
            }),
            speed_limit: SpeedLimit::Value(1.0),
            bounds: TensionBounds::new(b.min_n().max(3.0), b.max_n()).unwrap(),
            settings: PlannerSettings::default(),
        };
        let plan = plan(&r, &request).unwrap_or_else(|e| panic!("{name}: {e}"));
        let v = &plan.verification;
        assert!(v.ok, "{name}: the plan does not verify");
        let mut t = tables(&r);
        t.sim.settle_s = 0.3;
        let res = simulate(&r, &plan, &t.validate().unwrap(), &mut NullRecorder).expect("run");
        println!(
            "{name}: tf {:.3} s; error max {:.3e} m; tensions [{:.2?}, {:.2?}] N simulated, [{:.2?}, {:.2?}] N planned",
            plan.tf_s, res.tracking_error_max_m, res.tension_min_n, res.tension_max_n, v.tension_min_n, v.tension_max_n
        );
        assert!(res.slack_events.is_empty(), "{name}: {:?}", res.slack_events);
        assert_eq!(res.saturated_ticks, 0, "{name}");
        assert_eq!(res.distribution_failed_ticks, 0, "{name}");
        for i in 0..r.cable_count() {
            assert!(
                res.tension_min_n[i] > 0.0 && res.tension_max_n[i] < b.max_n(),
                "{name} cable {i}"
            );
            // the controller commands the plan's own tensions (eq. 4, or the same exact distribution)
            assert!(
                (res.tension_min_n[i] - v.tension_min_n[i]).abs() < 3.0,
                "{name} cable {i}"
            );
            assert!(
                (res.tension_max_n[i] - v.tension_max_n[i]).abs() < 3.0,
                "{name} cable {i}"
            );
        }
    }
}

/// A recorder that asks the run to stop after `n` ticks, and counts what it received.
struct StopAfter {
    n: usize,
    ticks: usize,
    finished: bool,
}

impl Recorder for StopAfter {
    fn tick(&mut self, _sample: &TickSample) {
        self.ticks += 1;
    }
    fn finish(&mut self, _result: &RunResult) {
        self.finished = true;
    }
    fn stop_requested(&self) -> bool {
        self.ticks >= self.n
    }
}

/// The recorder is asked at every tick whether to stop (Ctrl-C): the run ends there with
/// `SimError::Interrupted` at that tick's time and `finish` is not called; a run longer than the
/// step cap, or of a reference whose duration is not a finite number, is refused before it starts.
#[test]
fn a_stop_request_ends_the_run_at_that_tick_and_the_step_cap_bounds_it() {
    struct Endless(Vector2<f64>, f64);
    impl Reference for Endless {
        fn duration_s(&self) -> f64 {
            self.1
        }
        fn start_m(&self) -> Vector2<f64> {
            self.0
        }
        fn reference_at(&self, _time_s: f64) -> ReferenceSample {
            ReferenceSample {
                x_m: self.0,
                ..Default::default()
            }
        }
    }
    for (name, r) in common::nominal_robots() {
        let x0 = common::line_for(&r).a;
        let mut stop = StopAfter {
            n: 37,
            ticks: 0,
            finished: false,
        };
        let e = simulate(&r, &Endless(x0, 10.0), &RunConfig::default(), &mut stop).unwrap_err();
        assert_eq!(stop.ticks, 37, "{name}");
        assert!(!stop.finished, "{name}");
        match e {
            SimError::Interrupted { time_s } => assert!((time_s - 0.036).abs() < 1e-12, "{name}: {time_s}"),
            other => panic!("{name}: {other}"),
        }
        // 1e9 s at dt = 1e-4 s: 1e13 steps, beyond the cap of 1e10
        let e = simulate(&r, &Endless(x0, 1e9), &RunConfig::default(), &mut NullRecorder)
            .unwrap_err()
            .to_string();
        assert!(
            e.starts_with("sim.dt_s = 0.0001") && e.contains("1.000e13 physics steps"),
            "{name}: {e}"
        );
        let e = simulate(
            &r,
            &Endless(x0, f64::NAN),
            &RunConfig::default(),
            &mut NullRecorder,
        )
        .unwrap_err()
        .to_string();
        assert!(e.contains("must be a finite number >= 0"), "{name}: {e}");
    }
}

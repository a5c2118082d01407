//! Closed-loop control of the planar point-mass robots (issue 14): a smooth quintic line is
//! tracked to a small error with every cable taut for m = 2, 3, 4; a reference accelerating
//! downwards faster than g slacks a cable of the suspended 2-cable robot, and the run reports it
//! where the closed form says it must happen.

use nalgebra::Vector2;
use std::path::Path;
use taut_robot::planar::PlanarRobot;
use taut_robot::{Reference, ReferenceSample};
use taut_sim::planar::simulate_planar;
use taut_sim::{RunConfig, RunTables};

fn robot(m: usize) -> PlanarRobot {
    let path = format!(
        "{}/../assets/robots/point_mass_{m}cable.toml",
        env!("CARGO_MANIFEST_DIR")
    );
    PlanarRobot::load(Path::new(&path)).expect("robot file")
}

/// The straight line from `a` to `b` in `duration_s` with the quintic time law
/// `s(tau) = 10 tau^3 - 15 tau^4 + 6 tau^5`, `tau = t / T` (at rest at both ends).
struct QuinticLine {
    a: Vector2<f64>,
    b: Vector2<f64>,
    duration_s: f64,
}

impl QuinticLine {
    /// `(s, s', s'')` in `tau`.
    fn law(tau: f64) -> (f64, f64, f64) {
        let t = tau.clamp(0.0, 1.0);
        (
            t * t * t * (10.0 - 15.0 * t + 6.0 * t * t),
            30.0 * t * t * (1.0 - t) * (1.0 - t),
            60.0 * t * (1.0 - t) * (1.0 - 2.0 * t),
        )
    }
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
        let (s, sd, sdd) = Self::law(time_s / big_t);
        let d = self.b - self.a;
        ReferenceSample {
            x_m: self.a + s * d,
            xd_mps: sd / big_t * d,
            xdd_mps2: sdd / (big_t * big_t) * d,
        }
    }
}

fn cfg(settle_s: f64) -> RunConfig {
    let mut t = RunTables::default();
    t.sim.settle_s = settle_s;
    t.validate().expect("config")
}

/// Measured (default gains, quantised motor encoders): max error 14.0 / 11.9 / 12.6 um for
/// m = 2 / 3 / 4, final 9.1 / 7.3 / 11.2 um.
#[test]
fn tracks_a_quintic_line_with_every_cable_taut() {
    let line = QuinticLine {
        a: Vector2::new(-0.15, -0.1),
        b: Vector2::new(0.15, -0.25),
        duration_s: 1.0,
    };
    for m in [2, 3, 4] {
        let r = robot(m);
        let res = simulate_planar(&r, &line, &cfg(0.3)).expect("run");
        println!(
            "m = {m}: max error {:.3e} m, rms {:.3e} m, final {:.3e} m, tensions min {:?} max {:?} N, torque max {:?} N m, {} ticks, {:.2} us/step",
            res.tracking_error_max_m,
            res.tracking_error_rms_m,
            res.final_error_m,
            res.tension_min_n,
            res.tension_max_n,
            res.torque_max_nm,
            res.control_ticks,
            res.us_per_step
        );
        assert!(
            res.slack_events.is_empty(),
            "m = {m}: slack {:?}",
            res.slack_events
        );
        assert_eq!(res.distribution_failed_ticks, 0, "m = {m}");
        assert_eq!(res.saturated_ticks, 0, "m = {m}");
        assert!(
            res.tracking_error_max_m < 1e-4,
            "m = {m}: {} m",
            res.tracking_error_max_m
        );
        assert!(res.final_error_m < 5e-5, "m = {m}: {} m", res.final_error_m);
        assert_eq!(res.samples.len() as u64, res.control_ticks + 1);
        // the payload located from the motor encoders stays within a few encoder counts of cable
        // of the truth (half a count is r pi / N = 14.7 um of cable; the geometry amplifies it)
        let c0 = &r.params.cables[0];
        let half_count_m = c0.pulley_radius_m * std::f64::consts::PI / c0.motor_encoder_counts_per_rev as f64;
        let est = res
            .samples
            .iter()
            .map(|s| (s.estimated_x_m - s.true_x_m).norm())
            .fold(0.0, f64::max);
        println!("m = {m}: |x^ - x| <= {est:.3e} m (half a count of cable {half_count_m:.3e} m)");
        assert!(est < 3.0 * half_count_m, "m = {m}: estimate off by {est} m");
        // the tensions at the end balance gravity at the true position (an independent check of
        // what the samples report)
        let last = res.samples.last().expect("samples");
        let mg = r.params.payload.mass_kg * r.params.gravity_mps2;
        let mut f = Vector2::new(0.0, -mg);
        for (i, t) in last.tension_n.iter().enumerate() {
            f += *t * (r.exit_point(i) - last.true_x_m).normalize();
        }
        assert!(f.norm() < 0.02 * mg, "m = {m}: net force at rest {f:?} N");
    }
}

/// A vertical drop of 0.2 m in 0.25 s: the quintic's peak downward acceleration is
/// `5.77 h / T^2 = 18.5 m/s^2 > g`. Two cables from above can only pull up, so while
/// `ydd_d < -g` no tensions balance `M (xdd_d - g)` and the cables must go slack. The first slack
/// starts after the first time `ydd_d(t) = -g` (solved here from the quintic's closed-form
/// acceleration by bisection), and no later than one control period plus the time the drive needs
/// to pay out the static stretch against its inertia once the commanded tension is zero:
/// `r^2 T t^2 / (2 J) = e0 = T l_free / (E A)`, i.e. `t_release = sqrt(2 J l_free / (r^2 E A))`
/// (2.6 ms here; the slack starts 2.3 ms after the crossing), with a 50 % margin for the payload's own fall. The
/// distribution fails on those ticks.
#[test]
fn a_reference_faster_than_gravity_slacks_the_cables() {
    let r = robot(2);
    let (h, big_t) = (0.2, 0.25);
    let line = QuinticLine {
        a: Vector2::new(0.0, -0.05),
        b: Vector2::new(0.0, -0.05 - h),
        duration_s: big_t,
    };
    let g = r.params.gravity_mps2;
    // ydd(t) = -h s''(t / T) / T^2; first crossing of -g in the accelerating half (tau < 0.5 - 1/sqrt(12))
    let ydd = |t: f64| -h * QuinticLine::law(t / big_t).2 / (big_t * big_t);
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
    let res = simulate_planar(&r, &line, &cfg(0.5)).expect("run");
    println!(
        "ydd_d = -g at t = {t_cross:.4} s; slack events {:?}; {} ticks with no feasible tensions; max error {:.3e} m",
        res.slack_events, res.distribution_failed_ticks, res.tracking_error_max_m
    );
    let first = res.slack_events.first().expect("a cable went slack");
    let c = &r.params.cables[0];
    let l_free = (r.exit_point(0) - line.a).norm() + c.route_length_m;
    let t_release =
        (2.0 * c.pulley_inertia_kgm2 * l_free / (c.pulley_radius_m.powi(2) * c.axial_rigidity_n())).sqrt();
    println!("t_release = {t_release:.4} s");
    assert!(
        first.start_s > t_cross && first.start_s < t_cross + 1e-3 + 1.5 * t_release,
        "first slack at {} s, ydd_d = -g at {t_cross} s",
        first.start_s
    );
    assert!(res.distribution_failed_ticks > 0);
    assert!(
        res.samples.iter().any(|s| s.slack.iter().all(|&b| b)),
        "both cables slack at some tick"
    );
    assert!(
        res.tracking_error_max_m > 1e-3,
        "the payload cannot follow: {} m",
        res.tracking_error_max_m
    );
}

/// A start point where no tensions in the bounds hold the payload (above the two top exits) is a
/// clear error naming the point, not a panic.
#[test]
fn a_start_outside_the_static_workspace_is_an_error() {
    let hold = taut_robot::Hold {
        x_m: Vector2::new(0.0, 0.6),
    };
    let err = simulate_planar(&robot(2), &hold, &cfg(0.1)).expect_err("cannot hang above the exits");
    let text = err.to_string();
    assert!(
        text.contains("static equilibrium workspace") && text.contains("(0.0000, 0.6000)"),
        "{text}"
    );
}

/// Edge-counting encoders with noise run as well (the same line, m = 4), and the same inputs give
/// the same result bit for bit (wall-clock fields aside).
#[test]
fn edge_encoders_with_noise_and_determinism() {
    let line = QuinticLine {
        a: Vector2::new(0.1, 0.1),
        b: Vector2::new(-0.1, -0.2),
        duration_s: 0.8,
    };
    let mut t = RunTables::default();
    t.sim.settle_s = 0.2;
    t.sensors.quantise = taut_sim::Quantise::Edges;
    t.sensors.motor_noise_counts = 0.5;
    t.sensors.seed = 7;
    let cfg = t.validate().expect("config");
    let r = robot(4);
    let a = simulate_planar(&r, &line, &cfg).expect("run");
    let b = simulate_planar(&r, &line, &cfg).expect("run");
    println!(
        "m = 4, edges + 0.5 count noise: max error {:.3e} m, final {:.3e} m",
        a.tracking_error_max_m, a.final_error_m
    );
    assert!(
        a.without_timing() == b.without_timing(),
        "two identical runs differ"
    );
    assert!(a.slack_events.is_empty());
    assert!(a.tracking_error_max_m < 2e-4, "{} m", a.tracking_error_max_m);
}

/// Robot keys this family does not model (guide pulleys) are refused with the key, not ignored
/// (the run keys of the plant are modelled: sim/tests/planar_plant.rs).
#[test]
fn unmodelled_keys_are_refused() {
    let hold = taut_robot::Hold {
        x_m: Vector2::new(0.0, -0.1),
    };
    let mut r = robot(2);
    r.params.cables[1].guide_pulley_radius_m = 0.01;
    let err = simulate_planar(&r, &hold, &cfg(0.1)).expect_err("guide");
    assert!(
        err.to_string()
            .starts_with("cables[1].guide_pulley_radius_m = 0.01: not modelled"),
        "{err}"
    );
}

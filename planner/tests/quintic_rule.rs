//! The quintic's three time rules (`planner.quintic_rule`), checked by independent routes: the
//! closed form of the quintic's acceleration peaks on a constant envelope, the quintic's own
//! acceleration at every station (times found by bisection on `Quintic::eval`), a brute-force scan
//! of speed limits, and the tensions of `Robot::tensions` (the robot crate's eq. 3) at off-sample
//! times.

mod common;
use common::*;
use taut_planner::constraints::{self, Envelope, EnvelopePoint};
use taut_planner::prelude::*;
use taut_planner::quintic_rule::tangent_time;
use taut_robot::Robot;

fn with_rule(mut req: PlanRequest, rule: QuinticRule) -> PlanRequest {
    req.settings.quintic_rule = rule;
    req
}

/// `l / L` of the unit quintic at `tau`.
fn position(tau: f64) -> f64 {
    10.0 * tau.powi(3) - 15.0 * tau.powi(4) + 6.0 * tau.powi(5)
}

/// The time at which the quintic `q` passes `l` (bisection on `Quintic::eval`).
fn time_at(q: &Quintic, l: f64) -> f64 {
    let (mut lo, mut hi) = (0.0, q.tf_s);
    for _ in 0..100 {
        let mid = 0.5 * (lo + hi);
        if q.eval(mid).0 < l {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    0.5 * (lo + hi)
}

fn constant_envelope(length: f64, n: usize, ldd_inf: f64, ldd_sup: f64) -> Envelope {
    Envelope {
        ld_lim: 1e3,
        points: (0..n)
            .map(|k| EnvelopePoint {
                l: length * k as f64 / (n - 1) as f64,
                u: vec![0.0; 2],
                s: vec![0.0; 2],
                ldd_inf,
                ldd_sup,
            })
            .collect(),
    }
}

#[test]
fn on_a_constant_envelope_the_tangent_rule_touches_at_the_closed_form_peaks_and_equals_eq10() {
    let (length, n) = (0.7, 2001);
    let h = length / (n - 1) as f64;
    // the quintic's acceleration peaks: P'''(tau) = 0 at tau = 1/2 -+ sqrt(3)/6
    let (tau_acc, tau_dec) = (0.5 - 3f64.sqrt() / 6.0, 0.5 + 3f64.sqrt() / 6.0);
    assert!((position(tau_dec) - 0.933_012_7).abs() < 1e-6);
    for (inf, sup, tau, touched) in [
        (-3.0, 5.0, tau_dec, Touched::LddInf),
        (-6.0, 2.0, tau_acc, Touched::LddSup),
    ] {
        let env = constant_envelope(length, n, inf, sup);
        let (tf, binding, p) = tangent_time(&env, length, None).unwrap();
        assert_eq!(binding, Binding::Acceleration);
        assert_eq!(p.touched, touched);
        assert!(
            (p.l - length * position(tau)).abs() <= h,
            "touching at l = {}, closed form {}",
            p.l,
            length * position(tau)
        );
        assert!((p.time_s - tf * tau).abs() <= 1e-3 * tf);
        // eq. 10 on a constant envelope: the peak acceleration 10 L / (sqrt(3) tf^2) on the bound
        let eq10 = (10.0 * length / (3f64.sqrt() * sup.min(-inf))).sqrt();
        assert!(tf <= eq10 * (1.0 + 1e-12), "tangent {tf} > eq10 {eq10}");
        assert!(tf >= eq10 * (1.0 - 1e-6), "tangent {tf} << eq10 {eq10}");
    }
    // a speed limit below the acceleration's time decides, at tf / 2
    let mut env = constant_envelope(length, n, -3.0, 5.0);
    env.ld_lim = 0.5;
    let (tf, binding, p) = tangent_time(&env, length, None).unwrap();
    assert_eq!((binding, p.touched), (Binding::Velocity, Touched::SpeedLimit));
    assert!((tf - 15.0 * length / (8.0 * 0.5)).abs() < 1e-12);
    // and an acceleration limit below the envelope
    let (tf, binding, p) = tangent_time(&constant_envelope(length, n, -3.0, 5.0), length, Some(1.0)).unwrap();
    assert_eq!(
        (binding, p.touched),
        (Binding::Acceleration, Touched::AccelerationLimit)
    );
    assert!((tf - (10.0 * length / 3f64.sqrt()).sqrt()).abs() < 1e-12);
}

#[test]
fn t1_tangent_keeps_the_quintic_in_the_envelope_at_every_station_and_is_tight() {
    let r = robot();
    let plan = taut_planner::plan(&r, &with_rule(t1(), QuinticRule::Tangent)).unwrap();
    let b = plan.quintic_rule.unwrap();
    assert_eq!(b.rule, QuinticRule::Tangent);
    let worst = |tf: f64| {
        let q = Quintic {
            length: plan.length,
            tf_s: tf,
        };
        // the largest excess of the quintic's acceleration over the envelope, relative
        plan.envelope
            .points
            .iter()
            .filter(|e| e.l > 0.0 && e.l < plan.length)
            .map(|e| {
                let a = q.eval(time_at(&q, e.l)).2;
                ((a - e.ldd_sup) / e.ldd_sup).max((e.ldd_inf - a) / -e.ldd_inf)
            })
            .fold(f64::NEG_INFINITY, f64::max)
    };
    let at = worst(b.tf_s);
    assert!(at.abs() <= 1e-6, "at tf: largest excess {at}");
    assert!(
        worst(0.999 * b.tf_s) > 1e-3,
        "0.1 % faster is not outside the envelope"
    );
    assert!(15.0 * plan.length / (8.0 * b.tf_s) <= 1.5);
    println!(
        "T1 tangent: tf {:.4} s (verified {:.4} s), {}",
        b.tf_s,
        plan.tf_min_s,
        b.describe("m")
    );
    // the paper's binding: the deceleration bound of cable 2 near the end of the line
    assert_eq!((b.touched, b.cable), (Touched::LddInf, Some(2)));
    assert!(b.l > plan.length / 2.0);
}

#[test]
fn tangent_auto_speed_limit_beats_every_fixed_limit() {
    let r = robot();
    let mut req = with_rule(t1(), QuinticRule::Tangent);
    req.speed_limit = SpeedLimit::Auto;
    let auto = taut_planner::plan(&r, &req).unwrap().quintic_rule.unwrap().tf_s;
    let grid = constraints::grid(&r, &req.path, req.settings.grid_points, req.bounds).unwrap();
    let sup = constraints::speed_bound(&grid).ld_sup;
    let mut best = f64::INFINITY;
    for k in 1..200 {
        let v = sup * k as f64 / 200.0;
        let env = constraints::envelope(&grid, v, &req.path).unwrap();
        best = best.min(tangent_time(&env, req.path.length(), None).unwrap().0);
    }
    assert!(auto <= best * (1.0 + 1e-9), "auto {auto} > brute force {best}");
    assert!(auto >= best * (1.0 - 2e-2), "auto {auto} << brute force {best}");
}

/// Tension extremes by `Robot::tensions` at `n` times midway between evenly spaced samples.
fn tension_extremes(r: &Robot, p: &Plan, tf: f64, n: usize) -> ([f64; 2], [f64; 2]) {
    let q = Profile::Quintic(Quintic {
        length: p.length,
        tf_s: tf,
    });
    let mut lo = [f64::INFINITY; 2];
    let mut hi = [f64::NEG_INFINITY; 2];
    for k in 0..n {
        let s = sample(&p.request.path, &q, tf * (k as f64 + 0.5) / n as f64);
        let tau = r.tensions(s.x, s.xd, s.xdd).unwrap();
        for i in 0..2 {
            lo[i] = lo[i].min(tau[i]);
            hi[i] = hi[i].max(tau[i]);
        }
    }
    (lo, hi)
}

#[test]
fn t1_exact_stays_in_bounds_at_10000_samples_and_is_tight() {
    let r = robot();
    let plan = taut_planner::plan(&r, &with_rule(t1(), QuinticRule::Exact)).unwrap();
    let b = plan.quintic_rule.unwrap();
    assert_eq!(plan.repair_time_scale, 1.0, "the exact time needs no repair");
    let (lo, hi) = tension_extremes(&r, &plan, plan.tf_min_s, 10_000);
    println!(
        "T1 exact: tf {:.4} s, {}; tensions {lo:?} .. {hi:?} N",
        plan.tf_min_s,
        b.describe("m")
    );
    assert!(lo.iter().all(|t| *t >= -1e-6) && hi.iter().all(|t| *t <= 200.0));
    let (lo, hi) = tension_extremes(&r, &plan, 0.999 * plan.tf_min_s, 10_000);
    assert!(
        lo.iter().any(|t| *t < 0.0) || hi.iter().any(|t| *t > 200.0),
        "0.1 % faster stays in bounds: {lo:?} .. {hi:?}"
    );
    // the touching point: cable 2's slack bound near the end of the line
    assert_eq!((b.touched, b.cable), (Touched::TensionMin, Some(2)));
    assert!(plan.verification.tension_min_n[1] < 1e-3);
}

/// Requests of several shapes: the paper's T1 and T2, another diagonal, a horizontal line, the
/// arc near the edge of the workspace, a polyline.
fn requests() -> Vec<(&'static str, PlanRequest)> {
    let line = |a: [f64; 2], b: [f64; 2]| PathSpec::Line(taut_planner::path::Line { start_m: a, end_m: b });
    let mut other = t1();
    other.path = line([0.1, -0.5], [-0.05, -0.15]);
    let mut flat = t1();
    flat.path = line([-0.1, -0.3], [0.2, -0.3]);
    let mut arc = t2();
    arc.path = PathSpec::Arc(taut_planner::path::Arc {
        center_m: [-0.06, -0.25],
        radius_m: 0.05,
        start_angle_rad: -std::f64::consts::FRAC_PI_2,
        sweep_rad: std::f64::consts::PI,
    });
    arc.speed_limit = SpeedLimit::Auto;
    let mut poly = t1();
    poly.path = PathSpec::Waypoints(
        taut_planner::waypoints::WaypointsSpec {
            points_m: vec![[0.0, -0.5], [0.0, -0.25], [0.2, -0.25], [0.2, -0.45]],
            rest: true,
        }
        .try_into()
        .unwrap(),
    );
    poly.speed_limit = SpeedLimit::Value(1.0);
    vec![
        ("T1", t1()),
        ("T2", t2()),
        ("diagonal", other),
        ("flat", flat),
        ("arc", arc),
        ("polyline", poly),
    ]
}

#[test]
fn tangent_and_exact_are_never_slower_than_eq10_nor_exact_than_tangent() {
    let r = robot();
    for (name, req) in requests() {
        let c = plan_all(&r, &req);
        let tf: Vec<(QuinticRule, f64, f64)> = c
            .quintic_rules()
            .map(|(rule, p)| {
                let p = p.as_ref().unwrap_or_else(|e| panic!("{name} {rule}: {e}"));
                assert!(p.verification.ok, "{name} {rule}");
                (rule, p.tf_min_s, p.quintic_rule.unwrap().tf_s)
            })
            .collect();
        println!("{name}: {tf:?}");
        let [(_, eq10, eq10_raw), (_, tangent, tangent_raw), (_, exact, _)] = tf[..] else {
            panic!("three rules")
        };
        // (on a polyline the reported raw times may be of different segments)
        if name != "polyline" {
            assert!(
                tangent_raw <= eq10_raw * (1.0 + 1e-12),
                "{name}: tangent raw {tangent_raw} > eq10 {eq10_raw}"
            );
        }
        assert!(
            tangent <= eq10 * (1.0 + 1e-9),
            "{name}: tangent {tangent} > eq10 {eq10}"
        );
        assert!(
            exact <= tangent * (1.0 + 1e-9),
            "{name}: exact {exact} > tangent {tangent}"
        );
        // the speed limit in closed form: no plan's peak speed 15 L / (8 tf) passes it (T2 rides it)
        if let (SpeedLimit::Value(v), PathSpec::Line(_) | PathSpec::Arc(_)) = (req.speed_limit, &req.path) {
            assert!(
                15.0 * req.path.length() / (8.0 * exact) <= v * (1.0 + 1e-12),
                "{name}"
            );
        }
    }
}

#[test]
fn a_rule_means_nothing_for_another_timing() {
    let mut req = with_rule(t1(), QuinticRule::Exact);
    req.settings.timing = TimingMethod::TimeOptimal;
    let e = taut_planner::plan(&robot(), &req).unwrap_err().to_string();
    assert!(
        e.contains("planner.quintic_rule") && e.contains("time-optimal"),
        "{e}"
    );
}

#[test]
fn t2_is_decided_by_the_speed_limit_under_every_rule() {
    let r = robot();
    for rule in QuinticRule::ALL {
        let p = taut_planner::plan(&r, &with_rule(t2(), rule)).unwrap();
        let b = p.quintic_rule.unwrap();
        assert_eq!(
            (p.binding, b.touched),
            (Binding::Velocity, Touched::SpeedLimit),
            "{rule}"
        );
        // tf = 15 L / (8 ld_lim), the peak speed at tf / 2
        assert!(
            (p.tf_s - 15.0 * p.length / (8.0 * 4.0)).abs() < 1e-12,
            "{rule}: {}",
            p.tf_s
        );
        assert!((b.time_s - p.tf_s / 2.0).abs() < 1e-12 && (b.l - p.length / 2.0).abs() < 1e-9);
    }
}

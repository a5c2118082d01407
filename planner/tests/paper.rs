//! The paper's two experiments planned and checked by independent evaluations.

mod common;
use common::*;
use taut_planner::prelude::*;

/// Tensions from eq. 3 evaluated afresh at arbitrary (not grid-aligned) times.
fn tension_extremes(p: &Plan, n: usize) -> ([f64; 2], [f64; 2]) {
    let r = robot();
    let mut lo = [f64::INFINITY; 2];
    let mut hi = [f64::NEG_INFINITY; 2];
    for k in 0..n {
        // irrational stride: samples fall between the verification's samples
        let t = p.tf_s * ((k as f64 * 0.618_033_988_75) % 1.0);
        let s = p.sample(t);
        let tau = r.tensions(s.x, s.xd, s.xdd).unwrap();
        for i in 0..2 {
            lo[i] = lo[i].min(tau[i]);
            hi[i] = hi[i].max(tau[i]);
        }
    }
    (lo, hi)
}

#[test]
fn t1_plan_keeps_both_tensions_in_bounds_and_is_acceleration_bound() {
    let p = plan(&robot(), &t1()).unwrap();
    assert!((p.length - 0.6708).abs() < 1e-4);
    assert_eq!(p.binding, Binding::Acceleration);
    assert!(p.verification.ok);
    let (lo, hi) = tension_extremes(&p, 50_000);
    for i in 0..2 {
        assert!(
            lo[i] >= 0.0 && hi[i] <= 200.0,
            "cable {}: [{}, {}]",
            i + 1,
            lo[i],
            hi[i]
        );
    }
    // the paper: cable 2 comes close to zero while decelerating near the end of the upward line
    assert!(lo[1] < 5.0 && lo[1] < lo[0], "cable 2 minimum {}", lo[1]);
    assert!(p.verification.l_of_min[1] > 0.8 * p.length);
    // the binding bound is a deceleration bound in the second half
    assert!(p.critical.ldd < 0.0 && p.critical.l >= p.length / 2.0 - 1e-9);
}

#[test]
fn t2_plan_keeps_both_tensions_in_bounds() {
    let p = plan(&robot(), &t2()).unwrap();
    assert!((p.length_m - 0.6283).abs() < 1e-4);
    assert!(p.verification.ok);
    let (lo, hi) = tension_extremes(&p, 50_000);
    for i in 0..2 {
        assert!(
            lo[i] >= 0.0 && hi[i] <= 200.0,
            "cable {}: [{}, {}]",
            i + 1,
            lo[i],
            hi[i]
        );
    }
    // velocity bound: tf = 15 L / (8 alphad_lim)
    assert_eq!(p.binding, Binding::Velocity);
    assert!((p.tf_s - 15.0 * std::f64::consts::TAU / 32.0).abs() < 1e-12);
}

#[test]
fn a_plan_faster_than_allowed_is_caught_by_the_verification() {
    let mut req = t1();
    req.settings.time_scale = 0.8;
    match plan(&robot(), &req) {
        Err(PlanError::Violation { cable, tension_n, .. }) => {
            assert_eq!(cable, 2);
            assert!(tension_n < 0.0);
        }
        other => panic!("expected a violation, got {other:?}"),
    }
    // and with allow_violation the plan comes back flagged, with the negative tension measured
    req.settings.allow_violation = true;
    let p = plan(&robot(), &req).unwrap();
    assert!(!p.verification.ok);
    let (lo, _) = tension_extremes(&p, 20_000);
    assert!(lo[1] < 0.0);
}

#[test]
fn the_quintic_at_minimum_time_touches_its_binding_bound() {
    // At tf_min, the peak quintic deceleration equals the binding |ldd_inf|: slower would be
    // conservative, faster infeasible by the sufficient condition.
    let p = plan(&robot(), &t1()).unwrap();
    let q = Quintic {
        length: p.length,
        tf_s: p.tf_s,
    };
    assert!((q.peak_acceleration() - p.critical.ldd_max).abs() < 1e-9 * p.critical.ldd_max);
    // and the sufficient condition u_i <= p_i ldd <= s_i holds at every grid point at the
    // acceleration and speed the plan actually has when it passes there
    for (g, e) in p.grid.iter().zip(&p.envelope.points) {
        // time at which the quintic passes l: invert by bisection
        let (mut a, mut b) = (0.0, p.tf_s);
        for _ in 0..80 {
            let m = 0.5 * (a + b);
            if q.eval(m).0 < g.l {
                a = m
            } else {
                b = m
            }
        }
        let (_, ld, ldd) = q.eval(0.5 * (a + b));
        assert!(ld <= p.ld_lim + 1e-9);
        assert!(
            ldd >= e.ldd_inf - 1e-6 && ldd <= e.ldd_sup + 1e-6,
            "at l = {}: {ldd} not in [{}, {}]",
            g.l,
            e.ldd_inf,
            e.ldd_sup
        );
    }
}

#[test]
fn a_too_high_speed_limit_names_the_largest_that_works() {
    let mut req = t1();
    req.speed_limit = SpeedLimit::Value(100.0);
    let largest = match plan(&robot(), &req) {
        Err(PlanError::SpeedLimit {
            largest, cable, l, ..
        }) => {
            assert!(cable == 1 || cable == 2);
            assert!((0.0..=0.6709).contains(&l));
            largest
        }
        other => panic!("expected a speed-limit error, got {other:?}"),
    };
    req.speed_limit = SpeedLimit::Value(largest * 0.999);
    plan(&robot(), &req).expect("just below the largest limit the plan exists");
    req.speed_limit = SpeedLimit::Value(largest * 1.001);
    assert!(matches!(plan(&robot(), &req), Err(PlanError::SpeedLimit { .. })));
}

#[test]
fn auto_speed_limit_beats_a_brute_force_scan() {
    let r = robot();
    let mut req = t1();
    req.speed_limit = SpeedLimit::Auto;
    req.settings.grid_points = 400;
    let best = plan(&r, &req).unwrap();
    let mut scan_best = f64::INFINITY;
    for k in 1..200 {
        req.speed_limit = SpeedLimit::Value(0.02 * k as f64);
        if let Ok(p) = plan(&r, &req) {
            scan_best = scan_best.min(p.tf_s);
        }
    }
    assert!(
        best.tf_s <= scan_best + 1e-9,
        "auto {} vs scan {}",
        best.tf_s,
        scan_best
    );
    assert!(
        best.tf_s >= scan_best - 0.02 * scan_best,
        "auto {} vs scan {}",
        best.tf_s,
        scan_best
    );
}

#[test]
fn unreachable_and_non_sew_paths_say_where() {
    let r = robot();
    let mut req = t1();
    req.path = PathSpec::Line(Line {
        start_m: [0.0, -0.3],
        end_m: [0.0, -0.9],
    });
    match plan(&r, &req) {
        Err(PlanError::Model { l, .. }) => assert!(l > 0.0),
        other => panic!("{other:?}"),
    }
    // the upper left corner region: static tension of a cable is negative there
    req.path = PathSpec::Line(Line {
        start_m: [0.0, -0.3],
        end_m: [-0.34, 0.5],
    });
    let e = plan(&r, &req).unwrap_err();
    assert!(
        matches!(e, PlanError::OutsideSew { .. } | PlanError::Model { .. }),
        "{e}"
    );
}

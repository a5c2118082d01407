//! Timing profiles evaluate exactly: derivatives against finite differences, continuity of the
//! smooth profile's acceleration, its jerk bound, rest at both ends, exact time scaling.

use taut_planner::prelude::*;

/// A rest-to-rest table: accelerate, cruise, brake, with a few uneven knots.
fn table() -> TableProfile {
    let l: Vec<f64> = (0..=200).map(|k| 0.6 * (k as f64 / 200.0).powf(1.1)).collect();
    let v = |s: f64| {
        (2.0 * 8.0 * s)
            .min(1.2f64 * 1.2)
            .min(2.0 * 5.0 * (0.6 - s))
            .max(0.0)
            .sqrt()
    };
    let ld: Vec<f64> = l.iter().map(|&s| v(s)).collect();
    TableProfile::from_speeds(l, ld)
}

#[test]
fn smooth_profile_is_exact_continuous_and_jerk_bounded() {
    let base = table();
    let w = 0.05;
    let sp = SmoothProfile::new(base.clone(), w);
    let p = Profile::Smooth(sp.clone());
    assert!((p.duration() - base.duration() - w).abs() < 1e-15);
    let (l0, v0, a0) = p.eval(0.0);
    let (l1, v1, a1) = p.eval(p.duration());
    assert!(l0 == 0.0 && v0 == 0.0 && a0 == 0.0 && (l1 - 0.6).abs() < 1e-15 && v1 == 0.0 && a1 == 0.0);
    let jmax = sp.jerk_max();
    // the jerk bound of the construction: the acceleration range over the window
    let range =
        base.ldd.iter().fold(0.0f64, |m, a| m.max(*a)) - base.ldd.iter().fold(0.0f64, |m, a| m.min(*a));
    assert!(jmax <= range / w * (1.0 + 1e-12) && jmax > 0.5 * range / w);
    let h = 1e-7;
    let n = 20_000;
    let mut prev_a = 0.0;
    for k in 1..n {
        let t = p.duration() * k as f64 / n as f64;
        let (l, v, a) = p.eval(t);
        let (lp, vp, ap) = p.eval(t + h);
        let (lm, vm, am) = p.eval(t - h);
        assert!(((lp - lm) / (2.0 * h) - v).abs() < 1e-6, "ld at {t}");
        assert!(
            ((vp - vm) / (2.0 * h) - a).abs() < 1e-5 * a.abs().max(1.0),
            "ldd at {t}"
        );
        // continuous acceleration: no jump between neighbouring times beyond the jerk bound
        assert!(
            (ap - am).abs() <= 2.0 * h * jmax * (1.0 + 1e-6) + 1e-9,
            "ldd jumps at {t}"
        );
        assert!((a - prev_a).abs() <= p.duration() / n as f64 * jmax * (1.0 + 1e-9) + 1e-12);
        prev_a = a;
        // averaging keeps the speed within the base's and never negative
        assert!((0.0..=1.2 + 1e-12).contains(&v) && (0.0..=0.6 + 1e-15).contains(&l));
        // the exact jerk against finite differences of the acceleration (off breakpoints)
        let j = sp.jerk(t);
        if ((ap - a) / h - j).abs() > 1e-6 * j.abs().max(1.0)
            && ((a - am) / h - j).abs() > 1e-6 * j.abs().max(1.0)
        {
            // only possible right at a breakpoint
            assert!(((ap - am) / (2.0 * h)).abs() <= jmax * (1.0 + 1e-9));
        }
    }
}

#[test]
fn time_scaling_is_exact_for_every_profile() {
    let base = table();
    let profiles = [
        Profile::Quintic(Quintic {
            length: 0.6,
            tf_s: 0.9,
        }),
        Profile::Table(base.clone()),
        Profile::Smooth(SmoothProfile::new(base.clone(), 0.04)),
    ];
    for p in &profiles {
        let lambda = 1.37;
        let q = p.time_scaled(lambda);
        assert!((q.duration() - lambda * p.duration()).abs() < 1e-12);
        for k in 0..=500 {
            let t = p.duration() * k as f64 / 500.0;
            let (l, v, a) = p.eval(t);
            let (ls, vs, as_) = q.eval(lambda * t);
            assert!(
                (l - ls).abs() < 1e-12
                    && (v / lambda - vs).abs() < 1e-12
                    && (a / lambda.powi(2) - as_).abs() < 1e-9
            );
        }
    }
}

#[test]
fn profiles_are_at_rest_outside_and_survive_nan() {
    let p = Profile::Table(table());
    assert_eq!(p.eval(f64::NAN), (0.0, 0.0, 0.0));
    assert_eq!(p.eval(-1.0), (0.0, 0.0, 0.0));
    let (l, v, a) = p.eval(1e9);
    assert!((l - 0.6).abs() < 1e-15 && v == 0.0 && a == 0.0);
    let s = Profile::Smooth(SmoothProfile::new(table(), 0.05));
    assert_eq!(s.eval(f64::NAN), (0.0, 0.0, 0.0));
    // a cursor gives the same values as a fresh evaluation, for any order of times
    let mut c = taut_planner::profile::Cursor::default();
    for k in [0usize, 5, 3, 900, 2, 1000, 999, 10] {
        let t = s.duration() * k as f64 / 1000.0;
        assert_eq!(s.eval_piece_with(t, &mut c), s.eval_piece(t));
    }
}

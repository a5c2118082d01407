//! Quintic identities of docs/model.md section 4, checked by sampling and finite differences.

use taut_planner::prelude::*;

#[test]
fn boundary_conditions_peaks_and_derivatives() {
    let q = Quintic {
        length: 0.67,
        tf_s: 0.95,
    };
    let (l0, v0, a0) = q.eval(1e-12);
    let (l1, v1, a1) = q.eval(q.tf_s - 1e-12);
    assert!(l0.abs() < 1e-12 && v0.abs() < 1e-9 && a0.abs() < 1e-9);
    assert!((l1 - q.length).abs() < 1e-12 && v1.abs() < 1e-9 && a1.abs() < 1e-9);
    // closed forms of the coefficients: l = b3 t^3 + b4 t^4 + b5 t^5
    let (b3, b4, b5) = (
        10.0 * q.length / q.tf_s.powi(3),
        -15.0 * q.length / q.tf_s.powi(4),
        6.0 * q.length / q.tf_s.powi(5),
    );
    let n = 20_000;
    let (mut vmax, mut amax, mut tv) = (0.0f64, 0.0f64, 0.0);
    for k in 0..=n {
        let t = q.tf_s * k as f64 / n as f64;
        let (l, v, a) = q.eval(t);
        assert!((l - (b3 * t.powi(3) + b4 * t.powi(4) + b5 * t.powi(5))).abs() < 1e-12);
        // symmetry about tf/2: l(tf - t) = L - l(t)
        assert!((q.eval(q.tf_s - t).0 - (q.length - l)).abs() < 1e-12);
        if v > vmax {
            vmax = v;
            tv = t;
        }
        amax = amax.max(a.abs());
        if t > 1e-3 && t < q.tf_s - 1e-3 {
            let h = 1e-6;
            assert!((v - (q.eval(t + h).0 - q.eval(t - h).0) / (2.0 * h)).abs() < 1e-6);
            assert!((a - (q.eval(t + h).1 - q.eval(t - h).1) / (2.0 * h)).abs() < 1e-5);
            assert!((q.jerk(t) - (q.eval(t + h).2 - q.eval(t - h).2) / (2.0 * h)).abs() < 1e-3);
        }
    }
    assert!((vmax - q.peak_speed()).abs() < 1e-6 * vmax);
    assert!((tv - q.tf_s / 2.0).abs() < 1e-3);
    assert!((amax - q.peak_acceleration()).abs() < 1e-5 * amax);
}

#[test]
fn min_time_meets_the_binding_limit_exactly() {
    let (tf, b) = Quintic::min_time(0.6, 4.0, 1.5);
    let q = Quintic {
        length: 0.6,
        tf_s: tf,
    };
    assert_eq!(b, Binding::Acceleration);
    assert!((q.peak_acceleration() - 4.0).abs() < 1e-12 && q.peak_speed() <= 1.5);
    let (tf, b) = Quintic::min_time(0.6, 400.0, 0.5);
    let q = Quintic {
        length: 0.6,
        tf_s: tf,
    };
    assert_eq!(b, Binding::Velocity);
    assert!((q.peak_speed() - 0.5).abs() < 1e-12 && q.peak_acceleration() <= 400.0);
}

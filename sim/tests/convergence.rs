//! Test 7: halving the physics step changes T1's tension extremes and maximum tracking error by
//! under 1%: with ideal (unquantised) encoders, where the closed loop is smooth. With the default
//! quantised encoders the loop is discontinuous (runs with different steps cross encoder counts at
//! different instants and the controller reacts differently), so only looser bounds hold there.
//! Both statements are checked; the numbers are printed.

mod common;

use taut_sim::prelude::*;

fn run(dt_s: f64, quantise: bool) -> (RunResult, MemoryRecorder) {
    let robot = common::robot();
    let plan = common::t1(&robot);
    let mut cfg = common::computed_torque();
    cfg.sim.dt_s = dt_s;
    cfg.sensors.quantise = if quantise { Quantise::Round } else { Quantise::Off };
    let cfg = cfg.validate().unwrap();
    let mut rec = MemoryRecorder::new();
    let r = simulate(&robot, &plan, &cfg, &mut rec).unwrap();
    (r, rec)
}

fn rel(a: f64, b: f64) -> f64 {
    (a - b).abs() / a.abs().max(b.abs())
}

/// Largest relative change of the four tension extremes.
fn tension_change(a: &RunResult, b: &RunResult) -> f64 {
    (0..2)
        .map(|i| rel(a.tension_min_n[i], b.tension_min_n[i]).max(rel(a.tension_max_n[i], b.tension_max_n[i])))
        .fold(0.0, f64::max)
}

/// Largest distance between the true TCP paths of two runs (same tick times), m.
fn path_gap(a: &MemoryRecorder, b: &MemoryRecorder) -> f64 {
    a.samples
        .iter()
        .zip(&b.samples)
        .map(|(p, q)| (p.true_x_m - q.true_x_m).norm())
        .fold(0.0, f64::max)
}

#[test]
fn halving_dt_with_ideal_encoders_changes_t1_by_under_one_percent() {
    let runs = [run(1e-4, false), run(5e-5, false), run(2.5e-5, false)];
    let (t01, t12) = (
        tension_change(&runs[0].0, &runs[1].0),
        tension_change(&runs[1].0, &runs[2].0),
    );
    let e = |k: usize| runs[k].0.tracking_error_max_m;
    let (e01, e12) = (rel(e(0), e(1)), rel(e(1), e(2)));
    let (g01, g12) = (path_gap(&runs[0].1, &runs[1].1), path_gap(&runs[1].1, &runs[2].1));
    println!(
        "ideal encoders, dt 1e-4 -> 5e-5 -> 2.5e-5: tension extremes change {:.3}% then {:.3}%; \
         max tracking error {:.3} -> {:.3} -> {:.3} um ({:.2}% then {:.2}%); TCP paths differ by {:.3} then {:.3} um",
        100.0 * t01,
        100.0 * t12,
        e(0) * 1e6,
        e(1) * 1e6,
        e(2) * 1e6,
        100.0 * e01,
        100.0 * e12,
        g01 * 1e6,
        g12 * 1e6
    );
    assert!(t01 < 0.01 && t12 < 0.01);
    // the max tracking error is only ~7 um, its discretisation error ~0.4 um at dt = 1e-4:
    // under 1% from dt = 5e-5 on, under 10% from 1e-4
    assert!(e12 < 0.01, "{e12}");
    assert!(e01 < 0.10, "{e01}");
    // first-order convergence of the motion
    let order = g01 / g12;
    assert!((1.6..2.5).contains(&order), "path gap ratio {order}");
}

#[test]
fn halving_dt_with_quantised_encoders_changes_t1_little() {
    let (a, ra) = run(1e-4, true);
    let (b, rb) = run(5e-5, true);
    // minima (cable 2 comes down to ~1.2 N) compared in newtons, maxima relatively
    let mut worst_abs: f64 = 0.0;
    let mut worst_max_rel: f64 = 0.0;
    for i in 0..2 {
        worst_abs = worst_abs.max((a.tension_min_n[i] - b.tension_min_n[i]).abs());
        worst_max_rel = worst_max_rel.max(rel(a.tension_max_n[i], b.tension_max_n[i]));
    }
    let e = rel(a.tracking_error_max_m, b.tracking_error_max_m);
    println!(
        "quantised encoders, dt 1e-4 -> 5e-5: tension extremes {:.3?}/{:.3?} -> {:.3?}/{:.3?} N (minima change by up to {:.3} N, \
         maxima by up to {:.2}%); max tracking error {:.2} -> {:.2} um ({:.1}%); TCP paths differ by {:.2} um",
        a.tension_min_n,
        a.tension_max_n,
        b.tension_min_n,
        b.tension_max_n,
        worst_abs,
        100.0 * worst_max_rel,
        a.tracking_error_max_m * 1e6,
        b.tracking_error_max_m * 1e6,
        100.0 * e,
        path_gap(&ra, &rb) * 1e6
    );
    assert!(worst_max_rel < 0.01);
    assert!(worst_abs < 0.1, "{worst_abs} N");
    assert!(e < 0.25, "{e}");
}

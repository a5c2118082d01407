//! T1's time-optimal timing against a brute-force integration of the maximum-velocity problem,
//! written independently of the planner's constraint rows: at every point of a 20x finer grid the
//! admissible path accelerations come from `Robot::tensions` itself (the tension is affine in the
//! path acceleration at given position and speed), the forward curve integrates the largest one,
//! the backward curve the smallest, and the profile is the minimum of the two and the speed limit.

mod common;
use common::*;
use taut_planner::prelude::*;
use taut_robot::Robot;

/// `[u_min, u_max]` keeping both tensions in `[0, 200]` N at path coordinate `s` and speed^2 `x`,
/// or `None` if empty.
fn accel_range(r: &Robot, path: &PathSpec, s: f64, x: f64) -> Option<(f64, f64)> {
    let pp = path.at(s);
    let v = x.max(0.0).sqrt();
    let xd = pp.dx * v;
    let tau0 = r.tensions(pp.x, xd, pp.ddx * x).ok()?;
    let tau1 = r.tensions(pp.x, xd, pp.ddx * x + pp.dx).ok()? - &tau0;
    let (mut lo, mut hi) = (f64::NEG_INFINITY, f64::INFINITY);
    for i in 0..2 {
        let (a, b) = ((0.0 - tau0[i]) / tau1[i], (200.0 - tau0[i]) / tau1[i]);
        let (a, b) = if tau1[i] > 0.0 { (a, b) } else { (b, a) };
        lo = lo.max(a);
        hi = hi.min(b);
    }
    (lo <= hi).then_some((lo, hi))
}

#[test]
fn t1_time_optimal_matches_brute_force_integration() {
    let r = robot();
    let mut req = t1();
    req.settings.timing = TimingMethod::TimeOptimal;
    req.settings.motor_torque_limits = false; // the brute force sees tensions and speed only
    let p = plan(&r, &req).unwrap();
    let v_max = 1.5f64;
    let n = 20 * (req.settings.grid_points - 1) + 1;
    let len = p.length;
    let h = len / (n - 1) as f64;
    let s: Vec<f64> = (0..n).map(|j| len * j as f64 / (n - 1) as f64).collect();
    // forward with the largest acceleration, capped by the speed limit
    let mut fwd = vec![f64::INFINITY; n];
    fwd[0] = 0.0;
    for j in 0..n - 1 {
        match accel_range(&r, &req.path, s[j], fwd[j]) {
            Some((_, hi)) => fwd[j + 1] = (fwd[j] + 2.0 * h * hi).min(v_max * v_max),
            None => break, // above the maximum velocity curve: the backward curve takes over
        }
    }
    // backward with the largest deceleration
    let mut bwd = vec![f64::INFINITY; n];
    bwd[n - 1] = 0.0;
    for j in (0..n - 1).rev() {
        match accel_range(&r, &req.path, s[j + 1], bwd[j + 1]) {
            Some((lo, _)) => bwd[j] = (bwd[j + 1] - 2.0 * h * lo).min(v_max * v_max),
            None => break,
        }
    }
    let x: Vec<f64> = (0..n).map(|j| fwd[j].min(bwd[j])).collect();
    assert!(
        x.iter().all(|v| v.is_finite()),
        "forward and backward curves must overlap"
    );
    // the profile is admissible: every step's acceleration is inside the range at its start, up to
    // the backward Euler step (which takes the range at the step's end), and coasting at the limit
    // is allowed
    let mut worst = 0.0f64;
    for j in 0..n - 1 {
        let u = (x[j + 1] - x[j]) / (2.0 * h);
        let (lo, hi) = accel_range(&r, &req.path, s[j], x[j]).expect("on or below the MVC");
        worst = worst.max((lo - u).max(u - hi) / (hi - lo));
    }
    println!("largest step outside its acceleration range: {worst:.2e} of the range");
    assert!(worst < 1e-9, "{worst}");
    let tf_bf: f64 = (0..n - 1)
        .map(|j| 2.0 * h / (x[j].sqrt() + x[j + 1].sqrt()))
        .sum();
    let rel = (p.tf_s - tf_bf).abs() / tf_bf;
    println!(
        "T1 time-optimal: TOPP-RA on {} points {:.6} s, brute force on {} points {:.6} s, relative difference {:.2e}",
        req.settings.grid_points, p.tf_s, n, tf_bf, rel
    );
    // both are first-order (Euler) or better near the switches: they agree within 0.1 %
    assert!(rel < 1e-3, "{} vs {}", p.tf_s, tf_bf);
    // and the speed profiles agree along the path (mean over the fine grid)
    let mut mean = 0.0;
    for j in 0..n {
        // the planner's speed at s_j: linear interpolation of x between its grid points is exact
        let (l_tab, ld_tab) = match &p.profile {
            Profile::Table(tp) => (&tp.l, &tp.ld),
            other => panic!("{other:?}"),
        };
        let k = l_tab.partition_point(|&l| l <= s[j]).clamp(1, l_tab.len() - 1) - 1;
        let w = (s[j] - l_tab[k]) / (l_tab[k + 1] - l_tab[k]);
        let xp = (1.0 - w) * ld_tab[k].powi(2) + w * ld_tab[k + 1].powi(2);
        mean += (xp.sqrt() - x[j].sqrt()).abs() / n as f64;
    }
    println!("mean |speed difference| {mean:.2e} m/s");
    assert!(mean < 2e-3 * v_max, "{mean}");
}

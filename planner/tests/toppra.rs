//! The generic TOPP-RA core against closed forms: a point mass with constant bounds
//! `|sdd| <= A`, `sd <= V` is timed bang-coast-bang, whose minimum time is known exactly.

use taut_planner::profile::TableProfile;
use taut_planner::toppra::{solve, Discretization, LinearConstraint, Problem};

/// `|u| <= a_max` at every point of an `n`-point grid on `[0, len]`, `x <= v_max^2`.
fn point_mass(n: usize, len: f64, a_max: f64, v_max: f64, d: Discretization) -> Problem {
    let mut p = Problem::new(d);
    for k in 0..n {
        p.push_point(len * k as f64 / (n - 1) as f64, v_max * v_max);
        p.push_constraint(LinearConstraint {
            a: 1.0,
            b: 0.0,
            c: 0.0,
            lo: -a_max,
            hi: a_max,
            tag: 0,
        });
    }
    p
}

/// Minimum time from speed `v0` to `v1` over `len` with `|a| <= a_max`, `v <= v_max`.
fn bang_coast_bang(len: f64, a_max: f64, v_max: f64, v0: f64, v1: f64) -> f64 {
    let d_acc = (v_max * v_max - v0 * v0) / (2.0 * a_max);
    let d_dec = (v_max * v_max - v1 * v1) / (2.0 * a_max);
    if d_acc + d_dec <= len {
        (v_max - v0) / a_max + (v_max - v1) / a_max + (len - d_acc - d_dec) / v_max
    } else {
        // triangular: peak speed from v_p^2 = (2 a len + v0^2 + v1^2) / 2
        let vp = ((2.0 * a_max * len + v0 * v0 + v1 * v1) / 2.0).sqrt();
        (vp - v0) / a_max + (vp - v1) / a_max
    }
}

fn duration(p: &Problem, x: &[f64]) -> f64 {
    let ld: Vec<f64> = x.iter().map(|v| v.sqrt()).collect();
    let tp = TableProfile::from_speeds(p.s().to_vec(), ld);
    // TableProfile::from_speeds takes dt = 2 ds / (v_k + v_k+1), which is infinite between two
    // rests; the problems here never rest inside
    tp.duration()
}

#[test]
fn bang_coast_bang_minimum_time_converges_at_least_at_first_order() {
    let (len, a_max, v_max) = (1.0, 2.3, 0.77);
    let exact = bang_coast_bang(len, a_max, v_max, 0.0, 0.0);
    let mut pts = Vec::new();
    for n in [50, 100, 200, 400, 800, 1600, 3200, 6400] {
        let p = point_mass(n, len, a_max, v_max, Discretization::Interpolation);
        let sol = solve(&p, 0.0, 0.0).unwrap();
        let tf = duration(&p, &sol.x);
        let err = tf - exact;
        println!(
            "N = {n:5}: tf = {tf:.8} s, exact {exact:.8} s, error {err:.3e} s, N x error {:.4}",
            n as f64 * err
        );
        // the grid solution is slower (a switch inside an interval is smeared over it), never faster
        assert!(err >= -1e-12, "{n}: {err}");
        // the speeds at the grid points are exact: x(s) = min(2 A s, V^2, 2 A (L - s))
        for (k, &s) in p.s().iter().enumerate() {
            let x = (2.0 * a_max * s).min(v_max * v_max).min(2.0 * a_max * (len - s));
            assert!(
                (sol.x[k] - x).abs() < 1e-12,
                "{n} at s = {s}: {} vs {x}",
                sol.x[k]
            );
        }
        pts.push(((n as f64).ln(), err.ln()));
    }
    // least-squares slope of log(error) against log(N): first order
    let m = pts.len() as f64;
    let (sx, sy) = pts.iter().fold((0.0, 0.0), |a, p| (a.0 + p.0, a.1 + p.1));
    let (mx, my) = (sx / m, sy / m);
    let slope = pts.iter().map(|p| (p.0 - mx) * (p.1 - my)).sum::<f64>()
        / pts.iter().map(|p| (p.0 - mx).powi(2)).sum::<f64>();
    // Only the interval holding a switch (accelerate -> coast -> brake) is wrong, and there the
    // speed changes by O(ds) only, so its time error is O(ds^2): about second order overall (the
    // error jumps with where the switch falls inside its interval).
    println!("convergence order {:.3}", -slope);
    assert!(slope < -0.9, "slope {slope}: not even first order");
    // and the last error is small in absolute terms
    assert!(pts.last().unwrap().1.exp() < 1e-4 * exact);
}

#[test]
fn triangular_profile_and_nonzero_boundary_speeds() {
    // V never reached: tf = 2 sqrt(L / A)
    let p = point_mass(2001, 0.5, 3.0, 10.0, Discretization::Interpolation);
    let sol = solve(&p, 0.0, 0.0).unwrap();
    let exact = 2.0 * (0.5f64 / 3.0).sqrt();
    assert!((duration(&p, &sol.x) - exact).abs() < 1e-3 * exact);
    // from 0.4 to 0.2 (speeds), both schemes, against the closed form
    for d in [Discretization::Interpolation, Discretization::Collocation] {
        let p = point_mass(4001, 1.0, 2.0, 0.9, d);
        let sol = solve(&p, 0.16, 0.04).unwrap();
        let exact = bang_coast_bang(1.0, 2.0, 0.9, 0.4, 0.2);
        let tf = duration(&p, &sol.x);
        assert!((tf - exact).abs() < 1e-3 * exact, "{d:?}: {tf} vs {exact}");
        assert!((sol.x[0] - 0.16).abs() < 1e-15 && (sol.x.last().unwrap() - 0.04).abs() < 1e-12);
    }
}

#[test]
fn impossible_boundary_speeds_are_reported() {
    use taut_planner::toppra::Infeasibility;
    // from 1 m/s one cannot stop within 0.1 m at 2 m/s^2 (needs 0.25 m)
    let p = point_mass(101, 0.1, 2.0, 5.0, Discretization::Interpolation);
    match solve(&p, 1.0, 0.0) {
        Err(Infeasibility::Start { x_start, hi, .. }) => {
            assert_eq!(x_start, 1.0);
            // the largest start: v^2 = 2 A L = 0.4
            assert!((hi - 0.4).abs() < 1e-9, "{hi}");
        }
        other => panic!("{other:?}"),
    }
    assert!(matches!(solve(&p, 0.0, 30.0), Err(Infeasibility::End { .. })));
}

#[test]
fn speed_dependent_constraint_matches_its_ode() {
    // u <= A - c x (drag-like), u >= -A: accelerating, x' = 2 (A - c x) gives
    // x(s) = (A/c) (1 - exp(-2 c s)); braking at -A from the end. The forward branch is compared
    // with the ODE solution at every grid point of the acceleration phase.
    let (a_max, c, len, n) = (3.0, 2.0, 2.0, 4001);
    let mut p = Problem::new(Discretization::Collocation);
    for k in 0..n {
        p.push_point(len * k as f64 / (n - 1) as f64, f64::INFINITY);
        p.push_constraint(LinearConstraint {
            a: 1.0,
            b: c,
            c: 0.0,
            lo: f64::NEG_INFINITY,
            hi: a_max,
            tag: 0,
        });
        p.push_constraint(LinearConstraint {
            a: 1.0,
            b: 0.0,
            c: 0.0,
            lo: -a_max,
            hi: f64::INFINITY,
            tag: 1,
        });
    }
    let sol = solve(&p, 0.0, 0.0).unwrap();
    let mut checked = 0;
    for (k, &s) in p.s().iter().enumerate() {
        let ode = a_max / c * (1.0 - (-2.0 * c * s).exp());
        let brake = 2.0 * a_max * (len - s);
        if ode < brake * 0.99 {
            // explicit Euler on the grid: first order in ds
            assert!(
                (sol.x[k] - ode).abs() < 2e-3 * (a_max / c),
                "s = {s}: {} vs {ode}",
                sol.x[k]
            );
            checked += 1;
        }
    }
    assert!(checked > n / 2);
}

//! Time-optimal and smooth timings of the paper's T1 and T2, checked by evaluations independent of
//! the planner: tensions from `Robot::tensions` (the robot crate's eq. 3) at off-grid times, motor
//! torques from finite differences of the pulley angle.

mod common;
use common::*;
use taut_planner::prelude::*;
use taut_robot::Robot;

/// Tension extremes from `Robot::tensions` at `n` times on an irrational stride (falling between
/// the verification's samples).
fn tension_extremes(r: &Robot, p: &Plan, n: usize) -> ([f64; 2], [f64; 2]) {
    let mut lo = [f64::INFINITY; 2];
    let mut hi = [f64::NEG_INFINITY; 2];
    for k in 0..n {
        let t = p.tf_s * ((k as f64 * 0.618_033_988_749_895 + 0.123) % 1.0);
        let s = p.sample(t);
        let tau = r.tensions(s.x, s.xd, s.xdd).unwrap();
        for i in 0..2 {
            lo[i] = lo[i].min(tau[i]);
            hi[i] = hi[i].max(tau[i]);
        }
    }
    (lo, hi)
}

/// Motor torque `u_i = J_i betadd_i + cv_i betad_i + r_i tau_i` with `beta_i = -l_i / r_i` and its
/// rates by central differences of `l_i(t) = |A_i - x(t)|` (h = 1e-5 s).
fn torque_fd(r: &Robot, p: &Plan, t: f64) -> [f64; 2] {
    let h = 1e-5;
    let len = |t: f64| r.cables(p.sample(t).x).length_m;
    let (l0, l1, l2) = (len(t - h), len(t), len(t + h));
    let s = p.sample(t);
    let tau = r.tensions(s.x, s.xd, s.xdd).unwrap();
    let mut u = [0.0; 2];
    for i in 0..2 {
        let c = &r.params.cables[i];
        let rr = c.pulley_radius_m;
        let bd = -(l2[i] - l0[i]) / (2.0 * h) / rr;
        let bdd = -(l2[i] - 2.0 * l1[i] + l0[i]) / (h * h) / rr;
        u[i] = c.pulley_inertia_kgm2 * bdd + c.pulley_damping_nms * bd + rr * tau[i];
    }
    u
}

fn with_timing(mut req: PlanRequest, timing: TimingMethod) -> PlanRequest {
    req.settings.timing = timing;
    req
}

#[test]
fn t1_and_t2_all_timings_stay_in_bounds_and_are_ordered() {
    let r = robot();
    for (name, req) in [("T1", t1()), ("T2", t2())] {
        let c = plan_all(&r, &req);
        let q = c.quintic.as_ref().unwrap();
        let o = c.time_optimal.as_ref().unwrap();
        let s = c.smooth.as_ref().unwrap();
        println!(
            "{name}: tf quintic {:.4} s ({}), time-optimal {:.4} s ({}), smooth {:.4} s ({}, window {:.4} s, jerk <= {:.0})",
            q.tf_s,
            q.binding,
            o.tf_s,
            o.binding,
            s.tf_s,
            s.binding,
            match &s.profile {
                Profile::Smooth(sp) => sp.window_s,
                _ => f64::NAN,
            },
            s.jerk_max()
        );
        for a in &o.active_limits {
            println!(
                "    time-optimal: {} on l in [{:.4}, {:.4}]",
                a.limit, a.l_from, a.l_to
            );
        }
        assert!(
            o.tf_s < q.tf_s,
            "{name}: time-optimal {} vs quintic {}",
            o.tf_s,
            q.tf_s
        );
        assert!(
            o.tf_s <= s.tf_s && s.tf_s < q.tf_s,
            "{name}: smooth {} not between {} and {}",
            s.tf_s,
            o.tf_s,
            q.tf_s
        );
        for p in [o, s] {
            assert!(p.verification.ok);
            assert!(p.verification.samples >= 10 * p.grid.len());
            let (lo, hi) = tension_extremes(&r, p, 60_000);
            println!(
                "    {}: independent tensions cable 1 [{:.4}, {:.4}] N, cable 2 [{:.4}, {:.4}] N; torques {:.3} {:.3} N m",
                p.request.settings.timing,
                lo[0],
                hi[0],
                lo[1],
                hi[1],
                p.verification.torque_max_abs_nm[0],
                p.verification.torque_max_abs_nm[1]
            );
            for i in 0..2 {
                // off the verification's samples too (up to round-off)
                assert!(
                    lo[i] >= -1e-9 && hi[i] <= 200.0 + 1e-9,
                    "{name} cable {}: [{}, {}]",
                    i + 1,
                    lo[i],
                    hi[i]
                );
            }
        }
        // the time-optimal profile uses the bounds: some cable reaches (nearly) 0 and 200 N
        let v = &o.verification;
        let min = v.tension_min_n[0].min(v.tension_min_n[1]);
        let max = v.tension_max_n[0].max(v.tension_max_n[1]);
        assert!(min < 0.5 && max > 170.0, "{name}: [{min}, {max}]");
    }
}

#[test]
fn t1_time_optimal_binds_cable_2_at_the_end_and_the_speed_limit() {
    let r = robot();
    let p = plan(&r, &with_timing(t1(), TimingMethod::TimeOptimal)).unwrap();
    // the paper: cable 2 nearly slack decelerating at the end of the upward line
    let slack = p
        .active_limits
        .iter()
        .find(|a| a.limit == Limit::TensionMin { cable: 2 })
        .expect("cable 2 at tension_min somewhere");
    assert!((slack.l_to - p.length).abs() < 1e-9 && slack.l_from > 0.5 * p.length);
    assert!(p.active_limits.iter().any(|a| a.limit == Limit::Speed));
    // the peak speed is the limit
    let peak = (0..2000)
        .map(|k| p.sample(p.tf_s * k as f64 / 1999.0).ld)
        .fold(0.0, f64::max);
    assert!(peak <= 1.5 * (1.0 + 1e-9) && peak > 1.5 * (1.0 - 1e-6), "{peak}");
}

#[test]
fn motor_torques_match_finite_differences_of_the_pulley_model() {
    let r = robot();
    for req in [t1(), t2()] {
        let p = plan(&r, &with_timing(req, TimingMethod::Smooth)).unwrap();
        let mut worst = [0.0f64; 2];
        for k in 1..400 {
            let t = p.tf_s * k as f64 / 400.0 + 1.234e-4;
            let u = torque_fd(&r, &p, t);
            for (w, ui) in worst.iter_mut().zip(u) {
                *w = w.max(ui.abs());
            }
        }
        for (i, (w, dense)) in worst.iter().zip(p.verification.torque_max_abs_nm).enumerate() {
            // finite differences on 400 samples can only find less than the dense maximum
            assert!(
                w <= &(dense * (1.0 + 1e-3) + 1e-6),
                "motor {}: {w} vs {dense}",
                i + 1
            );
            assert!(*w > 0.9 * dense);
        }
    }
}

#[test]
fn torque_limits_bind_when_the_motors_are_weak() {
    // motors of 6 N m: r tau alone reaches 7.65 N m at 200 N, so the torque limit binds first
    let mut r = robot();
    for c in &mut r.params.cables {
        c.motor_torque_max_nm = 6.0;
    }
    let strong = plan(&robot(), &with_timing(t1(), TimingMethod::TimeOptimal)).unwrap();
    let p = plan(&r, &with_timing(t1(), TimingMethod::TimeOptimal)).unwrap();
    assert!(p
        .active_limits
        .iter()
        .any(|a| matches!(a.limit, Limit::TorqueMax { .. } | Limit::TorqueMin { .. })));
    assert!(p.tf_s > strong.tf_s, "{} vs {}", p.tf_s, strong.tf_s);
    assert!(p.verification.torque_checked);
    for i in 0..2 {
        assert!(p.verification.torque_max_abs_nm[i] <= 6.0 * (1.0 + 1e-9));
    }
    // and independently, by finite differences of the pulley angle, off the verification's samples
    let mut worst = 0.0f64;
    for k in 1..3000 {
        let t = p.tf_s * ((k as f64 * 0.618_033_988_749_895) % 1.0);
        if t < 1e-4 || t > p.tf_s - 1e-4 {
            continue;
        }
        let u = torque_fd(&r, &p, t);
        worst = worst.max(u[0].abs()).max(u[1].abs());
    }
    println!(
        "weak motors: tf {:.4} s (strong {:.4} s), peak torque by finite differences {:.4} N m",
        p.tf_s, strong.tf_s, worst
    );
    // central differences straddling an acceleration jump blur it, never exceed the one-sided limits
    assert!(worst <= 6.0 * (1.0 + 1e-3), "{worst}");
}

#[test]
fn without_torque_limits_only_tensions_decide() {
    let r = robot();
    let mut req = with_timing(t1(), TimingMethod::TimeOptimal);
    req.settings.motor_torque_limits = false;
    let free = plan(&r, &req).unwrap();
    let with = plan(&r, &with_timing(t1(), TimingMethod::TimeOptimal)).unwrap();
    assert!(!free.verification.torque_checked);
    // the reference motors never bind on T1 (torques below 10 N m), so both agree closely; the
    // viscous envelope makes the torque-limited one at most marginally slower
    assert!(free.tf_s <= with.tf_s + 1e-9 && with.tf_s < free.tf_s * (1.0 + 1e-6));
}

#[test]
fn acceleration_limit_gives_the_closed_form_on_a_slow_line() {
    // with a low acceleration limit and speed limit nothing else binds: bang-coast-bang
    let r = robot();
    let mut req = with_timing(t1(), TimingMethod::TimeOptimal);
    req.settings.acceleration_limit = Some(2.0);
    req.speed_limit = SpeedLimit::Value(0.5);
    let p = plan(&r, &req).unwrap();
    let (l, a, v) = (p.length, 2.0, 0.5);
    let exact = l / v + v / a;
    assert!((p.tf_s - exact).abs() < 2e-3 * exact, "{} vs {}", p.tf_s, exact);
    assert!(p.binding == Binding::Velocity || p.binding == Binding::Acceleration);
    // quintic with the same acceleration limit: peak acceleration 10 L/(sqrt 3 tf^2) <= 2
    req.settings.timing = TimingMethod::Quintic;
    let q = plan(&r, &req).unwrap();
    let peak = 10.0 * q.length / (3f64.sqrt() * q.tf_s * q.tf_s);
    assert!(peak <= 2.0 * (1.0 + 1e-12));
}

#[test]
fn repair_slows_down_by_the_smallest_passing_scale() {
    // the moving average of the time-optimal T1 breaks the tension bounds slightly: repaired
    let r = robot();
    let req = with_timing(t1(), TimingMethod::Smooth);
    let p = plan(&r, &req).unwrap();
    println!("smooth T1: repair time scale {}", p.repair_time_scale);
    assert!(p.repair_time_scale > 1.0 && p.repair_time_scale < 1.01);
    assert!(p.verification.ok);
    let opts = taut_planner::verify::VerifyOptions {
        samples: p.verification.samples,
        // the bounds the plan was made for: narrowed by the smooth timing's margin
        bounds: p.request.bounds,
        torque: true,
        margin_n: 0.0,
        speed_limit: None,
    };
    assert_eq!(
        p.request.bounds.min_n(),
        req.bounds.min_n() + req.settings.smooth_tension_margin_n
    );
    let model = taut_planner::fastmodel::FastModel::new(&r);
    let raw = p.profile.time_scaled(1.0 / p.repair_time_scale);
    assert!(!taut_planner::verify::verify_with(&model, &req.path, &raw, &opts).ok);
    // the repaired plan keeps the samples and the bounds between them inside; 1e-4 faster does not
    assert!(p.verification.between_ok());
    let faster = raw.time_scaled(p.repair_time_scale * (1.0 - 1e-4));
    let v = taut_planner::verify::verify_with(&model, &req.path, &faster, &opts);
    assert!(!(v.ok && v.between_ok()));
}

#[test]
fn coarse_grids_stay_feasible_and_converge_from_above() {
    // the interpolation scheme imposes every bound at both ends of each interval, so even coarse
    // grids give feasible (slower) plans, and refining only lowers tf
    let r = robot();
    let mut last = f64::INFINITY;
    for n in [12, 50, 200, 1000, 4000] {
        let mut req = with_timing(t1(), TimingMethod::TimeOptimal);
        req.settings.grid_points = n;
        let p = plan(&r, &req).unwrap();
        let (lo, hi) = tension_extremes(&r, &p, 40_000);
        assert!(lo[0].min(lo[1]) >= -1e-9 && hi[0].max(hi[1]) <= 200.0 + 1e-9);
        println!("grid {n:5}: tf {:.5} s, repair {}", p.tf_s, p.repair_time_scale);
        assert!(p.tf_s <= last * (1.0 + 1e-6), "{n}: {} after {last}", p.tf_s);
        last = p.tf_s;
    }
}

#[test]
fn time_scale_below_one_is_a_violation_for_every_timing() {
    let r = robot();
    for timing in TimingMethod::ALL {
        let mut req = with_timing(t1(), timing);
        req.settings.time_scale = 0.9;
        match plan(&r, &req) {
            Err(PlanError::Violation { hint, .. }) => assert!(hint.contains("time_scale")),
            other => panic!("{timing}: {other:?}"),
        }
        req.settings.time_scale = 1.25;
        let p = plan(&r, &req).unwrap();
        assert!((p.tf_s - 1.25 * p.tf_min_s).abs() < 1e-9 * p.tf_s);
    }
}

#[test]
fn smooth_jerk_limit_is_respected_and_costs_time() {
    let r = robot();
    let mut req = with_timing(t1(), TimingMethod::Smooth);
    let free = plan(&r, &req).unwrap();
    req.settings.jerk_limit = Some(200.0);
    let p = plan(&r, &req).unwrap();
    assert!(p.jerk_max() <= 200.0 * (1.0 + 1e-9), "{}", p.jerk_max());
    assert!(p.tf_s > free.tf_s);
    // the jerk by finite differences of the acceleration, off the profile's breakpoints
    let h = 1e-6;
    for k in 1..500 {
        let t = p.tf_s * ((k as f64 * 0.618_033_988_749_895) % 1.0);
        let j = (p.profile.eval(t + h).2 - p.profile.eval(t - h).2) / (2.0 * h);
        assert!(j.abs() <= 200.0 * (1.0 + 1e-6), "{j} at {t}");
    }
}

#[test]
fn auto_speed_limit_means_no_explicit_limit_for_time_optimal() {
    let r = robot();
    let mut req = with_timing(t1(), TimingMethod::TimeOptimal);
    let limited = plan(&r, &req).unwrap();
    req.speed_limit = SpeedLimit::Auto;
    let free = plan(&r, &req).unwrap();
    assert!(!free.active_limits.iter().any(|a| a.limit == Limit::Speed));
    assert!(free.tf_s < limited.tf_s);
    // the reported ld_lim is the plan's peak speed
    let peak = (0..=20_000)
        .map(|k| free.sample(free.tf_s * k as f64 / 20_000.0).ld)
        .fold(0.0, f64::max);
    assert!(
        (free.ld_lim - peak).abs() < 1e-3 * peak,
        "{} vs {peak}",
        free.ld_lim
    );
    println!(
        "T1 time-optimal without a speed limit: tf {:.4} s, peak {:.3} m/s ({})",
        free.tf_s, peak, free.binding
    );
    // and it still beats the quintic at its own automatic limit
    req.settings.timing = TimingMethod::Quintic;
    let q = plan(&r, &req).unwrap();
    assert!(free.tf_s < q.tf_s);
}

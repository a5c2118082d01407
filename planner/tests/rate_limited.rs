//! The rate-limited timing (`|dT_i/dt| <= R`), checked by independent routes: the closed-form
//! jerk-limited (double-S) minimum time, the rigid time-optimal plan, finite differences of
//! tensions from the robot crate's model, and copp's own interval-time map.

mod common;
use common::*;
use copp::solver::topp3_lp::s_to_t_topp3;
use taut_planner::prelude::*;
use taut_planner::profile::JerkProfile;
use taut_planner::rate_limited::{
    rate_grid, solve_topp3, RateOptions, SecondOrderRow, ThirdOrderRow, Topp3Rows, RATE_TOLERANCE,
};
use taut_planner::settings::TensionRateLimit;

fn with_rate(mut req: PlanRequest, rate: f64, margin_n: f64, grid: Option<usize>) -> PlanRequest {
    req.settings.timing = TimingMethod::RateLimited;
    req.settings.tension_rate_max_n_per_s = Some(TensionRateLimit::Value(rate));
    req.settings.smooth_tension_margin_n = margin_n;
    req.settings.rate_grid_points = grid;
    req
}

fn rigid(mut req: PlanRequest) -> f64 {
    req.settings.timing = TimingMethod::TimeOptimal;
    plan(&robot(), &req).unwrap().tf_s
}

/// One cable with constant coefficients on a straight path: `T = m sdd + g` and
/// `dT/dt = m sddd`. With `T in [g - m A, g + m A]` and `|dT/dt| <= R` this is the rest-to-rest
/// motion with `|sdd| <= A`, `|sddd| <= J = R / m`, whose minimum time (double-S, no speed limit,
/// `L >= 2 A^3 / J^2`) is `T = A/J + sqrt((A/J)^2 + 4 L / A)`.
#[test]
fn single_cable_constant_coefficients_is_the_double_s_closed_form() {
    let (m, amax, rate, len): (f64, f64, f64, f64) = (2.0, 50.0, 2000.0, 1.0);
    let jmax = rate / m;
    assert!(len >= 2.0 * amax.powi(3) / (jmax * jmax));
    let tj = amax / jmax;
    let exact = tj + (tj * tj + 4.0 * len / amax).sqrt();
    let mut errors = Vec::new();
    for points in [200, 800] {
        let s = rate_grid(len, points, &[], 1e-5);
        let n = s.len();
        let rows = Topp3Rows {
            s: s.clone(),
            a_max: vec![1e8; n],
            second: vec![SecondOrderRow {
                a: vec![0.0; n],
                b: vec![m; n],
                lo: vec![-m * amax; n],
                hi: vec![m * amax; n],
            }],
            third: vec![ThirdOrderRow {
                a: vec![0.0; n],
                b: vec![0.0; n],
                c: vec![m; n],
                d: vec![0.0; n],
                lo: vec![-rate; n],
                hi: vec![rate; n],
            }],
        };
        let sol = solve_topp3(&rows, &RateOptions::default()).unwrap();
        let t = sol.profile.duration();
        let socp = solve_topp3(
            &rows,
            &RateOptions {
                solver: taut_planner::rate_limited::Topp3Solver::Socp,
                ..Default::default()
            },
        )
        .unwrap();
        println!(
            "{points} points: TOPP3-LP {t} s, SOCP {} s against the double-S closed form {exact} s",
            socp.profile.duration()
        );
        // a second formulation: TOPP3-SOCP minimises the time itself, the LP a weighted sum of a
        assert!((socp.profile.duration() - t).abs() < 1e-5 * t);
        errors.push((t - exact) / exact);
        // the rigid (TOPP2) time is the bang-bang 2 sqrt(L / A)
        let bang = 2.0 * (len / amax).sqrt();
        assert!((sol.topp2_duration_s - bang).abs() < 1e-3 * bang);
        // and the motion keeps |sdd| <= A and |sddd| <= J (dense samples, finite differences)
        let p = Profile::Jerk(sol.profile.clone());
        let k = 20_000;
        let dt = t / k as f64;
        for j in 0..k {
            let (_, _, a0) = p.eval(j as f64 * dt);
            let (_, _, a1) = p.eval((j + 1) as f64 * dt);
            assert!(a0.abs() <= amax * 1.001, "sdd {a0} at {}", j as f64 * dt);
            assert!(
                ((a1 - a0) / dt).abs() <= jmax * 1.01,
                "jerk {} at {}",
                (a1 - a0) / dt,
                j as f64 * dt
            );
        }
    }
    // never faster than the optimum, and converging to it with the grid
    assert!(errors.iter().all(|e| *e > -1e-4), "{errors:?}");
    // (slowly: the constant-`c` intervals bound the jerk by `J sd / sd_end` inside each interval,
    // which costs most where `sd` grows fastest, near rest; measured +2.6 % at 200 points,
    // +2.0 % at 800)
    assert!(errors[1] < errors[0] && errors[1] < 0.03, "{errors:?}");
}

/// The profile's exact time map agrees with copp's own interval-time map, and its `ld`, `ldd` and
/// jerk are the derivatives of its `l` (finite differences).
#[test]
fn jerk_profile_matches_copp_time_map_and_differentiates() {
    let req = with_rate(t1(), 2000.0, 0.0, Some(150));
    let p = plan(&robot(), &req).unwrap();
    let Profile::Jerk(j) = &p.profile else {
        panic!("a jerk profile")
    };
    // rebuild the raw third-order solution on its grid and time it with copp
    let limits = taut_planner::optimal::optimal_limits(&robot(), &req);
    let sol = taut_planner::rate_limited::rate_limited(
        &robot(),
        &req.path,
        &limits,
        2000.0,
        &RateOptions {
            grid_points: 150,
            ..Default::default()
        },
    )
    .unwrap();
    let (t_copp, _) = s_to_t_topp3(&sol.s, (&sol.a, &sol.b, (1, 1)), 0.0).unwrap();
    assert!(
        (sol.profile.duration() - t_copp).abs() < 1e-6 * t_copp,
        "{} against copp's {t_copp}",
        sol.profile.duration()
    );
    // derivatives by central differences
    let jp: &JerkProfile = j;
    let h = 1e-6;
    for k in 1..200 {
        let t = jp.duration() * k as f64 / 200.0;
        let (l0, v0, a0) = jp.eval(t - h);
        let (l1, v1, a1) = jp.eval(t + h);
        let (_, v, a) = jp.eval(t);
        assert!(((l1 - l0) / (2.0 * h) - v).abs() < 1e-6 * v.abs().max(1.0));
        assert!(
            ((v1 - v0) / (2.0 * h) - a).abs() < 1e-3 * a.abs().max(1.0),
            "t {t}"
        );
        let jerk = jp.jerk(t);
        assert!(
            ((a1 - a0) / (2.0 * h) - jerk).abs() < 1e-2 * jerk.abs().max(10.0),
            "t {t}"
        );
    }
}

/// A bound far above what the grid can resolve gives the rigid time-optimal duration, to the
/// grid's accuracy (the third-order profile's acceleration is continuous: each switch of the
/// rigid profile costs part of an interval; and its tension rows keep `TENSION_MARGIN` inside),
/// and never less: within 1 % at 1000 points.
#[test]
fn very_large_rate_gives_the_rigid_time() {
    for base in [t1(), t2()] {
        for limit in [SpeedLimit::Auto, base.speed_limit] {
            let mut req = base.clone();
            req.speed_limit = limit;
            let r = rigid(req.clone());
            let p = plan(&robot(), &with_rate(req, 1e6, 0.0, Some(1000))).unwrap();
            let ratio = p.tf_s / r;
            assert!(
                ratio > 1.0 - 1e-4 && ratio < 1.01,
                "rate-limited {} s, rigid {r} s",
                p.tf_s
            );
        }
    }
}

/// The planned tension rate, by finite differences of tensions from `Robot::tensions` (the robot
/// crate's model, not the planner's), stays within `R` (plus the check's tolerance) and the
/// tensions within their bounds.
#[test]
fn tension_rate_by_finite_differences_stays_within_the_bound() {
    let robot = robot();
    for base in [t1(), t2()] {
        for rate in [1000.0, 5000.0] {
            let req = with_rate(base.clone(), rate, 2.0, None);
            let p = plan(&robot, &req).unwrap();
            let k = 20_000;
            let dt = p.tf_s / k as f64;
            let mut prev: Option<[f64; 2]> = None;
            let mut worst = 0.0f64;
            for j in 0..=k {
                let tp = p.sample(j as f64 * dt);
                let t = robot.tensions(tp.x, tp.xd, tp.xdd).unwrap();
                for i in 0..2 {
                    assert!(
                        t[i] >= 2.0 - 1e-6 && t[i] <= 198.0 + 1e-6,
                        "cable {i}: {} N",
                        t[i]
                    );
                    if let Some(q) = prev {
                        worst = worst.max(((t[i] - q[i]) / dt).abs());
                    }
                }
                prev = Some([t[0], t[1]]);
            }
            assert!(
                worst <= rate * (1.0 + RATE_TOLERANCE),
                "{worst} N/s against {rate} N/s"
            );
            // and the bound is used: the plan is not simply slow
            assert!(worst >= 0.9 * rate, "{worst} N/s against {rate} N/s");
        }
    }
}

/// A tighter bound never makes the plan faster, and no bound beats the rigid time-optimal plan.
#[test]
fn duration_decreases_with_the_rate_bound() {
    for base in [t1(), t2()] {
        let r = rigid(base.clone());
        let mut last = f64::INFINITY;
        for rate in [1000.0, 2000.0, 5000.0, 10_000.0] {
            let t = plan(&robot(), &with_rate(base.clone(), rate, 0.0, None))
                .unwrap()
                .tf_s;
            assert!(t < last, "R = {rate}: {t} s after {last} s");
            assert!(t >= r * (1.0 - 1e-4), "R = {rate}: {t} s, rigid {r} s");
            last = t;
        }
    }
}

/// With a rate bound set, the other timings are checked against it too: the rigid profile's
/// instantaneous switches break any bound, and the error says which cable and what to do.
#[test]
fn rate_bound_checks_every_timing() {
    let mut req = t1();
    req.settings.timing = TimingMethod::TimeOptimal;
    req.settings.tension_rate_max_n_per_s = Some(TensionRateLimit::Value(2000.0));
    let e = plan(&robot(), &req).unwrap_err();
    let msg = e.to_string();
    assert!(matches!(e, PlanError::RateViolation { .. }), "{msg}");
    assert!(
        msg.contains("tension_rate_max_n_per_s") && msg.contains("rate-limited"),
        "{msg}"
    );
}

#[test]
fn rate_setting_is_validated_and_parses_auto() {
    let s: PlannerSettings = toml::from_str("timing = \"rate-limited\"").unwrap();
    assert_eq!(s.timing, TimingMethod::RateLimited);
    // the bound's one home is a scenario's [limits]; it is not a [planner] key
    assert!(toml::from_str::<PlannerSettings>("tension_rate_max_n_per_s = 2500.0").is_err());
    #[derive(serde::Deserialize)]
    struct L {
        r: TensionRateLimit,
    }
    let r = |t: &str| toml::from_str::<L>(&format!("r = {t}")).map(|l| l.r);
    assert_eq!(r("\"auto\"").unwrap(), TensionRateLimit::Auto);
    assert_eq!(r("2500.0").unwrap(), TensionRateLimit::Value(2500.0));
    assert!(r("\"fast\"").is_err());
    for bad in [-1.0, 0.0, f64::NAN, f64::INFINITY] {
        let mut req = t1();
        req.settings.tension_rate_max_n_per_s = Some(TensionRateLimit::Value(bad));
        let e = plan(&robot(), &req).unwrap_err().to_string();
        assert!(e.contains("tension_rate_max_n_per_s") && e.contains("N/s"), "{e}");
    }
}

/// `"auto"`: the tension span per longest natural period, so a slower (heavier) payload gets a
/// smaller bound; the plan keeps it.
#[test]
fn auto_rate_is_span_per_natural_period() {
    let robot = robot();
    let req = t1();
    let period = taut_planner::smooth::natural_period(&robot, &req.path).unwrap();
    let auto = taut_planner::rate_limited::auto_rate(&robot, &req.path, req.bounds).unwrap();
    assert!((auto * period - 200.0).abs() < 1e-9);
    // the timing plans inside the margin (2 N by default): the span it uses is 196 N
    let auto = auto * 196.0 / 200.0;
    let mut q = req.clone();
    q.settings.timing = TimingMethod::RateLimited;
    let p = plan(&robot, &q).unwrap();
    let c = p.rate_check.unwrap();
    assert!((c.rate_max_n_per_s - auto).abs() < 1e-9);
    assert!(c.ok);
}

/// The TCP speed of a plan at its largest, by finite differences of the payload position
/// `|x(t_{j+1}) - x(t_j)| / dt` on 20 000 intervals (a chord over a time step: never above the
/// true speed's maximum), m/s.
fn tcp_speed_max(p: &Plan) -> f64 {
    let k = 20_000;
    let dt = p.tf_s / k as f64;
    let mut prev = p.sample(0.0).x;
    let mut worst = 0.0f64;
    for j in 1..=k {
        let x = p.sample(j as f64 * dt).x;
        worst = worst.max((x - prev).norm() / dt);
        prev = x;
    }
    worst
}

/// The speed limit in m/s of the TCP: `ld_lim` on a line, `r ld_lim` on an arc.
fn tcp_limit(req: &PlanRequest) -> f64 {
    let SpeedLimit::Value(v) = req.speed_limit else {
        panic!("an explicit speed limit")
    };
    match &req.path {
        PathSpec::Arc(a) => v * a.radius_m,
        _ => v,
    }
}

/// The rate-limited plans keep the paper's speed limits (1.5 m/s on T1, 4 rad/s on T2) between
/// the third-order stations too, on the default and on a fine grid and at two rate bounds, and so
/// does every other timing: the TCP speed by finite differences of the path at 20 000 points.
#[test]
fn every_timing_keeps_the_speed_limit_between_samples() {
    let robot = robot();
    for base in [t1(), t2()] {
        let lim = tcp_limit(&base);
        let mut cases: Vec<(String, PlanRequest)> = Vec::new();
        for (rate, grid) in [(2000.0, None), (5000.0, None), (2000.0, Some(1000))] {
            cases.push((
                format!("rate-limited R = {rate}, grid {grid:?}"),
                with_rate(base.clone(), rate, 2.0, grid),
            ));
        }
        for timing in [
            TimingMethod::Quintic,
            TimingMethod::TimeOptimal,
            TimingMethod::Smooth,
        ] {
            let mut q = base.clone();
            q.settings.timing = timing;
            cases.push((format!("{timing}"), q));
        }
        for (what, req) in cases {
            let p = plan(&robot, &req).unwrap();
            let v = tcp_speed_max(&p);
            println!("{what}: TCP speed {v:.6} m/s against {lim} m/s");
            assert!(v <= lim * (1.0 + 1e-9), "{what}: {v} m/s against {lim} m/s");
            // and the plan's own check says so
            assert!(p.verification.ok && p.verification.speed_limit.is_some());
        }
    }
}

/// The dense verification checks the speed limit and gives the time scale that passes in closed
/// form (slowing down by `lambda` divides the speed by `lambda`); a plan that breaks only the
/// speed limit is reported with where and what would pass.
#[test]
fn speed_limit_violation_is_verified_and_reported() {
    let robot = robot();
    let mut req = t1();
    req.settings.timing = TimingMethod::TimeOptimal;
    let p = plan(&robot, &req).unwrap();
    // the plan rides its 1.5 m/s limit: checked against 1.2 m/s it fails
    let lower = 1.2;
    let opts = taut_planner::verify::VerifyOptions {
        samples: p.verification.samples,
        bounds: p.request.bounds,
        torque: true,
        margin_n: 0.0,
        speed_limit: Some(lower),
    };
    let model = taut_planner::fastmodel::FastModel::new(&robot);
    let v = taut_planner::verify::verify_with(&model, &req.path, &p.profile, &opts);
    assert!(!v.ok);
    // the peak speed found is the finite-difference one (within the sampling)
    let fd = tcp_speed_max(&p);
    assert!(
        (v.speed_max - fd).abs() < 1e-3 * fd,
        "{} against {fd}",
        v.speed_max
    );
    let lambda = v.min_time_scale.unwrap();
    assert!((lambda - v.speed_max / lower).abs() < 1e-12 * lambda);
    // slowed down by it, the speed passes (tensions only relax when slower here)
    let slower = p.profile.time_scaled(lambda * (1.0 + 1e-9));
    let vs = taut_planner::verify::verify_with(&model, &req.path, &slower, &opts);
    assert!(vs.speed_max <= lower * (1.0 + 1e-9), "{}", vs.speed_max);
    // the error of such a plan names the speed, the limit, where, and the scale that passes
    let mut bad = p.clone();
    bad.verification = v;
    let e = taut_planner::violation::violation(&bad);
    let msg = e.to_string();
    assert!(matches!(e, PlanError::SpeedViolation { .. }), "{msg}");
    assert!(
        msg.contains("speed limit") && msg.contains("ld_lim = 1.2 m/s") && msg.contains("slowing down by"),
        "{msg}"
    );
}

/// The shortcuts of the solve (the coarse start, the windowed re-solves) give the duration of the
/// plain sequence (TOPP2 start, every solve on the whole grid) to 1e-6, on T1 and T2 with and
/// without their speed limits.
#[test]
fn coarse_start_and_windows_give_the_plain_sequence_duration() {
    let robot = robot();
    for base in [t1(), t2()] {
        for limit in [SpeedLimit::Auto, base.speed_limit] {
            let mut req = base.clone();
            req.speed_limit = limit;
            let limits = taut_planner::optimal::optimal_limits(&robot, &req);
            let solve = |opts: RateOptions| {
                taut_planner::rate_limited::rate_limited(&robot, &req.path, &limits, 2000.0, &opts)
                    .unwrap()
                    .profile
                    .duration()
            };
            let fast = solve(RateOptions {
                grid_points: 400,
                ..Default::default()
            });
            let plain = solve(RateOptions {
                grid_points: 400,
                coarse_factor: 1,
                window_slack: 0.0,
                ..Default::default()
            });
            assert!((fast - plain).abs() < 1e-6 * plain, "{fast} s against {plain} s");
        }
    }
}

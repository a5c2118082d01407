//! The tension-rate-limited timing of a chain (`plan_chain_rate_limited`), checked by a route
//! independent of its rows and of its own dense check: the timed joint angles at 2399 evenly
//! spaced times (another spacing than the planner's), the joint rates and accelerations by
//! central differences of the angles (step `1e-5 tf`), the tensions `W^-1 (M qdd + h + g)`, and their differences
//! over the spacing against the bound. The time-optimal timing of the same path breaks the bound
//! (so it bites), and is never slower.

use nalgebra::DVector;
use std::path::Path;
use taut_planner::actuation::Drive;
use taut_planner::body_plan::{BodyLimits, BodyRate};
use taut_planner::chain_plan::{
    chain_of, plan_chain, plan_chain_rate_limited, plan_chain_with, ChainLimit, ChainPlan, ChainPlanError,
    ChainTiming,
};
use taut_planner::chain_rate::chain_auto_rate;
use taut_planner::path::Line;
use taut_planner::path_spec::PathSpec;
use taut_planner::pose_path::{Orientation, PosePath};
use taut_planner::profile::Cursor;
use taut_robot::chain::Chain;
use taut_robot::Robot;

/// The bound, N/s: the hybrid line's tensions change by about 3 N.
const RATE: f64 = 100.0;

fn hybrid() -> Robot {
    Robot::load(
        &Path::new(env!("CARGO_MANIFEST_DIR")).join("../assets/robots/hybrid_3link_welded_3cable.toml"),
    )
    .unwrap()
}

fn line() -> PosePath {
    let spec = PathSpec::Line(Line {
        start_m: [0.05, -0.1],
        end_m: [0.15, -0.1],
    });
    PosePath::new(&spec, &Orientation::Constant { phi_rad: 0.0 }, 0.0913).unwrap()
}

fn limits() -> BodyLimits {
    BodyLimits {
        speed_limit: Some(0.5),
        acceleration_limit: None,
        grid_points: 150,
    }
}

fn q_at(p: &ChainPlan, c: &Chain, t: f64, near: Option<&DVector<f64>>) -> DVector<f64> {
    p.state_at(c, t, &mut Cursor::default(), near).unwrap().q
}

/// The largest `|T_i(t_k+1) - T_i(t_k)| / dt` over `n` evenly spaced times, the tensions of the
/// finite-difference joint motion (one-sided at the ends, where the plan rests).
fn largest_rate(c: &Chain, p: &ChainPlan, n: usize) -> f64 {
    let tf = p.duration_s;
    let dt = tf / (n - 1) as f64;
    // a step of its own, not the spacing's: the differences' round-off stays below the rates'
    let h = 1e-5 * tf;
    let mut prev: Option<DVector<f64>> = None;
    let mut worst = 0.0f64;
    for k in 0..n {
        let t = (k as f64 * dt).min(tf);
        let q0 = q_at(p, c, t, None);
        let (qm, qp) = (
            q_at(p, c, (t - h).max(0.0), Some(&q0)),
            q_at(p, c, (t + h).min(tf), Some(&q0)),
        );
        let (qd, qdd) = if t - h < 0.0 || t + h > tf {
            (DVector::zeros(q0.len()), DVector::zeros(q0.len()))
        } else {
            ((&qp - &qm) / (2.0 * h), (&qp - 2.0 * &q0 + &qm) / (h * h))
        };
        let force = c.mass_matrix(&q0) * &qdd + c.velocity_terms(&q0, &qd) + c.gravity_terms(&q0);
        let tn = c.structure_matrix(&q0).lu().solve(&force).unwrap();
        if let Some(pt) = &prev {
            worst = worst.max(((&tn - pt) / dt).amax());
        }
        prev = Some(tn);
    }
    worst
}

fn rate() -> BodyRate {
    BodyRate {
        rate_n_per_s: RATE,
        grid_points: 150,
    }
}

#[test]
fn the_rate_limited_chain_keeps_its_tension_rates_where_the_time_optimal_one_breaks_them() {
    let r = hybrid();
    let c = chain_of(&r).unwrap();
    let drives = Drive::of(&r);
    let path = line();
    let rl = plan_chain_rate_limited(&r, &path, &limits(), 4, Some(&drives), &rate()).unwrap();
    let to = plan_chain(&r, &path, ChainTiming::TimeOptimal, &limits(), 4).unwrap();
    let (r_rl, r_to) = (largest_rate(&c, &rl, 2399), largest_rate(&c, &to, 2399));
    let own = rl.rate_check.as_ref().expect("the rate check");
    println!(
        "rate-limited {:.4} s, largest rate {r_rl:.2} N/s (its own check {:.2} N/s); time-optimal {:.4} s, {r_to:.1} N/s",
        rl.duration_s,
        own.worst(),
        to.duration_s
    );
    assert!(rl.verification.ok && own.ok, "{:?}", rl.verification);
    assert!(
        r_rl <= RATE * (1.0 + 2e-2),
        "rate-limited: {r_rl} N/s against {RATE}"
    );
    assert!(
        r_to > 2.0 * RATE,
        "time-optimal: {r_to} N/s, the bound does not bite"
    );
    assert!(
        rl.duration_s >= to.duration_s * (1.0 - 1e-9),
        "rate-limited {} s, time-optimal {} s",
        rl.duration_s,
        to.duration_s
    );
    assert!(rl.binding.iter().all(|b| b.limit == ChainLimit::TensionRate));
    assert_eq!(rl.timing, ChainTiming::RateLimited);
    // a looser bound is never slower, and the drives' rows too leave it within the torque limits
    let loose = BodyRate {
        rate_n_per_s: 4.0 * RATE,
        ..rate()
    };
    let fast = plan_chain_rate_limited(&r, &path, &limits(), 4, None, &loose).unwrap();
    assert!(
        fast.duration_s <= rl.duration_s,
        "{} vs {}",
        fast.duration_s,
        rl.duration_s
    );
    assert!(rl.verification.torque_worst.is_none());
}

#[test]
fn the_auto_rate_is_the_tension_span_per_natural_period_and_bad_settings_are_refused() {
    let r = hybrid();
    let c = chain_of(&r).unwrap();
    let (lo, hi) = (r.params.limits.min_n(), r.params.limits.max_n());
    let period = taut_planner::chain_smooth::chain_natural_period(&c, &r.params.cables, &line()).unwrap();
    let auto = chain_auto_rate(&c, &r.params.cables, &line(), (lo, hi)).unwrap();
    assert!(
        (auto * period - (hi - lo)).abs() < 1e-9 * (hi - lo),
        "{auto} N/s, {period} s"
    );
    for bad in [0.0, -1.0, f64::NAN] {
        let e = plan_chain_rate_limited(
            &r,
            &line(),
            &limits(),
            4,
            None,
            &BodyRate {
                rate_n_per_s: bad,
                grid_points: 150,
            },
        )
        .expect_err("a bad bound");
        assert!(matches!(e, ChainPlanError::RateSetting { .. }), "{e}");
    }
    let e = plan_chain_with(&r, &line(), ChainTiming::RateLimited, &limits(), 4, None).expect_err("no bound");
    assert!(matches!(e, ChainPlanError::RateNeeded), "{e}");
}

//! The drive torque limits of a chain's timing. The rows' affine torque `A sdd + B sd^2 + C + K sd`
//! at off-grid times of a timed plan is checked against the torque recomputed by an independent
//! route: the joint angles of the timed motion at `t - h`, `t`, `t + h`, the cable lengths
//! `|a_i - p_i(q)|` there (the chain's forward kinematics) and their central differences in time
//! for `betad_i = -ld_i / r_i`, `betadd_i = -ldd_i / r_i`, the tensions `W^-1 (M qdd + h + g)` of
//! the finite-difference joint motion. With the motor torque limit lowered between the static
//! torques and the peak of a timing without drives, the time-optimal timing is slower, reports a
//! drive as binding, keeps every torque (by the same independent route) within the limit and
//! passes its verification's torque check, which the plan timed without the drive rows fails.

use nalgebra::DVector;
use std::path::Path;
use taut_planner::actuation::Drive;
use taut_planner::body_plan::BodyLimits;
use taut_planner::chain_drives::chain_torque_coefficients;
use taut_planner::chain_plan::{chain_of, plan_chain, plan_chain_with, ChainLimit, ChainPlan, ChainTiming};
use taut_planner::chain_rows::{joint_point, path_form};
use taut_planner::chain_verify::verify_chain;
use taut_planner::path::Line;
use taut_planner::path_spec::PathSpec;
use taut_planner::pose_path::{Orientation, PosePath};
use taut_planner::profile::Cursor;
use taut_robot::chain::Chain;
use taut_robot::Robot;

fn hybrid() -> Robot {
    Robot::load(
        &Path::new(env!("CARGO_MANIFEST_DIR")).join("../assets/robots/hybrid_3link_welded_3cable.toml"),
    )
    .unwrap()
}

/// The hybrid line scenario's path (scenarios/hybrid_line.toml).
fn line() -> PosePath {
    let spec = PathSpec::Line(Line {
        start_m: [0.05, -0.1],
        end_m: [0.15, -0.1],
    });
    let r = hybrid();
    let b = r.params.chain.as_ref().unwrap().payload.body().unwrap().clone();
    PosePath::new(
        &spec,
        &Orientation::Constant { phi_rad: 0.0 },
        (b.inertia_kgm2 / b.mass_kg).sqrt(),
    )
    .unwrap()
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

/// Every motor torque at time `t` by finite differences in time of the timed joint angles and
/// of the cable lengths, N m.
fn fd_torques(c: &Chain, p: &ChainPlan, drives: &[Drive], t: f64, h: f64) -> Vec<f64> {
    let q0 = q_at(p, c, t, None);
    let (qm, qp) = (q_at(p, c, t - h, Some(&q0)), q_at(p, c, t + h, Some(&q0)));
    let qd = (&qp - &qm) / (2.0 * h);
    let qdd = (&qp - 2.0 * &q0 + &qm) / (h * h);
    let force = c.mass_matrix(&q0) * &qdd + c.velocity_terms(&q0, &qd) + c.gravity_terms(&q0);
    let tensions = c.structure_matrix(&q0).lu().solve(&force).unwrap();
    let (lm, l0, lp) = (c.cable_lengths(&qm), c.cable_lengths(&q0), c.cable_lengths(&qp));
    drives
        .iter()
        .enumerate()
        .map(|(i, d)| {
            let ld = (lp[i] - lm[i]) / (2.0 * h);
            let ldd = (lp[i] - 2.0 * l0[i] + lm[i]) / (h * h);
            let (betad, betadd) = (-ld / d.radius_m, -ldd / d.radius_m);
            d.radius_m * tensions[i] + d.inertia_kgm2 * betadd + d.damping_nms * betad
        })
        .collect()
}

/// Golden-ratio fractions of the duration, kept `2 h` from the ends.
fn times(tf: f64, h: f64, n: usize) -> impl Iterator<Item = f64> {
    (0..n).map(move |k| {
        let f = (k as f64 * 0.618_033_988_749_895 + 0.05) % 1.0;
        2.0 * h + f * (tf - 4.0 * h)
    })
}

/// The largest `|u_i| / limit_i` and `|u_i|` by [`fd_torques`] over 211 off-grid times.
fn torque_ratio(c: &Chain, p: &ChainPlan, drives: &[Drive]) -> (f64, f64) {
    let h = 1e-5 * p.duration_s;
    let (mut ratio, mut peak) = (0.0f64, 0.0f64);
    for t in times(p.duration_s, h, 211) {
        for (u, d) in fd_torques(c, p, drives, t, h).iter().zip(drives) {
            ratio = ratio.max(u.abs() / d.torque_max_nm);
            peak = peak.max(u.abs());
        }
    }
    (ratio, peak)
}

#[test]
fn the_rows_torque_is_the_finite_difference_torque_of_the_timed_cable_lengths() {
    let r = hybrid();
    let c = chain_of(&r).unwrap();
    let drives = Drive::of(&r);
    let (lo, hi) = (r.params.limits.min_n(), r.params.limits.max_n());
    let path = line();
    // the quintic's path acceleration is smooth: the differences measure it, not a jump
    let p = plan_chain(&r, &path, ChainTiming::Quintic, &limits(), 4).unwrap();
    let h = 1e-4 * p.duration_s;
    // the pulleys left out: r_i T_i alone (what the rows would miss without the drives' dynamics)
    let bare: Vec<Drive> = drives
        .iter()
        .map(|d| Drive {
            inertia_kgm2: 0.0,
            damping_nms: 0.0,
            ..*d
        })
        .collect();
    let (mut worst, mut scale, mut pulleys) = (0.0f64, 0.0f64, 0.0f64);
    for t in times(p.duration_s, h, 60) {
        let st = p.state_at(&c, t, &mut Cursor::default(), None).unwrap();
        let jp = joint_point(&c, &path.at(st.s_m), None).unwrap();
        let form = path_form(&c, &jp);
        let coeffs = chain_torque_coefficients(&c, &drives, &jp, &form, lo, hi).unwrap();
        let fd = fd_torques(&c, &p, &drives, t, h);
        let fd_bare = fd_torques(&c, &p, &bare, t, h);
        for ((tc, u), ub) in coeffs.iter().zip(&fd).zip(&fd_bare) {
            worst = worst.max((tc.torque(st.sd, st.sdd) - u).abs());
            scale = scale.max(u.abs());
            pulleys = pulleys.max((u - ub).abs());
        }
    }
    println!(
        "rows vs finite differences: worst {worst:.3e} N m of {scale:.4} N m (the pulleys' share up to {pulleys:.4} N m)"
    );
    assert!(scale > 0.01, "torques {scale} N m");
    assert!(worst < 1e-4 * scale, "worst {worst:.3e} N m of {scale:.4} N m");
    // the comparison sees the pulleys' inertia and damping
    assert!(
        pulleys > 100.0 * worst,
        "pulleys {pulleys:.3e} N m, worst {worst:.3e} N m"
    );
}

#[test]
fn a_lowered_torque_limit_binds_the_time_optimal_chain_and_its_check_fails_without_the_rows() {
    let r = hybrid();
    let c = chain_of(&r).unwrap();
    let drives = Drive::of(&r);
    let (lo, hi) = (r.params.limits.min_n(), r.params.limits.max_n());
    let path = line();
    let plan = |d: Option<&[Drive]>| {
        plan_chain_with(&r, &path, ChainTiming::TimeOptimal, &limits(), 4, d)
            .unwrap_or_else(|e| panic!("{e}"))
    };
    let free = plan(None);
    let (_, free_peak) = torque_ratio(&c, &free, &drives);
    // the static torques r_i T_i along the path
    let at_rest = (0..=100)
        .map(|k| {
            let jp = joint_point(&c, &path.at(path.length() * k as f64 / 100.0), None).unwrap();
            let t = c.tensions_for(&jp.q, &c.gravity_terms(&jp.q), lo, hi).unwrap();
            drives
                .iter()
                .enumerate()
                .map(|(i, d)| (d.radius_m * t[i]).abs())
                .fold(0.0, f64::max)
        })
        .fold(0.0, f64::max);
    // the robot file's limits: within them
    let own = plan(Some(&drives));
    let (ratio, _) = torque_ratio(&c, &own, &drives);
    assert!(ratio <= 1.0 + 1e-3, "|u| / limit reaches {ratio}");
    assert_eq!(own.verification.torque_limit_nm.len(), drives.len());
    let limit = at_rest + 0.5 * (free_peak - at_rest);
    let lowered: Vec<Drive> = drives
        .iter()
        .map(|d| Drive {
            torque_max_nm: limit,
            ..*d
        })
        .collect();
    let bound = plan(Some(&lowered));
    let (ratio, peak) = torque_ratio(&c, &bound, &lowered);
    println!(
        "static peak {at_rest:.4} N m, free peak {free_peak:.4} N m in {:.4} s; limit {limit:.4} N m: {:.4} s, \
         peak {peak:.4} N m (ratio {ratio:.5}), binding {:?}",
        free.duration_s, bound.duration_s, bound.binding
    );
    assert!(ratio <= 1.0 + 1e-3, "|u| / limit reaches {ratio}");
    assert!(ratio >= 0.97, "the lowered limit is not reached ({ratio})");
    assert!(
        bound.duration_s > free.duration_s * 1.01,
        "{} s with the limit, {} s without",
        bound.duration_s,
        free.duration_s
    );
    assert!(
        bound
            .binding
            .iter()
            .any(|b| matches!(b.limit, ChainLimit::Torque { .. })),
        "{:?}",
        bound.binding
    );
    assert!(bound.verification.ok && bound.verification.torque_worst.is_none());
    // the plan without the drive rows breaks the lowered limit: its check fails
    let n = bound.verification.samples;
    let check = verify_chain(&c, (lo, hi), &path, &free.profile, n, Some(0.5), Some(&lowered));
    assert!(!check.ok, "the free timing passes the lowered limit");
    let w = check.torque_worst.expect("a torque beyond the limit");
    assert!(w.torque_nm.abs() > limit, "{w:?}");
    assert!(check.min_time_scale.is_some_and(|l| l > 1.0), "{check:?}");
}

#[test]
fn a_torque_limit_below_the_static_torque_is_refused() {
    let r = hybrid();
    let lowered: Vec<Drive> = Drive::of(&r)
        .iter()
        .map(|d| Drive {
            torque_max_nm: 1e-3,
            ..*d
        })
        .collect();
    let e = plan_chain_with(
        &r,
        &line(),
        ChainTiming::TimeOptimal,
        &limits(),
        4,
        Some(&lowered),
    )
    .expect_err("a limit below the static torque")
    .to_string();
    assert!(e.contains("s = ") && e.contains("torque"), "{e}");
}

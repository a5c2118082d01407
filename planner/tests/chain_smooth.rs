//! The smooth timing of a payload on a passive chain (`taut_planner::chain_smooth`), checked by
//! independent routes: the cables' stiffness in the chain's coordinates against finite
//! differences of the elastic generalised force of unstretched cables (the lengths alone, not the
//! structure matrix), the natural period against the eigenproblem of that finite-difference
//! stiffness, and the continuity the averaging buys: the smooth profile's path acceleration moves
//! by less between two times the closer they are (its change over `h` halves with `h`), while the
//! time-optimal profile's jumps stay.

use nalgebra::{DMatrix, DVector};
use std::path::Path;
use taut_planner::body_plan::BodyLimits;
use taut_planner::chain_plan::{chain_of, plan_chain, ChainTiming};
use taut_planner::chain_rows::joint_point;
use taut_planner::chain_smooth::{cable_stiffness, chain_natural_period};
use taut_planner::path::Line;
use taut_planner::path_spec::PathSpec;
use taut_planner::pose_path::{Orientation, PosePath};
use taut_planner::profile::Cursor;
use taut_robot::Robot;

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
    PosePath::new(&spec, &Orientation::Constant { phi_rad: 0.0 }, 0.05).unwrap()
}

/// `Q(q) = -sum_i T_i dl_i/dq` of cables `T_i = k_i (l_i(q) - l_i(q0))`, the derivative of the
/// lengths by central differences.
fn elastic_force(r: &Robot, q0: &DVector<f64>, q: &DVector<f64>, k: &[f64]) -> DVector<f64> {
    let c = chain_of(r).unwrap();
    let (l0, l) = (c.cable_lengths(q0), c.cable_lengths(q));
    let f = q.len();
    let h = 1e-7;
    let mut out = DVector::zeros(f);
    for j in 0..f {
        let (mut qp, mut qm) = (q.clone(), q.clone());
        qp[j] += h;
        qm[j] -= h;
        let (lp, lm) = (c.cable_lengths(&qp), c.cable_lengths(&qm));
        for i in 0..k.len() {
            out[j] -= k[i] * (l[i] - l0[i]) * (lp[i] - lm[i]) / (2.0 * h);
        }
    }
    out
}

#[test]
fn the_stiffness_and_period_agree_with_finite_differences_of_the_cable_forces() {
    let r = hybrid();
    let c = chain_of(&r).unwrap();
    let path = line();
    let mut longest = 0.0f64;
    let mut near: Option<DVector<f64>> = None;
    for k in 0..33 {
        let s = path.length() * k as f64 / 32.0;
        let q0 = joint_point(&c, &path.at(s), near.as_ref()).unwrap().q;
        let lengths = c.cable_lengths(&q0);
        let ks: Vec<f64> = r
            .params
            .cables
            .iter()
            .zip(&lengths)
            .map(|(p, l)| p.axial_rigidity_n() / (l + p.route_length_m))
            .collect();
        let f = q0.len();
        let h = 1e-6;
        let mut k_fd = DMatrix::zeros(f, f);
        for j in 0..f {
            let (mut qp, mut qm) = (q0.clone(), q0.clone());
            qp[j] += h;
            qm[j] -= h;
            let d = (elastic_force(&r, &q0, &qp, &ks) - elastic_force(&r, &q0, &qm, &ks)) / (2.0 * h);
            k_fd.set_column(j, &(-d));
        }
        let k = cable_stiffness(&c, &r.params.cables, &q0);
        let rel = (&k - &k_fd).norm() / k.norm();
        assert!(rel < 1e-5, "s = {s}: |K - K_fd| / |K| = {rel:e}\n{k}\n{k_fd}");
        // the slowest mode of M^-1 K_fd, from a general (non-symmetric) eigen solve
        let a = c.mass_matrix(&q0).try_inverse().unwrap() * &k_fd;
        let w2 = a
            .complex_eigenvalues()
            .iter()
            .map(|z| z.re)
            .fold(f64::INFINITY, f64::min);
        longest = longest.max(2.0 * std::f64::consts::PI / w2.sqrt());
        near = Some(q0);
    }
    let period = chain_natural_period(&c, &r.params.cables, &path).unwrap();
    assert!(
        (period - longest).abs() < 1e-5 * longest,
        "period {period} s against {longest} s from finite differences"
    );
    println!("hybrid line: longest natural period {period:.6e} s");
}

/// The largest change of the path acceleration between times `h` apart, over the plan.
fn largest_change(p: &taut_planner::chain_plan::ChainPlan, h: f64) -> f64 {
    let mut cur = Cursor::default();
    let n = (p.duration_s / h) as usize;
    let mut prev = p.profile.eval_piece_with(0.0, &mut cur).ldd;
    let mut worst = 0.0f64;
    for k in 1..=n {
        let a = p.profile.eval_piece_with(k as f64 * h, &mut cur).ldd;
        worst = worst.max((a - prev).abs());
        prev = a;
    }
    worst
}

#[test]
fn the_smooth_path_acceleration_is_continuous_where_the_time_optimal_one_jumps() {
    let r = hybrid();
    let lim = BodyLimits {
        speed_limit: Some(0.5),
        acceleration_limit: None,
        grid_points: 150,
    };
    let smooth = plan_chain(&r, &line(), ChainTiming::Smooth, &lim, 4).unwrap();
    let optimal = plan_chain(&r, &line(), ChainTiming::TimeOptimal, &lim, 4).unwrap();
    assert!(smooth.verification.ok);
    assert!(
        smooth.duration_s >= optimal.duration_s,
        "smooth {} s shorter than time-optimal {} s",
        smooth.duration_s,
        optimal.duration_s
    );
    let h = smooth.duration_s / 4000.0;
    let (s1, s2) = (largest_change(&smooth, h), largest_change(&smooth, h / 2.0));
    let (o1, o2) = (largest_change(&optimal, h), largest_change(&optimal, h / 2.0));
    println!(
        "tf smooth {:.4} s, time-optimal {:.4} s; largest change of sdd over h, h/2: smooth {s1:.3e}, {s2:.3e}; \
         time-optimal {o1:.3e}, {o2:.3e}",
        smooth.duration_s, optimal.duration_s
    );
    assert!(
        s1 / s2 > 1.6,
        "smooth: {s1} over h, {s2} over h/2 (not Lipschitz)"
    );
    assert!(
        o1 / o2 < 1.3,
        "time-optimal: {o1} over h, {o2} over h/2 (no jump)"
    );
    assert!(s1 < 0.2 * o1, "smooth {s1} against time-optimal {o1}");
}

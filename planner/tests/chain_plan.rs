//! Plans of a payload on a passive chain (`taut_planner::chain_plan`), each checked by an
//! independent route: the timed joint angles against finite differences of themselves (their
//! rates and accelerations), the tensions at 200+ times from the chain's inverse dynamics within
//! the bounds with `M q'' + h + g = W T` where `q''` comes from finite differences of the sampled
//! `q(t)`, the tension rows against clarabel's LP feasibility at random `(s, sdd, sd^2)`, and the
//! paper's two-link arm written as a chain timed to the `[arm]` robot's time-optimal duration (a
//! second formulation of the same machine).

use clarabel::algebra::CscMatrix;
use clarabel::solver::{DefaultSettings, DefaultSolver, IPSolver, NonnegativeConeT, SolverStatus, ZeroConeT};
use nalgebra::{DMatrix, DVector};
use std::path::Path;
use taut_planner::body_plan::BodyLimits;
use taut_planner::chain_plan::{chain_of, plan_chain, ChainPlan, ChainTiming};
use taut_planner::chain_rows::{joint_point, path_form, tension_rows};
use taut_planner::constraints::grid_coordinates;
use taut_planner::path::Line;
use taut_planner::path_spec::PathSpec;
use taut_planner::pose_path::{Orientation, PosePath};
use taut_planner::profile::Cursor;
use taut_robot::chain::{Chain, ChainParams};
use taut_robot::Robot;

fn load(name: &str) -> Robot {
    Robot::load(&Path::new(env!("CARGO_MANIFEST_DIR")).join(format!("../assets/robots/{name}.toml"))).unwrap()
}

fn line(a: [f64; 2], b: [f64; 2], phi: f64) -> PosePath {
    let spec = PathSpec::Line(Line { start_m: a, end_m: b });
    PosePath::new(&spec, &Orientation::Constant { phi_rad: phi }, 0.05).unwrap()
}

fn limits(grid_points: usize) -> BodyLimits {
    BodyLimits {
        speed_limit: Some(0.5),
        acceleration_limit: None,
        grid_points,
    }
}

/// The hybrid's plans: a line at constant orientation and a rotation at a fixed point.
fn hybrid_plans() -> Vec<(String, Robot, ChainPlan)> {
    let r = load("hybrid_3link_welded_3cable");
    let paths = [
        ("line", line([0.05, -0.1], [0.15, -0.1], 0.0)),
        (
            "rotation",
            PosePath::rotation([0.1, -0.1], -0.1, 0.25, 0.05).unwrap(),
        ),
    ];
    let mut out = Vec::new();
    for (what, path) in paths {
        for timing in [
            ChainTiming::TimeOptimal,
            ChainTiming::Quintic,
            ChainTiming::Smooth,
        ] {
            let p = plan_chain(&r, &path, timing, &limits(120), 4)
                .unwrap_or_else(|e| panic!("{what} {timing:?}: {e}"));
            assert!(p.verification.ok && p.duration_s > 0.0, "{what} {timing:?}");
            out.push((format!("{what} {timing:?}"), r.clone(), p));
        }
    }
    out
}

fn q_at(p: &ChainPlan, c: &Chain, t: f64, near: &DVector<f64>) -> DVector<f64> {
    p.state_at(c, t, &mut Cursor::default(), Some(near)).unwrap().q
}

#[test]
fn the_timed_joint_angles_have_the_rates_of_their_finite_differences() {
    for (name, r, p) in hybrid_plans() {
        let c = chain_of(&r).unwrap();
        let tf = p.duration_s;
        let h = 1e-5 * tf;
        for k in 1..40 {
            // times off the grid and off the verification's samples
            let t = tf * (k as f64 + 0.37) / 41.0;
            let s = p.state_at(&c, t, &mut Cursor::default(), None).unwrap();
            let (qp, qm) = (q_at(&p, &c, t + h, &s.q), q_at(&p, &c, t - h, &s.q));
            let qd = (&qp - &qm) / (2.0 * h);
            let qdd = (&qp - 2.0 * &s.q + &qm) / (h * h);
            let scale = 1.0 + s.qd.amax();
            assert!(
                (&qd - &s.qd).amax() < 1e-6 * scale,
                "{name} t = {t}: {qd} vs {}",
                s.qd
            );
            assert!(
                (&qdd - &s.qdd).amax() < 1e-3 * (1.0 + s.qdd.amax()),
                "{name} t = {t}: {qdd} vs {}",
                s.qdd
            );
        }
    }
}

#[test]
fn the_tensions_at_200_times_are_within_the_bounds_and_balance_the_finite_difference_motion() {
    for (name, r, p) in hybrid_plans() {
        let c = chain_of(&r).unwrap();
        let (lo, hi) = (r.params.limits.min_n(), r.params.limits.max_n());
        let tf = p.duration_s;
        let h = 1e-4 * tf;
        let mut worst = 0.0f64;
        // a time-optimal profile's path acceleration jumps at its grid points: a difference
        // stencil across one measures the jump, not q''
        let knots = grid_coordinates(p.path.length(), 120, &p.path.breakpoints());
        let mut checked = 0;
        for k in 0..241 {
            let t = h + (tf - 2.0 * h) * k as f64 / 240.0;
            let s = p.state_at(&c, t, &mut Cursor::default(), None).unwrap();
            let (sm, sp) = (p.profile.eval(t - h).0, p.profile.eval(t + h).0);
            if p.timing == ChainTiming::TimeOptimal && knots.iter().any(|&l| l >= sm && l <= sp) {
                continue;
            }
            checked += 1;
            let tn = c.inverse_dynamics(&s.q, &s.qd, &s.qdd, lo, hi).unwrap();
            let tol = 1e-6 * (hi - lo);
            assert!(
                tn.iter().all(|&x| x >= lo - tol && x <= hi + tol),
                "{name} t = {t}: {tn}"
            );
            let (qp, qm) = (q_at(&p, &c, t + h, &s.q), q_at(&p, &c, t - h, &s.q));
            let qd = (&qp - &qm) / (2.0 * h);
            let qdd = (&qp - 2.0 * &s.q + &qm) / (h * h);
            let lhs = c.mass_matrix(&s.q) * &qdd + c.velocity_terms(&s.q, &qd) + c.gravity_terms(&s.q);
            let rhs = c.structure_matrix(&s.q) * &tn;
            worst = worst.max((&lhs - &rhs).amax() / (1.0 + rhs.amax()));
        }
        assert!(checked >= 200, "{name}: {checked} times checked");
        assert!(
            worst < 1e-4,
            "{name}: M q'' + h + g - W T up to {worst:.2e} (relative)"
        );
    }
}

/// Is `W T = force` with `lo <= T <= hi` feasible (clarabel's LP)?
fn feasible(w: &DMatrix<f64>, force: &DVector<f64>, lo: f64, hi: f64) -> bool {
    let (f, m) = (w.nrows(), w.ncols());
    let mut rows: Vec<Vec<f64>> = (0..f).map(|r| (0..m).map(|i| w[(r, i)]).collect()).collect();
    for sign in [1.0, -1.0] {
        for i in 0..m {
            rows.push((0..m).map(|j| if i == j { sign } else { 0.0 }).collect());
        }
    }
    let mut b: Vec<f64> = force.iter().copied().collect();
    b.extend(std::iter::repeat_n(hi, m));
    b.extend(std::iter::repeat_n(-lo, m));
    let settings = DefaultSettings::<f64> {
        verbose: false,
        ..DefaultSettings::default()
    };
    let cones = [ZeroConeT(f), NonnegativeConeT(2 * m)];
    let p = CscMatrix::<f64>::zeros((m, m));
    let mut s = DefaultSolver::new(&p, &vec![0.0; m], &CscMatrix::from(&rows), &b, &cones, settings).unwrap();
    s.solve();
    match s.solution.status {
        SolverStatus::Solved | SolverStatus::AlmostSolved => true,
        SolverStatus::PrimalInfeasible | SolverStatus::AlmostPrimalInfeasible => false,
        other => panic!("clarabel: {other:?}"),
    }
}

/// The hybrid with `extra` more cables (exits on the bottom and the sides, attached at the plate's
/// ends): 3 degrees of freedom on 3 to 5 cables, the redundant ones on the zonotope's facets.
fn hybrid_with(extra: usize) -> Robot {
    let mut p = load("hybrid_3link_welded_3cable").params;
    let spots = [([-0.6, -0.6], [-0.1, 0.0]), ([0.6, -0.6], [0.1, 0.0])];
    for (exit, at) in spots.iter().take(extra) {
        let mut c = p.cables[0].clone();
        c.exit_point_m = *exit;
        c.attachment_body_m = Some(*at);
        p.cables.push(c);
    }
    p.chain = p.chain.as_ref().map(|c| c.with_payload_of(&p));
    Robot::new(p)
}

#[test]
fn the_rows_agree_with_an_lp_on_the_tensions_at_random_path_states() {
    let mut seed = 7u64;
    let mut rnd = move || {
        seed = seed
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        (seed >> 11) as f64 / (1u64 << 53) as f64
    };
    let path = line([0.0, -0.15], [0.2, 0.0], 0.1);
    for extra in 0..=2 {
        let r = hybrid_with(extra);
        let c = chain_of(&r).unwrap();
        let (lo, hi) = (r.params.limits.min_n(), r.params.limits.max_n());
        let (mut inside, mut outside) = (0, 0);
        for _ in 0..300 {
            let s = rnd() * path.length();
            // magnitudes from well inside to far outside the feasible set
            let amp = 10f64.powf(4.5 * rnd() - 0.5);
            let (sdd, x) = (2.0 * amp * (rnd() - 0.5), 0.5 * amp * rnd());
            let jp = joint_point(&c, &path.at(s), None).unwrap();
            let form = path_form(&c, &jp);
            let rows = tension_rows(&c, &jp.q, &form, lo, hi).unwrap();
            let slack = rows
                .iter()
                .map(|r| {
                    let v = r.value(sdd, x);
                    (v - r.lo).min(r.hi - v) / (r.hi - r.lo)
                })
                .fold(f64::INFINITY, f64::min);
            if slack.abs() < 1e-6 {
                continue;
            }
            let lp = feasible(&c.structure_matrix(&jp.q), &form.value(sdd, x), lo, hi);
            assert_eq!(
                slack > 0.0,
                lp,
                "{} cables, s = {s}, sdd = {sdd}, sd^2 = {x}",
                c.cable_count()
            );
            if lp {
                inside += 1
            } else {
                outside += 1
            }
        }
        assert!(
            inside > 20 && outside > 20,
            "{extra}: {inside} inside, {outside} outside"
        );
    }
}

#[test]
fn the_papers_arm_as_a_chain_has_the_arms_time_optimal_duration() {
    use taut_planner::settings::{PlannerSettings, TimingMethod};
    let arm = load("padova_2cable");
    let mut req = taut_planner::paper::t1_request();
    req.settings = PlannerSettings {
        timing: TimingMethod::TimeOptimal,
        grid_points: 400,
        ..Default::default()
    };
    let point = taut_planner::plan(&arm, &req).unwrap();
    let mut p = arm.params.clone();
    p.chain = Some(ChainParams::from_arm(p.arm.as_ref().unwrap(), p.payload.mass_kg));
    p.arm = None;
    let chain_robot = Robot::new(p).with_bounds(req.bounds);
    let PathSpec::Line(l) = &req.path else {
        unreachable!()
    };
    let path = line(l.start_m, l.end_m, 0.0);
    let lim = BodyLimits {
        speed_limit: Some(1.5),
        acceleration_limit: None,
        grid_points: 400,
    };
    let chain = plan_chain(&chain_robot, &path, ChainTiming::TimeOptimal, &lim, 4).unwrap();
    let rel = (chain.duration_s - point.tf_s).abs() / point.tf_s;
    assert!(
        rel < 1e-6,
        "chain {} s, arm {} s (time scale {}), relative {rel:.2e}",
        chain.duration_s,
        point.tf_s,
        chain.time_scale
    );
}

//! Where the moment limits a rigid body's timing. A rotation at a fixed point of a platform
//! whose centre of mass is its origin needs the wrench `(-M g, I phidd)` (no velocity terms):
//! only the moment changes with the motion, so the time-optimal rotation is bang-bang with
//! `phidd in [m_min(phi), m_max(phi)] / I`, the extreme moments the tensions can give with that
//! force, found here by clarabel's LP and integrated on their own. And on a line that rotates
//! the body the duration depends on the rotational inertia (the moment binds), where on the
//! same line at constant orientation it does not.

mod common_body;

use clarabel::solver::SolverStatus;
use common_body::{bang_bang, load, lp};
use nalgebra::Vector3;
use taut_planner::body_plan::{plan_body, BodyLimit, BodyLimits, BodyPlan, BodyTiming};
use taut_planner::path::Line;
use taut_planner::path_spec::PathSpec;
use taut_planner::pose_path::{Orientation, PosePath};
use taut_robot::Robot;

const RHO: f64 = 0.1414;

fn plan(robot: &Robot, path: &PosePath) -> BodyPlan {
    let limits = BodyLimits {
        speed_limit: None,
        acceleration_limit: None,
        grid_points: 1000,
    };
    plan_body(robot, path, BodyTiming::TimeOptimal, &limits, 10).unwrap()
}

/// The extreme moment at pose `q` with the static force (LP: `W T - (0, 0, 1) u = -g`, min or
/// max `u`).
fn moment(robot: &Robot, q: Vector3<f64>, sign: f64) -> f64 {
    let body = robot.body().unwrap();
    let wm = body.structure_matrix(q);
    let b = robot.params.limits;
    let rhs = -body.gravity_wrench(q.z);
    let mut cost = vec![0.0; wm.ncols()];
    cost.push(sign);
    let (st, x) = lp(&wm, Vector3::new(0.0, 0.0, 1.0), rhs, b.min_n(), b.max_n(), &cost);
    assert!(
        matches!(st, SolverStatus::Solved | SolverStatus::AlmostSolved),
        "{st:?} at {q:?}"
    );
    x[wm.ncols()]
}

#[test]
fn a_rotation_at_a_fixed_point_is_bang_bang_on_the_lp_moment_bounds() {
    for (name, half) in [
        ("kntu_planar_4cable_horizontal", 0.5),
        ("kntu_planar_4cable_vertical", 0.2),
    ] {
        let r = load(name);
        let inertia = r.body().unwrap().params.inertia_kgm2;
        let (phi0, phi1) = (-half, half);
        let at = [0.0, 0.0];
        let pose = |phi: f64| Vector3::new(at[0], at[1], phi);
        let acc_max = |phi: f64| moment(&r, pose(phi), -1.0) / inertia;
        let acc_min = |phi: f64| moment(&r, pose(phi), 1.0) / inertia;
        let (tf_ref, phi_switch) = bang_bang(phi0, phi1, acc_max, acc_min, 1e-4);
        let path = PosePath::rotation(at, phi0, phi1, RHO).unwrap();
        let p = plan(&r, &path);
        let rel = (p.duration_s - tf_ref).abs() / tf_ref;
        let facets: Vec<_> = p
            .binding
            .iter()
            .filter_map(|b| match b.limit {
                BodyLimit::Facet {
                    cables,
                    normal,
                    upper,
                } => Some((cables, upper, normal[2])),
                _ => None,
            })
            .collect();
        println!(
            "{name}: rotation {phi0}..{phi1} rad: tf = {:.5} s (planned) vs {tf_ref:.5} s (LP moment bounds, RK4), rel. {rel:.1e}; switch at phi = {phi_switch:.4}; phidd_max(0) = {:.1} rad/s^2; binding facets (cables, upper, nu_z) {facets:?}",
            p.duration_s,
            acc_max(0.0)
        );
        assert!(rel < 2e-3, "{name}: {} vs {tf_ref}", p.duration_s);
        // only facets with a moment component can bind: a = nu_z I phi'
        assert!(
            !facets.is_empty() && facets.iter().all(|f| f.2.abs() > 1e-3),
            "{name}: {facets:?}"
        );
        assert!(p.verification.ok, "{name}: {:?}", p.verification);
        // the bounds on phidd scale with 1 / I, so the duration with sqrt(I)
        let quarter = with_inertia(&r, inertia / 4.0);
        let t_quarter = plan(&quarter, &path).duration_s;
        assert!(
            (p.duration_s / t_quarter - 2.0).abs() < 1e-9,
            "{name}: {} / {t_quarter}",
            p.duration_s
        );
    }
}

fn with_inertia(r: &Robot, inertia: f64) -> Robot {
    let mut p = r.params.clone();
    p.payload.body.as_mut().unwrap().inertia_kgm2 = inertia;
    Robot::new(p)
}

/// The moment's share of a turning line's timing: the same path with the rotational inertia
/// (nearly) removed, `I = 1e-4 kg m^2`, keeps the cable geometry of every pose and drops the
/// moment `I phidd`. At constant orientation the inertia never enters; turning costs time, and
/// the inertia changes the duration (the moment rows bind), in either direction: the moment
/// the motion demands can point along a long or a short direction of the wrench zonotope.
#[test]
fn turning_costs_time_and_the_inertia_enters_through_the_moment() {
    let r = load("kntu_planar_4cable_horizontal");
    let light = with_inertia(&r, 1e-4);
    let pose_line = |a: [f64; 2], b: [f64; 2], o: Orientation| {
        PosePath::new(&PathSpec::Line(Line { start_m: a, end_m: b }), &o, RHO).unwrap()
    };
    let turn = Orientation::Linear {
        start_rad: -0.5,
        end_rad: 0.5,
    };
    let constant = Orientation::Constant { phi_rad: 0.0 };
    let tf = |robot: &Robot, path: &PosePath| plan(robot, path).duration_s;
    let long = pose_line([-0.3, 0.0], [0.3, 0.0], turn.clone());
    let short = pose_line([-0.05, 0.0], [0.05, 0.0], turn);
    let straight = pose_line([-0.3, 0.0], [0.3, 0.0], constant);
    let (t_str, t_str_light) = (tf(&r, &straight), tf(&light, &straight));
    let (t_long, t_long_light) = (tf(&r, &long), tf(&light, &long));
    let (t_short, t_short_light) = (tf(&r, &short), tf(&light, &short));
    println!(
        "KNTU horizontal, tf with I = 0.1 / 1e-4 kg m^2: line (-0.3, 0) -> (0.3, 0) m at phi = 0: {t_str:.5} / {t_str_light:.5} s; the same line turning -0.5..0.5 rad: {t_long:.5} / {t_long_light:.5} s; a 0.1 m line turning -0.5..0.5 rad: {t_short:.5} / {t_short_light:.5} s"
    );
    assert!((t_str - t_str_light).abs() < 1e-12 * t_str);
    assert!(
        t_long > 1.1 * t_str && t_long_light > 1.1 * t_str,
        "{t_long}, {t_long_light} vs {t_str}"
    );
    for (a, b) in [(t_long, t_long_light), (t_short, t_short_light)] {
        assert!((a - b).abs() > 0.03 * a, "the inertia should matter: {a} vs {b}");
    }
}

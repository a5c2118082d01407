//! Time-optimal timing of a rigid body by independent routes: the planned `(sdd, sd^2)` against
//! clarabel's LP feasibility test of the tension distribution at every grid point, its
//! maximality by a brute-force braking test (2 % faster at the fastest point and no tensions can
//! stop the body in time), and a closed form: a vertical line of the mirror-symmetric KNTU
//! platform, where the acceleration bounds are derived by hand and the bang-bang motion is
//! integrated on its own.

mod common_body;

use clarabel::solver::SolverStatus;
use common_body::{bang_bang, feasible, load, lp, table_points};
use nalgebra::Vector3;
use taut_planner::body_plan::{gyration_radius_m, plan_body, BodyLimit, BodyLimits, BodyPlan, BodyTiming};
use taut_planner::path::Line;
use taut_planner::path_spec::PathSpec;
use taut_planner::pose_path::{Orientation, PosePath};
use taut_robot::Robot;

fn limits(grid_points: usize) -> BodyLimits {
    BodyLimits {
        speed_limit: None,
        acceleration_limit: None,
        grid_points,
    }
}

fn line(robot: &Robot, a: [f64; 2], b: [f64; 2], o: Orientation) -> PosePath {
    let rho = gyration_radius_m(&robot.body().unwrap());
    PosePath::new(&PathSpec::Line(Line { start_m: a, end_m: b }), &o, rho).unwrap()
}

fn plan(robot: &Robot, path: &PosePath, n: usize) -> BodyPlan {
    plan_body(robot, path, BodyTiming::TimeOptimal, &limits(n), 10).unwrap()
}

/// The wrench for the motion `(s, sd, sdd)` from the equations of motion (not the rows).
fn wrench(
    robot: &Robot,
    path: &PosePath,
    s: f64,
    sd: f64,
    sdd: f64,
) -> (Vector3<f64>, nalgebra::DMatrix<f64>) {
    let body = robot.body().unwrap();
    let p = path.at(s);
    let w = body.required_wrench(p.q, p.dq * sd, p.dq * sdd + p.ddq * sd * sd);
    (w, body.structure_matrix(p.q))
}

#[test]
fn the_plan_is_feasible_by_lp_and_maximal_by_brute_force() {
    for (name, path_of) in [
        ("kntu_planar_4cable_vertical", 0usize),
        ("kntu_planar_4cable_horizontal", 1),
        ("suspended_3cable_body", 2),
    ] {
        let r = load(name);
        let path = match path_of {
            0 => line(
                &r,
                [-0.4, -0.3],
                [0.3, 0.2],
                Orientation::Linear {
                    start_rad: -0.2,
                    end_rad: 0.3,
                },
            ),
            1 => line(
                &r,
                [-0.4, 0.2],
                [0.4, -0.2],
                Orientation::Linear {
                    start_rad: 0.3,
                    end_rad: -0.3,
                },
            ),
            _ => line(
                &r,
                [-0.03, -0.3],
                [0.03, -0.12],
                Orientation::Constant { phi_rad: 0.0 },
            ),
        };
        let n = 600;
        let p = plan(&r, &path, n);
        let b = r.params.limits;
        let (lo, hi) = (b.min_n(), b.max_n());
        let pts = table_points(&p.profile);
        // (1) feasible at every grid point with both adjacent interval accelerations
        for &(s, sd, u0, u1) in &pts {
            for u in [u0, u1] {
                let (w, wm) = wrench(&r, &path, s, sd, u);
                assert!(
                    feasible(&wm, w, lo, hi),
                    "{name}: s = {s}, sd = {sd}, sdd = {u}: LP infeasible"
                );
            }
        }
        // (2) maximal: from the fastest grid point, 2 % faster, the hardest braking the LP allows
        // (min sdd with W T - a sdd = b sd^2 + c) cannot stop the body at the end
        let k_star = (0..pts.len())
            .max_by(|&i, &j| pts[i].1.total_cmp(&pts[j].1))
            .unwrap();
        let body = r.body().unwrap();
        let brake = |factor: f64| -> Option<f64> {
            let mut x = (factor * pts[k_star].1).powi(2);
            for k in k_star..pts.len() - 1 {
                let s = pts[k].0;
                let q = path.at(s);
                let pw = body.path_wrench(q.q, q.dq, q.ddq);
                let wm = body.structure_matrix(q.q);
                let mut cost = vec![0.0; wm.ncols()];
                cost.push(1.0);
                let (st, sol) = lp(&wm, pw.a, pw.b * x + pw.c, lo, hi, &cost);
                match st {
                    SolverStatus::Solved | SolverStatus::AlmostSolved => {}
                    _ => return None, // too fast for any tensions here
                }
                let u = sol[wm.ncols()];
                x += 2.0 * (pts[k + 1].0 - s) * u;
                if x <= 0.0 {
                    return Some(0.0); // stopped before the end: this speed was not too fast
                }
            }
            Some(x)
        };
        let faster = brake(1.02);
        assert!(
            faster.is_none_or(|x| x > 0.0),
            "{name}: 2 % faster still stops: {faster:?}"
        );
        // the same test passes at the planned speed, 2 % slower (it can fail)
        let slower = brake(0.98);
        assert_eq!(slower, Some(0.0), "{name}: 2 % slower cannot stop: {slower:?}");
        let facets: Vec<_> = p
            .binding
            .iter()
            .filter_map(|b| match b.limit {
                BodyLimit::Facet { cables, upper, .. } => Some((cables, upper)),
                _ => None,
            })
            .collect();
        println!(
            "{name}: tf = {:.4} s, fastest at s = {:.4} m (sd = {:.4} m/s), binding facets {:?}, 1.02x leaves {faster:?}",
            p.duration_s, pts[k_star].0, pts[k_star].1, facets
        );
        assert!(
            p.verification.ok && p.time_scale == 1.0,
            "{name}: {:?}",
            p.verification
        );
    }
}

/// KNTU vertical (mirror-symmetric in x), a vertical line at `x = 0`, `phi = 0`: the wrench is
/// `(0, M (ydd + g), 0)` (no velocity terms: `q'' = 0`, `phid = 0`). The largest upward force
/// with tensions in `[lo, hi]` puts the upper cables (sin > 0) at `hi` and the lower at `lo`;
/// mirror-equal tensions give no horizontal force and no moment, so that maximum is feasible:
/// `ydd_max(y) = (2 hi s_top + 2 lo s_bot) / M - g`, `ydd_min(y) = (2 lo s_top + 2 hi s_bot) / M - g`
/// with `s_top = (1.05 - y) / |(0.97, 1.05 - y)|` and `s_bot = -(1.05 + y) / |(0.97, 1.05 + y)|`.
#[test]
fn a_vertical_line_of_a_symmetric_platform_is_bang_bang_with_the_hand_derived_bounds() {
    let r = load("kntu_planar_4cable_vertical");
    let b = r.params.limits;
    let (lo, hi) = (b.min_n(), b.max_n());
    let (mass, g) = (5.0, 9.81);
    let s_top = |y: f64| (1.05 - y) / (0.97f64.powi(2) + (1.05 - y).powi(2)).sqrt();
    let s_bot = |y: f64| -(1.05 + y) / (0.97f64.powi(2) + (1.05 + y).powi(2)).sqrt();
    let acc_max = |y: f64| (2.0 * hi * s_top(y) + 2.0 * lo * s_bot(y)) / mass - g;
    let acc_min = |y: f64| (2.0 * lo * s_top(y) + 2.0 * hi * s_bot(y)) / mass - g;
    let (y0, y1) = (-0.4, 0.4);
    let (tf_ref, y_switch) = bang_bang(y0, y1, acc_max, acc_min, 1e-6);
    let path = line(&r, [0.0, y0], [0.0, y1], Orientation::Constant { phi_rad: 0.0 });
    let p = plan(&r, &path, 1000);
    let rel = (p.duration_s - tf_ref).abs() / tf_ref;
    println!(
        "vertical line: tf = {:.6} s (planned) vs {:.6} s (hand bounds, RK4), rel. {rel:.2e}; switch at y = {y_switch:.4} m; ydd_max {:.3}..{:.3}, ydd_min {:.3}..{:.3} m/s^2",
        p.duration_s,
        tf_ref,
        acc_max(y1),
        acc_max(y0),
        acc_min(y0),
        acc_min(y1)
    );
    assert!(rel < 1e-3, "tf {} vs {tf_ref}", p.duration_s);
    // bang-bang: every interval's acceleration at one of the hand bounds (of its ends)
    let pts = table_points(&p.profile);
    for w in pts.windows(2) {
        let (ya, yb) = (y0 + w[0].0, y0 + w[1].0);
        let u = w[0].3;
        let up = acc_max(ya).min(acc_max(yb));
        let down = acc_min(ya).max(acc_min(yb));
        let near = |v: f64| (u - v).abs() < 1e-3 * v.abs().max(1.0);
        let at_switch = ya <= y_switch + 2e-3 && yb >= y_switch - 2e-3;
        assert!(
            near(up) || near(down) || at_switch,
            "y {ya}..{yb}: sdd {u}, bounds {up}, {down}"
        );
        if yb < y_switch - 2e-3 {
            assert!(near(up), "accelerating at y = {ya}: {u} vs {up}");
        }
        if ya > y_switch + 2e-3 {
            assert!(near(down), "braking at y = {ya}: {u} vs {down}");
        }
    }
}

/// The body rests at both ends: an end pose the cables cannot hold is refused before timing (the
/// time-optimal profile's last deceleration would hide it at the grid's end).
#[test]
fn an_end_the_cables_cannot_hold_at_rest_is_refused() {
    let r = load("kntu_planar_4cable_vertical");
    let path = line(
        &r,
        [-0.5, -0.4],
        [0.4, 0.5],
        Orientation::Linear {
            start_rad: -0.3,
            end_rad: 0.4,
        },
    );
    let e = plan_body(&r, &path, BodyTiming::TimeOptimal, &limits(200), 10).unwrap_err();
    let msg = e.to_string();
    assert!(msg.starts_with(&format!("s = {:.4} m: ", path.length())), "{msg}");
    assert!(
        msg.contains("no tensions in [0.001, 60] N give the wrench (0.000 N, 49.050 N, 0.000 N m)"),
        "{msg}"
    );
}

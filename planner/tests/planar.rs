//! Planning for the point-mass family (issue 14), each fact by an independent route: the
//! time-optimal timing of a vertical line under two symmetric cables against the bang-bang motion
//! integrated from the closed-form acceleration bounds; time-optimal never slower than the
//! quintic; every dense sample of every plan balanced by tensions in bounds (the exact
//! distribution, not the wrench rows the planner used); the quintic's `tf` tight at the grid.

use std::path::Path as FsPath;
use taut_planner::path::{Arc, Line, Path};
use taut_planner::planar::{
    plan_planar, plan_quintic, plan_time_optimal, quintic_min_time, PlanarPlanError, PlanarSettings,
    PlanarTiming,
};
use taut_robot::planar::PlanarRobot;
use taut_robot::Reference;

/// The robot file with tension bounds [0, 200] N (the cases below were chosen for those; the
/// library's 3- and 4-cable files use [5, 100] N).
fn load(name: &str) -> PlanarRobot {
    let r = PlanarRobot::load(
        &FsPath::new(env!("CARGO_MANIFEST_DIR")).join(format!("../assets/robots/{name}.toml")),
    )
    .unwrap();
    let mut p = r.params.clone();
    p.limits = taut_robot::TensionBounds::new(0.0, 200.0).unwrap();
    PlanarRobot::new(p)
}

fn line(a: [f64; 2], b: [f64; 2]) -> Line {
    Line { start_m: a, end_m: b }
}

#[test]
fn vertical_line_under_two_symmetric_cables_is_the_closed_form_bang_bang() {
    // exits (-0.5, 0.554), (0.5, 0.554), m = 2 kg: on x = 0 both tensions equal T and
    // 2 T sin(theta) = m (g + ydd), sin(theta) = dy / sqrt(0.25 + dy^2), dy = 0.554 - y; so
    // -g + 2 t_lo sin/m <= ydd <= 2 t_hi sin/m - g. Going up from rest to rest the fastest motion
    // accelerates at the upper bound, then decelerates at the lower one (almost free fall).
    let r = load("point_mass_2cable");
    let settings = PlanarSettings::default();
    let (y0, y1) = (-0.4, 0.2);
    let plan = plan_time_optimal(&r, &line([0.0, y0], [0.0, y1]), &settings).unwrap();
    let b = r.params.limits;
    let shrink = settings.margin * b.span_n();
    let (t_lo, t_hi) = (b.min_n() + shrink, b.max_n() - shrink);
    let (mass, g) = (r.params.payload.mass_kg, r.params.gravity_mps2.magnitude());
    let sin = |y: f64| {
        let dy = 0.554 - y;
        dy / (0.25 + dy * dy).sqrt()
    };
    let a_max = |y: f64| 2.0 * t_hi * sin(y) / mass - g;
    let a_min = |y: f64| 2.0 * t_lo * sin(y) / mass - g;
    // v^2 from the start at a_max and from the end at a_min, on a fine grid (trapezoids)
    let n = 200_000;
    let h = (y1 - y0) / n as f64;
    let mut fwd = vec![0.0; n + 1];
    let mut bwd = vec![0.0; n + 1];
    for k in 0..n {
        let (ya, yb) = (y0 + h * k as f64, y0 + h * (k + 1) as f64);
        fwd[k + 1] = fwd[k] + h * (a_max(ya) + a_max(yb));
    }
    for k in (0..n).rev() {
        let (ya, yb) = (y0 + h * k as f64, y0 + h * (k + 1) as f64);
        bwd[k] = bwd[k + 1] - h * (a_min(ya) + a_min(yb));
    }
    let v: Vec<f64> = (0..=n).map(|k| fwd[k].min(bwd[k]).sqrt()).collect();
    let tf: f64 = (0..n).map(|k| 2.0 * h / (v[k] + v[k + 1])).sum();
    let rel = (plan.tf_s - tf).abs() / tf;
    assert!(
        rel < 2e-3,
        "TOPP-RA {} s vs closed form {tf} s ({rel:e})",
        plan.tf_s
    );
    assert!(plan.time_scale < 1.0 + 1e-3, "{}", plan.time_scale);
    // and the planned acceleration never exceeds the closed-form bound at any dense sample
    for k in 0..=2000 {
        let p = plan.sample(plan.tf_s * k as f64 / 2000.0);
        assert!(p.xdd.x.abs() < 1e-9);
        assert!(
            p.xdd.y <= a_max(p.x.y) + 1e-3 * a_max(p.x.y) && p.xdd.y >= -g - 1e-6,
            "{p:?}"
        );
    }
    // the start accelerates at the bound (tension limit active), the end at free fall
    let first = plan.sample(1e-6);
    assert!(
        (first.xdd.y - a_max(y0)).abs() < 1e-2 * a_max(y0),
        "{} vs {}",
        first.xdd.y,
        a_max(y0)
    );
    let last = plan.sample(plan.tf_s - 1e-6);
    assert!(
        (last.xdd.y - a_min(y1)).abs() < 1e-2 * g,
        "{} vs {}",
        last.xdd.y,
        a_min(y1)
    );
}

fn cases() -> Vec<(PlanarRobot, PathCase)> {
    vec![
        (
            load("point_mass_2cable"),
            PathCase::Line(line([-0.3, -0.3], [0.25, 0.1])),
        ),
        (load("point_mass_2cable"), PathCase::Arc(arc(0.15))),
        (
            load("point_mass_3cable"),
            PathCase::Line(line([-0.2, 0.2], [0.3, -0.3])),
        ),
        (load("point_mass_3cable"), PathCase::Arc(arc(0.2))),
        (
            load("point_mass_4cable"),
            PathCase::Line(line([-0.35, -0.4], [0.35, 0.4])),
        ),
        (load("point_mass_4cable"), PathCase::Arc(arc(0.3))),
    ]
}

fn arc(radius: f64) -> Arc {
    Arc {
        center_m: [0.0, -0.05],
        radius_m: radius,
        start_angle_rad: -1.0,
        sweep_rad: 5.0,
    }
}

enum PathCase {
    Line(Line),
    Arc(Arc),
}

/// Every one of `samples` time samples: the exact distribution finds tensions within the bounds
/// that balance `m (xdd - g)` (checked as `W T = w` here).
fn assert_dense_tensions<P: Path + Clone>(plan: &taut_planner::planar::PlanarPlan<P>, samples: usize) {
    let r = &plan.robot;
    let b = r.params.limits;
    for k in 0..samples {
        let t = plan.tf_s * k as f64 / (samples - 1) as f64;
        let tens = plan
            .tensions_at(t)
            .unwrap_or_else(|e| panic!("{}: t = {t}: {e}", r.params.name));
        let p = plan.sample(t);
        let w = r.payload_wrench(p.xdd);
        let res = r.structure_matrix(p.x) * &tens - nalgebra::DVector::from_column_slice(w.as_slice());
        assert!(
            res.norm() < 1e-9 * b.max_n(),
            "{}: t = {t}: |W T - w| = {:e}, T = {tens}",
            r.params.name,
            res.norm()
        );
        assert!(tens.iter().all(|&v| v >= b.min_n() && v <= b.max_n()));
    }
}

fn run<P: Path + Clone>(r: &PlanarRobot, path: &P) {
    let s = PlanarSettings::default();
    let q = plan_quintic(r, path, &s).unwrap();
    let o = plan_time_optimal(r, path, &s).unwrap();
    assert!(
        o.tf_s <= q.tf_s * (1.0 + 1e-9),
        "{}: time-optimal {} > quintic {}",
        r.params.name,
        o.tf_s,
        q.tf_s
    );
    for plan in [&q, &o] {
        assert!(plan.verification.passed() && plan.verification.samples == 10_000);
        assert_dense_tensions(plan, 10_000);
        // the reference: at rest at both ends, at the path's ends
        let (a, e) = (plan.reference_at(0.0), plan.reference_at(plan.duration_s()));
        assert!((a.x_m - path.at(0.0).x).norm() < 1e-12 && (e.x_m - path.at(path.length()).x).norm() < 1e-9);
        assert!(a.xd_mps.norm() < 1e-9 && e.xd_mps.norm() < 1e-6);
        assert_eq!(plan.start_m(), path.at(0.0).x);
    }
}

#[test]
fn time_optimal_is_never_slower_than_the_quintic_and_every_dense_sample_has_tensions() {
    for (r, mk) in cases() {
        match mk {
            PathCase::Line(l) => run(&r, &l),
            PathCase::Arc(a) => run(&r, &a),
        }
    }
}

#[test]
fn quintic_time_is_tight_at_the_grid() {
    // at the returned tf every grid point has tensions within the tightened bounds, and 0.1 %
    // faster some grid point has none (the exact distribution, at the quintic's (s, sd, sdd)
    // computed here by inverting s(t) numerically)
    for (r, mk) in cases() {
        let PathCase::Line(path) = mk else { continue };
        let s = PlanarSettings::default();
        let tf = quintic_min_time(&r, &path, &s).unwrap();
        let b = r.params.limits;
        let shrink = s.margin * b.span_n();
        let len = path.length();
        let feasible_at = |tf: f64| {
            (0..s.grid_points).all(|k| {
                let sk = len * k as f64 / (s.grid_points - 1) as f64;
                // t with s(t) = sk by bisection on the quintic
                let q = taut_planner::quintic::Quintic {
                    length: len,
                    tf_s: tf,
                };
                let (mut lo, mut hi) = (0.0, tf);
                for _ in 0..80 {
                    let mid = 0.5 * (lo + hi);
                    if q.eval(mid).0 < sk {
                        lo = mid
                    } else {
                        hi = mid
                    }
                }
                let (_, sd, sdd) = q.eval(0.5 * (lo + hi));
                let pp = path.at(sk);
                let w = r.payload_wrench(pp.dx * sdd + pp.ddx * sd * sd);
                r.distribute_exact_within(pp.x, w, b.min_n() + shrink * 0.999, b.max_n() - shrink * 0.999)
                    .is_ok()
            })
        };
        assert!(feasible_at(tf), "{}: infeasible at tf = {tf}", r.params.name);
        assert!(
            !feasible_at(tf * 0.999),
            "{}: feasible faster than tf = {tf}",
            r.params.name
        );
    }
}

#[test]
fn speed_limit_holds_and_binds() {
    let r = load("point_mass_4cable");
    let path = line([-0.35, -0.4], [0.35, 0.4]);
    let free = plan_time_optimal(&r, &path, &PlanarSettings::default()).unwrap();
    let v_free = (0..=1000)
        .map(|k| free.sample(free.tf_s * k as f64 / 1000.0).ld)
        .fold(0.0, f64::max);
    let v = 0.5 * v_free;
    for timing in [PlanarTiming::Quintic, PlanarTiming::TimeOptimal] {
        let s = PlanarSettings {
            speed_limit: Some(v),
            ..PlanarSettings::default()
        };
        let p = plan_planar(&r, &path, timing, &s).unwrap();
        let top = (0..=10_000)
            .map(|k| p.sample(p.tf_s * k as f64 / 10_000.0).ld)
            .fold(0.0, f64::max);
        assert!(
            top <= v * (1.0 + 1e-9) && top > 0.99 * v,
            "{timing:?}: peak {top} vs limit {v}"
        );
    }
}

#[test]
fn bad_paths_and_settings_are_clear_errors() {
    let r = load("point_mass_2cable");
    // above the exits' line the weight cannot be held
    let e = plan_time_optimal(&r, &line([0.0, 0.0], [0.0, 0.6]), &PlanarSettings::default()).unwrap_err();
    assert!(matches!(e, PlanarPlanError::OutsideWorkspace { .. }), "{e}");
    assert!(e.to_string().contains("wrench-feasible static workspace"), "{e}");
    let bad = PlanarSettings {
        grid_points: 1,
        ..PlanarSettings::default()
    };
    let e = plan_quintic(&r, &line([0.0, 0.0], [0.1, 0.0]), &bad).unwrap_err();
    assert!(e.to_string().contains("`grid_points` = 1"), "{e}");
    let bad = PlanarSettings {
        speed_limit: Some(-1.0),
        ..PlanarSettings::default()
    };
    let e = plan_quintic(&r, &line([0.0, 0.0], [0.1, 0.0]), &bad).unwrap_err();
    assert!(e.to_string().contains("speed_limit"), "{e}");
    // through an exit: degenerate
    let e =
        plan_time_optimal(&r, &line([-0.2, 0.554], [0.2, 0.554]), &PlanarSettings::default()).unwrap_err();
    assert!(matches!(e, PlanarPlanError::Degenerate { .. }), "{e}");
}

#[test]
fn too_fast_a_timing_is_reported_with_its_facet_and_the_closed_form_time_scale() {
    // the time-optimal profile 10 % faster: the dense verification fails, names a facet whose
    // slab the wrench leaves (checked here against the exact distribution: no tensions there),
    // and its time scale makes the same samples pass again
    use taut_planner::planar::verify_planar;
    let r = load("point_mass_4cable");
    let path = line([-0.35, -0.4], [0.35, 0.4]);
    let plan = plan_time_optimal(&r, &path, &PlanarSettings::default()).unwrap();
    let fast = plan.profile.time_scaled(0.9);
    let v = verify_planar(&r, &path, &fast, 10_000);
    assert!(!v.passed() && v.violation_count >= v.violations.len() && !v.violations.is_empty());
    for f in &v.violations {
        let p = taut_planner::planar::sample_planar(&path, &fast, f.time_s, &mut Default::default());
        assert!(r.distribute_exact(p.x, r.payload_wrench(p.xdd)).is_err(), "{f:?}");
        assert!(f.excess_n > 0.0 && f.cable < 4);
    }
    assert!(
        v.required_time_scale > 1.0 && v.required_time_scale < 1.0 / 0.9 + 1e-6,
        "{}",
        v.required_time_scale
    );
    let fixed = verify_planar(
        &r,
        &path,
        &fast.time_scaled(v.required_time_scale * (1.0 + 1e-9)),
        10_000,
    );
    assert!(fixed.passed(), "{:?}", fixed.violations.first());
}

#[test]
fn time_optimal_stops_at_the_corners_of_a_polyline() {
    use taut_planner::waypoints::Waypoints;
    let r = load("point_mass_4cable");
    let path = Waypoints::new(vec![[-0.3, -0.3], [0.2, -0.2], [0.0, 0.3]]).unwrap();
    let corner = path.breakpoints()[0];
    let plan = plan_time_optimal(&r, &path, &PlanarSettings::default()).unwrap();
    let k = plan
        .grid
        .iter()
        .position(|s| (s - corner).abs() < 1e-12)
        .expect("corner on the grid");
    let taut_planner::profile::Profile::Table(tp) = &plan.profile else {
        panic!("a table profile")
    };
    assert_eq!(tp.ld[k], 0.0);
    // the rows on both sides of the corner describe the motion: no repair needed beyond round-off
    assert!(plan.time_scale < 1.0 + 1e-3, "{}", plan.time_scale);
    assert_dense_tensions(&plan, 10_000);
    assert!(matches!(
        plan_quintic(&r, &path, &PlanarSettings::default()),
        Err(PlanarPlanError::Corner { .. })
    ));
}

//! Planning for point payloads without an arm, each fact by an independent route: the
//! time-optimal timing of a vertical line under two symmetric cables against the bang-bang motion
//! integrated from the closed-form acceleration bounds; the speed limit held and binding; a
//! too-fast timing caught by the dense verification with the closed-form time scale that repairs
//! it; clear errors for paths the payload cannot rest on.

use std::path::Path as FsPath;
use taut_planner::fastmodel::FastModel;
use taut_planner::optimal::GRID_MARGIN;
use taut_planner::prelude::*;
use taut_planner::verify::{verify_with, VerifyOptions};
use taut_robot::Robot;

/// The robot file with tension bounds [0, 200] N (the cases below were chosen for those; the
/// library's 3- and 4-cable files use [5, 100] N).
fn load(name: &str) -> Robot {
    let r =
        Robot::load(&FsPath::new(env!("CARGO_MANIFEST_DIR")).join(format!("../assets/robots/{name}.toml")))
            .unwrap();
    r.with_bounds(TensionBounds::new(0.0, 200.0).unwrap())
}

fn line(a: [f64; 2], b: [f64; 2]) -> PathSpec {
    PathSpec::Line(Line { start_m: a, end_m: b })
}

fn request(path: PathSpec, timing: TimingMethod, speed: f64) -> PlanRequest {
    PlanRequest {
        path,
        speed_limit: SpeedLimit::Value(speed),
        bounds: TensionBounds::new(0.0, 200.0).unwrap(),
        settings: PlannerSettings {
            timing,
            motor_torque_limits: false,
            ..Default::default()
        },
    }
}

#[test]
fn vertical_line_under_two_symmetric_cables_is_the_closed_form_bang_bang() {
    // exits (-0.5, 0.554), (0.5, 0.554), m = 2 kg: on x = 0 both tensions equal T and
    // 2 T sin(theta) = m (g + ydd), sin(theta) = dy / sqrt(0.25 + dy^2), dy = 0.554 - y; so
    // -g + 2 t_lo sin/m <= ydd <= 2 t_hi sin/m - g. Going up from rest to rest the fastest motion
    // accelerates at the upper bound, then decelerates at the lower one (almost free fall).
    let r = load("point_mass_2cable");
    let (y0, y1) = (-0.4, 0.2);
    let plan = plan(
        &r,
        &request(line([0.0, y0], [0.0, y1]), TimingMethod::TimeOptimal, 100.0),
    )
    .unwrap();
    let b = r.params.limits;
    let shrink = GRID_MARGIN * b.span_n();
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
    let mut fwd = vec![0.0f64; n + 1];
    let mut bwd = vec![0.0f64; n + 1];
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
    assert!(plan.repair_time_scale < 1.0 + 1e-3, "{}", plan.repair_time_scale);
    // the planned acceleration never exceeds the closed-form bound at any dense sample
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

#[test]
fn speed_limit_holds_and_binds() {
    let r = load("point_mass_4cable");
    let path = line([-0.35, -0.4], [0.35, 0.4]);
    let free = plan(&r, &request(path.clone(), TimingMethod::TimeOptimal, 100.0)).unwrap();
    let v_free = (0..=1000)
        .map(|k| free.sample(free.tf_s * k as f64 / 1000.0).ld)
        .fold(0.0, f64::max);
    let v = 0.5 * v_free;
    for timing in [TimingMethod::Quintic, TimingMethod::TimeOptimal] {
        let p = plan(&r, &request(path.clone(), timing, v)).unwrap();
        let top = (0..=10_000)
            .map(|k| p.sample(p.tf_s * k as f64 / 10_000.0).ld)
            .fold(0.0, f64::max);
        assert!(
            top <= v * (1.0 + 1e-9) && top > 0.99 * v,
            "{timing}: peak {top} vs limit {v}"
        );
    }
}

#[test]
fn a_too_fast_timing_fails_with_the_closed_form_time_scale_that_repairs_it() {
    // the time-optimal profile 10 % faster: the dense verification fails at samples where the
    // exact distribution finds no tensions, and its time scale makes the same samples pass again
    let r = load("point_mass_4cable");
    let path = line([-0.35, -0.4], [0.35, 0.4]);
    let p = plan(&r, &request(path.clone(), TimingMethod::TimeOptimal, 100.0)).unwrap();
    let fast = p.profile.time_scaled(0.9);
    let model = FastModel::new(&r);
    let opts = VerifyOptions {
        samples: 10_000,
        bounds: r.params.limits,
        torque: false,
        margin_n: 0.0,
        speed_limit: None,
    };
    let v = verify_with(&model, &path, &fast, &opts);
    assert!(!v.ok);
    let worst = (0..4)
        .map(|i| v.bound_min_n - v.tension_min_n[i])
        .fold(f64::NEG_INFINITY, f64::max);
    assert!(worst > 0.0, "a tension below its bound: {:?}", v.tension_min_n);
    let scale = v.min_time_scale.unwrap();
    assert!(scale > 1.0 && scale < 1.0 / 0.9 + 1e-6, "{scale}");
    let fixed = verify_with(&model, &path, &fast.time_scaled(scale * (1.0 + 1e-9)), &opts);
    assert!(fixed.ok, "{:?}", fixed.tension_min_n);
}

#[test]
fn bad_paths_are_clear_errors() {
    let r = load("point_mass_2cable");
    // ending above the exits' line: the weight cannot be held at rest there
    let e = plan(
        &r,
        &request(line([0.0, 0.0], [0.0, 0.6]), TimingMethod::TimeOptimal, 1.0),
    )
    .unwrap_err();
    assert!(matches!(e, PlanError::OutsideSew { .. }), "{e}");
    assert!(e.to_string().contains("static equilibrium workspace"), "{e}");
    // through an exit: the cables do not span the plane there
    let e = plan(
        &r,
        &request(line([-0.2, 0.554], [0.2, 0.554]), TimingMethod::TimeOptimal, 1.0),
    )
    .unwrap_err();
    assert!(matches!(e, PlanError::Model { .. }), "{e}");
}

//! The drive torque limits of a rigid body's timing: at off-grid times of the timed plan the
//! motor torque `u_i = r_i T_i + J_i betadd_i + cv_i betad_i` is recomputed by a route
//! independent of the planner's rows and of its verification (the pose of the profile, its
//! rate and acceleration and the pulley's by central finite differences of the pose and of
//! the attachment lengths `|a_i - x - R(phi) b_i|`, the tensions by the exact distribution of
//! the wrench of the equations of motion) and must lie within `motor_torque_max_nm`; with the
//! limit lowered below the torques a free timing needs, the limit binds (the plan is slower and
//! reaches it) and still holds.

mod common_body;

use common_body::load;
use nalgebra::Vector3;
use taut_planner::actuation::Drive;
use taut_planner::body_drives::body_drives;
use taut_planner::body_plan::{
    gyration_radius_m, plan_body_with, BodyLimit, BodyLimits, BodyPlan, BodyTiming,
};
use taut_planner::path::Line;
use taut_planner::path_spec::PathSpec;
use taut_planner::pose_path::{Orientation, PosePath};
use taut_robot::Robot;

const SAMPLES: usize = 211;

fn limits() -> BodyLimits {
    BodyLimits {
        speed_limit: None,
        acceleration_limit: None,
        grid_points: 300,
    }
}

fn pose(p: &BodyPlan, t: f64) -> Vector3<f64> {
    let s = p.sample_pose(t);
    Vector3::new(s.x_m.x, s.x_m.y, s.phi_rad)
}

/// The largest `|u_i| / limit_i` over [`SAMPLES`] off-grid times, and the largest `|u_i|`.
fn torque_ratio(r: &Robot, p: &BodyPlan, drives: &[Drive]) -> (f64, f64) {
    let body = r.body().unwrap();
    let h = 1e-5;
    let (mut ratio, mut peak) = (0.0f64, 0.0f64);
    for k in 0..SAMPLES {
        // golden-ratio fractions of the duration, kept 2h from the ends
        let f = (k as f64 * 0.618_033_988_749_895 + 0.05) % 1.0;
        let t = 2.0 * h + f * (p.duration_s - 4.0 * h);
        let (qm, q0, qp) = (pose(p, t - h), pose(p, t), pose(p, t + h));
        let qd = (qp - qm) / (2.0 * h);
        let qdd = (qp - 2.0 * q0 + qm) / (h * h);
        let tensions = body.motion_tensions(q0, qd, qdd).unwrap();
        let (lm, l0, lp) = (body.lengths(qm), body.lengths(q0), body.lengths(qp));
        for (i, d) in drives.iter().enumerate() {
            let ld = (lp[i] - lm[i]) / (2.0 * h);
            let ldd = (lp[i] - 2.0 * l0[i] + lm[i]) / (h * h);
            let (betad, betadd) = (-ld / d.radius_m, -ldd / d.radius_m);
            let u = d.radius_m * tensions[i] + d.inertia_kgm2 * betadd + d.damping_nms * betad;
            ratio = ratio.max(u.abs() / d.torque_max_nm);
            peak = peak.max(u.abs());
        }
    }
    (ratio, peak)
}

/// The largest static torque `r_i T_i` along the path (at rest), N m.
fn static_peak(r: &Robot, path: &PosePath, drives: &[Drive]) -> f64 {
    let body = r.body().unwrap();
    (0..=100)
        .map(|k| {
            let q = path.at(path.length() * k as f64 / 100.0).q;
            let t = body.static_tensions(q).unwrap();
            drives
                .iter()
                .enumerate()
                .map(|(i, d)| (d.radius_m * t[i]).abs())
                .fold(0.0, f64::max)
        })
        .fold(0.0, f64::max)
}

fn cases() -> Vec<(&'static str, Robot, PosePath)> {
    let kntu = load("kntu_planar_4cable_vertical");
    let rho = gyration_radius_m(&kntu.body().unwrap());
    let line = PosePath::new(
        &PathSpec::Line(Line {
            start_m: [-0.4, -0.3],
            end_m: [0.3, 0.2],
        }),
        &Orientation::Linear {
            start_rad: -0.2,
            end_rad: 0.3,
        },
        rho,
    )
    .unwrap();
    let sus = load("suspended_3cable_body");
    let rho = gyration_radius_m(&sus.body().unwrap());
    let short = PosePath::new(
        &PathSpec::Line(Line {
            start_m: [-0.03, -0.3],
            end_m: [0.03, -0.12],
        }),
        &Orientation::Constant { phi_rad: 0.0 },
        rho,
    )
    .unwrap();
    vec![
        ("kntu_planar_4cable_vertical", kntu, line),
        ("suspended_3cable_body", sus, short),
    ]
}

#[test]
fn the_time_optimal_timing_keeps_every_drive_within_its_torque_limit() {
    for (name, r, path) in cases() {
        let drives = body_drives(&r.body().unwrap());
        let plan = |d: Option<&[Drive]>| {
            plan_body_with(&r, &path, BodyTiming::TimeOptimal, &limits(), 4, d)
                .unwrap_or_else(|e| panic!("{name}: {e}"))
        };
        let free = plan(None);
        let (_, free_peak) = torque_ratio(&r, &free, &drives);
        let at_rest = static_peak(&r, &path, &drives);
        // the robot file's limits
        let own = plan(Some(&drives));
        let (ratio, _) = torque_ratio(&r, &own, &drives);
        assert!(ratio <= 1.0 + 1e-3, "{name}: |u| / limit reaches {ratio}");
        assert!(own.verification.torque_limit_nm.len() == drives.len(), "{name}");
        // a limit between the static torques and the free timing's peak binds
        let limit = at_rest + 0.5 * (free_peak - at_rest);
        let lowered: Vec<Drive> = drives
            .iter()
            .map(|d| Drive {
                torque_max_nm: limit,
                ..*d
            })
            .collect();
        let bound = plan(Some(&lowered));
        let (ratio, peak) = torque_ratio(&r, &bound, &lowered);
        println!(
            "{name}: static peak {at_rest:.4} N m, free peak {free_peak:.4} N m in {:.4} s; limit {limit:.4} N m: \
             {:.4} s, peak {peak:.4} N m (ratio {ratio:.5})",
            free.duration_s, bound.duration_s
        );
        assert!(ratio <= 1.0 + 1e-3, "{name}: |u| / limit reaches {ratio}");
        assert!(
            ratio >= 0.97,
            "{name}: the lowered limit is not reached ({ratio})"
        );
        assert!(
            bound.duration_s > free.duration_s * 1.01,
            "{name}: {} s with the limit, {} s without",
            bound.duration_s,
            free.duration_s
        );
        assert!(
            bound
                .binding
                .iter()
                .any(|b| matches!(b.limit, BodyLimit::Torque { .. })),
            "{name}: {:?}",
            bound.binding
        );
    }
}

#[test]
fn a_torque_limit_below_the_static_torque_is_refused_where_it_fails() {
    let (name, r, path) = cases().remove(0);
    let drives = body_drives(&r.body().unwrap());
    let at_rest = static_peak(&r, &path, &drives);
    let lowered: Vec<Drive> = drives
        .iter()
        .map(|d| Drive {
            torque_max_nm: 0.5 * at_rest,
            ..*d
        })
        .collect();
    let e = plan_body_with(&r, &path, BodyTiming::TimeOptimal, &limits(), 4, Some(&lowered))
        .expect_err(name)
        .to_string();
    assert!(e.contains("s = ") && e.contains("torque"), "{name}: {e}");
}

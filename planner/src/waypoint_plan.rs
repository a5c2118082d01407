//! Planning a polyline through waypoints: each straight segment is planned rest to rest on its
//! own, and the plans are stitched back to back in time (grids, envelopes, active limits and
//! verifications shifted to the whole path's coordinate and clock).

use crate::constraints::{CriticalAcceleration, Envelope, EnvelopePoint, GridPoint};
use crate::error::PlanError;
use crate::optimal::ActiveLimit;
use crate::path::Path;
use crate::path_spec::PathSpec;
use crate::plan::Plan;
use crate::profile::{Piece, Profile, SegmentedProfile};
use crate::quintic::Binding;
use crate::rate_limited::RateCheck;
use crate::settings::PlanRequest;
use crate::verify::Verification;
use crate::waypoints::Waypoints;
use taut_robot::FieldError;

/// Plan a polyline through waypoints: every segment rest to rest with the request's timing and
/// settings (`grid_points` per segment) by `plan_segment`, concatenated in time.
pub fn plan_waypoints(
    req: &PlanRequest,
    w: &Waypoints,
    plan_segment: impl Fn(&PlanRequest) -> Result<Plan, PlanError>,
) -> Result<Plan, PlanError> {
    let offsets = w.cumulative_m();
    let mut parts: Vec<Plan> = Vec::new();
    for (k, seg) in w.segments().into_iter().enumerate() {
        let sub = PlanRequest {
            path: PathSpec::Line(seg),
            ..req.clone()
        };
        let p = plan_segment(&sub).map_err(|e| e.shifted(offsets[k]))?;
        parts.push(p);
    }
    let mut grid = Vec::new();
    let mut env_points = Vec::new();
    let mut pieces = Vec::new();
    let mut active = Vec::new();
    let mut critical = CriticalAcceleration {
        ldd_max: f64::INFINITY,
        l: 0.0,
        ldd: f64::INFINITY,
    };
    let (mut t0, mut tf_min, mut ld_lim, mut repair) = (0.0, 0.0, f64::INFINITY, 1.0f64);
    let mut longest = (0.0, Binding::Tension, None);
    let mut ver: Option<Verification> = None;
    let mut rate_check: Option<RateCheck> = None;
    for (k, p) in parts.iter().enumerate() {
        let l0 = offsets[k];
        grid.extend(p.grid.iter().map(|g| GridPoint {
            l: g.l + l0,
            ..g.clone()
        }));
        env_points.extend(p.envelope.points.iter().map(|e| EnvelopePoint {
            l: e.l + l0,
            ..e.clone()
        }));
        active.extend(p.active_limits.iter().map(|a| ActiveLimit {
            l_from: a.l_from + l0,
            l_to: a.l_to + l0,
            ..*a
        }));
        if p.critical.ldd_max < critical.ldd_max {
            critical = CriticalAcceleration {
                l: p.critical.l + l0,
                ..p.critical
            };
        }
        if p.tf_s > longest.0 {
            longest = (p.tf_s, p.binding, p.quintic_rule.map(|r| r.shifted(t0, l0)));
        }
        ld_lim = ld_lim.min(p.ld_lim);
        repair = repair.max(p.repair_time_scale);
        // the worst segment's rate check
        if let Some(c) = &p.rate_check {
            let worse = rate_check.as_ref().is_none_or(|w: &RateCheck| {
                c.rate_abs_max_n_per_s.iter().cloned().fold(0.0, f64::max)
                    > w.rate_abs_max_n_per_s.iter().cloned().fold(0.0, f64::max)
            });
            let ok = c.ok && rate_check.as_ref().is_none_or(|w| w.ok);
            if worse {
                let mut c = c.clone();
                c.time_of_max_s.iter_mut().for_each(|t| *t += t0);
                c.l_of_max.iter_mut().for_each(|l| *l += l0);
                rate_check = Some(c);
            }
            if let Some(w) = rate_check.as_mut() {
                w.ok = ok;
            }
        }
        tf_min += p.tf_min_s;
        ver = Some(match ver {
            None => shift_verification(&p.verification, t0, l0),
            Some(v) => merge_verification(v, &shift_verification(&p.verification, t0, l0)),
        });
        pieces.push(Piece {
            start_s: t0,
            l0,
            profile: p.profile.clone(),
        });
        t0 += p.tf_s;
    }
    let verification =
        ver.ok_or_else(|| FieldError::new("path.points_m", "(none)", "needs at least 2 points"))?;
    let profile = Profile::Segments(SegmentedProfile { pieces });
    Ok(Plan {
        request: req.clone(),
        length: req.path.length(),
        length_m: req.path.arc_length_m(),
        ld_lim,
        tf_min_s: tf_min,
        tf_s: profile.duration(),
        binding: longest.1,
        critical,
        grid,
        envelope: Envelope {
            ld_lim,
            points: env_points,
        },
        profile,
        verification,
        active_limits: active,
        quintic_rule: longest.2,
        repair_time_scale: repair,
        rate_check,
    })
}

fn shift_verification(v: &Verification, t0: f64, l0: f64) -> Verification {
    let add = |a: &[f64], d: f64| a.iter().map(|v| v + d).collect::<Vec<f64>>();
    Verification {
        time_of_min_s: add(&v.time_of_min_s, t0),
        time_of_max_s: add(&v.time_of_max_s, t0),
        time_of_torque_max_s: add(&v.time_of_torque_max_s, t0),
        l_of_min: add(&v.l_of_min, l0),
        l_of_max: add(&v.l_of_max, l0),
        l_of_torque_max: add(&v.l_of_torque_max, l0),
        time_of_speed_max_s: v.time_of_speed_max_s + t0,
        l_of_speed_max: v.l_of_speed_max + l0,
        ..v.clone()
    }
}

/// Extremes over two verifications of consecutive pieces.
fn merge_verification(mut a: Verification, b: &Verification) -> Verification {
    a.samples += b.samples;
    for i in 0..a.tension_min_n.len() {
        if b.tension_min_n[i] < a.tension_min_n[i] {
            a.tension_min_n[i] = b.tension_min_n[i];
            a.time_of_min_s[i] = b.time_of_min_s[i];
            a.l_of_min[i] = b.l_of_min[i];
        }
        if b.tension_max_n[i] > a.tension_max_n[i] {
            a.tension_max_n[i] = b.tension_max_n[i];
            a.time_of_max_s[i] = b.time_of_max_s[i];
            a.l_of_max[i] = b.l_of_max[i];
        }
        if b.torque_max_abs_nm[i] > a.torque_max_abs_nm[i] {
            a.torque_max_abs_nm[i] = b.torque_max_abs_nm[i];
            a.time_of_torque_max_s[i] = b.time_of_torque_max_s[i];
            a.l_of_torque_max[i] = b.l_of_torque_max[i];
        }
    }
    if b.speed_max > a.speed_max {
        a.speed_max = b.speed_max;
        a.time_of_speed_max_s = b.time_of_speed_max_s;
        a.l_of_speed_max = b.l_of_speed_max;
    }
    a.speed_limit = match (a.speed_limit, b.speed_limit) {
        (Some(x), Some(y)) => Some(x.min(y)),
        (x, y) => x.or(y),
    };
    a.ok &= b.ok;
    if a.model_error.is_none() {
        a.model_error = b.model_error.clone();
    }
    a.min_time_scale = match (a.min_time_scale, b.min_time_scale) {
        (Some(x), Some(y)) => Some(x.max(y)),
        _ => None,
    };
    a
}

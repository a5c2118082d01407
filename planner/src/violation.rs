//! The error that describes a plan whose dense verification failed: the worst tension (or motor
//! torque, or speed) violation, where and when, and what would pass.

use crate::error::PlanError;
use crate::path::Path;
use crate::plan::Plan;

/// The error describing a plan whose dense verification failed.
pub fn violation(plan: &Plan) -> PlanError {
    let v = &plan.verification;
    if let Some(e) = &v.model_error {
        return PlanError::Infeasible { reason: e.clone() };
    }
    let hint = if plan.request.settings.time_scale < 1.0 {
        format!(
            "planner.time_scale = {} is faster than the minimum time {:.4} s; use time_scale >= 1",
            plan.request.settings.time_scale, plan.tf_min_s
        )
    } else {
        match v.min_time_scale {
            Some(l) => format!(
                "slowing down by {l:.4}x would pass; refine planner.grid_points or lower the speed limit"
            ),
            None => "no slowing down helps: the load at rest already breaks the bound there (plan with \
                     timing = \"time-optimal\" for where and what would work)"
                .to_string(),
        }
    };
    // the worst tension violation over both cables and both bounds
    let mut worst = (0usize, 0.0f64, 0.0, 0.0, f64::NEG_INFINITY);
    for i in 0..v.tension_min_n.len() {
        let below = v.bound_min_n - v.tension_min_n[i];
        if below > worst.4 {
            worst = (i, v.tension_min_n[i], v.time_of_min_s[i], v.l_of_min[i], below);
        }
        let above = v.tension_max_n[i] - v.bound_max_n;
        if above > worst.4 {
            worst = (i, v.tension_max_n[i], v.time_of_max_s[i], v.l_of_max[i], above);
        }
    }
    let tol = 1e-9 * v.bound_max_n.abs().max(1.0);
    let torque_fails = v.torque_checked
        && (0..v.torque_max_abs_nm.len())
            .any(|i| v.torque_max_abs_nm[i] > v.torque_limit_nm[i] * (1.0 + 1e-9));
    let speed_fails = v
        .speed_limit
        .is_some_and(|lim| v.speed_max > lim * (1.0 + crate::verify::SPEED_TOLERANCE));
    if worst.4 <= tol && !torque_fails && speed_fails {
        // the tensions and torques pass: the speed does not
        return PlanError::SpeedViolation {
            speed: v.speed_max,
            limit: v.speed_limit.unwrap_or(f64::INFINITY),
            unit: plan.request.path.unit(),
            time_s: v.time_of_speed_max_s,
            l: v.l_of_speed_max,
            hint,
        };
    }
    if worst.4 <= tol && v.torque_checked {
        // the tensions pass: a motor torque does not
        // the motor furthest over its limit (the first of equals)
        let i = (0..v.torque_max_abs_nm.len()).fold(0, |best, i| {
            if v.torque_max_abs_nm[i] - v.torque_limit_nm[i]
                > v.torque_max_abs_nm[best] - v.torque_limit_nm[best]
            {
                i
            } else {
                best
            }
        });
        return PlanError::TorqueViolation {
            motor: i + 1,
            torque_nm: v.torque_max_abs_nm[i],
            limit_nm: v.torque_limit_nm[i],
            time_s: v.time_of_torque_max_s[i],
            l: v.l_of_torque_max[i],
            hint,
        };
    }
    PlanError::Violation {
        cable: worst.0 + 1,
        tension_n: worst.1,
        time_s: worst.2,
        l: worst.3,
        min_n: v.bound_min_n,
        max_n: v.bound_max_n,
        hint,
    }
}

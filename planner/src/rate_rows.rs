//! Rows of the third-order (rate-limited) problem that every payload's timing shares: each
//! motor's torque within `motor_torque_max_nm` (tightened by [`GRID_MARGIN`], the viscous term by
//! its linear envelope on `[0, x_m]`: the upper bound with the upper envelope, the lower with the
//! lower one, sound on both sides), and the speed and acceleration limits on the path coordinate.

use crate::actuation::{Drive, TorqueCoefficients};
use crate::constraints::GRID_MARGIN;
use crate::topp3::SecondOrderRow;

/// Push the torque rows of one station, `tc` of the drive `d` for `0 <= sd^2 <= x_m`, onto the
/// drive's upper (`up`) and lower (`down`) rows.
pub(crate) fn push_torque_rows(
    up: &mut SecondOrderRow,
    down: &mut SecondOrderRow,
    tc: &TorqueCoefficients,
    d: &Drive,
    x_m: f64,
) {
    let t_max = d.torque_max_nm * (1.0 - GRID_MARGIN);
    let ((bl, cl), (bu, cu)) = tc.viscous_envelope(x_m).unwrap_or(((0.0, 0.0), (0.0, 0.0)));
    up.a.push(tc.b + bu);
    up.b.push(tc.a);
    up.lo.push(f64::NEG_INFINITY);
    up.hi.push(t_max - tc.c - cu);
    down.a.push(tc.b + bl);
    down.b.push(tc.a);
    down.lo.push(-t_max - tc.c - cl);
    down.hi.push(f64::INFINITY);
}

/// The rows of `sd <= speed_limit` and `|sdd| <= acceleration_limit` on the stations `s`.
pub(crate) fn limit_rows(
    s: &[f64],
    speed_limit: Option<f64>,
    acceleration_limit: Option<f64>,
) -> Vec<SecondOrderRow> {
    let n = s.len();
    let mut rows = Vec::new();
    if let Some(v) = speed_limit {
        // between stations `a(s) = a_k + 2 b_k x + c x^2` is the quadratic Bezier curve with control
        // points `a_k`, `a_k + ds_k b_k`, `a_{k+1}`, inside their hull: with the middle one
        // `<= ld_lim^2` too (the ends are in `a_max`) the speed holds on the whole interval
        // (the stations alone let T1 reach 1.5003 m/s against 1.5)
        let ds: Vec<f64> = (0..n)
            .map(|k| if k + 1 < n { s[k + 1] - s[k] } else { 0.0 })
            .collect();
        rows.push(SecondOrderRow {
            a: vec![1.0; n],
            b: ds,
            lo: vec![f64::NEG_INFINITY; n],
            hi: vec![v * v; n],
        });
    }
    if let Some(acc) = acceleration_limit {
        rows.push(SecondOrderRow {
            a: vec![0.0; n],
            b: vec![1.0; n],
            lo: vec![-acc; n],
            hi: vec![acc; n],
        });
    }
    rows
}

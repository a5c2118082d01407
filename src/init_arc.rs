//! `taut init scenario` for a one-link chain: its end moves on the circle of the link's length
//! about the base joint, so its first scenario is an arc of that circle (a line would leave it):
//! the middle of the longest run of the circle where the payload rests within the robot's
//! tension limits (at orientation 0 where the pose takes one) inside the base rectangle.

use taut_robot::chain::RestOrientation;
use taut_robot::prelude::*;
use taut_robot::sew::SewClass;

/// An arc of a one-link chain's circle, angles from +X about its centre.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CircleArc {
    pub center_m: [f64; 2],
    pub radius_m: f64,
    pub start_angle_rad: f64,
    pub sweep_rad: f64,
}

/// Samples of the circle searched for the run.
const SAMPLES: usize = 720;

/// The arc of a one-link chain's circle for its first scenario: the middle 80 % of the longest
/// run of samples held at rest within the limits inside the base rectangle, at most 0.6 of the
/// base's smaller side long, angles rounded to 1e-4 rad; `None` for any other robot or where
/// the run is shorter than 3 % of the circle.
pub fn arc_on_circle(robot: &Robot) -> Option<CircleArc> {
    let chain = robot.chain()?.ok()?;
    if chain.link_count() != 1 {
        return None;
    }
    let (o, l) = (chain.base_joint(), robot.params.chain.as_ref()?.links[0].length_m);
    let (w, h) = (robot.params.base.width_m, robot.params.base.height_m);
    let phi = (chain.rest_orientation() == RestOrientation::Given).then_some(0.0);
    let b = robot.params.limits;
    let angle = |k: usize| -std::f64::consts::PI + std::f64::consts::TAU * k as f64 / SAMPLES as f64;
    let good: Vec<bool> = (0..SAMPLES)
        .map(|k| {
            let p = o + l * nalgebra::Vector2::new(angle(k).cos(), angle(k).sin());
            p.x.abs() <= w / 2.0
                && p.y.abs() <= h / 2.0
                && chain.classify_at_rest(p, phi, b.min_n(), b.max_n()).class == SewClass::Feasible
        })
        .collect();
    // the longest run, around the circle (twice over, for a run across -pi)
    let (mut best, mut run) = ((0, 0), 0);
    for k in 0..2 * SAMPLES {
        if good[k % SAMPLES] {
            run = (run + 1).min(SAMPLES);
            if run > best.1 {
                best = (k + 1 - run, run);
            }
        } else {
            run = 0;
        }
    }
    if best.1 < SAMPLES * 3 / 100 {
        return None;
    }
    let step = std::f64::consts::TAU / SAMPLES as f64;
    let span = (0.8 * (best.1 - 1) as f64 * step).min(0.6 * w.min(h) / l);
    let middle = angle(best.0) + 0.5 * (best.1 - 1) as f64 * step;
    let r4 = |v: f64| (v * 1e4).round() / 1e4;
    Some(CircleArc {
        center_m: [o.x, o.y],
        radius_m: l,
        start_angle_rad: r4(middle - 0.5 * span),
        sweep_rad: r4(span),
    })
}

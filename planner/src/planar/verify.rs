//! Dense verification of a planar plan: the timed path sampled in time, each sample's wrench
//! `w = m (xdd - g)` against the zonotope's slabs, and the time scale that would make it pass.

use crate::path::Path;
use crate::profile::{Cursor, Profile};
use crate::verify::{sample_with, TrajectoryPoint};
use nalgebra::Vector2;
use taut_robot::planar::PlanarRobot;

/// A sample of the dense verification that fails: where, and which facet.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PlanarViolation {
    pub time_s: f64,
    pub s: f64,
    pub point: Vector2<f64>,
    /// The cable `j` of the most violated facet `perp(u_j)` (0-based).
    pub cable: usize,
    /// By how much the wrench leaves that facet's slab, N.
    pub excess_n: f64,
}

/// The dense verification of a planar plan.
#[derive(Debug, Clone, PartialEq)]
pub struct PlanarVerification {
    pub samples: usize,
    /// The least distance of a sample's wrench inside its slabs, N (negative: outside).
    pub min_margin_n: f64,
    /// Time of that sample, s.
    pub time_of_min_margin_s: f64,
    /// The failing samples (at most 100 kept) and their count.
    pub violations: Vec<PlanarViolation>,
    pub violation_count: usize,
    /// The smallest time scale `>= 1` at which every sample would pass (the closed form of the
    /// rows in `1 / lambda^2`); infinite if a sample fails at rest.
    pub required_time_scale: f64,
}

impl PlanarVerification {
    /// Did every sample pass?
    pub fn passed(&self) -> bool {
        self.violation_count == 0
    }
}

/// The timed path at `time_s`: `xd = x' sd`, `xdd = x' sdd + x'' sd^2`. A single profile over a
/// path of pieces (a polyline planned as one, resting at its corners) is evaluated with
/// [`Path::at`] on the whole path; a segmented profile piece by piece
/// ([`crate::verify::sample_with`]).
pub fn sample_planar<P: Path + ?Sized>(
    path: &P,
    profile: &Profile,
    time_s: f64,
    cursor: &mut Cursor,
) -> TrajectoryPoint {
    if matches!(profile, Profile::Segments(_)) {
        return sample_with(path, profile, time_s, cursor);
    }
    let e = profile.eval_piece_with(time_s, cursor);
    let pp = path.at(e.l);
    TrajectoryPoint {
        time_s,
        l: e.l,
        ld: e.ld,
        ldd: e.ldd,
        x: pp.x,
        xd: pp.dx * e.ld,
        xdd: pp.dx * e.ldd + pp.ddx * e.ld * e.ld,
    }
}

/// Dense verification: at `samples` times over `[0, tf]`, the wrench `w = m (xdd - g)` of the
/// timed path against the zonotope's slabs at the sample's point ([`PlanarRobot::wrench_rows`]
/// with the exact bounds, no margin); the time scale `lambda` that makes each failing sample pass
/// solves `lo <= n . w_0 + n . m xdd / lambda^2 <= hi` (`w_0 = -m g`), since slowing down by
/// `lambda` keeps the points and divides `xdd` by `lambda^2`.
pub fn verify_planar<P: Path + ?Sized>(
    robot: &PlanarRobot,
    path: &P,
    profile: &Profile,
    samples: usize,
) -> PlanarVerification {
    let tf = profile.duration();
    let mass = robot.params.payload.mass_kg;
    let mut rows = Vec::with_capacity(robot.cable_count() + 1);
    let mut cursor = Cursor::default();
    let mut v = PlanarVerification {
        samples,
        min_margin_n: f64::INFINITY,
        time_of_min_margin_s: 0.0,
        violations: Vec::new(),
        violation_count: 0,
        required_time_scale: 1.0,
    };
    // strict: a sample passes only inside the closed zonotope (the repair's time scale then
    // leaves room for the distribution's round-off)
    let tol = 0.0;
    for k in 0..samples {
        let t = tf * k as f64 / (samples - 1).max(1) as f64;
        let p = sample_planar(path, profile, t, &mut cursor);
        robot.wrench_rows_into(
            p.x,
            &super::problem::point_mass_wrench(robot, Vector2::zeros(), Vector2::zeros()),
            &mut rows,
        );
        let w = robot.payload_wrench(p.xdd);
        let mut worst: Option<(usize, f64)> = None;
        for r in &rows {
            let e = r.excess(r.normal.dot(&w));
            if -e < v.min_margin_n {
                v.min_margin_n = -e;
                v.time_of_min_margin_s = t;
            }
            if e > tol {
                if worst.is_none_or(|(_, we)| e > we) {
                    worst = Some((r.cable, e));
                }
                // n . w = c0 + d / lambda^2 with c0 the static part, d the dynamic one
                let c0 = r.c;
                let d = mass * r.normal.dot(&p.xdd);
                let lam2 = if c0 > r.hi || c0 < r.lo {
                    f64::INFINITY
                } else if d > 0.0 {
                    d / (r.hi - c0)
                } else {
                    d / (r.lo - c0)
                };
                v.required_time_scale = v.required_time_scale.max(lam2.sqrt());
            }
        }
        if let Some((cable, excess_n)) = worst {
            v.violation_count += 1;
            if v.violations.len() < 100 {
                v.violations.push(PlanarViolation {
                    time_s: t,
                    s: p.l,
                    point: p.x,
                    cable: cable.min(robot.cable_count() - 1),
                    excess_n,
                });
            }
        }
    }
    v
}

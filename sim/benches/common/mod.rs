//! What the benchmarks and the `t1_loop` example share: a robot file of `assets/robots/` by its
//! name, the 1 s quintic straight line of the tests as a reference, and the best of 7 timed runs.
#![allow(dead_code)]

use std::path::Path;
use std::time::Instant;
use taut_sim::prelude::*;

/// The robot file `assets/robots/{name}.toml`.
pub fn load(name: &str) -> Robot {
    let path = format!("{}/../assets/robots/{name}.toml", env!("CARGO_MANIFEST_DIR"));
    Robot::load(Path::new(&path)).expect("robot file")
}

/// The 1 s straight line of the tests with the quintic time law: `(-0.15, -0.1) -> (0.15, -0.25)` m
/// for a free payload, `(0.1, -0.25) -> (-0.1, -0.45)` m on the arm's robots.
pub struct Line(pub Vector2<f64>, pub Vector2<f64>);

impl Line {
    pub fn for_robot(robot: &Robot) -> Line {
        if robot.arm().is_some() {
            Line(Vector2::new(0.1, -0.25), Vector2::new(-0.1, -0.45))
        } else {
            Line(Vector2::new(-0.15, -0.1), Vector2::new(0.15, -0.25))
        }
    }
}

impl Reference for Line {
    fn duration_s(&self) -> f64 {
        1.0
    }
    fn start_m(&self) -> Vector2<f64> {
        self.0
    }
    fn reference_at(&self, time_s: f64) -> ReferenceSample {
        let t = time_s.clamp(0.0, 1.0);
        let (s, sd, sdd) = (
            t * t * t * (10.0 - 15.0 * t + 6.0 * t * t),
            30.0 * t * t * (1.0 - t) * (1.0 - t),
            60.0 * t * (1.0 - t) * (1.0 - 2.0 * t),
        );
        let d = self.1 - self.0;
        ReferenceSample {
            x_m: self.0 + s * d,
            xd_mps: sd * d,
            xdd_mps2: sdd * d,
            ..Default::default()
        }
    }
}

/// The best of 7 runs of `reference` on `robot` (the box may be shared): us per step, real-time
/// factor, steps.
pub fn best_of_7(robot: &Robot, reference: &dyn Reference, cfg: &RunConfig) -> (f64, f64, u64) {
    let mut best = f64::INFINITY;
    let (mut sim_s, mut steps) = (0.0, 0);
    for _ in 0..7 {
        let t = Instant::now();
        let r = simulate(robot, reference, cfg, &mut NullRecorder).expect("runs");
        best = best.min(t.elapsed().as_secs_f64());
        sim_s = r.sim_time_s;
        steps = r.steps;
    }
    (best * 1e6 / steps as f64, sim_s / best, steps)
}

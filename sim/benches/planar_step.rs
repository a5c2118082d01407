//! Cost of the planar point-mass world (issue 14): microseconds per physics step of the world
//! alone (payload body, m cables, m rotors) holding its start pose, for m = 2, 3, 4, and of the
//! whole closed loop (world, motor encoders, observers, controller with the tension distribution
//! at 1 kHz) over a 1 s quintic line, best of 5.
//!
//! `cargo bench -p taut-sim --bench planar_step`

use criterion::{criterion_group, criterion_main, Criterion, Throughput};
use nalgebra::Vector2;
use std::hint::black_box;
use std::path::Path;
use std::time::Instant;
use taut_robot::planar::PlanarRobot;
use taut_robot::{Reference, ReferenceSample};
use taut_sim::planar::{simulate_planar, PlanarWorld};
use taut_sim::RunConfig;

const STEPS: u64 = 1000;

fn robot(m: usize) -> PlanarRobot {
    let path = format!(
        "{}/../assets/robots/point_mass_{m}cable.toml",
        env!("CARGO_MANIFEST_DIR")
    );
    PlanarRobot::load(Path::new(&path)).expect("robot file")
}

/// A straight line with the quintic time law.
struct Line(Vector2<f64>, Vector2<f64>, f64);

impl Reference for Line {
    fn duration_s(&self) -> f64 {
        self.2
    }
    fn start_m(&self) -> Vector2<f64> {
        self.0
    }
    fn reference_at(&self, time_s: f64) -> ReferenceSample {
        let t = (time_s / self.2).clamp(0.0, 1.0);
        let (s, sd, sdd) = (
            t * t * t * (10.0 - 15.0 * t + 6.0 * t * t),
            30.0 * t * t * (1.0 - t) * (1.0 - t),
            60.0 * t * (1.0 - t) * (1.0 - 2.0 * t),
        );
        let d = self.1 - self.0;
        ReferenceSample {
            x_m: self.0 + s * d,
            xd_mps: sd / self.2 * d,
            xdd_mps2: sdd / (self.2 * self.2) * d,
        }
    }
}

fn world_step(c: &mut Criterion) {
    let cfg = RunConfig::default();
    let mut group = c.benchmark_group("planar_world_step");
    group.throughput(Throughput::Elements(STEPS));
    for m in [2, 3, 4] {
        let r = robot(m);
        let mut world = PlanarWorld::new(&r, &cfg).expect("world");
        let (_, hold) = world.start_at_rest(Vector2::new(0.1, -0.1)).expect("start");
        group.bench_function(format!("{m}_cables"), |b| {
            b.iter(|| {
                for _ in 0..STEPS {
                    black_box(world.step(black_box(&hold)));
                }
            })
        });
    }
    group.finish();
}

fn closed_loop(_c: &mut Criterion) {
    let cfg = RunConfig::default();
    let line = Line(Vector2::new(-0.15, -0.1), Vector2::new(0.15, -0.25), 1.0);
    for m in [2, 3, 4] {
        let r = robot(m);
        let mut best = f64::INFINITY;
        let mut steps = 0;
        for _ in 0..5 {
            let t = Instant::now();
            let res = simulate_planar(&r, &line, &cfg).expect("runs");
            best = best.min(t.elapsed().as_secs_f64());
            steps = res.steps;
        }
        println!(
            "planar closed loop, {m} cables (dt {} s, {} Hz control): {:.2} us/step, {:.1}x real time ({} steps, best of 5: {:.1} ms)",
            cfg.sim().dt_s,
            cfg.sim().control_rate_hz,
            best * 1e6 / steps as f64,
            steps as f64 * cfg.sim().dt_s / best,
            steps,
            best * 1e3
        );
    }
}

criterion_group!(benches, world_step, closed_loop);
criterion_main!(benches);

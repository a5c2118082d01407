use nalgebra::Vector2;
use std::path::Path;
use taut_robot::planar::PlanarRobot;
use taut_robot::{Reference, ReferenceSample};
use taut_sim::planar::{simulate_planar, PlanarRunResult};
use taut_sim::{RunTables};

fn robot(m: usize) -> PlanarRobot {
    let path = format!("{}/../assets/robots/point_mass_{m}cable.toml", env!("CARGO_MANIFEST_DIR"));
    PlanarRobot::load(Path::new(&path)).expect("robot file")
}
struct QuinticLine { a: Vector2<f64>, b: Vector2<f64>, duration_s: f64 }
impl Reference for QuinticLine {
    fn duration_s(&self) -> f64 { self.duration_s }
    fn start_m(&self) -> Vector2<f64> { self.a }
    fn reference_at(&self, time_s: f64) -> ReferenceSample {
        let big_t = self.duration_s;
        let t = (time_s / big_t).clamp(0.0, 1.0);
        let (s, sd, sdd) = (t * t * t * (10.0 - 15.0 * t + 6.0 * t * t), 30.0 * t * t * (1.0 - t) * (1.0 - t), 60.0 * t * (1.0 - t) * (1.0 - 2.0 * t));
        let d = self.b - self.a;
        ReferenceSample { x_m: self.a + s * d, xd_mps: sd / big_t * d, xdd_mps2: sdd / (big_t * big_t) * d }
    }
}
fn digest(r: &PlanarRunResult) -> u64 {
    let mut h: u64 = 0xcbf29ce484222325;
    let mut eat = |v: f64| { h ^= v.to_bits(); h = h.wrapping_mul(0x100000001b3); };
    for s in &r.samples {
        for v in [s.time_s, s.planned_x_m.x, s.planned_x_m.y, s.true_x_m.x, s.true_x_m.y, s.true_xd_mps.x, s.true_xd_mps.y, s.estimated_x_m.x, s.estimated_x_m.y] { eat(v); }
        for v in s.tension_n.iter().chain(&s.commanded_tension_n).chain(&s.planned_tension_n).chain(&s.motor_torque_nm).chain(&s.pulley_angle_rad) { eat(*v); }
    }
    h
}
#[test]
fn baseline() {
    let line = QuinticLine { a: Vector2::new(-0.15, -0.1), b: Vector2::new(0.15, -0.25), duration_s: 1.0 };
    for m in [2, 3, 4] {
        let mut t = RunTables::default();
        t.sim.settle_s = 0.3;
        let r = simulate_planar(&robot(m), &line, &t.validate().unwrap()).unwrap();
        let mut t2 = RunTables::default();
        t2.sim.settle_s = 0.2;
        t2.sensors.quantise = taut_sim::Quantise::Edges;
        t2.sensors.motor_noise_counts = 0.7;
        t2.sensors.seed = 7;
        t2.controller.tension_floor_n = 2.0;
        let r2 = simulate_planar(&robot(m), &line, &t2.validate().unwrap()).unwrap();
        println!("m={m} noisy digest {:#x} emax {:?}", digest(&r2), r2.tracking_error_max_m);
        println!("m={m} digest {:#x} emax {:?} rms {:?} fin {:?} tmin {:?} tmax {:?} umax {:?} steps {}", digest(&r), r.tracking_error_max_m, r.tracking_error_rms_m, r.final_error_m, r.tension_min_n, r.tension_max_n, r.torque_max_nm, r.steps);
    }
}

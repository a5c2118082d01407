//! Scratch: N physics steps of the world (cables on, constant holding torque) for profiling.
use std::path::Path;
use taut_sim::prelude::*;
fn main() {
    let args: Vec<String> = std::env::args().collect();
    let n: u64 = args.get(1).map(|s| s.parse().unwrap()).unwrap_or(20000);
    let layout = args.get(2).cloned().unwrap_or_default();
    let sub: usize = args.get(3).map(|s| s.parse().unwrap()).unwrap_or(1);
    let robot = Robot::load(Path::new(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../assets/robots/padova_2cable.toml"
    )))
    .unwrap();
    let mut sim = SimConfig::default();
    sim.substeps = sub;
    sim.pulley_layout = match layout.as_str() {
        "shared" => PulleyLayout::Shared,
        "separate" => PulleyLayout::Separate,
        _ => PulleyLayout::Locked,
    };
    let mut w = World::new(&robot, &sim, true).unwrap();
    let u = w.start_at_rest(Vector2::new(0.1, -0.2)).unwrap();
    let t = std::time::Instant::now();
    for k in 0..n {
        let f = 1.0 + 0.1 * ((k as f64) * 1e-3).sin();
        w.step([u[0] * f, u[1] * f]);
    }
    let el = t.elapsed().as_secs_f64();
    println!(
        "{:.3} us/step, x = {:?}",
        el * 1e6 / n as f64,
        w.state().x_m.as_slice()
    );
}

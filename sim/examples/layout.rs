//! Scratch: rapier cost of pulley variants.
use rapier2d_f64::prelude::*;
fn body(com: Vector, m: f64, i: f64) -> RigidBodyBuilder {
    RigidBodyBuilder::dynamic()
        .additional_mass_properties(MassProperties::new(com, m, i))
        .can_sleep(false)
}
fn main() {
    let mode = std::env::args().nth(1).unwrap_or("sep".into());
    let n: usize = std::env::args()
        .nth(2)
        .map(|s| s.parse().unwrap())
        .unwrap_or(20000);
    let mut params = IntegrationParameters::default();
    params.dt = 1e-4;
    params.num_solver_iterations = 1;
    let mut pipeline = PhysicsPipeline::new();
    let mut islands = IslandManager::new();
    let mut bp = BroadPhaseBvh::new();
    let mut np = NarrowPhase::new();
    let mut bodies = RigidBodySet::new();
    let mut colliders = ColliderSet::new();
    let mut ij = ImpulseJointSet::new();
    let mut mbs = MultibodyJointSet::new();
    let mut sb = SoftBodySet::new();
    let mut ccd = CCDSolver::new();
    let ground = bodies.insert(RigidBodyBuilder::fixed());
    let l1 = bodies.insert(body(Vector::new(0.3, 0.0), 2.0, 0.1));
    let l2 = bodies.insert(body(Vector::new(0.3, 0.0), 2.0, 0.1));
    let d = bodies.insert(body(Vector::ZERO, 2.0, 0.01));
    let rev = |a: Vector| {
        RevoluteJointBuilder::new()
            .local_anchor1(a)
            .local_anchor2(Vector::ZERO)
    };
    mbs.insert(ground, l1, rev(Vector::ZERO), true);
    mbs.insert(l1, l2, rev(Vector::new(0.6, 0.0)), true);
    mbs.insert(l2, d, rev(Vector::new(0.6, 0.0)), true);
    let mut ps = vec![];
    for x in [1.0, -1.0] {
        let p = match mode.as_str() {
            "locked" => bodies.insert(
                body(Vector::ZERO, 1.0, 7e-4)
                    .translation(Vector::new(x, 0.0))
                    .locked_axes(LockedAxes::TRANSLATION_LOCKED),
            ),
            "impulse" => {
                let a = bodies.insert(RigidBodyBuilder::fixed().translation(Vector::new(x, 0.0)));
                let p = bodies.insert(body(Vector::ZERO, 1.0, 7e-4).translation(Vector::new(x, 0.0)));
                ij.insert(a, p, RevoluteJointBuilder::new(), true);
                p
            }
            "none" => continue,
            _ => {
                let a = bodies.insert(RigidBodyBuilder::fixed().translation(Vector::new(x, 0.0)));
                let p = bodies.insert(body(Vector::ZERO, 1.0, 7e-4).translation(Vector::new(x, 0.0)));
                mbs.insert(a, p, RevoluteJointBuilder::new(), true);
                p
            }
        };
        ps.push(p);
    }
    pipeline.counters.disable();
    let t = std::time::Instant::now();
    for k in 0..n {
        for &p in &ps {
            let rb = &mut bodies[p];
            rb.reset_torques(false);
            rb.add_torque(0.01 * (k as f64 * 1e-3).sin(), false);
        }
        pipeline.step(
            Vector::new(0.0, -9.81),
            &params,
            &mut islands,
            &mut bp,
            &mut np,
            &mut bodies,
            &mut colliders,
            &mut ij,
            &mut mbs,
            &mut sb,
            &mut ccd,
            &(),
            &(),
        );
    }
    println!(
        "{mode}: {:.3} us/step angvel {:?}",
        t.elapsed().as_secs_f64() * 1e6 / n as f64,
        ps.iter().map(|&p| bodies[p].angvel()).collect::<Vec<_>>()
    );
}

//! The two ways of attaching the payload (`sim.payload_joint`): a disk body on a free revolute
//! joint at P (3-dof arm), or the payload folded into link 2 as a point mass at P (2-dof arm).
//! The disk turns freely, so in exact arithmetic both are the same motion; rapier's linearly
//! implicit Coriolis term sees the extra dof, so the two schemes differ at first order in the
//! step. Checked on T1 with ideal encoders (a smooth closed loop): the gap between them is far
//! below each one's own discretisation error and halves with the step.

mod common;

use taut_sim::prelude::*;

fn run(dt_s: f64, payload_joint: PayloadJoint) -> MemoryRecorder {
    let robot = common::robot();
    let plan = common::t1(&robot);
    let mut t = common::computed_torque();
    t.sim.dt_s = dt_s;
    t.sim.payload_joint = payload_joint;
    t.sensors.quantise = Quantise::Off;
    let mut rec = MemoryRecorder::new();
    simulate(&robot, &plan, &t.validate().unwrap(), &mut rec).unwrap();
    rec
}

/// Largest gaps between two runs' ticks: (tensions, N; true TCP, m).
fn gap(a: &MemoryRecorder, b: &MemoryRecorder) -> (f64, f64) {
    assert_eq!(a.samples.len(), b.samples.len());
    a.samples
        .iter()
        .zip(&b.samples)
        .fold((0.0, 0.0), |(t, x), (p, q)| {
            assert_eq!(p.time_s, q.time_s);
            let dt = (0..2)
                .map(|i| (p.tension_n[i] - q.tension_n[i]).abs())
                .fold(t, f64::max);
            (dt, x.max((p.true_x_m - q.true_x_m).norm()))
        })
}

#[test]
fn folded_payload_follows_the_free_disk_to_first_order_in_dt() {
    let free = [run(1e-4, PayloadJoint::Free), run(5e-5, PayloadJoint::Free)];
    let folded = [run(1e-4, PayloadJoint::Folded), run(5e-5, PayloadJoint::Folded)];
    let (t1, x1) = gap(&free[0], &folded[0]);
    let (t2, x2) = gap(&free[1], &folded[1]);
    // each scheme's own discretisation error: the free disk at dt against dt / 2
    let (te, xe) = gap(&free[0], &free[1]);
    println!(
        "T1, ideal encoders, free vs folded payload: {t1:.3e} N / {x1:.3e} m at dt 1e-4, {t2:.3e} N / \
         {x2:.3e} m at dt 5e-5; free dt 1e-4 vs 5e-5: {te:.3e} N / {xe:.3e} m"
    );
    assert!(
        t1 < 0.1 * te && x1 < 0.2 * xe,
        "the gap is far below the step's own error"
    );
    for ratio in [t1 / t2, x1 / x2] {
        assert!((1.6..2.5).contains(&ratio), "first order in dt: ratio {ratio}");
    }
}

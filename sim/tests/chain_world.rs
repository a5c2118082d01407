//! The passive chain in the world by independent routes, on the chain test robots
//! (`chain_common`: two links with a pivoting point, three links with a welded platform, two
//! links with a pivoting platform):
//!
//! * free swing without cables: rapier's multibody chain against the model's Lagrange
//!   equations (`Chain::acceleration`, robot/src/chain/dynamics.rs) integrated here by RK4 at a
//!   small step; the joint angles over 0.3 s agree, and the difference is first order in rapier's
//!   step (halving it halves the difference);
//! * energy with the drives locked and no damping after a kick: the drift of `World::energy_j`
//!   (rapier's bodies, the cables' elastic energy) is first order in the step;
//! * small oscillations about the static configuration: the eigen-periods of `M^-1 K` (`M` from
//!   the model, `K` by finite differences of the model's generalised force of the elastic cables
//!   and gravity) against the periods counted from the zero crossings of the simulated modal
//!   coordinates;
//! * the static start: the cables carry the model's static tensions and nothing moves over
//!   0.2 s; the joint encoders read the configuration within half a count.

mod chain_common;

use chain_common::{config, locked_world, q_of, robots, stiffness, tensions_and_stiffness, ChainRobot};
use nalgebra::DVector;
use taut_robot::chain::Chain;
use taut_sim::prelude::*;
use taut_sim::sensors::Sensors;

/// The model's free motion (no cables) from `q`, `qd` over `seconds` by RK4 at step `h`.
fn rk4(chain: &Chain, q: &DVector<f64>, qd: &DVector<f64>, seconds: f64, h: f64) -> DVector<f64> {
    let zero = DVector::zeros(chain.cable_count());
    let acc = |q: &DVector<f64>, qd: &DVector<f64>| chain.acceleration(q, qd, &zero);
    let (mut q, mut qd) = (q.clone(), qd.clone());
    for _ in 0..(seconds / h).round() as usize {
        let k1v = acc(&q, &qd);
        let k1x = qd.clone();
        let k2v = acc(&(&q + &k1x * (h / 2.0)), &(&qd + &k1v * (h / 2.0)));
        let k2x = &qd + &k1v * (h / 2.0);
        let k3v = acc(&(&q + &k2x * (h / 2.0)), &(&qd + &k2v * (h / 2.0)));
        let k3x = &qd + &k2v * (h / 2.0);
        let k4v = acc(&(&q + &k3x * h), &(&qd + &k3v * h));
        let k4x = &qd + &k3v * h;
        q += (k1x + 2.0 * k2x + 2.0 * k3x + k4x) * (h / 6.0);
        qd += (k1v + 2.0 * k2v + 2.0 * k3v + k4v) * (h / 6.0);
    }
    q
}

/// rapier's free motion (no cables) from `q` at rest over `seconds` at step `dt_s`.
fn swing(r: &ChainRobot, q: &DVector<f64>, seconds: f64, dt_s: f64) -> DVector<f64> {
    let mut w = World::new(&r.robot, &config(dt_s, 1.0), false).unwrap();
    w.set_chain_state(q.as_slice(), &vec![0.0; q.len()]).unwrap();
    let m = r.robot.cable_count();
    for _ in 0..(seconds / dt_s).round() as usize {
        w.step(&vec![0.0; m]);
    }
    q_of(&w)
}

#[test]
fn free_swing_follows_the_lagrange_equations() {
    let seconds = 0.3;
    for r in robots() {
        let chain = r.chain();
        let offset = DVector::from_column_slice(&[0.4, -0.3, 0.35, -0.25][..r.q0.len()]);
        let start = &r.q0 + offset;
        let reference = rk4(&chain, &start, &DVector::zeros(r.q0.len()), seconds, 2.5e-5);
        let moved = (&reference - &start).amax();
        let coarse = (swing(&r, &start, seconds, 2e-4) - &reference).amax();
        let fine = (swing(&r, &start, seconds, 1e-4) - &reference).amax();
        println!(
            "{}: swing {moved:.3} rad in {seconds} s; rapier - RK4 {coarse:.3e} rad (dt 2e-4 s), {fine:.3e} rad (dt 1e-4 s), ratio {:.3}",
            r.name,
            coarse / fine
        );
        assert!(moved > 0.1, "{}: the chain barely swings ({moved} rad)", r.name);
        assert!(fine < 1e-3 * moved, "{}: {fine:.3e} rad off the model", r.name);
        assert!(
            (1.7..2.3).contains(&(coarse / fine)),
            "{}: ratio {}",
            r.name,
            coarse / fine
        );
    }
}

/// Largest `|E - E0|` over `seconds` after a kick `qd0` from the static configuration, drives
/// locked, no damping, at step `dt_s`; and the kick's kinetic energy.
fn energy_drift(r: &ChainRobot, qd0: &DVector<f64>, dt_s: f64, seconds: f64) -> (f64, f64) {
    let mut w = locked_world(r, &config(dt_s, 0.0));
    w.set_chain_state(r.q0.as_slice(), qd0.as_slice()).unwrap();
    let e0 = w.energy_j();
    let kinetic = 0.5 * qd0.dot(&(r.chain().mass_matrix(&r.q0) * qd0));
    let m = r.robot.cable_count();
    let mut worst: f64 = 0.0;
    let mut slack = false;
    for _ in 0..(seconds / dt_s).round() as usize {
        w.step(&vec![0.0; m]);
        worst = worst.max((w.energy_j() - e0).abs());
        slack |= w.state().cables.iter().any(|c| c.slack);
    }
    assert!(!slack, "{}: a cable went slack: the kick is too large", r.name);
    (worst, kinetic)
}

#[test]
fn energy_drift_is_first_order_in_the_step() {
    for r in robots() {
        let qd0 = DVector::from_column_slice(&[0.03, -0.02, 0.025][..r.q0.len()]);
        let (coarse, kinetic) = energy_drift(&r, &qd0, 1e-4, 0.1);
        let (fine, _) = energy_drift(&r, &qd0, 5e-5, 0.1);
        let ratio = coarse / fine;
        println!(
            "{}: kick energy {kinetic:.3e} J, drift {coarse:.3e} J (dt 1e-4 s), {fine:.3e} J (dt 5e-5 s), ratio {ratio:.3}",
            r.name
        );
        assert!(
            coarse < 0.05 * kinetic,
            "{}: drift {coarse:.3e} J of {kinetic:.3e} J",
            r.name
        );
        assert!((1.7..2.3).contains(&ratio), "{}: drift ratio {ratio:.3}", r.name);
    }
}

/// The times the samples `y` (at step `dt`) cross zero, linearly interpolated.
fn zero_crossings(y: &[f64], dt: f64) -> Vec<f64> {
    y.windows(2)
        .enumerate()
        .filter(|(_, w)| w[0] * w[1] < 0.0)
        .map(|(i, w)| (i as f64 + w[0] / (w[0] - w[1])) * dt)
        .collect()
}

#[test]
fn small_oscillation_periods_match_the_linearisation() {
    let dt = 5e-5;
    for r in robots() {
        let chain = r.chain();
        let w0 = locked_world(&r, &config(dt, 0.0));
        let (t0, k) = tensions_and_stiffness(&w0);
        let kk = stiffness(&chain, &r.q0, &t0, &k, 1e-6);
        let mm = chain.mass_matrix(&r.q0);
        // M = L L^T; L^-1 K L^-T v = w^2 v; the mode shapes phi = L^-T v
        let l = mm.clone().cholesky().unwrap().l();
        let l_inv = l.clone().try_inverse().unwrap();
        let eig = (&l_inv * &kk * l_inv.transpose()).symmetric_eigen();
        let f = r.q0.len();
        for j in 0..f {
            let omega2 = eig.eigenvalues[j];
            assert!(omega2 > 0.0, "{}: mode {j} unstable ({omega2})", r.name);
            let period = std::f64::consts::TAU / omega2.sqrt();
            let v = eig.eigenvectors.column(j).into_owned();
            let phi: DVector<f64> = l_inv.transpose() * &v;
            let amplitude = 2e-5 / phi.amax();
            let mut w = locked_world(&r, &config(dt, 0.0));
            let start = &r.q0 + &phi * amplitude;
            w.set_chain_state(start.as_slice(), &vec![0.0; f]).unwrap();
            // the modal coordinate v^T L^T (q - q0) = (L v) . (q - q0)
            let project: DVector<f64> = &l * &v;
            let steps = ((6.0 * period / dt).round() as usize).min(40_000);
            let mut y = Vec::with_capacity(steps);
            for _ in 0..steps {
                w.step(&vec![0.0; r.robot.cable_count()]);
                y.push(project.dot(&(q_of(&w) - &r.q0)));
            }
            let z = zero_crossings(&y, dt);
            assert!(z.len() >= 4, "{}: mode {j}: {} zero crossings", r.name, z.len());
            let measured = 2.0 * (z[z.len() - 1] - z[0]) / (z.len() - 1) as f64;
            let rel = measured / period - 1.0;
            println!(
                "{}: mode {j}: period {:.4} ms (linearisation), {:.4} ms (rapier), {rel:+.2e}",
                r.name,
                period * 1e3,
                measured * 1e3
            );
            assert!(rel.abs() < 1e-3, "{}: mode {j}: period off by {rel:.3e}", r.name);
        }
    }
}

#[test]
fn static_start_stays_at_rest() {
    for r in robots() {
        let chain = r.chain();
        let mut w = locked_world(&r, &config(1e-4, 1.0));
        let lim = &r.robot.params.limits;
        let t0 = chain
            .tensions_for(&r.q0, &chain.gravity_terms(&r.q0), lim.min_n(), lim.max_n())
            .unwrap();
        for (i, c) in w.state().cables.iter().enumerate() {
            assert!(
                (c.tension_n - t0[i]).abs() < 1e-6 * (1.0 + t0[i]),
                "{}: cable {i}: {} N, the model's static {} N",
                r.name,
                c.tension_n,
                t0[i]
            );
        }
        let m = r.robot.cable_count();
        for _ in 0..2000 {
            w.step(&vec![0.0; m]);
        }
        let drift = (q_of(&w) - &r.q0).amax();
        println!(
            "{}: static tensions {:?} N; drift {drift:.2e} rad in 0.2 s",
            r.name,
            t0.as_slice()
        );
        assert!(drift < 1e-9, "{}: moved by {drift:.3e} rad in 0.2 s", r.name);
        // the joint encoders: the model's reading of their counts within half a count
        let home = Measurement::of(w.state());
        let mut sensors = Sensors::new(&r.robot, &SensorConfig::default(), &home);
        let meas = sensors.read(w.state());
        let links = chain.link_count();
        assert_eq!(meas.joint_counts.len(), links, "{}", r.name);
        if let Some(counts) = meas.joint_counts.iter().copied().collect::<Option<Vec<i64>>>() {
            let q = chain.joints_from_encoders(&counts).unwrap();
            let res = std::f64::consts::TAU
                / r.robot.params.chain.as_ref().unwrap().links[0]
                    .encoder_counts_per_rev
                    .unwrap() as f64;
            for k in 0..links {
                // joint k reads its angle relative to link k-1: k + 1 half counts at most
                let bound = (k + 1) as f64 * res / 2.0 + 1e-12;
                let err = (q[k] - w.state().chain.as_ref().unwrap().q_rad[k]).abs();
                assert!(err <= bound, "{}: joint {k}: {err:.3e} rad off", r.name);
            }
        }
    }
}

/// The paper's arm (`padova_2cable_guided.toml`: two cables over guide pulleys) and the same
/// machine as a two-link chain (`ChainParams::from_arm`, the payload a point at the end): the
/// world's own arm bodies and its general chain are two constructions of one machine.
#[test]
fn the_paper_arm_as_a_chain_moves_as_the_arm() {
    let arm_robot = chain_common::load("padova_2cable_guided");
    let mut chain_robot = arm_robot.clone();
    let arm = chain_robot.params.arm.take().unwrap();
    chain_robot.params.chain = Some(taut_robot::chain::ChainParams::from_arm(
        &arm,
        arm_robot.params.payload.mass_kg,
    ));
    let cfg = config(1e-4, 1.0);
    let x0 = nalgebra::Vector2::new(0.05, -0.2);
    let mut a = World::new(&arm_robot, &cfg, true).unwrap();
    let mut c = World::new(&chain_robot, &cfg, true).unwrap();
    let ua = a.start_at_rest(x0).unwrap();
    let uc = c.start_at_rest(x0).unwrap();
    for (i, (p, q)) in ua.iter().zip(&uc).enumerate() {
        assert!(
            (p - q).abs() < 1e-9 * p.abs().max(1.0),
            "cable {i}: {p} N m vs {q} N m"
        );
    }
    // the holding torques and a push on cable 1, 0.2 s
    let u: Vec<f64> = ua
        .iter()
        .enumerate()
        .map(|(i, v)| v + if i == 0 { 0.05 } else { 0.0 })
        .collect();
    let mut worst: f64 = 0.0;
    for _ in 0..2000 {
        a.step(&u);
        c.step(&u);
        worst = worst.max((a.state().x_m - c.state().x_m).norm());
    }
    let moved = (a.state().x_m - x0).norm();
    println!("arm vs chain: payload moved {moved:.4} m in 0.2 s, largest difference {worst:.3e} m");
    assert!(moved > 1e-3, "the push barely moves the payload ({moved} m)");
    assert!(worst < 1e-8, "arm and chain differ by {worst:.3e} m");
}

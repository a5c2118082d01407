//! The rigid-body world by independent routes, on the three body test robots:
//!
//! * at rest in static equilibrium at a start pose (the model's static tensions at the
//!   attachments): it stays there with the drives locked;
//! * energy balance with the drives locked and no damping after a kick: the drift of
//!   `World::energy_j` (kinetic, rotational, gravity, elastic) is first order in the step,
//!   halving `dt` halves it;
//! * small oscillations about the static pose: each eigen-period of `M^-1 K`, with `K` the
//!   closed-form stiffness matrix of the elastic cables (`body_common::stiffness`), against the
//!   period counted from the zero crossings of the simulated modal coordinate;
//! * a free spin without cables (and without gravity, or falling): the angular velocity, the
//!   centre of mass's velocity and the energy `1/2 M |v_G|^2 + 1/2 I_G w^2` conserved, the origin
//!   at `x_G - R(phi) c_b`.

mod body_common;

use body_common::{config, locked_world, pose, robots, stiffness, tensions_and_stiffness};
use nalgebra::{Vector2, Vector3};
use taut_robot::body::rotation;
use taut_sim::prelude::*;

#[test]
fn static_start_stays_at_rest() {
    for (name, robot, q0) in robots() {
        let mut w = locked_world(&robot, q0, &config(1e-4, 1.0));
        let body = robot.body().unwrap();
        let t0 = body.static_tensions(q0).unwrap();
        for (i, c) in w.state().cables.iter().enumerate() {
            assert!(
                (c.tension_n - t0[i]).abs() < 1e-6 * (1.0 + t0[i]),
                "{name}: cable {i}: {} N, the model's static {} N",
                c.tension_n,
                t0[i]
            );
        }
        let m = robot.cable_count();
        for _ in 0..5000 {
            w.step(&vec![0.0; m]);
        }
        let drift = pose(&w) - q0;
        assert!(drift.norm() < 1e-9, "{name}: moved by {drift:?} in 0.5 s");
    }
}

/// Largest `|E - E0|` over `seconds` after a kick `qd0` from the static pose, drives locked, no
/// damping, with step `dt_s`.
fn energy_drift(robot: &Robot, q0: Vector3<f64>, qd0: Vector3<f64>, dt_s: f64, seconds: f64) -> (f64, f64) {
    let mut w = locked_world(robot, q0, &config(dt_s, 0.0));
    w.set_pose(q0, qd0).unwrap();
    let e0 = w.energy_j();
    let kinetic = 0.5 * qd0.dot(&(robot.body().unwrap().mass_matrix(q0.z) * qd0));
    let m = robot.cable_count();
    let mut worst: f64 = 0.0;
    let mut slack = false;
    for _ in 0..(seconds / dt_s).round() as usize {
        w.step(&vec![0.0; m]);
        worst = worst.max((w.energy_j() - e0).abs());
        slack |= w.state().cables.iter().any(|c| c.slack);
    }
    assert!(!slack, "a cable went slack: the kick is too large");
    (worst, kinetic)
}

#[test]
fn energy_drift_is_first_order_in_the_step() {
    let qd0 = Vector3::new(0.004, -0.003, 0.02);
    for (name, robot, q0) in robots() {
        let (coarse, kinetic) = energy_drift(&robot, q0, qd0, 1e-4, 0.2);
        let (fine, _) = energy_drift(&robot, q0, qd0, 5e-5, 0.2);
        let ratio = coarse / fine;
        println!(
            "{name}: kick energy {kinetic:.3e} J, drift {coarse:.3e} J (dt 1e-4 s), {fine:.3e} J (dt 5e-5 s), ratio {ratio:.3}"
        );
        assert!(
            coarse < 0.05 * kinetic,
            "{name}: drift {coarse:.3e} J of {kinetic:.3e} J"
        );
        assert!((1.7..2.3).contains(&ratio), "{name}: drift ratio {ratio:.3}");
    }
}

/// The period of the modal coordinate `v^T M (q - q0)` after a displacement `eps v` from the
/// static pose, counted from its zero crossings over `seconds`, s.
fn simulated_period(robot: &Robot, q0: Vector3<f64>, v: Vector3<f64>, eps: f64, seconds: f64) -> f64 {
    let dt = 1e-5;
    let mut w = locked_world(robot, q0, &config(dt, 0.0));
    let mm = robot.body().unwrap().mass_matrix(q0.z);
    w.set_pose(q0 + eps * v, Vector3::zeros()).unwrap();
    let m = robot.cable_count();
    let modal = |w: &World| v.dot(&(mm * (pose(w) - q0)));
    let mut prev = modal(&w);
    let mut crossings = Vec::new();
    for k in 1..=(seconds / dt).round() as usize {
        w.step(&vec![0.0; m]);
        let now = modal(&w);
        if prev.signum() != now.signum() && now != 0.0 {
            // linear interpolation between the two steps
            crossings.push(dt * ((k - 1) as f64 + prev / (prev - now)));
        }
        prev = now;
        assert!(!w.state().cables.iter().any(|c| c.slack), "slack: eps too large");
    }
    let n = crossings.len();
    assert!(n >= 5, "{n} zero crossings");
    2.0 * (crossings[n - 1] - crossings[0]) / (n - 1) as f64
}

#[test]
fn small_oscillation_periods_match_the_stiffness_matrix() {
    for (name, robot, q0) in robots() {
        let w = locked_world(&robot, q0, &config(1e-5, 0.0));
        let (t, k) = tensions_and_stiffness(&w);
        let kk = stiffness(&robot, q0, &t, &k);
        let mm = robot.body().unwrap().mass_matrix(q0.z);
        // K v = w^2 M v by the Cholesky factor of M: A = L^-1 K L^-T symmetric
        let l = mm.cholesky().unwrap().l();
        let li = l.try_inverse().unwrap();
        let a = li * kk * li.transpose();
        let eig = a.symmetric_eigen();
        for j in 0..3 {
            let omega2 = eig.eigenvalues[j];
            assert!(omega2 > 0.0, "{name}: K not positive definite: {omega2}");
            let period = std::f64::consts::TAU / omega2.sqrt();
            let v = li.transpose() * eig.eigenvectors.column(j);
            // a displacement of 1/20 of the smallest static stretch along the mode
            let stretch = t.iter().zip(&k).map(|(t, k)| t / k).fold(f64::INFINITY, f64::min);
            let lengths = robot.body().unwrap().structure_matrix(q0).transpose() * v;
            let eps = 0.05 * stretch / lengths.amax();
            let sim = simulated_period(&robot, q0, v, eps, 40.0 * period);
            let gap = (sim - period).abs() / period;
            println!("{name}: mode {j}: closed form {period:.6e} s, simulated {sim:.6e} s, gap {gap:.2e}");
            assert!(gap < 5e-3, "{name}: mode {j}: {sim:.6e} s vs {period:.6e} s");
        }
    }
}

#[test]
fn a_free_spin_conserves_momentum_and_energy() {
    for (name, robot, _) in robots() {
        let body = robot.body().unwrap();
        let (mass, inertia) = (body.mass_kg(), body.params.inertia_kgm2);
        let c_b = Vector2::from(body.params.com_body_m);
        let g = body.gravity();
        let dt = 1e-4;
        let mut w = World::new(&robot, &config(dt, 1.0), false).unwrap();
        let (q0, qd0) = (Vector3::new(0.1, -0.2, 0.3), Vector3::new(0.2, -0.1, 3.0));
        w.set_pose(q0, qd0).unwrap();
        // the centre of mass and its velocity, by hand
        let xg0 = q0.xy() + rotation(q0.z) * c_b;
        let vg0 = qd0.xy() + qd0.z * Vector2::new(-(rotation(q0.z) * c_b).y, (rotation(q0.z) * c_b).x);
        let e_hand = 0.5 * mass * vg0.norm_squared() + 0.5 * inertia * qd0.z * qd0.z - mass * g.dot(&xg0);
        let e0 = w.body_energy_j();
        assert!(
            (e0 - e_hand).abs() < 1e-12 * e_hand.abs().max(1.0),
            "{name}: energy {e0} J, by hand {e_hand} J"
        );
        let m = robot.cable_count();
        let n = 10_000;
        for _ in 0..n {
            w.step(&vec![0.0; m]);
        }
        let time = n as f64 * dt;
        let s = w.state();
        let b = s.body.unwrap();
        assert!(
            (b.phid_radps - qd0.z).abs() < 1e-12,
            "{name}: spin {}",
            b.phid_radps
        );
        let phi = q0.z + qd0.z * time;
        assert!(
            (b.phi_rad - phi).abs() < 1e-6,
            "{name}: phi {} vs {phi}",
            b.phi_rad
        );
        // the centre of mass in free fall (exact for the step's constant force up to O(dt))
        let xg = xg0 + vg0 * time + 0.5 * g * time * time;
        let origin = xg - rotation(b.phi_rad) * c_b;
        let gap = (s.x_m - origin).norm();
        assert!(
            gap < 1e-3 * (1.0 + g.norm()) * dt / 1e-4,
            "{name}: origin off by {gap:.3e} m"
        );
        // the step's kick-drift integration of a fall gains `M |g|^2 dt t / 2` (x lags by
        // `g dt t / 2`): first order, zero without gravity
        let e1 = w.body_energy_j();
        let de = (e1 - e0).abs();
        let bound = mass * g.norm_squared() * dt * time + 1e-12 * e0.abs().max(1.0);
        println!(
            "{name}: after {time} s: energy change {de:.3e} J (bound {bound:.3e} J), origin gap {gap:.3e} m"
        );
        assert!(de <= bound, "{name}: energy changed by {de:.3e} J");
    }
}

//! The world of every robot file against closed forms: the static hang (the tensions of eq. 4 or
//! the force balance, with the arm's gravity torques where there is an arm), energy conservation
//! with zero damping and locked drives (first order in dt); for a free payload also the free fall
//! with every cable slack and the small oscillations at the cable stiffness matrix's frequencies
//! (with an arm, `tests/energy.rs` and `tests/dynamics.rs` check the arm's own mechanics).

mod common;

use nalgebra::{Matrix2, Vector2};
use taut_sim::prelude::*;
use taut_sim::tension::static_tensions;

fn cfg(dt_s: f64, stiffness_scale: f64, cable_damping_scale: f64) -> RunConfig {
    let mut t = RunTables::default();
    t.sim.dt_s = dt_s;
    t.sim.control_rate_hz = 1000.0;
    t.sim.stiffness_scale = stiffness_scale;
    t.sim.cable_damping_scale = cable_damping_scale;
    t.validate().expect("config")
}

/// A start point inside every robot's static equilibrium workspace.
fn start(robot: &Robot) -> Vector2<f64> {
    if robot.arm().is_some() {
        Vector2::new(0.1, -0.3)
    } else {
        Vector2::new(0.1, -0.1)
    }
}

/// The unit vectors from `x` to the exits (point exits: the robot file's geometry, not the world's).
fn units(robot: &Robot, x: Vector2<f64>) -> Vec<Vector2<f64>> {
    (0..robot.cable_count())
        .map(|i| (robot.exit_point(i) - x).normalize())
        .collect()
}

/// Released with pretensions that do not balance gravity, the payload settles (drives locked) at
/// some `x*`. There the tensions must balance gravity: for two cables they are unique and equal
/// the closed form, Cramer's rule `T = [u1 u2]^-1 (-M g)` without an arm, `d(x*)` of eq. 4 (the
/// robot crate's static tensions, with the arm's gravity torques) with one; with more cables the
/// force balance `sum T_i u_i + M g = 0` (and `J^T (sum T_i u_i + M g) = g(q)` with an arm).
/// Guide pulleys pull along their tangents: for those files the world's pull directions are used
/// (checked against the tangent closed form in `tests/plant_world.rs`).
#[test]
fn static_hang_balances_gravity() {
    for (name, r) in common::robots() {
        let m = r.cable_count();
        let mut w = World::new(&r, &cfg(1e-4, 1.0, 1.0), true).expect("world");
        let x0 = start(&r);
        let t0 = w.start_at_rest(x0).expect("start");
        let t0: Vec<f64> = t0
            .iter()
            .enumerate()
            .map(|(i, h)| h / r.params.cables[i].pulley_radius_m)
            .collect();
        let pre: Vec<f64> = t0
            .iter()
            .enumerate()
            .map(|(i, t)| t * (1.0 + 0.3 * if i % 2 == 0 { 1.0 } else { -1.0 }))
            .collect();
        w.set_rest_lengths_for_tensions(&pre);
        w.set_drives_locked(true);
        // realistic cable damping (10 N s/m) settles more slowly: with the guides of the realistic
        // Padova file a slow mode (~4 s period) decays with a time constant of ~5 s
        let seconds = if r.params.cables[0].damping_ns_per_m < 50.0 {
            40.0
        } else {
            5.0
        };
        let zero = vec![0.0; m];
        for _ in 0..(seconds / 1e-4) as usize {
            w.step(&zero);
        }
        let s = w.state();
        assert!(s.xd_mps.norm() < 1e-9, "{name}: still moving {:?}", s.xd_mps);
        assert!(
            (s.x_m - x0).norm() > 1e-5,
            "{name}: the payload should have moved"
        );
        let guided = r.params.cables.iter().any(|c| c.guide_pulley_radius_m > 0.0);
        let u = if guided {
            s.cables.iter().map(|c| c.unit).collect()
        } else {
            units(&r, s.x_m)
        };
        let t: Vec<f64> = s.cables.iter().map(|c| c.tension_n).collect();
        let mg = r.params.payload.mass_kg * r.gravity();
        let mut f = mg;
        for i in 0..m {
            f += t[i] * u[i];
            assert!(t[i] > 0.0, "{name}: cable {i} slack at rest");
        }
        // (a horizontal robot has no weight: its tensions balance each other)
        let scale = mg.norm().max(t.iter().sum());
        match r.arm() {
            None => {
                if m == 2 {
                    let det = u[0].x * u[1].y - u[1].x * u[0].y;
                    let closed = [
                        (-mg.x * u[1].y + mg.y * u[1].x) / det,
                        (-mg.y * u[0].x + mg.x * u[0].y) / det,
                    ];
                    for i in 0..2 {
                        assert!(
                            (t[i] - closed[i]).abs() < 1e-7 * scale,
                            "{name} cable {i}: {} vs {}",
                            t[i],
                            closed[i]
                        );
                    }
                }
                assert!(f.norm() < 1e-7 * scale, "{name}: residual {f:?} N");
                println!(
                    "{name}: x* = {:?}, T = {t:.4?} N, |sum T u + M g| = {:.2e} N",
                    s.x_m,
                    f.norm()
                );
            }
            Some(arm) => {
                let a = s.arm.unwrap();
                let q = Vector2::new(a.phi1_rad, a.phi1_rad + a.phi2r_rad);
                let residual = arm.jacobian(q).transpose() * f - arm.gravity_torques(q);
                let torque_scale = arm.gravity_torques(q).norm();
                assert!(residual.norm() < 1e-7 * torque_scale, "{name}: {residual:?} N m");
                if m == 2 && !guided {
                    let d = r.static_tensions(s.x_m).unwrap();
                    for i in 0..2 {
                        assert!(
                            (t[i] - d[i]).abs() < 1e-7 * scale,
                            "{name} cable {i}: {} vs d {}",
                            t[i],
                            d[i]
                        );
                    }
                }
                println!(
                    "{name}: x* = {:?}, T = {t:.4?} N, |J^T (W T + M g) - g(q)| = {:.2e} N m",
                    s.x_m,
                    residual.norm()
                );
            }
        }
    }
}

/// Zero cable damping, drives locked: the payload vibrates on taut cables and the mechanical
/// energy (`World::energy_j`: bodies from rapier's poses and velocities, cables
/// `sum 1/2 k e^2`) is conserved up to the first-order error of the symplectic step, which halves
/// with dt. Soft cables (`stiffness_scale` 1e-3 for a free payload, 1e-2 under the arm, whose
/// cable 2 carries only ~11 N) make it a real swing.
#[test]
fn energy_is_conserved_without_damping() {
    for (name, r) in common::robots() {
        let m = r.cable_count();
        let mut drift = Vec::new();
        let soft = if r.arm().is_some() { 1e-2 } else { 1e-3 };
        for dt in [2e-4, 1e-4, 5e-5] {
            let mut w = World::new(&r, &cfg(dt, soft, 0.0), true).expect("world");
            let x0 = start(&r);
            w.start_at_rest(x0).expect("start");
            w.set_drives_locked(true);
            // the arm's robot carries cable 2 at ~11 N: a smaller kick keeps it taut
            let v0 = if r.arm().is_some() {
                Vector2::new(0.05, 0.025)
            } else {
                Vector2::new(0.2, 0.1)
            };
            w.set_payload(x0, v0).unwrap();
            let e0 = w.energy_j();
            let kinetic = w.body_energy_j() - {
                let mut rest = World::new(&r, &cfg(dt, soft, 0.0), true).unwrap();
                rest.start_at_rest(x0).unwrap();
                rest.body_energy_j()
            };
            let steps = (1.0 / dt).round() as usize;
            let (mut dev, mut span) = (0.0f64, (f64::INFINITY, f64::NEG_INFINITY));
            let zero = vec![0.0; m];
            for _ in 0..steps {
                let c = w.step(&zero);
                assert!(
                    c.iter().all(|c| !c.slack),
                    "{name}, dt = {dt}: a cable went slack"
                );
                let x = w.state().x_m;
                span = (span.0.min(x.x), span.1.max(x.x));
                dev = dev.max((w.energy_j() - e0).abs());
            }
            println!(
                "{name}, dt = {dt}: max |E - E0| = {dev:.3e} J (kinetic at start {kinetic:.3e} J), x in [{:.4}, {:.4}] m",
                span.0, span.1
            );
            assert!(
                span.1 - span.0 > 0.002,
                "{name}: the payload should swing, x span {span:?}"
            );
            // first order: |E - E0| <= C dt E_kin
            assert!(dev < 50.0 * dt * kinetic, "{name}, dt = {dt}: {dev} J");
            drift.push(dev);
        }
        for k in 1..drift.len() {
            let ratio = drift[k - 1] / drift[k];
            assert!(
                (1.6..2.4).contains(&ratio),
                "{name}: halving dt divides the drift by {ratio}"
            );
        }
    }
}

/// A free payload (no arm) whose cables are all paid out fast from rest is slack from the first
/// step on and falls freely. rapier's semi-implicit Euler gives `x_n = x0 + g dt^2 n (n + 1) / 2`,
/// i.e. `x0 + g t^2 / 2 + g t dt / 2`: within the first-order bound `|g| t dt / 2` of the closed form.
#[test]
fn free_fall_with_slack_cables() {
    for (name, r) in common::robots().into_iter().filter(|(_, r)| r.arm().is_none()) {
        let m = r.cable_count();
        let dt = 1e-4;
        let mut w = World::new(&r, &cfg(dt, 1.0, 1.0), true).expect("world");
        let x0 = Vector2::new(-0.05, 0.0);
        w.start_at_rest(x0).expect("start");
        // fast enough that the damping term cancels the spring even at 10 N s/m
        w.set_pulleys(&vec![0.0; m], &vec![-1000.0; m]);
        let g = r.gravity();
        let zero = vec![0.0; m];
        let mut worst = 0.0f64;
        for n in 1..=3000 {
            let c = w.step(&zero);
            assert!(
                c.iter().all(|c| c.slack && c.tension_n == 0.0),
                "{name}: step {n} taut"
            );
            let t = n as f64 * dt;
            let s = w.state();
            let dev = (s.x_m - (x0 + 0.5 * g * t * t)).norm();
            assert!(
                dev <= 0.5 * g.norm() * t * dt * (1.0 + 1e-9) + 1e-12,
                "{name}: t = {t}: {dev} m"
            );
            assert!((s.xd_mps - g * t).norm() < 1e-9, "{name}: t = {t}");
            worst = worst.max(dev);
        }
        println!("{name}: free fall 0.3 s, max |x - (x0 + g t^2/2)| = {worst:.3e} m");
    }
}

/// Small oscillations of a free payload about its static equilibrium `x0` (zero damping, drives
/// locked) run at the closed-form eigenfrequencies of the linearised cable forces:
/// `K = sum_i [ (E A / l_free,i) u_i u_i^T + (tau_i / l_i) (I - u_i u_i^T) ]` (axial plus geometric
/// stiffness), `omega^2 = eig(K) / M`. Released 0.5 mm along each eigenvector, the period is read
/// from the zero crossings of `(x - x0) . v`. Point exits only (the guide's tangent point moves).
#[test]
fn small_oscillations_match_the_stiffness_matrix() {
    for (name, r) in common::robots().into_iter().filter(|(_, r)| r.arm().is_none()) {
        let m = r.cable_count();
        let dt = 1e-4;
        let mut w = World::new(&r, &cfg(dt, 1e-2, 0.0), true).expect("world");
        let x0 = Vector2::new(0.1, -0.1);
        let t0 = static_tensions(&r, x0).unwrap();
        w.start_at_rest(x0).expect("start");
        w.set_drives_locked(true);
        let mut k = Matrix2::zeros();
        for (i, c) in w.cables().unwrap().iter().enumerate() {
            let d = r.exit_point(i) - x0;
            let (l, u) = (d.norm(), d.normalize());
            let l_free = c.rest_length_m; // beta = 0
            let uu = u * u.transpose();
            k += c.axial_rigidity_n / l_free * uu + t0[i] / l * (Matrix2::identity() - uu);
        }
        let mass = r.params.payload.mass_kg;
        let eig = k.symmetric_eigen();
        for j in 0..2 {
            let omega = (eig.eigenvalues[j] / mass).sqrt();
            let v: Vector2<f64> = eig.eigenvectors.column(j).into();
            w.set_pulleys(&vec![0.0; m], &vec![0.0; m]);
            w.set_payload(x0 + 5e-4 * v, Vector2::zeros()).unwrap();
            let mut crossings = Vec::new();
            let mut q_prev = 5e-4;
            for n in 1..=20_000 {
                w.step(&vec![0.0; m]);
                let q = (w.state().x_m - x0).dot(&v);
                if q_prev > 0.0 && q <= 0.0 || q_prev < 0.0 && q >= 0.0 {
                    // linear interpolation of the crossing time
                    crossings.push((n as f64 - q / (q - q_prev)) * dt);
                }
                q_prev = q;
            }
            let half_periods = (crossings.len() - 1) as f64;
            let period = 2.0 * (crossings[crossings.len() - 1] - crossings[0]) / half_periods;
            let expected = std::f64::consts::TAU / omega;
            println!("{name} mode {j}: period {period:.6} s simulated, {expected:.6} s closed form");
            assert!(crossings.len() > 10, "{name}");
            assert!((period / expected - 1.0).abs() < 1e-4, "{name} mode {j}");
        }
    }
}

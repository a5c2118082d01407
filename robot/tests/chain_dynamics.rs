//! The chain's dynamics on every determinate combination, each fact by an independent route: the
//! cable Jacobian against finite differences of the lengths of a geometry built apart from the
//! library's (virtual work), `M` symmetric positive definite, `qd^T (Mdot - 2C) qd = 0`
//! (`Mdot` by finite differences, `C qd = h`), the energy balance `d/dt (T + V) = qd^T W T` with
//! the energy and the cables' power from that geometry alone, and the path form against the
//! motion along a path.

mod common_chain;

use common_chain::{energy, every_chain, geometry, lengths, Lcg};
use nalgebra::DVector;

fn fd4(f: &dyn Fn(f64) -> f64, h: f64) -> f64 {
    (f(-2.0 * h) - 8.0 * f(-h) + 8.0 * f(h) - f(2.0 * h)) / (12.0 * h)
}

#[test]
fn cable_jacobian_by_virtual_work_against_finite_differences_of_the_lengths() {
    let mut rng = Lcg(3);
    for (name, c) in every_chain() {
        for _ in 0..20 {
            let q = rng.vector(c.freedom(), -3.0, 3.0);
            let lib = c.cable_lengths(&q);
            let ind = lengths(&c, &q);
            for i in 0..lib.len() {
                assert!((lib[i] - ind[i]).abs() < 1e-12, "{name}: length {i}");
            }
            let jc = c.cable_jacobian(&q);
            let w = c.structure_matrix(&q);
            let t = rng.vector(c.cable_count(), 0.0, 100.0);
            let dq = rng.vector(c.freedom(), -1.0, 1.0);
            // virtual work of the tensions along dq: -T . dl, against (W T) . dq
            let dl = |s: f64| {
                let l = lengths(&c, &(&q + &dq * s));
                l.iter().zip(t.iter()).map(|(l, t)| -l * t).sum::<f64>()
            };
            let work = fd4(&dl, 1e-4);
            let model = (&w * &t).dot(&dq);
            assert!(
                (work - model).abs() < 1e-8 * (1.0 + t.norm()),
                "{name}: {work} vs {model}"
            );
            for i in 0..c.cable_count() {
                for j in 0..c.freedom() {
                    let mut e = DVector::zeros(c.freedom());
                    e[j] = 1.0;
                    let d = fd4(&|s| lengths(&c, &(&q + &e * s))[i], 1e-4);
                    assert!(
                        (d - jc[(i, j)]).abs() < 1e-9,
                        "{name}: dl{i}/dq{j} {d} vs {}",
                        jc[(i, j)]
                    );
                }
            }
        }
    }
}

#[test]
fn mass_matrix_is_symmetric_positive_definite_and_mdot_minus_2c_is_skew() {
    let mut rng = Lcg(9);
    for (name, c) in every_chain() {
        for _ in 0..20 {
            let q = rng.vector(c.freedom(), -3.0, 3.0);
            let qd = rng.vector(c.freedom(), -4.0, 4.0);
            let m = c.mass_matrix(&q);
            assert!(
                (&m - m.transpose()).norm() < 1e-14 * m.norm(),
                "{name}: M not symmetric"
            );
            let eig = m.clone().symmetric_eigen().eigenvalues;
            assert!(eig.min() > 0.0, "{name}: M not positive definite: {eig}");
            // qd^T Mdot qd = 2 qd^T h  <=>  qd^T (Mdot - 2C) qd = 0 for any C with C qd = h
            let mdot = |s: f64| (c.mass_matrix(&(&q + &qd * s))).dot(&(&qd * qd.transpose()));
            let lhs = fd4(&mdot, 1e-4);
            let rhs = 2.0 * qd.dot(&c.velocity_terms(&q, &qd));
            assert!(
                (lhs - rhs).abs() < 1e-8 * (1.0 + rhs.abs()),
                "{name}: {lhs} vs {rhs}"
            );
        }
    }
}

#[test]
fn energy_balance_along_random_motions() {
    let mut rng = Lcg(21);
    let mut worst: f64 = 0.0;
    for (name, c) in every_chain() {
        for _ in 0..10 {
            let q = rng.vector(c.freedom(), -3.0, 3.0);
            let qd = rng.vector(c.freedom(), -2.0, 2.0);
            let t = rng.vector(c.cable_count(), 0.0, 50.0);
            let qdd = c.acceleration(&q, &qd, &t);
            // the motion the model predicts under these tensions, to second order in time
            let traj = |s: f64| &q + &qd * s + &qdd * (0.5 * s * s);
            let de = fd4(&|s| energy(&c, &traj, s, 1e-4), 1e-3);
            // the cables' power from the independent geometry, -sum T_i dl_i/dt
            let power = fd4(
                &|s| {
                    -lengths(&c, &traj(s))
                        .iter()
                        .zip(t.iter())
                        .map(|(l, t)| l * t)
                        .sum::<f64>()
                },
                1e-3,
            );
            let model = qd.dot(&(c.structure_matrix(&q) * &t));
            let scale = 1.0 + power.abs() + qd.dot(&c.gravity_terms(&q)).abs();
            assert!(
                (power - model).abs() < 1e-7 * scale,
                "{name}: power {power} vs {model}"
            );
            let err = (de - power).abs() / scale;
            worst = worst.max(err);
            assert!(err < 1e-6, "{name}: dE/dt {de} vs cable power {power}");
        }
    }
    eprintln!("energy balance: worst |dE/dt - P| / scale = {worst:.2e}");
}

#[test]
fn inverse_dynamics_gives_the_motion_back() {
    let mut rng = Lcg(4);
    for (name, c) in every_chain() {
        let mut solved = 0;
        for _ in 0..30 {
            let q = rng.vector(c.freedom(), -3.0, 3.0);
            let qd = rng.vector(c.freedom(), -1.0, 1.0);
            let qdd = rng.vector(c.freedom(), -2.0, 2.0);
            let Ok(t) = c.inverse_dynamics(&q, &qd, &qdd, -1e4, 1e4) else {
                continue;
            };
            solved += 1;
            let back = c.acceleration(&q, &qd, &t);
            assert!(
                (&back - &qdd).norm() < 1e-7 * (1.0 + qdd.norm()),
                "{name}: {back} vs {qdd}"
            );
        }
        assert!(solved >= 20, "{name}: only {solved} of 30 motions solved");
    }
}

#[test]
fn path_form_matches_the_motion_along_a_payload_path() {
    for (name, c) in every_chain() {
        if c.freedom() != c.task_dim() {
            continue; // a one-link chain's end moves on a circle, not along a free path
        }
        // a path through the reference configuration: q(s) = q0 + s v + s^2 w, mapped to the pose
        let q0 = c.reference_configuration();
        let v = DVector::from_fn(c.freedom(), |i, _| 0.3 - 0.2 * i as f64);
        let w = DVector::from_fn(c.freedom(), |i, _| 0.1 + 0.05 * i as f64);
        let qs = |s: f64| &q0 + &v * s + &w * (s * s);
        let pose = |s: f64| {
            let p = c.fk(&qs(s));
            // the task coordinates: the position, and the orientation where the pose takes it
            let mut x = vec![p.end.x, p.end.y];
            x.extend(p.phi.filter(|_| c.task_dim() == 3));
            DVector::from_vec(x)
        };
        let h = 1e-3;
        let dx = (pose(-2.0 * h) - pose(-h) * 8.0 + pose(h) * 8.0 - pose(2.0 * h)) / (12.0 * h);
        let ddx = (-pose(-2.0 * h) + pose(-h) * 16.0 - pose(0.0) * 30.0 + pose(h) * 16.0 - pose(2.0 * h))
            / (12.0 * h * h);
        let (dq, ddq) = c.joint_path(&q0, &dx, &ddx).unwrap();
        assert!((&dq - &v).norm() < 1e-8, "{name}: q' {dq} vs {v}");
        assert!(
            (&ddq - &w * 2.0).norm() < 1e-5,
            "{name}: q'' {ddq} vs {}",
            &w * 2.0
        );
        let form = c.path_form(&q0, &dq, &ddq);
        let (sd, sdd) = (1.7, -0.6);
        let force = c.generalised_force(&q0, &(&dq * sd), &(&dq * sdd + &ddq * (sd * sd)));
        assert!(
            (form.value(sdd, sd * sd) - &force).norm() < 1e-10 * (1.0 + force.norm()),
            "{name}"
        );
        let _ = geometry(&c, &q0);
    }
}

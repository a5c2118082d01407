//! The rigid body's tension distribution (the active-set enumeration shared with the point
//! payload, on the 3 x m structure matrix) against a second solver of the same QP, clarabel's
//! interior-point method, at random poses and wrenches: where clarabel solves, the same tensions;
//! where it certifies infeasibility, none.

mod common_body;

use clarabel::solver::SolverStatus;
use common_body::{clarabel_qp, load, Rng};
use nalgebra::Vector3;
use taut_robot::BodyError;

#[test]
fn distribution_matches_an_interior_point_qp_solver() {
    let mut rng = Rng(29);
    for name in ["kntu_planar_4cable_vertical", "kntu_planar_4cable_horizontal"] {
        let r = load(name);
        let b = r.body().unwrap();
        let (lo, hi) = (r.params.limits.min_n(), r.params.limits.max_n());
        let (mut both, mut neither, mut worst) = (0, 0, 0.0f64);
        for _ in 0..400 {
            let q = Vector3::new(
                rng.uniform(-0.7, 0.7),
                rng.uniform(-0.7, 0.7),
                rng.uniform(-0.6, 0.6),
            );
            let w = Vector3::new(
                rng.uniform(-80.0, 80.0),
                rng.uniform(-80.0, 80.0),
                rng.uniform(-8.0, 8.0),
            );
            let wm = b.structure_matrix(q);
            let (status, t_ip) = clarabel_qp(&wm, w.as_slice(), lo, hi, 1.0);
            match (status, b.distribute(q, w, lo, hi)) {
                (SolverStatus::Solved, Ok(t)) => {
                    both += 1;
                    for i in 0..t.len() {
                        worst = worst.max((t[i] - t_ip[i]).abs());
                        assert!(
                            (t[i] - t_ip[i]).abs() < 1e-5,
                            "{name} q {q:?} w {w:?}: {t:?} vs {t_ip:?}"
                        );
                        assert!(t[i] >= lo && t[i] <= hi);
                    }
                    let back = &wm * &t;
                    assert!((Vector3::new(back[0], back[1], back[2]) - w).norm() < 1e-7);
                }
                (SolverStatus::PrimalInfeasible, Err(BodyError::Infeasible { .. })) => neither += 1,
                (s, res) => panic!("{name} q {q:?} w {w:?}: clarabel {s:?}, enumeration {res:?}"),
            }
        }
        eprintln!(
            "{name}: {both} of 400 solved by both (largest difference {worst:.2e} N), {neither} infeasible for both"
        );
        assert!(
            both > 40 && neither > 40,
            "{name}: {both} solved by both, {neither} by neither"
        );
    }
}

#[test]
fn three_cables_give_the_unique_tensions_where_they_are_within_the_bounds() {
    let r = load("suspended_3cable_body");
    let b = r.body().unwrap();
    let (lo, hi) = (r.params.limits.min_n(), r.params.limits.max_n());
    let mut rng = Rng(31);
    for _ in 0..100 {
        let q = Vector3::new(
            rng.uniform(-0.1, 0.1),
            rng.uniform(-0.3, -0.1),
            rng.uniform(-0.3, 0.3),
        );
        let w = Vector3::new(
            rng.uniform(-5.0, 5.0),
            rng.uniform(0.0, 40.0),
            rng.uniform(-1.0, 1.0),
        );
        let wm = b.structure_matrix(q);
        let unique = wm
            .clone()
            .lu()
            .solve(&nalgebra::DVector::from_column_slice(w.as_slice()))
            .unwrap();
        let within = unique.iter().all(|&t| t >= lo && t <= hi);
        match b.distribute(q, w, lo, hi) {
            Ok(t) => {
                assert!(within);
                assert!((t - &unique).norm() < 1e-9 * unique.norm().max(1.0));
            }
            Err(BodyError::Infeasible { .. }) => assert!(!within, "{unique:?}"),
            Err(e) => panic!("{e}"),
        }
    }
}

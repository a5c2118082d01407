//! The tensions of a redundant chain (more cables than degrees of freedom) against a second
//! solver of the same QP, clarabel's interior-point method: `min |T - T_mid|^2` subject to
//! `W(q) T = Q`, `lo <= T_i <= hi`, at random configurations and motions.

mod common_body;
mod common_chain;

use clarabel::solver::SolverStatus;
use common_body::clarabel_qp;
use common_chain::{every_chain, Lcg};
use taut_robot::ChainError;

#[test]
fn redundant_chain_tensions_equal_an_interior_point_qp() {
    let (lo, hi) = (5.0, 120.0);
    let mut rng = Lcg(41);
    let mut infeasible = 0;
    for (name, c) in every_chain()
        .into_iter()
        .filter(|(_, c)| c.cable_count() > c.freedom())
    {
        let (mut both, mut neither, mut worst) = (0, 0, 0.0f64);
        for _ in 0..300 {
            let q = rng.vector(c.freedom(), -3.0, 3.0);
            let qd = rng.vector(c.freedom(), -1.0, 1.0);
            let qdd = rng.vector(c.freedom(), -3.0, 3.0);
            let force = c.generalised_force(&q, &qd, &qdd);
            let w = c.structure_matrix(&q);
            let (status, t_ip) = clarabel_qp(&w, force.as_slice(), lo, hi, 1.0);
            match (status, c.inverse_dynamics(&q, &qd, &qdd, lo, hi)) {
                (SolverStatus::Solved, Ok(t)) => {
                    both += 1;
                    for i in 0..t.len() {
                        worst = worst.max((t[i] - t_ip[i]).abs());
                        assert!((t[i] - t_ip[i]).abs() < 1e-5, "{name}: {t} vs {t_ip:?}");
                        assert!(t[i] >= lo && t[i] <= hi);
                    }
                    assert!((&w * &t - &force).norm() < 1e-7 * (1.0 + force.norm()));
                }
                (SolverStatus::PrimalInfeasible, Err(ChainError::Infeasible { .. })) => neither += 1,
                (s, res) => panic!("{name} q {q}: clarabel {s:?}, enumeration {res:?}"),
            }
        }
        eprintln!("{name}: {both} of 300 solved by both (largest difference {worst:.2e} N), {neither} infeasible for both");
        assert!(both > 20, "{name}: {both} solved by both");
        infeasible += neither;
    }
    assert!(infeasible > 20, "only {infeasible} motions infeasible for both");
}

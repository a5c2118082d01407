//! The exact tension distribution against a second solver of the same
//! QP, `min |T - T_mid|^2 s.t. W T = w, t_min <= T <= t_max`: the interior-point solver `clarabel`
//! (already a dependency of the planner). Where it solves, the exact method finds the same
//! tensions; where it certifies infeasibility, the exact method finds none.

use clarabel::algebra::CscMatrix;
use clarabel::solver::{DefaultSettings, DefaultSolver, IPSolver, NonnegativeConeT, SolverStatus, ZeroConeT};
use nalgebra::Vector2;
use std::path::Path as FsPath;
use taut_robot::Robot as PlanarRobot;

/// The robot file with tension bounds [0, 200] N (the sampled wrenches below were chosen for
/// those; the library's 3- and 4-cable files use [5, 100] N).
fn load(name: &str) -> PlanarRobot {
    let r = PlanarRobot::load(
        &FsPath::new(env!("CARGO_MANIFEST_DIR")).join(format!("../assets/robots/{name}.toml")),
    )
    .unwrap();
    let mut p = r.params.clone();
    p.limits = taut_robot::TensionBounds::new(0.0, 200.0).unwrap();
    PlanarRobot::new(p)
}

/// Solve the QP with clarabel: `1/2 T^T (2 I) T - 2 T_mid^T T`, rows `W T = w`, `T <= hi`, `-T <= -lo`.
fn clarabel_qp(r: &PlanarRobot, x: Vector2<f64>, w: Vector2<f64>) -> (SolverStatus, Vec<f64>) {
    let wm = r.structure_matrix(x);
    let m = wm.ncols();
    let b = r.params.limits;
    let (lo, hi) = (b.min_n(), b.max_n());
    let mid = 0.5 * (lo + hi);
    let p_rows: Vec<Vec<f64>> = (0..m)
        .map(|i| (0..m).map(|j| if i == j { 2.0 } else { 0.0 }).collect())
        .collect();
    let q = vec![-2.0 * mid; m];
    let mut a_rows: Vec<Vec<f64>> = vec![
        (0..m).map(|i| wm[(0, i)]).collect(),
        (0..m).map(|i| wm[(1, i)]).collect(),
    ];
    for i in 0..m {
        a_rows.push((0..m).map(|j| if i == j { 1.0 } else { 0.0 }).collect());
    }
    for i in 0..m {
        a_rows.push((0..m).map(|j| if i == j { -1.0 } else { 0.0 }).collect());
    }
    let mut rhs = vec![w.x, w.y];
    rhs.extend(std::iter::repeat_n(hi, m));
    rhs.extend(std::iter::repeat_n(-lo, m));
    let cones = [ZeroConeT(2), NonnegativeConeT(2 * m)];
    let settings = DefaultSettings::<f64> {
        verbose: false,
        tol_gap_abs: 1e-10,
        tol_gap_rel: 1e-10,
        tol_feas: 1e-10,
        ..DefaultSettings::default()
    };
    let mut s = DefaultSolver::new(
        &CscMatrix::from(&p_rows),
        &q,
        &CscMatrix::from(&a_rows),
        &rhs,
        &cones,
        settings,
    )
    .unwrap();
    s.solve();
    (s.solution.status, s.solution.x.clone())
}

#[test]
fn exact_distribution_matches_an_interior_point_qp_solver() {
    let mut seed = 11u64;
    let mut rnd = |a: f64, b: f64| {
        seed = seed
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        a + (b - a) * ((seed >> 11) as f64 / (1u64 << 53) as f64)
    };
    for name in ["point_mass_2cable", "point_mass_3cable", "point_mass_4cable"] {
        let r = load(name);
        let hi = r.params.limits.max_n();
        let (mut solved, mut infeasible) = (0, 0);
        for _ in 0..400 {
            let x = Vector2::new(rnd(-0.45, 0.45), rnd(-0.5, 0.5));
            let w = Vector2::new(rnd(-250.0, 250.0), rnd(-150.0, 350.0));
            // keep away from the zonotope's boundary, where either verdict is round-off
            let zero = taut_robot::PathWrench {
                a: Vector2::zeros(),
                b: Vector2::zeros(),
                c: Vector2::zeros(),
            };
            let rows = r.wrench_rows(x, &zero);
            let excess = rows
                .iter()
                .map(|row| row.excess(row.normal.dot(&w)))
                .fold(f64::NEG_INFINITY, f64::max);
            if excess.abs() < 1e-3 {
                continue;
            }
            let (status, t) = clarabel_qp(&r, x, w);
            match status {
                SolverStatus::Solved => {
                    let e = r
                        .distribute_exact(x, w)
                        .unwrap_or_else(|err| panic!("{name}: clarabel solved, exact: {err}"));
                    let diff = (0..t.len()).map(|i| (t[i] - e[i]).abs()).fold(0.0, f64::max);
                    assert!(diff < 1e-5 * hi, "{name}: clarabel {t:?} vs exact {e}");
                    solved += 1;
                }
                SolverStatus::PrimalInfeasible => {
                    assert!(
                        r.distribute_exact(x, w).is_err(),
                        "{name}: clarabel says infeasible"
                    );
                    infeasible += 1;
                }
                other => panic!("{name}: clarabel {other:?}"),
            }
        }
        assert!(solved > 50 && infeasible > 50, "{name}: {solved} {infeasible}");
    }
}

/// A robot with `m` exits evenly around a circle of radius 0.6 m (any `m`), bounds [5, 150] N.
fn ring(m: usize) -> PlanarRobot {
    let mut p = load("point_mass_4cable").params.clone();
    let c0 = p.cables[0].clone();
    p.cables = (0..m)
        .map(|i| {
            let a = std::f64::consts::TAU * i as f64 / m as f64 + 0.1;
            let mut c = c0.clone();
            c.name = format!("cable {}", i + 1);
            c.exit_point_m = [0.6 * a.cos(), 0.6 * a.sin()];
            c
        })
        .collect();
    p.limits = taut_robot::TensionBounds::new(5.0, 150.0).unwrap();
    PlanarRobot::new(p)
}

/// Above 6 cables the exact distribution solves the dual (semismooth Newton on the multipliers);
/// it must agree with clarabel on the same QP at 7, 8, 12 and 16 cables, and with the active-set
/// enumeration where both apply (the dual asked directly at 5 and 6 cables).
#[test]
fn the_dual_distribution_matches_clarabel_for_many_cables() {
    let mut seed = 29u64;
    let mut rnd = |a: f64, b: f64| {
        seed = seed
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        a + (b - a) * ((seed >> 11) as f64 / (1u64 << 53) as f64)
    };
    for m in [5usize, 6, 7, 8, 12, 16] {
        let r = ring(m);
        let (mut solved, mut infeasible) = (0, 0);
        for _ in 0..300 {
            let x = Vector2::new(rnd(-0.35, 0.35), rnd(-0.35, 0.35));
            let span = 80.0 * m as f64;
            let w = Vector2::new(rnd(-span, span), rnd(-span, span));
            let zero = taut_robot::PathWrench {
                a: Vector2::zeros(),
                b: Vector2::zeros(),
                c: Vector2::zeros(),
            };
            let excess = r
                .wrench_rows(x, &zero)
                .iter()
                .map(|row| row.excess(row.normal.dot(&w)))
                .fold(f64::NEG_INFINITY, f64::max);
            if excess.abs() < 1e-3 {
                continue;
            }
            let b = r.params.limits;
            let dual = r.distribute_dual(x, w, b.min_n(), b.max_n());
            let (status, t) = clarabel_qp(&r, x, w);
            match status {
                SolverStatus::Solved => {
                    let d = dual.unwrap_or_else(|e| panic!("{m} cables: clarabel solved, dual: {e}"));
                    let diff = (0..m).map(|i| (t[i] - d[i]).abs()).fold(0.0, f64::max);
                    assert!(diff < 1e-5 * b.max_n(), "{m} cables: clarabel {t:?} vs dual {d}");
                    if m <= 6 {
                        let e = r.distribute_exact(x, w).unwrap();
                        assert!(
                            (&e - &d).amax() < 1e-7 * b.max_n(),
                            "{m}: enumeration {e} vs dual {d}"
                        );
                    }
                    solved += 1;
                }
                SolverStatus::PrimalInfeasible => {
                    assert!(dual.is_err(), "{m} cables: clarabel says infeasible");
                    infeasible += 1;
                }
                other => panic!("{m} cables: clarabel {other:?}"),
            }
        }
        assert!(solved > 30 && infeasible > 30, "{m}: {solved} {infeasible}");
    }
}

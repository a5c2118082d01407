//! The exact tension distribution, each fact by a route independent of the code under test:
//! against Cramer's rule (m = 2), against a dense search of the null space of W (m = 3, 4),
//! against the KKT conditions of its QP, against the zonotope facet test, and against Pott's
//! closed form where that succeeds.

#![allow(unused_imports)]
mod common_point_mass;
use common_point_mass::*;
use nalgebra::{DMatrix, DVector, Vector2};
use taut_robot::sew::SewClass;
use taut_robot::Robot;

#[test]
fn two_cables_exact_and_closed_form_are_cramers_rule() {
    let r = load("point_mass_2cable");
    let b = r.params.limits;
    let mut rng = Rng(1);
    let (mut inside, mut outside) = (0, 0);
    for _ in 0..2000 {
        let x = random_point(&mut rng);
        let w = Vector2::new(rng.range(-80.0, 80.0), rng.range(-20.0, 200.0));
        let wm = r.structure_matrix(x);
        let (a, bb, c, d) = (wm[(0, 0)], wm[(0, 1)], wm[(1, 0)], wm[(1, 1)]);
        let det = a * d - bb * c;
        let t1 = (w.x * d - bb * w.y) / det;
        let t2 = (a * w.y - c * w.x) / det;
        let within = |t: f64| t >= b.min_n() + 1e-6 && t <= b.max_n() - 1e-6;
        let outside_by = |t: f64| t < b.min_n() - 1e-6 || t > b.max_n() + 1e-6;
        if within(t1) && within(t2) {
            inside += 1;
            for t in [r.distribute_exact(x, w).unwrap(), r.distribute(x, w).unwrap()] {
                assert!((t[0] - t1).abs() < 1e-9 * b.max_n() && (t[1] - t2).abs() < 1e-9 * b.max_n());
            }
        } else if outside_by(t1) || outside_by(t2) {
            outside += 1;
            assert!(
                r.distribute_exact(x, w).is_err(),
                "{x:?} {w:?}: Cramer gives {t1}, {t2}"
            );
        }
    }
    assert!(inside > 300 && outside > 300, "{inside} {outside}");
}

#[test]
fn exact_distribution_finds_tensions_exactly_where_the_zonotope_holds_the_wrench() {
    let mut rng = Rng(2);
    for r in robots() {
        let b = r.params.limits;
        let (mut yes, mut no) = (0, 0);
        for _ in 0..3000 {
            let x = random_point(&mut rng);
            if r.is_degenerate(x) {
                continue;
            }
            let w = Vector2::new(rng.range(-250.0, 250.0), rng.range(-250.0, 350.0));
            let margin = zonotope_margin(&r.structure_matrix(x), b.min_n(), b.max_n(), w);
            match r.distribute_exact(x, w) {
                Ok(t) => {
                    assert!(
                        margin > -1e-6,
                        "{}: tensions found outside the zonotope ({margin})",
                        r.params.name
                    );
                    check_solution(&r, x, w, &t);
                    yes += 1;
                }
                Err(_) => {
                    assert!(
                        margin < 1e-6,
                        "{}: zonotope holds {w:?} at {x:?} ({margin}) but no tensions",
                        r.params.name
                    );
                    no += 1;
                }
            }
        }
        assert!(
            yes > 200 && no > 200,
            "{}: {yes} feasible, {no} not",
            r.params.name
        );
    }
}

/// An orthonormal basis of the null space of W (m - 2 columns), by SVD.
fn null_basis(wm: &DMatrix<f64>) -> DMatrix<f64> {
    let m = wm.ncols();
    // complete W^T's column space: project the unit vectors out of it (Gram-Schmidt)
    let mut basis: Vec<DVector<f64>> = (0..2).map(|r| wm.row(r).transpose()).collect();
    // orthonormalise the two rows first
    let q0 = basis[0].normalize();
    let q1 = (&basis[1] - &q0 * q0.dot(&basis[1])).normalize();
    basis = vec![q0, q1];
    let mut null = Vec::new();
    for k in 0..m {
        let mut e = DVector::zeros(m);
        e[k] = 1.0;
        for q in basis.iter().chain(null.iter()) {
            e -= q * q.dot(&e);
        }
        if e.norm() > 1e-6 {
            null.push(e.normalize());
        }
    }
    DMatrix::from_columns(&null[..m - 2])
}

#[test]
fn exact_distribution_is_the_optimum_of_a_dense_search_of_the_null_space() {
    // T = T_p + N z, T_p the least-norm solution about T_mid; |T - T_mid|^2 = |T_p - T_mid|^2 + |z|^2.
    // Dense search over z (1-D for m = 3, 2-D for m = 4): the exact method must find tensions iff the
    // search does (away from the boundary) and its cost must not exceed the search's best.
    let mut rng = Rng(3);
    for r in robots()
        .into_iter()
        .filter(|r| r.cable_count() == 3 || r.cable_count() == 4)
    {
        let m = r.cable_count();
        let b = r.params.limits;
        let (lo, hi) = (b.min_n(), b.max_n());
        let mid = 0.5 * (lo + hi);
        let mut compared = 0;
        for _ in 0..60 {
            let x = random_point(&mut rng);
            if r.is_degenerate(x) {
                continue;
            }
            let w = Vector2::new(rng.range(-150.0, 150.0), rng.range(-50.0, 250.0));
            let wm = r.structure_matrix(x);
            let pinv = wm.transpose() * (&wm * wm.transpose()).try_inverse().unwrap();
            let tmid = DVector::from_element(m, mid);
            let tp = &tmid + &pinv * (DVector::from_column_slice(w.as_slice()) - &wm * &tmid);
            let nb = null_basis(&wm);
            let zmax = (m as f64).sqrt() * (hi - lo);
            let steps: usize = if m == 3 { 40_001 } else { 601 };
            let h = 2.0 * zmax / (steps - 1) as f64;
            let mut best = f64::INFINITY;
            let mut strictly_inside = false;
            let mut visit = |z: &DVector<f64>| {
                let t = &tp + &nb * z;
                let slack = t
                    .iter()
                    .map(|&v| (v - lo).min(hi - v))
                    .fold(f64::INFINITY, f64::min);
                if slack >= 0.0 {
                    best = best.min((&t - &tmid).norm_squared());
                }
                if slack > 1e-3 * hi {
                    strictly_inside = true;
                }
            };
            if m == 3 {
                for i in 0..steps {
                    visit(&DVector::from_element(1, -zmax + h * i as f64));
                }
            } else {
                for i in 0..steps {
                    for j in 0..steps {
                        visit(&DVector::from_vec(vec![
                            -zmax + h * i as f64,
                            -zmax + h * j as f64,
                        ]));
                    }
                }
            }
            match r.distribute_exact(x, w) {
                Ok(t) => {
                    let cost = (&t - &tmid).norm_squared();
                    assert!(
                        cost <= best + 1e-6 * hi * hi,
                        "{}: exact {cost} > search {best}",
                        r.params.name
                    );
                    // and the search comes close to it (grid spacing h in z)
                    if best.is_finite() {
                        assert!(
                            best - cost < 2.0 * h * (cost.sqrt() + h) + 1e-9,
                            "{}: {best} vs {cost}",
                            r.params.name
                        );
                    }
                    compared += 1;
                }
                Err(_) => assert!(
                    !strictly_inside,
                    "{}: search finds tensions at {x:?} for {w:?}",
                    r.params.name
                ),
            }
        }
        assert!(compared > 10, "{}: {compared}", r.params.name);
    }
}

#[test]
fn exact_distribution_satisfies_the_kkt_conditions_of_its_qp() {
    // T - T_mid = W^T nu + mu, mu_i = 0 for free cables, >= 0 at t_min ... written as
    // g_i = (T - T_mid - W^T nu)_i: 0 if free, >= 0 at t_min, <= 0 at t_max. nu from the free cables
    // by least squares (checked where they have rank 2).
    let mut rng = Rng(4);
    let mut checked = 0;
    for r in robots().into_iter().filter(|r| r.cable_count() > 2) {
        let b = r.params.limits;
        let (lo, hi) = (b.min_n(), b.max_n());
        let mid = 0.5 * (lo + hi);
        for _ in 0..3000 {
            let x = random_point(&mut rng);
            let w = Vector2::new(rng.range(-200.0, 200.0), rng.range(-100.0, 300.0));
            let Ok(t) = r.distribute_exact(x, w) else { continue };
            let wm = r.structure_matrix(x);
            let tol = 1e-7 * hi;
            let free: Vec<usize> = (0..t.len())
                .filter(|&i| t[i] > lo + tol && t[i] < hi - tol)
                .collect();
            let wf = DMatrix::from_fn(2, free.len(), |rr, k| wm[(rr, free[k])]);
            let gram = &wf * wf.transpose();
            if free.len() < 2 || gram.determinant() < 1e-6 {
                continue;
            }
            let gf = DVector::from_iterator(free.len(), free.iter().map(|&i| t[i] - mid));
            let nu = gram.try_inverse().unwrap() * (&wf * gf);
            for i in 0..t.len() {
                let gi = t[i] - mid - (wm[(0, i)] * nu[0] + wm[(1, i)] * nu[1]);
                if free.contains(&i) {
                    assert!(gi.abs() < 1e-6 * hi, "free cable {i}: {gi}");
                } else if t[i] <= lo + tol {
                    assert!(
                        gi >= -1e-6 * hi,
                        "{} cable {i} at t_min with multiplier {gi} (T = {t})",
                        r.params.name
                    );
                } else {
                    assert!(
                        gi <= 1e-6 * hi,
                        "{} cable {i} at t_max with multiplier {gi} (T = {t})",
                        r.params.name
                    );
                }
            }
            checked += 1;
        }
    }
    assert!(checked > 1000, "{checked}");
}

#[test]
fn closed_form_agrees_with_exact_where_the_closed_form_succeeds() {
    let mut rng = Rng(5);
    let (mut agree, mut cf_failed_exact_found) = (0, 0);
    for r in robots() {
        let hi = r.params.limits.max_n();
        for _ in 0..3000 {
            let x = random_point(&mut rng);
            let w = Vector2::new(rng.range(-200.0, 200.0), rng.range(-100.0, 300.0));
            match (r.distribute(x, w), r.distribute_exact(x, w)) {
                (Ok(c), Ok(e)) => {
                    check_solution(&r, x, w, &c);
                    assert!(
                        (&c - &e).amax() < 1e-7 * hi,
                        "{}: closed form {c} vs exact {e}",
                        r.params.name
                    );
                    agree += 1;
                }
                (Ok(c), Err(_)) => panic!("{}: closed form found {c} where exact says none", r.params.name),
                (Err(_), Ok(_)) => cf_failed_exact_found += 1,
                (Err(_), Err(_)) => {}
            }
        }
    }
    assert!(agree > 3000, "{agree}");
    eprintln!("closed form failed where exact found tensions: {cf_failed_exact_found}");
}
